"""Certified flight checks of ``simulate`` (issue 9): the d_safe = 0 pop-up
fly-through, results independent of the output time step, one tolerance
rule shared by plan and flight (both sides of every boundary), parked
vehicles, typed legs, vectorised positions and short reprs.

Every feasible flight is re-verified here INDEPENDENTLY of phfast's
position, separation and clearance routines:

* positions from our own arc-length inverse: the arc length of a segment
  up to parameter t is the 5-point Gauss-Legendre quadrature of
  |w(u)|^2 on [0, t] (exact: a quartic), inverted by bisection; points by
  the Bernstein sum of control points we build from (p0, w) (conftest);
  never ``point_at_length``. A vehicle is on its last leg with t0 <= t, at
  ``clip((t - t0) speed, 0, length)`` (held at its goal after arrival);
* the exact clearance of a path to a circle from the critical points of
  |r(t) - c|^2 (roots of a degree-9 polynomial built from our own power
  basis), with a dense parameter grid as a safety net;
* pairwise distances from those positions, sampled every ``DT`` s: a
  sample is an attained distance, so a certified minimum may never lie
  above it (beyond the core's 1e-9 relative tolerance), and the true
  minimum lies at most ``(v_i + v_j) DT / 2`` below the samples.
"""

from __future__ import annotations

import dataclasses
import math
from math import comb

import numpy as np
import pytest
from numpy.polynomial import polynomial as P

from conftest import OwnPath, own_flown_positions, ref_cps_of
from test_swarm import pairwise_min

from phfast import Circle, InvalidInputError, PHPath, Pose, SwarmPlan, SwarmScenario, Timeline, formation, plan_swarm, simulate
from phfast.planning import check_path, plan
from phfast.planning.verify import CLEAR_RTOL, is_clear, is_separated, separated_mask
from phfast.swarm.timeline import Event, Leg, _Leg

DT = 0.01  # s, our dense sampling step
ROUND = 1e-9  # m, rounding slack on an attained (sampled or exact) distance
CORE_TOL = 1e-6  # m, >= the core's certified tolerance (1e-9 of ~1000 m scenes)
KW6 = dict(speed=15.0, v_min=8.0, v_max=25.0, kappa_max=0.05, d_safe=2.0, d_sep=5.0)
KW3 = dict(speed=12.0, v_min=6.0, v_max=20.0, kappa_max=0.05, d_safe=2.0, d_sep=5.0)


# ---------------------------------------------------------------------------
# Independent kinematics and geometry
# ---------------------------------------------------------------------------
def own_positions(tl: Timeline, times: np.ndarray) -> np.ndarray:
    return own_flown_positions(tl.legs, times)


own_pairwise_min = pairwise_min  # test_swarm's: the minimum over samples of each pair's distance


def _power_basis(cps: np.ndarray) -> np.ndarray:
    """Complex power-basis coefficients of the quintic Bezier curve."""
    coef = np.zeros(6, complex)
    for i in range(6):
        b = comb(5, i) * P.polymul(np.eye(1, i + 1, i)[0], P.polypow([1.0, -1.0], 5 - i))
        coef[: len(b)] += cps[i] * b
    return coef


def own_circle_clearance(path: PHPath, ob: Circle) -> float:
    """Exact clearance (m) of a path to a circle: |r(t) - c| at the roots of
    d/dt |r(t) - c|^2 (degree 9), the ends and a dense grid, minus r."""
    c = complex(*ob.center)
    best = math.inf
    grid = np.linspace(0.0, 1.0, 2001)
    for cps in (ref_cps_of(q) for q in path.segments):
        coef = _power_basis(cps)
        coef[0] -= c
        x, y = coef.real, coef.imag
        f = P.polyadd(P.polymul(x, P.polyder(x)), P.polymul(y, P.polyder(y)))
        roots = P.polyroots(f)
        ts = np.concatenate([grid, np.clip([r.real for r in roots if abs(r.imag) < 1e-6], 0.0, 1.0)])
        best = min(best, float(np.abs(P.polyval(ts, coef)).min()) - ob.radius)
    return best


def straight(p0, p1) -> PHPath:
    h = math.atan2(p1[1] - p0[1], p1[0] - p0[0])
    return PHPath.through_poses([Pose(p0[0], p0[1], h), Pose(p1[0], p1[1], h)])


def verify_flight_own(p: SwarmPlan, tl: Timeline) -> dict:
    """Independent checks of a feasible flight (module docstring)."""
    sc = p.scenario
    assert tl.feasible and tl.reason is None, tl.reason
    T = max(p.arrival_time, float(tl.arrival_times.max()))
    times = np.append(np.arange(0.0, T, DT), T)
    pos = own_positions(tl, times)
    # the library's positions agree with ours (output samples and positions_at)
    assert np.abs(own_positions(tl, tl.times) - tl.positions).max() < 1e-9
    assert np.abs(tl.positions_at(times) - pos).max() < 1e-9
    # every vehicle ends at its goal, the common arrival time is kept, no jumps
    assert np.allclose(pos[:, -1], [g.position for g in sc.goals], atol=1e-6)
    assert np.abs(tl.arrival_times - p.arrival_time).max() < 1e-6
    vmax = max(leg.speed for legs in tl.legs for leg in legs)
    assert np.hypot(*np.diff(pos, axis=1).transpose(2, 0, 1)).max() <= vmax * DT * (1 + 1e-6)
    for i, legs in enumerate(tl.legs):
        for a, b in zip(legs, legs[1:]):  # switches: same place, same time
            assert abs(a.t0 + OwnPath(a.path).length / a.speed - b.t0) < 1e-9
            assert abs(ref_cps_of(a.path.segments[-1])[5] - ref_cps_of(b.path.segments[0])[0]) < 1e-9
        for leg in legs:
            assert sc.v_min <= leg.speed <= sc.v_max
    # clearance: exact, of every flown leg, ours against the library's
    obstacles = list(sc.obstacles) + list(sc.popups)
    assert all(isinstance(o, Circle) for o in obstacles)
    own_clear = [min((own_circle_clearance(leg.path, o) for leg in legs for o in obstacles), default=math.inf) for legs in tl.legs]
    scale = [max(1.0, p.vehicles[i].length, *(leg.length for leg in legs)) for i, legs in enumerate(tl.legs)]
    for i, c in enumerate(own_clear):
        assert c > 0.0 and c >= sc.d_safe - CLEAR_RTOL * scale[i] - ROUND, (i, c)
    if obstacles:
        assert abs(tl.min_clearance - min(own_clear)) <= 1e-9, (tl.min_clearance, min(own_clear))
    # separation: every sample keeps d_sep; the certified minimum lies at most
    # the core's tolerance above our samples and at most the sampling error below
    if sc.n > 1:
        sep = own_pairwise_min(pos)
        # (the rule's tolerance: d_sep to 1e-9 of the longest path)
        assert sep.min() >= sc.d_sep - CLEAR_RTOL * max(scale) - ROUND, sep.min()
        assert tl.min_separation <= sep.min() + CORE_TOL
        assert tl.min_separation >= sep.min() - 2 * vmax * DT / 2 - ROUND
        assert tl.min_separation > 0 and tl.min_separation >= sc.d_sep - CLEAR_RTOL * max(scale)
    return {"times": times, "pos": pos, "own_clear": own_clear}


def test_own_kinematics_match_the_library():
    """Sanity of the reference: our arc-length inverse reproduces phfast's
    positions on a curved multi-segment path (and the lengths)."""
    path = PHPath.through_poses([Pose(0, 0, 0), Pose(100, 40, 1.0), Pose(200, 0, -0.5)])
    own = OwnPath(path)
    assert abs(own.length - path.length) <= 1e-12 * path.length
    s = np.linspace(0, path.length, 777)
    assert np.abs(own.points(s) - path.point_at_length(s)).max() < 1e-9
    ob = Circle((120.0, 20.0), 3.0)
    assert abs(own_circle_clearance(path, ob) - path.clearance(ob).distance) < 1e-9


# ---------------------------------------------------------------------------
# Scenes
# ---------------------------------------------------------------------------
def six_uavs(spacing: float = 12.0, **kw) -> SwarmScenario:
    """6 UAVs in line abreast flying 400 m north: known circles on vehicles
    1 and 4's lines, pop-ups on vehicles 2 and 5's."""
    st, go = formation((0, 0), (0, 400), 6, spacing)
    x = [s.x for s in st]
    obs = (Circle((x[1], 150), 4), Circle((x[4], 220), 4))
    pops = (Circle((x[2], 300), 3), Circle((x[5] + 1, 260), 3))
    return SwarmScenario(st, go, obstacles=obs, popups=pops, sensor_range=30.0, **{**KW6, **kw})


def three_uavs(popups=(), obstacles=(), **kw) -> SwarmScenario:
    st, go = formation((0, 0), (0, 400), 3, 40.0)
    return SwarmScenario(st, go, obstacles=tuple(obstacles), popups=tuple(popups), sensor_range=30.0, **{**KW3, **kw})


def crosses(path: PHPath, ob: Circle) -> bool:
    return own_circle_clearance(path, ob) <= 0.0


# ---------------------------------------------------------------------------
# The d_safe = 0 fly-through (safety bug)
# ---------------------------------------------------------------------------
def test_d_safe_zero_popup_fly_through_is_caught():
    """With d_safe = 0 a pop-up on vehicle 1's line: the old check treated
    touching as clear (clearance 0 >= d_safe 0), flew straight through and
    reported a feasible flight. Now the vehicle re-plans around it, or the
    flight is infeasible; never feasible while a flown leg touches it."""
    pop = Circle((0.0, 250.0), 5.0)
    sc = three_uavs(popups=(pop,), d_safe=0.0)
    p = plan_swarm(sc)
    assert p.feasible, p.reason
    assert crosses(p.vehicles[1].path, pop)  # really on the way (own check)
    tl = simulate(p)
    if tl.feasible:
        assert [e.vehicle for e in tl.events if e.kind == "replanned"] == [1], tl.events
        m = verify_flight_own(p, tl)
        for legs in tl.legs:
            for leg in legs:
                assert own_circle_clearance(leg.path, pop) > 0.0
        # and no sample of ours lies inside or on the pop-up
        assert (np.hypot(*(m["pos"] - np.asarray(pop.center)).transpose(2, 0, 1)) - pop.radius).min() > 0.0
    else:
        assert tl.reason and "vehicle 1" in tl.reason
    # without re-planning the vehicle flies through: infeasible, naming it
    off = simulate(p, replan=False)
    assert off.feasible is False and "pop-up obstacle 0" in off.reason
    assert off.min_clearance <= 0.0


def test_d_safe_zero_random_flights_never_fly_through():
    """Random pop-ups on or near the lines with d_safe = 0: a flight that says
    feasible keeps every flown leg off every pop-up (own exact clearance)."""
    rng = np.random.default_rng(7)
    st, _ = formation((0, 0), (0, 400), 3, 40.0)
    checked = 0
    for _ in range(12):
        pops = tuple(
            Circle((st[rng.integers(3)].x + rng.uniform(-1.5, 1.5), rng.uniform(120, 340)), rng.uniform(2, 6))
            for _ in range(rng.integers(1, 3))
        )
        sc = three_uavs(popups=pops, d_safe=0.0)
        p = plan_swarm(sc)
        assert p.feasible, p.reason
        assert any(crosses(v.path, o) for v in p.vehicles for o in pops)
        tl = simulate(p)
        if not tl.feasible:
            assert tl.reason
            continue
        checked += 1
        for legs in tl.legs:
            for leg in legs:
                for o in pops:
                    assert own_circle_clearance(leg.path, o) > 0.0, (o, tl.events)
        # a pop-up on a planned path, flown without re-planning: infeasible
        assert simulate(p, replan=False).feasible is False
    assert checked >= 6


# ---------------------------------------------------------------------------
# Results independent of dt
# ---------------------------------------------------------------------------
def test_results_do_not_depend_on_dt():
    sc = six_uavs()
    p = plan_swarm(sc)
    assert p.feasible, p.reason
    fine, coarse = simulate(p, dt=0.05), simulate(p, dt=10.0)
    assert len(coarse.times) < 10 < len(fine.times)
    assert fine.min_separation == coarse.min_separation
    assert fine.min_clearance == coarse.min_clearance
    assert (fine.feasible, fine.reason) == (coarse.feasible, coarse.reason)
    assert [(e.time, e.vehicle, e.kind, e.detail) for e in fine.events] == [
        (e.time, e.vehicle, e.kind, e.detail) for e in coarse.events
    ]
    assert np.array_equal(fine.arrival_times, coarse.arrival_times)
    # a re-plan happened (vehicles 2 and 5 meet pop-ups), so legs were cut
    assert any(len(legs) > 1 for legs in fine.legs), fine.events
    # the certified minimum is never above what any sampling sees
    for tl in (fine, coarse):
        d = np.linalg.norm(tl.positions[:, None] - tl.positions[None], axis=-1)
        d[np.arange(sc.n), np.arange(sc.n)] = np.inf
        assert tl.min_separation <= d.min() + CORE_TOL
    if fine.feasible:
        verify_flight_own(p, fine)
    else:
        assert fine.reason


def test_six_uav_flight_verified_independently():
    """Several spacings of the 6-UAV scene: each feasible flight re-verified."""
    flown = 0
    for spacing in (12.0, 20.0):
        p = plan_swarm(six_uavs(spacing))
        assert p.feasible, p.reason
        tl = simulate(p)
        if tl.feasible:
            verify_flight_own(p, tl)
            flown += 1
        else:
            assert tl.reason
    assert flown >= 1


# ---------------------------------------------------------------------------
# One tolerance rule, plan and flight, both sides of every boundary
# ---------------------------------------------------------------------------
def test_rule_functions_on_both_sides():
    for d, scale in ((2.0, 100.0), (5.0, 0.5), (0.0, 400.0)):
        tol = CLEAR_RTOL * max(1.0, scale)
        for f in (is_clear, is_separated):
            assert f(d * (1 + 2e-9) + 1e-300, d, scale) or d == 0.0
            if d > 0:
                assert f(d - tol * (1 - 1e-3), d, scale)
                assert not f(d - tol * (1 + 1e-3), d, scale)
            assert not f(0.0, d, scale)  # touching is never clear / separated
            assert not f(-1.0, d, scale)
    arr = np.array([0.0, 4.0, 5.0 - 0.9e-9 * 100, 5.0 - 1.1e-9 * 100, 6.0])
    assert separated_mask(arr, 5.0, 100.0).tolist() == [False, False, True, False, True]


def _one_vehicle(**kw) -> SwarmScenario:
    st = (Pose(0.0, 0.0, math.pi / 2),)
    go = (Pose(0.0, 100.0, math.pi / 2),)
    return SwarmScenario(st, go, speed=10.0, v_min=5.0, v_max=15.0, kappa_max=0.05, d_safe=2.0, sensor_range=30.0, **kw)


def _circle_at_clearance(c: float) -> Circle:
    """A circle whose exact clearance to the line x = 0 is c."""
    return Circle((10.0, 50.0), 10.0 - c)


@pytest.mark.parametrize("side", ["above", "inside-tolerance", "outside-tolerance"])
def test_clearance_boundary_plan_and_flight_agree(side):
    free = plan_swarm(_one_vehicle())
    assert free.feasible
    L = free.vehicles[0].length
    assert abs(L - 100.0) < 1e-9 and free.vehicles[0].max_curvature < 1e-12  # straight
    d_safe = 2.0
    tol = CLEAR_RTOL * max(1.0, L)
    c = {"above": d_safe * (1 + 2e-9), "inside-tolerance": d_safe - tol * (1 - 1e-3),
         "outside-tolerance": d_safe - tol * (1 + 1e-3)}[side]
    accept = side != "outside-tolerance"
    ob = _circle_at_clearance(c)
    path = free.vehicles[0].path
    assert abs(own_circle_clearance(path, ob) - c) < 1e-12
    assert abs(path.clearance(ob).distance - c) < 1e-12
    # the plan's rule on this path
    assert check_path(path, [ob], 0.05, d_safe)[0] is accept
    def is_the_line(q) -> bool:
        return len(q.segments) == 1 and q.max_curvature < 1e-12 and abs(q.length - L) < 1e-9

    r = plan(Pose(0, 0, math.pi / 2), Pose(0, 100, math.pi / 2), [ob], 0.05, d_safe)
    assert r.feasible and r.path is not None
    # the planner keeps the line exactly when the rule accepts it (else it
    # bends away, if only by 1e-7 m), and what it returns obeys the rule
    assert is_the_line(r.path) is accept
    assert check_path(r.path, [ob], 0.05, d_safe)[0]
    # the flight's: the circle as a pop-up flown without re-planning ...
    tl = simulate(dataclasses.replace(free, scenario=_one_vehicle(popups=(ob,))), replan=False)
    assert tl.feasible is accept, tl.reason
    assert abs(tl.min_clearance - c) < 1e-12
    # ... with re-planning: a re-plan exactly when the pop-up is not clear
    with_pop = dataclasses.replace(free, scenario=_one_vehicle(popups=(ob,)))
    tl = simulate(with_pop)
    assert any(e.kind == "replanned" for e in tl.events) is not accept, tl.events
    if tl.feasible:
        verify_flight_own(with_pop, tl)
    # ... and as a known obstacle the plan never saw
    tl = simulate(dataclasses.replace(free, scenario=_one_vehicle(obstacles=(ob,))))
    assert tl.feasible is accept, tl.reason
    if not accept:
        assert "clearance" in tl.reason and "vehicle 0" in tl.reason and "to obstacle 0" in tl.reason
    # plan_swarm around the known circle: the straight path exactly when accepted
    p = plan_swarm(_one_vehicle(obstacles=(ob,)))
    assert p.feasible, p.reason
    assert is_the_line(p.vehicles[0].path) is accept
    verify_flight_own(p, simulate(p))


def _pair(d_sep: float, offset: float = 10.0) -> SwarmScenario:
    st, go = formation((0, 0), (0, 200), 2, offset)
    return SwarmScenario(st, go, speed=10.0, v_min=5.0, v_max=15.0, kappa_max=0.05, d_safe=2.0, d_sep=d_sep)


@pytest.mark.parametrize("side", ["above", "inside-tolerance", "outside-tolerance"])
def test_separation_boundary_plan_and_flight_agree(side):
    """Two parallel straight vehicles exactly 10 m apart; d_sep set on each
    side of the rule's boundary."""
    L = 200.0
    tol = CLEAR_RTOL * L
    d_sep = {"above": 10.0 / (1 + 2e-9), "inside-tolerance": 10.0 + tol * (1 - 1e-3),
             "outside-tolerance": 10.0 + tol * (1 + 1e-3)}[side]
    accept = side != "outside-tolerance"
    assert is_separated(10.0, d_sep, L) is accept
    base = plan_swarm(_pair(5.0))
    assert base.feasible and all(abs(v.length - L) < 1e-9 for v in base.vehicles)
    assert abs(base.separations[0, 1] - 10.0) < 1e-12
    # the plan's verdict on the straight pair
    p = plan_swarm(_pair(d_sep))
    kept = p.feasible and not p.repairs and all(v.max_curvature < 1e-12 for v in p.vehicles)
    assert kept is accept, (p.reason, p.repairs)
    # the flight's verdict on the same straight pair
    tl = simulate(dataclasses.replace(base, scenario=_pair(d_sep)))
    assert tl.feasible is accept, tl.reason
    assert abs(tl.min_separation - 10.0) < 1e-12
    if accept:
        verify_flight_own(dataclasses.replace(base, scenario=_pair(d_sep)), tl)
    else:
        assert "separation" in tl.reason and "vehicles 0,1" in tl.reason


# ---------------------------------------------------------------------------
# Parked vehicles count
# ---------------------------------------------------------------------------
def test_parked_vehicle_is_a_static_point():
    """Vehicle 0 arrives at (0, 100) at t = 5 s and parks; vehicle 1 flies
    east along y = 103 and passes 3 m from it at t = 8 s (they are > 29 m
    apart while both fly). The certified minimum sees the parked phase."""
    st = (Pose(0, 0, math.pi / 2), Pose(-80, 103, 0.0))
    go = (Pose(0, 100, math.pi / 2), Pose(20, 103, 0.0))
    sc = SwarmScenario(st, go, speed=10.0, v_min=5.0, v_max=25.0, d_sep=2.0)
    p = plan_swarm(sc)
    assert p.feasible, p.reason
    fast = dataclasses.replace(p.vehicles[0], speed=20.0)
    tl = simulate(dataclasses.replace(p, vehicles=(fast, p.vehicles[1])), dt=0.5)
    assert tl.arrival_times[0] == pytest.approx(5.0) and tl.arrival_times[1] == pytest.approx(10.0)
    assert abs(tl.min_separation - 3.0) < 1e-9
    # own check: 3 m at t = 8 s, and more than 29 m while both fly
    pos = own_positions(tl, np.array([4.9, 5.0, 8.0]))
    d = np.hypot(*(pos[0] - pos[1]).T)
    assert d[0] > 29 and d[1] > 29 and abs(d[2] - 3.0) < 1e-9
    assert tl.feasible  # d_sep = 2
    # with d_sep = 5 the flight is infeasible, at the parked encounter
    sc5 = dataclasses.replace(sc, d_sep=5.0)
    tl5 = simulate(dataclasses.replace(p, scenario=sc5, vehicles=(fast, p.vehicles[1])))
    assert not tl5.feasible and "vehicles 0,1" in tl5.reason and "t = 8 s" in tl5.reason, tl5.reason


# ---------------------------------------------------------------------------
# Reasons name pop-ups as the scene does
# ---------------------------------------------------------------------------
def test_replan_reasons_name_popups():
    """Two known obstacles, a pop-up covering vehicle 1's goal: the reason
    names "pop-up obstacle 0", not "obstacle 2" (its index among the
    obstacles the vehicle knows)."""
    obs = (Circle((100.0, 0.0), 1.0), Circle((-100.0, 0.0), 1.0))
    sc = three_uavs(popups=(Circle((0.0, 400.0), 5.0),), obstacles=obs)
    tl = simulate(plan_swarm(sc))
    assert not tl.feasible
    fails = [e for e in tl.events if e.kind == "replan-failed"]
    assert fails and "pop-up obstacle 0" in fails[0].detail and "obstacle 2" not in fails[0].detail
    assert "pop-up obstacle 0" in tl.reason


# ---------------------------------------------------------------------------
# Legs, positions_at, reprs
# ---------------------------------------------------------------------------
def test_leg_is_a_public_frozen_dataclass():
    path = straight((0.0, 0.0), (0.0, 90.0))
    leg = Leg(path, 15.0, 2.0)
    assert _Leg is Leg
    assert leg.length == path.length and leg.t_end == pytest.approx(2.0 + 6.0)
    assert leg.s_at(1.0) == 0.0 and leg.s_at(4.0) == pytest.approx(30.0) and leg.s_at(100.0) == path.length
    assert isinstance(leg.s_at(4.0), float)
    assert np.allclose(leg.s_at(np.array([0.0, 3.0, 9.0])), [0.0, 15.0, path.length])
    with pytest.raises(dataclasses.FrozenInstanceError):
        leg.speed = 3.0  # type: ignore[misc]
    for bad in (0.0, -1.0, math.nan):
        with pytest.raises(InvalidInputError, match="speed"):
            Leg(path, bad, 0.0)
    with pytest.raises(TypeError, match="PHPath"):
        Leg(None, 1.0, 0.0)  # type: ignore[arg-type]
    assert len(repr(leg)) < 100


def test_positions_at_equals_position():
    sc = three_uavs(popups=(Circle((0.0, 250.0), 5.0),))
    p = plan_swarm(sc)
    tl = simulate(p, dt=0.5)
    assert len(tl.legs[1]) == 2  # vehicle 1 re-planned
    rng = np.random.default_rng(3)
    sw = tl.legs[1][1].t0
    ts = np.concatenate([rng.uniform(-2.0, p.arrival_time + 3.0, 150), [0.0, sw, sw - 1e-7, sw + 1e-7, p.arrival_time]])
    got = tl.positions_at(ts)
    assert got.shape == (sc.n, len(ts), 2)
    for i in range(sc.n):
        one = np.array([tl.position(i, float(t)) for t in ts])
        assert np.array_equal(one, got[i])
    assert tl.positions_at(3.0).shape == (sc.n, 1, 2)
    assert np.array_equal(tl.positions_at(tl.times), tl.positions)
    # and against our own kinematics, including before take-off and after arrival
    assert np.abs(own_positions(tl, ts) - got).max() < 1e-9
    assert np.allclose(got[:, ts < 0], np.array([s.position for s in sc.starts])[:, None], atol=1e-9)
    late = ts > p.arrival_time + 1e-6
    assert np.allclose(got[:, late], np.array([g.position for g in sc.goals])[:, None], atol=1e-6)
    ends = tl.positions_at([-math.inf, math.inf])
    assert np.allclose(ends[:, 0], [s.position for s in sc.starts]) and np.allclose(ends[:, 1], [g.position for g in sc.goals], atol=1e-6)
    for bad in ([[0.0, 1.0]], [math.nan]):
        with pytest.raises(InvalidInputError):
            tl.positions_at(bad)
    with pytest.raises(IndexError):
        tl.position(sc.n, 0.0)


def test_short_reprs():
    p = plan_swarm(six_uavs())
    tl = simulate(p)
    r = repr(p)
    assert len(r) < 200 and r.startswith("SwarmPlan(6 vehicles, feasible, arrival ") and "min separation" in r, r
    for v in p.vehicles:
        assert len(repr(v)) < 200 and repr(v).startswith(f"VehiclePlan(vehicle {v.index}, ")
    assert len(repr(tl)) < 200 and repr(tl).startswith("Timeline(6 vehicles, "), repr(tl)
    assert all(len(repr(e)) < 200 and repr(e).startswith("Event(") for e in tl.events)
    # long reasons are shortened
    bad = plan_swarm(_pair(12.0))
    assert not bad.feasible and len(repr(bad)) < 200 and "infeasible" in repr(bad)
    fail = simulate(plan_swarm(three_uavs(popups=(Circle((0.0, 400.0), 5.0),))))
    assert not fail.feasible and len(fail.reason) > 100
    assert len(repr(fail)) < 200 and "infeasible" in repr(fail)
    assert all(len(repr(e)) < 200 for e in fail.events)
    assert repr(Event(1.5, 2, "arrived", "")) == "Event(t = 1.5 s, vehicle 2, arrived)"
