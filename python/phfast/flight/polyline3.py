"""The spatial half of the certified polylines (:mod:`phfast.flight.polyline`):
sub-curves of a spatial PH quintic by de Casteljau's algorithm on its six
Bezier control points ``(6, 3)`` (m), and the breakpoints of one spatial
segment whose chords are within a tolerance (m).

The argument is the planar one in 3-D: a piece lies in the convex hull of
its control points and the distance to a segment is convex in space too,
so the largest distance (m) of a control point to the chord segment bounds
every curve point's distance to it; the piece's projection on the chord
line runs from one chord end to the other, so every chord point has a curve
point within the same distance. The split is numpy over the six control
points of one piece (a few pieces per segment: no per-element loop).
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np
import numpy.typing as npt

__all__ = ["split_bezier", "sub_control_points", "spatial_segment_params"]

F64 = npt.NDArray[np.float64]


def split_bezier(cp: F64, t: float) -> tuple[F64, F64]:
    """De Casteljau at ``t`` in [0, 1]: the control points ``(n, d)`` of the
    pieces ``[0, t]`` and ``[t, 1]`` of the Bezier curve ``cp`` ``(n, d)``."""
    p = np.asarray(cp, dtype=float)
    n = len(p)
    left, right = np.empty_like(p), np.empty_like(p)
    left[0], right[n - 1] = p[0], p[n - 1]
    for k in range(1, n):  # n - 1 levels of the triangle, each a row of vectors
        p = (1.0 - t) * p[:-1] + t * p[1:]
        left[k], right[n - 1 - k] = p[0], p[-1]
    return left, right


def sub_control_points(cp: F64, t0: float, t1: float) -> F64:
    """The control points ``(n, d)`` of the piece ``[t0, t1]`` (0 <= t0 <
    t1 <= 1) of the Bezier curve ``cp``: split at ``t1``, then the left part
    at ``t0 / t1``."""
    left = split_bezier(cp, t1)[0] if t1 < 1.0 else np.asarray(cp, dtype=float)
    if t0 <= 0.0:
        return left
    return split_bezier(left, t0 / t1)[1]


def spatial_segment_params(q: Any, tolerance: float, bound: Callable[[F64], float],
                           max_halvings: int) -> tuple[list[float], float]:
    """Breakpoints in [0, 1] of the spatial quintic ``q`` whose pieces'
    ``bound`` (m, of their control points) is within ``tolerance`` (m), in
    order, and the largest bound met; a piece is halved in its parameter at
    most ``max_halvings`` times."""
    cp = np.asarray(q.control_points, dtype=float)
    knots = [0.0]
    worst = 0.0
    stack = [(0.0, 1.0, 0)]  # depth-first from the start: knots come out in order
    while stack:
        t0, t1, depth = stack.pop()
        b = bound(sub_control_points(cp, t0, t1))
        if b <= tolerance or depth >= max_halvings:
            knots.append(t1)
            worst = max(worst, b)
            continue
        mid = 0.5 * (t0 + t1)
        stack.append((mid, t1, depth + 1))
        stack.append((t0, mid, depth + 1))
    return knots, worst
