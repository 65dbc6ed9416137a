"""GeoJSON of spatial paths and 3-D obstacles (``phfast.obstacles3``).

A path is one LineString of three coordinates a position (RFC 7946 allows
an altitude as the third): its certified polyline
(:func:`phfast.flight.polyline.polyline`, waypoints ``(N, 3)``) at a chord
tolerance (m). Without an origin the coordinates are local metres ``[x, y,
z]`` (x east, y north, z up); with one they are WGS84 ``[lon, lat, h]``,
the local point taken as the ENU point ``(x, y, z)`` of the origin
(pymap3d, :func:`phfast.flight.geo.local3_to_wgs84`; h in m above the
ellipsoid).

An obstacle is one Polygon: a ring containing its footprint (the solid's
projection on the ground plane) drawn at its floor ``z_min`` and the
properties ``z_min_m`` and ``z_max_m`` (m, local z): the column of that
ring between those heights contains the solid. A sphere's footprint is its
great circle and its heights ``z -+ r``; a cylinder's is its circle; a
box's its rectangle; a prism's its polygon; circles are circumscribed as in
the planar export (:func:`phfast.flight.export.obstacle_ring`, corners at
most the tolerance outside), and a ``rounding`` (m) grows the footprint by
it (the Minkowski sum with a disk) and the heights by it both ways.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from typing import Any, Union

import numpy as np

from .. import args
from .._core import SpatialPHPath, SpatialPHQuintic
from ..errors import InvalidInputError
from ..geometry import Circle, Obstacle, Polygon, Rectangle
from ..obstacles3 import Box, Cylinder, Obstacle3, Prism, Sphere
from .export import FileLike, _finite_or_none, _path_list, obstacle_ring, write_text
from .geo import Origin, as_origin, check_placement, local3_to_wgs84
from .polyline import polyline

__all__ = ["SpatialPathLike", "footprint", "obstacle3_ring", "to_geojson3", "write_geojson3"]

SpatialPathLike = Union[SpatialPHPath, SpatialPHQuintic]


def footprint(obstacle: Obstacle3) -> tuple[Obstacle, float, float]:
    """``(shape, z_min, z_max)``: the planar obstacle (m) whose column
    between the heights ``z_min`` < ``z_max`` (m) contains ``obstacle``
    (module docstring)."""
    if isinstance(obstacle, Sphere):
        cx, cy, cz = obstacle.center
        r = obstacle.radius
        return Circle((cx, cy), r), cz - r, cz + r
    if isinstance(obstacle, Cylinder):
        g = obstacle.rounding
        return Circle(obstacle.center, obstacle.radius + g), obstacle.z_min - g, obstacle.z_max + g
    if isinstance(obstacle, Prism):
        g = obstacle.rounding
        return Polygon(obstacle.vertices, g), obstacle.z_min - g, obstacle.z_max + g
    if isinstance(obstacle, Box):
        (cx, cy, cz), (sx, sy, sz), g = obstacle.center, obstacle.size, obstacle.rounding
        return Rectangle((cx, cy), sx, sy, obstacle.yaw, g), cz - sz / 2 - g, cz + sz / 2 + g
    raise TypeError(f"obstacle must be a Sphere, Cylinder, Prism or Box, got {args.describe(obstacle)}")


def obstacle3_ring(obstacle: Obstacle3, tolerance: float) -> tuple[np.ndarray, float, float, float]:
    """``(ring, outward, z_min, z_max)``: the footprint's counter-clockwise
    ring ``(n, 2)`` (m, not closed) containing it, the ring's largest
    distance (m) outside the footprint, and the heights (m)."""
    shape, lo, hi = footprint(obstacle)
    ring, outward = obstacle_ring(shape, tolerance)
    return ring, outward, lo, hi


def _as_paths3(paths: Any) -> list[SpatialPathLike]:
    return _path_list(paths, (SpatialPHPath, SpatialPHQuintic))


def _as_obstacles3(obstacles: Any) -> list[Obstacle3]:
    if isinstance(obstacles, (str, bytes)) or not hasattr(obstacles, "__iter__"):
        raise TypeError(f"obstacles must be a sequence of 3-D obstacles, got {args.describe(obstacles)}")
    out = list(obstacles)
    for j, o in enumerate(out):
        if not isinstance(o, (Sphere, Cylinder, Prism, Box)):
            raise TypeError(f"obstacles[{j}] must be a Sphere, Cylinder, Prism or Box, got {args.describe(o)}")
    return out


def _coords3(points: np.ndarray, origin: Origin | None) -> list[list[float]]:
    if origin is None:
        return np.asarray(points, dtype=float).tolist()
    g = local3_to_wgs84(points, origin)
    return np.column_stack([g[:, 1], g[:, 0], g[:, 2]]).tolist()  # RFC 7946: [lon, lat, height]


def _crs_note3(origin: Origin | None) -> str:
    if origin is None:
        return "local metres: x east, y north, z up (not WGS84; give an origin for [lon, lat, h])"
    return (f"WGS84 [lon deg, lat deg, h m above the ellipsoid] of the local ENU point (x east, y north, z up) "
            f"about the origin lat {origin.lat!r}, lon {origin.lon!r}, h {origin.alt!r} m (pymap3d)")


def _extra(properties: Any, n: int) -> list[Mapping[str, Any]]:
    if properties is None:
        return [{} for _ in range(n)]
    if isinstance(properties, Mapping):
        return [properties for _ in range(n)]
    if isinstance(properties, Sequence) and not isinstance(properties, (str, bytes)):
        extra = list(properties)
        if len(extra) != n or not all(isinstance(e, Mapping) for e in extra):
            raise InvalidInputError(f"properties must be a dict, or one dict per path ({n}), got {args.describe(properties)}")
        return extra
    raise TypeError(f"properties must be a dict or a sequence of dicts, got {args.describe(properties)}")


def to_geojson3(
    paths: SpatialPathLike | Sequence[SpatialPathLike],
    *,
    tolerance: float,
    origin: Origin | Sequence[float] | None = None,
    properties: Mapping[str, Any] | Sequence[Mapping[str, Any]] | None = None,
    obstacles: Sequence[Obstacle3] = (),
) -> dict[str, Any]:
    """A GeoJSON FeatureCollection of spatial paths (LineStrings ``[x, y,
    z]`` m, or ``[lon, lat, h]`` with ``origin`` ``(lat, lon[, alt])``) and
    3-D obstacles (Polygons at their floor, module docstring). A path's
    properties: ``kind`` "path", ``vehicle``, ``length_m``,
    ``max_curvature_per_m``, ``max_torsion_per_m``, ``tolerance_m``,
    ``deviation_m`` (the certified bound met), ``waypoints``, ``crs`` (and
    ``placement_shift_m`` with an origin: a path whose horizontal placement
    on the Earth moves it by more than the tolerance is refused naming
    ``origin``); an obstacle's: ``kind`` "obstacle", ``obstacle``,
    ``shape``, ``outward_m``, ``z_min_m``, ``z_max_m``, ``crs``.
    ``properties`` adds keys to the paths', one dict for all or one per
    path."""
    ps = _as_paths3(paths)
    tol = args.real(tolerance, "tolerance", lo=0.0, lo_open=True, unit="m")
    o = None if origin is None else as_origin(origin)
    extra = _extra(properties, len(ps))
    obs = _as_obstacles3(obstacles)
    crs = _crs_note3(o)
    features: list[dict[str, Any]] = []
    for i, (p, more) in enumerate(zip(ps, extra)):
        try:
            line = polyline(p, tol)
        except ValueError as e:
            raise InvalidInputError(f"tolerance: {e}") from None
        props: dict[str, Any] = {"kind": "path", "vehicle": i, "length_m": p.length,
                                 "max_curvature_per_m": p.max_curvature, "max_torsion_per_m": p.max_torsion,
                                 "tolerance_m": tol, "deviation_m": line.deviation, "waypoints": len(line.points),
                                 "crs": crs}
        if o is not None:
            props["placement_shift_m"] = check_placement(line.points[:, :2], tol)
        props.update(more)
        features.append({"type": "Feature", "geometry": {"type": "LineString", "coordinates": _coords3(line.points, o)},
                         "properties": props})
    for j, ob in enumerate(obs):
        try:
            ring, outward, lo, hi = obstacle3_ring(ob, tol)
        except InvalidInputError as e:
            raise InvalidInputError(f"obstacles[{j}]: {e}") from None
        closed = np.vstack([ring, ring[:1]])
        at_floor = np.column_stack([closed, np.full(len(closed), lo)])
        features.append({"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [_coords3(at_floor, o)]},
                         "properties": {"kind": "obstacle", "obstacle": j, "shape": type(ob).__name__.lower(),
                                        "outward_m": outward, "z_min_m": lo, "z_max_m": hi, "crs": crs}})
    return {"type": "FeatureCollection", "features": features}


def write_geojson3(paths: SpatialPathLike | Sequence[SpatialPathLike], file: FileLike, **kw: Any) -> None:
    """Writes :func:`to_geojson3` (same keyword arguments) to ``file``
    (strict JSON: a non-finite property is null)."""
    write_text(json.dumps(_finite_or_none(to_geojson3(paths, **kw)), allow_nan=False) + "\n", file)
