"""From path to flight: certified polylines (waypoints at a chord
tolerance), the time law and timed setpoints, and the exports to files that
autopilots and GIS read."""

from __future__ import annotations

from .interpolator import ParameterSteps, exact_parameters, farouki_shah, farouki_shah_step, time_grid
from .polyline import Polyline, chord_deviation_bound, polyline
from .spatial import COLUMNS3, Setpoints3, spatial_setpoints
from .setpoints import COLUMNS, INTERPOLATORS, Setpoints, setpoints, swarm_setpoints
from .swarm3_flight import swarm_paths3, swarm_setpoints3, write_swarm3
from .timelaw import G0, SpeedLimits, SpeedProfile, speed_profile

__all__ = [
    "Polyline",
    "chord_deviation_bound",
    "polyline",
    "G0",
    "SpeedLimits",
    "SpeedProfile",
    "speed_profile",
    "ParameterSteps",
    "exact_parameters",
    "farouki_shah",
    "farouki_shah_step",
    "time_grid",
    "COLUMNS",
    "INTERPOLATORS",
    "Setpoints",
    "setpoints",
    "swarm_setpoints",
    "COLUMNS3",
    "Setpoints3",
    "spatial_setpoints",
    "swarm_paths3",
    "swarm_setpoints3",
    "write_swarm3",
]
