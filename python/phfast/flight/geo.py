"""Local east-north metres <-> WGS84, about a given origin.

phfast plans in a local plane: ``x`` east and ``y`` north, in metres (a
heading of 0 rad points east, counter-clockwise positive). The exports to
GIS and autopilot files place that plane on the Earth as the local
east-north-up (ENU) tangent frame at an origin ``(lat, lon[, alt])``
(degrees, degrees, metres above the WGS84 ellipsoid, default 0): a local
point ``(x, y)`` is the ENU point ``(x, y, 0)``, converted with pymap3d's
``enu2geodetic`` (and back with ``geodetic2enu``) on the WGS84 ellipsoid.
The tangent plane rises above the ellipsoid away from the origin (by about
``d^2 / 2R``: 0.08 m at 1 km, 7.8 m at 10 km); the conversion returns that
ellipsoidal height so that the round trip is exact.

Placing the plane on the Earth moves a point at distance ``d`` from the
origin by about ``d^3 / (3 R^2)`` along the ground (the tangent-plane
distance ``d`` against the ground distance ``R atan(d / R)``; 8 mm at 10 km,
0.22 m at 30 km, 8 m at 100 km): :func:`placement_shift` states it, and
the exports refuse a path whose shift exceeds their tolerance.

pymap3d is the optional extra ``geo`` (``pip install "phfast[geo]"``),
imported only when a conversion runs.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np

from .. import args
from ..args import DEFAULT_ALTITUDE, MAX_ALTITUDE, as_altitude
from ..errors import InvalidInputError

__all__ = [
    "GEO_HINT",
    "DEFAULT_ALTITUDE",
    "MAX_ALTITUDE",
    "Origin",
    "as_origin",
    "parse_origin",
    "as_altitude",
    "local_to_wgs84",
    "local3_to_wgs84",
    "wgs84_to_local",
    "heading_to_yaw_deg",
    "placement_shift",
    "check_placement",
    "EARTH_RADIUS",
]

GEO_HINT = 'pip install "phfast[geo]"'

#: The largest magnitude (m) of an origin's altitude above the ellipsoid.
MAX_ORIGIN_ALT = 100_000.0


#: The mean Earth radius (m) of :func:`placement_shift`'s estimate.
EARTH_RADIUS = 6_371_008.8


class Origin(NamedTuple):
    """Where the local plane's (0, 0) is: latitude and longitude (degrees,
    WGS84) and the altitude (m above the WGS84 ellipsoid)."""

    lat: float
    lon: float
    alt: float = 0.0


def as_origin(value: Any, name: str = "origin") -> Origin:
    """An :class:`Origin` from an Origin or a ``(lat, lon)`` / ``(lat, lon,
    alt)`` sequence: lat in [-90, 90] degrees, lon in [-180, 180] degrees,
    alt finite within +-1e5 m; anything else raises TypeError or
    InvalidInputError naming ``name``."""
    if isinstance(value, (str, bytes)) or value is None or not hasattr(value, "__len__"):
        raise TypeError(f"{name} must be (lat, lon) or (lat, lon, alt) in degrees, degrees, m, got {args.describe(value)}")
    n = len(value)
    if n not in (2, 3):
        raise InvalidInputError(f"{name} must be (lat, lon) or (lat, lon, alt), got {n} values: {args.describe(value)}")
    lat = args.real(value[0], f"{name} latitude", lo=-90.0, hi=90.0, unit="deg")
    lon = args.real(value[1], f"{name} longitude", lo=-180.0, hi=180.0, unit="deg")
    alt = args.real(value[2], f"{name} altitude", lo=-MAX_ORIGIN_ALT, hi=MAX_ORIGIN_ALT, unit="m") if n == 3 else 0.0
    return Origin(lat, lon, alt)


def parse_origin(text: str, name: str = "--origin") -> Origin:
    """An origin from ``"LAT,LON"`` or ``"LAT,LON,ALT"`` (degrees, degrees,
    m); a bad text raises InvalidInputError naming ``name``."""
    if not isinstance(text, str):
        raise TypeError(f"{name} must be a string LAT,LON[,ALT], got {args.describe(text)}")
    parts = [p.strip() for p in text.split(",")]
    if len(parts) not in (2, 3):
        raise InvalidInputError(f"{name} must be LAT,LON or LAT,LON,ALT (degrees, degrees, m), got {text!r}")
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise InvalidInputError(f"{name} must be LAT,LON or LAT,LON,ALT of numbers, got {text!r}") from None
    try:
        return as_origin(values, name)
    except InvalidInputError as e:
        raise InvalidInputError(f"{e} (from {text!r})") from None


def _pymap3d() -> Any:
    try:
        import pymap3d
    except ImportError:
        raise ImportError(f"WGS84 coordinates need pymap3d, the extra 'geo': {GEO_HINT}") from None
    return pymap3d


def _local_points(points: Any, name: str, dim: int = 2) -> np.ndarray:
    pts = args.as_real_array(points, name, (None, dim))
    if pts.size and not float(np.max(np.abs(pts))) <= args.MAX_COORD:
        raise InvalidInputError(f"{name}: coordinates must be within +-{args.MAX_COORD:g} m")
    return pts


def local_to_wgs84(points: Any, origin: Origin | Sequence[float]) -> np.ndarray:
    """``(N, 3)`` ``[lat deg, lon deg, h m]``: the local points ``(N, 2)``
    (x east, y north, m) as the ENU points ``(x, y, 0)`` of ``origin``; ``h``
    is the ellipsoidal height (m) of the tangent-plane point."""
    o = as_origin(origin)
    pts = _local_points(points, "points")
    pm = _pymap3d()
    lat, lon, h = pm.enu2geodetic(pts[:, 0], pts[:, 1], np.zeros(len(pts)), o.lat, o.lon, o.alt, deg=True)
    out = np.column_stack([np.asarray(lat, float), np.asarray(lon, float), np.asarray(h, float)])
    # Longitudes in [-180, 180] (the conversion may return a value a hair past).
    out[:, 1] = (out[:, 1] + 180.0) % 360.0 - 180.0
    if not np.all(np.isfinite(out)):  # pragma: no cover - the inputs are bounded
        raise InvalidInputError("points: the WGS84 conversion is not finite (points too far from the origin?)")
    return out


def local3_to_wgs84(points: Any, origin: Origin | Sequence[float]) -> np.ndarray:
    """``(N, 3)`` ``[lat deg, lon deg, h m]``: the local points ``(N, 3)``
    (x east, y north, z up, m) as the ENU points ``(x, y, z)`` of
    ``origin`` (pymap3d ``enu2geodetic``); ``h`` is the ellipsoidal height
    (m). :func:`wgs84_to_local` is the inverse (its ``up`` is z)."""
    o = as_origin(origin)
    pts = _local_points(points, "points", 3)
    pm = _pymap3d()
    lat, lon, h = pm.enu2geodetic(pts[:, 0], pts[:, 1], pts[:, 2], o.lat, o.lon, o.alt, deg=True)
    out = np.column_stack([np.asarray(lat, float), np.asarray(lon, float), np.asarray(h, float)])
    out[:, 1] = (out[:, 1] + 180.0) % 360.0 - 180.0
    if not np.all(np.isfinite(out)):  # pragma: no cover - the inputs are bounded
        raise InvalidInputError("points: the WGS84 conversion is not finite (points too far from the origin?)")
    return out


def _vector(value: Any, name: str) -> np.ndarray:
    """A real number or a 1-D real array as a float64 vector, finite."""
    if np.ndim(value) == 0:
        return np.asarray([args.real(value, name)])
    return args.as_real_array(value, name, (None,))


def wgs84_to_local(lat: Any, lon: Any, h: Any, origin: Origin | Sequence[float]) -> np.ndarray:
    """``(N, 3)`` ``[x east m, y north m, up m]`` of WGS84 points (degrees,
    degrees, m above the ellipsoid) in the ENU frame of ``origin``: the
    inverse of :func:`local_to_wgs84` (``up`` is 0 for its points)."""
    o = as_origin(origin)
    la, lo, hh = _vector(lat, "lat"), _vector(lon, "lon"), _vector(h, "h")
    if not (len(la) == len(lo) == len(hh)):
        raise InvalidInputError(f"lat, lon and h must have one length, got {len(la)}, {len(lo)}, {len(hh)}")
    if np.any(np.abs(la) > 90.0):
        raise InvalidInputError("lat must be in [-90, 90] degrees")
    e, n, u = _pymap3d().geodetic2enu(la, lo, hh, o.lat, o.lon, o.alt, deg=True)
    return np.column_stack([np.asarray(e, float), np.asarray(n, float), np.asarray(u, float)])


def heading_to_yaw_deg(heading: Any) -> np.ndarray:
    """Compass yaw (degrees clockwise from north, in [0, 360)) of local
    headings (rad, counter-clockwise from east)."""
    h = np.asarray(heading, dtype=float)
    yaw = np.mod(90.0 - np.degrees(h), 360.0)
    return np.where(yaw >= 360.0, 0.0, yaw)  # a rounding of -0 to 360



def placement_shift(points: Any) -> float:
    """The largest ground shift (m) of local points ``(N, 2)`` (m) placed on
    the Earth as the tangent plane at the origin: ``d - R atan(d / R)`` at
    the farthest point, ``d`` its distance from the origin, ``R``
    :data:`EARTH_RADIUS` (a spherical estimate: the ellipsoid's radii differ
    from R by under 0.7 %)."""
    pts = _local_points(points, "points")
    if not len(pts):
        return 0.0
    d = float(np.max(np.hypot(pts[:, 0], pts[:, 1])))
    x = d / EARTH_RADIUS
    if x < 1e-3:  # the series: no cancellation
        return d * (x * x / 3 - x**4 / 5)
    return d - EARTH_RADIUS * float(np.arctan(x))


def check_placement(points: Any, tolerance: float) -> float:
    """:func:`placement_shift` of ``points``, refused (InvalidInputError
    naming ``origin``) when larger than ``tolerance`` (m): the written
    positions would then be farther from the planned ones than the
    exports promise."""
    shift = placement_shift(points)
    if shift > tolerance:
        far = float(np.max(np.hypot(*np.asarray(points, float).T)))
        raise InvalidInputError(
            f"origin: the path reaches {far:.6g} m from the origin, where placing the local plane on the Earth "
            f"moves points by {shift:.3g} m, more than the tolerance {tolerance:g} m: put the origin nearer the "
            "path or raise the tolerance")
    return shift
