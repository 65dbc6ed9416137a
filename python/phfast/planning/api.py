"""``plan()``: the front door to the planners."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Literal

from .. import args as v
from .._core import PHPath, PHQuintic, Pose
from ..cases import classify
from ..errors import InvalidInputError
from .baseline import plan_curvature
from .result import PlanResult, make_result
from .verify import blocked_end
from .waypoint import RULES, plan_waypoint

__all__ = ["Method", "METHODS", "plan"]

Method = Literal["auto", "curvature", "waypoint", "direct"]
METHODS: tuple[str, ...] = ("auto", "direct", "curvature", "waypoint")

_WAYPOINT_OPTIONS = ("rule", "mode", "objective", "max_iterations", "max_waypoints")
_CURVATURE_OPTIONS = ("mode", "objective", "k_range", "grid", "refine", "tol", "max_length_ratio", "max_length", "explain")
#: The baseline pass of method="auto": a coarse grid, objective length,
#: capped at the waypoint path's length (it can only win by being shorter).
AUTO_BASELINE = {"grid": 16, "objective": "length", "tol": 1e-3, "explain": False}


def _check_options(options: dict[str, Any]) -> None:
    """Every option is validated up front, whichever method runs."""
    for key, val in options.items():
        if key not in _WAYPOINT_OPTIONS + _CURVATURE_OPTIONS:
            raise TypeError(f"plan() got an unexpected option {key!r}")
        if key == "rule" and val is not None:
            v.check_choice(val, "rule", RULES)
        elif key == "mode":
            v.check_choice(val, "mode", ("paper", "chord"))
        elif key == "objective":
            v.check_choice(val, "objective", ("energy", "length"))
        elif key == "max_iterations":
            v.check_count(val, key, 0)
        elif key == "max_waypoints":
            v.check_count(val, key, 0, allow_none=True)
        elif key == "grid":
            v.check_grid(val)
        elif key == "k_range":
            v.check_k_range(val)
        elif key in ("tol", "max_length"):
            v.check_positive(val, key, allow_none=key == "max_length")
        elif key == "max_length_ratio":
            v.check_positive(val, key, allow_none=True)
        elif key in ("refine", "explain"):
            v.check_flag(val, key)


def plan(
    start: Pose | Sequence[float],
    goal: Pose | Sequence[float],
    obstacles: Sequence[Any] = (),
    kappa_max: float | None = None,
    d_safe: float = 0.0,
    method: Method = "auto",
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
    feasible, else the waypoint method, unless a single quintic *shorter*
    than its path clears and obeys the bound (the baseline pass
    :data:`AUTO_BASELINE`, capped at that length: it costs little when no
    such curve exists). Shortest, not least energy: the baseline's
    least-energy curve is often a loop many chords long."""
    s, g = v.as_pose(start, "start"), v.as_pose(goal, "goal")
    if s.distance_to(g) == 0.0:
        raise InvalidInputError(f"start and goal positions coincide: {s.position}")
    kappa_max, d_safe = v.check_bounds(kappa_max, d_safe)
    if not isinstance(method, str) or method not in METHODS:
        raise InvalidInputError(f"method must be one of {METHODS}, got {method!r}")
    obs = v.as_obstacles(obstacles)
    _check_options(options)
    mode = options.get("mode", "paper")
    case = classify(s, g, mode)
    wp_opts = {k: val for k, val in options.items() if k in _WAYPOINT_OPTIONS}
    cv_opts = {k: val for k, val in options.items() if k in _CURVATURE_OPTIONS}
    if method == "curvature":
        return plan_curvature(s, g, obs, kappa_max, d_safe, case=case, **cv_opts)
    if method == "waypoint":
        return plan_waypoint(s, g, obs, kappa_max, d_safe, case=case, **wp_opts)
    direct = make_result(PHPath([PHQuintic.from_poses(s, g)]), obs, kappa_max, d_safe, "direct", case)
    if method == "direct" or direct.feasible:
        return direct
    blocked = blocked_end(s, g, obs, d_safe)
    if blocked is not None:
        return make_result(None, obs, kappa_max, d_safe, "auto", case, reason=blocked)
    wp = plan_waypoint(s, g, obs, kappa_max, d_safe, case=case, **wp_opts)
    base_opts = {**AUTO_BASELINE, **cv_opts}
    if wp.feasible:
        base_opts["max_length"] = wp.length
    base = plan_curvature(s, g, obs, kappa_max, d_safe, case=case, **base_opts)
    if base.feasible and (not wp.feasible or base.length < wp.length):
        return base
    return wp
