"""Exact max curvature and torsion of many default-rule spatial quintics are never below a sampled
maximum (an independent lower bound: the curve's own pointwise curvature and torsion, checked against
finite differences of the Bezier form in tests/test_spatial.py, at 2 001 parameters). A missed
critical point shows up as an exact maximum below the samples; the batch benchmark's data found two
such misses (a torsion peak next to an inflection, N changing sign twice inside one bracket)."""

from __future__ import annotations

import numpy as np

import phfast


def _rows(rng: np.random.Generator, n: int) -> np.ndarray:
    return np.column_stack([rng.uniform(-50, 50, (n, 3)), rng.uniform(0, 2 * np.pi, n), rng.uniform(-1.2, 1.2, n)])


def test_exact_maxima_are_never_below_the_samples() -> None:
    rng = np.random.default_rng(14)
    starts, goals = _rows(rng, 20_000), _rows(rng, 20_000)
    b = phfast.spatial_poses_batch(starts, goals)
    kmax, tmax = b.max_curvature, b.max_torsion
    t = np.linspace(0.0, 1.0, 2001)
    worst_k = worst_t = 0.0
    for i in range(len(b)):
        c = b[i]
        k, tau = float(np.max(c.curvature(t))), float(np.max(np.abs(c.torsion(t))))
        worst_k = max(worst_k, k / kmax[i] - 1.0)
        worst_t = max(worst_t, tau / tmax[i] - 1.0)
    assert worst_k <= 1e-9, f"a sampled curvature exceeds the exact maximum by {worst_k:.3g} (relative)"
    assert worst_t <= 1e-9, f"a sampled |torsion| exceeds the exact maximum by {worst_t:.3g} (relative)"
