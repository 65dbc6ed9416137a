"""Obstacle avoidance with PH quintics: the paper's baseline and method,
and phfast's extensions, each under its own name.

* :func:`plan_curvature` (:mod:`.baseline`) — the baseline, *curvature
  manipulation*: the best single PH quintic between the fixed poses, both
  constraints imposed, solved over k0, k1 and the four branches.
* :func:`plan_waypoint` (:mod:`.waypoint`) — an intermediate pose per
  blocking obstacle; rules in :mod:`.rules` (``paper``, ``extended``,
  ``tangent``) and :mod:`.search` (``search``), ``auto`` by default.
* :func:`plan` (:mod:`.api`) — the front door.
* :mod:`.verify` — the one feasibility rule; :mod:`.chains` — batch
  evaluation of candidates by the Rust core; :mod:`.result` — ``PlanResult``.
"""

from .api import AUTO_BASELINE, METHODS, Method, plan
from .baseline import DEFAULT_GRID, DEFAULT_K_RANGE, free_length, plan_curvature
from .chains import Objective
from .result import PlanResult
from .verify import CLEAR_RTOL, KAPPA_RTOL, check_path, min_path_clearance
from .waypoint import DEFAULT_RULE, RULES, Rule, plan_waypoint

__all__ = [
    "AUTO_BASELINE",
    "CLEAR_RTOL",
    "DEFAULT_GRID",
    "DEFAULT_K_RANGE",
    "DEFAULT_RULE",
    "KAPPA_RTOL",
    "METHODS",
    "RULES",
    "Method",
    "Objective",
    "PlanResult",
    "Rule",
    "check_path",
    "free_length",
    "min_path_clearance",
    "plan",
    "plan_curvature",
    "plan_waypoint",
]
