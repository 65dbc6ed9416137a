"""Simultaneous arrival: a common arrival time T for every vehicle, with
each vehicle's own constant speed within ``[v_min, v_max]``.

* ``"auto"`` (default): speed first. T is chosen inside every vehicle's
  interval ``[L_i / v_max, L_i / v_min]`` when they intersect (the
  intersection's point nearest to the cruise speed's arrival of the median
  path), so no path is lengthened. Otherwise T is the earliest time the
  longest paths allow, ``max L_i / v_max``, and only the vehicles too short
  for it (``L_i < v_min T``) are lengthened, to the least extra length
  ``v_min T``.
* ``"length"``: the paper's framework: equal lengths at one speed, the
  shorter paths lengthened to the longest (branches held); a path that
  cannot be lengthened keeps its length and gets a lower speed.
* ``"speed"``: speeds only; no common T inside the speed bounds is a reason.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .._core import PHPath
from ..geometry import Obstacle
from .reshape import LENGTH_TOL, lengthen_to
from .scenario import SWARM_CONTINUITY, SwarmScenario

__all__ = ["ARRIVALS", "assign_arrival"]

ARRIVALS = ("auto", "length", "speed")

Assigned = tuple[list[PHPath], list[float], float]


def assign_arrival(
    sc: SwarmScenario, paths: Sequence[PHPath], known: Sequence[Sequence[Obstacle]], repairs: list[str], mode: str
) -> Assigned | str:
    """Paths, speeds (m/s) and the common arrival time (s), or a reason."""
    if mode == "length":
        return _equal_lengths(sc, paths, known, repairs)
    lens = np.array([p.length for p in paths])
    t_lo, t_hi = float((lens / sc.v_max).max()), float((lens / sc.v_min).min())
    if t_lo <= t_hi:
        arrival = min(max(float(np.median(lens)) / sc.speed, t_lo), t_hi)
        return list(paths), [float(v) for v in lens / arrival], arrival
    if mode == "speed":
        return "no common arrival time keeps every speed within [v_min, v_max] (arrival='speed' lengthens nothing)"
    arrival = t_lo
    out = list(paths)
    for i, p in enumerate(paths):
        need = sc.v_min * arrival
        if p.length < need * (1 - LENGTH_TOL):
            q = lengthen_to(p, need, list(known[i]), sc.kappa_max, sc.d_safe, continuity=SWARM_CONTINUITY)
            if q is None:
                return (f"no common arrival time within [v_min, v_max]: vehicle {i}'s path ({p.length:.6g} m) "
                        f"is too short to arrive at {arrival:.6g} s at v_min and cannot be lengthened to {need:.6g} m")
            out[i] = q
            repairs.append(f"vehicle {i}: lengthened {p.length:.6g} m -> {need:.6g} m to arrive at v_min")
    lens = np.array([p.length for p in out])
    return out, [float(v) for v in np.clip(lens / arrival, sc.v_min, sc.v_max)], arrival


def _equal_lengths(sc: SwarmScenario, paths: Sequence[PHPath], known, repairs: list[str]) -> Assigned | str:
    paths = list(paths)
    target = max(p.length for p in paths)
    speeds = [sc.speed] * sc.n
    for i, p in enumerate(paths):
        if abs(p.length - target) <= LENGTH_TOL * target:
            continue
        q = lengthen_to(p, target, list(known[i]), sc.kappa_max, sc.d_safe, continuity=SWARM_CONTINUITY)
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
