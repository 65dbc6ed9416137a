"""The paper's method and phfast's extensions of it: an intermediate pose
per blocking obstacle, joined to its neighbours by two PH quintics (a G1
``PHPath``). The rules are in :mod:`~phfast.planning.rules` (paper,
extended, tangent) and :mod:`~phfast.planning.search`; ``"auto"`` is the
tangent rule, then the search when the tangent rule finds nothing."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Literal

import numpy as np

from .._core import PHPath, Pose
from ..cases import CaseInfo, Mode, classify, intermediate_heading
from ..geometry import Obstacle
from .. import args as v
from .chains import Objective, end_curvature, join
from .continuity import Joins, g2_poses, scored_chains
from .result import PlanResult, make_result
from .rules import rounds
from .search import Waypoint, search_waypoint
from .verify import blocked_end, default_continuity, verdict

__all__ = ["RULES", "DEFAULT_RULE", "Rule", "plan_waypoint"]

Rule = Literal["paper", "extended", "tangent", "search", "auto"]
RULES: tuple[str, ...] = ("paper", "extended", "tangent", "search", "auto")

#: The waypoint rule used when none is given: "auto" = the tangent rule with
#: its iterative process first (well under a millisecond on the paper's
#: scene), the search only when that finds nothing.
DEFAULT_RULE: Rule = "auto"

_GROWING = (1, 2, 8, 1000)  # rounds evaluated per batch: cheap when the first works


def _process(
    a: Pose, b: Pose, obstacle: Obstacle, obstacles: Sequence[Obstacle], kappa_max: float | None, d_safe: float,
    rule: str, heading: float | None, objective: Objective, max_iterations: int, joins: Joins,
) -> tuple[Waypoint | None, int, list[Waypoint]]:
    """The iterative process of ``rule``: the first round (of at most
    ``max_iterations``) holding a feasible chain gives the best chain of that
    round. Returns it (or None), the rounds used, and one chain per round
    tried (the least violating) for figures."""
    history: list[Waypoint] = []
    gen = rounds(rule, a, b, obstacle, d_safe, heading)
    used = 0
    for size in _GROWING:
        batch: list[tuple[np.ndarray, np.ndarray]] = []
        while len(batch) < size and used + len(batch) < max_iterations:
            nxt = next(gen, None)
            if nxt is None:
                break
            batch.append(nxt)
        if not batch:
            break
        wps = np.concatenate([w for w, _ in batch])
        ks = np.concatenate([k for _, k in batch])
        round_of = np.concatenate([np.full(len(w), used + i) for i, (w, _) in enumerate(batch)])
        wps, ks, feasible, value, violation = scored_chains(a, b, wps, ks, obstacles, kappa_max, d_safe, objective,
                                                            [obstacle], joins)
        for r in range(used, used + len(batch)):
            mine = np.flatnonzero(round_of == r)
            ok = mine[feasible[mine]]
            j = int(ok[int(np.argmin(value[ok]))]) if ok.size else int(mine[int(np.argmin(violation[mine]))])
            history.append((float(wps[j, 0]), float(wps[j, 1]), float(wps[j, 2]), ks[j]))
            if ok.size:
                return history[-1], r + 1, history
        used += len(batch)
    return None, used, history


def _insert(
    a: Pose, b: Pose, case: CaseInfo, obstacle: Obstacle, obstacles: Sequence[Obstacle], kappa_max: float | None,
    d_safe: float, rule: str, mode: Mode, objective: Objective, max_iterations: int, joins: Joins,
) -> tuple[Waypoint | None, int, list[Waypoint]]:
    """A waypoint for ``a -> b`` around ``obstacle`` by ``rule``. For G2 after
    a waypoint, chains that hold the curvature ``a`` already has come first;
    only when none is feasible may the start's join be left to the sweep."""
    heading = intermediate_heading(a, b, mode, case)
    if rule == "search":
        table = intermediate_heading(a, b, "paper", case)
        best = search_waypoint(a, b, obstacle, obstacles, kappa_max, d_safe, objective, table, joins)
        if best is None and joins.can_relax:
            best = search_waypoint(a, b, obstacle, obstacles, kappa_max, d_safe, objective, table, joins.lenient())
        return best, 1, [best] if best is not None else []
    found = _process(a, b, obstacle, obstacles, kappa_max, d_safe, rule, heading, objective, max_iterations, joins)
    if found[0] is None and joins.can_relax:
        again = _process(a, b, obstacle, obstacles, kappa_max, d_safe, rule, heading, objective, max_iterations,
                         joins.lenient())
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


def _tune_magnitudes(poses, kscales, obstacles, kappa_max, d_safe, continuity):
    """Imposes ``kappa_max`` by scaling every segment's tangent magnitudes
    by a common factor (for G2, each scaled chain's joins re-tuned); returns
    the least-energy feasible poses and scales, and the rounds."""
    factors = np.geomspace(0.3, 4.0, 40)
    best = (math.inf, poses, kscales)
    for f in factors:
        ps, ks = poses, [(s0 * f, s1 * f) for s0, s1 in kscales]
        if continuity == "G2":
            tuned = g2_poses(ps, ks)
            if tuned is None:
                continue
            ps, ks = tuned
        path = join(ps, ks)
        ok, _, _ = verdict(path, obstacles, kappa_max, d_safe, continuity)
        if ok and path.bending_energy < best[0]:
            best = (path.bending_energy, ps, ks)
    return best[1], best[2], len(factors)


def _validate(start, goal, obstacles, kappa_max, d_safe, rule, mode, objective, max_iterations, max_waypoints, case,
              continuity):
    s, g = v.as_pose(start, "start"), v.as_pose(goal, "goal")
    v.check_ends(s, g)
    k, d = v.check_bounds(kappa_max, d_safe)
    v.check_choice(rule, "rule", RULES)
    v.check_choice(mode, "mode", ("paper", "chord"))
    v.check_choice(objective, "objective", ("energy", "length"))
    it = v.check_count(max_iterations, "max_iterations", 0)
    nw = v.check_count(max_waypoints, "max_waypoints", 0, allow_none=True)
    if case is not None and not isinstance(case, CaseInfo):
        raise TypeError(f"case must be a CaseInfo or None, got {v.describe(case)}")
    return s, g, v.as_obstacles(obstacles), k, d, it, nw


def plan_waypoint(
    start: Pose | Sequence[float],
    goal: Pose | Sequence[float],
    obstacles: Sequence[Any] = (),
    kappa_max: float | None = None,
    d_safe: float = 0.0,
    *,
    rule: Rule | None = None,
    mode: Mode = "paper",
    objective: Objective = "energy",
    max_iterations: int = 200,
    max_waypoints: int | None = None,
    case: CaseInfo | None = None,
    continuity: str | None = None,
) -> PlanResult:
    """The waypoint method: one intermediate pose per blocking obstacle
    (the first obstacle the path meets, then the next), two PH quintics
    around each, every chain re-checked against all obstacles.

    ``rule``: ``"paper"`` (section 4.1-4.2 and Figure 16 literally),
    ``"extended"``, ``"tangent"``, ``"search"`` or ``"auto"`` (default; see
    :mod:`~phfast.planning.rules`). ``max_iterations`` bounds the rounds of
    the iterative process per waypoint; ``max_waypoints`` (default twice the
    obstacles) the waypoints. ``case``: the pair's case when the caller has
    classified it already. ``continuity``: ``"G2"`` (the default,
    ``None``, as :func:`~phfast.planning.plan`: also curvature-continuous,
    each join tuned by a tangent magnitude or the waypoint's heading; a plan
    whose joins cannot be made G2 is infeasible with that reason, never
    silently G1) or ``"G1"`` (the paper: tangent-continuous joins; the
    default of ``rule="paper"``, the paper's literal procedure)."""
    rule = DEFAULT_RULE if rule is None else rule
    v.check_choice(rule, "rule", RULES)
    continuity = default_continuity(continuity, rule)
    s, g, obs, kappa_max, d_safe, max_iterations, max_wp = _validate(
        start, goal, obstacles, kappa_max, d_safe, rule, mode, objective, max_iterations, max_waypoints, case,
        continuity
    )
    case = case or classify(s, g, mode)
    blocked = blocked_end(s, g, obs, d_safe)
    if blocked is not None:
        return make_result(None, obs, kappa_max, d_safe, "waypoint", case, reason=blocked, rule=rule,
                           continuity=continuity)
    if continuity == "G1":
        return _by_rule(s, g, obs, kappa_max, d_safe, rule, mode, objective, max_iterations, max_wp, case, "G1")
    # G2: joined waypoint by waypoint by the rule (for "auto", the cheap
    # tangent rule), then a G1 plan with a margin made G2, then (for "auto")
    # the search rule joined waypoint by waypoint.
    first_rule = "tangent" if rule == "auto" else rule
    found = _plan(s, g, obs, kappa_max, d_safe, first_rule, mode, objective, max_iterations, max_wp, case, "G2")
    iterations = found.iterations
    if found.feasible:
        return found
    for attempt in ("margin", "search"):
        if attempt == "margin":
            again = _g2_from_g1(s, g, obs, kappa_max, d_safe, rule, mode, objective, max_iterations, max_wp, case)
        elif rule == "auto":
            again = _plan(s, g, obs, kappa_max, d_safe, "search", mode, objective, max_iterations, max_wp, case, "G2")
        else:
            again = None
        if again is not None:
            iterations += again.iterations
            if again.feasible:
                return PlanResult(**{**again.__dict__, "iterations": iterations})
    return PlanResult(**{**found.__dict__, "iterations": iterations})


def _by_rule(s, g, obs, kappa_max, d_safe, rule, mode, objective, max_iterations, max_wp, case, continuity):
    """The waypoint method by ``rule`` ("auto": tangent, then search)."""
    if rule != "auto":
        return _plan(s, g, obs, kappa_max, d_safe, rule, mode, objective, max_iterations, max_wp, case, continuity)
    first = _plan(s, g, obs, kappa_max, d_safe, "tangent", mode, objective, max_iterations, max_wp, case, continuity)
    if first.feasible:
        return first
    second = _plan(s, g, obs, kappa_max, d_safe, "search", mode, objective, max_iterations, max_wp, case, continuity)
    if second.feasible:
        return PlanResult(**{**second.__dict__, "iterations": first.iterations + second.iterations})
    return first


#: The G2 fallback's margins: G1 plans with ``d_safe`` (or, for
#: ``d_safe = 0``, a hundredth of the chord) times these, made G2 after.
G2_MARGINS = (1.25, 1.6, 2.2)


def _g2_from_g1(s, g, obs, kappa_max, d_safe, rule, mode, objective, max_iterations, max_wp, case):
    """The G2 fallback, when joining waypoint by waypoint fails: a G1 plan
    with a wider margin (:data:`G2_MARGINS`), its joins then tuned to G2
    (:func:`g2_poses`, which moves the segments a little, into the margin),
    kept when the tuned path passes the full check with the real
    ``d_safe`` and ``kappa_max``; None when no margin gives one."""
    scale = s.distance_to(g)
    iterations = 0
    for m in G2_MARGINS:
        wide = d_safe * m if d_safe > 0 else (m - 1.0) * 0.01 * scale
        g1 = _by_rule(s, g, obs, kappa_max, wide, rule, mode, objective, max_iterations, max_wp, case, "G1")
        iterations += g1.iterations
        if not g1.feasible or g1.path is None:
            continue
        poses = [q.start for q in g1.path.segments] + [g]
        ks = [(abs(q.w[0]) ** 2 / a.distance_to(b), abs(q.w[2]) ** 2 / a.distance_to(b))
              for q, a, b in zip(g1.path.segments, poses, poses[1:])]
        tuned = g2_poses(poses, ks)
        if tuned is None:
            continue
        path = join(*tuned)
        if verdict(path, obs, kappa_max, d_safe, "G2")[0]:
            return make_result(path, obs, kappa_max, d_safe, "waypoint", case, tuned[0][1:-1], iterations,
                               [*g1.stages, path], None, rule, "G2")
    return make_result(None, obs, kappa_max, d_safe, "waypoint", case, (), iterations, (), "no G2 tuning", rule, "G2")


def _plan(
    start: Pose, goal: Pose, obstacles: list[Obstacle], kappa_max: float | None, d_safe: float, rule: str, mode: Mode,
    objective: Objective, max_iterations: int, max_waypoints: int | None, case: CaseInfo, continuity: str,
) -> PlanResult:
    poses: list[Pose] = [start, goal]
    kscales: list[tuple[float, float]] = [(1.0, 1.0)]  # per segment (k_start, k_end) x chord
    cases: list[CaseInfo] = [case]  # per segment
    waypoints: list[Pose] = []
    iterations = 0
    stages: list[PHPath] = []
    limit = max_waypoints if max_waypoints is not None else max(1, 2 * len(obstacles))
    handled: set[tuple[Any, ...]] = set()

    def insert(seg: int, wp: Waypoint) -> None:
        w = Pose(wp[0], wp[1], wp[2])
        poses.insert(seg + 1, w)
        kscales[seg : seg + 1] = [(wp[3][0], wp[3][1]), (wp[3][2], wp[3][3])]
        cases[seg : seg + 1] = [classify(poses[seg], w, mode), classify(w, poses[seg + 2], mode)]
        waypoints.append(w)

    def result(reason: str | None = None) -> PlanResult:
        path = join(poses, kscales)
        # G2 may turn the waypoints' headings: report them as flown (path order).
        wps = waypoints if continuity == "G1" else poses[1:-1]
        return make_result(path, obstacles, kappa_max, d_safe, "waypoint", case, wps, iterations, stages, reason, rule,
                           continuity)

    def held(seg: int) -> Joins:
        """The joins of a chain inserted into segment ``seg`` (for G2 after a
        waypoint: the curvature it must start with)."""
        if continuity != "G2" or seg == 0:
            return Joins(continuity)
        return Joins(continuity, end_curvature(poses, kscales, seg - 1))

    while True:
        if continuity == "G2" and len(poses) > 3:  # a new waypoint may disturb its neighbours' joins
            tuned = g2_poses(poses, kscales)
            if tuned is None:
                return result("no curvature-continuous (G2) joins found for these waypoints")
            poses[:], kscales[:] = tuned
        path = join(poses, kscales)
        stages.append(path)
        if verdict(path, obstacles, kappa_max, d_safe, continuity)[0] or len(waypoints) >= limit:
            break
        hit = _first_violation(path, obstacles, d_safe)
        if hit is None:
            # Clearance holds but the curvature bound does not: tune magnitudes.
            tuned_poses, kscales, it = _tune_magnitudes(poses, kscales, obstacles, kappa_max, d_safe, continuity)
            poses[:] = tuned_poses
            iterations += it
            path = join(poses, kscales)
            stages.append(path)
            if verdict(path, obstacles, kappa_max, d_safe, continuity)[0] or not obstacles or rule == "paper":
                break
            # Still too curved (e.g. a turn-around at the goal): a searched
            # waypoint around the nearest obstacle gives the shape freedom a
            # single quintic lacks; its segment is the most curved one.
            seg = int(np.argmax([q.max_curvature for q in path.segments]))
            obs_index = int(path.min_clearance(list(obstacles))[1])
            if (seg, obs_index, "kappa") in handled:
                break
            handled.add((seg, obs_index, "kappa"))
            wp, it, _ = _insert(poses[seg], poses[seg + 1], cases[seg], obstacles[obs_index], obstacles, kappa_max,
                                d_safe, "search", mode, objective, max_iterations, held(seg))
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
        wp, it, hist = _insert(a, b, cases[seg], obstacles[obs_index], obstacles, kappa_max, d_safe, rule, mode,
                               objective, max_iterations, held(seg))
        iterations += it
        stages += [join([a, Pose(h[0], h[1], h[2]), b], [(h[3][0], h[3][1]), (h[3][2], h[3][3])]) for h in hist]
        if wp is None:
            if hist:  # keep the least-bad attempt, so the result shows it
                insert(seg, hist[-1])
            return result(f"no intermediate pose found around obstacle {obs_index} ({rule} rule, {it} rounds)")
        insert(seg, wp)
    return result()
