"""The waypoint rules kept apart: the paper's literal rule (section 4.1's
waypoint, section 4.2's heading, Figure 16's process on the tangent
magnitudes only) against an independent reading of the formulas, and the
extended and tangent rules as phfast's own."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from phfast import Circle, Pose, Rectangle, _core, classify, plan_waypoint
from phfast.planning.rules import PAPER_LEVELS

START = Pose.from_degrees(14, 6, 60)
GOAL = Pose.from_degrees(17, 40, 60)
OBST = Rectangle((15.5, 23), 8, 3)


def _literal_waypoint(d_safe: float) -> tuple[float, float, float]:
    """Section 4.1 by hand: the enclosing circle of the 8 x 3 rectangle has
    its centre at the rectangle's centre and r_d = half the diagonal; the
    path flies up (+y) into it, so it approaches from the bottom: xi = pi/2.
    Section 4.2, case g: theta = theta_s + pi/2."""
    r_d = math.hypot(4.0, 1.5)
    xi = math.pi / 2
    return (15.5 + (r_d + d_safe) * math.cos(xi), 23.0 + (r_d + d_safe) * math.sin(xi), START.heading + math.pi / 2)


def test_literal_waypoint_is_section_4_formula():
    r = plan_waypoint(START, GOAL, [OBST], 0.2, 1.0, rule="paper")
    x, y, h = _literal_waypoint(1.0)
    assert r.waypoints, r.reason
    w = r.waypoints[0]
    assert (w.x, w.y) == pytest.approx((x, y), abs=1e-12)
    assert w.heading == pytest.approx(h, abs=1e-12)
    assert math.degrees(w.heading) == pytest.approx(150.0)


def test_literal_rule_moves_only_the_magnitudes():
    """Every round of the literal process keeps the same waypoint pose."""
    r = plan_waypoint(START, GOAL, [OBST], 0.2, 1.0, rule="paper")
    x, y, h = _literal_waypoint(1.0)
    rounds = [p for p in r.stages if len(p) == 2]
    assert len(rounds) == r.iterations == len(PAPER_LEVELS)
    for p in rounds:
        w = p.segments[0].end
        assert (w.x, w.y) == pytest.approx((x, y), abs=1e-12)
        assert math.cos(w.heading - h) == pytest.approx(1.0, abs=1e-12)


def test_literal_rule_fails_on_the_papers_scene_at_kappa_0_2():
    r = plan_waypoint(START, GOAL, [OBST], 0.2, 1.0, rule="paper")
    assert not r.feasible
    assert "paper rule" in r.reason


def test_literal_rule_failure_is_not_a_level_artefact():
    """A finer brute force over the four magnitudes (12 levels each, 20 736
    chains) through the literal waypoint finds no chain within kappa_max = 0.2
    that keeps d_safe = 1 m: the verdict is the waypoint's, not the levels'."""
    x, y, h = _literal_waypoint(1.0)
    levels = np.geomspace(0.25, 4.0, 12)
    ks = np.array(list(itertools.product(levels, repeat=4)))
    n = len(ks)
    w = np.tile([x, y, h], (n, 1))
    c1, c2 = math.hypot(x - START.x, y - START.y), math.hypot(GOAL.x - x, GOAL.y - y)
    first = _core.poses_batch(np.tile(list(START), (n, 1)), w, c1 * ks[:, 0], c1 * ks[:, 1])
    second = _core.poses_batch(w, np.tile(list(GOAL), (n, 1)), c2 * ks[:, 2], c2 * ks[:, 3])
    bent_ok = np.maximum(first.max_curvature, second.max_curvature) <= 0.2
    idx = np.flatnonzero(bent_ok)
    if idx.size:
        clear = np.minimum(_core.min_clearance(first.take(idx), [OBST])[0], _core.min_clearance(second.take(idx), [OBST])[0])
        assert not np.any(clear >= 1.0)


def test_literal_rule_works_at_kappa_0_3():
    """The knife edge: at kappa_max = 0.3 the literal rule is feasible."""
    r = plan_waypoint(START, GOAL, [OBST], 0.3, 1.0, rule="paper")
    assert r.feasible, r.reason
    assert r.max_curvature <= 0.3


def test_literal_rule_proposes_no_waypoint_in_a_safe_case():
    """Case a (Q1 -> Q2) is safe: the paper uses curvature manipulation there."""
    s, g = Pose.from_degrees(14, 6, 60), Pose.from_degrees(17, 40, 120)
    assert classify(s, g).safe
    obstacle = Circle(tuple(_core.poses_batch(np.array([list(s)]), np.array([list(g)])).point(0.5)[0]), 2.0)
    r = plan_waypoint(s, g, [obstacle], 0.2, 1.0, rule="paper")
    assert not r.feasible and not r.waypoints
    assert "safe" in r.reason and "curvature manipulation" in r.reason


def test_extended_rule_moves_the_waypoint_and_solves_the_scene():
    r = plan_waypoint(START, GOAL, [OBST], 0.2, 1.0, rule="extended")
    assert r.feasible and r.rule == "extended"
    x, y, _ = _literal_waypoint(1.0)
    w = r.waypoints[0]
    assert math.hypot(w.x - x, w.y - y) > 1e-6  # not the literal point: margin or angle changed


def test_rules_are_named_in_the_result():
    for rule in ("paper", "extended", "tangent", "search"):
        assert plan_waypoint(START, GOAL, [OBST], 0.2, 1.0, rule=rule).rule == rule
    assert plan_waypoint(START, GOAL, [OBST], 0.2, 1.0, rule="auto").rule in ("tangent", "search")


@pytest.mark.parametrize("offset", [-4.0, 0.0, 1.0, 4.5])
def test_tangent_rule_barely_deflects_a_long_leg_past_a_small_obstacle(offset):
    """A 400 m leg past a 5 m circle on (or near) it, kappa_max 0.05,
    d_safe 2: the chord's heading at the tangent waypoint gives a path at
    most 0.5 % longer than the chord (the table's heading alone gave 20 %).
    Length from our own quadrature of dense samples, clearance from our own
    distances, curvature by finite differences."""
    from conftest import fd_curvature

    a, b = Pose(0, 0, math.pi / 2), Pose(0, 400, math.pi / 2)
    obst = Circle((offset, 200.0), 5.0)
    r = plan_waypoint(a, b, [obst], 0.05, 2.0, rule="tangent")
    assert r.feasible, r.reason
    pts = np.concatenate([s.point(np.linspace(0, 1, 20001)) for s in r.path.segments])
    own_length = float(np.sum(np.hypot(*np.diff(pts, axis=0).T)))
    assert 400.0 < own_length <= 1.005 * 400.0
    assert np.hypot(pts[:, 0] - offset, pts[:, 1] - 200.0).min() - 5.0 >= 2.0 - 1e-6
    for seg in r.path.segments:
        kappa = fd_curvature(seg, np.linspace(0.02, 0.98, 97))[0]
        assert np.abs(kappa).max() <= 0.05 * (1 + 1e-6)
