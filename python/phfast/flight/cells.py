"""The cells of a speed profile: pieces of the path's segments with their
exact max |kappa| (1/m).

Cells: every segment's breakpoints; each segment cut into
``max(1, ceil(BASE_CELLS * L_seg / L))`` cells of equal arc length; then,
where the lateral limit binds, a cell is halved in its parameter until its
cap ``min(v_max, sqrt(a_lat / max|kappa|))`` is within ``REFINE_RTOL`` of the
larger pointwise cap at its two ends (or after ``MAX_DEPTH`` halvings).

A cell's max |kappa| is exact: its curve piece's generators (the blossom of
the segment's quadratic generator w, times sqrt(t1 - t0); the same curve as
``sub_curve(t0, t1)``) go to the core's root-based maximum, all cells of one
refinement level in one batch call. The spatial cells
(:mod:`phfast.flight.cells3`) are the same cells with the spatial kernel.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from .. import args
from .._core import PHQuintic, QuinticBatch

__all__ = ["BASE_CELLS", "REFINE_RTOL", "MAX_DEPTH", "MAX_CELLS", "Kernel", "cell_max_curvature", "planar_kernel",
           "profile_cells"]

F64 = npt.NDArray[np.float64]
IDX = npt.NDArray[np.intp]
#: ``(kmax, kappa)``: ``kmax(idx, t0, t1)`` the exact max |kappa| (1/m) of
#: the pieces ``[t0, t1]`` of segments ``idx`` (one core batch call);
#: ``kappa(idx, t)`` |kappa| (1/m) at parameters ``t`` (the refinement rule).
Kernel = tuple[Callable[[IDX, F64, F64], F64], Callable[[IDX, F64], F64]]

#: Cells of the base grid over the whole path (more at segment breakpoints).
BASE_CELLS = 64
#: A binding cell is refined until its cap is within this (relative) of the
#: pointwise cap at its ends.
REFINE_RTOL = 1e-3
#: Halvings of one base cell at most.
MAX_DEPTH = 24
#: The most cells of one profile (refused beyond, before the passes).
MAX_CELLS = 5_000_000


def _bern(w: npt.NDArray[np.complex128], t: F64) -> npt.NDArray[np.complex128]:
    return w[:, 0] * (1 - t) ** 2 + 2 * w[:, 1] * t * (1 - t) + w[:, 2] * t * t


def cell_max_curvature(w: npt.NDArray[np.complex128], t0: F64, t1: F64) -> F64:
    """Exact max |kappa| (1/m) of the pieces ``[t0, t1]`` of the quintics
    with generator rows ``w`` ``(n, 3)``: the pieces' generators (the
    blossom of the quadratic w, times sqrt(t1 - t0)) in one core batch."""
    n = len(t0)
    if n == 0:
        return np.zeros(0)
    h = np.sqrt(t1 - t0)
    a, c = _bern(w, t0) * h, _bern(w, t1) * h
    b = (w[:, 0] * (1 - t0) * (1 - t1) + w[:, 1] * ((1 - t0) * t1 + t0 * (1 - t1)) + w[:, 2] * t0 * t1) * h
    g = np.zeros((n, 8))
    for j, z in enumerate((a, b, c)):  # three generator columns, not elements
        g[:, 2 + 2 * j], g[:, 3 + 2 * j] = z.real, z.imag
    return np.asarray(QuinticBatch._from_generators(g).max_curvature, dtype=float)


def _abs_curvature(w: npt.NDArray[np.complex128], t: F64) -> F64:
    """|kappa| = 2 |Im(conj(w) w')| / |w|^4 (1/m), for the refinement rule only."""
    z = _bern(w, t)
    dz = 2 * ((w[:, 1] - w[:, 0]) * (1 - t) + (w[:, 2] - w[:, 1]) * t)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.asarray(2 * np.abs((np.conj(z) * dz).imag) / np.abs(z) ** 4, dtype=float)


def planar_kernel(segs: Sequence[PHQuintic]) -> Kernel:
    """The kernel of planar segments (their generators w)."""
    wseg = np.array([q.w for q in segs], dtype=complex)
    return (lambda idx, t0, t1: cell_max_curvature(wseg[idx], t0, t1),
            lambda idx, t: _abs_curvature(wseg[idx], t))


def _base_cells(segs: Sequence[Any]) -> tuple[npt.NDArray[np.intp], F64, F64]:
    total = sum(q.length for q in segs)
    idx, t0, t1 = [], [], []
    for j, q in enumerate(segs):  # per segment, vectorised inside
        m = max(1, math.ceil(BASE_CELLS * q.length / total))
        ts = np.asarray(q.param_at_length(np.linspace(0.0, q.length, m + 1)), dtype=float)
        ts[0], ts[-1] = 0.0, 1.0
        ts = np.maximum.accumulate(ts)
        keep = np.concatenate([[True], np.diff(ts) > 0])
        ts = ts[keep]
        idx.append(np.full(len(ts) - 1, j))
        t0.append(ts[:-1])
        t1.append(ts[1:])
    return np.concatenate(idx), np.concatenate(t0), np.concatenate(t1)


def profile_cells(segs: Sequence[Any], offsets: F64, lat: float | None, v_max: float,
                  kernel: Kernel | None = None) -> tuple[F64, F64]:
    """Cell knots ``s`` (m) and the cells' exact max |kappa| (1/m), in order;
    ``offsets`` (m) are the path's breakpoints (segment start arc lengths and
    the length), which the knots include exactly. ``segs`` have ``length``,
    ``param_at_length`` and ``arc_length``; ``kernel`` gives their
    curvatures (default: :func:`planar_kernel`)."""
    kmax_of, kappa_of = planar_kernel(segs) if kernel is None else kernel
    idx, t0, t1 = _base_cells(segs)
    done: list[tuple[npt.NDArray[np.intp], F64, F64, F64]] = []
    for depth in range(MAX_DEPTH + 1):
        kmax = kmax_of(idx, t0, t1)
        if lat is None or depth == MAX_DEPTH:
            done.append((idx, t0, t1, kmax))
            break
        with np.errstate(divide="ignore"):
            cap = np.minimum(v_max, np.sqrt(lat / kmax))
            p0 = np.minimum(v_max, np.sqrt(lat / kappa_of(idx, t0)))
            p1 = np.minimum(v_max, np.sqrt(lat / kappa_of(idx, t1)))
        split = cap < (1 - REFINE_RTOL) * np.maximum(p0, p1)
        keep = ~split
        done.append((idx[keep], t0[keep], t1[keep], kmax[keep]))
        if not np.any(split):
            break
        mid = 0.5 * (t0[split] + t1[split])
        idx = np.concatenate([idx[split], idx[split]])
        t0, t1 = np.concatenate([t0[split], mid]), np.concatenate([mid, t1[split]])
        args.check_size(sum(len(d[0]) for d in done) + len(idx), "path", MAX_CELLS, "profile cells")
    ci = np.concatenate([d[0] for d in done])
    c0 = np.concatenate([d[1] for d in done])
    c1 = np.concatenate([d[2] for d in done])
    ck = np.concatenate([d[3] for d in done])
    order = np.lexsort((c0, ci))
    ci, c0, c1, ck = ci[order], c0[order], c1[order], ck[order]
    ends = np.empty(len(ci))
    for j, q in enumerate(segs):  # arc lengths of the cell ends, per segment
        m = ci == j
        ends[m] = offsets[j] + np.asarray(q.arc_length(c1[m]), dtype=float)
        last = np.flatnonzero(m)[-1]
        ends[last] = offsets[j + 1]
    s = np.concatenate([[0.0], ends])
    return s, ck
