"""Same-length reshapes (``phfast.swarm.lengthen_to``), re-verified
independently: the length from our own arc-length quadrature, the joins'
curvature from control points and finite differences (G2), the clearance
from dense re-sampling."""

from __future__ import annotations

import math

import numpy as np
import pytest

import phfast
from phfast.swarm import lengthen_to

from conftest import assert_g2_joins

OBSTACLES = [phfast.Circle((12, 9), 3), phfast.Rectangle((28, 21), 6, 3, math.radians(-30))]
START, GOAL = phfast.Pose.from_degrees(0, 0, 45), phfast.Pose.from_degrees(40, 30, 30)
KAPPA, DSAFE = 0.25, 1.0


def _own_length(path: phfast.PHPath) -> float:
    """Gauss-Legendre (64 nodes) of the speed per segment."""
    x, w = np.polynomial.legendre.leggauss(64)
    t = 0.5 * (x + 1.0)
    return float(sum(0.5 * np.dot(w, np.hypot(*np.asarray(q.derivative(t)).T)) for q in path.segments))


def _dense_clearance(path: phfast.PHPath) -> float:
    pts = np.asarray(path.sample(4001))
    return min(min(o.distance_to(tuple(p)) for p in pts) for o in OBSTACLES)


@pytest.fixture(scope="module")
def g2_plan() -> phfast.PlanResult:
    r = phfast.plan(START, GOAL, OBSTACLES, KAPPA, DSAFE, "waypoint", continuity="G2")
    assert r.feasible and len(r.path.segments) >= 3, r.reason
    return r


# Longer stretches need tighter turns than KAPPA (magnitude scaling bends
# the segments): those are checked without the bound.
@pytest.mark.parametrize("stretch, ratio, kappa", [(1.02, 1.0, KAPPA), (1.05, 1.0, None), (1.15, 1.0, None),
                                                   (1.03, 1.3, None), (1.03, 0.8, None)])
def test_a_g2_path_lengthened_stays_g2(g2_plan, stretch, ratio, kappa):
    target = stretch * g2_plan.length
    q = lengthen_to(g2_plan.path, target, OBSTACLES, kappa, DSAFE, ratio=ratio, continuity="G2")
    assert q is not None
    assert abs(_own_length(q) - target) <= 1e-9 * target
    assert_g2_joins(q, max(q.max_curvature, 1.0 / q.length))
    if kappa is not None:
        assert q.max_curvature <= kappa * (1 + 1e-9)
    assert _dense_clearance(q) >= DSAFE * (1 - 1e-6)
    # the same end poses
    assert q.segments[0].start.distance_to(START) <= 1e-9 and q.segments[-1].end.distance_to(GOAL) <= 1e-9


def test_g1_reshape_of_a_g2_path_breaks_g2(g2_plan):
    """The G1 reshape scales magnitudes without re-tuning: the joins jump,
    which is why the swarm reshapes with continuity="G2"."""
    q = lengthen_to(g2_plan.path, 1.05 * g2_plan.length, OBSTACLES, None, DSAFE, continuity="G1")
    assert q is not None
    with pytest.raises(AssertionError):
        assert_g2_joins(q, max(q.max_curvature, 1.0 / q.length))


def test_reshape_continuity_is_validated(g2_plan):
    with pytest.raises(phfast.InvalidInputError, match="continuity"):
        lengthen_to(g2_plan.path, 50.0, OBSTACLES, KAPPA, DSAFE, continuity="G3")
