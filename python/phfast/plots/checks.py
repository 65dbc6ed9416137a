"""Verdicts of the paths drawn (stages have no PlanResult of their own):
the planners' one feasibility rule (:func:`phfast.planning.check_path`) and
a plain statement of every constraint a path violates."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from .._core import PHPath, PHQuintic
from ..planning import check_path
from .base import Scene

__all__ = ["Verdict", "judge", "same_path", "first_contact"]

Curve = PHPath | PHQuintic


class Verdict:
    """A path judged on a scene: ``ok`` (the planners' rule), its minimum
    clearance (m), max curvature (1/m) and the violated constraints."""

    def __init__(self, path: Curve, sc: Scene) -> None:
        obstacles = list(sc.obstacles)
        self.ok, self.reason, clearance = check_path(path, obstacles, sc.kappa_max, sc.d_safe)
        self.clearance = float(clearance)
        self.kappa = float(path.max_curvature)
        clear_ok, _, _ = check_path(path, obstacles, None, sc.d_safe)
        self.clears = bool(clear_ok)
        self.kappa_ok = sc.kappa_max is None or bool(check_path(path, [], sc.kappa_max, 0.0)[0])
        v: list[str] = []
        if not self.clears:
            v.append("crosses the obstacle" if self.clearance <= 0 else
                     f"clearance {self.clearance:.3g} m < d_safe {sc.d_safe:g} m")
        if not self.kappa_ok and sc.kappa_max is not None:
            v.append(f"max|κ| {self.kappa:.3g} > κ_max {sc.kappa_max:g} 1/m")
        self.violations = v

    @property
    def text(self) -> str:
        """'feasible' or 'infeasible: <every violation>'."""
        return "feasible" if self.ok else "infeasible: " + ", ".join(self.violations or [self.reason or "?"])

    @property
    def clearance_text(self) -> str:
        if math.isinf(self.clearance):
            return "clearance inf"
        return "crosses the obstacle" if self.clearance <= 0 else f"clearance {self.clearance:.2f} m"


def judge(path: Curve, sc: Scene) -> Verdict:
    return Verdict(path, sc)


def same_path(a: Curve | None, b: Curve | None) -> bool:
    """Whether two paths have the same segments (control points to 1e-9 m)."""
    if a is None or b is None:
        return False
    sa = a.segments if isinstance(a, PHPath) else [a]
    sb = b.segments if isinstance(b, PHPath) else [b]
    return len(sa) == len(sb) and all(
        np.allclose(np.asarray(x.control_points), np.asarray(y.control_points), rtol=0, atol=1e-9) for x, y in zip(sa, sb)
    )


def first_contact(path: Curve, obstacles: Sequence[Any]) -> tuple[float, float] | None:
    """Where ``path`` first touches an obstacle (the earliest over all), or None."""
    best: tuple[float, tuple[float, float]] | None = None
    for o in obstacles:
        if isinstance(path, PHPath):
            hit = path.first_contact(o)
            key_pt = None if hit is None else (hit[2], hit[3])
        else:
            c = path.first_contact(o)
            key_pt = None if c is None else (float(path.arc_length(c[0])), c[1])
        if key_pt is not None and (best is None or key_pt[0] < best[0]):
            best = (float(key_pt[0]), (float(key_pt[1][0]), float(key_pt[1][1])))
    return None if best is None else best[1]
