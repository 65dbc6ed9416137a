"""Batch evaluation of candidate paths by the Rust core: single quintics
and two-segment chains through a candidate waypoint, scored by exact
clearance, max curvature, length and bending energy."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import numpy as np

from .. import _core
from .._core import PHPath, PHQuintic, Pose
from ..geometry import Obstacle
from .verify import clear_mask, kappa_mask

__all__ = ["Objective", "clearances", "chain_scores", "end_curvature", "join"]

Objective = Literal["energy", "length"]


def clearances(batch: _core.QuinticBatch, obstacles: Sequence[Obstacle], d_safe: float) -> np.ndarray:
    """Per curve, the clearance (m) from the nearest obstacle: exact up to
    ``2 d_safe``, a lower bound above it (all a feasibility test needs)."""
    if not obstacles or len(batch) == 0:
        return np.full(len(batch), np.inf)
    cutoff = 2.0 * d_safe if d_safe > 0 else 0.0
    return _core.min_clearance(batch, list(obstacles), cutoff)[0]


def _segment(a: Pose, b: Pose, kscale: tuple[float, float]) -> PHQuintic:
    """The quintic ``a -> b`` with tangent magnitudes ``kscale`` x its chord."""
    chord = a.distance_to(b)
    return PHQuintic.from_poses(a, b, chord * kscale[0], chord * kscale[1])


def join(poses: Sequence[Pose], kscales: Sequence[tuple[float, float]]) -> PHPath:
    """The G1 chain through ``poses`` with tangent magnitudes given per
    segment as multiples ``(k_start, k_end)`` of the segment's chord."""
    return PHPath([_segment(a, b, k) for (a, b), k in zip(zip(poses, poses[1:]), kscales)])


def end_curvature(poses: Sequence[Pose], kscales: Sequence[tuple[float, float]], seg: int) -> float:
    """Signed curvature (1/m) at the end of segment ``seg`` of that chain."""
    return _segment(poses[seg], poses[seg + 1], kscales[seg]).curvature(1.0)


def _chains_batch(a: Pose, b: Pose, wps: np.ndarray, kscale: np.ndarray) -> tuple[_core.QuinticBatch, _core.QuinticBatch]:
    """For M waypoints ``wps`` (M, 3) and tangent scales ``kscale`` (M, 4)
    (multiples of each segment's chord for k0, k_w-, k_w+, k1), the two
    segment batches a -> W and W -> b."""
    m = len(wps)
    first_starts = np.tile([a.x, a.y, a.heading], (m, 1))
    second_goals = np.tile([b.x, b.y, b.heading], (m, 1))
    c1 = np.hypot(wps[:, 0] - a.x, wps[:, 1] - a.y)
    c2 = np.hypot(b.x - wps[:, 0], b.y - wps[:, 1])
    # metrics=True: every chain's max curvature is read first (the fused
    # kernel computes it with the curve, same bits as the getter).
    first = _core.poses_batch(first_starts, wps, c1 * kscale[:, 0], c1 * kscale[:, 1], metrics=True)
    second = _core.poses_batch(wps, second_goals, c2 * kscale[:, 2], c2 * kscale[:, 3], metrics=True)
    return first, second


def chain_scores(
    a: Pose,
    b: Pose,
    wps: np.ndarray,
    kscale: np.ndarray,
    obstacles: Sequence[Obstacle],
    kappa_max: float | None,
    d_safe: float,
    objective: Objective,
    second_obstacles: Sequence[Obstacle] | None = None,
    kappa_rate_max: float | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per candidate chain a -> W -> b: feasible, objective value (inf if
    infeasible or degenerate) and a violation measure (0 when feasible).
    The first half is checked against ``obstacles``, the second against
    ``second_obstacles`` (default: the same): a waypoint is inserted for one
    obstacle at a time, and obstacles further along get the next waypoint.
    Curvature (and, with ``kappa_rate_max`` (1/m^2), its rate) is computed
    first and clearance only where the bounds hold (the expensive part
    skipped where it cannot matter)."""
    if second_obstacles is None:
        second_obstacles = obstacles
    m = len(wps)
    feasible = np.zeros(m, bool)
    value = np.full(m, np.inf)
    violation = np.full(m, np.inf)
    scale = a.distance_to(b)
    tiny = 1e-9 * max(1.0, scale)
    ok_w = (np.hypot(wps[:, 0] - a.x, wps[:, 1] - a.y) > tiny) & (np.hypot(b.x - wps[:, 0], b.y - wps[:, 1]) > tiny)
    if not ok_w.any():
        return feasible, value, violation
    idx = np.flatnonzero(ok_w)
    first, second = _chains_batch(a, b, wps[idx], kscale[idx])
    kappa = np.maximum(first.max_curvature, second.max_curvature)
    bent = kappa_mask(kappa, kappa_max)
    rate = None
    if kappa_rate_max is not None:
        rate = np.full(len(idx), np.inf)
        sel = np.flatnonzero(bent)
        if sel.size:
            rate[sel] = np.maximum(first.take(sel).max_curvature_rate, second.take(sel).max_curvature_rate)
        bent &= kappa_mask(rate, kappa_rate_max)
    # Clearance of the chains that obey the bound; the others count one
    # full unit of clearance violation (unknown, and irrelevant).
    clear = np.zeros(len(idx))
    sel = np.flatnonzero(bent)
    if sel.size:
        clear[sel] = np.minimum(
            clearances(first.take(sel), obstacles, d_safe), clearances(second.take(sel), second_obstacles, d_safe)
        )
    ok = bent & clear_mask(clear, d_safe, scale)
    with np.errstate(over="ignore", invalid="ignore"):  # a tiny kappa_max: an infinite violation, as it should be
        viol = np.where(bent, np.maximum(d_safe - clear, 0.0) / max(d_safe, tiny) + (clear <= 0.0), 1.0)
        if kappa_max is not None:
            viol = viol + np.maximum(kappa / kappa_max - 1.0, 0.0)
        if rate is not None:
            viol = viol + np.where(np.isfinite(rate), np.maximum(rate / kappa_rate_max - 1.0, 0.0), 1.0)
    violation[idx] = np.where(ok, 0.0, viol)
    feasible[idx] = ok
    good = np.flatnonzero(ok)
    if good.size:
        if objective == "energy":
            val = first.take(good).bending_energy + second.take(good).bending_energy
        else:
            val = first.length[good] + second.length[good]
        value[idx[good]] = val
    return feasible, value, violation
