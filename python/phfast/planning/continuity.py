"""Curvature-continuous (G2) joins for the waypoint method.

A join's one scalar equation ``kappa_left(1) = kappa_right(0)`` is solved by
the core (``phfast._core.g2_chains``): one tangent magnitude at the join,
or, when the two sides turn opposite ways (an end's curvature keeps the
sign its geometry gives it, whatever the magnitude), the waypoint's heading.
Candidate chains are tuned before they are scored; a path with several
waypoints is swept join by join until every join holds
(:func:`g2_poses`)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .. import _core
from .._core import Pose
from ..geometry import Obstacle
from .chains import Objective, chain_scores, end_curvature, join
from .verify import G2_RTOL, curvature_jumps

__all__ = ["Joins", "g2_candidates", "g2_poses", "scored_chains", "MAX_SWEEPS"]

#: Sweeps over the joins of a multi-waypoint path before G2 is declared
#: unreachable (each join's tuning can disturb its neighbours).
MAX_SWEEPS = 8


@dataclass(frozen=True)
class Joins:
    """How a candidate chain ``a -> W -> b`` joins: ``continuity`` "G1" or
    "G2"; for G2, ``start_curvature`` (1/m) is the curvature the chain must
    start with when ``a`` ends a segment before it, and ``hold_start=False``
    lets a chain whose start cannot hold it (it turns the other way) join at
    W alone, its start's join left to the sweep of the whole path
    (:func:`g2_poses`), which may turn the pose at ``a`` and so move the
    segment before it: the fallback, tried only when no chain holds."""

    continuity: str = "G1"
    start_curvature: float | None = None
    hold_start: bool = True

    def lenient(self) -> "Joins":
        """The same joins with the start's curvature left to the sweep."""
        return Joins(self.continuity, self.start_curvature, False)

    @property
    def can_relax(self) -> bool:
        """Whether :meth:`lenient` would admit more chains."""
        return self.continuity == "G2" and self.start_curvature is not None and self.hold_start


G1_JOINS = Joins()


def g2_candidates(
    a: Pose, b: Pose, wps: np.ndarray, kscale: np.ndarray, start_curvature: float | None = None,
    hold_start: bool = False,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Candidate chains ``a -> W -> b`` (waypoints ``(M, 3)``, tangent
    magnitudes ``(M, 4)`` as multiples of each segment's chord) tuned for
    G2 at W, and for curvature ``start_curvature`` (1/m) at ``a`` when ``a``
    joins a segment before it (rows whose start cannot hold it are joined
    at W alone unless ``hold_start``): ``(waypoints, kscale, ok)``, rows
    not ``ok`` unchanged."""
    if len(wps) == 0:
        return wps, kscale, np.zeros(0, bool)
    c1 = np.hypot(wps[:, 0] - a.x, wps[:, 1] - a.y)
    c2 = np.hypot(b.x - wps[:, 0], b.y - wps[:, 1])
    chords = np.stack([c1, c1, c2, c2], axis=1)
    ok_w = (c1 > 0) & (c2 > 0)
    out_w, out_k, ok = wps.copy(), kscale.copy(), np.zeros(len(wps), bool)
    idx = np.flatnonzero(ok_w)
    if idx.size:
        heads, mags, good = _core.g2_chains(a, b, wps[idx], kscale[idx] * chords[idx], start_curvature)
        if start_curvature is not None and not hold_start and not good.all():
            # The start cannot hold its curvature (it turns the other way):
            # join at W alone, and leave the start's join to the sweep of
            # the whole path (g2_poses), which may turn the pose at `a`.
            rest = np.flatnonzero(~good)
            h2, m2, g2 = _core.g2_chains(a, b, wps[idx[rest]], kscale[idx[rest]] * chords[idx[rest]])
            heads[rest], mags[rest], good[rest] = h2, m2, g2
        out_w[idx, 2] = heads
        out_k[idx] = mags / chords[idx]
        ok[idx] = good
    return out_w, out_k, ok


def scored_chains(
    a: Pose,
    b: Pose,
    wps: np.ndarray,
    kscale: np.ndarray,
    obstacles: Sequence[Obstacle],
    kappa_max: float | None,
    d_safe: float,
    objective: Objective,
    second_obstacles: Sequence[Obstacle] | None = None,
    joins: Joins = G1_JOINS,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """:func:`~phfast.planning.chains.chain_scores` of candidate chains,
    first tuned for G2 when ``joins.continuity="G2"`` (a chain without a G2
    join is infeasible, one unit of violation more): ``(waypoints, kscale,
    feasible, value, violation)``, the waypoints and magnitudes as scored."""
    ok = None
    if joins.continuity == "G2":
        wps, kscale, ok = g2_candidates(a, b, wps, kscale, joins.start_curvature, joins.hold_start)
    feasible, value, violation = chain_scores(a, b, wps, kscale, obstacles, kappa_max, d_safe, objective,
                                              second_obstacles)
    if ok is not None:
        feasible &= ok
        value[~ok] = np.inf
        violation[~ok] += 1.0
    return wps, kscale, feasible, value, violation


def g2_poses(
    poses: Sequence[Pose], kscales: Sequence[tuple[float, float]]
) -> tuple[list[Pose], list[tuple[float, float]]] | None:
    """The chain through ``poses`` (tangent magnitudes per segment as
    multiples of its chord) made G2 at every interior pose, in one forward
    sweep: each join is solved with the curvature at the pose before it
    held (:func:`g2_candidates` with ``start_curvature``), so a later join
    never disturbs an earlier one. The tuned poses (a waypoint's heading
    may turn) and magnitudes, or None when a join cannot be met."""
    poses, ks = list(poses), [(float(k[0]), float(k[1])) for k in kscales]
    for _ in range(MAX_SWEEPS):
        path = join(poses, ks)
        scale = max(path.max_curvature, 1.0 / path.length)
        if len(poses) < 3 or np.max(np.abs(curvature_jumps(path))) <= 0.1 * G2_RTOL * scale:
            return poses, ks
        for j in range(1, len(poses) - 1):
            a, w, b = poses[j - 1], poses[j], poses[j + 1]
            held = end_curvature(poses, ks, j - 2) if j >= 2 else None
            wps, tuned, good = g2_candidates(a, b, np.array([[w.x, w.y, w.heading]]),
                                            np.array([[*ks[j - 1], *ks[j]]]), held)
            if not good[0]:
                return None
            poses[j] = Pose(w.x, w.y, float(wps[0, 2]))
            ks[j - 1] = (float(tuned[0, 0]), float(tuned[0, 1]))
            ks[j] = (float(tuned[0, 2]), float(tuned[0, 3]))
    path = join(poses, ks)
    scale = max(path.max_curvature, 1.0 / path.length)
    return (poses, ks) if np.max(np.abs(curvature_jumps(path))) <= G2_RTOL * scale else None
