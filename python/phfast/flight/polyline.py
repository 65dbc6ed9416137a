"""Certified polylines: a path as waypoints joined by straight legs, never
farther than a stated tolerance (m) from the exact curve; planar paths
(``PHPath``, ``PHQuintic``: waypoints ``(N, 2)``) and spatial ones
(``SpatialPHPath``, ``SpatialPHQuintic``: ``(N, 3)``, the pieces split by
de Casteljau in :mod:`phfast.flight.polyline3`).

Each leg is the chord of a piece of one PH quintic. The piece lies in the
convex hull of its Bezier control points (those of ``sub_curve``), and the
distance to the chord segment is a convex function, so the largest distance
of a control point to the chord bounds the distance of every curve point of
the piece. The bound holds both ways (a symmetric Hausdorff bound): the
piece runs from one chord end to the other, so its projection on the chord
covers it, and every chord point has a curve point within the same
distance. Pieces are halved in the parameter until the bound is within the
tolerance. Used by the GIS and autopilot exports and by ``to_shapely``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from .._core import PHPath, PHQuintic, SpatialPHPath, SpatialPHQuintic
from ..planning.verify import CLEAR_RTOL
from .polyline3 import spatial_segment_params

__all__ = ["Polyline", "polyline", "chord_deviation_bound", "MAX_HALVINGS"]

#: Halvings of one segment's parameter interval at most (2^30 pieces is far
#: beyond any tolerance the rule below admits).
MAX_HALVINGS = 30


class Polyline(NamedTuple):
    """Waypoints ``points`` ``(N, 2)``, or ``(N, 3)`` for a spatial path (m), of a path, their arc lengths ``s``
    ``(N,)`` (m) along it, and the certified bound ``deviation`` (m) on the
    distance between the polyline and the curve (<= the tolerance asked)."""

    points: np.ndarray
    s: np.ndarray
    deviation: float


def chord_deviation_bound(control_points: np.ndarray) -> float:
    """Upper bound (m) on the distance between a Bezier piece with these
    ``(6, 2)`` or ``(6, 3)`` control points and its chord segment (first to
    last point): the largest distance of a control point to the segment."""
    cp = np.asarray(control_points, dtype=float)
    a, b = cp[0], cp[-1]
    e = b - a
    ee = float(e @ e)
    d = cp - a
    if ee == 0.0:
        return float(np.sqrt(np.max(np.einsum("ij,ij->i", d, d))))
    u = np.clip((d @ e) / ee, 0.0, 1.0)
    r = d - u[:, None] * e
    return float(np.sqrt(np.max(np.einsum("ij,ij->i", r, r))))


def _segment_params(q: PHQuintic, tolerance: float) -> tuple[list[float], float]:
    """Breakpoints in [0, 1] of one quintic whose chords are within
    ``tolerance``, and the largest bound met."""
    knots = [0.0]
    worst = 0.0
    stack = [(0.0, 1.0, 0)]  # depth-first from the start: knots come out in order
    while stack:
        t0, t1, depth = stack.pop()
        bound = chord_deviation_bound(q.sub_curve(t0, t1).control_points)
        if bound <= tolerance or depth >= MAX_HALVINGS:
            knots.append(t1)
            worst = max(worst, bound)
            continue
        mid = 0.5 * (t0 + t1)
        stack.append((mid, t1, depth + 1))
        stack.append((t0, mid, depth + 1))
    return knots, worst


def polyline(path: PHPath | PHQuintic | SpatialPHPath | SpatialPHQuintic, tolerance: float) -> Polyline:
    """The path's certified polyline: waypoints at the ends of every
    segment and wherever needed so that no point of the curve is farther
    than ``tolerance`` (m) from the polyline, and no polyline point farther
    than ``tolerance`` from the curve.

    ``tolerance`` must be finite, positive and at least ``CLEAR_RTOL`` x
    max(1 m, the path length): below that the rounding of the pieces'
    control points is not negligible against it. A spatial path gives
    ``(N, 3)`` waypoints, certified the same way in 3-D.
    """
    segments: Sequence[PHQuintic | SpatialPHQuintic]
    if isinstance(path, (PHQuintic, SpatialPHQuintic)):
        segments = [path]
    elif isinstance(path, (PHPath, SpatialPHPath)):
        segments = path.segments
    else:
        raise TypeError(f"path must be a PHPath, a PHQuintic, a SpatialPHPath or a SpatialPHQuintic, "
                        f"got {type(path).__name__}")
    if isinstance(tolerance, bool) or not isinstance(tolerance, (int, float, np.floating, np.integer)):
        raise TypeError(f"tolerance must be a real number (m), got {type(tolerance).__name__}")
    tol = float(tolerance)
    floor = CLEAR_RTOL * max(1.0, sum(q.length for q in segments))
    if not (np.isfinite(tol) and tol >= floor):
        raise ValueError(f"tolerance must be finite and >= {floor:.3g} m (1e-9 of the path's scale), got {tolerance}")
    points, lengths, worst, offset = [], [], 0.0, 0.0
    for k, q in enumerate(segments):
        if isinstance(q, SpatialPHQuintic):
            knots, bound = spatial_segment_params(q, tol, chord_deviation_bound, MAX_HALVINGS)
        else:
            knots, bound = _segment_params(q, tol)
        worst = max(worst, bound)
        ts = np.asarray(knots if k == 0 else knots[1:])  # a segment's start is the previous end
        points.append(q.point(ts))
        lengths.append(offset + q.arc_length(ts))
        offset += q.length
    return Polyline(np.concatenate(points), np.concatenate(lengths), worst)
