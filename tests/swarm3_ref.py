"""Independent checks of a swarm plan with altitude (``phfast.swarm3``):
positions from the control points by Bernstein evaluation, arc length by
cumulative trapezoids on a fine grid (inverted by interpolation) and, for
the total length, Gauss-Legendre quadrature (exact: a PH quintic's speed is
a quartic polynomial); the pairwise distance densely re-sampled at the
common time base and refined around its local minima; every vehicle's
bounds by dense sampling (the reference derivatives of ``plan3_ref`` and
the path's own ``curvature`` / ``torsion`` / ``climb_angle`` methods).
Nothing here calls ``pair_separation3`` or phfast's arc-length queries."""

from __future__ import annotations

import math

import numpy as np

from plan3_ref import bernstein, derivative_cps, path_check

_GL_T, _GL_W = np.polynomial.legendre.leggauss(8)


def segment_length(cp: np.ndarray) -> float:
    """Arc length (m) of one PH quintic, exact to rounding (8-point Gauss)."""
    t = (_GL_T + 1) / 2
    return float(np.linalg.norm(bernstein(derivative_cps(cp), t), axis=1) @ _GL_W / 2)


def path_length(path) -> float:
    """Arc length (m) of a ``SpatialPHPath`` from its control points."""
    return math.fsum(segment_length(s.control_points) for s in path.segments)


def positions_at(path, s: np.ndarray) -> np.ndarray:
    """Points (m) at arc lengths ``s`` (m), independently of phfast."""
    out = np.full((len(s), 3), np.nan)
    base = 0.0
    segs = path.segments
    for k, seg in enumerate(segs):
        cp = seg.control_points
        t = np.linspace(0, 1, 20001)
        speed = np.linalg.norm(bernstein(derivative_cps(cp), t), axis=1)
        cum = np.concatenate([[0.0], np.cumsum((speed[1:] + speed[:-1]) / 2 * np.diff(t))])
        sel = (s >= base) & ((s < base + cum[-1]) | (k == len(segs) - 1))  # the last takes the rest
        out[sel] = bernstein(cp, np.interp(s[sel] - base, cum, t))
        base += cum[-1]
    assert not np.isnan(out).any()
    return out


def _track(sp, i: int, t: np.ndarray) -> np.ndarray:
    path = sp.results[i].path
    return positions_at(path, np.minimum(sp.speeds[i] * t, path_length(path)))


def dense_min(sp, i: int, j: int, n: int = 200001, refine: int = 40) -> float:
    """The smallest distance (m) between vehicles ``i`` and ``j`` over
    ``[0, T]``: ``n`` instants, then 2001 more around each of the ``refine``
    smallest local minima of the samples."""
    t = np.linspace(0, sp.arrival_time, n)
    d = np.linalg.norm(_track(sp, i, t) - _track(sp, j, t), axis=1)
    inner = np.flatnonzero((d[1:-1] <= d[:-2]) & (d[1:-1] <= d[2:])) + 1
    cands = np.concatenate([[0, n - 1], inner[np.argsort(d[inner])[:refine]]])
    best = float(d.min())
    for k in cands:
        lo, hi = t[max(k - 1, 0)], t[min(k + 1, n - 1)]
        tt = np.linspace(lo, hi, 2001)
        best = min(best, float(np.linalg.norm(_track(sp, i, tt) - _track(sp, j, tt), axis=1).min()))
    return best


def all_pairs_min(sp) -> tuple[float, tuple[int, int]]:
    """The smallest :func:`dense_min` over every pair, and the pair."""
    n = len(sp.results)
    vals = {(i, j): dense_min(sp, i, j) for i in range(n) for j in range(i + 1, n)}
    pair = min(vals, key=vals.get)
    return vals[pair], pair


def check_arrival(sp, speed: float) -> None:
    """Every vehicle covers its own path (independent length) in exactly the
    arrival time (1e-9 relative), and the longest one flies at ``speed``."""
    lengths = [path_length(r.path) for r in sp.results]
    for i, length in enumerate(lengths):
        assert abs(length / sp.speeds[i] - sp.arrival_time) <= 1e-9 * sp.arrival_time, (i, length, sp.speeds[i])
    assert abs(max(lengths) / sp.arrival_time - speed) <= 1e-9 * speed


def check_vehicle(result, start, goal, obstacles, kappa_max, d_safe, tau_max=None, gamma_max=None) -> None:
    """The path joins ``start`` to ``goal`` with their directions, and obeys
    every bound by dense sampling (reference derivatives and the path's own
    methods), its obstacle clearance by dense sampling with refinement."""
    path = result.path
    cps = [s.control_points for s in path.segments]
    scale = max(1.0, path_length(path))
    for pose, point, tangent in ((start, cps[0][0], cps[0][1] - cps[0][0]), (goal, cps[-1][-1], cps[-1][-1] - cps[-1][-2])):
        assert np.allclose(point, pose.position, rtol=0, atol=1e-9 * scale)
        assert np.allclose(tangent / np.linalg.norm(tangent), pose.direction, atol=1e-9)
    ref = path_check(result, list(obstacles), kappa_max, d_safe, tau_max, gamma_max)  # also the joins: G1
    t = np.linspace(0, 1, 4001)
    own_kappa = max(float(np.max(s.curvature(t))) for s in path.segments)
    own_climb = max(float(np.max(np.abs(s.climb_angle(t)))) for s in path.segments)
    for kappa in (ref["kappa"], own_kappa):
        assert kappa_max is None or kappa <= kappa_max * (1 + 1e-9), (kappa, kappa_max)
    for climb in (ref["climb"], own_climb):
        assert gamma_max is None or climb <= gamma_max * (1 + 1e-9), (math.degrees(climb), math.degrees(gamma_max))
    if tau_max is not None:
        own_tau = max(float(np.max(np.abs(s.torsion(t)))) for s in path.segments)
        assert max(ref["tau"], own_tau) <= tau_max * (1 + 1e-9)
    assert ref["clearance"] > 0 and ref["clearance"] >= d_safe - 1e-9 * scale, ref["clearance"]
