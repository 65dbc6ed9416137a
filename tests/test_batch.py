"""QuinticBatch, hermite_batch and poses_batch: batch results equal single
results exactly (also above the parallel threshold), shapes, indexing,
empty batches."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import phfast
from conftest import REF_D0, REF_D1, REF_P0, REF_P5, hermite_data, pose_problems

P = phfast.PHQuintic
METRICS = ["length", "bending_energy", "max_curvature", "max_curvature_param", "rotation_index"]
SELECTS = [None, "rotation", "energy"]


def _random_hermite(n, seed=0, mag=(0.1, 3.0)):
    rng = np.random.default_rng(seed)
    p0 = rng.uniform(-50, 50, (n, 2))
    ang = rng.uniform(-math.pi, math.pi, n)
    chord = rng.uniform(0.5, 60, n)
    p5 = p0 + np.stack([chord * np.cos(ang), chord * np.sin(ang)], 1)

    def vec():
        a = rng.uniform(-math.pi, math.pi, n)
        m = chord * rng.uniform(*mag, n)
        return np.stack([m * np.cos(a), m * np.sin(a)], 1)

    return p0, p5, vec(), vec()


def _random_poses(n, seed=0):
    rng = np.random.default_rng(seed)
    s = np.column_stack([rng.uniform(-50, 50, (n, 2)), rng.uniform(-7, 7, n)])
    ang = rng.uniform(-math.pi, math.pi, n)
    chord = rng.uniform(0.5, 60, n)
    g = np.column_stack([s[:, 0] + chord * np.cos(ang), s[:, 1] + chord * np.sin(ang), rng.uniform(-7, 7, n)])
    return s, g


def _assert_batch_equals_singles(b, singles):
    assert len(b) == len(singles)
    for m in METRICS:
        arr = getattr(b, m)
        assert arr.dtype == np.float64 and arr.shape == (len(singles),)
        # Exactly equal: the same core code per element.
        np.testing.assert_array_equal(arr, np.array([getattr(c, m) for c in singles]), err_msg=m)
    np.testing.assert_array_equal(b.control_points, np.array([c.control_points for c in singles]).reshape(-1, 6, 2))
    np.testing.assert_array_equal(b.w, np.array([c.w for c in singles]).reshape(-1, 3))
    assert all(b[i] == singles[i] for i in range(len(singles)))
    assert b.to_list() == singles


# ---------------------------------------------------------------------------
# batch == single
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("select", SELECTS)
def test_hermite_batch_equals_single(select):
    p0, p5, d0, d1 = _random_hermite(300, seed=1)
    kw = {} if select is None else {"select": select}
    b = phfast.hermite_batch(p0, p5, d0, d1, **kw)
    singles = [P.hermite(p0[i], p5[i], d0[i], d1[i], **kw) for i in range(len(p0))]
    _assert_batch_equals_singles(b, singles)


@pytest.mark.parametrize("select", SELECTS)
def test_poses_batch_equals_single(select):
    s, g = _random_poses(300, seed=2)
    kw = {} if select is None else {"select": select}
    b = phfast.poses_batch(s, g, **kw)
    singles = [P.from_poses(s[i], g[i], **kw) for i in range(len(s))]
    _assert_batch_equals_singles(b, singles)


def test_poses_batch_with_magnitudes_equals_single():
    s, g = _random_poses(200, seed=3)
    rng = np.random.default_rng(4)
    k0 = rng.uniform(0.5, 80, len(s))
    k1 = rng.uniform(0.5, 80, len(s))
    b = phfast.poses_batch(s, g, k0=k0, k1=k1, select="energy")
    _assert_batch_equals_singles(b, [P.from_poses(s[i], g[i], k0=k0[i], k1=k1[i], select="energy") for i in range(len(s))])
    # a scalar magnitude for all rows; None = chord length
    b = phfast.poses_batch(s, g, k0=7.5, k1=None)
    _assert_batch_equals_singles(b, [P.from_poses(s[i], g[i], k0=7.5) for i in range(len(s))])
    b2 = phfast.poses_batch(s, g, k0=np.float64(7.5), k1=np.array(7.5))
    _assert_batch_equals_singles(b2, [P.from_poses(s[i], g[i], k0=7.5, k1=7.5) for i in range(len(s))])
    b3 = phfast.poses_batch(s, g, k0=[3.0] * len(s))
    _assert_batch_equals_singles(b3, [P.from_poses(s[i], g[i], k0=3.0) for i in range(len(s))])


@settings(max_examples=20)
@given(st.lists(hermite_data(), min_size=1, max_size=12), st.sampled_from(["rotation", "energy"]))
def test_hermite_batch_equals_single_property(rows, select):
    p0, p5, d0, d1 = (np.array([r[k] for r in rows], dtype=float) for k in range(4))
    b = phfast.hermite_batch(p0, p5, d0, d1, select=select)
    _assert_batch_equals_singles(b, [P.hermite(*r, select=select) for r in rows])


@settings(max_examples=20)
@given(st.lists(pose_problems(), min_size=1, max_size=12), st.sampled_from(["rotation", "energy"]))
def test_poses_batch_equals_single_property(rows, select):
    s = np.array([r[0] for r in rows], dtype=float)
    g = np.array([r[1] for r in rows], dtype=float)
    k0 = np.array([np.nan if r[2] is None else r[2] for r in rows])
    if np.any(np.isnan(k0)):
        b = phfast.poses_batch(s, g, select=select)
        singles = [P.from_poses(r[0], r[1], select=select) for r in rows]
    else:
        b = phfast.poses_batch(s, g, k0=k0, select=select)
        singles = [P.from_poses(r[0], r[1], k0=r[2], select=select) for r in rows]
    _assert_batch_equals_singles(b, singles)


@pytest.mark.parametrize("which", ["hermite", "poses"])
def test_batch_above_parallel_threshold_equals_single(which):
    n = phfast.PARALLEL_THRESHOLD + 517
    assert n > phfast.PARALLEL_THRESHOLD
    if which == "hermite":
        # Moderate tangent magnitudes keep energy selection fast (candidates
        # near a cusp need many quadrature pieces).
        p0, p5, d0, d1 = _random_hermite(n, seed=5, mag=(0.5, 1.5))
        b = phfast.hermite_batch(p0, p5, d0, d1, select="energy")
        singles = [P.hermite(p0[i], p5[i], d0[i], d1[i], select="energy") for i in range(n)]
    else:
        s, g = _random_poses(n, seed=6)
        k0 = np.random.default_rng(7).uniform(1, 50, n)
        b = phfast.poses_batch(s, g, k0=k0)
        singles = [P.from_poses(s[i], g[i], k0=k0[i]) for i in range(n)]
    _assert_batch_equals_singles(b, singles)
    # points, computed in parallel chunks: same values as one-curve evaluation
    # (Bernstein vs de Casteljau: rounding only, 1e-13 of the coordinate scale).
    ts = np.linspace(0, 1, 9)
    pts = b.point(ts)
    assert pts.shape == (n, 9, 2)
    ref = np.array([c.point(ts) for c in singles])
    np.testing.assert_allclose(pts, ref, rtol=0, atol=1e-13 * np.max(np.abs(b.control_points)))
    # and every row equals the same curve's own sample(..., "param").
    np.testing.assert_array_equal(pts[::97], np.array([c.sample(9, "param") for c in singles[::97]]))


def test_batch_point_matches_single_points():
    p0, p5, d0, d1 = _random_hermite(50, seed=8)
    b = phfast.hermite_batch(p0, p5, d0, d1)
    ts = np.random.default_rng(9).random(13)
    ref = np.array([c.point(ts) for c in b.to_list()])
    # Bernstein vs de Casteljau: rounding, 1e-13 of the coordinate scale.
    np.testing.assert_allclose(b.point(ts), ref, rtol=0, atol=1e-13 * np.max(np.abs(b.control_points)))


def test_metrics_cached_and_stable():
    p0, p5, d0, d1 = _random_hermite(64, seed=10)
    b = phfast.hermite_batch(p0, p5, d0, d1)
    for m in METRICS:
        np.testing.assert_array_equal(getattr(b, m), getattr(b, m))
    # The returned arrays are copies: mutating one does not change the cache.
    arr = b.length
    arr[:] = -1
    assert np.all(b.length > 0)


def test_reference_case_in_batch():
    b = phfast.hermite_batch([REF_P0, REF_P0], [REF_P5, REF_P5], [REF_D0, REF_D0], [REF_D1, REF_D1])
    np.testing.assert_allclose(b.length, 4.824164019, rtol=0, atol=1e-9)
    np.testing.assert_allclose(b.bending_energy, 2.825698544, rtol=0, atol=1e-9)


def test_u_turn_in_batch():
    s = np.array([[0, 0, 0], [0, 0, 0]], dtype=float)
    g = np.array([[0, 2, math.pi], [0, 2, -math.pi]])
    b = phfast.poses_batch(s, g)
    assert b[0] == b[1]


# ---------------------------------------------------------------------------
# Shapes, indexing, empty batches
# ---------------------------------------------------------------------------
def test_shapes_and_dtypes():
    n = 7
    b = phfast.hermite_batch(*_random_hermite(n, seed=11))
    assert len(b) == n
    assert b.control_points.shape == (n, 6, 2) and b.control_points.dtype == np.float64
    assert b.w.shape == (n, 3) and b.w.dtype == np.complex128
    assert b.point(0.5).shape == (n, 2)
    assert b.point(np.float64(0.5)).shape == (n, 2)
    assert b.point(np.array(0.5)).shape == (n, 2)
    assert b.point(1).shape == (n, 2)
    assert b.point([0.0, 0.5, 1.0]).shape == (n, 3, 2)
    assert b.point(np.linspace(0, 1, 11)).shape == (n, 11, 2)
    assert b.point(np.array([], dtype=float)).shape == (n, 0, 2)
    for m in METRICS:
        assert getattr(b, m).shape == (n,)
    np.testing.assert_array_equal(b.point(0.25), b.point(np.array([0.25]))[:, 0, :])
    assert repr(b) == f"QuinticBatch(n={n})"


def test_indexing():
    n = 5
    b = phfast.hermite_batch(*_random_hermite(n, seed=12))
    lst = b.to_list()
    assert isinstance(b[0], P)
    for i in range(-n, n):
        assert b[i] == lst[i]
    assert b[-1] == lst[n - 1]
    assert b[np.int64(2)] == lst[2]
    for bad in (n, n + 1, -n - 1, 10**6):
        with pytest.raises(IndexError, match="out of range"):
            b[bad]
    with pytest.raises(TypeError):
        b["0"]
    with pytest.raises(TypeError):
        b[0.5]
    assert [c for c in b] == lst  # iteration via __getitem__ stops at IndexError


def test_empty_hermite_batch():
    z = np.empty((0, 2))
    b = phfast.hermite_batch(z, z, z, z)
    assert len(b) == 0
    for m in METRICS:
        arr = getattr(b, m)
        assert arr.shape == (0,) and arr.dtype == np.float64
    assert b.control_points.shape == (0, 6, 2)
    assert b.w.shape == (0, 3)
    assert b.point(0.5).shape == (0, 2)
    assert b.point(np.linspace(0, 1, 4)).shape == (0, 4, 2)
    assert b.to_list() == []
    with pytest.raises(IndexError):
        b[0]
    with pytest.raises(IndexError):
        b[-1]


def test_empty_poses_batch():
    z = np.empty((0, 3))
    for kw in ({}, {"k0": 2.0}, {"k0": np.empty(0), "k1": np.empty(0)}):
        b = phfast.poses_batch(z, z, **kw)
        assert len(b) == 0
        for m in METRICS:
            assert getattr(b, m).shape == (0,)
        assert b.control_points.shape == (0, 6, 2)


def test_empty_list_is_not_an_n_by_2_array():
    # Implementation choice: [] has shape (0,), not (0, 2), and is refused
    # with a message naming the argument. np.empty((0, 2)) is the empty batch.
    with pytest.raises(phfast.InvalidInputError, match=r"p0 must have shape \(N, 2\)"):
        phfast.hermite_batch([], [], [], [])
    with pytest.raises(phfast.InvalidInputError, match=r"starts must have shape \(N, 3\)"):
        phfast.poses_batch([], [])


def test_batch_inputs_accept_lists_ints_and_noncontiguous():
    p0, p5, d0, d1 = _random_hermite(6, seed=13)
    a = phfast.hermite_batch(p0, p5, d0, d1)
    b = phfast.hermite_batch(p0.tolist(), p5.tolist(), d0.tolist(), d1.tolist())
    big = np.zeros((12, 4))
    big[::2, 1:3] = p0
    c = phfast.hermite_batch(big[::2, 1:3], p5, np.asfortranarray(d0), d1)
    assert a.to_list() == b.to_list() == c.to_list()
    ints = phfast.hermite_batch(np.array([[0, 0]]), np.array([[3, 1]]), np.array([[1, 0]], dtype=np.int32), [[0, 2]])
    assert ints[0] == P.hermite((0, 0), (3, 1), (1, 0), (0, 2))
    f32 = phfast.hermite_batch(np.float32([[0, 0]]), [[3, 1]], [[1, 0]], [[0, 2]])
    assert f32[0] == ints[0]


def test_no_nan_in_batch_results():
    p0, p5, d0, d1 = _random_hermite(2000, seed=14)
    b = phfast.hermite_batch(p0, p5, d0, d1)
    for m in METRICS:
        assert not np.any(np.isnan(getattr(b, m))), m
    assert not np.any(np.isnan(b.point(np.linspace(0, 1, 5))))
