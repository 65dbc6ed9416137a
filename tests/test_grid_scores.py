"""_core.pose_pair_grid_scores: the staged (length, max curvature, clearance)
scores of one pose pair over a grid of tangent magnitudes on the four
Hermite branches equal, bit for bit where computed, what poses_batch(...,
select=b) with .length, .max_curvature and min_clearance(..., cutoff) give;
skipped entries follow the documented semantics; bad input names its
argument."""

from __future__ import annotations

import math

import numpy as np
import pytest

from phfast import Circle, InvalidInputError, Polygon, Rectangle, _core

K_RANGE = (0.05, 12.0)


def _grid(chord: float, g: int = 20) -> tuple[np.ndarray, np.ndarray]:
    ks = chord * np.geomspace(*K_RANGE, g)
    k0, k1 = np.meshgrid(ks, ks, indexing="ij")
    return k0.ravel().copy(), k1.ravel().copy()


def _pose_row(p) -> np.ndarray:
    p = p if isinstance(p, _core.Pose) else _core.Pose(*p)
    return np.array([p.x, p.y, p.heading])


def _reference(start, goal, k0, k1, obstacles, cutoff):
    """Per branch: (length, exact max curvature, end curvature (closed form,
    numpy), clearance) from the separate batch calls, each (4, N)."""
    n = len(k0)
    s, g = np.tile(_pose_row(start), (n, 1)), np.tile(_pose_row(goal), (n, 1))
    out = []
    for b in range(4):
        batch = _core.poses_batch(s, g, k0, k1, select=b)
        w = batch.w
        w0, w1, w2 = w[:, 0], w[:, 1], w[:, 2]
        end = np.maximum(
            4.0 * np.abs(np.imag(np.conj(w0) * w1)) / np.abs(w0) ** 4,
            4.0 * np.abs(np.imag(np.conj(w1) * w2)) / np.abs(w2) ** 4,
        )
        clear = _core.min_clearance(batch, obstacles, cutoff)[0] if obstacles else np.full(n, np.inf)
        out.append((batch.length, batch.max_curvature, end, clear))
    return tuple(np.stack([o[j] for o in out]) for j in range(4))


def _check(start, goal, k0, k1, obstacles, kappa_cap=None, length_cap=None, cutoff=None):
    """Asserts the documented semantics entry by entry; returns the counts of
    (length skipped, end-curvature bound, exact above the cap, clearance computed)."""
    length, kappa, clear = _core.pose_pair_grid_scores(
        start, goal, k0, k1, obstacles, kappa_cap=kappa_cap, length_cap=length_cap, cutoff=cutoff
    )
    n = len(k0)
    for a in (length, kappa, clear):
        assert a.shape == (4, n) and a.dtype == np.float64
    r_len, r_kappa, r_end, r_clear = _reference(start, goal, k0, k1, obstacles, cutoff)
    kc = math.inf if kappa_cap is None else kappa_cap
    lc = math.inf if length_cap is None else length_cap
    np.testing.assert_array_equal(length, r_len)  # always exact (bitwise: equal floats)
    assert np.array_equal(length.view(np.int64), r_len.view(np.int64))

    in_len = length <= lc
    assert np.all(np.isinf(kappa[~in_len])) and np.all(np.isinf(clear[~in_len]))
    exact = in_len & (kappa.view(np.int64) == r_kappa.view(np.int64))
    bound = in_len & ~exact
    # Lower bounds: the end curvature, above the cap, never above the exact maximum.
    assert np.all(kappa[bound] > kc)
    assert np.all(kappa[bound] <= r_kappa[bound])
    np.testing.assert_allclose(kappa[bound], r_end[bound], rtol=1e-12)
    # Where the end curvature is clearly above the cap, the reported value is it
    # (possibly also the exact maximum, when that is reached at an end); clearly
    # below the cap, the exact maximum.
    above = in_len & (r_end > kc * (1 + 1e-9))
    np.testing.assert_allclose(kappa[above], r_end[above], rtol=1e-12)
    assert np.all(exact[in_len & (r_end < kc * (1 - 1e-9))])
    # Clearance exactly where max |kappa| <= cap (bounds are all > cap).
    computed = in_len & (kappa <= kc)
    assert not np.any(computed & bound)
    assert np.array_equal(clear[computed].view(np.int64), r_clear[computed].view(np.int64))
    assert np.all(np.isinf(clear[~computed]))
    return (
        int((~in_len).sum()),
        int(bound.sum()),
        int((exact & (kappa > kc)).sum()),
        int(computed.sum()),
    )


START = _core.Pose.from_degrees(14, 6, 60)
GOAL = _core.Pose.from_degrees(17, 40, 60)
RECT = Rectangle((15.5, 23), 8, 3)
CIRCLE = Circle((10.0, 30.0), 2.5)


def test_reference_scene_every_stage_matches_the_separate_calls():
    chord = START.distance_to(GOAL)
    k0, k1 = _grid(chord)
    totals = np.zeros(4, int)
    for obstacles, kc, lc, cut in [
        ([RECT], 0.25, 3.0 * chord, 2.0),
        ([RECT, CIRCLE], 0.25, 3.0 * chord, None),
        ([RECT, CIRCLE], 1.0, 1.5 * chord, 0.0),
        ([CIRCLE], 0.1, math.inf, 1.0),
    ]:
        totals += _check(START, GOAL, k0, k1, obstacles, kc, lc, cut)
    assert np.all(totals > 0), f"every stage exercised: {totals}"


def test_no_caps_computes_everything_exactly():
    chord = START.distance_to(GOAL)
    k0, k1 = _grid(chord)
    counts = _check(START, GOAL, k0, k1, [RECT, CIRCLE], cutoff=2.0)
    assert counts == (0, 0, 0, 4 * len(k0))
    # Explicit infinite caps are the same as None.
    a = _core.pose_pair_grid_scores(START, GOAL, k0, k1, [RECT], kappa_cap=math.inf, length_cap=math.inf)
    b = _core.pose_pair_grid_scores(START, GOAL, k0, k1, [RECT])
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)


def test_poses_as_sequences_and_without_obstacles():
    chord = START.distance_to(GOAL)
    k0, k1 = _grid(chord, 8)
    s = (START.x, START.y, START.heading)
    g = np.array([GOAL.x, GOAL.y, GOAL.heading])
    a = _core.pose_pair_grid_scores(s, g, k0, k1, [], kappa_cap=0.3)
    b = _core.pose_pair_grid_scores(START, GOAL, k0, k1, (), kappa_cap=0.3)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)
    assert np.all(np.isinf(a[2]))
    _check(s, g, k0, k1, [], kappa_cap=0.3, length_cap=2 * chord)


@pytest.mark.parametrize("seed", range(6))
def test_random_scenes(seed):
    rng = np.random.default_rng(seed)
    start = (*rng.uniform(-20, 20, 2), rng.uniform(-math.pi, math.pi))
    ang, dist = rng.uniform(-math.pi, math.pi), rng.uniform(3, 60)
    goal = (start[0] + dist * math.cos(ang), start[1] + dist * math.sin(ang), rng.uniform(-math.pi, math.pi))
    mid = np.array(start[:2]) + 0.5 * dist * np.array([math.cos(ang), math.sin(ang)])
    obstacles = []
    for _ in range(rng.integers(1, 5)):
        c = mid + rng.normal(0, dist / 3, 2)
        kind = rng.integers(3)
        if kind == 0:
            obstacles.append(Circle(tuple(c), rng.uniform(0.3, dist / 6)))
        elif kind == 1:
            obstacles.append(Rectangle(tuple(c), rng.uniform(0.5, dist / 4), rng.uniform(0.5, dist / 4), rng.uniform(0, 3)))
        else:
            r = rng.uniform(0.5, dist / 6)
            obstacles.append(Polygon([tuple(c + r * np.array([math.cos(t), math.sin(t)])) for t in (0.0, 2.1, 4.2)]))
    k0, k1 = _grid(dist)
    kc = float(rng.choice([0.5, 2.0, 6.0])) / dist
    lc = float(rng.choice([1.3, 2.5, math.inf])) * dist
    cut = [None, 0.0, 0.1 * dist][seed % 3]
    _check(start, goal, k0, k1, obstacles, kc, lc, cut)


def test_above_the_parallel_threshold():
    n = _core.PARALLEL_THRESHOLD + 123
    rng = np.random.default_rng(7)
    chord = START.distance_to(GOAL)
    k0, k1 = chord * np.exp(rng.uniform(-3, 2.5, (2, n)))
    _check(START, GOAL, k0, k1, [RECT, CIRCLE], kappa_cap=0.3, length_cap=2.5 * chord, cutoff=2.0)


def test_empty_grid():
    out = _core.pose_pair_grid_scores(START, GOAL, np.zeros(0), [], [RECT])
    assert all(a.shape == (4, 0) for a in out)


@pytest.mark.parametrize(
    "kwargs, exc, match",
    [
        (dict(k0=[1.0, math.nan, 2.0]), InvalidInputError, r"row 1: k0"),
        (dict(k1=[1.0, 2.0, 0.0]), InvalidInputError, r"row 2: k1"),
        (dict(k0=[1.0, -3.0, 2.0]), InvalidInputError, r"row 1: k0"),
        (dict(k1=[1.0, math.inf, 2.0]), InvalidInputError, r"row 1: k1"),
        (dict(k1=[1.0, 2.0]), InvalidInputError, r"k0.*k1"),
        (dict(k0=[[1.0, 2.0, 3.0]]), InvalidInputError, r"k0"),
        (dict(k1=["a", "b", "c"]), TypeError, r"k1"),
        (dict(k0=[True, 1.0, 1.0]), TypeError, r"k0"),
        (dict(obstacles=[RECT, "circle"]), TypeError, r"obstacles\[1\]"),
        (dict(obstacles=[RECT, (1.0, 2.0)]), TypeError, r"obstacles\[1\]"),
        (dict(obstacles=3), TypeError, r"obstacles"),
        (dict(start=(1.0, 2.0)), InvalidInputError, r"start"),
        (dict(goal=(1.0, math.nan, 0.0)), InvalidInputError, r"goal"),
        (dict(goal="pose"), TypeError, r"goal"),
        (dict(goal=START), InvalidInputError, r"row 0: .*coincide"),
        (dict(kappa_cap=math.nan), InvalidInputError, r"kappa_cap"),
        (dict(kappa_cap=-1.0), InvalidInputError, r"kappa_cap"),
        (dict(kappa_cap="1"), TypeError, r"kappa_cap"),
        (dict(length_cap=-0.5), InvalidInputError, r"length_cap"),
        (dict(cutoff=-1.0), InvalidInputError, r"cutoff"),
        (dict(cutoff=math.nan), InvalidInputError, r"cutoff"),
    ],
)
def test_bad_input_names_the_argument(kwargs, exc, match):
    args = dict(start=START, goal=GOAL, k0=[1.0, 2.0, 3.0], k1=[1.0, 2.0, 3.0], obstacles=[RECT])
    args.update(kwargs)
    assert issubclass(InvalidInputError, ValueError)
    with pytest.raises(exc, match=match):
        _core.pose_pair_grid_scores(**args)
