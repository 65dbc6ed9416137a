"""Autopilot missions of a path: QGroundControl ``.plan`` JSON and the
MAVLink plain-text mission "QGC WPL 110".

A mission is the path's certified polyline (:func:`phfast.flight.polyline.polyline`
at ``tolerance`` m: the exact path and the legs between the waypoints are
never farther apart than that), placed on WGS84 at ``origin`` (see
:mod:`phfast.flight.geo`; the home position), one MAV_CMD_NAV_WAYPOINT (16)
item per waypoint in frame MAV_FRAME_GLOBAL_RELATIVE_ALT (3) at
``altitude_m`` (m above home). Item parameters: hold 0 s, acceptance radius
``accept_radius`` (m; 0: the autopilot's default), pass radius 0 (through
the waypoint), yaw the path's heading there as a compass angle (degrees
clockwise from north), latitude, longitude (degrees), altitude (m).

A spatial path (``SpatialPHPath``, ``SpatialPHQuintic``) flies its own
altitude: each waypoint's altitude is the path's ``z`` (m above home, the
same frame 3) at that polyline vertex, and ``altitude_m`` is not given.
Its latitude and longitude are those of the vertex's ground point ``(x,
y)`` placed as for a planar path (the ENU point ``(x, y, 0)``), so a path
flown at a constant ``z = h`` is the planar mission at ``altitude_m = h``;
its yaw is the compass angle of the tangent's horizontal part.

The home altitude written (``plannedHomePosition``, WPL item 0) is the
origin's ``alt`` as given (an autopilot reads it as metres above mean sea
level); it does not enter the waypoints' relative altitudes.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import Any

import numpy as np

from .. import args
from .._core import PHPath, PHQuintic, SpatialPHPath, SpatialPHQuintic
from ..errors import InvalidInputError
from .export import FileLike, write_text
from .geo import MAX_ALTITUDE, Origin, as_altitude, as_origin, check_placement, heading_to_yaw_deg, local_to_wgs84
from .polyline import Polyline, polyline
from .spatial import as_spatial_path, heading_of, locate, tangents

__all__ = [
    "MAV_CMD_NAV_WAYPOINT",
    "MAV_FRAME_GLOBAL",
    "MAV_FRAME_GLOBAL_RELATIVE_ALT",
    "MissionWaypoints",
    "mission_waypoints",
    "to_qgc_plan",
    "write_qgc_plan",
    "to_wpl",
    "write_wpl",
]

MAV_CMD_NAV_WAYPOINT = 16
MAV_FRAME_GLOBAL = 0
MAV_FRAME_GLOBAL_RELATIVE_ALT = 3
#: QGroundControl's altitude mode "relative to home".
QGC_ALTITUDE_RELATIVE = 1
#: MAV_TYPE_FIXED_WING and MAV_AUTOPILOT_GENERIC in the .plan header.
QGC_VEHICLE_TYPE = 1
QGC_FIRMWARE_TYPE = 0


AnyPath = PHPath | PHQuintic | SpatialPHPath | SpatialPHQuintic


class MissionWaypoints:
    """A path's mission waypoints: ``latlon`` ``(N, 2)`` (degrees), ``yaw``
    ``(N,)`` (compass degrees), the local ``line`` they come from, the
    ``origin``, and ``altitude`` ``(N,)`` (m above home: the vertices' z)
    for a spatial path, None for a planar one."""

    def __init__(self, latlon: np.ndarray, yaw: np.ndarray, line: Polyline, origin: Origin,
                 altitude: np.ndarray | None = None) -> None:
        self.latlon = latlon
        self.yaw = yaw
        self.line = line
        self.origin = origin
        self.altitude = altitude

    def __len__(self) -> int:
        return len(self.latlon)


def _spatial_waypoints(path: SpatialPHPath | SpatialPHQuintic, o: Origin, tol: float) -> MissionWaypoints:
    p = as_spatial_path(path)
    try:
        line = polyline(p, tol)
    except ValueError as e:
        raise InvalidInputError(f"tolerance: {e}") from None
    ground = line.points[:, :2]
    check_placement(ground, tol)
    z = line.points[:, 2].copy()
    bad = np.flatnonzero(~((z > 0) & (z <= MAX_ALTITUDE)))
    if len(bad):
        k = int(bad[0])
        raise InvalidInputError(f"path: waypoint {k} is at z = {z[k]!r} m, not in (0, {MAX_ALTITUDE:g}] m above home")
    seg, xi = locate(p, line.s)
    yaw = heading_to_yaw_deg(heading_of(tangents(p, seg, xi)))
    return MissionWaypoints(local_to_wgs84(ground, o)[:, :2].copy(), yaw, line, o, z)


def mission_waypoints(path: AnyPath, *, origin: Origin | Sequence[float], tolerance: float) -> MissionWaypoints:
    """The waypoints of :func:`polyline` ``(path, tolerance)`` in WGS84
    about ``origin``, with the path's compass yaw at each (and, for a
    spatial path, its z: refused naming ``path`` outside (0, MAX_ALTITUDE]
    m). A path so far from the origin that the placement on the Earth moves
    it by more than ``tolerance`` is refused
    (:func:`phfast.flight.geo.check_placement`)."""
    if isinstance(path, (SpatialPHPath, SpatialPHQuintic)):
        return _spatial_waypoints(path, as_origin(origin),
                                  args.real(tolerance, "tolerance", lo=0.0, lo_open=True, unit="m"))
    if isinstance(path, PHQuintic):
        path = PHPath([path])
    if not isinstance(path, PHPath):
        raise TypeError(f"path must be a PHPath, a PHQuintic, a SpatialPHPath or a SpatialPHQuintic, "
                        f"got {args.describe(path)}")
    o = as_origin(origin)
    tol = args.real(tolerance, "tolerance", lo=0.0, lo_open=True, unit="m")
    try:
        line = polyline(path, tol)
    except ValueError as e:
        raise InvalidInputError(f"tolerance: {e}") from None
    check_placement(line.points, tol)
    g = local_to_wgs84(line.points, o)
    s = np.clip(line.s, 0.0, path.length)
    t = np.asarray(path.tangent_at_length(s), dtype=float).reshape(-1, 2)
    yaw = heading_to_yaw_deg(np.arctan2(t[:, 1], t[:, 0]))
    return MissionWaypoints(g[:, :2].copy(), yaw, line, o)


def _common(path: Any, altitude_m: float | None, accept_radius: float) -> tuple[float | None, float]:
    """The checked altitude (None for a spatial path) and acceptance radius."""
    acc = args.distance(accept_radius, "accept_radius")
    if isinstance(path, (SpatialPHPath, SpatialPHQuintic)):
        if altitude_m is not None:
            raise InvalidInputError("altitude_m: a spatial path flies its own z; give no altitude_m")
        return None, acc
    if altitude_m is None:
        raise InvalidInputError("altitude_m: a planar path needs the flight altitude (m above home)")
    return as_altitude(altitude_m, "altitude_m"), acc


def _altitudes(wp: MissionWaypoints, alt: float | None) -> list[float]:
    """Each waypoint's altitude (m above home): the path's z, or ``alt``."""
    if wp.altitude is not None:
        return [float(h) for h in wp.altitude.tolist()]
    assert alt is not None  # _common gave one for a planar path
    return [alt] * len(wp)


def to_qgc_plan(
    path: AnyPath,
    *,
    origin: Origin | Sequence[float],
    altitude_m: float | None = None,
    tolerance: float,
    speed: float | None = None,
    accept_radius: float = 0.0,
) -> dict[str, Any]:
    """The QGroundControl plan (``fileType`` "Plan", ``version`` 1; mission
    version 2) of ``path``: one SimpleItem per waypoint (see the module
    docstring), ``plannedHomePosition`` ``[lat, lon, origin alt]``, and the
    cruise speed (m/s) when ``speed`` is given. ``altitude_m`` (m above
    home) for a planar path only; a spatial one carries its own z."""
    alt, acc = _common(path, altitude_m, accept_radius)
    v = None if speed is None else args.as_speed(speed, "speed")
    wp = mission_waypoints(path, origin=origin, tolerance=tolerance)
    items = [
        {"AMSLAltAboveTerrain": None, "Altitude": h, "AltitudeMode": QGC_ALTITUDE_RELATIVE, "autoContinue": True,
         "command": MAV_CMD_NAV_WAYPOINT, "doJumpId": k + 1, "frame": MAV_FRAME_GLOBAL_RELATIVE_ALT,
         "params": [0.0, acc, 0.0, yaw, lat, lon, h], "type": "SimpleItem"}
        for k, ((lat, lon), yaw, h) in enumerate(zip(wp.latlon.tolist(), wp.yaw.tolist(), _altitudes(wp, alt)))
    ]
    mission: dict[str, Any] = {"firmwareType": QGC_FIRMWARE_TYPE, "globalPlanAltitudeMode": QGC_ALTITUDE_RELATIVE,
                               "items": items, "plannedHomePosition": [wp.origin.lat, wp.origin.lon, wp.origin.alt],
                               "vehicleType": QGC_VEHICLE_TYPE, "version": 2}
    if v is not None:
        mission["cruiseSpeed"] = v
    return {"fileType": "Plan", "geoFence": {"circles": [], "polygons": [], "version": 2},
            "groundStation": "phfast", "mission": mission, "rallyPoints": {"points": [], "version": 2}, "version": 1}


def write_qgc_plan(path: AnyPath, file: FileLike, **kw: Any) -> None:
    """Writes :func:`to_qgc_plan` (same keyword arguments) to ``file``."""
    write_text(json.dumps(to_qgc_plan(path, **kw), indent=2, allow_nan=False) + "\n", file)


def _wpl_line(seq: int, current: int, frame: int, params: Sequence[float], autocontinue: int = 1) -> str:
    return "\t".join([str(seq), str(current), str(frame), str(MAV_CMD_NAV_WAYPOINT), *map(repr, params), str(autocontinue)])


def to_wpl(
    path: AnyPath,
    *,
    origin: Origin | Sequence[float],
    altitude_m: float | None = None,
    tolerance: float,
    accept_radius: float = 0.0,
) -> str:
    """The "QGC WPL 110" text mission of ``path``: the header line, item 0
    the home (``origin``, frame MAV_FRAME_GLOBAL, the origin's alt, marked
    current), then one waypoint item per waypoint (module docstring); 12
    tab-separated fields a line (seq, current, frame, command, param1-4,
    lat, lon, alt, autocontinue), floats in ``repr`` (full precision).
    ``altitude_m`` as for :func:`to_qgc_plan`."""
    alt, acc = _common(path, altitude_m, accept_radius)
    wp = mission_waypoints(path, origin=origin, tolerance=tolerance)
    o = wp.origin
    lines = ["QGC WPL 110", _wpl_line(0, 1, MAV_FRAME_GLOBAL, [0.0, 0.0, 0.0, 0.0, o.lat, o.lon, o.alt])]
    lines += [
        _wpl_line(k + 1, 0, MAV_FRAME_GLOBAL_RELATIVE_ALT, [0.0, acc, 0.0, yaw, lat, lon, h])
        for k, ((lat, lon), yaw, h) in enumerate(zip(wp.latlon.tolist(), wp.yaw.tolist(), _altitudes(wp, alt)))
    ]
    return "\n".join(lines) + "\n"


def write_wpl(path: AnyPath, file: FileLike, **kw: Any) -> None:
    """Writes :func:`to_wpl` (same keyword arguments) to ``file``."""
    write_text(to_wpl(path, **kw), file)
