"""Plans that start with a given curvature (``start_curvature``: G2 with
the path already flown, as at an in-flight re-plan), re-verified
independently: the start curvature from the first segment's own control
points and from finite differences, the joins likewise, the clearance by
dense re-sampling."""

from __future__ import annotations

import math

import numpy as np
import pytest

import phfast
from phfast import _core
from phfast.experiments import paper_scenario
from phfast.planning import check_path
from phfast.swarm import lengthen_to

from conftest import assert_g2_joins, end_curvature_from_cps, fd_end_curvature, ref_cps_of

SC = paper_scenario()
ARGS = (SC.start, SC.goal, SC.obstacles, SC.kappa_max, SC.d_safe)
STRAIGHT = (phfast.Pose(0, 185, math.pi / 2), phfast.Pose(0, 400, math.pi / 2), [phfast.Circle((0, 250), 5)], 0.05, 2.0)


def _dense_clearance(path, obstacles) -> float:
    pts = np.asarray(path.sample(8001))
    return min(min(o.distance_to(tuple(p)) for p in pts) for o in obstacles)


def _verify(r, kappa0, obstacles, kappa_max, d_safe):
    first = r.path.segments[0]
    scale = max(r.max_curvature, 1.0 / r.length)
    assert abs(end_curvature_from_cps(ref_cps_of(first), 0) - kappa0) <= 1e-9 * scale
    assert abs(fd_end_curvature(first, 0) - kappa0) <= 1e-3 * scale
    assert_g2_joins(r.path, scale)
    assert r.max_curvature <= kappa_max * (1 + 1e-12)
    assert _dense_clearance(r.path, obstacles) >= d_safe * (1 - 1e-6)
    assert r.start_curvature == kappa0


@pytest.mark.parametrize("kappa0", [-0.15, -0.05, 0.0, 0.05, 0.15])
@pytest.mark.parametrize("method", ["auto", "waypoint"])
def test_paper_scene_with_a_start_curvature(method, kappa0):
    r = phfast.plan(*ARGS, method, start_curvature=kappa0)
    assert r.feasible, r.reason
    _verify(r, kappa0, SC.obstacles, SC.kappa_max, SC.d_safe)


@pytest.mark.parametrize("kappa0", [0.0, 1e-3, -0.01, 0.02])
def test_a_straight_flight_re_planned_with_room(kappa0):
    """60 m ahead of a 5 m circle, kappa_max 0.05: the new path starts with
    the vehicle's curvature, straight included (which no start magnitude
    reaches: the end magnitude, solved in closed form, does)."""
    start, goal, obs, kmax, d = STRAIGHT
    r = phfast.plan(start, goal, obs, kmax, d, start_curvature=kappa0)
    assert r.feasible, r.reason
    _verify(r, kappa0, obs, kmax, d)


def test_too_little_room_says_why():
    start, goal, obs, kmax, d = STRAIGHT
    late = phfast.Pose(0, 215, math.pi / 2)
    r = phfast.plan(late, goal, obs, kmax, d, start_curvature=0.0)
    assert not r.feasible and r.reason and r.continuity == "G2"
    assert phfast.plan(late, goal, obs, kmax, d).feasible  # a curvature step would do


def test_a_start_curvature_beyond_kappa_max_is_infeasible_at_once():
    r = phfast.plan(*ARGS, start_curvature=0.3)
    assert not r.feasible and "exceeds kappa_max" in r.reason and r.path is None


@pytest.mark.parametrize("bad, exc", [(math.nan, ValueError), (math.inf, ValueError), ("0.1", TypeError),
                                      (None, None), (True, TypeError)])
def test_start_curvature_is_validated(bad, exc):
    if exc is None:
        assert phfast.plan(*ARGS, start_curvature=bad).start_curvature is None
        return
    for call in (lambda: phfast.plan(*ARGS, start_curvature=bad),
                 lambda: phfast.plan_waypoint(*ARGS, start_curvature=bad)):
        with pytest.raises(exc, match="start_curvature"):
            call()


def test_start_curvature_needs_g2():
    with pytest.raises(ValueError, match="start_curvature.*G2"):
        phfast.plan(*ARGS, continuity="G1", start_curvature=0.05)
    with pytest.raises(ValueError, match="start_curvature.*G2"):
        phfast.plan(*ARGS, method="waypoint", rule="paper", start_curvature=0.05)


def test_check_path_holds_the_start_curvature():
    r = phfast.plan(*ARGS, start_curvature=0.05)
    ok, why, _ = check_path(r.path, SC.obstacles, SC.kappa_max, SC.d_safe, "G2", 0.05)
    assert ok and why is None
    ok, why, _ = check_path(r.path, SC.obstacles, SC.kappa_max, SC.d_safe, "G2", 0.06)
    assert not ok and "start_curvature" in why


def test_a_reshape_keeps_the_start_curvature():
    start, goal, obs, kmax, d = STRAIGHT
    r = phfast.plan(start, goal, obs, kmax, d, start_curvature=0.0)
    # (held straight at the start, the magnitudes lengthen this path a little only)
    q = lengthen_to(r.path, 1.001 * r.length, obs, None, d, continuity="G2", start_curvature=0.0)
    assert q is not None
    assert abs(q.length - 1.001 * r.length) <= 1e-9 * q.length
    assert abs(end_curvature_from_cps(ref_cps_of(q.segments[0]), 0)) <= 1e-9 * max(q.max_curvature, 1 / q.length)
    assert_g2_joins(q, max(q.max_curvature, 1.0 / q.length))


def test_hold_start_curvature_core():
    """The core's closed-form route: a straight start on the selected
    branch, rebuilt by from_poses with the returned magnitudes."""
    a, b = phfast.Pose(0, 0, 0), phfast.Pose(15, 6, 0.4)
    k0, k1 = _core.hold_start_curvature(a, b, 15.0, 16.0, 0.0)
    q = phfast.PHQuintic.from_poses(a, b, k0, k1)
    assert abs(end_curvature_from_cps(ref_cps_of(q), 0)) <= 1e-12
    assert k0 == 15.0 and 1.0 <= k1 <= 256.0
    for bad, name in [((a, b, -1.0, 16.0, 0.0), "k0"), ((a, b, 15.0, math.nan, 0.0), "k1"),
                      ((a, b, 15.0, 16.0, math.inf), "target"), ((a, a, 15.0, 16.0, 0.0), "goal")]:
        with pytest.raises(ValueError, match=name):
            _core.hold_start_curvature(*bad)
