"""Offline cooperative planning: ``plan_swarm``."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import cast

import numpy as np

from .._core import PHPath
from ..geometry import Obstacle, moving_clearance
from ..planning import PlanResult, min_path_clearance, plan
from ..planning.verify import clear_mask
from .arrival import assign_arrival
from .deconflict import deconflict
from .results import SwarmPlan, VehiclePlan
from .scenario import SwarmScenario

__all__ = ["plan_swarm"]


def _virtual_obstacles(sc: SwarmScenario, path: PHPath, speed: float, known: list[Obstacle]) -> list[Obstacle]:
    """Static stand-ins for the moving obstacles this vehicle would meet: the
    obstacle where it is at the time of closest approach, grown by how far
    it moves in the time the vehicle needs to pass it."""
    extra = []
    for m in sc.moving:
        mc = moving_clearance(path, speed, m)
        if mc.distance < sc.d_safe:
            (_, r) = m.shape.enclosing_circle()
            pass_time = (2 * (r + sc.d_safe)) / speed
            extra.append(m.at(mc.time).inflated(m.max_speed(path.length / speed) * pass_time))
    return extra


def _plan_vehicle(sc: SwarmScenario, i: int, obstacles: list[Obstacle]) -> PlanResult:
    return plan(sc.starts[i], sc.goals[i], obstacles, sc.kappa_max, sc.d_safe, "auto")


def plan_swarm(scenario: SwarmScenario, progress: Callable[[str], None] | None = None) -> SwarmPlan:
    """Offline cooperative plan (see the module docstring)."""
    if not isinstance(scenario, SwarmScenario):
        raise TypeError(f"scenario must be a SwarmScenario, got {type(scenario).__name__}")
    sc = scenario
    repairs: list[str] = []
    known: list[list[Obstacle]] = [list(sc.obstacles) for _ in range(sc.n)]
    speeds_guess = [sc.speed] * sc.n
    mode = getattr(sc, "arrival", "auto")

    def assign(ps: list[PHPath]):
        return assign_arrival(sc, ps, known, repairs, mode)

    for _round in range(4):
        results = []
        for i in range(sc.n):
            r = _plan_vehicle(sc, i, known[i])
            # Moving obstacles: re-plan around their stand-ins (a few rounds).
            for _ in range(3):
                if not sc.moving or r.path is None:
                    break
                extra = _virtual_obstacles(sc, r.path, speeds_guess[i], known[i])
                if not extra:
                    break
                known[i] = known[i] + extra
                repairs.append(f"vehicle {i}: re-planned around {len(extra)} moving obstacle(s)")
                r = _plan_vehicle(sc, i, known[i])
            results.append(r)
        bad = [i for i, r in enumerate(results) if not r.feasible]
        if bad:
            i = bad[0]
            return _infeasible(sc, results, repairs, f"vehicle {i} has no feasible path: {results[i].reason}")
        # Every result is feasible here, and a feasible result has a path.
        eq = assign([cast(PHPath, r.path) for r in results])
        if isinstance(eq, str):
            return _infeasible(sc, results, repairs, eq)
        paths, speeds, arrival = eq
        # The final speeds may differ from the cruise speed the moving
        # obstacles were avoided at: check again, and go round if needed.
        moved = False
        for i in range(sc.n):
            if sc.moving and _virtual_obstacles(sc, paths[i], speeds[i], known[i]):
                speeds_guess[i] = speeds[i]
                moved = True
        if not moved:
            break
    # No inter-collision: certified pairwise separations, repaired pairwise.
    paths, speeds, arrival, seps = deconflict(sc, paths, speeds, arrival, known, repairs, assign)
    def clearance(i: int) -> float:
        # Real obstacles only (the moving ones in time), not their stand-ins.
        c = min_path_clearance(paths[i], sc.obstacles)
        for m in sc.moving:
            c = min(c, moving_clearance(paths[i], speeds[i], m).distance)
        return c

    vehicles = tuple(
        VehiclePlan(i, paths[i], speeds[i], results[i], clearance(i), paths[i].max_curvature) for i in range(sc.n)
    )
    ok = bool(sc.n < 2 or bool(clear_mask(seps[np.triu_indices(sc.n, 1)], sc.d_sep, max(p.length for p in paths)).all()))
    reason = None if ok else f"minimum separation {seps.min():.4g} m < d_sep = {sc.d_sep} m could not be repaired"
    # Moving obstacles, at the final speeds (which may differ from cruise).
    for veh in vehicles:
        for k, m in enumerate(sc.moving):
            mc = moving_clearance(veh.path, veh.speed, m)
            if mc.distance < sc.d_safe and ok:
                ok, reason = False, (
                    f"vehicle {veh.index} comes within {mc.distance:.4g} m of moving obstacle {k} "
                    f"at t = {mc.time:.4g} s (d_safe = {sc.d_safe} m)"
                )
    return SwarmPlan(sc, vehicles, arrival, seps, tuple(repairs), ok, reason)


def _infeasible(sc: SwarmScenario, results: list[PlanResult], repairs: list[str], reason: str) -> SwarmPlan:
    vehicles = tuple(
        VehiclePlan(i, r.path, sc.speed, r, r.min_clearance, r.max_curvature) for i, r in enumerate(results) if r.path is not None
    )
    n = len(vehicles)
    return SwarmPlan(sc, vehicles, math.nan, np.full((n, n), np.inf), tuple(repairs), False, reason)
