"""The paper's method and phfast's extensions of it: an intermediate pose
per blocking obstacle, joined to its neighbours by two PH quintics
(:mod:`~phfast.planning.insertion`). The rules are in
:mod:`~phfast.planning.rules` (paper, extended, tangent) and
:mod:`~phfast.planning.search`; ``"auto"`` is the tangent rule, then the
search when the tangent rule finds nothing. G2 plans have a fallback of
their own (:func:`_g2_from_g1`)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Literal

from .._core import Pose
from ..cases import CaseInfo, Mode, classify
from .. import args as v
from .chains import Objective, join
from .continuity import chain_of, g2_poses
from .insertion import Problem, plan_by_insertion
from .result import PlanResult, make_result
from .verify import blocked_end, check_kappa_rate_max, check_start_curvature, default_continuity

__all__ = ["RULES", "DEFAULT_RULE", "Rule", "plan_waypoint"]

Rule = Literal["paper", "extended", "tangent", "search", "auto"]
RULES: tuple[str, ...] = ("paper", "extended", "tangent", "search", "auto")

#: The waypoint rule used when none is given: "auto" = the tangent rule with
#: its iterative process first (well under a millisecond on the paper's
#: scene), the search only when that finds nothing.
DEFAULT_RULE: Rule = "auto"

def _problem(start, goal, obstacles, kappa_max, d_safe, rule, mode, objective, max_iterations, max_waypoints, case,
             continuity, start_curvature, kappa_rate_max) -> Problem:
    """The arguments of :func:`plan_waypoint`, validated, as a :class:`Problem`."""
    v.check_choice(rule, "rule", RULES)
    continuity = default_continuity(continuity, rule)
    s, g = v.as_pose(start, "start"), v.as_pose(goal, "goal")
    v.check_ends(s, g)
    k, d = v.check_bounds(kappa_max, d_safe)
    v.check_choice(mode, "mode", ("paper", "chord"))
    v.check_choice(objective, "objective", ("energy", "length"))
    it = v.check_count(max_iterations, "max_iterations", 0)
    nw = v.check_count(max_waypoints, "max_waypoints", 0, allow_none=True)
    if case is not None and not isinstance(case, CaseInfo):
        raise TypeError(f"case must be a CaseInfo or None, got {v.describe(case)}")
    kappa0 = check_start_curvature(start_curvature, continuity)
    rate = check_kappa_rate_max(kappa_rate_max)
    assert it is not None  # allow_none=False
    return Problem(s, g, tuple(v.as_obstacles(obstacles)), k, d, mode, objective, it, nw, case or classify(s, g, mode),
                   continuity, kappa0, rate)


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
    start_curvature: float | None = None,
    kappa_rate_max: float | None = None,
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
    default of ``rule="paper"``, the paper's literal procedure).
    ``start_curvature`` (1/m, signed, G2 only): the curvature the path must
    start with, e.g. the vehicle's own when re-planning in flight.
    ``kappa_rate_max`` (1/m^2): a bound on ``|dkappa/ds|``, searched under
    (see :func:`~phfast.planning.plan`)."""
    rule = DEFAULT_RULE if rule is None else rule
    pb = _problem(start, goal, obstacles, kappa_max, d_safe, rule, mode, objective, max_iterations, max_waypoints,
                  case, continuity, start_curvature, kappa_rate_max)
    blocked = blocked_end(pb.start, pb.goal, pb.obstacles, pb.d_safe)
    if blocked is not None:
        return make_result(None, pb.obstacles, pb.kappa_max, pb.d_safe, "waypoint", pb.case, reason=blocked, rule=rule,
                           continuity=pb.continuity)
    if pb.continuity == "G1":
        return _by_rule(pb, rule)
    # G2: joined waypoint by waypoint by the rule (for "auto", the cheap
    # tangent rule), then a G1 plan with a margin made G2, then (for "auto")
    # the search rule joined waypoint by waypoint.
    found = plan_by_insertion(pb, "tangent" if rule == "auto" else rule)
    iterations = found.iterations
    if found.feasible:
        return found
    for attempt in ("margin", "search"):
        if attempt == "margin":
            again: PlanResult | None = _g2_from_g1(pb, rule)
        else:
            again = plan_by_insertion(pb, "search") if rule == "auto" else None
        if again is not None:
            iterations += again.iterations
            if again.feasible:
                return PlanResult(**{**again.__dict__, "iterations": iterations})
    return PlanResult(**{**found.__dict__, "iterations": iterations})


def _by_rule(pb: Problem, rule: str) -> PlanResult:
    """The waypoint method by ``rule`` ("auto": tangent, then search)."""
    if rule != "auto":
        return plan_by_insertion(pb, rule)
    first = plan_by_insertion(pb, "tangent")
    if first.feasible:
        return first
    second = plan_by_insertion(pb, "search")
    if second.feasible:
        return PlanResult(**{**second.__dict__, "iterations": first.iterations + second.iterations})
    return first


#: The G2 fallback's margins: G1 plans with ``d_safe`` (or, for
#: ``d_safe = 0``, a hundredth of the chord) times these, made G2 after.
G2_MARGINS = (1.25, 1.6, 2.2)


def _g2_from_g1(pb: Problem, rule: str) -> PlanResult:
    """The G2 fallback, when joining waypoint by waypoint fails: a G1 plan
    with a wider margin (:data:`G2_MARGINS`), its joins (and the start's
    curvature, when given) then tuned to G2 (:func:`g2_poses`, which moves
    the segments a little, into the margin), kept when the tuned path
    passes the full check with the real ``d_safe`` and ``kappa_max``."""
    scale = pb.start.distance_to(pb.goal)
    iterations = 0
    for m in G2_MARGINS:
        wide = pb.d_safe * m if pb.d_safe > 0 else (m - 1.0) * 0.01 * scale
        g1 = _by_rule(pb.with_(d_safe=wide, continuity="G1", start_curvature=None, kappa_rate_max=None), rule)
        iterations += g1.iterations
        if not g1.feasible or g1.path is None:
            continue
        tuned = g2_poses(*chain_of(g1.path, pb.start, pb.goal), pb.start_curvature)
        if tuned is None:
            continue
        path = join(*tuned)
        if pb.check(path):
            return make_result(path, pb.obstacles, pb.kappa_max, pb.d_safe, "waypoint", pb.case, tuned[0][1:-1],
                               iterations, [*g1.stages, path], None, rule, "G2", start_curvature=pb.start_curvature,
                               kappa_rate_max=pb.kappa_rate_max)
    return make_result(None, pb.obstacles, pb.kappa_max, pb.d_safe, "waypoint", pb.case, (), iterations, (),
                       "no wider-margin G1 plan could be tuned to G2", rule, "G2")
