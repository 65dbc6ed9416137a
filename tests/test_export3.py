"""The 3-D exports (phfast.flight.export3, the spatial missions of
phfast.flight.mission, CSV of spatial setpoints) read back with other
parsers (csv, json, shapely, pymavlink, the strict WPL reader of
test_export) and checked against independent computations: the ENU ->
geodetic closed form of test_export, the obstacles' own bounds and point
queries, finite differences of the exact path."""

from __future__ import annotations

import csv
import io
import json
import math

import numpy as np
import pytest
import shapely

from flight3_ref import pose3, spatial_paths
from phfast import Box, Cylinder, Prism, Sphere
from phfast._core import PHQuintic, Pose, SpatialPHPath, SpatialPHQuintic
from phfast.errors import InvalidInputError
from phfast.flight import polyline, spatial_setpoints
from phfast.flight.export import CSV_UNITS, to_geojson, write_csv
from phfast.flight.export3 import footprint, obstacle3_ring, to_geojson3, write_geojson3
from phfast.flight.mission import to_qgc_plan, to_wpl, write_wpl
from test_export import ORIGIN, _ref_enu_to_geodetic, _strict, _strict_wpl

try:
    import pymap3d
except ImportError:
    pymap3d = None
geo = pytest.mark.skipif(pymap3d is None, reason="the geo extra (pip install 'phfast[geo]') is not installed")

PATHS = spatial_paths()
OBSTACLES = (
    Sphere((95.0, -20.0, 30.0), 6.0),
    Cylinder((10.0, 40.0), 3.0, 5.0, 25.0),
    Cylinder((-10.0, 40.0), 3.0, 5.0, 25.0, rounding=1.5),
    Prism([(50, -60), (70, -60), (70, 60), (50, 60)], 0.0, 40.0),
    Prism([(0, 0), (10, 0), (10, 10), (5, 4), (0, 10)], 2.0, 12.0),  # not convex
    Box((30.0, -30.0, 15.0), (8.0, 4.0, 6.0), 0.4),
    Box((30.0, 30.0, 15.0), (8.0, 4.0, 6.0), -0.3, rounding=2.0),
)


def test_csv_of_spatial_setpoints_reads_back_bitwise(tmp_path) -> None:
    sp = spatial_setpoints(PATHS["climb_over"], 10.0, speed=13.0)
    f = tmp_path / "s.csv"
    write_csv(sp, f)
    rows = list(csv.reader(io.StringIO(f.read_text())))
    want = ["vehicle", "t (s)", "x (m)", "y (m)", "z (m)", "heading (rad)", "climb_angle (rad)", "speed (m/s)",
            "curvature (1/m)", "torsion (1/m)", "s (m)"]
    assert rows[0] == want and len(rows) == len(sp) + 1
    cols = sp.columns()
    for j, name in enumerate(cols):
        assert CSV_UNITS[name] == (want[j].split("(")[1][:-1] if "(" in want[j] else "")
        got = [int(r[j]) for r in rows[1:]] if name == "vehicle" else [float(r[j]) for r in rows[1:]]
        np.testing.assert_array_equal(np.asarray(got), cols[name])  # bitwise: repr reads back exactly
    assert np.ptp(cols["z"]) > 5.0 and np.max(np.abs(cols["climb_angle"])) > 0.05


def test_geojson3_local_coordinates_are_the_polyline() -> None:
    path = PATHS["climb_over"]
    fc = _strict(json.dumps(to_geojson3([path, PATHS["tight"]], tolerance=0.05, properties=[{"a": 1}, {"a": 2}],
                                        obstacles=OBSTACLES)))
    feats = fc["features"]
    assert fc["type"] == "FeatureCollection" and len(feats) == 2 + len(OBSTACLES)
    for i, p in enumerate((path, PATHS["tight"])):
        f = feats[i]
        pl = polyline(p, 0.05)
        assert f["geometry"]["type"] == "LineString"
        assert np.array_equal(np.array(f["geometry"]["coordinates"]), pl.points)
        props = f["properties"]
        assert props["kind"] == "path" and props["vehicle"] == i and props["a"] == i + 1
        assert props["length_m"] == p.length and props["max_torsion_per_m"] == p.max_torsion
        assert props["deviation_m"] == pl.deviation <= 0.05 and props["waypoints"] == len(pl.points)
        assert "z up" in props["crs"] and "placement_shift_m" not in props
    # the local LineString is what shapely reads, in 3-D
    line = shapely.geometry.shape(feats[0]["geometry"])
    assert line.has_z and np.array_equal(np.asarray(line.coords), polyline(path, 0.05).points)


@pytest.mark.parametrize("j", range(len(OBSTACLES)))
def test_obstacle_columns_contain_the_solids(j: int) -> None:
    """Every point the obstacle contains (its own query, on a grid over its
    bounds) is inside the written ring (shapely) and between z_min and
    z_max; the heights are the obstacle's own bounds; the ring is at most
    ``outward`` outside the footprint."""
    ob, tol = OBSTACLES[j], 0.05
    ring, outward, lo, hi = obstacle3_ring(ob, tol)
    b = ob.bounds
    assert lo == pytest.approx(b[2], abs=1e-9) and hi == pytest.approx(b[5], abs=1e-9)
    assert 0.0 <= outward <= tol
    rng = np.random.default_rng(j)
    pts = rng.uniform(np.array(b[:3]) - 0.5, np.array(b[3:]) + 0.5, size=(4000, 3))
    inside = np.array([ob.contains(p) for p in pts])
    assert inside.sum() > 100
    poly = shapely.Polygon(ring)
    assert poly.is_valid and shapely.contains_xy(poly.buffer(1e-9), pts[inside, 0], pts[inside, 1]).all()
    assert np.all((pts[inside, 2] >= lo) & (pts[inside, 2] <= hi))
    # Not too large: every ring vertex within tolerance + its outward of the solid's footprint (seen from above:
    # the solid's distance at the height of its widest section).
    mid = 0.5 * (lo + hi) if not isinstance(ob, Sphere) else ob.center[2]
    widest = np.array([ob.distance_to((x, y, mid)) for x, y in ring])
    assert np.max(widest) <= outward + 1e-9


def test_geojson3_obstacle_features() -> None:
    fc = to_geojson3(PATHS["climb_over"], tolerance=0.05, obstacles=OBSTACLES)
    for j, (ob, f) in enumerate(zip(OBSTACLES, fc["features"][1:])):
        ring, outward, lo, hi = obstacle3_ring(ob, 0.05)
        coords = np.array(f["geometry"]["coordinates"][0])
        assert f["geometry"]["type"] == "Polygon" and coords.shape[1] == 3
        assert np.array_equal(coords[:-1, :2], ring) and np.array_equal(coords[0], coords[-1])
        assert np.all(coords[:, 2] == lo)
        p = f["properties"]
        assert (p["kind"], p["obstacle"], p["shape"]) == ("obstacle", j, type(ob).__name__.lower())
        assert (p["z_min_m"], p["z_max_m"], p["outward_m"]) == (lo, hi, outward)
    shape, lo, hi = footprint(OBSTACLES[0])
    assert shape.radius == 6.0 and (lo, hi) == (24.0, 36.0)


@geo
@pytest.mark.parametrize("origin", [ORIGIN, (-33.9, 151.2, 20.0), (0.0, 179.9999, 0.0)])
def test_geojson3_wgs84_round_trip_and_independent_formula(origin, tmp_path) -> None:
    from phfast.flight.geo import wgs84_to_local

    path = PATHS["climb_over"]
    f = tmp_path / "p.geojson"
    write_geojson3(path, f, tolerance=0.05, origin=origin, obstacles=OBSTACLES[:2])
    fc = _strict(f.read_text())
    pl = polyline(path, 0.05)
    c = np.array(fc["features"][0]["geometry"]["coordinates"])  # [lon, lat, h]
    back = wgs84_to_local(c[:, 1], c[:, 0], c[:, 2], origin)  # pymap3d back: the path's own z is Up
    assert np.max(np.abs(back - pl.points)) <= 1e-6
    lat, lon, h = _ref_enu_to_geodetic(pl.points[:, 0], pl.points[:, 1], pl.points[:, 2], *origin)
    np.testing.assert_allclose(c[:, 1], lat, atol=1e-10)
    assert np.max(np.abs((c[:, 0] - lon + 180) % 360 - 180)) <= 1e-10
    np.testing.assert_allclose(c[:, 2], h, atol=1e-6)
    assert np.ptp(c[:, 2]) > 5.0  # the altitude is the path's, not a constant
    props = fc["features"][0]["properties"]
    assert props["placement_shift_m"] <= 0.05 and "ENU" in props["crs"]
    ob = np.array(fc["features"][1]["geometry"]["coordinates"][0])
    ob_back = wgs84_to_local(ob[:, 1], ob[:, 0], ob[:, 2], origin)
    assert np.max(np.abs(ob_back[:, 2] - 24.0)) <= 1e-6  # the sphere's ring at its floor


def test_geojson_refusals_name_the_argument() -> None:
    path = PATHS["climb_over"]
    with pytest.raises(TypeError, match="to_geojson3"):
        to_geojson(path, tolerance=0.1)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="paths"):
        to_geojson3(PHQuintic.from_poses(Pose(0, 0, 0), Pose(10, 0, 0)), tolerance=0.1)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match=r"obstacles\[0\]"):
        to_geojson3(path, tolerance=0.1, obstacles=["sphere"])  # type: ignore[list-item]
    for bad in (0.0, -1.0, math.nan):
        with pytest.raises(ValueError, match="tolerance"):
            to_geojson3(path, tolerance=bad)
    with pytest.raises(ValueError, match="tolerance"):
        to_geojson3(path, tolerance=1e-12)
    with pytest.raises(ValueError, match="origin"):
        to_geojson3(path, tolerance=0.1, origin=(91.0, 0.0))
    with pytest.raises(InvalidInputError, match="properties"):
        to_geojson3(path, tolerance=0.1, properties=[{}, {}])
    rounded = Prism([(0, 0), (10, 0), (10, 10), (5, 4), (0, 10)], 2.0, 12.0, rounding=1.0)
    with pytest.raises(InvalidInputError, match=r"obstacles\[0\]"):
        to_geojson3(path, tolerance=0.1, obstacles=[rounded])


# ---------------------------------------------------------------------------
# Missions
# ---------------------------------------------------------------------------
def _yaw_fd(path: SpatialPHPath, s: np.ndarray) -> np.ndarray:
    """Compass yaw (deg) of the horizontal direction by second-order forward
    differences of the exact points (one-sided: a G1 join's curvature jump
    would make a central difference first-order there)."""
    h = 1e-6 * path.length
    d = 4 * path.point_at_length(s + h) - 3 * path.point_at_length(s) - path.point_at_length(s + 2 * h)
    return np.mod(90.0 - np.degrees(np.arctan2(d[:, 1], d[:, 0])), 360.0)


def _angle_close(a: np.ndarray, b: np.ndarray, tol: float) -> None:
    assert np.max(np.abs((a - b + 180) % 360 - 180)) <= tol


@geo
@pytest.mark.parametrize("name", ["climb_over", "tight", "many"])
def test_spatial_qgc_plan_field_by_field(name: str) -> None:
    path, tol = PATHS[name], 0.1
    if name == "tight":  # above home everywhere
        path = SpatialPHPath.through_poses([pose3(0, 0, 20, 0, 0), pose3(20, 10, 25, 90, 20), pose3(0, 25, 30, 180, 0)])
    data = _strict(json.dumps(to_qgc_plan(path, origin=ORIGIN, tolerance=tol, speed=14.0, accept_radius=2.0)))
    assert data["fileType"] == "Plan" and data["version"] == 1 and data["groundStation"] == "phfast"
    m = data["mission"]
    assert m["version"] == 2 and m["plannedHomePosition"] == list(ORIGIN) and m["cruiseSpeed"] == 14.0
    assert m["globalPlanAltitudeMode"] == 1
    pl = polyline(path, tol)
    items = m["items"]
    assert len(items) == len(pl.points)
    for k, it in enumerate(items):
        assert it["type"] == "SimpleItem" and it["command"] == 16 and it["frame"] == 3 and it["doJumpId"] == k + 1
        assert it["autoContinue"] is True and it["AltitudeMode"] == 1 and len(it["params"]) == 7
        assert it["params"][:3] == [0.0, 2.0, 0.0]
        assert it["Altitude"] == it["params"][6] == pl.points[k, 2]  # the path's own z at the vertex
    params = np.array([it["params"] for it in items])
    lat, lon, _ = _ref_enu_to_geodetic(pl.points[:, 0], pl.points[:, 1], np.zeros(len(pl.points)), *ORIGIN)
    np.testing.assert_allclose(params[:, 4], lat, atol=1e-11)
    np.testing.assert_allclose(params[:, 5], lon, atol=1e-11)
    _angle_close(params[1:-1, 3], _yaw_fd(path, pl.s[1:-1]), 1e-4)
    _angle_close(params[[0, -1], 3], np.mod(90.0 - np.degrees([path.start.heading, path.end.heading]), 360.0), 1e-9)


@geo
def test_a_flat_spatial_path_is_the_planar_mission() -> None:
    """Planar data at z = 60 m: the spatial curve is the planar default
    curve, so its mission is the planar one at altitude_m = 60 (to rounding)."""
    q3 = SpatialPHQuintic.from_poses(pose3(14, 6, 60, 60, 0), pose3(17, 40, 60, 60, 0))
    q2 = PHQuintic.from_poses(Pose.from_degrees(14, 6, 60), Pose.from_degrees(17, 40, 60))
    a = to_qgc_plan(q3, origin=ORIGIN, tolerance=0.01)["mission"]["items"]
    b = to_qgc_plan(q2, origin=ORIGIN, altitude_m=60.0, tolerance=0.01)["mission"]["items"]
    assert len(a) == len(b)
    pa, pb = np.array([i["params"] for i in a]), np.array([i["params"] for i in b])
    np.testing.assert_allclose(pa[:, 4:6], pb[:, 4:6], atol=1e-12)
    np.testing.assert_allclose(pa[:, 6], 60.0, atol=1e-12)
    _angle_close(pa[:, 3], pb[:, 3], 1e-9)


@geo
@pytest.mark.parametrize("name", ["climb_over", "many"])
def test_spatial_wpl_read_back_strictly_and_by_pymavlink(tmp_path, name: str) -> None:
    mavwp = pytest.importorskip("pymavlink.mavwp", reason="pymavlink (the test extra) is not installed")
    path, tol = PATHS[name], 0.1
    f = tmp_path / "m.waypoints"
    write_wpl(path, f, origin=ORIGIN, tolerance=tol)
    rows = _strict_wpl(f.read_text())
    pl = polyline(path, tol)
    assert len(rows) == len(pl.points) + 1
    assert rows[0] == (0, 1, 0, 16, 0.0, 0.0, 0.0, 0.0, *ORIGIN, 1)
    plan = to_qgc_plan(path, origin=ORIGIN, tolerance=tol)["mission"]["items"]
    for k, (row, it) in enumerate(zip(rows[1:], plan)):
        assert row[1:4] == (0, 3, 16) and row[11] == 1
        assert list(row[4:11]) == it["params"]  # the same numbers as the .plan, bitwise
        assert row[10] == pl.points[k, 2]
    loader = mavwp.MAVWPLoader()
    assert loader.load(str(f)) == len(rows)
    for k, row in enumerate(rows):
        w = loader.wp(k)
        assert (w.seq, w.current, w.frame, w.command, w.autocontinue) == (row[0], row[1], row[2], row[3], row[11])
        assert (w.param1, w.param2, w.param3, w.param4, w.x, w.y, w.z) == row[4:11]
    assert to_wpl(path, origin=ORIGIN, tolerance=tol) == f.read_text()


@geo
def test_spatial_mission_refusals_name_the_argument() -> None:
    path = PATHS["climb_over"]
    with pytest.raises(InvalidInputError, match="altitude_m"):
        to_qgc_plan(path, origin=ORIGIN, altitude_m=50.0, tolerance=0.1)
    with pytest.raises(InvalidInputError, match="altitude_m"):
        to_wpl(PHQuintic.from_poses(Pose(0, 0, 0), Pose(10, 0, 0)), origin=ORIGIN, tolerance=0.1)
    low = SpatialPHPath([SpatialPHQuintic.from_poses(pose3(0, 0, 5, 0, 0), pose3(100, 0, -5, 0, 0))])
    for fn in (to_qgc_plan, to_wpl):
        with pytest.raises(InvalidInputError, match="path: waypoint"):
            fn(low, origin=ORIGIN, tolerance=0.1)
        with pytest.raises(ValueError, match="tolerance"):
            fn(path, origin=ORIGIN, tolerance=1e-12)
        with pytest.raises(ValueError, match="origin"):
            fn(path, origin=(0.0, 181.0), tolerance=0.1)
        with pytest.raises(ValueError, match="accept_radius"):
            fn(path, origin=ORIGIN, tolerance=0.1, accept_radius=-1.0)
    far = SpatialPHPath([SpatialPHQuintic.from_poses(pose3(0, 0, 100, 0, 0), pose3(1e5, 0, 100, 0, 0))])
    with pytest.raises(InvalidInputError, match="origin"):
        to_wpl(far, origin=ORIGIN, tolerance=0.1)
