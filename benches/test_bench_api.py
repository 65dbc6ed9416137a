"""pytest-benchmark benchmarks of the phfast Python API.

Collected only when run explicitly (``testpaths = ["tests"]`` in pyproject), e.g.

    python -m pytest benches/ --benchmark-enable

(pyproject's ``addopts`` has ``--benchmark-disable``: without ``--benchmark-enable``
each benchmark body runs once, as a smoke test.) Each benchmark is kept short.

Metrics are cached per ``PHQuintic`` / ``QuinticBatch`` object, so every timed
call builds a fresh object: what is measured is construction plus first access.
"""

from __future__ import annotations

import numpy as np
import pytest

import phfast

FAST = pytest.mark.benchmark(max_time=0.5, min_rounds=5, warmup=True)


def _pairs(n: int, seed: int = 7):
    rng = np.random.default_rng(seed)

    def poses():
        return np.column_stack([rng.uniform(-100, 100, n), rng.uniform(-100, 100, n), rng.uniform(0, 2 * np.pi, n)])

    return poses(), poses()


@pytest.fixture(scope="module")
def pairs_10k():
    return _pairs(10_000)


@FAST
def test_single_from_poses_length_max_curvature(benchmark):
    start = phfast.Pose.from_degrees(14, 6, 60)
    goal = phfast.Pose.from_degrees(17, 40, 60)

    def run():
        c = phfast.PHQuintic.from_poses(start, goal)
        return c.length, c.max_curvature

    length, kmax = benchmark(run)
    assert length >= 34.0  # at least the chord (sqrt(9 + 34^2) ~ 34.13)
    assert np.isfinite(kmax) and kmax > 0


@FAST
def test_poses_batch_10k_length_max_curvature(benchmark, pairs_10k):
    starts, goals = pairs_10k

    def run():
        b = phfast.poses_batch(starts, goals)
        return b.length, b.max_curvature

    lengths, kmax = benchmark(run)
    chord = np.hypot(goals[:, 0] - starts[:, 0], goals[:, 1] - starts[:, 1])
    assert lengths.shape == (10_000,) and np.all(lengths >= chord * (1 - 1e-12))
    assert np.all(kmax >= 0)


@FAST
def test_batch_point_sampling_1k_curves_x_200(benchmark, pairs_10k):
    starts, goals = pairs_10k
    batch = phfast.poses_batch(starts[:1000], goals[:1000])
    ts = np.linspace(0.0, 1.0, 200)
    pts = benchmark(batch.point, ts)
    assert pts.shape == (1000, 200, 2)
    np.testing.assert_allclose(pts[:, 0, :], starts[:1000, :2], atol=1e-9)
    np.testing.assert_allclose(pts[:, -1, :], goals[:1000, :2], atol=1e-9)


@FAST
def test_single_bending_energy(benchmark):
    start = phfast.Pose.from_degrees(14, 6, 60)
    goal = phfast.Pose.from_degrees(17, 40, 60)
    energy = benchmark(lambda: phfast.PHQuintic.from_poses(start, goal).bending_energy)
    assert np.isfinite(energy) and energy > 0


@FAST
def test_batch_bending_energy_1k(benchmark, pairs_10k):
    starts, goals = pairs_10k
    s, g = starts[:1000], goals[:1000]
    energies = benchmark(lambda: phfast.poses_batch(s, g).bending_energy)
    assert energies.shape == (1000,) and np.all(energies >= 0)


@FAST
def test_hermite_batch_10k_length(benchmark, pairs_10k):
    starts, goals = pairs_10k
    p0, p5 = starts[:, :2].copy(), goals[:, :2].copy()
    chord = np.hypot(*(p5 - p0).T)[:, None]
    d0 = chord * np.column_stack([np.cos(starts[:, 2]), np.sin(starts[:, 2])])
    d1 = chord * np.column_stack([np.cos(goals[:, 2]), np.sin(goals[:, 2])])

    def run():
        return phfast.hermite_batch(p0, p5, d0, d1).length

    lengths = benchmark(run)
    # same data as poses_batch with chord-length tangents: same curves
    np.testing.assert_allclose(lengths, phfast.poses_batch(starts, goals).length, rtol=1e-12)
