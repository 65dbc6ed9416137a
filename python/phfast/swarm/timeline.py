"""The flown swarm as data: events, legs and the timeline."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._core import PHPath

__all__ = ["Event", "Timeline"]


@dataclass(frozen=True)
class Event:
    """Something that happened in flight."""

    time: float
    vehicle: int
    kind: str  # "detected", "replanned", "replan-failed", "arrived"
    detail: str
    position: tuple[float, float] = (math.nan, math.nan)


@dataclass
class _Leg:
    """A vehicle flying ``path`` from arc length 0 at time ``t0``."""

    path: PHPath
    speed: float
    t0: float

    def s_at(self, t: np.ndarray | float) -> np.ndarray | float:
        return np.clip((np.asarray(t) - self.t0) * self.speed, 0.0, self.path.length)

    @property
    def t_end(self) -> float:
        return self.t0 + self.path.length / self.speed


@dataclass
class Timeline:
    """The simulated flight: sample ``times`` (s), ``positions`` ``(n, M, 2)``,
    the ``legs`` flown by each vehicle, events and final metrics."""

    times: np.ndarray
    positions: np.ndarray
    legs: list[list[_Leg]]
    events: list[Event]
    arrival_times: np.ndarray
    min_separation: float
    min_clearance: float
    feasible: bool
    reason: str | None = None

    @property
    def all_arrived(self) -> bool:
        return bool(np.all(np.isfinite(self.arrival_times)))

    @property
    def arrival_spread(self) -> float:
        return float(self.arrival_times.max() - self.arrival_times.min())

    def position(self, vehicle: int, t: float) -> tuple[float, float]:
        """Position of a vehicle at any time ``t`` (s)."""
        legs = self.legs[vehicle]
        leg = next((l for l in legs if t < l.t_end), legs[-1])
        for l in legs:
            if l.t0 <= t:
                leg = l
        p = leg.path.point_at_length(float(leg.s_at(t)))
        return (float(p[0]), float(p[1]))

    def summary(self) -> dict[str, Any]:
        return {
            "feasible": self.feasible,
            "reason": self.reason,
            "all_arrived": self.all_arrived,
            "arrival_times_s": self.arrival_times.tolist(),
            "arrival_spread_s": self.arrival_spread,
            "min_separation_m": self.min_separation,
            "min_clearance_m": self.min_clearance,
            "events": [(e.time, e.vehicle, e.kind, e.detail) for e in self.events],
        }



def _sample_legs(legs: list[_Leg], times: np.ndarray) -> np.ndarray:
    out = np.empty((len(times), 2))
    for k, leg in enumerate(legs):
        t_next = legs[k + 1].t0 if k + 1 < len(legs) else math.inf
        m = (times >= leg.t0) & (times < t_next) if k > 0 else (times < t_next)
        if m.any():
            out[m] = leg.path.point_at_length(leg.s_at(times[m]))
    return out
