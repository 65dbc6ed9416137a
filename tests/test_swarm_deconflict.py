"""Cooperative planning on the scenes swarm operators fly: head-on swaps,
crossings, convergences, line-abreast transits through obstacle fields,
2-12 UAVs. Outcomes are firm (these scenes have room and a known solution:
a plan must come back feasible), every plan is re-verified independently
with positions from OUR OWN arc-length inverse (Gauss-Legendre quadrature of
|w(t)|^2 and bisection, control points by the explicit Bernstein sum), and
the arrival modes are checked against their definitions."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import OwnPath, own_flown_positions
from test_swarm import assert_g1_path, signed_distance

from phfast import Circle, Pose, SwarmScenario, plan_swarm

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benches"))
import swarm_scenes  # noqa: E402  (the benchmark's scene generator, shared)

DT = 0.02  # s, dense sampling of our own checks
ARRIVAL_REL = 1e-9


def own_points_at_length(path, s: np.ndarray) -> np.ndarray:
    """(M, 2) points at arc lengths ``s``: conftest's own inverse."""
    return OwnPath(path).points(s)


def verify(plan) -> dict:
    """Independent checks of a feasible plan; returns our metrics."""
    sc = plan.scenario
    assert plan.feasible and plan.reason is None, plan.reason
    T = plan.arrival_time
    scale = max(1.0, *(abs(c) for p in sc.starts + sc.goals for c in (p.x, p.y)))
    times = np.append(np.arange(0.0, T, DT), T)
    pos = []
    for i, v in enumerate(plan.vehicles):
        assert_g1_path(v.path, sc.starts[i], sc.goals[i], scale)
        L = OwnPath(v.path).length
        assert abs(L / v.speed - T) <= ARRIVAL_REL * T
        assert sc.v_min * (1 - 1e-12) <= v.speed <= sc.v_max * (1 + 1e-12)
        pos.append(own_points_at_length(v.path, v.speed * times))
    pos = np.array(pos)
    seps = np.full((sc.n, sc.n), np.inf)
    for i in range(sc.n):
        for j in range(i + 1, sc.n):
            d = np.hypot(*(pos[i] - pos[j]).T)
            seps[i, j] = seps[j, i] = d.min()
            # a sample below d_sep is a proven violation
            assert d.min() >= sc.d_sep - 1e-9, (i, j, d.min())
            # the certified value is never above what we sampled
            assert plan.separations[i, j] <= d.min() + 1e-6
    for o in sc.obstacles:
        for i in range(sc.n):
            assert signed_distance(o, pos[i]).min() >= sc.d_safe - 1e-9
    return {"pos": pos, "seps": seps, "times": times}


SCENES = dict(swarm_scenes.scenes())


@pytest.mark.parametrize("name", list(SCENES))
def test_fair_scene_plans_feasibly_and_reverifies(name):
    p = plan_swarm(SCENES[name])
    assert p.feasible, p.reason
    verify(p)


def test_feasible_rate_over_the_fair_scenes_meets_95_percent():
    """>= 95 % of the fair scenes (known solutions exist) plan feasibly."""
    ok = sum(plan_swarm(sc).feasible for sc in SCENES.values())
    assert ok >= math.ceil(0.95 * len(SCENES)), f"{ok}/{len(SCENES)}"


@pytest.mark.parametrize("offset", [0.0, 2.0, 4.0])
def test_head_on_swap_sidesteps(offset):
    """Two UAVs swapping sides head-on with less than d_sep of lateral
    offset: one must sidestep (a longer path, flown faster, same arrival)."""
    p = plan_swarm(swarm_scenes.swap(offset))
    assert p.feasible, p.reason
    m = verify(p)
    assert m["seps"][0, 1] >= p.scenario.d_sep - 1e-9
    assert any("sidestepped" in r for r in p.repairs), p.repairs
    lengths = sorted(v.length for v in p.vehicles)
    assert lengths[1] > 400.0 + 1e-3  # the sidestep is longer than the straight line


def test_crossing_is_deconflicted_in_time():
    """Two groups crossing at right angles meet at the same place; the repair
    separates them (certified, and in our own sampling)."""
    sc = swarm_scenes.crossing(2)
    p = plan_swarm(sc)
    assert p.feasible, p.reason
    verify(p)


@pytest.mark.parametrize("n", [2, 5, 12])
def test_convergence_of_n_uavs(n):
    p = plan_swarm(swarm_scenes.convergence(n))
    assert p.feasible, p.reason
    verify(p)


def test_arrival_auto_uses_speeds_before_lengths():
    """When the speed bounds absorb the length differences, no path is
    lengthened: every vehicle flies its own shortest safe path, and the mean
    length is that of the vehicles' own paths (within 5 %, here exactly)."""
    sc = swarm_scenes.convergence(5)
    p = plan_swarm(sc)
    assert p.feasible
    own = [plan_swarm(SwarmScenario((sc.starts[i],), (sc.goals[i],), **swarm_scenes.COMMON)).vehicles[0].length
           for i in range(sc.n)]
    mine = [v.length for v in p.vehicles]
    assert np.mean(mine) <= 1.05 * np.mean(own)
    assert not any("lengthened" in r for r in p.repairs)
    speeds = {round(v.speed, 9) for v in p.vehicles}
    assert len(speeds) > 1  # own speeds, not one


def test_arrival_auto_lengthens_only_what_the_speeds_cannot_absorb():
    """A long and a short path whose speed intervals do not meet: the short
    one is lengthened to arrive at v_min, the long one flies at v_max."""
    s = (Pose(0, 0, 0), Pose(0, 40, 0.3))
    g = (Pose(580, 0, 0), Pose(240, 40, -0.3))
    sc = SwarmScenario(s, g, **swarm_scenes.COMMON)
    p = plan_swarm(sc)
    assert p.feasible, p.reason
    verify(p)
    v0, v1 = p.vehicles
    assert v0.speed == pytest.approx(sc.v_max, rel=1e-12)
    assert v1.speed == pytest.approx(sc.v_min, rel=1e-9)
    assert any("vehicle 1: lengthened" in r for r in p.repairs)


def test_unrepairable_scene_is_reported_with_a_reason():
    """Two UAVs starting 3 m apart with d_sep = 5 m: no repair can help."""
    s = (Pose(0, 0, math.pi / 2), Pose(3, 0, math.pi / 2))
    g = (Pose(0, 400, math.pi / 2), Pose(3, 400, math.pi / 2))
    p = plan_swarm(SwarmScenario(s, g, **swarm_scenes.COMMON))
    assert not p.feasible
    assert "could not be repaired" in p.reason


def test_line_abreast_transit_keeps_separation_through_an_obstacle_field():
    sc = swarm_scenes.transit(6, 18, seed=4)
    p = plan_swarm(sc)
    assert p.feasible, p.reason
    verify(p)
    assert all(Circle(o.center, o.radius) == o for o in sc.obstacles)


def lateral_order_changes(plan, samples: int = 2001) -> int:
    """How many sample times see the vehicles in another left-to-right order
    than at take-off (northbound flights: order by x), from our own positions."""
    T = plan.arrival_time
    ts = np.linspace(0.0, T, samples)
    x = np.array([own_points_at_length(v.path, v.speed * ts)[:, 0] for v in plan.vehicles])
    first = np.argsort(x[:, 0])
    return int(sum(np.any(np.argsort(x[:, k]) != first) for k in range(samples)))


@pytest.mark.parametrize("n, k, seed", [(2, 6, 0), (3, 9, 1), (4, 12, 2), (5, 15, 3)])
def test_line_abreast_transits_keep_their_order(n, k, seed):
    """The lane preference: each vehicle is planned on its side of its
    neighbours' lanes when that costs at most 25 % more length, so these
    transits keep their left-to-right order at every sampled time."""
    p = plan_swarm(swarm_scenes.transit(n, k, seed))
    assert p.feasible, p.reason
    verify(p)
    assert lateral_order_changes(p) == 0


def test_without_the_lane_preference_the_order_changes():
    """The same kind of scene planned as single vehicles (no lane walls)
    crosses lanes (found by scanning seeds: most transits now keep their
    order on their own): the preference is what keeps the order."""
    from phfast.swarm import plan as swarm_plan

    sc = swarm_scenes.transit(6, 30, 22)  # G2 plans (the swarm's default); with G1 joins, transit(5, 25, 9)
    p = swarm_plan._plan_swarm(sc, lanes=False)
    assert p.feasible, p.reason
    assert lateral_order_changes(p) > 0
    kept = plan_swarm(sc)
    assert kept.feasible, kept.reason
    verify(kept)
    assert lateral_order_changes(kept) == 0


POPUP_FLIGHTS = dict(swarm_scenes.popup_scenes())


def test_flights_with_popups_complete_feasibly_and_reverify():
    """>= 95 % of the pop-up flights (transits, some with a moving circle,
    interleaved crossings) are completed feasibly, and every feasible one is
    re-checked by our own dense sampling of the flown legs."""
    from phfast import simulate

    done = 0
    for name, sc in POPUP_FLIGHTS.items():
        p = plan_swarm(sc)
        assert p.feasible, (name, p.reason)
        tl = simulate(p)
        if not tl.feasible:
            continue
        done += 1
        T = float(np.max(tl.arrival_times))
        times = np.append(np.arange(0.0, T, DT), T)
        pos = own_flown_positions(tl.legs, times)
        for i in range(sc.n):
            for j in range(i + 1, sc.n):
                d = np.hypot(*(pos[i] - pos[j]).T).min()
                assert d >= sc.d_sep - 1e-9, (name, i, j, d)
                assert tl.min_separation <= d + 1e-6
            for o in tuple(sc.obstacles) + tuple(sc.popups):
                assert signed_distance(o, pos[i]).min() >= sc.d_safe - 1e-9, (name, i)
        assert tl.arrival_spread <= 1e-6 * T
    assert done >= math.ceil(0.95 * len(POPUP_FLIGHTS)), f"{done}/{len(POPUP_FLIGHTS)}"
