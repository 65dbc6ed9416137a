"""The waypoint method's engine: an intermediate pose inserted per blocking
obstacle (the first obstacle the path meets, then the next), two PH
quintics around each, every chain re-checked against all obstacles. The
rules that propose waypoints are in :mod:`~phfast.planning.rules` and
:mod:`~phfast.planning.search`; the strategies that combine them (and
the G2 fallback) in :mod:`~phfast.planning.waypoint`."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from .._core import PHPath, Pose
from ..cases import CaseInfo, Mode, classify, intermediate_heading
from ..geometry import Obstacle
from .chains import Objective, end_curvature, join
from .continuity import Joins, g2_poses, scored_chains
from .result import PlanResult, make_result
from .rules import rounds
from .search import Waypoint, search_waypoint
from .verify import verdict

__all__ = ["Problem", "plan_by_insertion"]

_GROWING = (1, 2, 8, 1000)  # rounds evaluated per batch: cheap when the first works


@dataclass(frozen=True)
class Problem:
    """One waypoint planning problem, validated: the poses (m, rad), the
    obstacles, ``kappa_max`` (1/m or None), ``d_safe`` (m), the rule's
    options, the pair's case, the join ``continuity``, for G2 the
    curvature the path must start with (1/m or None), and the bound on
    ``|dkappa/ds|`` (1/m^2 or None)."""

    start: Pose
    goal: Pose
    obstacles: tuple[Obstacle, ...]
    kappa_max: float | None
    d_safe: float
    mode: Mode
    objective: Objective
    max_iterations: int
    max_waypoints: int | None
    case: CaseInfo
    continuity: str
    start_curvature: float | None = None
    kappa_rate_max: float | None = None

    def with_(self, **changes: Any) -> "Problem":
        return replace(self, **changes)

    def check(self, path: PHPath) -> bool:
        """The full verdict on ``path`` for this problem."""
        return verdict(path, self.obstacles, self.kappa_max, self.d_safe, self.continuity, self.start_curvature,
                       self.kappa_rate_max)[0]


def _process(pb: Problem, a: Pose, b: Pose, obstacle: Obstacle, rule: str, heading: float | None,
             joins: Joins) -> tuple[Waypoint | None, int, list[Waypoint]]:
    """The iterative process of ``rule``: the first round (of at most
    ``max_iterations``) holding a feasible chain gives the best chain of that
    round. Returns it (or None), the rounds used, and one chain per round
    tried (the least violating) for figures."""
    history: list[Waypoint] = []
    gen = rounds(rule, a, b, obstacle, pb.d_safe, heading)
    used = 0
    for size in _GROWING:
        batch: list[tuple[np.ndarray, np.ndarray]] = []
        while len(batch) < size and used + len(batch) < pb.max_iterations:
            nxt = next(gen, None)
            if nxt is None:
                break
            batch.append(nxt)
        if not batch:
            break
        wps = np.concatenate([w for w, _ in batch])
        ks = np.concatenate([k for _, k in batch])
        round_of = np.concatenate([np.full(len(w), used + i) for i, (w, _) in enumerate(batch)])
        wps, ks, feasible, value, violation = scored_chains(a, b, wps, ks, pb.obstacles, pb.kappa_max, pb.d_safe,
                                                            pb.objective, [obstacle], joins, pb.kappa_rate_max)
        for r in range(used, used + len(batch)):
            mine = np.flatnonzero(round_of == r)
            ok = mine[feasible[mine]]
            j = int(ok[int(np.argmin(value[ok]))]) if ok.size else int(mine[int(np.argmin(violation[mine]))])
            history.append((float(wps[j, 0]), float(wps[j, 1]), float(wps[j, 2]), ks[j]))
            if ok.size:
                return history[-1], r + 1, history
        used += len(batch)
    return None, used, history


def _insert(pb: Problem, a: Pose, b: Pose, case: CaseInfo, obstacle: Obstacle, rule: str,
            joins: Joins) -> tuple[Waypoint | None, int, list[Waypoint]]:
    """A waypoint for ``a -> b`` around ``obstacle`` by ``rule``. For G2 after
    a waypoint, chains that hold the curvature ``a`` already has come first;
    only when none is feasible may the start's join be left to the sweep."""
    if rule == "search":
        table = intermediate_heading(a, b, "paper", case)
        args = (a, b, obstacle, pb.obstacles, pb.kappa_max, pb.d_safe, pb.objective, table)
        best = search_waypoint(*args, joins, pb.kappa_rate_max)
        if best is None and joins.can_relax:
            best = search_waypoint(*args, joins.lenient(), pb.kappa_rate_max)
        return best, 1, [best] if best is not None else []
    heading = intermediate_heading(a, b, pb.mode, case)
    found = _process(pb, a, b, obstacle, rule, heading, joins)
    if found[0] is None and joins.can_relax:
        again = _process(pb, a, b, obstacle, rule, heading, joins.lenient())
        return again[0], found[1] + again[1], again[2] if again[0] is not None else found[2]
    return found


def _first_violation(path: PHPath, obstacles: Sequence[Obstacle], d_safe: float) -> tuple[int, int] | None:
    """(segment, obstacle index) of the first place where the path comes
    within ``d_safe`` of an obstacle, or None."""
    best: tuple[float, int, int] | None = None
    margin = max(d_safe * (1 - 1e-9), 0.0)
    for j, o in enumerate(obstacles):
        c = path.first_contact(o, margin)
        if c is not None and (best is None or c[2] < best[0]):
            best = (c[2], c[0], j)
    return None if best is None else (best[1], best[2])


def _tune_magnitudes(pb: Problem, poses: list[Pose], kscales: list[tuple[float, float]]):
    """Imposes ``kappa_max`` by scaling every segment's tangent magnitudes
    by a common factor (for G2, each scaled chain's joins re-tuned); returns
    the least-energy feasible poses and scales, and the rounds."""
    factors = np.geomspace(0.3, 4.0, 40)
    best = (math.inf, poses, kscales)
    for f in factors:
        ps, ks = poses, [(s0 * f, s1 * f) for s0, s1 in kscales]
        if pb.continuity == "G2":
            tuned = g2_poses(ps, ks, pb.start_curvature)
            if tuned is None:
                continue
            ps, ks = tuned
        path = join(ps, ks)
        if pb.check(path) and path.bending_energy < best[0]:
            best = (path.bending_energy, ps, ks)
    return best[1], best[2], len(factors)


def plan_by_insertion(pb: Problem, rule: str) -> PlanResult:
    """The waypoint method by one ``rule`` (not "auto") on problem ``pb``."""
    poses: list[Pose] = [pb.start, pb.goal]
    kscales: list[tuple[float, float]] = [(1.0, 1.0)]  # per segment (k_start, k_end) x chord
    cases: list[CaseInfo] = [pb.case]  # per segment
    waypoints: list[Pose] = []
    iterations = 0
    stages: list[PHPath] = []
    obstacles = pb.obstacles
    limit = pb.max_waypoints if pb.max_waypoints is not None else max(1, 2 * len(obstacles))
    handled: set[tuple[Any, ...]] = set()
    g2 = pb.continuity == "G2"

    def insert(seg: int, wp: Waypoint) -> None:
        w = Pose(wp[0], wp[1], wp[2])
        poses.insert(seg + 1, w)
        kscales[seg : seg + 1] = [(wp[3][0], wp[3][1]), (wp[3][2], wp[3][3])]
        cases[seg : seg + 1] = [classify(poses[seg], w, pb.mode), classify(w, poses[seg + 2], pb.mode)]
        waypoints.append(w)

    def result(reason: str | None = None) -> PlanResult:
        path = join(poses, kscales)
        # G2 may turn the waypoints' headings: report them as flown (path order).
        wps = poses[1:-1] if g2 else waypoints
        return make_result(path, obstacles, pb.kappa_max, pb.d_safe, "waypoint", pb.case, wps, iterations, stages,
                           reason, rule, pb.continuity, start_curvature=pb.start_curvature,
                           kappa_rate_max=pb.kappa_rate_max)

    def held(seg: int) -> Joins:
        """The joins of a chain inserted into segment ``seg``: for G2, the
        curvature it must start with (the path's own start curvature at
        segment 0, whose pose no sweep may turn)."""
        if not g2:
            return Joins(pb.continuity)
        if seg == 0:
            return Joins("G2", pb.start_curvature, relaxable=False)
        return Joins("G2", end_curvature(poses, kscales, seg - 1))

    while True:
        # A new waypoint may disturb its neighbours' joins; a given start
        # curvature is met by the first segment's start magnitude.
        if g2 and (len(poses) > 3 or (pb.start_curvature is not None and len(poses) == 2)):
            tuned = g2_poses(poses, kscales, pb.start_curvature)
            if tuned is not None:
                poses[:], kscales[:] = tuned
            elif len(poses) > 2:
                return result("no curvature-continuous (G2) joins found for these waypoints")
        path = join(poses, kscales)
        stages.append(path)
        if pb.check(path) or len(waypoints) >= limit:
            break
        hit = _first_violation(path, obstacles, pb.d_safe)
        if hit is None:
            # Clearance holds but the curvature bound does not: tune magnitudes.
            tuned_poses, kscales, it = _tune_magnitudes(pb, poses, kscales)
            poses[:] = tuned_poses
            iterations += it
            path = join(poses, kscales)
            stages.append(path)
            if pb.check(path) or not obstacles or rule == "paper":
                break
            # Still too curved (e.g. a turn-around at the goal): a searched
            # waypoint around the nearest obstacle gives the shape freedom a
            # single quintic lacks; its segment is the most curved one.
            seg = int(np.argmax([q.max_curvature for q in path.segments]))
            obs_index = int(path.min_clearance(list(obstacles))[1])
            if (seg, obs_index, "kappa") in handled:
                break
            handled.add((seg, obs_index, "kappa"))
            wp, it, _ = _insert(pb, poses[seg], poses[seg + 1], cases[seg], obstacles[obs_index], "search", held(seg))
            iterations += it
            if wp is None:
                break
            insert(seg, wp)
            continue
        seg, obs_index = hit
        if (seg, obs_index) in handled:
            break
        handled.add((seg, obs_index))
        a, b = poses[seg], poses[seg + 1]
        if rule == "paper" and cases[seg].safe:
            return result(f"segment {seg} is {cases[seg]}: the paper handles safe cases by curvature manipulation, "
                          "not a waypoint (method='curvature')")
        wp, it, hist = _insert(pb, a, b, cases[seg], obstacles[obs_index], rule, held(seg))
        iterations += it
        stages += [join([a, Pose(h[0], h[1], h[2]), b], [(h[3][0], h[3][1]), (h[3][2], h[3][3])]) for h in hist]
        if wp is None:
            if hist:  # keep the least-bad attempt, so the result shows it
                insert(seg, hist[-1])
            return result(f"no intermediate pose found around obstacle {obs_index} ({rule} rule, {it} rounds)")
        insert(seg, wp)
    return result()
