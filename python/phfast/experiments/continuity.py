"""G1 against G2 joins: the curvature jumps of the paper's (G1) waypoint
paths, and what curvature continuity costs, over a sweep of heading pairs.

Like with like: lengths and energies are compared over the pairs where both
continuities are feasible. Jumps are relative to ``kappa_max``: a jump
``dk`` at speed ``V`` is a step of ``V^2 dk`` in lateral acceleration (a
bank-angle step a fixed-wing autopilot cannot fly)."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from typing import Any

import numpy as np

from .. import args as v
from ..planning import PlanResult
from .cluster import check_where, task_map
from .scenes import Scenario

__all__ = ["CONTINUITY_METHOD", "continuity_study"]

#: The planner compared: the waypoint method's default rule, G1 then G2.
CONTINUITY_METHOD: dict[str, Any] = {"method": "waypoint", "rule": "auto"}


def _plans(sc: Scenario, sd: float, gd: float) -> dict[str, PlanResult]:
    s = sc.with_headings(sd, gd)
    opts = {k: val for k, val in CONTINUITY_METHOD.items() if k != "method"}
    return {c: s.plan(CONTINUITY_METHOD["method"], continuity=c, **opts) for c in ("G1", "G2")}


#: What the study keeps of a plan: feasible, length (m), bending energy
#: (1/m), whether it is feasible with a join, its curvature jump (1/m) and
#: max curvature rate (1/m^2).
_Record = tuple[bool, float, float, bool, float, float]


def _record(r: PlanResult) -> _Record:
    joined = r.feasible and r.path is not None and len(r.path.segments) > 1
    return (r.feasible, r.length, r.bending_energy, joined, r.curvature_jump, r.max_curvature_rate)


def _row(sc: Scenario, sd: float, gdeg: np.ndarray) -> list[dict[str, _Record]]:
    """One start heading against every goal heading (a worker's task)."""
    return [{c: _record(r) for c, r in _plans(sc, float(sd), float(gd)).items()} for gd in gdeg]


def continuity_study(
    sc: Scenario,
    start_deg: Sequence[float] | np.ndarray,
    goal_deg: Sequence[float] | np.ndarray,
    progress: Callable[[int, int], Any] | None = None,
    workers: int = 1,
    executor: Executor | None = None,
) -> list[dict[str, Any]]:
    """Plans every (start heading, goal heading) pair (degrees) of ``sc``
    with G1 and with G2 joins; one row per continuity: pairs, feasible
    count and fraction; over the pairs feasible with both, mean and worst
    length (m) and bending energy (1/m); over its feasible pairs with a
    join, the curvature jump relative to ``kappa_max`` (median, largest,
    share above 0.5) and the max curvature rate (1/m^2, median and largest).
    Rows of start headings run on ``executor`` or ``workers`` processes as
    for :func:`~.sweeps.sweep` (default: in this process); the numbers do
    not depend on where."""
    if not isinstance(sc, Scenario):
        raise TypeError(f"sc must be an experiments.Scenario, got {v.describe(sc)}")
    sdeg = v.as_real_array(start_deg, "start_deg", (None,), min_len=1, max_len=v.MAX_PAIRS)
    gdeg = v.as_real_array(goal_deg, "goal_deg", (None,), min_len=1, max_len=v.MAX_PAIRS)
    v.check_size(len(sdeg) * len(gdeg), "start_deg x goal_deg", v.MAX_PAIRS, "heading pairs")
    v.check_callable(progress, "progress")
    workers = check_where(workers, executor)
    kmax = sc.kappa_max if sc.kappa_max is not None else math.nan
    rec: dict[str, list[_Record]] = {"G1": [], "G2": []}
    total = len(sdeg) * len(gdeg)
    with task_map(workers, executor, len(sdeg)) as run:
        for i, row in enumerate(run(_row, *zip(*[(sc, sd, gdeg) for sd in sdeg]))):
            for pair in row:
                for c, r in pair.items():
                    rec[c].append(r)
            if progress is not None:
                progress((i + 1) * len(gdeg), total)
    both = np.array([a[0] and b[0] for a, b in zip(rec["G1"], rec["G2"])], bool)
    rows = []
    for c, rs in rec.items():
        feas = np.array([r[0] for r in rs], bool)
        length = np.array([r[1] for r in rs])[both]
        energy = np.array([r[2] for r in rs])[both]
        joined = [r for r in rs if r[3]]
        jumps = np.array([r[4] for r in joined]) / kmax
        rates = np.array([r[5] for r in joined])
        stat = lambda a, f: float(f(a)) if a.size else math.nan  # noqa: E731
        rows.append({
            "continuity": c,
            "pairs": len(rs),
            "feasible": int(feas.sum()),
            "feasible_fraction": float(feas.mean()),
            "pairs feasible with both": int(both.sum()),
            "mean_length_m (both)": stat(length, np.mean),
            "worst_length_m (both)": stat(length, np.max),
            "mean_energy_per_m (both)": stat(energy, np.mean),
            "worst_energy_per_m (both)": stat(energy, np.max),
            "paths with a join": len(joined),
            "median jump / kappa_max": stat(jumps, np.median),
            "largest jump / kappa_max": stat(jumps, np.max),
            "share of jumps > 0.5 kappa_max": stat(jumps, lambda a: np.mean(a > 0.5)),
            "median max_curvature_rate_per_m2": stat(rates, np.median),
            "largest max_curvature_rate_per_m2": stat(rates, np.max),
        })
    return rows
