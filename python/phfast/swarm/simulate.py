"""Flight simulation: pop-up sensing, in-flight re-planning and the
certified checks of the flown swarm.

**Sensing** is event-driven: the exact first point of each vehicle's
current leg within ``sensor_range`` of each pop-up it has not seen yet,
earliest first. A detected pop-up that keeps ``d_safe`` from the rest of the
vehicle's leg changes nothing; otherwise that vehicle alone re-plans from
its pose there (:func:`_replan`: G2 at the switch, its curvature held, or
G1 with the step in the event when no path holds it; the common arrival
time kept, moving obstacles and the separation to every other vehicle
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
from collections.abc import Callable
from typing import Any

import numpy as np

from .. import args
from ..errors import InvalidInputError
from ..geometry import Obstacle
from ..planning import min_path_clearance
from ..planning.verify import is_clear, is_separated
from .flight_checks import _end_point, _leg_moving_clearance, _pair_separation, _parked_moving_clearance, _phases, _scale
from .replan import _replan
from .results import SwarmPlan
from .timeline import Event, Leg, Timeline, _leg_positions

__all__ = ["simulate"]


def sample_step(dt: Any, duration: float, vehicles: int = 1) -> float:
    """``dt`` (s) checked: finite and > 0, and at most ``args.MAX_SAMPLES``
    positions (``vehicles`` x ``duration / dt`` samples) before anything is
    allocated."""
    if isinstance(dt, (bool, np.bool_)) or not args.is_real(dt):
        raise InvalidInputError(f"dt must be finite and > 0 (s), got {args.describe(dt)}")
    step = float(dt)
    if not (step > 0 and math.isfinite(step)):
        raise InvalidInputError(f"dt must be finite and > 0, got {dt!r}")
    if math.isfinite(duration) and duration > 0:
        samples = (duration / step + 2) * max(1, vehicles)
        if not samples <= args.MAX_SAMPLES:
            least = duration * max(1, vehicles) / (args.MAX_SAMPLES - 2 * max(1, vehicles))
            raise InvalidInputError(
                f"dt = {step:g} s samples the {duration:.6g} s flight of {vehicles} vehicle(s) at {samples:.4g} "
                f"positions, more than the limit {args.MAX_SAMPLES:,}: use dt >= {least:.3g} s"
            )
    return step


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
    step = sample_step(dt, swarm.arrival_time, sc.n)
    args.check_flag(replan, "replan")
    args.check_callable(progress, "progress")
    if not swarm.feasible:
        raise InvalidInputError(f"cannot fly an infeasible plan: {swarm.reason}")
    dt = step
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
