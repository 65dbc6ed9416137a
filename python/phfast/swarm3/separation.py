"""The 3-D separation of two vehicles at constant speeds, certified by
dense sampling with a Lipschitz bound.

Vehicle ``i`` flies its path of length ``L_i`` (m) at the constant speed
``v_i = L_i / T`` (m/s) over ``[0, T]`` (s). Positions are ``p_i(t) =
r_i(v_i t)``, ``r_i`` the path by arc length (1-Lipschitz), so the distance
``d(t) = |p_i(t) - p_j(t)|`` is ``(v_i + v_j)``-Lipschitz in ``t``: on an
interval of width ``h`` with end values ``d_a``, ``d_b`` its minimum is at
least ``(d_a + d_b - (v_i + v_j) h) / 2``. :data:`SAMPLES` instants first;
intervals whose bound is below ``d_sep`` are split (16 ways,
:data:`MAX_ROUNDS` times); the result is a certified lower bound and a
sampled minimum (an actual distance, so an upper bound on the true one),
with the instant of that sample (the closest approach the repairs of
:mod:`phfast.swarm3.repair` work at).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import args as v

__all__ = ["SAMPLES", "MAX_ROUNDS", "Approach", "pair_separation3", "closest_approach"]

#: Samples per pair over ``[0, T]`` before refinement.
SAMPLES = 2001
#: Refinement rounds (each splits every undecided interval in 16).
MAX_ROUNDS = 6
#: Arc-length positions are within this relative error of the path (m per m).
_POSITION_RTOL = 1e-12


@dataclass(frozen=True)
class Approach:
    """The separation of one pair: ``sampled`` (m, the smallest sampled
    distance), ``bound`` (m, a certified lower bound on the true minimum),
    ``time`` (s, the instant of the sampled minimum) and the two vehicles'
    positions then, ``point_a``, ``point_b`` (m)."""

    sampled: float
    bound: float
    time: float
    point_a: tuple[float, float, float]
    point_b: tuple[float, float, float]


def _positions(path: Any, s: np.ndarray) -> np.ndarray:
    return np.asarray(path.point_at_length(np.clip(s, 0.0, path.length)), dtype=float)


def pair_separation3(path_a: Any, path_b: Any, speed_a: float, speed_b: float, arrival_time: float,
                     d_sep: float, samples: int = SAMPLES) -> tuple[float, float]:
    """``(sampled minimum, certified lower bound)`` (m) of the distance
    between two vehicles flying ``path_a``, ``path_b`` (``SpatialPHPath``)
    at constant ``speed_a``, ``speed_b`` (m/s) over ``[0, arrival_time]``
    (s), refined where the bound is below ``d_sep`` (m)."""
    for name, val in (("speed_a", speed_a), ("speed_b", speed_b), ("arrival_time", arrival_time)):
        v.check_positive(val, name)
    d_sep = v.distance(d_sep, "d_sep")
    v.check_count(samples, "samples", 2, maximum=10**6)
    a = closest_approach(path_a, path_b, speed_a, speed_b, arrival_time, d_sep, samples)
    return a.sampled, a.bound


def closest_approach(path_a: Any, path_b: Any, speed_a: float, speed_b: float, arrival_time: float,
                     d_sep: float, samples: int = SAMPLES) -> Approach:
    """:func:`pair_separation3` with the instant and positions of the
    sampled minimum, without the argument checks (the swarm's inner loop)."""
    lip = speed_a + speed_b
    scale = max(1.0, path_a.length, path_b.length, *(abs(c) for c in (*path_a.start.position, *path_b.start.position)))
    eps = 2 * _POSITION_RTOL * scale  # the two positions' own error

    def dist(t: np.ndarray) -> np.ndarray:
        return np.linalg.norm(_positions(path_a, speed_a * t) - _positions(path_b, speed_b * t), axis=1)

    t = np.linspace(0.0, arrival_time, samples)
    d = dist(t)
    k = int(np.argmin(d))
    sampled, t_min = float(d[k]), float(t[k])
    lo_t, hi_t, lo_d, hi_d = t[:-1], t[1:], d[:-1], d[1:]
    certified = math.inf  # the smallest bound over the intervals settled so far
    frac = np.linspace(0.0, 1.0, 17)
    for rnd in range(MAX_ROUNDS + 1):
        bound = (lo_d + hi_d - lip * (hi_t - lo_t)) / 2 - eps
        open_ = bound < d_sep
        if (~open_).any():
            certified = min(certified, float(bound[~open_].min()))
        if not open_.any():
            break
        if rnd == MAX_ROUNDS or sampled < d_sep:  # undecided after the rounds, or a sample is too close already
            certified = min(certified, float(bound[open_].min()))
            break
        grid = lo_t[open_, None] + (hi_t - lo_t)[open_, None] * frac[None, :]
        dg = dist(grid.ravel()).reshape(grid.shape)
        k = int(np.argmin(dg))
        if dg.flat[k] < sampled:
            sampled, t_min = float(dg.flat[k]), float(grid.flat[k])
        lo_t, hi_t = grid[:, :-1].ravel(), grid[:, 1:].ravel()
        lo_d, hi_d = dg[:, :-1].ravel(), dg[:, 1:].ravel()
    pa, pb = _positions(path_a, speed_a * np.array([t_min])), _positions(path_b, speed_b * np.array([t_min]))
    return Approach(sampled, min(certified, sampled), t_min, _point(pa[0]), _point(pb[0]))


def _point(p: np.ndarray) -> tuple[float, float, float]:
    return float(p[0]), float(p[1]), float(p[2])
