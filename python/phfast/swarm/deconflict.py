"""No inter-collision: certified pairwise separations and the repairs
of a conflicting pair."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .. import _core
from .._core import PHPath
from ..geometry import Circle, Obstacle
from ..planning import plan
from .reshape import lengthen_to
from .scenario import SwarmScenario


def _separations(paths: Sequence[PHPath], speeds: Sequence[float]) -> np.ndarray:
    if len(paths) < 2:
        return np.full((len(paths), len(paths)), np.inf)
    return _core.separation_matrix(list(paths), np.asarray(speeds, float))


def _avoidance_obstacle(sc: SwarmScenario, paths: Sequence[PHPath], speeds: Sequence[float], v: int, other: int) -> Obstacle:
    """A static stand-in for vehicle ``other`` as vehicle ``v`` sees it: a
    disk of radius d_sep around where ``other`` is at their closest
    approach (the moving-obstacle treatment, applied to a neighbour)."""
    sep = _core.timed_separation(paths[v], speeds[v], paths[other], speeds[other])
    return Circle(sep.point_b, max(sc.d_sep, 1e-6))


def _reshapes(
    sc: SwarmScenario, v: int, path: PHPath, known: list[Obstacle], replan: bool = True, avoid: Obstacle | None = None
):
    """Alternative paths of the same length for vehicle ``v``, lazily: the
    same path with other tangent-magnitude ratios, then (if ``replan``)
    paths re-planned with the other waypoint rules, and around ``avoid`` (a
    stand-in for the conflicting neighbour), lengthened to the same length."""
    for ratio in (0.6, 1.6, 0.4, 2.5, 0.8, 1.25):
        q = lengthen_to(path, path.length, known, sc.kappa_max, sc.d_safe, ratio=ratio)
        if q is not None:
            yield f"reshaped (ratio {ratio})", q
    attempts = [(rule, known) for rule in ("search", "extended", "tangent")]
    if avoid is not None:
        attempts = [("auto", known + [avoid]), ("search", known + [avoid])] + attempts
    for rule, obs in attempts if replan else ():
        r = plan(sc.starts[v], sc.goals[v], obs, sc.kappa_max, sc.d_safe, "waypoint", rule=rule)
        if r.feasible and r.path is not None and r.path.length <= path.length:
            q = lengthen_to(r.path, path.length, known, sc.kappa_max, sc.d_safe)
            if q is not None:
                what = "re-planned around the neighbour" if obs is not known else f"re-planned ({rule} rule)"
                yield what, q


def _replace_row(seps: np.ndarray, v: int, paths: Sequence[PHPath], speeds: Sequence[float]) -> np.ndarray:
    """The separation matrix with vehicle ``v``'s row and column recomputed."""
    out = seps.copy()
    for j in range(len(paths)):
        if j != v:
            d = _core.timed_separation(paths[v], speeds[v], paths[j], speeds[j]).distance
            out[v, j] = out[j, v] = d
    return out
