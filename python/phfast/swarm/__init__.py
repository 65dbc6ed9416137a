"""Cooperative planning of a swarm of UAVs, and flight simulation.

n UAVs leave a base at the same time, each from its own start pose to its own
final pose at the target, at constant altitude (the paper's section 2). The
plan (:func:`plan_swarm`) gives

* **simultaneous arrival** (:mod:`.arrival`): by each vehicle's own speed
  within ``[v_min, v_max]`` first, lengthening only what the speeds cannot
  absorb (``arrival="auto"``); or equal lengths at one speed, the paper's
  framework (``"length"``); or speeds only (``"speed"``);
* **no inter-collision** (:mod:`.deconflict`): the certified time-
  synchronised minimum distance between every pair is at least ``d_sep``;
  the closest pair is repaired by cheap same-length reshapes first, then by
  a sidestep of either vehicle around stand-ins for its neighbours;
* **lanes kept** where it costs little (``keep_lanes``);
* every path obeys ``kappa_max`` and keeps ``d_safe`` from the known
  obstacles; moving obstacles with known trajectories are avoided in time.

:func:`simulate` flies the plan (:mod:`.simulate`, :mod:`.replan`,
:mod:`.flight_checks`): when a pop-up obstacle comes within a vehicle's
sensor range, that vehicle alone re-plans from its current pose (G1 at the
switch), keeps the common arrival time and its separation from every other
vehicle; minimum separation and clearance are certified on the flown legs.
Units: metres, seconds, radians, 1/m.
"""

from .plan import plan_swarm
from .reshape import LENGTH_TOL, lengthen_to
from .results import SwarmPlan, VehiclePlan
from .scenario import SwarmScenario, formation
from .simulate import simulate
from .timeline import Event, Leg, Timeline

__all__ = [
    "LENGTH_TOL",
    "SwarmScenario",
    "SwarmPlan",
    "VehiclePlan",
    "Event",
    "Leg",
    "Timeline",
    "formation",
    "plan_swarm",
    "simulate",
    "lengthen_to",
]
