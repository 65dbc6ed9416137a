"""The cooperative plan's results: per-vehicle plans and the swarm plan."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._core import PHPath
from ..planning import PlanResult
from .scenario import SwarmScenario

__all__ = ["VehiclePlan", "SwarmPlan"]


@dataclass(frozen=True)
class VehiclePlan:
    """One vehicle's plan: its path, speed (m/s) and metrics."""

    index: int
    path: PHPath
    speed: float
    plan: PlanResult
    min_clearance: float
    max_curvature: float

    @property
    def length(self) -> float:
        return self.path.length

    @property
    def arrival_time(self) -> float:
        return self.path.length / self.speed


@dataclass(frozen=True)
class SwarmPlan:
    """The cooperative plan: per-vehicle plans, the common arrival time (s),
    the pairwise minimum separations (m, ``(n, n)``, inf on the diagonal;
    certified up to ``2 d_sep``, a lower bound above it for pairs whose paths
    never come that close),
    what was repaired, and whether everything holds (with the reason)."""

    scenario: SwarmScenario
    vehicles: tuple[VehiclePlan, ...]
    arrival_time: float
    separations: np.ndarray
    repairs: tuple[str, ...]
    feasible: bool
    reason: str | None = None

    @property
    def min_separation(self) -> float:
        return float(self.separations.min()) if self.scenario.n > 1 else math.inf

    def summary(self) -> dict[str, Any]:
        return {
            "feasible": self.feasible,
            "reason": self.reason,
            "arrival_time_s": self.arrival_time,
            "lengths_m": [v.length for v in self.vehicles],
            "speeds_mps": [v.speed for v in self.vehicles],
            "min_clearance_m": [v.min_clearance for v in self.vehicles],
            "max_curvature": [v.max_curvature for v in self.vehicles],
            "min_separation_m": self.min_separation,
            "repairs": list(self.repairs),
        }
