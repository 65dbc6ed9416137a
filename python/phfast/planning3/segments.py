"""Batch evaluation of spatial PH quintic pieces between pose pairs, with
their tangent magnitudes tuned over a small grid.

Each pair ``(a, b)`` is normalised (translated to the origin, scaled by
its chord ``c``), so one ``spatial_poses_batch`` call per grid point
``(f0, f1)`` covers every pair at once with ``k0 = f0 c``, ``k1 = f1 c``
(m per unit t). Lengths scale by ``c``, curvature and torsion by ``1 / c``,
control points back by ``c`` and the translation; the climb angle is
scale-free. Every bound is checked by the rules of
:mod:`phfast.planning.verify` (its clearance rule decided on the scaled
control points by :func:`~phfast.obstacles3.clearance3_at_least`, which
answers as the certified clearance would; :func:`kappa_mask` for curvature
and torsion; :func:`climb_mask` on the exact max climb angle; clearance and
climb are taken per candidate in order of length, stopping at the first
piece that passes).
The chosen piece is rebuilt from its own poses (``from_poses`` with the
same ``k0``, ``k1`` and ``angles``): the planner re-verifies the path it
returns, so a rounding difference can never make it claim a bound.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal, Union

import numpy as np

from .._core import Pose3, SpatialPHQuintic, clearance3_at_least, spatial_poses_batch
from ..obstacles3 import Obstacle3, core_shapes
from ..planning.verify import CLEAR_RTOL, climb_mask, kappa_mask
from .result import Bounds3

__all__ = ["K_GRID", "Angles", "Piece", "best_pieces", "rebuild"]

#: A free-angle rule: "cubic", "equal", "energy" or a (phi0, phi2) pair (rad).
Angles = Union[Literal["cubic", "equal", "energy"], tuple[float, float]]

#: Tangent magnitude factors (of the chord) tried at each end of a piece.
K_GRID = (0.6, 0.85, 1.15, 1.6)


@dataclass(frozen=True)
class Piece:
    """The best feasible piece of a pair: its magnitudes ``k0``, ``k1``
    (m per unit t) and length (m)."""

    k0: float
    k1: float
    length: float


def _rows(pairs: Sequence[tuple[Pose3, Pose3]]) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    a = np.array([p.position for p, _ in pairs], dtype=float)
    b = np.array([q.position for _, q in pairs], dtype=float)
    chord = np.linalg.norm(b - a, axis=1)
    starts = np.zeros((len(pairs), 5))
    goals = np.zeros((len(pairs), 5))
    starts[:, 3] = [p.heading for p, _ in pairs]
    starts[:, 4] = [p.pitch for p, _ in pairs]
    goals[:, :3] = (b - a) / np.where(chord > 0, chord, 1.0)[:, None]  # zero chords are skipped below
    goals[:, 3] = [q.heading for _, q in pairs]
    goals[:, 4] = [q.pitch for _, q in pairs]
    return a, chord, starts, goals


def _clear_threshold(d_safe: float) -> float:
    """The clearance (m) a piece needs besides being ``> 0``: the rule of
    :func:`phfast.planning.verify.clear_mask` with scale 1 m (its strictest
    tolerance), ``d_safe - CLEAR_RTOL x 1 m``."""
    return d_safe - CLEAR_RTOL * 1.0


def best_pieces(
    pairs: Sequence[tuple[Pose3, Pose3]],
    obstacles: Sequence[Obstacle3],
    bounds: Bounds3,
    angles: Angles,
    grid: Sequence[float] = K_GRID,
) -> list[Piece | None]:
    """For each pose pair, the shortest piece over ``grid`` x ``grid`` that
    obeys every bound (None when none does). Pairs whose positions are
    closer than 1e-9 of the scene's scale get None (no zero-length pieces).

    The cheap bounds (exact length, max curvature and torsion) come first for
    every grid point in batch; then, in rounds, each open pair's next
    candidate in order of length is decided against the obstacles in one
    :func:`~phfast.obstacles3.clearance3_at_least` call and, when clear, its climb angle checked:
    the first that passes is the pair's piece (lengths are exact, so it is
    the shortest), and longer candidates are never measured."""
    n = len(pairs)
    if n == 0:
        return []
    a, chord, starts, goals = _rows(pairs)
    scale = max(float(np.abs(a).max()), float(chord.max()), 1e-300)
    ok_rows = chord > 1e-9 * scale
    out: list[Piece | None] = [None] * n
    if not ok_rows.any():
        return out
    idx = np.flatnonzero(ok_rows)
    a, chord, starts, goals = a[idx], chord[idx], starts[idx], goals[idx]
    combos = [(f0, f1) for f0 in grid for f1 in grid]
    lengths = np.empty((len(combos), len(idx)))
    cheap = np.empty((len(combos), len(idx)), bool)
    batches = []
    for j, (f0, f1) in enumerate(combos):
        batch = spatial_poses_batch(starts, goals, k0=f0, k1=f1, angles=angles)
        batches.append(batch)
        lengths[j] = batch.length * chord
        ok = kappa_mask(batch.max_curvature / chord, bounds.kappa_max)
        if bounds.tau_max is not None:
            ok &= kappa_mask(batch.max_torsion / chord, bounds.tau_max)
        cheap[j] = ok
    order = np.argsort(np.where(cheap, lengths, np.inf), axis=0, kind="stable")  # (combos, pairs)
    counts = cheap.sum(axis=0)  # the cheap-feasible candidates of each pair come first in its order
    cps = (np.stack([b.control_points for b in batches]) * chord[None, :, None, None] + a[None, :, None, :]
           if obstacles else None)
    shapes = core_shapes(obstacles)
    threshold = _clear_threshold(bounds.d_safe)
    open_cols = counts > 0
    for rank in range(len(combos)):
        cols = np.flatnonzero(open_cols & (counts > rank))
        if cols.size == 0:
            break
        rows = order[rank, cols]
        # The core checks the control points (finite, in range) itself.
        clear = (clearance3_at_least(cps[rows, cols], shapes, threshold) if cps is not None
                 else np.ones(cols.size, bool))
        for j, col in zip(rows[clear].tolist(), cols[clear].tolist()):
            if bounds.gamma_max is not None:
                climb = batches[j][col].max_climb_angle
                if not climb_mask(np.array([climb]), bounds.gamma_max)[0]:
                    continue
            f0, f1 = combos[j]
            out[int(idx[col])] = Piece(f0 * chord[col], f1 * chord[col], float(lengths[j, col]))
            open_cols[col] = False
    return out


def rebuild(a: Pose3, b: Pose3, piece: Piece, angles: Angles) -> SpatialPHQuintic:
    """The piece between the poses themselves (not normalised)."""
    return SpatialPHQuintic.from_poses(a, b, k0=piece.k0, k1=piece.k1, angles=angles)
