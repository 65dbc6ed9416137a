"""``phfast plan <3-D scenario> --export FMT FILE`` (phfast.cli_plan3,
phfast.cli_export), in-process: every format's file equals the Python
API's output for the same plan, and every bad argument is refused before
any planning (exit 2 naming it, nothing written, nothing planned)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from flight3_ref import CLIMB
from phfast.flight import polyline, spatial_setpoints
from phfast.scenario3 import Scenario3, load_scenario3
from test_export_cli import _assert_refused, _bad_cases, _files, geo, run

SCENARIO = str(CLIMB)


@geo
def test_every_format_equals_the_api(capsys, tmp_path) -> None:
    from phfast.flight.export3 import to_geojson3
    from phfast.flight.mission import to_qgc_plan, to_wpl

    names = {"csv": "p.csv", "geojson": "p.geojson", "qgc": "p.plan", "wpl": "p.waypoints", "json": "p.json"}
    f = {k: tmp_path / n for k, n in names.items()}
    argv = ["plan", SCENARIO, "--origin", "47.3977,8.5456,488", "--tolerance", "0.05", "--speed", "13", "--rate", "20"]
    for k, p in f.items():
        argv += ["--export", k, str(p)]
    code, out, err = run(capsys, *argv)
    assert code == 0, err
    assert "3-D" in out and all(str(p) in out for p in f.values())
    sc = load_scenario3(SCENARIO)
    r = sc.plan()
    assert r.feasible and r.path is not None
    origin = (47.3977, 8.5456, 488.0)
    want = to_geojson3([r.path], tolerance=0.05, origin=origin, obstacles=list(sc.obstacles),
                       properties={"feasible": True, "method": r.method, "scenario": sc.name})
    gj = json.loads(f["geojson"].read_text())
    assert gj == json.loads(json.dumps(want))
    assert [len(c) for c in gj["features"][0]["geometry"]["coordinates"]] == [3] * len(polyline(r.path, 0.05).points)
    assert json.loads(f["qgc"].read_text()) == to_qgc_plan(r.path, origin=origin, tolerance=0.05, speed=13.0)
    assert f["wpl"].read_text() == to_wpl(r.path, origin=origin, tolerance=0.05)
    arr = np.loadtxt(f["csv"], delimiter=",", skiprows=1)
    assert np.array_equal(arr, spatial_setpoints(r.path, 20.0, speed=13.0).as_array())  # repr floats: bitwise
    assert f["csv"].read_text().split("\n")[0].split(",")[4] == "z (m)"
    data = json.loads(f["json"].read_text())
    assert data["dimensions"] == 3 and data["control_points"] == [s.control_points.tolist() for s in r.path.segments]


def test_geojson_without_origin_is_local_xyz(capsys, tmp_path) -> None:
    p = tmp_path / "local.geojson"
    code, _, err = run(capsys, "plan", SCENARIO, "--export", "geojson", str(p), "--tolerance", "0.2")
    assert code == 0, err
    feats = json.loads(p.read_text())["features"]
    r = load_scenario3(SCENARIO).plan()
    assert np.array_equal(np.asarray(feats[0]["geometry"]["coordinates"]), polyline(r.path, 0.2).points)
    assert "z up" in feats[0]["properties"]["crs"]
    prism = [f for f in feats if f["properties"].get("shape") == "prism"][0]
    assert prism["properties"]["z_min_m"] == 0.0 and prism["properties"]["z_max_m"] == 40.0


@geo
def test_infeasible_3d_plan_writes_no_mission(capsys, tmp_path) -> None:
    blocked = tmp_path / "blocked.toml"
    text = CLIMB.read_text().replace("z_max = 40.0", "z_max = 400.0").replace("gamma_max_deg = 25.0", "gamma_max_deg = 2.0")
    blocked.write_text(text)
    m, w, g = tmp_path / "m.plan", tmp_path / "m.txt", tmp_path / "g.geojson"
    code, out, err = run(capsys, "plan", str(blocked), "--method", "direct", "--origin", "1,2",
                         "--export", "qgc", str(m), "--export", "wpl", str(w), "--export", "geojson", str(g))
    assert code == 0, err
    assert "feasible    NO" in out
    assert not m.exists() and not w.exists() and "infeasible; no mission" in err
    assert json.loads(g.read_text())["features"][0]["properties"]["feasible"] is False


def test_3d_refusals_before_planning(capsys, tmp_path, monkeypatch) -> None:
    def boom(*a, **k):
        raise AssertionError("planned before the arguments were checked")

    monkeypatch.setattr(Scenario3, "plan", boom)
    for extra, name in _bad_cases(tmp_path):
        before = _files(tmp_path)
        _assert_refused(*run(capsys, "plan", SCENARIO, *extra), name, tmp_path, before)
    before = _files(tmp_path)
    _assert_refused(*run(capsys, "plan", SCENARIO, "--export", "csv", str(tmp_path / "c.csv")), "--speed", tmp_path,
                    before)
    _assert_refused(*run(capsys, "plan", SCENARIO, "--speed", "0", "--export", "csv", str(tmp_path / "c.csv")),
                    "--speed", tmp_path, before)


def test_a_tolerance_below_the_path_floor_names_the_argument(capsys, tmp_path) -> None:
    """The floor (1e-9 of the path's length) is known after planning: still
    exit 2 naming --tolerance, and no export is written."""
    p, j = tmp_path / "x.geojson", tmp_path / "x.json"
    code, _, err = run(capsys, "plan", SCENARIO, "--export", "json", str(j), "--export", "geojson", str(p),
                       "--tolerance", "1e-15")
    assert code == 2 and "--tolerance" in err and not p.exists() and not j.exists()


@pytest.mark.parametrize("fmt", ["qgc", "wpl"])
def test_missions_need_an_origin(capsys, tmp_path, fmt: str) -> None:
    before = _files(tmp_path)
    _assert_refused(*run(capsys, "plan", SCENARIO, "--export", fmt, str(tmp_path / "m")), "--origin", tmp_path, before)
