"""``plan_swarm3``: every vehicle planned by :func:`phfast.plan3`, timed for a
common arrival, its pairwise 3-D separation certified
(:mod:`.separation`) and, where a pair conflicts, repaired
(:mod:`.repair`)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from .. import args as v
from ..errors import InvalidInputError
from ..planning.verify import is_separated
from ..planning3 import Bounds3, PlanResult3, plan3
from ..planning3.api import as_pose3
from .fleet import Fleet, Scene3
from .repair import repair

__all__ = ["SwarmPlan3", "plan_swarm3"]


@dataclass(frozen=True)
class SwarmPlan3:
    """``results`` (one ``PlanResult3`` per vehicle), ``arrival_time`` (s),
    ``speeds`` (m/s), ``min_separation`` (m, the smallest sampled distance
    between two vehicles: an upper bound on the true minimum),
    ``separation_bound`` (m, a certified lower bound on it), ``closest``
    (the pair), ``separated`` (``separation_bound`` meets ``d_sep`` by the
    rule of :func:`phfast.planning.verify.is_separated`), ``feasible``
    (every plan feasible and separated), ``reason`` and ``repairs`` (one
    line per repair made, in order, each starting with its kind:
    ``"altitude: "``, ``"detour: "`` or ``"reshape: "``; empty when none
    was needed or tried)."""

    results: tuple[PlanResult3, ...]
    arrival_time: float
    speeds: tuple[float, ...]
    min_separation: float
    separation_bound: float
    closest: tuple[int, int] | None
    separated: bool
    feasible: bool
    reason: str | None
    repairs: tuple[str, ...] = ()


def _ends_too_close(sc: Scene3) -> str | None:
    """Why no repair can separate some pair: two starts or two goals (where
    the vehicles are at ``t = 0`` and ``t = T``) closer than ``d_sep``."""
    scale = max(math.dist(s.position, g.position) for s, g in zip(sc.starts, sc.goals))
    for name, poses in (("starts", sc.starts), ("goals", sc.goals)):
        for i in range(sc.n):
            for j in range(i + 1, sc.n):
                d = math.dist(poses[i].position, poses[j].position)
                if not is_separated(d, sc.d_sep, scale):
                    return (f"vehicles {i} and {j}: their {name} are {d:.6g} m apart, closer than d_sep "
                            f"{sc.d_sep:.6g} m: no repair can separate them")
    return None


def _scene(starts: Sequence[Any], goals: Sequence[Any], obstacles: Sequence[Any], kappa_max: Any, d_safe: Any,
           d_sep: Any, speed: Any, tau_max: Any, gamma_max: Any) -> Scene3:
    for name, seq in (("starts", starts), ("goals", goals)):
        if isinstance(seq, (str, bytes)) or not isinstance(seq, Sequence):
            raise TypeError(f"{name} must be a sequence of Pose3 poses, got {v.describe(seq)}")
    if len(starts) != len(goals) or not starts:
        raise InvalidInputError(f"starts and goals must be non-empty and of one length, got {len(starts)} and "
                                f"{len(goals)}")
    sep = v.distance(d_sep, "d_sep")
    spd = v.check_positive(speed, "speed")
    assert spd is not None
    kappa, d = v.check_bounds(kappa_max, d_safe)
    tau = v.check_positive(tau_max, "tau_max", allow_none=True)
    gamma = None if gamma_max is None else v.real(gamma_max, "gamma_max", lo=0.0, hi=math.pi / 2, lo_open=True,
                                                  unit="rad")
    s = tuple(as_pose3(p, f"starts[{i}]") for i, p in enumerate(starts))
    g = tuple(as_pose3(p, f"goals[{i}]") for i, p in enumerate(goals))
    if isinstance(obstacles, (str, bytes)) or not isinstance(obstacles, Sequence):
        raise TypeError(f"obstacles must be a sequence of 3-D obstacles, got {v.describe(obstacles)}")
    return Scene3(s, g, tuple(obstacles), Bounds3(kappa, d, tau, gamma), sep, spd)


def plan_swarm3(
    starts: Sequence[Any],
    goals: Sequence[Any],
    obstacles: Sequence[Any] = (),
    kappa_max: float | None = None,
    d_safe: float = 0.0,
    d_sep: float = 0.0,
    speed: float = 15.0,
    *,
    tau_max: float | None = None,
    gamma_max: float | None = None,
    repair_rounds: int | None = None,
) -> SwarmPlan3:
    """Plans every vehicle (``starts[i]`` -> ``goals[i]``, ``Pose3`` or
    ``(x, y, z, heading, pitch)``, m and rad) with :func:`phfast.plan3`
    under the same bounds (``kappa_max``, ``tau_max`` 1/m, ``gamma_max`` rad,
    ``d_safe`` m), times them for a common arrival (vehicle ``i`` at ``L_i /
    T`` m/s, ``T = max L_i / speed`` s) and certifies every pair's
    separation against ``d_sep`` (m; :mod:`phfast.swarm3.separation`).

    A conflicting pair is repaired (:mod:`phfast.swarm3.repair`: altitude
    waypoint, detour around a stand-in sphere, reshape), at most
    ``repair_rounds`` accepted repairs (None: 3 per vehicle; 0: none, the
    conflict is only reported), every repaired path re-checked exactly
    against every bound and the obstacles; the final plan is re-timed and
    every pair re-certified. An unrepaired conflict is a result naming the
    pair and the shortfall (m), never an exception; so is a vehicle ``plan3``
    finds infeasible (no repair is tried then), and two starts or two goals
    closer than ``d_sep`` (no repair can help). Bad arguments raise
    ValueError / TypeError naming them."""
    sc = _scene(starts, goals, obstacles, kappa_max, d_safe, d_sep, speed, tau_max, gamma_max)
    rounds = 3 * sc.n if repair_rounds is None else v.check_count(repair_rounds, "repair_rounds", 0, maximum=10**4)
    assert rounds is not None
    b = sc.bounds
    results = tuple(plan3(s, g, list(sc.obstacles), b.kappa_max, b.d_safe, tau_max=b.tau_max, gamma_max=b.gamma_max)
                    for s, g in zip(sc.starts, sc.goals))
    if any(r.path is None for r in results):
        i = next(k for k, r in enumerate(results) if r.path is None)
        return SwarmPlan3(results, math.nan, (), math.nan, math.nan, None, False, False,
                          f"vehicle {i}: {results[i].reason}")
    fleet = Fleet.of(results, sc.speed, sc.d_sep)
    bad = [k for k, r in enumerate(results) if not r.feasible]
    repairs: list[str] = []
    hopeless = _ends_too_close(sc)
    stuck = False
    if not bad and hopeless is None and rounds > 0 and fleet.conflicts(sc.d_sep):
        fleet, repairs, stuck = repair(sc, fleet, rounds)
        fleet = Fleet.of(fleet.results, sc.speed, sc.d_sep)  # the final timing, every pair re-certified
    return _summary(sc, fleet, bad, hopeless, repairs, stuck, rounds)


def _summary(sc: Scene3, fleet: Fleet, bad: list[int], hopeless: str | None, repairs: list[str], stuck: bool,
             rounds: int) -> SwarmPlan3:
    results = fleet.results
    pair = min(fleet.approaches, key=lambda p: fleet.approaches[p].bound, default=None)
    sampled = bound = math.inf
    if pair is not None:
        sampled, bound = fleet.approaches[pair].sampled, fleet.approaches[pair].bound
    separated = pair is None or is_separated(bound, sc.d_sep, fleet.scale)
    reason = None
    if bad:
        reason = f"vehicle {bad[0]}: {results[bad[0]].reason}"
    elif not separated and pair is not None:
        i, j = pair
        reason = (f"vehicles {i} and {j} come within {sampled:.6g} m (certified bound {bound:.6g} m, "
                  f"{sc.d_sep - bound:.6g} m short of d_sep {sc.d_sep:.6g} m)")
        if hopeless is not None:
            reason += f"; {hopeless}"
        elif rounds == 0:
            reason += "; no repair tried (repair_rounds=0)"
        elif stuck:
            reason += f"; no repair helps after {len(repairs)} repair(s)"
        else:
            reason += f"; still conflicting after the round limit ({rounds} repairs)"
    return SwarmPlan3(results, fleet.arrival, fleet.speeds, sampled, bound, pair, separated,
                      not bad and separated, reason, tuple(repairs))
