"""In-flight re-planning of one vehicle: from its pose and curvature at the
switch (G2: the bank angle does not step), keeping the common arrival time,
around stand-ins for the vehicles and moving obstacles it would come too
close to (see :mod:`.simulate`). Only when no path holds the vehicle's
curvature is it re-planned from its pose alone (G1 at the switch), and the
event says by how much the curvature steps."""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from typing import Any

from .. import _core
from .. import args
from .._core import PHPath, Pose
from ..errors import InvalidInputError
from ..geometry import Circle, Obstacle, moving_clearance
from ..planning import Method, plan
from ..planning.verify import is_clear, is_separated
from .flight_checks import _leg_moving_clearance, _pair_separation, _scale
from .reshape import lengthen_to
from .results import SwarmPlan
from .scenario import SWARM_CONTINUITY, SwarmScenario
from .timeline import Leg


_OBSTACLE_INDEX = re.compile(r"(?<!pop-up )(?<!moving )\bobstacle (\d+)")


def _rename_obstacles(text: str | None, names: Sequence[str]) -> str:
    """A planner's reason with ``obstacle k`` (an index into the vehicle's
    known obstacles) named as the scene does: ``obstacle k`` for a static
    one, ``pop-up obstacle j`` for a pop-up."""

    def sub(m: re.Match[str]) -> str:
        k = int(m.group(1))
        return names[k] if k < len(names) else m.group(0)

    return _OBSTACLE_INDEX.sub(sub, text or "")


def _replan(
    sc: SwarmScenario,
    swarm: SwarmPlan,
    legs: list[list[Leg]],
    i: int,
    t: float,
    s: float,
    known: list[Obstacle],
    names: Sequence[str] | None = None,
) -> tuple[Leg | None, str]:
    """A new leg for vehicle ``i`` from its pose at time ``t`` (s; arc length
    ``s`` (m) on its current leg) that keeps the common arrival time, the
    moving obstacles at ``d_safe`` and the separation to every other vehicle
    (the tolerance rule of :mod:`phfast.planning.verify`). ``names`` names
    the ``known`` obstacles in the reasons (default ``obstacle k``)."""
    names = list(names) if names is not None else [f"obstacle {k}" for k in range(len(known))]
    leg = legs[i][-1]
    p = leg.path.point_at_length(s)
    u = leg.path.tangent_at_length(s)
    here = Pose(float(p[0]), float(p[1]), math.atan2(float(u[1]), float(u[0])))
    kappa_here = float(leg.path.curvature_at_length(s)) if SWARM_CONTINUITY == "G2" else None
    goal = sc.goals[i]
    remaining = swarm.arrival_time - t
    if remaining <= 0:
        return None, "no time left to re-plan"
    try:
        args.check_ends(here, goal, ("the current position", "the goal"))
    except InvalidInputError as e:
        return None, f"too close to the goal to re-plan ({e})"
    target = leg.speed * remaining
    reasons: list[str] = []
    for held in ([kappa_here, None] if kappa_here is not None else [None]):
        new, how = _replan_from(sc, swarm, legs, i, t, here, held, known, names, target, reasons)
        if new is not None:
            if kappa_here is not None and held is None:
                step = abs(new.path.segments[0].curvature(0.0) - kappa_here)
                how += f"; no path holds the current curvature {kappa_here:.4g} 1/m: it steps by {step:.4g} 1/m (G1)"
            return new, how
    return None, "; ".join(dict.fromkeys(reasons)) or "no feasible path from the current pose"


def _replan_from(
    sc: SwarmScenario, swarm: SwarmPlan, legs: list[list[Leg]], i: int, t: float, here: Pose,
    start_curvature: float | None, known: list[Obstacle], names: list[str], target: float, reasons: list[str],
) -> tuple[Leg | None, str]:
    """:func:`_replan`'s attempts from ``here`` with ``start_curvature``
    (1/m, None: free); the reasons of failed ones appended to ``reasons``."""
    leg, goal = legs[i][-1], sc.goals[i]
    remaining = swarm.arrival_time - t
    # The default planner first, then the other waypoint rules: each gives a
    # differently shaped path, which may keep the separation where another
    # does not. A round whose candidates come too close to another vehicle or
    # to a moving obstacle adds stand-ins for them where they are at the
    # closest approach (the space-time planner's treatment) for the next round.
    # Holding the curvature, one attempt, the search rule (the tangent rule's
    # waypoints rarely let a held start turn in time): a failed G2 plan from
    # a held curvature costs 0.1-0.4 s in full, and the re-plan from the pose
    # alone comes next.
    attempts: tuple[tuple[Method, dict[str, Any]], ...] = (
        ("auto", {}), ("waypoint", {"rule": "search"}), ("waypoint", {"rule": "extended"})
    )
    if start_curvature is not None:
        attempts = (("waypoint", {"rule": "search"}),)
    standins: list[Obstacle] = []
    for _round in range(_REPLAN_ROUNDS):
        new_standins: list[Obstacle] = []
        for method, opts in attempts:
            obstacles = known + standins
            r = plan(here, goal, obstacles, sc.kappa_max, sc.d_safe, method, continuity=SWARM_CONTINUITY,
                     start_curvature=start_curvature, **opts)
            if not r.feasible or r.path is None:
                why = _rename_obstacles(r.reason, names + [f"stand-in {k}" for k in range(len(standins))])
                reasons.append(f"no feasible path from the current pose ({opts.get('rule', method)}): {why}")
                continue
            candidates: list[tuple[PHPath, float]] = []
            if r.path.length <= target:
                for ratio in (1.0, 0.6, 1.6, 0.4, 2.5):
                    q = lengthen_to(r.path, target, obstacles, sc.kappa_max, sc.d_safe, ratio=ratio,
                                    continuity=SWARM_CONTINUITY, start_curvature=start_curvature)
                    if q is not None:
                        candidates.append((q, leg.speed))
            v = r.path.length / remaining
            if sc.v_min <= v <= sc.v_max:
                candidates.append((r.path, v))
            if not candidates:
                reasons.append(f"new path of {r.path.length:.4g} m cannot arrive at {swarm.arrival_time:.4g} s within speed bounds")
                continue
            for path, speed in candidates:
                new = Leg(path, speed, t)
                # the scales the final checks will use with this leg flown
                own = _scale(swarm, legs[i] + [new], i)
                if not _moving_ok(sc, new, own):
                    reasons.append("a re-planned path meets a moving obstacle")
                    new_standins += _moving_standins(sc, new, here, goal)
                    continue
                sep_scale = max(own, *(_scale(swarm, legs[j], j) for j in range(sc.n)))
                if _separation_ok(sc, legs, i, new, t, sep_scale, swarm.arrival_time):
                    how = f", around {len(standins)} stand-in(s)" if standins else ""
                    return new, f"new path {path.length:.4g} m at {speed:.4g} m/s, {len(r.waypoints)} waypoint(s){how}"
                reasons.append("a re-planned path comes closer than d_sep to another vehicle")
                new_standins += _neighbour_standins(sc, legs, i, new, t, here, goal)
        if not new_standins:
            break
        standins = standins + new_standins[:_MAX_NEW_STANDINS]
    return None, ""


_REPLAN_ROUNDS, _MAX_NEW_STANDINS = 3, 4


def _room(c: tuple[float, float], here: Pose, goal: Pose, d_safe: float) -> float:
    """How large a stand-in at ``c`` may be without covering the vehicle's
    current position or its goal."""
    return 0.9 * (min(math.dist(c, here.position), math.dist(c, goal.position)) - d_safe)


def _neighbour_standins(
    sc: SwarmScenario, legs: list[list[Leg]], i: int, new: Leg, t: float, here: Pose, goal: Pose
) -> list[Obstacle]:
    """Disks where the other vehicles are when the new leg comes closest to
    them (certified), grown by how far they move while it passes."""
    out: list[Obstacle] = []
    for j in range(sc.n):
        if j == i:
            continue
        other = legs[j][-1]
        s0 = float(other.s_at(t))
        if s0 >= other.path.length:
            continue
        sep = _core.timed_separation(new.path, new.speed, other.path, other.speed, 0.0, s0)
        if sep.distance >= sc.d_sep:
            continue
        r = min(sc.d_sep * (1.0 + other.speed / new.speed), _room(sep.point_b, here, goal, sc.d_safe))
        if r > 0:
            out.append(Circle(sep.point_b, r))
    return out


def _moving_standins(sc: SwarmScenario, new: Leg, here: Pose, goal: Pose) -> list[Obstacle]:
    """Each moving obstacle the new leg meets, where it is at their closest
    approach, grown by how far it moves while the vehicle passes."""
    out: list[Obstacle] = []
    for m in sc.moving:
        seen = m.from_time(new.t0)
        mc = moving_clearance(new.path, new.speed, seen)
        if mc.distance >= sc.d_safe:
            continue
        (_, rd) = seen.shape.enclosing_circle()
        grow = seen.max_speed(new.path.length / new.speed) * 2 * (rd + sc.d_safe) / new.speed
        try:
            stand = seen.at(mc.time).inflated(grow)
        except InvalidInputError:  # beyond the supported scene: no stand-in (the exact check decides)
            continue
        (c, r) = stand.enclosing_circle()
        if r < _room(c, here, goal, sc.d_safe) / 0.9:
            out.append(stand)
    return out


def _moving_ok(sc: SwarmScenario, leg: Leg, scale: float | None = None) -> bool:
    """The leg keeps d_safe from every moving obstacle, in time (the leg
    starts at ``leg.t0``, so the obstacles are taken from that time on),
    by :func:`~phfast.planning.verify.is_clear` at ``scale`` (m; default the
    leg's length)."""
    scale = leg.path.length if scale is None else scale
    for m in sc.moving:
        d, ok = _leg_moving_clearance(leg, m)
        if not ok or not is_clear(d, sc.d_safe, scale):
            return False
    return True


def _separation_ok(
    sc: SwarmScenario,
    legs: list[list[Leg]],
    i: int,
    new: Leg,
    t: float,
    scale: float | None = None,
    arrival: float | None = None,
) -> bool:
    """Certified separation, by :func:`~phfast.planning.verify.is_separated`
    at ``scale`` (m; default the longest current leg), of vehicle ``i``
    flying the new leg from time ``t`` (s) on from every other vehicle on
    its current legs, over the rest of the flight (parked vehicles
    included, up to the latest arrival and ``arrival``)."""
    if scale is None:
        scale = max(new.path.length, *(ls[-1].path.length for ls in legs))
    horizon = max(new.t_end, arrival if arrival is not None else 0.0, *(ls[-1].t_end for ls in legs))
    for j in range(sc.n):
        if j == i:
            continue
        d, _, ok = _pair_separation([new], legs[j], t, horizon)
        if not ok or not is_separated(d, sc.d_sep, scale):
            return False
    return True
