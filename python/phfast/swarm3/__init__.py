"""A swarm with altitude: every vehicle planned by :func:`phfast.plan3`
between its ``Pose3`` start and goal, a common arrival time (vehicle ``i``
flies its path of length ``L_i`` m at ``L_i / T`` m/s, ``T = max L_i /
speed`` s), the 3-D separation of every pair certified by dense sampling
with a Lipschitz bound, and conflicting pairs repaired in 3-D.

* :mod:`.separation` — :func:`pair_separation3` (sampled minimum and
  certified bound, :data:`SAMPLES` instants, :data:`MAX_ROUNDS` refinement
  rounds) and the closest approach.
* :mod:`.fleet` — the swarm's state: timing and every pair's separation.
* :mod:`.repair` — the repairs: altitude waypoint, detour around a stand-in
  sphere, reshape (timing), and which vehicle moves.
* :mod:`.plan` — :func:`plan_swarm3` and :class:`SwarmPlan3`.
"""

from .plan import SwarmPlan3, plan_swarm3
from .repair import KINDS
from .separation import MAX_ROUNDS, SAMPLES, pair_separation3

__all__ = ["SwarmPlan3", "plan_swarm3", "pair_separation3", "SAMPLES", "MAX_ROUNDS", "KINDS"]
