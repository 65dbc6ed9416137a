"""Curvature-continuous (G2) waypoint plans, re-verified independently.

The curvature on both sides of every join comes from the segments' own
control points (our Bezier formula, not phfast's generator formula) and
from finite differences of sampled points; the plan's clearance from dense
re-sampling of the path against the obstacles' own distance functions.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

import phfast
from phfast import _core
from phfast.experiments import paper_scenario
from phfast.planning.verify import G2_RTOL, curvature_jump, curvature_jumps

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benches"))
import planning_scenes  # noqa: E402  (the benchmark's scene generator, shared)

from conftest import assert_g2_joins as _check_g2, end_curvature_from_cps as _end_curvature_from_cps, ref_cps_of


def _dense_clearance(path: phfast.PHPath, obstacles) -> float:
    pts = np.asarray(path.sample(20001))
    return min(min(o.distance_to(tuple(p)) for p in pts[:: 10]) for o in obstacles) if obstacles else math.inf


def test_end_curvature_formula_matches_phfast_on_a_plain_quintic():
    # The oracle itself, against phfast's generator formula.
    c = phfast.PHQuintic.from_poses((0, 0, 0.3), (10, 4, -0.2))
    assert _end_curvature_from_cps(ref_cps_of(c), 0) == pytest.approx(c.curvature(0.0), rel=1e-12)
    assert _end_curvature_from_cps(ref_cps_of(c), 1) == pytest.approx(c.curvature(1.0), rel=1e-12)


@pytest.mark.parametrize("method", ["waypoint", "auto"])
def test_paper_scene_g2_plan_is_curvature_continuous_and_feasible(method):
    sc = paper_scenario()
    g1 = phfast.plan(sc.start, sc.goal, sc.obstacles, sc.kappa_max, sc.d_safe, method, continuity="G1")
    g2 = phfast.plan(sc.start, sc.goal, sc.obstacles, sc.kappa_max, sc.d_safe, method, continuity="G2")
    assert g2.feasible and g2.continuity == "G2"
    assert len(g2.path.segments) >= 2
    _check_g2(g2.path, sc.kappa_max)
    assert g2.curvature_jump <= G2_RTOL * sc.kappa_max
    # The G1 plan jumps (the point of the issue), and the check sees it.
    assert g1.curvature_jump > 0.01
    assert g2.max_curvature <= sc.kappa_max * (1 + 1e-12)
    assert _dense_clearance(g2.path, sc.obstacles) >= sc.d_safe - 1e-9


def _random_scene(rng: np.random.Generator):
    start = (0.0, 0.0, rng.uniform(-0.6, 0.6))
    goal = (rng.uniform(30, 60), rng.uniform(-10, 10), rng.uniform(-0.6, 0.6))
    cx, cy = goal[0] * rng.uniform(0.35, 0.65), goal[1] * 0.5 + rng.uniform(-2, 2)
    obstacle = phfast.Circle((cx, cy), rng.uniform(2.0, 5.0)) if rng.random() < 0.5 else \
        phfast.Rectangle((cx, cy), rng.uniform(3, 8), rng.uniform(2, 6))
    return start, goal, [obstacle]


@pytest.mark.parametrize("seed", range(16))
def test_random_scenes_g2_plans_reverified(seed):
    start, goal, obs = _random_scene(np.random.default_rng(seed))
    r = phfast.plan(start, goal, obs, 0.3, 1.0, "waypoint", continuity="G2")
    if not r.feasible:
        # Never silently G1: an infeasible G2 plan says why.
        assert r.reason
        return
    _check_g2(r.path, 0.3)
    assert r.max_curvature <= 0.3 * (1 + 1e-12)
    assert _dense_clearance(r.path, obs) >= 1.0 - 1e-6


def test_most_random_scenes_have_a_g2_plan():
    feasible = 0
    for seed in range(16):
        start, goal, obs = _random_scene(np.random.default_rng(seed))
        g1 = phfast.plan(start, goal, obs, 0.3, 1.0, "waypoint", continuity="G1")
        g2 = phfast.plan(start, goal, obs, 0.3, 1.0, "waypoint", continuity="G2")
        feasible += g2.feasible or not g1.feasible
    assert feasible >= 13


def test_g2_chains_core_against_own_curvature():
    a, b = (0.0, 0.0, 0.0), (30.0, 0.0, 0.0)
    wps = np.array([[15.0, 6.0, 0.4], [10.0, 5.0, 0.8], [15.0, -6.0, -0.3]])
    mags = np.full((3, 4), 15.0)
    heads, tuned, ok = _core.g2_chains(a, b, wps, mags)
    assert ok.all()
    for (x, y, _), h, k in zip(wps, heads, tuned):
        left = phfast.PHQuintic.from_poses(a, (x, y, h), k[0], k[1])
        right = phfast.PHQuintic.from_poses((x, y, h), b, k[2], k[3])
        kl, kr = _end_curvature_from_cps(ref_cps_of(left), 1), _end_curvature_from_cps(ref_cps_of(right), 0)
        assert abs(kl - kr) <= 1e-10 * max(abs(kl), 1 / 15), (kl, kr)


def test_curvature_jumps_are_the_joins_differences():
    p = phfast.PHPath.through_poses([(0, 0, 0), (10, 5, 0.8), (20, 0, 0)])
    j = curvature_jumps(p)
    s = p.segments
    assert j.shape == (1,) and j[0] == s[1].curvature(0.0) - s[0].curvature(1.0)
    assert curvature_jump(p) == abs(j[0]) > 0
    assert curvature_jump(s[0]) == 0.0


@pytest.mark.parametrize("bad", ["G3", 2, "g2", ""])
def test_continuity_is_validated(bad):
    sc = paper_scenario()
    with pytest.raises(ValueError, match="continuity"):
        phfast.plan(sc.start, sc.goal, sc.obstacles, sc.kappa_max, sc.d_safe, continuity=bad)
    with pytest.raises(ValueError, match="continuity"):
        phfast.plan_waypoint(sc.start, sc.goal, sc.obstacles, sc.kappa_max, sc.d_safe, continuity=bad)


def test_the_default_is_g2_and_the_literal_paper_rule_g1():
    sc = paper_scenario()
    a = (sc.start, sc.goal, sc.obstacles, sc.kappa_max, sc.d_safe)
    for r in (phfast.plan(*a), phfast.plan(*a, method="waypoint"), phfast.plan_waypoint(*a)):
        assert r.continuity == "G2" and r.feasible and r.curvature_jump <= G2_RTOL * r.max_curvature
    paper = phfast.plan_waypoint(*a, rule="paper")
    assert paper.continuity == "G1" and paper.curvature_jump > 0.1 * paper.max_curvature
    assert phfast.plan(*a, method="waypoint", rule="paper").continuity == "G1"
    assert phfast.plan_waypoint(*a, rule="paper", continuity="G2").continuity == "G2"


def test_g2_chains_refuses_bad_magnitudes():
    with pytest.raises(ValueError, match=r"magnitudes\[0, 1\]"):
        _core.g2_chains((0, 0, 0), (30, 0, 0), [[15.0, 6.0, 0.4]], [[1.0, -1.0, 1.0, 1.0]])
    with pytest.raises(ValueError, match="waypoints"):
        _core.g2_chains((0, 0, 0), (30, 0, 0), [[15.0, 6.0]], [[1.0, 1.0, 1.0, 1.0]])


@pytest.mark.parametrize("scale", [1e-3, 1.0, 1e4])
def test_g2_plans_hold_at_extreme_scales(scale):
    # The paper's scene scaled: a G2 plan exists at every scale, its joins
    # and clearance re-verified in that scale's units.
    sc = paper_scenario()
    o = sc.obstacles[0]
    s = (sc.start.x * scale, sc.start.y * scale, sc.start.heading)
    g = (sc.goal.x * scale, sc.goal.y * scale, sc.goal.heading)
    box = phfast.Rectangle((o.center[0] * scale, o.center[1] * scale), o.width * scale, o.height * scale)
    r = phfast.plan(s, g, [box], sc.kappa_max / scale, sc.d_safe * scale, "waypoint", continuity="G2")
    assert r.feasible, r.reason
    _check_g2(r.path, sc.kappa_max / scale)
    assert _dense_clearance(r.path, [box]) >= sc.d_safe * scale * (1 - 1e-6)


def test_g2_with_an_obstacle_near_the_start():
    # The obstacle 2.5 m ahead of the start (d_safe 1 m): the first segment is short and sharp.
    start, goal = (0.0, 0.0, 0.0), (40.0, 5.0, 0.0)
    obs = [phfast.Circle((4.0, 0.5), 1.2)]
    r = phfast.plan(start, goal, obs, 0.5, 1.0, "waypoint", continuity="G2")
    if not r.feasible:
        assert r.reason  # never silently G1
        return
    _check_g2(r.path, 0.5)
    assert _dense_clearance(r.path, obs) >= 1.0 - 1e-6


_several_obstacles = planning_scenes.several_obstacles


HARD_SCENES = {
    "two_obstacles.toml": ((0, 0, math.radians(45)), (40, 30, math.radians(30)),
                           [phfast.Circle((12, 9), 3), phfast.Rectangle((28, 21), 6, 3, math.radians(-30))], 0.25),
    # 5, 32, 51, 69, 73, 92: G2 from the wider-margin G1 plan (joining
    # waypoint by waypoint fails there); 7-12: joined waypoint by waypoint.
    **{f"several {seed}": (*_several_obstacles(seed), 0.3) for seed in (5, 32, 51, 69, 73, 92, 7, 8, 9, 10, 11, 12)},
}


@pytest.mark.parametrize("name", list(HARD_SCENES))
def test_several_waypoints_g2_where_g1_is_feasible(name):
    """Scenes needing two to four waypoints: wherever the G1 waypoint method
    finds a path, the G2 one does too (found waypoint by waypoint, or from a
    wider-margin G1 plan tuned to G2), re-verified independently."""
    start, goal, obs, kappa = HARD_SCENES[name]
    g1 = phfast.plan(start, goal, obs, kappa, 1.0, "waypoint", continuity="G1")
    g2 = phfast.plan(start, goal, obs, kappa, 1.0, "waypoint", continuity="G2")
    if not g1.feasible:
        pytest.skip("no G1 path either")
    assert g2.feasible, g2.reason
    assert len(g2.path.segments) >= 2 or len(g1.path.segments) == 1
    _check_g2(g2.path, max(g2.max_curvature, 1.0 / g2.length))
    assert g2.max_curvature <= kappa * (1 + 1e-12)
    assert _dense_clearance(g2.path, obs) >= 1.0 - 1e-6


@pytest.mark.parametrize("seed", [44, 65])
def test_an_infeasible_g2_plan_says_why(seed):
    """Two of 200 such scenes where G1 succeeds and G2 does not: the result
    is G2, infeasible, with a reason; never a G1 path in its place."""
    start, goal, obs = _several_obstacles(seed)
    assert phfast.plan(start, goal, obs, 0.3, 1.0, "waypoint", continuity="G1").feasible
    r = phfast.plan(start, goal, obs, 0.3, 1.0, "waypoint")
    assert r.continuity == "G2" and not r.feasible and r.reason


# ---------------------------------------------------------------------------
# kappa_rate_max: a bound on |dkappa/ds| (roll rate)
# ---------------------------------------------------------------------------
def _dense_rate(path: phfast.PHPath) -> float:
    """max |dkappa/ds| by differences of the curvature at dense arc lengths
    (per segment: a G2 join's curvature is continuous, its rate need not be)."""
    worst = 0.0
    for q in path.segments:
        t = np.asarray(q.param_at_length(np.linspace(0.0, q.length, 40001)))
        k, s = np.asarray(q.curvature(t)), np.linspace(0.0, q.length, 40001)
        worst = max(worst, float(np.max(np.abs(np.diff(k) / np.diff(s)))))
    return worst


@pytest.mark.parametrize("bound", [0.05, 0.03, 0.02, 0.01])
def test_kappa_rate_max_is_held(bound):
    sc = paper_scenario()
    free = phfast.plan(sc.start, sc.goal, sc.obstacles, sc.kappa_max, sc.d_safe)
    assert free.max_curvature_rate > 0.05  # the bound binds
    r = phfast.plan(sc.start, sc.goal, sc.obstacles, sc.kappa_max, sc.d_safe, kappa_rate_max=bound)
    assert r.feasible, r.reason
    assert r.max_curvature_rate <= bound * (1 + 1e-12)
    assert _dense_rate(r.path) <= bound * (1 + 1e-3)
    _check_g2(r.path, max(r.max_curvature, 1.0 / r.length))
    assert _dense_clearance(r.path, sc.obstacles) >= sc.d_safe - 1e-6


def test_kappa_rate_max_too_tight_says_why():
    sc = paper_scenario()
    r = phfast.plan(sc.start, sc.goal, sc.obstacles, sc.kappa_max, sc.d_safe, kappa_rate_max=1e-4)
    assert not r.feasible and r.reason


def test_kappa_rate_max_on_g1_joins_is_unbounded():
    sc = paper_scenario()
    r = phfast.plan(sc.start, sc.goal, sc.obstacles, sc.kappa_max, sc.d_safe, "waypoint", continuity="G1",
                    kappa_rate_max=10.0)
    assert not r.feasible and "needs G2" in r.reason


@pytest.mark.parametrize("bad, exc", [(0.0, ValueError), (-1.0, ValueError), (math.nan, ValueError),
                                      (math.inf, ValueError), ("1", TypeError)])
def test_kappa_rate_max_is_validated(bad, exc):
    sc = paper_scenario()
    with pytest.raises(exc, match="kappa_rate_max"):
        phfast.plan(sc.start, sc.goal, sc.obstacles, sc.kappa_max, sc.d_safe, kappa_rate_max=bad)
    with pytest.raises(exc, match="kappa_rate_max"):
        phfast.plan_waypoint(sc.start, sc.goal, sc.obstacles, sc.kappa_max, sc.d_safe, kappa_rate_max=bad)
