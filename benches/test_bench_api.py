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


# ----------------------------------------------------------------------------- clearance
# Scene of ``benches/clearance.rs`` / ``compare_shapely.py``: "local planner" curves
# (chord 5-30 m) among circles and regular 8-gons (radius 2-6 m) on a jittered grid.


def _local_pairs(n: int, extent: float, seed: int = 11):
    rng = np.random.default_rng(seed)
    x, y, h = rng.uniform(0, extent, n), rng.uniform(0, extent, n), rng.uniform(-np.pi, np.pi, n)
    chord, dirn, dh = rng.uniform(5, 30, n), h + rng.uniform(-1, 1, n), rng.uniform(-1.5, 1.5, n)
    return (np.column_stack([x, y, h]),
            np.column_stack([x + chord * np.cos(dirn), y + chord * np.sin(dirn), h + dh]))


def _octagon(center, r: float, phase: float = 0.3) -> np.ndarray:
    a = phase + np.arange(8) * np.pi / 4
    return np.column_stack([center[0] + r * np.cos(a), center[1] + r * np.sin(a)])


def _obstacles(k: int, extent: float, seed: int = 13):
    rng = np.random.default_rng(seed)
    side = int(np.ceil(np.sqrt(k)))
    cell = extent / side
    out = []
    for i in range(k):
        c = ((i % side + rng.uniform(0.25, 0.75)) * cell, (i // side + rng.uniform(0.25, 0.75)) * cell)
        r = rng.uniform(2, 6)
        out.append(phfast.Circle(c, r) if i % 2 == 0 else phfast.Polygon(_octagon(c, r, rng.uniform(0, 2 * np.pi))))
    return out


def _dense_distance(curve, obstacle, n: int = 20_001) -> float:
    """Distance of dense parameter samples (an upper bound on the clearance)."""
    return min(obstacle.distance_to(p) for p in curve.point(np.linspace(0, 1, n)))


@pytest.fixture(scope="module")
def scene_10k():
    starts, goals = _local_pairs(10_000, 100.0)
    return phfast.poses_batch(starts, goals), _obstacles(10, 100.0)


SINGLE_CURVE = phfast.PHQuintic.from_poses((0.0, 0.0, 0.3), (10.0, 4.0, -0.8))


@FAST
@pytest.mark.parametrize("kind", ["circle", "octagon"])
@pytest.mark.parametrize("where", ["far", "crossing"])
def test_single_clearance(benchmark, kind, where):
    mid, nrm = SINGLE_CURVE.point(0.5), SINGLE_CURVE.normal(0.5)
    centre = (5.0, 25.0) if where == "far" else tuple(mid + 0.4 * nrm)
    obstacle = phfast.Circle(centre, 1.5) if kind == "circle" else phfast.Polygon(_octagon(centre, 1.5))
    c = benchmark(SINGLE_CURVE.clearance, obstacle)
    if where == "crossing":
        assert c.intersects and c.distance == 0.0
    else:
        dense = _dense_distance(SINGLE_CURVE, obstacle, 2001)
        assert not c.intersects and c.distance <= dense + 1e-9 and c.distance >= dense - 1e-3


@FAST
def test_clearance_matrix_10k_x_10(benchmark, scene_10k):
    batch, obstacles = scene_10k
    d = benchmark(phfast.clearance_matrix, batch, obstacles)
    assert d.shape == (10_000, 10) and np.all(d >= 0) and np.all(np.isfinite(d))
    for i in range(0, 10_000, 2_500):
        for j in (0, 1):
            assert d[i, j] == batch[i].clearance(obstacles[j]).distance


@FAST
def test_min_clearance_2k_x_1000(benchmark):
    starts, goals = _local_pairs(2_000, 1000.0, seed=17)
    batch = phfast.poses_batch(starts, goals)
    obstacles = _obstacles(1_000, 1000.0, seed=19)
    d, idx = benchmark(phfast.min_clearance, batch, obstacles)
    assert d.shape == idx.shape == (2_000,) and np.all((idx >= 0) & (idx < 1_000))
    full = phfast.clearance_matrix([batch[i] for i in range(0, 2_000, 200)], obstacles)
    np.testing.assert_array_equal(d[::200], full.min(axis=1))


@FAST
def test_shapely_polyline_route_1k_x_10(benchmark, scene_10k):
    """Reference: 1 000-point polylines + shapely.distance (not certified)."""
    shapely = pytest.importorskip("shapely")
    batch, obstacles = scene_10k
    sub = phfast.poses_batch(*_local_pairs(1_000, 100.0))
    # circles: distance to the centre minus the radius (exact for the polyline;
    # a Point.buffer polygon with many vertices makes GEOS's distance far slower)
    is_circle = np.array([isinstance(o, phfast.Circle) for o in obstacles])
    geoms = np.array([shapely.Point(o.center) if isinstance(o, phfast.Circle) else shapely.Polygon(o.vertices)
                      for o in obstacles], dtype=object)
    radii = np.array([o.radius if isinstance(o, phfast.Circle) else 0.0 for o in obstacles])
    ts = np.linspace(0, 1, 1000)

    def run():
        d = shapely.distance(shapely.linestrings(sub.point(ts))[:, None], geoms[None, :]) - radii[None, :]
        return np.where(is_circle[None, :], np.maximum(d, 0.0), d)

    d = benchmark(run)
    exact = phfast.clearance_matrix(sub, obstacles)
    # polyline vs curve: within the sampling error (well under 1e-2 m here)
    assert np.max(np.abs(d - exact)) < 1e-2
