"""The swarm's state while it is repaired: every vehicle's plan, the common
arrival and the certified separation of every pair.

Timing: vehicle ``i`` flies its path of length ``L_i`` (m) at ``v_i = L_i /
T`` (m/s), ``T = max L_i / speed`` (s), so all arrive together. In the
normalised time ``u = t / T`` a vehicle is at ``r_i(L_i u)`` whatever ``T``
is: replacing one vehicle's path changes only the separations of its own
pairs (the others' distances, as functions of ``u``, and their certified
bounds, on the same sample grid, do not move), so :meth:`Fleet.with_vehicle`
re-certifies one row. The final plan is re-certified in full
(:func:`phfast.swarm3.plan.plan_swarm3`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

from .._core import Pose3
from ..obstacles3 import Obstacle3
from ..planning.verify import is_separated
from ..planning3 import Bounds3, PlanResult3
from .separation import Approach, closest_approach

__all__ = ["Scene3", "Fleet", "timing"]


@dataclass(frozen=True)
class Scene3:
    """A swarm problem, validated: ``starts``, ``goals`` (``Pose3``), the
    obstacles, the per-vehicle ``bounds``, ``d_sep`` (m) and the cruise
    ``speed`` of the longest path (m/s)."""

    starts: tuple[Pose3, ...]
    goals: tuple[Pose3, ...]
    obstacles: tuple[Obstacle3, ...]
    bounds: Bounds3
    d_sep: float
    speed: float

    @property
    def n(self) -> int:
        """The number of vehicles."""
        return len(self.starts)


def timing(lengths: Sequence[float], speed: float) -> tuple[float, tuple[float, ...]]:
    """``(T, speeds)``: the common arrival time (s), the longest path flown at
    ``speed`` (m/s), and each vehicle's constant speed ``L_i / T`` (m/s)."""
    arrival = max(lengths) / speed
    return arrival, tuple(length / arrival for length in lengths)


@dataclass(frozen=True)
class Fleet:
    """The plans (``results``, every ``path`` set), the arrival time (s),
    the speeds (m/s) and the :class:`~.separation.Approach` of every pair
    ``(i, j)``, ``i < j``."""

    results: tuple[PlanResult3, ...]
    arrival: float
    speeds: tuple[float, ...]
    approaches: dict[tuple[int, int], Approach]

    @staticmethod
    def of(results: Sequence[PlanResult3], speed: float, d_sep: float) -> Fleet:
        """Every pair certified at the common arrival."""
        arrival, speeds = timing([r.length for r in results], speed)
        fleet = Fleet(tuple(results), arrival, speeds, {})
        for i in range(len(results)):
            for j in range(i + 1, len(results)):
                fleet.approaches[(i, j)] = fleet._approach(i, j, d_sep)
        return fleet

    def _approach(self, i: int, j: int, d_sep: float) -> Approach:
        a, b = self.results[i].path, self.results[j].path
        return closest_approach(a, b, self.speeds[i], self.speeds[j], self.arrival, d_sep)

    @property
    def scale(self) -> float:
        """The longest path (m): the scale of the separation rule."""
        return max(r.length for r in self.results)

    def with_vehicle(self, k: int, result: PlanResult3, speed: float, d_sep: float) -> Fleet:
        """The fleet with vehicle ``k`` flying ``result``: the timing
        re-assigned, ``k``'s pairs re-certified, the others' kept (their
        instants rescaled to the new ``T``; the module docstring)."""
        results = self.results[:k] + (result,) + self.results[k + 1 :]
        arrival, speeds = timing([r.length for r in results], speed)
        stretch = arrival / self.arrival
        out = Fleet(results, arrival, speeds, {})
        for (i, j), a in self.approaches.items():
            if k in (i, j):
                out.approaches[(i, j)] = out._approach(i, j, d_sep)
            else:
                out.approaches[(i, j)] = dataclasses.replace(a, time=a.time * stretch)
        return out

    def conflicts(self, d_sep: float) -> list[tuple[int, int]]:
        """The pairs not certified separated (the rule of
        :func:`phfast.planning.verify.is_separated`), closest first."""
        scale = self.scale
        bad = [p for p, a in self.approaches.items() if not is_separated(a.bound, d_sep, scale)]
        return sorted(bad, key=lambda p: self.approaches[p].bound)

    def deficit(self, d_sep: float) -> float:
        """Summed shortfall (m) of the certified bounds below ``d_sep``."""
        return math.fsum(max(d_sep - a.bound, 0.0) for a in self.approaches.values())

    def better_than(self, other: Fleet, d_sep: float) -> bool:
        """Fewer conflicting pairs, or as many and a summed shortfall smaller
        by a margin (1e-3 d_sep, so that a no-op change does not count)."""
        a, b = len(self.conflicts(d_sep)), len(other.conflicts(d_sep))
        margin = 1e-3 * max(d_sep, 1e-9 * self.scale)
        return a < b or (a == b and self.deficit(d_sep) < other.deficit(d_sep) - margin)
