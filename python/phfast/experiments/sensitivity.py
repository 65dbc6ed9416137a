"""How the verdicts move with the two bounds the paper does not give:
``kappa_max`` and ``d_safe``, on the paper's scene and on a first-quadrant
sweep, under both definitions of feasible."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from typing import Any

import math

import numpy as np

from .. import args as v
from ..planning import free_length, plan_curvature, plan_waypoint
from .claims import band_row, claim1
from .methods import capped_ok
from .scenes import Scenario
from .sweeps import SWEEP_METHODS, sweep

__all__ = ["KAPPAS", "D_SAFES", "sensitivity"]

KAPPAS = (0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5)
D_SAFES = (0.5, 1.0, 2.0)


def _values(value: Any, name: str) -> list[float]:
    if (
        isinstance(value, (str, bytes))
        or not isinstance(value, (Sequence, np.ndarray))
        or (isinstance(value, np.ndarray) and value.ndim != 1)
        or len(value) == 0
    ):
        raise TypeError(f"{name} must be a non-empty sequence of numbers, got {v.describe(value)}")
    return [v.real(x, f"{name}[{i}]") for i, x in enumerate(value)]


def sensitivity(
    sc: Scenario,
    q1_step: float = 10.0,
    kappas: Sequence[float] = KAPPAS,
    d_safes: Sequence[float] = D_SAFES,
    progress: Callable[[int, int], None] | None = None,
    workers: int = 2,
    executor: Executor | None = None,
) -> list[dict[str, Any]]:
    """One row per (d_safe, kappa_max): on the scene, whether the baseline,
    the paper's literal rule and phfast's default rule are feasible (both
    definitions) and claim 1's verdict; on the first-quadrant sweep (step
    ``q1_step`` degrees), claim 3's numbers and verdicts. ``workers`` and
    ``executor`` as for :func:`~.sweeps.sweep`."""
    if not isinstance(sc, Scenario):
        raise TypeError(f"sc must be an experiments.Scenario, got {v.describe(sc)}")
    step = v.real(q1_step, "q1_step", lo=0.0, hi=90.0, lo_open=True, unit="deg")
    ks = _values(kappas, "kappas")
    ds = _values(d_safes, "d_safes")
    for i, kv in enumerate(ks):
        v.check_positive(kv, f"kappas[{i}]")
    for i, dv in enumerate(ds):
        v.distance(dv, f"d_safes[{i}]")
    n_q1 = math.ceil(90.0 / step)
    v.check_size(n_q1 * n_q1 * len(ks) * len(ds), "q1_step", v.MAX_PAIRS, "heading pairs (over every kappa_max x d_safe)")
    v.check_callable(progress, "progress")
    v.check_count(workers, "workers", 1, maximum=v.MAX_WORKERS)
    q1 = np.arange(0.0, 90.0, step)
    rows = []
    for d_safe in ds:
        for kappa in ks:
            s = sc.with_bounds(kappa, d_safe)
            l_free = free_length(s.start, s.goal, kappa)
            base = plan_curvature(s.start, s.goal, s.obstacles, kappa, d_safe, objective="length", explain=False)
            paper = plan_waypoint(s.start, s.goal, s.obstacles, kappa, d_safe, rule="paper")
            auto = plan_waypoint(s.start, s.goal, s.obstacles, kappa, d_safe, rule="auto")
            sw = sweep(s, q1, q1, SWEEP_METHODS, progress=progress, workers=workers, executor=executor)
            row: dict[str, Any] = {"d_safe_m": d_safe, "kappa_max_per_m": kappa}
            for d in ("any", "capped"):
                ok = (lambda r: r.feasible) if d == "any" else (lambda r: capped_ok(r, l_free))
                row[f"scene baseline ({d})"] = ok(base)
                row[f"scene paper rule ({d})"] = ok(paper)
                row[f"scene auto ({d})"] = ok(auto)
                row[f"claim 1 ({d})"] = claim1(base, d, l_free)[0]
                band = band_row(sw, d)
                row[f"Q1 baseline in band ({d})"] = band["baseline inside band"]
                row[f"Q1 baseline outside ({d})"] = band["outside"]
                row[f"claim 3 band ({d})"] = band["band verdict"]
                row[f"Q1 paper rule ({d})"] = band["paper rule: all angles"]
                row[f"Q1 auto ({d})"] = band["waypoint, auto rule: all angles"]
            rows.append(row)
    return rows
