"""The methods compared on one scene, and their table.

Two definitions of *feasible* are reported side by side everywhere:

* **any length** — the path keeps ``d_safe`` from every obstacle and obeys
  ``kappa_max`` (:mod:`phfast.planning.verify`);
* **capped** — the same, and its length is at most ``CAP_RATIO x L_free``,
  ``L_free`` the shortest flyable single quintic between the poses with the
  obstacles ignored (:func:`phfast.planning.free_length`): a path a planner
  would fly, not a loop many chords long.
"""

from __future__ import annotations

import math
import time
from typing import Any

from collections.abc import Mapping

from .. import args as v
from ..errors import InvalidInputError
from ..planning import PlanResult, free_length
from .scenes import Scenario

__all__ = ["CAP_RATIO", "METHODS", "PAPER_RULE", "capped_ok", "run_methods", "method_table"]

CAP_RATIO = 1.25

#: The label of the paper's own method, literally.
PAPER_RULE = "waypoint, paper rule (literal)"

#: Methods compared on the paper's scene: label -> plan() arguments. The
#: paper's baseline and method first, then phfast's extensions.
METHODS: dict[str, dict[str, Any]] = {
    "direct PH quintic": {"method": "direct"},
    "baseline, least energy": {"method": "curvature", "objective": "energy"},
    "baseline, least energy, L <= 1.25 L_free": {"method": "curvature", "objective": "energy", "max_length_ratio": CAP_RATIO},
    "baseline, shortest": {"method": "curvature", "objective": "length"},
    PAPER_RULE: {"method": "waypoint", "rule": "paper", "continuity": "G1"},
    "waypoint, extended rule": {"method": "waypoint", "rule": "extended", "continuity": "G1"},
    "waypoint, tangent rule": {"method": "waypoint", "rule": "tangent", "continuity": "G1"},
    "waypoint, search": {"method": "waypoint", "rule": "search", "continuity": "G1"},
    "plan() default (auto)": {"method": "auto"},
    "waypoint, tangent rule, G2": {"method": "waypoint", "rule": "tangent", "continuity": "G2"},
    "plan() auto, G1": {"method": "auto", "continuity": "G1"},
}


def capped_ok(r: PlanResult, l_free: float) -> bool:
    """Feasible under the capped definition."""
    if not isinstance(r, PlanResult):
        raise TypeError(f"r must be a PlanResult, got {v.describe(r)}")
    if not v.is_real(l_free):
        raise TypeError(f"l_free must be a length > 0 (m, inf allowed), got {v.describe(l_free)}")
    if not float(l_free) > 0:
        raise InvalidInputError(f"l_free must be a length > 0 (m, inf allowed), got {l_free!r}")
    return bool(r.feasible and r.length <= CAP_RATIO * l_free * (1 + 1e-9))


def run_methods(sc: Scenario, methods: dict[str, dict[str, Any]] | None = None) -> dict[str, tuple[PlanResult, float]]:
    """Plans ``sc`` with each method: label -> (result, seconds)."""
    from .sweeps import check_methods

    if not isinstance(sc, Scenario):
        raise TypeError(f"sc must be an experiments.Scenario, got {v.describe(sc)}")
    chosen = check_methods(methods if methods is not None else METHODS, ("auto", "direct", "curvature", "waypoint"))
    out: dict[str, tuple[PlanResult, float]] = {}
    for label, args in chosen.items():
        args = dict(args)
        method = args.pop("method")
        t0 = time.perf_counter()
        r = sc.plan(method, **args)
        out[label] = (r, time.perf_counter() - t0)
    return out


def method_table(sc: Scenario, results: dict[str, tuple[PlanResult, float]]) -> list[dict[str, Any]]:
    """Rows: method, feasible (any length), feasible (capped), length and
    length / L_free, bending energy, max curvature, clearance, waypoints,
    iterations, time, reason."""
    if not isinstance(sc, Scenario):
        raise TypeError(f"sc must be an experiments.Scenario, got {v.describe(sc)}")
    if not isinstance(results, Mapping):
        raise TypeError(f"results must be a dict of label -> (PlanResult, seconds), got {v.describe(results)}")
    for label, item in results.items():
        if not (isinstance(item, tuple) and len(item) == 2 and isinstance(item[0], PlanResult) and v.is_real(item[1])):
            raise TypeError(f"results[{label!r}] must be (PlanResult, seconds), got {v.describe(item)}")
    l_free = free_length(sc.start, sc.goal, sc.kappa_max)
    rows = []
    for label, (r, dt) in results.items():
        rows.append(
            {
                "method": label,
                "feasible": r.feasible,
                f"feasible, L <= {CAP_RATIO} L_free": capped_ok(r, l_free),
                "length_m": r.length,
                "L / L_free": r.length / l_free if math.isfinite(l_free) else math.nan,
                "bending_energy_per_m": r.bending_energy,
                "max_curvature_per_m": r.max_curvature,
                "min_clearance_m": r.min_clearance,
                "continuity": r.continuity,
                "curvature_jump_per_m": r.curvature_jump,
                "max_curvature_rate_per_m2": r.max_curvature_rate,
                "waypoints": len(r.waypoints),
                "iterations": r.iterations,
                "time_ms": dt * 1e3,
                "reason": r.reason or "",
            }
        )
    return rows
