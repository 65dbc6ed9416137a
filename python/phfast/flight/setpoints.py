"""Timed setpoints: what a flight controller follows, sampled at a rate.

Each setpoint is a time ``t`` (s), position ``x``, ``y`` (m), ``heading``
(rad, in (-pi, pi], the direction of the tangent, east = 0, counter-
clockwise), ``speed`` (m/s, the law's at t), signed ``curvature`` (1/m,
positive = turning left), the coordinated-turn ``bank`` angle
``atan(V^2 kappa / g)`` (rad, signed like the curvature), arc length ``s``
(m) along the path, and ``vehicle`` (int64, 0 for one path).

Times are ``k / rate_hz`` for k = 0..floor(T rate_hz), and T itself at the
end when it is not on that grid (the last interval is then shorter). At a
segment join (G1) the curvature and bank are those of the segment that
starts there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, overload

import numpy as np
import numpy.typing as npt

from .. import args
from .._core import PHPath, PHQuintic, SpatialPHPath, SpatialPHQuintic
from ..errors import InvalidInputError
from ..swarm.results import SwarmPlan
from ..swarm3.plan import SwarmPlan3
from .columns import ColumnTable
from .interpolator import MAX_SETPOINTS, MAX_STEPS, as_path, as_profile, farouki_shah, time_grid
from .spatial import Setpoints3, spatial_setpoints
from .swarm3_flight import swarm_setpoints3
from .timelaw import G0, SpeedLimits, SpeedProfile, speed_profile

__all__ = ["COLUMNS", "INTERPOLATORS", "Setpoints", "setpoints", "swarm_setpoints"]

F64 = npt.NDArray[np.float64]

#: The columns, in order (``Setpoints.columns`` and ``as_array``).
COLUMNS = ("vehicle", "t", "x", "y", "heading", "speed", "curvature", "bank", "s")
#: ``"exact"``: s(t) then exact arc-length inversion; ``"farouki_shah"`` /
#: ``"farouki_shah_2"``: the real-time interpolator of order 1 / 2 at
#: dt = 1 / rate_hz (positions are where it puts the vehicle; ``s`` is the
#: exact arc length of its parameter).
INTERPOLATORS = ("exact", "farouki_shah", "farouki_shah_2")


@dataclass(frozen=True)
class Setpoints(ColumnTable):
    """Timed setpoints as columns of equal length (module doc for units);
    float64 arrays except ``vehicle`` (int64). Read-only."""

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    speed: np.ndarray
    curvature: np.ndarray
    bank: np.ndarray
    s: np.ndarray
    vehicle: np.ndarray

    COLUMN_ORDER = COLUMNS


def _heading(tangent: F64) -> F64:
    h = np.arctan2(tangent[:, 1], tangent[:, 0])
    return np.asarray(np.where(h <= -math.pi, math.pi, h), dtype=float)


def _columns(path: PHPath, s: F64, speed: F64, g: float) -> dict[str, F64]:
    """Positions, heading, curvature and bank at exact arc lengths ``s``."""
    s = np.minimum(s, path.length)
    pts = np.asarray(path.point_at_length(s), dtype=float).reshape(-1, 2)
    tan = np.asarray(path.tangent_at_length(s), dtype=float).reshape(-1, 2)
    kappa = np.asarray(path.curvature_at_length(s), dtype=float).reshape(-1)
    return {"x": pts[:, 0], "y": pts[:, 1], "heading": _heading(tan), "curvature": kappa,
            "bank": np.arctan(speed * speed * kappa / g)}


def _param_columns(path: PHPath, seg: npt.NDArray[np.int64], xi: F64, speed: F64, g: float) -> dict[str, F64]:
    """The same at segment parameters (the real-time interpolator's)."""
    n = len(xi)
    pts, tan, kappa = np.empty((n, 2)), np.empty((n, 2)), np.empty(n)
    for j, q in enumerate(path.segments):  # per segment, vectorised inside
        m = seg == j
        if np.any(m):
            pts[m] = q.point(xi[m])
            tan[m] = q.tangent(xi[m])
            kappa[m] = q.curvature(xi[m])
    return {"x": pts[:, 0], "y": pts[:, 1], "heading": _heading(tan), "curvature": kappa,
            "bank": np.arctan(speed * speed * kappa / g)}


def _rate(rate_hz: Any) -> float:
    return args.real(rate_hz, "rate_hz", lo=0.0, lo_open=True, unit="Hz")


@overload
def setpoints(path: PHPath | PHQuintic, rate_hz: float, *, speed: float | None = None,
              profile: SpeedProfile | None = None, limits: SpeedLimits | None = None,
              interpolator: str = "exact") -> Setpoints: ...
@overload
def setpoints(path: SpatialPHPath | SpatialPHQuintic, rate_hz: float, *, speed: float | None = None,
              profile: SpeedProfile | None = None, limits: SpeedLimits | None = None,
              interpolator: str = "exact") -> Setpoints3: ...
def setpoints(path: PHPath | PHQuintic | SpatialPHPath | SpatialPHQuintic, rate_hz: float, *,
              speed: float | None = None, profile: SpeedProfile | None = None, limits: SpeedLimits | None = None,
              interpolator: str = "exact") -> Setpoints | Setpoints3:
    """The setpoints of ``path`` flown by one law at ``rate_hz`` (Hz, finite
    > 0): exactly one of ``speed`` (constant, m/s), ``profile`` (a
    SpeedProfile of this path) or ``limits`` (the time-optimal profile of
    :func:`speed_profile`, from and to the fastest speeds allowed). More than
    :data:`MAX_SETPOINTS` samples are refused (ValueError naming
    ``rate_hz``) before any array is allocated. ``interpolator``: one of
    :data:`INTERPOLATORS`.

    A spatial path (``SpatialPHPath``, ``SpatialPHQuintic``) gives
    :class:`phfast.flight.spatial.Setpoints3` (with ``z``, ``climb_angle``
    and ``torsion``) by the same laws
    (:func:`phfast.flight.spatial.spatial_setpoints`); another interpolator
    than ``"exact"`` is refused naming it."""
    if isinstance(path, (SpatialPHPath, SpatialPHQuintic)):
        if interpolator != "exact":
            raise InvalidInputError(f"interpolator: a spatial path takes 'exact' only, got {interpolator!r}")
        return spatial_setpoints(path, rate_hz, speed=speed, profile=profile, limits=limits)
    p = as_path(path)
    rate = _rate(rate_hz)
    given = [name for name, v in (("speed", speed), ("profile", profile), ("limits", limits)) if v is not None]
    if len(given) != 1:
        raise InvalidInputError(f"give exactly one of speed, profile, limits; got {given or 'none'}")
    args.check_choice(interpolator, "interpolator", INTERPOLATORS)
    if profile is not None and not isinstance(profile, SpeedProfile):
        raise TypeError(f"profile must be a SpeedProfile, got {args.describe(profile)}")
    if limits is not None:
        if not isinstance(limits, SpeedLimits):
            raise TypeError(f"limits must be a SpeedLimits, got {args.describe(limits)}")
        # the fastest law takes at least L / v_max: refuse before building it
        args.check_size(math.floor(p.length / limits.v_max * rate) + 2, "rate_hz", MAX_SETPOINTS, "setpoints")
        prof = speed_profile(p, limits)
    elif profile is not None:
        prof = as_profile(p, profile, "profile")
    else:
        assert speed is not None
        prof = as_profile(p, speed, "speed")
    if interpolator == "exact":
        t = time_grid(prof.duration, rate)
        s = prof.length_at(t)
        v = prof.speed_at_time(t)
        cols = _columns(p, s, v, prof.g)
    else:
        time_grid(prof.duration, rate)  # the size checks, before the loop
        args.check_size(math.floor(prof.duration * rate) + 2, "rate_hz", MAX_STEPS, "interpolator steps")
        steps = farouki_shah(p, prof, 1.0 / rate, order=2 if interpolator == "farouki_shah_2" else 1)
        t, s = steps.t, steps.s
        v = prof.speed_at_time(t)
        cols = _param_columns(p, steps.segment, steps.xi, v, prof.g)
    return Setpoints(t=t, speed=v, s=s, vehicle=np.zeros(len(t), dtype=np.int64), **cols)


#: Relative agreement of each vehicle's L / v with the plan's arrival time.
ARRIVAL_RTOL = 1e-9


@overload
def swarm_setpoints(plan: SwarmPlan, rate_hz: float, g: float = G0) -> Setpoints: ...
@overload
def swarm_setpoints(plan: SwarmPlan3, rate_hz: float, g: float = G0) -> Setpoints3: ...
def swarm_setpoints(plan: SwarmPlan | SwarmPlan3, rate_hz: float, g: float = G0) -> Setpoints | Setpoints3:
    """Every vehicle of a feasible ``plan`` at its constant speed on ONE time
    base ``time_grid(plan.arrival_time, rate_hz)`` (all depart at t = 0 and
    arrive together), stacked vehicle by vehicle (``vehicle`` = index).
    ``g`` (m/s^2) for the bank angle. Refuses (ValueError naming ``plan``)
    an infeasible plan, one without a finite arrival time, and one whose
    vehicle's L / v differs from the arrival time by more than
    :data:`ARRIVAL_RTOL`; more than :data:`MAX_SETPOINTS` samples in all
    (ValueError naming ``rate_hz``) before allocating. A 3-D swarm
    (:class:`phfast.swarm3.SwarmPlan3`) gives the same on its paths,
    :func:`phfast.flight.swarm3_flight.swarm_setpoints3` (``g`` checked,
    unused: no bank column)."""
    if not isinstance(plan, (SwarmPlan, SwarmPlan3)):
        raise TypeError(f"plan must be a SwarmPlan or a SwarmPlan3, got {args.describe(plan)}")
    gg = args.real(g, "g", lo=0.0, lo_open=True, unit="m/s^2")
    if isinstance(plan, SwarmPlan3):
        return swarm_setpoints3(plan, rate_hz)
    rate = _rate(rate_hz)
    arrival = plan.arrival_time
    if not plan.feasible:
        raise InvalidInputError(f"plan is infeasible ({plan.reason}): no setpoints")
    if not (math.isfinite(arrival) and arrival > 0) or not plan.vehicles:
        raise InvalidInputError(f"plan has no vehicles or no finite arrival time (got {arrival!r} s)")
    for vp in plan.vehicles:
        if abs(vp.arrival_time - arrival) > ARRIVAL_RTOL * arrival:
            raise InvalidInputError(f"plan: vehicle {vp.index} arrives at {vp.arrival_time!r} s, not at the "
                                    f"plan's arrival time {arrival!r} s")
    n = math.floor(arrival * rate) + 2 if math.isfinite(arrival * rate) else math.inf
    args.check_size(n * len(plan.vehicles), "rate_hz", MAX_SETPOINTS, "setpoints (all vehicles)")
    t = time_grid(arrival, rate)
    parts: list[dict[str, np.ndarray]] = []
    for i, vp in enumerate(plan.vehicles):  # per vehicle, vectorised inside
        prof = SpeedProfile.constant(vp.path, vp.speed, gg)
        s = prof.length_at(np.minimum(t, prof.duration))
        s[-1] = vp.path.length  # everyone at its goal at the arrival time
        v = np.full(len(t), float(vp.speed))
        parts.append({"t": t, "speed": v, "s": s, "vehicle": np.full(len(t), i, dtype=np.int64),
                      **_columns(vp.path, s, v, gg)})
    return Setpoints(**{c: np.concatenate([d[c] for d in parts]) for c in COLUMNS})
