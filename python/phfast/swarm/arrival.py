"""Simultaneous arrival: lengths and speeds to a common arrival time."""

from __future__ import annotations

import numpy as np

from .._core import PHPath
from ..geometry import Obstacle
from .reshape import LENGTH_TOL, lengthen_to
from .scenario import SwarmScenario


def _equalise(
    sc: SwarmScenario, paths: list[PHPath], known: list[list[Obstacle]], repairs: list[str]
) -> tuple[list[PHPath], list[float], float] | str:
    """Simultaneous arrival: the shorter paths lengthened to the longest
    (branches held), else their speeds lowered; a common arrival time within
    the speed bounds. Returns (paths, speeds, arrival time) or a reason."""
    paths = list(paths)
    target = max(p.length for p in paths)
    speeds = [sc.speed] * sc.n
    for i, p in enumerate(paths):
        if abs(p.length - target) <= LENGTH_TOL * target:
            continue
        q = lengthen_to(p, target, known[i], sc.kappa_max, sc.d_safe)
        if q is not None:
            paths[i] = q
            repairs.append(f"vehicle {i}: lengthened {p.length:.6g} m -> {target:.6g} m")
        else:
            speeds[i] = sc.speed * p.length / target
            repairs.append(f"vehicle {i}: length kept ({p.length:.6g} m), speed {speeds[i]:.6g} m/s")
    arrival = target / sc.speed
    if any(not (sc.v_min <= v <= sc.v_max) for v in speeds):
        lens = np.array([p.length for p in paths])
        t_lo, t_hi = float((lens / sc.v_max).max()), float((lens / sc.v_min).min())
        if t_lo > t_hi:
            return "no common arrival time keeps every speed within [v_min, v_max]"
        arrival = min(max(arrival, t_lo), t_hi)
        speeds = list(lens / arrival)
    return paths, speeds, arrival
