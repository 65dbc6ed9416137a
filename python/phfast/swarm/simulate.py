"""Flight simulation: pop-up sensing, in-flight re-planning and the
certified checks of the flown swarm.

**Sensing** is event-driven: the exact first point of each vehicle's
current leg within ``sensor_range`` of each pop-up it has not seen yet,
earliest first. A detected pop-up that keeps ``d_safe`` from the rest of the
vehicle's leg changes nothing; otherwise that vehicle alone re-plans from
its pose there (:func:`_replan`: G1 at the switch, the common arrival time
kept, moving obstacles and the separation to every other vehicle
re-checked), or, with ``replan=False`` or no re-plan found, flies on and the
flight is infeasible.

**Checks** of the flown legs (see :mod:`.timeline` for the motion model:
constant-speed legs; a vehicle holds its start pose before take-off and is
*parked* at its goal, a static point, after its arrival), over the whole
flight ``[0, max(arrival time of the plan, of every vehicle)]``:

* ``min_separation``: for every pair of vehicles the flight is cut into
  windows in which each of the two is either on one leg or parked. Two
  flying legs: ``_core.timed_separation`` from the arc lengths both legs
  have at the window's start, over the window (a leg running past the
  window is cut there with ``sub_path``); flying against parked: the exact
  clearance of the piece of the leg flown in the window to a point
  obstacle (a ``Circle`` of radius 1e-300 m) at the parked vehicle; both
  parked: their distance. Every value is a distance the two vehicles really
  have at one time, at most the core's tolerance (1e-9 of the scene) above
  the true minimum.
* ``min_clearance``: the exact clearance of every flown leg to the static
  obstacles and the pop-ups; the certified closest approach of every leg to
  every moving obstacle (the obstacle seen from the leg's start time), and
  for a parked vehicle a lower bound (distance at the window's start minus
  how far the obstacle can move in it).
* The verdicts use the one tolerance rule of :mod:`phfast.planning.verify`:
  :func:`~phfast.planning.verify.is_clear` with a vehicle's own scale (the
  longest of its planned path and its flown legs) for every clearance, also
  for "does the pop-up touch the rest of the path" (so touching, with
  ``d_safe = 0``, is a contact and triggers a re-plan);
  :func:`~phfast.planning.verify.is_separated` with the longest such scale
  of the swarm for every separation.

Nothing here depends on ``dt``: it only sets the output samples
``Timeline.times`` / ``positions`` (and so the animation).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import _core
from .._core import PHPath, Pose
from ..errors import InvalidInputError
from ..geometry import Circle, MovingObstacle, Obstacle, moving_clearance
from ..planning import Method, min_path_clearance, plan
from ..planning.verify import is_clear, is_separated
from .reshape import lengthen_to
from .results import SwarmPlan
from .scenario import SwarmScenario
from .timeline import Event, Leg, Timeline, _leg_positions

__all__ = ["simulate"]

#: Radius (m) of the point obstacle that stands for a parked vehicle.
POINT_RADIUS = 1e-300


@dataclass(frozen=True)
class _Phase:
    """A vehicle over ``[ta, tb]`` (s): flying ``leg``, or parked at ``point``."""

    ta: float
    tb: float
    leg: Leg | None
    point: tuple[float, float]


def _end_point(leg: Leg) -> tuple[float, float]:
    p = leg.path.point_at_length(leg.path.length)
    return (float(p[0]), float(p[1]))


def _phases(legs: Sequence[Leg], t_from: float, t_to: float) -> list[_Phase]:
    """The flight of one vehicle over ``[t_from, t_to]`` as flying / parked
    phases, in time order (the motion model of :mod:`.timeline`)."""
    raw: list[_Phase] = []
    p0 = legs[0].path.point_at_length(0.0)
    raw.append(_Phase(-math.inf, legs[0].t0, None, (float(p0[0]), float(p0[1]))))
    for k, leg in enumerate(legs):
        nxt = legs[k + 1].t0 if k + 1 < len(legs) else math.inf
        stop = min(leg.t_end, nxt)
        if stop > leg.t0:
            raw.append(_Phase(leg.t0, stop, leg, (math.nan, math.nan)))
        if nxt > leg.t_end:
            raw.append(_Phase(max(leg.t_end, leg.t0), nxt, None, _end_point(leg)))
    out = []
    for ph in raw:
        ta, tb = max(ph.ta, t_from), min(ph.tb, t_to)
        if tb > ta:
            out.append(_Phase(ta, tb, ph.leg, ph.point))
    return out


def _flown_piece(leg: Leg, ta: float, tb: float) -> tuple[PHPath | None, float, float]:
    """The piece of ``leg`` flown in ``[ta, tb]``: ``(path or None for a
    single point, s at ta, s at tb)``."""
    s0, s1 = leg.s_at(ta), leg.s_at(tb)
    if not s1 > s0:
        return None, s0, s0
    if s0 <= 0.0 and s1 >= leg.path.length:
        return leg.path, s0, s1
    return leg.path.sub_path(s0, s1), s0, s1


def _point_distance(leg: Leg, ta: float, tb: float, point: tuple[float, float]) -> tuple[float, float, bool]:
    """Minimum distance (m) between a vehicle flying ``leg`` in ``[ta, tb]``
    and a static ``point``, with its time (s): exact clearance to a point
    obstacle."""
    s0, s1 = leg.s_at(ta), leg.s_at(tb)
    if s1 - s0 <= 1e-12 * max(1.0, leg.path.length):
        # a piece too short to cut: its distance is within s1 - s0 of its start's
        p = leg.path.point_at_length(s0)
        d0 = math.hypot(float(p[0]) - point[0], float(p[1]) - point[1])
        return max(0.0, d0 - (s1 - s0)), ta, True
    piece, _, _ = _flown_piece(leg, ta, tb)
    assert piece is not None
    c = piece.clearance(Circle(point, POINT_RADIUS))
    d = c.distance + POINT_RADIUS if c.distance > 0.0 else 0.0
    return d, ta + c.s / leg.speed, True


def _pair_separation(
    legs_a: Sequence[Leg], legs_b: Sequence[Leg], t_from: float, t_to: float
) -> tuple[float, float, bool]:
    """Certified minimum distance (m) between two vehicles over ``[t_from,
    t_to]`` (s), the time it happens and whether every search certified its
    result (see the module docstring)."""
    pa, pb = _phases(legs_a, t_from, t_to), _phases(legs_b, t_from, t_to)
    best, when, certified = math.inf, t_from, True
    i = j = 0
    while i < len(pa) and j < len(pb):
        a, b = pa[i], pb[j]
        ta, tb = max(a.ta, b.ta), min(a.tb, b.tb)
        if tb > ta:
            d, t, ok = _window_distance(a, b, ta, tb)
            certified &= ok
            if d < best:
                best, when = d, t
        if a.tb <= b.tb:
            i += 1
        else:
            j += 1
    return best, when, certified


def _window_distance(a: _Phase, b: _Phase, ta: float, tb: float) -> tuple[float, float, bool]:
    if a.leg is not None and b.leg is not None:
        ds_a, ds_b = a.leg.s_at(tb) - a.leg.s_at(ta), b.leg.s_at(tb) - b.leg.s_at(ta)
        if max(ds_a, ds_b) <= 1e-12 * max(1.0, a.leg.path.length, b.leg.path.length):
            # a window too short to cut (rounding at a switch): the distance
            # at its start, less how far both move in it
            pa = a.leg.path.point_at_length(a.leg.s_at(ta))
            pb = b.leg.path.point_at_length(b.leg.s_at(ta))
            d0 = math.hypot(float(pa[0] - pb[0]), float(pa[1] - pb[1]))
            return max(0.0, d0 - ds_a - ds_b), ta, True
        flights = []
        for leg in (a.leg, b.leg):
            s0 = leg.s_at(ta)
            if (leg.path.length - s0) / leg.speed > (tb - ta) * (1 + 1e-9) + 1e-12:
                # the leg runs on past the window: fly only the piece in it
                piece, _, _ = _flown_piece(leg, ta, tb)
                if piece is not None:
                    flights.append((piece, 0.0))
                    continue
            flights.append((leg.path, s0))
        (path_a, s0_a), (path_b, s0_b) = flights
        r = _core.timed_separation(path_a, a.leg.speed, path_b, b.leg.speed, s0_a, s0_b)
        return r.distance, ta + r.time, r.certified
    if a.leg is not None:
        return _point_distance(a.leg, ta, tb, b.point)
    if b.leg is not None:
        return _point_distance(b.leg, ta, tb, a.point)
    return math.hypot(a.point[0] - b.point[0], a.point[1] - b.point[1]), ta, True


def _leg_moving_clearance(leg: Leg, m: MovingObstacle) -> tuple[float, bool]:
    """Certified closest approach (m) of a leg to a moving obstacle, the
    obstacle seen from the leg's start time."""
    if leg.path.length <= 0:
        return math.inf, True
    mc = moving_clearance(leg.path, leg.speed, m.from_time(leg.t0))
    return mc.distance, mc.certified


def _parked_moving_clearance(ph: _Phase, m: MovingObstacle) -> float:
    """A lower bound (m) of the distance between a parked vehicle and a
    moving obstacle over the phase: at its start, less the obstacle's
    largest displacement in it."""
    d0 = m.at(ph.ta).distance_to(ph.point)
    return max(0.0, d0 - m.max_speed(ph.tb) * (ph.tb - ph.ta))


def _scale(swarm: SwarmPlan, legs: Sequence[Leg], i: int) -> float:
    """Vehicle ``i``'s scale (m) of the tolerance rule: the longest of its
    planned path and its flown legs (1 m at least)."""
    return max(1.0, swarm.vehicles[i].path.length, *(leg.path.length for leg in legs))


def simulate(
    swarm: SwarmPlan,
    dt: float = 0.05,
    replan: bool = True,
    progress: Callable[[int, int], None] | None = None,
) -> Timeline:
    """Flies the plan (see the module docstring): event-driven sensing of the
    pop-up obstacles, re-planning of a vehicle whose remaining path a
    detected pop-up blocks (``replan``), and certified separation and
    clearance checks of the flown legs. ``dt`` (s) only sets the sampling of
    ``Timeline.times`` / ``positions``; the result's metrics and verdict do
    not depend on it. ``progress(done, total)`` is called once, at the end."""
    if not isinstance(swarm, SwarmPlan):
        raise TypeError(f"swarm must be a SwarmPlan (from plan_swarm), got {type(swarm).__name__}")
    sc = swarm.scenario
    if not swarm.feasible:
        raise InvalidInputError(f"cannot fly an infeasible plan: {swarm.reason}")
    if isinstance(dt, bool) or not isinstance(dt, (int, float)) or not (dt > 0 and math.isfinite(dt)):
        raise InvalidInputError(f"dt must be finite and > 0, got {dt!r}")
    T = swarm.arrival_time
    legs = [[Leg(v.path, v.speed, 0.0)] for v in swarm.vehicles]
    known = [list(sc.obstacles) for _ in range(sc.n)]
    # what each vehicle calls the obstacles it knows, for the reasons
    names = [[f"obstacle {k}" for k in range(len(sc.obstacles))] for _ in range(sc.n)]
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
        s_det = leg.s_at(t_det)
        pd = leg.path.point_at_length(s_det)
        at = (float(pd[0]), float(pd[1]))
        events.append(Event(t_det, i, "detected", f"pop-up obstacle {j}", at))
        known[i].append(pop)
        names[i].append(f"pop-up obstacle {j}")
        rest = leg.path.sub_path(s_det, leg.path.length) if s_det < leg.path.length * (1 - 1e-12) else None
        if rest is None or is_clear(min_path_clearance(rest, [pop]), sc.d_safe, _scale(swarm, legs[i], i)):
            continue  # the obstacle keeps d_safe from the remaining path
        if not replan:
            feasible, reason = False, f"vehicle {i} meets pop-up obstacle {j} and re-planning is off"
            continue
        new_leg, why = _replan(sc, swarm, legs, i, t_det, s_det, known[i], names[i])
        if new_leg is None:
            events.append(Event(t_det, i, "replan-failed", why, at))
            feasible, reason = False, f"vehicle {i}: {why}"
            continue
        # Cut the old leg at the switch and fly the new one from there.
        legs[i][-1] = Leg(leg.path.sub_path(0.0, s_det), leg.speed, leg.t0) if s_det > 0 else leg
        legs[i].append(new_leg)
        events.append(Event(t_det, i, "replanned", why, at))
    if progress:
        progress(steps, steps)
    times = np.linspace(0.0, T, max(2, steps + 1))
    positions = np.stack([_leg_positions(legs[i], times) for i in range(sc.n)])
    arrival = np.array([legs[i][-1].t_end for i in range(sc.n)])
    for i in range(sc.n):
        events.append(Event(float(arrival[i]), i, "arrived", "", _end_point(legs[i][-1])))
    events.sort(key=lambda e: (e.time, e.vehicle))
    horizon = max(T, float(arrival.max()))
    scales = [_scale(swarm, legs[i], i) for i in range(sc.n)]
    uncertified: list[str] = []
    # Separation: certified, every pair over the whole flight.
    min_sep, worst_pair, worst_time = math.inf, (0, 0), 0.0
    for a in range(sc.n):
        for b in range(a + 1, sc.n):
            d, t, ok = _pair_separation(legs[a], legs[b], 0.0, horizon)
            if not ok:
                uncertified.append(f"the separation of vehicles {a},{b}")
            if d < min_sep:
                min_sep, worst_pair, worst_time = d, (a, b), t
    # Clearance: exact to the static obstacles and pop-ups, certified to the
    # moving ones; per vehicle, for its own scale.
    all_obs: list[Obstacle] = list(sc.obstacles) + list(sc.popups)
    all_names = [f"obstacle {k}" for k in range(len(sc.obstacles))] + [f"pop-up obstacle {j}" for j in range(len(sc.popups))]
    clear: list[tuple[float, str]] = []  # per vehicle: smallest clearance, to what
    for i in range(sc.n):
        c, near = math.inf, ""
        for leg in legs[i]:
            if all_obs:
                d, k = leg.path.min_clearance(all_obs)
                if d < c:
                    c, near = d, all_names[k]
        for k, m in enumerate(sc.moving):
            for leg in legs[i]:
                d, ok = _leg_moving_clearance(leg, m)
                if d < c:
                    c, near = d, f"moving obstacle {k}"
                if not ok:
                    uncertified.append(f"vehicle {i}'s clearance to moving obstacle {k}")
            for ph in _phases(legs[i], 0.0, horizon):
                if ph.leg is None:
                    d = _parked_moving_clearance(ph, m)
                    if d < c:
                        c, near = d, f"moving obstacle {k} (parked)"
        clear.append((c, near))
    min_clear = min((c for c, _ in clear), default=math.inf)
    feasible = bool(feasible)
    if feasible:
        for i, (c, near) in enumerate(clear):
            if not is_clear(c, sc.d_safe, scales[i]):
                feasible = False
                reason = (
                    f"vehicle {i} touches {near} in flight (clearance {c:.4g} m)"
                    if c <= 0.0
                    else f"vehicle {i}: clearance {c:.4g} m to {near} < d_safe {sc.d_safe:g} m in flight"
                )
                break
    if feasible and sc.n > 1 and not is_separated(min_sep, sc.d_sep, max(scales)):
        a, b = worst_pair
        feasible, reason = False, (
            f"separation {min_sep:.4g} m < d_sep {sc.d_sep:g} m in flight: "
            f"vehicles {a},{b} at t = {worst_time:.4g} s"
        )
    if feasible and uncertified:
        feasible, reason = False, f"{uncertified[0]} could not be certified"
    return Timeline(times, positions, legs, events, arrival, min_sep, min_clear, feasible, reason)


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
    goal = sc.goals[i]
    remaining = swarm.arrival_time - t
    if remaining <= 0:
        return None, "no time left to re-plan"
    target = leg.speed * remaining
    reasons: list[str] = []  # why each attempt failed, reported together
    # The default planner first, then the other waypoint rules: each gives a
    # differently shaped path, which may keep the separation where another
    # does not. A round whose candidates come too close to another vehicle or
    # to a moving obstacle adds stand-ins for them where they are at the
    # closest approach (the space-time planner's treatment) for the next round.
    attempts: tuple[tuple[Method, dict[str, Any]], ...] = (
        ("auto", {}), ("waypoint", {"rule": "search"}), ("waypoint", {"rule": "extended"})
    )
    standins: list[Obstacle] = []
    for _round in range(_REPLAN_ROUNDS):
        new_standins: list[Obstacle] = []
        for method, opts in attempts:
            obstacles = known + standins
            r = plan(here, goal, obstacles, sc.kappa_max, sc.d_safe, method, **opts)
            if not r.feasible or r.path is None:
                why = _rename_obstacles(r.reason, names + [f"stand-in {k}" for k in range(len(standins))])
                reasons.append(f"no feasible path from the current pose ({opts.get('rule', method)}): {why}")
                continue
            candidates: list[tuple[PHPath, float]] = []
            if r.path.length <= target:
                for ratio in (1.0, 0.6, 1.6, 0.4, 2.5):
                    q = lengthen_to(r.path, target, obstacles, sc.kappa_max, sc.d_safe, ratio=ratio)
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
    return None, "; ".join(dict.fromkeys(reasons)) or "no feasible path from the current pose"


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
        stand = seen.at(mc.time).inflated(grow)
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
