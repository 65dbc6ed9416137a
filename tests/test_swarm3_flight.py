"""The flight output of a 3-D swarm (flight/swarm3_flight.py): setpoints of
every vehicle on one time base, and its files read back with other parsers
(csv, json, pymavlink, pymap3d's inverse).

Independent references: positions by our own Bezier evaluation and
arc-length inverse (flight3_ref) at ``v_i t``, the goals given to the
planner, L_i / v_i against the arrival time.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math

import numpy as np
import pytest

from flight3_ref import bezier, locate, param_at_length, pose3

from phfast.flight import polyline, swarm_setpoints, swarm_setpoints3, write_swarm3
from phfast.flight.export3 import to_geojson3
from phfast.flight.mission import to_qgc_plan
from phfast.flight.spatial import COLUMNS3, Setpoints3
from phfast.swarm3 import plan_swarm3

try:
    import pymap3d
except ImportError:  # pragma: no cover - the geo extra
    pymap3d = None
geo = pytest.mark.skipif(pymap3d is None, reason="the geo extra (pip install 'phfast[geo]') is not installed")

ORIGIN = (47.397742, 8.545594, 488.0)
STARTS = [pose3(0, 0, 30, 0, 0), pose3(0, 25, 40, 0, 0), pose3(0, 50, 35, 0, 5)]
GOALS = [pose3(120, 10, 50, 0, 0), pose3(100, 45, 35, 20, 0), pose3(90, 80, 60, 40, -5)]
PLAN = plan_swarm3(STARTS, GOALS, kappa_max=0.1, d_sep=5.0, speed=15.0)


def test_the_plan_is_a_fair_test() -> None:
    assert PLAN.feasible, PLAN.reason
    lengths = [r.path.length for r in PLAN.results]
    assert len(set(np.round(PLAN.speeds, 6))) == 3  # different speeds: one time base is not trivial
    for length, v in zip(lengths, PLAN.speeds):
        assert length / v == pytest.approx(PLAN.arrival_time, rel=1e-12)


@pytest.mark.parametrize("rate", [10.0, 7.3])
def test_positions_are_each_path_at_its_speed_times_t(rate: float) -> None:
    sp = swarm_setpoints3(PLAN, rate)
    assert isinstance(sp, Setpoints3) and tuple(sp.columns()) == COLUMNS3
    np.testing.assert_array_equal(swarm_setpoints(PLAN, rate).as_array(), sp.as_array())
    T = PLAN.arrival_time
    n = math.floor(T * rate)
    for i, (r, v) in enumerate(zip(PLAN.results, PLAN.speeds)):
        path = r.path
        m = sp.vehicle == i
        t, s = sp.t[m], sp.s[m]
        assert t[0] == 0.0 and t[-1] == T and len(t) in (n + 1, n + 2)  # one time base for all
        np.testing.assert_array_equal(t[:n + 1], np.arange(n + 1) / rate)
        np.testing.assert_allclose(s, np.minimum(v * t, path.length), rtol=1e-14, atol=1e-12 * path.length)
        assert s[-1] == path.length and np.all(sp.speed[m] == v)
        pos = np.column_stack([sp.x[m], sp.y[m], sp.z[m]])
        np.testing.assert_array_equal(pos, path.point_at_length(s))
        seg, _, local = locate(path, v * t)  # our own inverse at v_i t
        for j, q in enumerate(path.segments):
            k = seg == j
            cp = q.control_points
            own = bezier(cp, param_at_length(cp, np.minimum(local[k], q.length)))
            np.testing.assert_allclose(pos[k], own, atol=1e-9 * path.length)
        np.testing.assert_allclose(pos[0], STARTS[i][:3], atol=1e-9 * path.length)
        np.testing.assert_allclose(pos[-1], GOALS[i][:3], atol=1e-9 * path.length)  # all at their goals at T


def test_refusals_name_the_argument(tmp_path) -> None:
    with pytest.raises(TypeError, match="plan"):
        swarm_setpoints3("plan", 10.0)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="plan"):
        swarm_setpoints("plan", 10.0, g=-1.0)  # type: ignore[call-overload]
    with pytest.raises(ValueError, match="g"):
        swarm_setpoints(PLAN, 10.0, g=0.0)
    for bad in (0.0, -1.0, math.nan, math.inf):
        with pytest.raises(ValueError, match="rate_hz"):
            swarm_setpoints3(PLAN, bad)
    with pytest.raises(ValueError, match="rate_hz"):
        swarm_setpoints3(PLAN, 1e12)  # beyond MAX_SETPOINTS, before allocating
    late = dataclasses.replace(PLAN, speeds=(PLAN.speeds[0] * (1 + 1e-6), *PLAN.speeds[1:]))
    with pytest.raises(ValueError, match="plan: vehicle 0 arrives"):
        swarm_setpoints3(late, 10.0)
    stuck = plan_swarm3(STARTS[:2], [GOALS[0], pose3(120, 12, 50, 0, 0)], kappa_max=0.1, d_sep=5.0, speed=15.0,
                        repair_rounds=0)
    assert not stuck.feasible
    with pytest.raises(ValueError, match="plan is infeasible"):
        swarm_setpoints(stuck, 10.0)
    for kw, name in (({"rate_hz": 0.0, "tolerance": 0.1}, "rate_hz"), ({"rate_hz": 10.0, "tolerance": -1.0}, "tolerance"),
                     ({"rate_hz": 10.0, "tolerance": 0.1, "stem": "../x"}, "stem")):
        with pytest.raises(ValueError, match=name):
            write_swarm3(PLAN, tmp_path, **kw)
    with pytest.raises(ValueError, match="plan"):
        write_swarm3(stuck, tmp_path, rate_hz=10.0, tolerance=0.1)
    with pytest.raises(ValueError, match="directory"):
        write_swarm3(PLAN, tmp_path / "missing", rate_hz=10.0, tolerance=0.1)
    assert list(tmp_path.iterdir()) == []  # nothing written by any refusal


def test_local_files_read_back(tmp_path) -> None:
    files = write_swarm3(PLAN, tmp_path, rate_hz=5.0, tolerance=0.05)
    assert [f.name for f in files] == ["swarm.csv", "swarm.geojson"]
    sp = swarm_setpoints3(PLAN, 5.0)
    rows = list(csv.reader(files[0].open()))
    assert rows[0][0].startswith("vehicle") and rows[0][4] == "z (m)" and len(rows) == len(sp) + 1
    got = np.array([[float(x) for x in row] for row in rows[1:]])
    np.testing.assert_array_equal(got, sp.as_array())  # repr floats read back bitwise
    assert sorted({int(row[0]) for row in rows[1:]}) == [0, 1, 2]
    fc = json.loads(files[1].read_text())
    paths = [f for f in fc["features"] if f["properties"]["kind"] == "path"]
    assert fc["type"] == "FeatureCollection" and len(paths) == 3
    for i, f in enumerate(paths):
        path = PLAN.results[i].path
        assert f["geometry"]["type"] == "LineString" and f["properties"]["vehicle"] == i
        assert f["properties"]["speed_mps"] == PLAN.speeds[i]
        assert f["properties"]["arrival_time_s"] == PLAN.arrival_time
        xyz = np.array(f["geometry"]["coordinates"])
        assert xyz.shape[1] == 3
        np.testing.assert_array_equal(xyz, polyline(path, 0.05).points)
        np.testing.assert_allclose(xyz[0], STARTS[i][:3], atol=1e-9)
        np.testing.assert_allclose(xyz[-1], GOALS[i][:3], atol=1e-9)
    assert to_geojson3([r.path for r in PLAN.results], tolerance=0.05)["features"][0]["geometry"] == \
        paths[0]["geometry"]


@geo
def test_wgs84_files_and_missions_read_back(tmp_path) -> None:
    mavwp = pytest.importorskip("pymavlink.mavwp", reason="pymavlink (the test extra) is not installed")
    from phfast.flight.geo import wgs84_to_local

    tol = 0.1
    files = write_swarm3(PLAN, tmp_path, rate_hz=2.0, tolerance=tol, origin=ORIGIN, stem="fleet")
    names = [f.name for f in files]
    assert names == ["fleet.csv", "fleet.geojson"] + [f"fleet_uav{i}.{e}" for i in range(3) for e in ("plan", "waypoints")]
    fc = json.loads((tmp_path / "fleet.geojson").read_text())
    for i, f in enumerate(fc["features"]):
        lon, lat, h = np.array(f["geometry"]["coordinates"]).T
        back = wgs84_to_local(lat, lon, h, ORIGIN)  # pymap3d's inverse
        np.testing.assert_allclose(back, polyline(PLAN.results[i].path, tol).points, atol=1e-6)
    for i, (r, v) in enumerate(zip(PLAN.results, PLAN.speeds)):
        pl = polyline(r.path, tol)
        plan = json.loads((tmp_path / f"fleet_uav{i}.plan").read_text())
        assert plan == to_qgc_plan(r.path, origin=ORIGIN, tolerance=tol, speed=v)
        assert plan["mission"]["cruiseSpeed"] == v
        loader = mavwp.MAVWPLoader()
        count = loader.load(str(tmp_path / f"fleet_uav{i}.waypoints"))
        assert count == len(pl.points) + 1  # home, then one waypoint per vertex
        alts = np.array([loader.wp(k).z for k in range(1, count)])
        np.testing.assert_array_equal(alts, pl.points[:, 2])  # each at its own path's altitude
        lat = np.array([loader.wp(k).x for k in range(1, count)])
        lon = np.array([loader.wp(k).y for k in range(1, count)])
        back = wgs84_to_local(lat, lon, np.full(len(lat), ORIGIN[2]), ORIGIN)
        np.testing.assert_allclose(back[:, :2], pl.points[:, :2], atol=tol)
