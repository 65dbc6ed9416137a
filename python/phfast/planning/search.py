"""The search rule (phfast's, not the paper's): a batch search over the
waypoint's angle around the obstacle, its heading, the radial margin and
the four tangent magnitudes, minimising bending energy or length subject to
clearance and the curvature bound, then a pattern search from the best."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .._core import Pose
from ..geometry import Obstacle
from .chains import Objective
from .continuity import Joins, g2_candidates, scored_chains

__all__ = ["search_waypoint"]

_K_SETS = np.array(
    [(1, 1, 1, 1), (0.7, 0.7, 0.7, 0.7), (1.4, 1.4, 1.4, 1.4), (1.0, 0.6, 0.6, 1.0),
     (2.0, 1.0, 1.0, 2.0), (2.5, 1.5, 1.5, 2.5), (1.5, 2.0, 2.0, 1.5), (3.0, 3.0, 3.0, 3.0)],
    dtype=float,
)

Waypoint = tuple[float, float, float, np.ndarray]


def _candidates(obstacle: Obstacle, d_safe: float, table_heading: float | None) -> tuple[np.ndarray, np.ndarray]:
    """Waypoint angle every 15 degrees, both tangent headings and the table's
    heading, four radial margins and eight tangent-magnitude patterns."""
    (cx, cy), rd = obstacle.enclosing_circle()
    rows = []
    for xi in np.radians(np.arange(0, 360, 15)):
        hs = [xi + math.pi / 2, xi - math.pi / 2] + ([table_heading] if table_heading is not None else [])
        for f in (1.0, 1.5, 2.5, 4.0):
            # Radial margin: d_safe, then growing with the obstacle's size.
            r = rd + max(d_safe, 1e-9) * f + (f - 1.0) * 0.5 * rd
            for h in hs:
                rows.append((cx + r * math.cos(xi), cy + r * math.sin(xi), h))
    wps = np.repeat(np.array(rows), len(_K_SETS), axis=0)
    ks = np.tile(_K_SETS, (len(rows), 1))
    return wps, ks


def _refine(a: Pose, b: Pose, best: Waypoint, obstacles, kappa_max, d_safe, objective, second, joins: Joins,
            kappa_rate_max: float | None, rounds: int = 10) -> Waypoint:
    """Coordinate pattern search on (x, y, heading, log magnitudes) of a
    feasible waypoint, batch-evaluated, keeping feasibility (and, for G2,
    scoring each point's G2-tuned chain)."""
    x = np.array([best[0], best[1], best[2], *np.log(best[3])], dtype=float)
    scale = max(1.0, a.distance_to(b))
    steps = np.array([0.05 * scale, 0.05 * scale, math.radians(5), 0.2, 0.2, 0.2, 0.2])

    def value(xs: np.ndarray) -> np.ndarray:
        return scored_chains(a, b, xs[:, :3], np.exp(xs[:, 3:]), obstacles, kappa_max, d_safe, objective, second,
                             joins, kappa_rate_max)[3]

    cur = value(x[None, :])[0]
    for _ in range(rounds):
        cands = [x]
        for d in range(len(x)):
            for s in (-1, 1):
                y = x.copy()
                y[d] += s * steps[d]
                cands.append(y)
        cand_arr = np.array(cands)
        vals = value(cand_arr)
        j = int(np.argmin(vals))
        if vals[j] < cur:
            x, cur = cand_arr[j], vals[j]
        else:
            steps /= 2
    wp, ks = x[None, :3], np.exp(x[None, 3:])
    if joins.continuity == "G2":  # the chain that was scored: its tuned join
        wp, ks, _ = g2_candidates(a, b, wp, ks, joins.start_curvature, joins.hold_start)
    return (float(wp[0, 0]), float(wp[0, 1]), float(wp[0, 2]), ks[0])


def search_waypoint(
    a: Pose,
    b: Pose,
    obstacle: Obstacle,
    obstacles: Sequence[Obstacle],
    kappa_max: float | None,
    d_safe: float,
    objective: Objective,
    table_heading: float | None,
    joins: Joins = Joins(),
    kappa_rate_max: float | None = None,
) -> Waypoint | None:
    """The best feasible waypoint for a -> b around ``obstacle`` (first half
    checked against ``obstacles``, second against ``obstacle``), or None."""
    wps, ks = _candidates(obstacle, d_safe, table_heading)
    wps, ks, feasible, value, _ = scored_chains(a, b, wps, ks, obstacles, kappa_max, d_safe, objective, [obstacle],
                                                joins, kappa_rate_max)
    if not feasible.any():
        return None
    j = int(np.argmin(value))
    best = (float(wps[j, 0]), float(wps[j, 1]), float(wps[j, 2]), ks[j])
    return _refine(a, b, best, obstacles, kappa_max, d_safe, objective, [obstacle], joins, kappa_rate_max)
