"""phfast.swarm3: a swarm with altitude, its separation checked against an
independent computation (``swarm3_ref``: positions from the control points
by Bernstein evaluation, arc length by cumulative trapezoids on a fine grid,
inverted by interpolation, 200 001 instants refined around the minima).
The repairs: ``test_swarm3_repair.py``."""

from __future__ import annotations

import math

import pytest

from phfast import Pose3, Prism, Sphere
from phfast.swarm3 import pair_separation3, plan_swarm3
from swarm3_ref import dense_min


def test_layered_swap_is_separated_and_certified():
    starts = [Pose3(0, 0, 20, 0, 0), Pose3(60, 3, 27, math.pi, 0)]
    goals = [Pose3(60, 0, 20, 0, 0), Pose3(0, 3, 27, math.pi, 0)]
    sp = plan_swarm3(starts, goals, [Sphere((30, -8, 20), 2)], 0.2, 1.0, 5.0, 12.0)
    assert sp.feasible and sp.separated and sp.reason is None and sp.repairs == ()
    ref = dense_min(sp, 0, 1)
    assert sp.separation_bound <= ref + 1e-6 and sp.separation_bound >= 5.0
    assert sp.min_separation >= ref - 1e-4 * 60
    assert sp.arrival_time == pytest.approx(max(r.length for r in sp.results) / 12.0)
    assert max(sp.speeds) == pytest.approx(12.0)


def test_same_altitude_head_on_without_repairs_is_reported_not_separated():
    starts = [Pose3(0, 0, 20, 0, 0), Pose3(60, 0, 20, math.pi, 0)]
    goals = [Pose3(60, 0, 20, 0, 0), Pose3(0, 0, 20, math.pi, 0)]
    sp = plan_swarm3(starts, goals, [], 0.2, 1.0, 5.0, 10.0, repair_rounds=0)
    assert not sp.feasible and not sp.separated and "come within" in sp.reason and sp.repairs == ()
    assert dense_min(sp, 0, 1) < 5.0 and sp.min_separation < 5.0
    repaired = plan_swarm3(starts, goals, [], 0.2, 1.0, 5.0, 10.0)
    assert repaired.feasible and repaired.repairs and dense_min(repaired, 0, 1) >= 5.0


def test_near_miss_needs_refinement_and_stays_certified():
    # Crossing at right angles, 5.3 m apart vertically: the closest approach is
    # narrow in time; the bound must stay below the dense minimum and above 5.
    starts = [Pose3(0, 30, 20, 0, 0), Pose3(30, 0, 25.3, math.pi / 2, 0)]
    goals = [Pose3(60, 30, 20, 0, 0), Pose3(30, 60, 25.3, math.pi / 2, 0)]
    sp = plan_swarm3(starts, goals, [], None, 0.0, 5.0, 20.0)
    ref = dense_min(sp, 0, 1)
    assert sp.separated and 5.0 <= sp.separation_bound <= ref + 1e-6
    assert ref == pytest.approx(5.3, abs=1e-3)


def test_vehicle_over_a_wall_in_a_swarm():
    wall = Prism([(25, -100), (35, -100), (35, 100), (25, 100)], 0, 15)
    starts = [Pose3(0, 0, 10, 0, 0), Pose3(0, 20, 10, 0, 0)]
    goals = [Pose3(60, 0, 12, 0, 0), Pose3(60, 20, 12, 0, 0)]
    sp = plan_swarm3(starts, goals, [wall], 0.2, 1.0, 5.0, 10.0, gamma_max=math.radians(30))
    assert sp.feasible and all(r.rule == "over" for r in sp.results)
    assert sp.separation_bound <= dense_min(sp, 0, 1) + 1e-6


@pytest.mark.parametrize("kwargs, exc, name", [
    ({"starts": "ab"}, TypeError, "starts"),
    ({"goals": [Pose3(60, 0, 20, 0, 0)] * 3}, ValueError, "one length"),
    ({"d_sep": -1.0}, ValueError, "d_sep"),
    ({"speed": 0.0}, ValueError, "speed"),
    ({"speed": "fast"}, TypeError, "speed"),
    ({"starts": [(0, 0, 20, 0, 2.0)]}, ValueError, r"starts\[0\]\[4\]"),
    ({"gamma_max": 0.0}, ValueError, "gamma_max"),
    ({"tau_max": -1.0}, ValueError, "tau_max"),
    ({"obstacles": "wall"}, TypeError, "obstacles"),
])
def test_hostile_inputs(kwargs, exc, name):
    call = {"starts": [Pose3(0, 0, 20, 0, 0)], "goals": [Pose3(60, 0, 20, 0, 0)], "d_sep": 1.0, "speed": 10.0,
            **kwargs}
    with pytest.raises(exc, match=name):
        plan_swarm3(**call)


def test_pair_separation_arguments():
    sp = plan_swarm3([Pose3(0, 0, 20, 0, 0), Pose3(0, 10, 20, 0, 0)], [Pose3(60, 0, 20, 0, 0),
                     Pose3(60, 10, 20, 0, 0)], d_sep=1.0)
    a, b = sp.results[0].path, sp.results[1].path
    sampled, bound = pair_separation3(a, b, 10.0, 10.0, 6.0, 1.0)
    assert bound <= 10.0 + 1e-9 <= sampled + 2e-9
    with pytest.raises(ValueError, match="samples"):
        pair_separation3(a, b, 10.0, 10.0, 6.0, 1.0, samples=1)
    with pytest.raises(ValueError, match="arrival_time"):
        pair_separation3(a, b, 10.0, 10.0, -1.0, 1.0)
