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
from .._core import PHPath, Pose
from ..geometry import Obstacle
from .chains import Objective, chain_scores, end_curvature, join
from .verify import G2_RTOL, holds_g2

__all__ = ["Joins", "chain_of", "g2_candidates", "g2_poses", "held_start", "scored_chains", "MAX_SWEEPS"]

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
    #: False when ``a`` is the path's start, whose pose no sweep may turn.
    relaxable: bool = True

    def lenient(self) -> "Joins":
        """The same joins with the start's curvature left to the sweep."""
        return Joins(self.continuity, self.start_curvature, False)

    @property
    def can_relax(self) -> bool:
        """Whether :meth:`lenient` would admit more chains."""
        return (self.continuity == "G2" and self.start_curvature is not None and self.hold_start
                and self.relaxable)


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
    kappa_rate_max: float | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """:func:`~phfast.planning.chains.chain_scores` of candidate chains,
    first tuned for G2 when ``joins.continuity="G2"`` (a chain without a G2
    join is infeasible, one unit of violation more): ``(waypoints, kscale,
    feasible, value, violation)``, the waypoints and magnitudes as scored."""
    ok = None
    if joins.continuity == "G2":
        wps, kscale, ok = g2_candidates(a, b, wps, kscale, joins.start_curvature, joins.hold_start)
    feasible, value, violation = chain_scores(a, b, wps, kscale, obstacles, kappa_max, d_safe, objective,
                                              second_obstacles, kappa_rate_max)
    if ok is not None:
        feasible &= ok
        value[~ok] = np.inf
        violation[~ok] += 1.0
    return wps, kscale, feasible, value, violation


def g2_poses(
    poses: Sequence[Pose], kscales: Sequence[tuple[float, float]], start_curvature: float | None = None
) -> tuple[list[Pose], list[tuple[float, float]]] | None:
    """The chain through ``poses`` (tangent magnitudes per segment as
    multiples of its chord) made G2 at every interior pose, and with
    curvature ``start_curvature`` (1/m) at its start when given, in forward
    sweeps: each join is solved with the curvature at the pose before it
    held (:func:`g2_candidates` with ``start_curvature``), so a later join
    never disturbs an earlier one. The tuned poses (a waypoint's heading
    may turn; the ends never do) and magnitudes, or None when a join
    cannot be met."""
    poses, ks = list(poses), [(float(k[0]), float(k[1])) for k in kscales]
    for _ in range(MAX_SWEEPS):
        if holds_g2(join(poses, ks), start_curvature, 0.1 * G2_RTOL):
            return poses, ks
        if len(poses) == 2:  # one quintic: only its start curvature to meet
            assert start_curvature is not None
            a, b = poses
            chord = a.distance_to(b)
            matched = _core.hold_start_curvature(a, b, ks[0][0] * chord, ks[0][1] * chord, start_curvature)
            if matched is None:
                return None
            ks[0] = (matched[0] / chord, matched[1] / chord)
            continue
        for j in range(1, len(poses) - 1):
            a, w, b = poses[j - 1], poses[j], poses[j + 1]
            held = end_curvature(poses, ks, j - 2) if j >= 2 else start_curvature
            # The path's start pose cannot turn: its curvature is held or nothing.
            strict = j == 1 and start_curvature is not None
            wps, tuned, good = g2_candidates(a, b, np.array([[w.x, w.y, w.heading]]),
                                            np.array([[*ks[j - 1], *ks[j]]]), held, strict)
            if not good[0]:
                return None
            poses[j] = Pose(w.x, w.y, float(wps[0, 2]))
            ks[j - 1] = (float(tuned[0, 0]), float(tuned[0, 1]))
            ks[j] = (float(tuned[0, 2]), float(tuned[0, 3]))
    return (poses, ks) if holds_g2(join(poses, ks), start_curvature) else None


def chain_of(path: PHPath, start: Pose | None = None, goal: Pose | None = None
             ) -> tuple[list[Pose], list[tuple[float, float]]]:
    """The poses and per-segment tangent magnitudes (multiples of each
    chord) of ``path``, as :func:`~phfast.planning.chains.join` takes them;
    ``start``/``goal``: the exact end poses, when known (the path's own are
    recomputed from its coefficients)."""
    poses = [q.start for q in path.segments] + [path.segments[-1].end]
    poses[0], poses[-1] = start or poses[0], goal or poses[-1]
    ks = [(abs(q.w[0]) ** 2 / a.distance_to(b), abs(q.w[2]) ** 2 / a.distance_to(b))
          for q, a, b in zip(path.segments, poses, poses[1:])]
    return poses, ks


def held_start(path: PHPath, start: Pose, goal: Pose, start_curvature: float) -> PHPath | None:
    """``path`` with curvature ``start_curvature`` (1/m) at its start: a
    single quintic by its start magnitude, a chain by :func:`g2_poses`
    (its joins kept G2); None when that curvature cannot be reached (an
    end's curvature keeps the sign its geometry gives it)."""
    tuned = g2_poses(*chain_of(path, start, goal), start_curvature)
    return None if tuned is None else join(*tuned)
