"""Cooperative planning of a swarm of UAVs, and flight simulation.

n UAVs leave a base at the same time, each from its own start pose to its own
final pose at the target, at constant altitude (the paper's section 2). The
plan must give

* **simultaneous arrival**: equal path lengths flown at a common cruise
  speed — the shorter paths are lengthened to the longest by scaling their
  tangent magnitudes with every segment's Hermite branch held fixed, to a
  relative 1e-9; where a path cannot be matched, its speed is set within
  ``[v_min, v_max]`` instead;
* **no inter-collision**: the time-synchronised minimum distance between every
  pair of vehicles (certified by the Rust core) is at least ``d_sep``; a
  violating pair is repaired by reshaping one vehicle's path (the ratio of its
  tangent magnitudes, at the same length) and re-checked;
* every path obeys ``kappa_max`` and keeps ``d_safe`` from the known
  obstacles; moving obstacles with known trajectories are avoided in time.

:func:`simulate` flies the plan: when a pop-up obstacle comes within a
vehicle's sensor range, that vehicle alone re-plans from its current pose
(G1 at the switch) with the paper's method, keeps the common arrival time
(length matched, or speed within bounds), and its separation from every
other vehicle is re-checked for the rest of the flight. Units: metres,
seconds, radians, 1/m.
"""

from .plan import plan_swarm
from .reshape import LENGTH_TOL, lengthen_to
from .results import SwarmPlan, VehiclePlan
from .scenario import SwarmScenario, formation
from .simulate import simulate
from .timeline import Event, Timeline

__all__ = [
    "LENGTH_TOL",
    "SwarmScenario",
    "SwarmPlan",
    "VehiclePlan",
    "Event",
    "Timeline",
    "formation",
    "plan_swarm",
    "simulate",
    "lengthen_to",
]
