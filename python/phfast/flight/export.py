"""Exports to files: timed setpoints as CSV, paths and obstacles as GeoJSON,
and the control-point JSON of ``phfast plan --json`` and ``swarm.json``.
The autopilot missions (QGroundControl ``.plan``, MAVLink WPL 110) are in
:mod:`phfast.flight.mission`.

Every waypoint list comes from :func:`phfast.flight.polyline.polyline` at a
chord tolerance (m): no point of the exact path is farther than the
tolerance from the written polyline, and no polyline point farther from
the path. Local coordinates are metres, x east and y north; WGS84 ones
come from :mod:`phfast.flight.geo` (pymap3d, the extra ``geo``).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping, Sequence
from typing import IO, Any, Protocol, Union

import numpy as np

from .. import args
from .._core import PHPath, PHQuintic
from ..errors import InvalidInputError
from ..geometry import Circle, Obstacle, Polygon, Rectangle
from .geo import Origin, as_origin, check_placement, local_to_wgs84
from .polyline import polyline

__all__ = [
    "CSV_UNITS",
    "MAX_CIRCLE_SIDES",
    "HasColumns",
    "write_csv",
    "to_geojson",
    "write_geojson",
    "obstacle_ring",
    "json_text",
    "write_control_points_json",
    "plan_data",
    "PLAN_UNITS",
    "control_points",
    "write_text",
    "FileLike",
]

#: Units of the setpoint columns, written into the CSV header as ``name (unit)``.
CSV_UNITS = {"vehicle": "", "t": "s", "x": "m", "y": "m", "z": "m", "heading": "rad", "climb_angle": "rad",
             "speed": "m/s", "curvature": "1/m", "torsion": "1/m", "bank": "rad", "s": "m"}
#: The most sides of the polygon drawn for a circle (its outward deviation
#: is then reported when larger than the tolerance).
MAX_CIRCLE_SIDES = 65536

FileLike = Union[str, "os.PathLike[str]", IO[str]]
PathLike = Union[PHPath, PHQuintic]


class HasColumns(Protocol):
    """Anything with ``columns() -> dict[str, ndarray]`` (equal-length 1-D
    numeric arrays), such as ``phfast.flight.timelaw.Setpoints``."""

    def columns(self) -> Mapping[str, np.ndarray]: ...


def _open_text(file: Any, name: str) -> tuple[IO[str], bool]:
    """``(stream, owned)`` for a path (opened for writing) or a text stream."""
    if isinstance(file, (str, os.PathLike)) and not isinstance(file, bool):
        return open(file, "w", newline="", encoding="utf-8"), True
    if callable(getattr(file, "write", None)):
        return file, False
    raise TypeError(f"{name} must be a file name or a text stream, got {args.describe(file)}")


def write_text(text: str, file: Any, name: str = "file") -> None:
    """Writes ``text`` to a file name (created or replaced, UTF-8) or a text stream."""
    stream, owned = _open_text(file, name)
    try:
        stream.write(text)
    finally:
        if owned:
            stream.close()


# ----------------------------------------------------------------------------
# CSV
# ----------------------------------------------------------------------------


def _csv_column(name: str, value: Any, n: int | None) -> tuple[list[str], int]:
    arr = np.asarray(value)
    if arr.ndim != 1:
        raise InvalidInputError(f"setpoints column {name!r} must be 1-D, got shape {arr.shape}")
    if n is not None and len(arr) != n:
        raise InvalidInputError(f"setpoints column {name!r} has {len(arr)} values, the others {n}")
    if arr.dtype == np.bool_ or np.issubdtype(arr.dtype, np.integer):
        return list(map(str, arr.astype(np.int64).tolist())), len(arr)
    if not np.issubdtype(arr.dtype, np.floating):
        raise TypeError(f"setpoints column {name!r} must be numeric, got dtype {arr.dtype}")
    f = arr.astype(np.float64)
    bad = np.flatnonzero(~np.isfinite(f))
    if len(bad):
        raise InvalidInputError(f"setpoints column {name!r} row {int(bad[0])} is not finite: {f[bad[0]]!r}")
    return list(map(repr, f.tolist())), len(arr)  # repr: the shortest text that reads back bitwise


def write_csv(setpoints: HasColumns, file: FileLike) -> None:
    """Writes ``setpoints.columns()`` as CSV: a header row ``name (unit)``
    (units from :data:`CSV_UNITS`; a column not listed there has none), then
    one row per sample. Floats are written with ``repr`` (they read back
    bitwise), integers as integers. A non-finite value, a column of another
    length or a non-numeric column is refused before anything is written."""
    cols_fn = getattr(setpoints, "columns", None)
    if not callable(cols_fn):
        raise TypeError(f"setpoints must have a columns() method, got {args.describe(setpoints)}")
    cols = cols_fn()
    if not isinstance(cols, Mapping) or not cols:
        raise TypeError(f"setpoints.columns() must return a non-empty dict of arrays, got {args.describe(cols)}")
    header, texts, n = [], [], None
    for name, value in cols.items():
        if not isinstance(name, str) or not name or any(c in name for c in ',"\n\r'):
            raise InvalidInputError(f"setpoints column name must be a plain non-empty string, got {name!r}")
        text, n = _csv_column(name, value, n)
        unit = CSV_UNITS.get(name, "")
        header.append(f"{name} ({unit})" if unit else name)
        texts.append(text)
    body = "\n".join(map(",".join, zip(*texts)))
    write_text(",".join(header) + "\n" + (body + "\n" if body else ""), file)


# ----------------------------------------------------------------------------
# GeoJSON
# ----------------------------------------------------------------------------


def _path_list(paths: Any, kinds: tuple[type, ...], hint: str = "") -> list[Any]:
    """``paths`` (one curve of the types ``kinds`` or a sequence of them) as
    a list; TypeError naming ``paths`` / ``paths[i]`` otherwise (``hint``
    appended to the message)."""
    names = [k.__name__ for k in kinds]
    if isinstance(paths, kinds):
        return [paths]
    if isinstance(paths, (str, bytes)) or not hasattr(paths, "__iter__"):
        raise TypeError(f"paths must be a {', a '.join(names)} or a sequence of them{hint}, got {args.describe(paths)}")
    out = list(paths)
    for i, p in enumerate(out):
        if not isinstance(p, kinds):
            raise TypeError(f"paths[{i}] must be a {' or a '.join(names)}{hint}, got {args.describe(p)}")
    return out


def _as_paths(paths: Any) -> list[PathLike]:
    return _path_list(paths, (PHPath, PHQuintic), " (spatial paths: phfast.flight.export3.to_geojson3)")


def _circle_sides(radius: float, tolerance: float) -> int:
    """Sides of the circumscribed regular polygon whose corners are at most
    ``tolerance`` (m) outside the circle: ``r (1 / cos(pi / n) - 1) <= tol``."""
    half = math.acos(1.0 / (1.0 + tolerance / radius))
    return int(min(MAX_CIRCLE_SIDES, max(8, math.ceil(math.pi / half)))) if half > 0 else MAX_CIRCLE_SIDES


def _convex_hull(pts: np.ndarray) -> np.ndarray:
    """Counter-clockwise hull (Andrew's monotone chain) of a few points."""
    p = sorted(set(map(tuple, pts.tolist())))

    def half(seq: list[tuple[float, float]]) -> list[tuple[float, float]]:
        h: list[tuple[float, float]] = []
        for q in seq:
            while len(h) >= 2 and ((h[-1][0] - h[-2][0]) * (q[1] - h[-2][1]) - (h[-1][1] - h[-2][1]) * (q[0] - h[-2][0])) <= 0:
                h.pop()
            h.append(q)
        return h

    lower, upper = half(p), half(p[::-1])
    return np.asarray(lower[:-1] + upper[:-1])


def _is_convex(v: np.ndarray) -> bool:
    d = np.roll(v, -1, axis=0) - v
    cross = d[:, 0] * np.roll(d[:, 1], -1) - d[:, 1] * np.roll(d[:, 0], -1)
    return bool(np.all(cross >= 0) or np.all(cross <= 0))


def obstacle_ring(obstacle: Obstacle, tolerance: float) -> tuple[np.ndarray, float]:
    """``(ring, outward)``: an obstacle as a counter-clockwise polygon ring
    ``(n, 2)`` (m, not closed) that contains it, and the largest distance
    (m) of the ring outside the real zone. A circle (or a rounded corner)
    is drawn as its circumscribed polygon with corners at most ``tolerance``
    outside (at most :data:`MAX_CIRCLE_SIDES` sides; ``outward`` says what
    was reached). A rounded non-convex polygon is refused (no exact outer
    polygon is built for it)."""
    tol = args.real(tolerance, "tolerance", lo=0.0, lo_open=True, unit="m")
    if isinstance(obstacle, Circle):
        r = obstacle.radius
        n = _circle_sides(r, tol)
        big = r / math.cos(math.pi / n)
        a = 2 * math.pi * (np.arange(n) + 0.5) / n
        ring = np.column_stack([obstacle.center[0] + big * np.cos(a), obstacle.center[1] + big * np.sin(a)])
        return ring, big - r
    if not isinstance(obstacle, (Rectangle, Polygon)):
        raise TypeError(f"obstacle must be a Circle, Rectangle or Polygon, got {args.describe(obstacle)}")
    base = np.asarray(obstacle.vertices if isinstance(obstacle, Polygon) else _rect_corners(obstacle), dtype=float)
    if obstacle.rounding == 0:
        return base, 0.0
    if not _is_convex(base):
        raise InvalidInputError("obstacle: a rounded non-convex polygon has no outer polygon in this export")
    r = obstacle.rounding
    n = _circle_sides(r, tol)
    big = r / math.cos(math.pi / n)
    a = 2 * math.pi * (np.arange(n) + 0.5) / n
    disk = np.column_stack([big * np.cos(a), big * np.sin(a)])
    # The Minkowski sum of two convex polygons: the hull of the vertex sums.
    return _convex_hull((base[:, None, :] + disk[None, :, :]).reshape(-1, 2)), big - r


def _rect_corners(o: Rectangle) -> np.ndarray:
    c, s = math.cos(o.angle), math.sin(o.angle)
    hw, hh = o.width / 2, o.height / 2
    local = np.array([[-hw, -hh], [hw, -hh], [hw, hh], [-hw, hh]])
    return np.column_stack([o.center[0] + local[:, 0] * c - local[:, 1] * s, o.center[1] + local[:, 0] * s + local[:, 1] * c])


def _coords(points: np.ndarray, origin: Origin | None) -> list[list[float]]:
    if origin is None:
        return points.tolist()
    g = local_to_wgs84(points, origin)
    return np.column_stack([g[:, 1], g[:, 0], g[:, 2]]).tolist()  # RFC 7946: [lon, lat, height]


def _crs_note(origin: Origin | None) -> str:
    if origin is None:
        return "local metres: x east, y north (not WGS84; give an origin for [lon, lat])"
    return (f"WGS84 [lon deg, lat deg, h m above the ellipsoid] of the local east-north plane at the origin "
            f"lat {origin.lat!r}, lon {origin.lon!r}, h {origin.alt!r} m (pymap3d ENU)")


def to_geojson(
    paths: PathLike | Sequence[PathLike],
    *,
    tolerance: float,
    origin: Origin | Sequence[float] | None = None,
    properties: Mapping[str, Any] | Sequence[Mapping[str, Any]] | None = None,
    obstacles: Sequence[Obstacle] = (),
) -> dict[str, Any]:
    """A GeoJSON FeatureCollection: one LineString Feature per path (its
    certified polyline at ``tolerance`` m) and one Polygon Feature per
    obstacle (a ring containing it, see :func:`obstacle_ring`).

    Coordinates are local metres ``[x, y]`` without ``origin``; with an
    ``origin`` ``(lat, lon[, alt])`` they are WGS84 ``[lon, lat, h]``
    (RFC 7946 order, h in m above the ellipsoid), and a path farther from
    the origin than the tolerance allows is refused (see
    :func:`phfast.flight.geo.check_placement`). A path's properties:
    ``kind`` "path", ``vehicle`` (its index), ``length_m``,
    ``max_curvature_per_m``, ``tolerance_m``, ``deviation_m`` (the certified
    bound met), ``waypoints``, ``crs`` (and ``placement_shift_m`` with an origin); ``properties`` adds keys, one dict
    for every path or one dict per path."""
    ps = _as_paths(paths)
    tol = args.real(tolerance, "tolerance", lo=0.0, lo_open=True, unit="m")
    o = None if origin is None else as_origin(origin)
    if properties is None:
        extra: list[Mapping[str, Any]] = [{} for _ in ps]
    elif isinstance(properties, Mapping):
        extra = [properties for _ in ps]
    elif isinstance(properties, Sequence) and not isinstance(properties, (str, bytes)):
        extra = list(properties)
        if len(extra) != len(ps) or not all(isinstance(e, Mapping) for e in extra):
            raise InvalidInputError(f"properties must be a dict, or one dict per path ({len(ps)}), got {args.describe(properties)}")
    else:
        raise TypeError(f"properties must be a dict or a sequence of dicts, got {args.describe(properties)}")
    obs = args.as_obstacles(obstacles)
    crs = _crs_note(o)
    features: list[dict[str, Any]] = []
    for i, (p, more) in enumerate(zip(ps, extra)):
        try:
            line = polyline(p, tol)
        except ValueError as e:
            raise InvalidInputError(f"tolerance: {e}") from None
        props: dict[str, Any] = {"kind": "path", "vehicle": i, "length_m": p.length, "max_curvature_per_m": p.max_curvature,
                                 "tolerance_m": tol, "deviation_m": line.deviation, "waypoints": len(line.points), "crs": crs}
        if o is not None:
            props["placement_shift_m"] = check_placement(line.points, tol)
        props.update(more)
        features.append({"type": "Feature", "geometry": {"type": "LineString", "coordinates": _coords(line.points, o)},
                         "properties": props})
    for j, ob in enumerate(obs):
        try:
            ring, outward = obstacle_ring(ob, tol)
        except InvalidInputError as e:
            raise InvalidInputError(f"obstacles[{j}]: {e}") from None
        closed = np.vstack([ring, ring[:1]])
        features.append({"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [_coords(closed, o)]},
                         "properties": {"kind": "obstacle", "obstacle": j, "shape": type(ob).__name__.lower(),
                                        "outward_m": outward, "crs": crs}})
    return {"type": "FeatureCollection", "features": features}


def write_geojson(paths: PathLike | Sequence[PathLike], file: FileLike, **kw: Any) -> None:
    """Writes :func:`to_geojson` (same keyword arguments) to ``file``
    (strict JSON: a non-finite property, such as the maximum curvature of a
    path with a cusp, is null)."""
    write_text(json.dumps(_finite_or_none(to_geojson(paths, **kw)), allow_nan=False) + "\n", file)


# ----------------------------------------------------------------------------
# The control-point JSON
# ----------------------------------------------------------------------------


def _finite_or_none(v: Any) -> Any:
    """JSON-safe values: NaN and infinities become null."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _finite_or_none(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_finite_or_none(x) for x in v]
    return v


def json_text(data: Mapping[str, Any]) -> str:
    """Strict JSON (NaN and infinities as null), one top-level key a line."""
    clean = _finite_or_none(dict(data))
    body = ",\n".join(f"  {json.dumps(k)}: {json.dumps(v, allow_nan=False)}" for k, v in clean.items())
    return "{\n" + body + "\n}\n"


def write_control_points_json(data: Mapping[str, Any], file: FileLike) -> None:
    """Writes :func:`json_text` of ``data`` to ``file``: the format of
    ``phfast plan --json`` (:func:`plan_data`) and ``swarm.json``."""
    write_text(json_text(data), file)


#: Units of ``phfast plan --json``.
PLAN_UNITS = {"length": "m", "bending_energy": "1/m", "max_curvature": "1/m", "min_clearance": "m",
              "waypoints": "[x m, y m, heading rad]", "control_points": "m, 6 per segment", "altitude_m": "m above home",
              "time_ms": "ms"}


def plan_data(result: Any, *, scenario: str, source: str, requested: str, seconds: float,
              altitude_m: float | None = None) -> dict[str, Any]:
    """The control-point JSON of one plan: the scenario's name and file,
    the method asked for, ``result.summary()``, the planning time (ms), the
    path's control points (:func:`control_points`), the flight altitude
    (m above home) and the units."""
    data: dict[str, Any] = {"scenario": scenario, "source": source, "requested_method": requested}
    data.update(result.summary())
    data["time_ms"] = seconds * 1e3
    data["control_points"] = control_points(result.path)
    if altitude_m is not None:
        data["altitude_m"] = altitude_m
    data["units"] = PLAN_UNITS
    return data


def control_points(path: PHPath | None) -> list[list[list[float]]]:
    """A path's segments' Bezier control points (m), ``[[x, y] x 6]`` per
    segment; ``[]`` for no path."""
    return [] if path is None else [seg.control_points.tolist() for seg in path.segments]

