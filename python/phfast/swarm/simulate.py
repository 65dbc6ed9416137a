"""Flight simulation: pop-up sensing and in-flight re-planning."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, cast

import numpy as np

from .. import _core
from .._core import PHPath, Pose
from ..errors import InvalidInputError
from ..geometry import Obstacle, moving_clearance
from ..planning import Method, min_path_clearance, plan
from .reshape import lengthen_to
from .results import SwarmPlan
from .scenario import SwarmScenario
from .timeline import Event, Timeline, _Leg, _sample_legs

__all__ = ["simulate"]


def simulate(
    swarm: SwarmPlan,
    dt: float = 0.05,
    replan: bool = True,
    progress: Callable[[int, int], None] | None = None,
) -> Timeline:
    """Flies the plan with time step ``dt`` (s) for sensing and sampling;
    re-plans a vehicle when a pop-up obstacle enters its sensor range (see
    the module docstring)."""
    if not isinstance(swarm, SwarmPlan):
        raise TypeError(f"swarm must be a SwarmPlan (from plan_swarm), got {type(swarm).__name__}")
    sc = swarm.scenario
    if not swarm.feasible:
        raise InvalidInputError(f"cannot fly an infeasible plan: {swarm.reason}")
    if isinstance(dt, bool) or not isinstance(dt, (int, float)) or not (dt > 0 and math.isfinite(dt)):
        raise InvalidInputError(f"dt must be finite and > 0, got {dt!r}")
    T = swarm.arrival_time
    legs = [[_Leg(v.path, v.speed, 0.0)] for v in swarm.vehicles]
    known = [list(sc.obstacles) for _ in range(sc.n)]
    undetected = [set(range(len(sc.popups))) for _ in range(sc.n)]
    events: list[Event] = []
    steps = int(math.ceil(T / dt))
    feasible, reason = True, None
    # Event-driven sensing: the exact first point of each leg within the
    # sensor range of each undetected pop-up (independent of dt), earliest
    # first; a re-plan changes that vehicle's leg and its future detections.
    now = 0.0
    while True:
        nxt: tuple[float, int, int] | None = None
        for i in range(sc.n):
            leg = legs[i][-1]
            for j in undetected[i]:
                fc = leg.path.first_contact(sc.popups[j], sc.sensor_range)
                if fc is None:
                    continue
                t_det = max(leg.t0 + fc[2] / leg.speed, leg.t0)
                if t_det >= now and (nxt is None or (t_det, i, j) < nxt):
                    nxt = (t_det, i, j)
        if nxt is None:
            break
        t_det, i, j = nxt
        now = t_det
        leg = legs[i][-1]
        pop = sc.popups[j]
        undetected[i].discard(j)
        s_det = float(leg.s_at(t_det))
        pd = leg.path.point_at_length(s_det)
        at = (float(pd[0]), float(pd[1]))
        events.append(Event(t_det, i, "detected", f"pop-up obstacle {j}", at))
        known[i].append(pop)
        rest = leg.path.sub_path(s_det, leg.path.length) if s_det < leg.path.length * (1 - 1e-12) else None
        if rest is None or min_path_clearance(rest, [pop]) >= sc.d_safe:
            continue  # the obstacle does not touch the remaining path
        if not replan:
            feasible, reason = False, f"vehicle {i} meets pop-up obstacle {j} and re-planning is off"
            continue
        new_leg, why = _replan(sc, swarm, legs, i, t_det, s_det, known[i])
        if new_leg is None:
            events.append(Event(t_det, i, "replan-failed", why, at))
            feasible, reason = False, f"vehicle {i}: {why}"
            continue
        # Cut the old leg at the switch and fly the new one from there.
        legs[i][-1] = _Leg(leg.path.sub_path(0.0, s_det), leg.speed, leg.t0) if s_det > 0 else leg
        legs[i].append(new_leg)
        events.append(Event(t_det, i, "replanned", why, at))
    if progress:
        progress(steps, steps)
    times = np.linspace(0.0, T, max(2, steps + 1))
    positions = np.stack([_sample_legs(legs[i], times) for i in range(sc.n)])
    arrival = np.array([legs[i][-1].t_end for i in range(sc.n)])
    for i in range(sc.n):
        end = cast("tuple[float, float]", tuple(map(float, positions[i, -1])))
        events.append(Event(float(arrival[i]), i, "arrived", "", end))
    events.sort(key=lambda e: (e.time, e.vehicle))
    if sc.n > 1:
        d = np.linalg.norm(positions[:, None, :, :] - positions[None, :, :, :], axis=-1)
        d[np.arange(sc.n), np.arange(sc.n)] = np.inf
        min_sep = float(d.min())
    else:
        min_sep = math.inf
    all_obs = list(sc.obstacles) + list(sc.popups)
    min_clear = min((min((min_path_clearance(l.path, all_obs) for l in ls), default=math.inf) for ls in legs), default=math.inf)
    # Moving obstacles: certified closest approach of every flown leg (the
    # obstacle seen from the leg's start time), in the core.
    for m in sc.moving:
        for ls in legs:
            for l in ls:
                if l.path.length > 0:
                    min_clear = min(min_clear, moving_clearance(l.path, l.speed, m.from_time(l.t0)).distance)
    feasible = bool(feasible)
    if feasible and min_clear < sc.d_safe * (1 - 1e-9):
        feasible, reason = False, f"clearance {min_clear:.4g} m < d_safe in flight"
    if feasible and sc.n > 1 and min_sep < sc.d_sep * (1 - 1e-9):
        feasible, reason = False, f"separation {min_sep:.4g} m < d_sep in flight"
    return Timeline(times, positions, legs, events, arrival, min_sep, min_clear, feasible, reason)


def _replan(
    sc: SwarmScenario, swarm: SwarmPlan, legs: list[list[_Leg]], i: int, t: float, s: float, known: list[Obstacle]
) -> tuple[_Leg | None, str]:
    """A new leg for vehicle ``i`` from its pose at time ``t`` (arc length
    ``s`` on its current leg) that keeps the common arrival time and the
    separation to every other vehicle."""
    leg = legs[i][-1]
    p = leg.path.point_at_length(s)
    u = leg.path.tangent_at_length(s)
    here = Pose(float(p[0]), float(p[1]), math.atan2(float(u[1]), float(u[0])))
    goal = sc.goals[i]
    remaining = swarm.arrival_time - t
    if remaining <= 0:
        return None, "no time left to re-plan"
    target = leg.speed * remaining
    reasons: list[str] = []  # why each attempt failed, reported together
    # The default planner first, then the other waypoint rules: each gives a
    # differently shaped path, which may keep the separation where another
    # does not.
    attempts: tuple[tuple[Method, dict[str, Any]], ...] = (
        ("auto", {}), ("waypoint", {"rule": "search"}), ("waypoint", {"rule": "extended"})
    )
    for method, opts in attempts:
        r = plan(here, goal, known, sc.kappa_max, sc.d_safe, method, **opts)
        if not r.feasible or r.path is None:
            reasons.append(f"no feasible path from the current pose ({opts.get('rule', method)}): {r.reason}")
            continue
        candidates: list[tuple[PHPath, float]] = []
        if r.path.length <= target:
            for ratio in (1.0, 0.6, 1.6, 0.4, 2.5):
                q = lengthen_to(r.path, target, known, sc.kappa_max, sc.d_safe, ratio=ratio)
                if q is not None:
                    candidates.append((q, leg.speed))
        v = r.path.length / remaining
        if sc.v_min <= v <= sc.v_max:
            candidates.append((r.path, v))
        if not candidates:
            reasons.append(f"new path of {r.path.length:.4g} m cannot arrive at {swarm.arrival_time:.4g} s within speed bounds")
            continue
        for path, speed in candidates:
            new = _Leg(path, speed, t)
            if not _moving_ok(sc, new):
                reasons.append("a re-planned path meets a moving obstacle")
                continue
            if _separation_ok(sc, legs, i, new, t):
                return new, f"new path {path.length:.4g} m at {speed:.4g} m/s, {len(r.waypoints)} waypoint(s)"
            reasons.append("a re-planned path comes closer than d_sep to another vehicle")
    return None, "; ".join(dict.fromkeys(reasons)) or "no feasible path from the current pose"


def _moving_ok(sc: SwarmScenario, leg: _Leg) -> bool:
    """The leg keeps d_safe from every moving obstacle, in time (the leg
    starts at ``leg.t0``, so the obstacles are taken from that time on)."""
    for m in sc.moving:
        if moving_clearance(leg.path, leg.speed, m.from_time(leg.t0)).distance < sc.d_safe:
            return False
    return True


def _separation_ok(sc: SwarmScenario, legs: list[list[_Leg]], i: int, new: _Leg, t: float) -> bool:
    """Certified separation of the new leg from every other vehicle's
    current leg over the rest of the flight."""
    for j in range(sc.n):
        if j == i:
            continue
        other = legs[j][-1]
        s0 = float(other.s_at(t))
        if s0 >= other.path.length:
            continue
        sep = _core.timed_separation(new.path, new.speed, other.path, other.speed, 0.0, s0)
        if sep.distance < sc.d_sep:
            return False
    return True
