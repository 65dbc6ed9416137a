"""The decision query ``clearance3_at_least`` against the exact certified
clearance (``clearance3``, the rule ``> 0 and >= threshold`` applied to its
distance) and against brute force (dense sampling with golden-section
refinement, the point distances of ``test_obstacles3``): random curves and
every shape at three scales, thresholds on both sides of the clearance (far,
+-1e-6 of the scene scale, exactly at it and one ulp above), near-tangent
curves, many obstacles at once, and hostile input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from phfast import Box, Cylinder, Sphere
from phfast._core import clearance3_at_least as core_at_least
from phfast.obstacles3 import clearance3, clearance3_at_least, clearance3_matrix

pytest.importorskip("shapely")
from test_obstacles3 import brute, scene, tolerance  # noqa: E402  (needs shapely)


def rule(c: float, threshold: float) -> bool:
    """The clearance rule on an exact distance (planning.verify's, threshold given)."""
    return c > 0.0 and c >= threshold


def thresholds(c: float, s: float) -> list[float]:
    """Both sides of ``c``: far, +-1e-6 of the scene scale ``s`` (1000 x the
    tolerance), exactly ``c`` and the next float above (only the exact search
    can tell those two), 0 and a negative one (``> 0`` alone)."""
    d = 1e-6 * max(s, c)
    return [c - 0.5 * s, c - d, c, math.nextafter(c, math.inf), c + d, c + 0.5 * s, 0.0, -s]


@pytest.mark.parametrize(
    "s, o", [(1.0, (0.0, 0.0, 0.0)), (1e-6, (1e-6, -2e-6, 5e-7)), (1e5, (3e5, -1e5, 2e4))], ids=["1m", "1um", "100km"]
)
def test_decision_equals_the_exact_rule_and_brute_force(s: float, o: tuple[float, float, float]) -> None:
    rng = np.random.default_rng(11)
    seen = {True: 0, False: 0}
    crossings = 0
    for k, (obstacle, dist) in enumerate(scene(s, o)):
        for n in range(12):
            cp = np.asarray(o) + s * (1.0 + 4.0 * rng.uniform(-1, 1, (6, 3)))
            c = clearance3(cp, obstacle).distance
            crossings += c == 0.0
            tol = tolerance(cp, obstacle)
            best, first = brute(cp, dist, n=1001)
            ts = thresholds(c, s)
            got = clearance3_at_least(cp[None], [obstacle], ts[0])
            assert got.shape == (1,) and got.dtype == np.bool_
            for t in ts:
                ok = bool(clearance3_at_least(cp[None], [obstacle], t)[0])
                what = (s, k, n, c, t)
                assert ok == rule(c, t), what
                seen[ok] += 1
                # brute force: a clear answer is never contradicted by a sampled point...
                if ok:
                    assert first is None and best >= t - tol, (what, best)
                # ...and a refusal has a curve point (or a crossing) within the tolerance of the threshold
                elif t > 0.0:
                    assert first is not None or best < t + 2 * tol, (what, best)
    assert seen[True] > 60 and seen[False] > 60, seen
    assert 5 < crossings < 55, crossings


def test_near_tangent_curves() -> None:
    """Level lines grazing a sphere's top, a cylinder's cap, a box's face and a
    rounded box's edge at gaps from 0 to 0.25 m, every threshold near the gap:
    the decision is the exact clearance's, and a cleared threshold is below
    the true gap (known here in closed form) up to the tolerance."""
    line = np.linspace([-3.0, 0.0, 1.0], [3.0, 0.0, 1.0], 6)
    shapes = [Sphere((0, 0, 0), 1.0), Cylinder((0, 0), 1.0, -2.0, 1.0), Box((0, 0, 0), (1, 1, 2)),
              Box((0, 0, 0.5), (1, 1, 0.5), rounding=0.25)]
    for gap in (0.0, 1e-12, 1e-9, 1e-7, 1e-3, 0.25):
        cp = line + [0.0, 0.0, gap]
        for obstacle in shapes:
            c = clearance3(cp, obstacle).distance
            tol = tolerance(cp, obstacle)
            assert abs(c - gap) <= tol, (obstacle, gap, c)
            for t in thresholds(c, 1.0) + [gap, gap - tol, gap + tol, gap * (1 - 1e-6), gap * (1 + 1e-6)]:
                ok = bool(clearance3_at_least(cp[None], [obstacle], t)[0])
                assert ok == rule(c, t), (obstacle, gap, c, t)
                if ok:
                    assert gap >= t - tol


def test_batch_of_many_curves_and_obstacles_equals_the_matrix() -> None:
    """(N,) answers against every obstacle at once, the exact matrix's rule
    row by row; enough curves to run in parallel; an empty batch; no obstacles."""
    rng = np.random.default_rng(5)
    obstacles = [o for o, _ in scene(1.0, (0.0, 0.0, 0.0))]
    curves = rng.uniform(-8, 8, (400, 1, 3)) + rng.uniform(-2, 2, (400, 6, 3))
    m = clearance3_matrix(curves, obstacles)
    for t in (-1.0, 0.0, 0.3, 1.0, 2.5):
        got = clearance3_at_least(curves, obstacles, t)
        want = ((m > 0.0) & (m >= t)).all(axis=1)
        assert got.tobytes() == want.tobytes(), t
        assert 0 < want.sum() < len(want), t  # both outcomes present
    assert clearance3_at_least(np.empty((0, 6, 3)), obstacles, 1.0).shape == (0,)
    assert clearance3_at_least(curves[:3], [], 1.0).tolist() == [True] * 3
    # curve objects are accepted as by clearance3_matrix
    class Spatial:
        control_points = curves[0]
    assert clearance3_at_least([Spatial()], obstacles, 0.3)[0] == clearance3_at_least(curves[:1], obstacles, 0.3)[0]


def test_planner_pieces_against_the_exact_rule() -> None:
    """The planner's own kind of curve (tuned PH quintics over a wall, some
    grazing it) with its own threshold, d_safe - 1e-9 m."""
    from phfast import Prism, spatial_poses_batch

    wall = Prism([(25, -8), (35, -8), (35, 8), (25, 8)], 0, 15)
    rng = np.random.default_rng(2)
    n = 300
    starts = np.column_stack([rng.uniform(0, 20, n), rng.uniform(-12, 12, n), rng.uniform(5, 20, n),
                              rng.uniform(-0.5, 0.5, n), rng.uniform(-0.3, 0.3, n)])
    goals = np.column_stack([rng.uniform(40, 60, n), rng.uniform(-12, 12, n), rng.uniform(5, 20, n),
                             rng.uniform(-0.5, 0.5, n), rng.uniform(-0.3, 0.3, n)])
    cps = spatial_poses_batch(starts, goals, angles="cubic").control_points
    c = clearance3_matrix(cps, [wall])[:, 0]
    for d_safe in (0.0, 1.0, 3.0):
        t = d_safe - 1e-9
        got = core_at_least(cps, [wall._shape], t)
        assert got.tolist() == [rule(x, t) for x in c], d_safe
    assert 0 < (c >= 1.0).sum() < n and (c == 0).any()


@pytest.mark.parametrize(
    "call, exc, name",
    [
        (lambda: clearance3_at_least(np.zeros((2, 6, 3)), [Sphere((9, 9, 9), 1)], float("nan")), ValueError, "threshold"),
        (lambda: clearance3_at_least(np.zeros((2, 6, 3)), [Sphere((9, 9, 9), 1)], True), TypeError, "threshold"),
        (lambda: clearance3_at_least(np.zeros((2, 6, 3)), [Sphere((9, 9, 9), 1)], None), TypeError, "threshold"),
        (lambda: clearance3_at_least(np.zeros((2, 5, 3)), [Sphere((9, 9, 9), 1)], 1.0), ValueError, "curves"),
        (lambda: clearance3_at_least(np.full((1, 6, 3), np.inf), [Sphere((9, 9, 9), 1)], 1.0), ValueError, "curves"),
        (lambda: clearance3_at_least(np.zeros((2, 6, 3)), [1.0], 1.0), TypeError, r"obstacles\[0\]"),
        (lambda: clearance3_at_least(np.zeros((2, 6, 3)), "ab", 1.0), TypeError, "obstacles"),
        (lambda: core_at_least(np.zeros((1, 6, 3)), [Sphere((9, 9, 9), 1)._shape], float("inf")), ValueError, "threshold"),
        (lambda: core_at_least(np.full((1, 6, 3), np.nan), [Sphere((9, 9, 9), 1)._shape], 1.0), ValueError,
         r"control_points\[0\]"),
        (lambda: core_at_least(np.zeros((1, 6, 3)), [object()], 1.0), TypeError, r"shapes\[0\]"),
    ],
)
def test_hostile_input_names_the_argument(call, exc, name) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(exc, match=name):
        call()
