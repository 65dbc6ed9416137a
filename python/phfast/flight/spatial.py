"""Timed setpoints of spatial paths (``SpatialPHPath``, ``SpatialPHQuintic``)
flown by a speed law, and the path quantities the 3-D exports share.

Each setpoint is a time ``t`` (s), position ``x``, ``y``, ``z`` (m; x east,
y north, z up), ``heading`` (rad, in (-pi, pi]: the direction of the
tangent's horizontal part, east = 0, counter-clockwise; 0 where the tangent
is vertical), ``climb_angle`` (rad, in [-pi/2, pi/2], positive climbing),
``speed`` (m/s, the law's at t), ``curvature`` (1/m, >= 0: a space curve
has no turning sign), signed ``torsion`` (1/m), arc length ``s`` (m) and
``vehicle`` (int64, 0 for one path). Times are those of
:func:`phfast.flight.interpolator.time_grid`: ``k / rate_hz`` and the
duration at the end. At a segment join the curvature and torsion are those
of the segment that starts there.

The law is a constant ``speed``, a ``SpeedProfile`` of the path, or the
time-optimal law of ``limits`` (:func:`phfast.flight.timelaw.speed_profile`,
whose cells take their exact max |kappa| from the spatial core batch);
positions are ``point_at_length(s(t))`` either way.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from .. import args
from .._core import SpatialPHPath, SpatialPHQuintic
from ..errors import InvalidInputError
from .columns import ColumnTable
from .interpolator import MAX_SETPOINTS, time_grid
from .timelaw import SpeedLimits, SpeedProfile, speed_profile

__all__ = ["COLUMNS3", "Setpoints3", "as_spatial_path", "spatial_setpoints", "setpoints_at", "locate", "tangents",
           "heading_of"]

F64 = npt.NDArray[np.float64]
I64 = npt.NDArray[np.int64]

#: The columns of :class:`Setpoints3`, in order.
COLUMNS3 = ("vehicle", "t", "x", "y", "z", "heading", "climb_angle", "speed", "curvature", "torsion", "s")


@dataclass(frozen=True)
class Setpoints3(ColumnTable):
    """Timed setpoints of a spatial path as columns of equal length (module
    doc for units); float64 arrays except ``vehicle`` (int64). Read-only."""

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    heading: np.ndarray
    climb_angle: np.ndarray
    speed: np.ndarray
    curvature: np.ndarray
    torsion: np.ndarray
    s: np.ndarray
    vehicle: np.ndarray

    COLUMN_ORDER = COLUMNS3


def as_spatial_path(path: Any, name: str = "path") -> SpatialPHPath:
    """A SpatialPHQuintic as a one-segment SpatialPHPath (TypeError naming
    ``name`` for anything but these two)."""
    if isinstance(path, SpatialPHQuintic):
        return SpatialPHPath([path])
    if isinstance(path, SpatialPHPath):
        return path
    raise TypeError(f"{name} must be a SpatialPHPath or a SpatialPHQuintic, got {args.describe(path)}")


def locate(path: SpatialPHPath, s: F64) -> tuple[I64, F64]:
    """``(segment, parameter)`` of arc lengths ``s`` (m, clipped to [0, L]):
    the segment that starts at or before s (the last one at L) and the exact
    inverse of its arc length there."""
    segs = path.segments
    offsets = np.concatenate([[0.0], np.cumsum([q.length for q in segs])])
    ss = np.clip(np.asarray(s, dtype=float), 0.0, path.length)
    seg = np.clip(np.searchsorted(offsets, ss, side="right") - 1, 0, len(segs) - 1).astype(np.int64)
    xi = np.empty(len(ss))
    for j, q in enumerate(segs):  # per segment, vectorised inside
        m = seg == j
        if np.any(m):
            xi[m] = np.clip(np.asarray(q.param_at_length(np.clip(ss[m] - offsets[j], 0.0, q.length)), float), 0.0, 1.0)
    return seg, xi


def tangents(path: SpatialPHPath, seg: I64, xi: F64) -> F64:
    """Unit tangents ``(n, 3)`` at segment parameters (the frames' first row)."""
    out = np.empty((len(xi), 3))
    for j, q in enumerate(path.segments):
        m = seg == j
        if np.any(m):
            out[m] = np.asarray(q.frame(xi[m]), dtype=float).reshape(-1, 3, 3)[:, 0, :]
    return out


def heading_of(tangent: F64) -> F64:
    """Headings (rad, in (-pi, pi]) of tangents ``(n, 3)``: of their
    horizontal part, counter-clockwise from east (0 for a vertical one)."""
    h = np.arctan2(tangent[:, 1], tangent[:, 0])
    return np.asarray(np.where(h <= -math.pi, math.pi, h), dtype=float)


def _per_segment(path: SpatialPHPath, seg: I64, xi: F64, what: str) -> F64:
    out = np.empty(len(xi))
    for j, q in enumerate(path.segments):
        m = seg == j
        if np.any(m):
            out[m] = getattr(q, what)(xi[m])
    return out


def _law(p: SpatialPHPath, rate: float, speed: Any, profile: Any, limits: Any) -> SpeedProfile:
    """The one law given (module doc), checked; refused naming the argument."""
    given = [name for name, v in (("speed", speed), ("profile", profile), ("limits", limits)) if v is not None]
    if len(given) != 1:
        raise InvalidInputError(f"give exactly one of speed, profile, limits; got {given or 'none'}")
    if not p.length > 0:
        raise InvalidInputError(f"path has length {p.length!r} m: no setpoints")
    if speed is not None:
        return SpeedProfile.constant(p, args.as_speed(speed, "speed"))
    if profile is not None:
        if not isinstance(profile, SpeedProfile):
            raise TypeError(f"profile must be a SpeedProfile, got {args.describe(profile)}")
        if abs(profile.length - p.length) > 1e-12 * max(1.0, p.length):
            raise InvalidInputError(f"profile is the law of a path of {profile.length!r} m, not of this one "
                                    f"({p.length!r} m)")
        return profile
    if not isinstance(limits, SpeedLimits):
        raise TypeError(f"limits must be a SpeedLimits, got {args.describe(limits)}")
    # the fastest law takes at least L / v_max: refuse before building it
    args.check_size(math.floor(p.length / limits.v_max * rate) + 2, "rate_hz", MAX_SETPOINTS, "setpoints")
    return speed_profile(p, limits)


def spatial_setpoints(path: SpatialPHPath | SpatialPHQuintic, rate_hz: float, *, speed: float | None = None,
                      profile: SpeedProfile | None = None, limits: SpeedLimits | None = None) -> Setpoints3:
    """The setpoints of the spatial ``path`` at ``rate_hz`` (Hz, finite > 0)
    flown by exactly one law: a constant ``speed`` (m/s; ``s = v t``),
    ``profile`` (a SpeedProfile of this path) or ``limits`` (the
    time-optimal :func:`phfast.flight.timelaw.speed_profile` from and to the
    fastest speeds allowed). Positions ``point_at_length(s(t))``, the last
    sample at the path's end. More than ``MAX_SETPOINTS`` samples are
    refused (ValueError naming ``rate_hz``) before any array is allocated."""
    p = as_spatial_path(path)
    rate = args.real(rate_hz, "rate_hz", lo=0.0, lo_open=True, unit="Hz")
    if speed is not None:  # the size check before the profile's cells
        v = args.as_speed(speed, "speed")
        if p.length > 0:
            time_grid(p.length / v, rate)
    prof = _law(p, rate, speed, profile, limits)
    t = time_grid(prof.duration, rate)  # the size check, before allocating
    s = prof.length_at(t)
    s[-1] = p.length
    return setpoints_at(p, t, s, prof.speed_at_time(t))


def setpoints_at(path: SpatialPHPath, t: F64, s: F64, speed: F64, vehicle: int = 0) -> Setpoints3:
    """The setpoints of ``path`` at times ``t`` (s) where it is at arc
    lengths ``s`` (m, in [0, L]) flying at ``speed`` (m/s): positions
    ``point_at_length(s)``, the frame quantities of the segment there."""
    seg, xi = locate(path, s)
    pts = np.asarray(path.point_at_length(s), dtype=float).reshape(-1, 3)
    tan = tangents(path, seg, xi)
    return Setpoints3(t=t, x=pts[:, 0], y=pts[:, 1], z=pts[:, 2], heading=heading_of(tan),
                      climb_angle=_per_segment(path, seg, xi, "climb_angle"), speed=speed,
                      curvature=_per_segment(path, seg, xi, "curvature"),
                      torsion=_per_segment(path, seg, xi, "torsion"), s=s,
                      vehicle=np.full(len(t), vehicle, dtype=np.int64))
