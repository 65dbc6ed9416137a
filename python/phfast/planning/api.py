"""``plan()``: the front door to the planners."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Any, Literal

import numpy as np

from .. import args as v
from .._core import PHPath, PHQuintic, Pose
from ..cases import classify
from ..errors import InvalidInputError
from .baseline import check_length_ratio, check_tol, plan_curvature
from .result import PlanResult, make_result
from .continuity import held_start
from .verify import blocked_end, check_kappa_rate_max, check_start_curvature, default_continuity, kappa_mask
from .waypoint import RULES, plan_waypoint

__all__ = ["Method", "METHODS", "plan"]

Method = Literal["auto", "curvature", "waypoint", "direct"]
METHODS: tuple[str, ...] = ("auto", "direct", "curvature", "waypoint")

_WAYPOINT_OPTIONS = ("rule", "mode", "objective", "max_iterations", "max_waypoints")
_CURVATURE_OPTIONS = (
    "mode", "objective", "k_range", "grid", "refine", "tol", "effort", "max_length_ratio", "max_length", "explain"
)
#: The baseline pass of method="auto": a coarse grid, objective length,
#: capped at the waypoint path's length (it can only win by being shorter);
#: when the coarse grid holds a feasible curve (the one case in which it is
#: returned) a light refinement (window search only, to 1 %) polishes it.
AUTO_BASELINE = {"grid": 16, "objective": "length", "explain": False, "refine": False}
AUTO_POLISH = {"refine": True, "effort": "light", "tol": 5e-2}
#: A single quintic longer than this multiple of the direct quintic is a
#: loop: when the tangent rule fails, auto then runs the search too.
AUTO_LOOP = 1.25


def check_options(options: dict[str, Any]) -> None:
    """Every option of :func:`plan` is validated up front, whichever method
    runs (also by ``experiments.Scenario`` and the sweeps)."""
    for key, val in options.items():
        if key not in _WAYPOINT_OPTIONS + _CURVATURE_OPTIONS + ("continuity", "kappa_rate_max"):
            raise TypeError(f"plan() got an unexpected option {key!r}")
        if key == "continuity":
            default_continuity(val, None)
        elif key == "kappa_rate_max":
            check_kappa_rate_max(val)
        elif key == "rule" and val is not None:
            v.check_choice(val, "rule", RULES)
        elif key == "mode":
            v.check_choice(val, "mode", ("paper", "chord"))
        elif key == "objective":
            v.check_choice(val, "objective", ("energy", "length"))
        elif key == "effort":
            v.check_choice(val, key, ("full", "light"))
        elif key == "max_iterations":
            v.check_count(val, key, 0)
        elif key == "max_waypoints":
            v.check_count(val, key, 0, allow_none=True)
        elif key == "grid":
            v.check_grid(val)
        elif key == "k_range":
            v.check_k_range(val)
        elif key == "tol":
            check_tol(val)
        elif key == "max_length":
            v.check_positive(val, key, allow_none=True)
        elif key == "max_length_ratio":
            check_length_ratio(val)
        elif key in ("refine", "explain"):
            v.check_flag(val, key)


def plan(
    start: Pose | Sequence[float],
    goal: Pose | Sequence[float],
    obstacles: Sequence[Any] = (),
    kappa_max: float | None = None,
    d_safe: float = 0.0,
    method: Method = "auto",
    *,
    continuity: str | None = None,
    start_curvature: float | None = None,
    kappa_rate_max: float | None = None,
    **options: Any,
) -> PlanResult:
    """Plans a PH path from ``start`` to ``goal`` (poses in metres and
    radians, a ``Pose`` or ``(x, y, heading)``) around ``obstacles``, keeping
    ``d_safe`` metres from them and the curvature at most ``kappa_max`` (1/m,
    None for no bound).

    ``method``: ``"direct"`` (the plain PH quintic), ``"curvature"`` (the
    baseline, :func:`plan_curvature`; its options are passed on),
    ``"waypoint"`` (:func:`plan_waypoint`; ``rule=``, ``mode=``,
    ``objective=``, ... passed on) or ``"auto"``: the plain quintic if it is
    feasible; else the waypoint method's tangent rule (or ``rule=``), unless
    a single quintic shorter than its path is feasible (a coarse baseline
    pass capped at that length, :data:`AUTO_BASELINE`, polished by
    :data:`AUTO_POLISH` when it is returned); the search rule only when
    neither is feasible, or when the tangent rule fails and the single quintic
    is a loop (longer than :data:`AUTO_LOOP` x the direct quintic), since the
    search costs ten to a hundred times more. Shortest, not least energy: the baseline's
    least-energy curve is often a loop many chords long.

    ``continuity``: ``"G2"`` (the default, ``None``, except for the
    paper's literal ``rule="paper"``, which keeps the paper's G1): waypoint
    paths with curvature-continuous joins too, which a fixed-wing autopilot
    can fly without a bank-angle step (see :func:`plan_waypoint`; a single
    quintic is G2 already), or ``"G1"``, the paper's tangent-continuous
    joins. An infeasible G2 plan says why; it never falls back to G1
    silently. ``start_curvature`` (1/m, signed, left turns positive; G2
    only): the curvature the path must start with, e.g. the vehicle's own
    when re-planning in flight, so that the bank angle does not step at the
    switch; a single quintic meets it by its start magnitude.
    ``kappa_rate_max`` (1/m^2): a bound on ``|dkappa/ds|`` (exact, within the
    segments; a curvature step at a join is an unbounded rate, so waypoint
    paths need G2). A fixed-wing vehicle at speed ``V`` banks at
    ``phi = atan(V^2 kappa / g)``, so its roll rate is ``(V^3 / g) dkappa/ds
    / (1 + (V^2 kappa / g)^2) <= (V^3 / g) dkappa/ds``: a roll-rate limit
    ``p_max`` (rad/s) is met by ``kappa_rate_max = p_max g / V^3``. The
    waypoint method searches under the bound; the single-quintic methods
    are checked against it."""
    s, g = v.as_pose(start, "start"), v.as_pose(goal, "goal")
    v.check_ends(s, g)
    kappa_max, d_safe = v.check_bounds(kappa_max, d_safe)
    if not isinstance(method, str) or method not in METHODS:
        raise InvalidInputError(f"method must be one of {METHODS}, got {method!r}")
    obs = v.as_obstacles(obstacles)
    check_options(options)
    continuity = default_continuity(continuity, options.get("rule"))
    kappa0 = check_start_curvature(start_curvature, continuity)
    rate_max = check_kappa_rate_max(kappa_rate_max)
    mode = options.get("mode", "paper")
    case = classify(s, g, mode)
    wp_opts = {**{k: val for k, val in options.items() if k in _WAYPOINT_OPTIONS}, "continuity": continuity,
               "start_curvature": kappa0,
               "kappa_rate_max": rate_max}
    cv_opts = {k: val for k, val in options.items() if k in _CURVATURE_OPTIONS}

    def single(r: PlanResult) -> PlanResult:
        """A single-quintic result with the start curvature held and the
        rate bound checked (re-verified)."""
        if r.path is None:
            return replace(r, continuity=continuity, start_curvature=kappa0)
        if kappa0 is None:
            if rate_max is None:
                return replace(r, continuity=continuity)
            return make_result(r.path, obs, kappa_max, d_safe, r.method, case, (), r.iterations, r.stages, None, None,
                               continuity, kappa_rate_max=rate_max)
        path = held_start(r.path, s, g, kappa0)
        if path is None:
            return replace(r, feasible=False, continuity=continuity, start_curvature=kappa0,
                           reason=f"no {r.method} quintic starts with curvature {kappa0:.6g} 1/m")
        return make_result(path, obs, kappa_max, d_safe, r.method, case, (), r.iterations, (*r.stages, path),
                           None, None, continuity, start_curvature=kappa0, kappa_rate_max=rate_max)

    def curvature(**opts: Any) -> PlanResult:
        return single(plan_curvature(s, g, obs, kappa_max, d_safe, case=case, **opts))

    if kappa0 is not None and not kappa_mask(np.array([abs(kappa0)]), kappa_max)[0]:
        return make_result(None, obs, kappa_max, d_safe, method, case, continuity=continuity, start_curvature=kappa0,
                           reason=f"start_curvature {kappa0:.6g} 1/m exceeds kappa_max {kappa_max:.6g} 1/m")
    if method == "curvature":
        return curvature(**cv_opts)
    if method == "waypoint":
        return plan_waypoint(s, g, obs, kappa_max, d_safe, case=case, **wp_opts)
    direct = single(make_result(PHPath([PHQuintic.from_poses(s, g)]), obs, kappa_max, d_safe, "direct", case,
                                continuity=continuity))
    if method == "direct" or direct.feasible:
        return direct
    blocked = blocked_end(s, g, obs, d_safe)
    if blocked is not None:
        return make_result(None, obs, kappa_max, d_safe, "auto", case, reason=blocked, continuity=continuity,
                           start_curvature=kappa0)
    # The cheap candidates first: the tangent rule (unless a rule is given)
    # and a coarse single-quintic pass capped at its length; the search
    # fallback only when neither is feasible.
    explicit_rule = wp_opts.get("rule") is not None
    wp = plan_waypoint(s, g, obs, kappa_max, d_safe, case=case, **{"rule": "tangent", **wp_opts})
    base_opts = {**AUTO_BASELINE, **cv_opts, **({"max_length": wp.length} if wp.feasible else {})}
    base = curvature(**base_opts)
    if wp.feasible and base.feasible and base.length > wp.length:  # a held start curvature lengthened it
        return wp
    if not base.feasible:
        if not wp.feasible and not explicit_rule:
            wp = plan_waypoint(s, g, obs, kappa_max, d_safe, case=case, **{**wp_opts, "rule": "auto"})
        return wp
    if "refine" not in cv_opts:  # it is returned: polish it (within the same cap)
        polished = curvature(**{**base_opts, **AUTO_POLISH})
        base = polished if polished.feasible and polished.length <= base.length else base
    if not wp.feasible and not explicit_rule and base.length > AUTO_LOOP * direct.length:
        # The only cheap path is a loop: the search is worth its cost here.
        searched = plan_waypoint(s, g, obs, kappa_max, d_safe, case=case, **{**wp_opts, "rule": "search"})
        if searched.feasible and searched.length < base.length:
            return searched
    return base
