"""The cells of a spatial path's speed profile: the planar cells
(:mod:`phfast.flight.cells`) with the spatial kernel.

A cell ``[t0, t1]`` of a segment with quadratic quaternion generator A
(Bernstein coefficients ``a`` ``(3, 4)``, rows ``(w, x, y, z)``) is the
spatial PH quintic with start point ``r(t0)`` (m) and generator
coefficients ``A(t0, t0)``, ``A(t0, t1)``, ``A(t1, t1)`` (the blossom of A)
times ``sqrt(t1 - t0)``: its hodograph ``(t1 - t0) A i A*`` is ``dr/du``
for ``t = t0 + (t1 - t0) u``. All cells of one refinement level go to ONE
core call, ``SpatialQuinticBatch._from_curves(...).max_curvature``, the
core's exact (root-based) max |kappa| (1/m) of each piece.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from .._core import SpatialPHQuintic, SpatialQuinticBatch
from .cells import IDX, Kernel

__all__ = ["sub_generators3", "bezier_points", "cell_max_curvature3", "spatial_kernel", "max_curvature_param3"]

F64 = npt.NDArray[np.float64]

#: Binomial coefficients of the quintic Bernstein basis.
_BINOM5 = np.array([1.0, 5.0, 10.0, 10.0, 5.0, 1.0])
#: Halvings of the parameter interval when locating a segment's max |kappa|
#: (to 2^-20: a piece's exact maximum is computed from its generator's
#: differences, so far smaller pieces would lose digits to cancellation).
LOCATE_HALVINGS = 20


def sub_generators3(a: F64, t0: F64, t1: F64) -> F64:
    """Generator coefficients ``(n, 3, 4)`` of the pieces ``[t0, t1]`` of
    the curves with generators ``a`` ``(n, 3, 4)``: the blossom of the
    quadratic A at (t0, t0), (t0, t1), (t1, t1), times sqrt(t1 - t0)."""
    h = np.sqrt(t1 - t0)[:, None]
    s0, s1 = (1 - t0)[:, None], (1 - t1)[:, None]
    u0, u1 = t0[:, None], t1[:, None]
    a0, a1, a2 = a[:, 0, :], a[:, 1, :], a[:, 2, :]
    first = a0 * s0 * s0 + 2 * a1 * u0 * s0 + a2 * u0 * u0
    mid = a0 * s0 * s1 + a1 * (s0 * u1 + u0 * s1) + a2 * u0 * u1
    last = a0 * s1 * s1 + 2 * a1 * u1 * s1 + a2 * u1 * u1
    return np.asarray(np.stack([first, mid, last], axis=1) * h[:, None, :], dtype=float)


def bezier_points(cp: F64, t: F64) -> F64:
    """Points ``(n, 3)`` (m) of quintics with control points ``cp``
    ``(n, 6, 3)`` at parameters ``t`` ``(n,)`` (Bernstein form)."""
    k = np.arange(6)
    b = _BINOM5 * t[:, None] ** k * (1 - t[:, None]) ** (5 - k)
    return np.asarray(np.einsum("nk,nkd->nd", b, cp), dtype=float)


def cell_max_curvature3(a: F64, cp: F64, t0: F64, t1: F64) -> F64:
    """Exact max |kappa| (1/m) of the pieces ``[t0, t1]`` of the spatial
    quintics with generators ``a`` ``(n, 3, 4)`` and control points ``cp``
    ``(n, 6, 3)``: one core batch call."""
    n = len(t0)
    if n == 0:
        return np.zeros(0)
    batch = SpatialQuinticBatch._from_curves(bezier_points(cp, t0), sub_generators3(a, t0, t1), np.zeros((n, 2)))
    return np.asarray(batch.max_curvature, dtype=float)


def _pointwise(segs: Sequence[SpatialPHQuintic], idx: IDX, t: F64) -> F64:
    out = np.empty(len(t))
    for j, q in enumerate(segs):  # per segment, vectorised inside
        m = idx == j
        if np.any(m):
            out[m] = np.abs(np.asarray(q.curvature(t[m]), dtype=float))
    return out


def spatial_kernel(segs: Sequence[SpatialPHQuintic]) -> Kernel:
    """The kernel (:data:`phfast.flight.cells.Kernel`) of spatial segments."""
    a = np.array([q.a for q in segs], dtype=float)
    cp = np.array([q.control_points for q in segs], dtype=float)
    return (lambda idx, t0, t1: cell_max_curvature3(a[idx], cp[idx], t0, t1),
            lambda idx, t: _pointwise(segs, idx, t))


def max_curvature_param3(q: SpatialPHQuintic) -> float:
    """A parameter in [0, 1] where ``q`` attains its max |kappa| (to about
    1e-8): the interval is halved :data:`LOCATE_HALVINGS` times, keeping the
    half whose exact piece maximum (one batch call of the two halves) is the
    larger, then the largest |kappa| of 257 points of the last interval."""
    a, cp = np.array([q.a, q.a]), np.array([q.control_points, q.control_points])
    lo, hi = 0.0, 1.0
    for _ in range(LOCATE_HALVINGS):
        mid = 0.5 * (lo + hi)
        k = cell_max_curvature3(a, cp, np.array([lo, mid]), np.array([mid, hi]))
        lo, hi = (lo, mid) if k[0] >= k[1] else (mid, hi)
    t = np.linspace(lo, hi, 257)
    return float(t[int(np.argmax(np.abs(np.asarray(q.curvature(t), dtype=float))))])
