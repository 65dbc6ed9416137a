"""phfast.swarm3's repairs on generated hard scenes, each repaired plan
checked independently (``swarm3_ref``): separation by dense re-sampling at
the common time base with refinement, simultaneous arrival to 1e-9, every
vehicle's bounds and clearance by dense sampling."""

from __future__ import annotations

import math

import pytest

from phfast import Pose3, Prism
from phfast.swarm3 import KINDS, plan_swarm3
from swarm3_ref import all_pairs_min, check_arrival, check_vehicle, dense_min

KAPPA, D_SAFE, D_SEP, SPEED, GAMMA = 0.2, 1.0, 5.0, 10.0, math.radians(25)


def _toward(a, b, z_a, z_b):
    h = math.atan2(b[1] - a[1], b[0] - a[0]) % (2 * math.pi)
    return Pose3(a[0], a[1], z_a, h, 0.0), Pose3(b[0], b[1], z_b, h, 0.0)


def _ring(n: int, r: float):
    return [(r * math.cos(2 * math.pi * k / n), r * math.sin(2 * math.pi * k / n)) for k in range(n)]


def _split(pairs):
    return [p[0] for p in pairs], [p[1] for p in pairs]


def head_on(c: float = 1.0):
    return [Pose3(0, 0, 20 * c, 0, 0), Pose3(60 * c, 0, 20 * c, math.pi, 0)], \
        [Pose3(60 * c, 0, 20 * c, 0, 0), Pose3(0, 0, 20 * c, math.pi, 0)]


def x_crossing():
    """Four vehicles from a 40 m circle to the opposite points: all through
    the centre at once."""
    pts = _ring(4, 40)
    return _split([_toward(pts[k], pts[(k + 2) % 4], 20, 20) for k in range(4)])


def converging():
    """Six vehicles from a 50 m wide front to a 2 x 3 grid of goals 8 m
    apart, assigned top to bottom so that the tracks cross."""
    goals = [(x, y) for y in (8, 0, -8) for x in (0, 8)]
    return _split([_toward((-80, -25 + 10 * k), goals[k], 20, 20) for k in range(6)])


def stacked_head_on():
    """One ground track, opposite directions, 1 m apart vertically."""
    return [Pose3(0, 0, 20, 0, 0), Pose3(60, 0, 21, math.pi, 0)], [Pose3(60, 0, 20, 0, 0), Pose3(0, 0, 21, math.pi, 0)]


def stacked_overtake():
    """One ground track, one direction, 1 m apart vertically: the faster
    (longer) vehicle overtakes the other halfway."""
    return [Pose3(0, 0, 20, 0, 0), Pose3(20, 0, 21, 0, 0)], [Pose3(100, 0, 20, 0, 0), Pose3(80, 0, 21, 0, 0)]


ROOF = Prism([(20, -30), (40, -30), (40, 30), (20, 30)], 24, 60)
FLOOR = Prism([(20, -30), (40, -30), (40, 30), (20, 30)], -10, 16)

SCENES = {
    "head-on": (head_on(), [], "altitude"),
    "x-crossing": (x_crossing(), [], "altitude"),
    "six-converging": (converging(), [], "altitude"),
    "stacked-head-on": (stacked_head_on(), [], "altitude"),
    "stacked-overtake": (stacked_overtake(), [], "altitude"),
    "under-a-roof": (head_on(), [ROOF], "altitude"),
    "tunnel": (head_on(), [ROOF, FLOOR], "detour"),
}


def _check_repaired(sp, starts, goals, obstacles, kappa=KAPPA, d_safe=D_SAFE, d_sep=D_SEP, speed=SPEED, gamma=GAMMA):
    assert sp.feasible and sp.separated and sp.reason is None, sp.reason
    assert sp.repairs and all(r.split(":")[0] in KINDS for r in sp.repairs)
    ref, pair = all_pairs_min(sp)
    assert ref >= d_sep, (ref, pair)
    assert d_sep <= sp.separation_bound <= ref + 1e-6 * max(1.0, d_sep)
    check_arrival(sp, speed)
    for r, s, g in zip(sp.results, starts, goals):
        assert r.feasible
        check_vehicle(r, s, g, obstacles, kappa, d_safe, gamma_max=gamma)


@pytest.mark.parametrize("name", list(SCENES))
def test_hard_scene_is_repaired_and_checked_independently(name):
    (starts, goals), obstacles, kind = SCENES[name]
    bare = plan_swarm3(starts, goals, obstacles, KAPPA, D_SAFE, D_SEP, SPEED, gamma_max=GAMMA, repair_rounds=0)
    assert not bare.separated and bare.repairs == () and "no repair tried" in bare.reason
    assert all_pairs_min(bare)[0] < D_SEP  # the independent check sees the conflict of the unrepaired plan
    sp = plan_swarm3(starts, goals, obstacles, KAPPA, D_SAFE, D_SEP, SPEED, gamma_max=GAMMA)
    _check_repaired(sp, starts, goals, obstacles)
    assert sp.repairs[0].startswith(kind + ":")


def test_roof_forbids_the_climb_so_the_repair_goes_below():
    starts, goals = head_on()
    free = plan_swarm3(starts, goals, [], KAPPA, D_SAFE, D_SEP, SPEED, gamma_max=GAMMA)
    roofed = plan_swarm3(starts, goals, [ROOF], KAPPA, D_SAFE, D_SEP, SPEED, gamma_max=GAMMA)
    assert "above" in free.repairs[0] and "below" in roofed.repairs[0]
    top = max(float(s.control_points[:, 2].max()) for r in roofed.results for s in r.path.segments)
    assert top < ROOF.z_min - D_SAFE  # the convex hull of every segment stays under the roof


def test_tunnel_needs_a_lateral_detour():
    starts, goals = head_on()
    sp = plan_swarm3(starts, goals, [ROOF, FLOOR], KAPPA, D_SAFE, D_SEP, SPEED, gamma_max=GAMMA)
    assert [r.split(":")[0] for r in sp.repairs] == ["detour"]
    moved = [r for r in sp.results if r.method == "detour"]
    assert len(moved) == 1
    lateral = max(float(abs(s.control_points[:, 1]).max()) for s in moved[0].path.segments)
    assert lateral > D_SEP / 2


@pytest.mark.parametrize("c", [0.01, 1e4])
def test_head_on_at_extreme_scales(c):
    starts, goals = head_on(c)
    sp = plan_swarm3(starts, goals, [], KAPPA / c, D_SAFE * c, D_SEP * c, SPEED, gamma_max=GAMMA)
    _check_repaired(sp, starts, goals, [], KAPPA / c, D_SAFE * c, D_SEP * c)


@pytest.mark.parametrize("length, gamma_deg, kind", [(60, 12, "altitude"), (60, 8, "detour"), (30, 12, "detour")])
def test_climb_bound_decides_between_altitude_and_detour(length, gamma_deg, kind):
    # A swap with kappa_max 0.1 and d_sep 3: the altitude waypoint needs a
    # climb of 3.75 m; at 8 deg (or on 30 m) it does not fit, the detour does.
    starts = [Pose3(0, 0, 20, 0, 0), Pose3(length, 0, 20, math.pi, 0)]
    goals = [Pose3(length, 0, 20, 0, 0), Pose3(0, 0, 20, math.pi, 0)]
    gamma = math.radians(gamma_deg)
    sp = plan_swarm3(starts, goals, [], 0.1, D_SAFE, 3.0, SPEED, gamma_max=gamma)
    assert [r.split(":")[0] for r in sp.repairs] == [kind]
    _check_repaired(sp, starts, goals, [], 0.1, D_SAFE, 3.0, gamma=gamma)
    if kind == "altitude":
        assert max(r.max_climb_angle for r in sp.results) > 0.5 * gamma


def test_goals_closer_than_d_sep_is_reported_not_raised():
    starts = [Pose3(0, 0, 20, 0, 0), Pose3(0, 30, 20, 0, 0)]
    goals = [Pose3(60, 12, 20, 0, 0), Pose3(60, 16, 20, 0, 0)]
    sp = plan_swarm3(starts, goals, [], KAPPA, D_SAFE, 6.0, SPEED, gamma_max=GAMMA)
    assert not sp.feasible and not sp.separated and sp.closest == (0, 1) and sp.repairs == ()
    assert "vehicles 0 and 1" in sp.reason and "goals are 4 m apart" in sp.reason
    assert sp.separation_bound <= dense_min(sp, 0, 1) + 1e-6 <= 4.0 + 2e-6


def test_unrepairable_conflict_names_the_pair_and_the_shortfall():
    # Six vehicles through one point 7 m before their goals, gamma_max 25 deg:
    # no altitude change, detour or reshape fits; the report is honest.
    s, g = _ring(6, 60), _ring(6, 7)
    starts, goals = _split([_toward(s[k], g[(k + 3) % 6], 20, 20) for k in range(6)])
    sp = plan_swarm3(starts, goals, [], KAPPA, D_SAFE, D_SEP, SPEED, gamma_max=GAMMA)
    assert not sp.feasible and not sp.separated
    i, j = sp.closest
    assert f"vehicles {i} and {j} come within" in sp.reason and "no repair helps" in sp.reason
    assert f"{D_SEP - sp.separation_bound:.6g} m short" in sp.reason
    ref = dense_min(sp, i, j)
    assert sp.separation_bound <= ref + 1e-6 <= sp.min_separation + 2e-6
    check_arrival(sp, SPEED)


def test_round_limit_is_reported():
    starts, goals = x_crossing()
    sp = plan_swarm3(starts, goals, [], KAPPA, D_SAFE, D_SEP, SPEED, gamma_max=GAMMA, repair_rounds=1)
    assert len(sp.repairs) == 1 and not sp.feasible and "round limit (1 repairs)" in sp.reason


@pytest.mark.parametrize("value, exc", [(-1, ValueError), (1.5, TypeError), ("3", TypeError)])
def test_repair_rounds_is_validated(value, exc):
    starts, goals = head_on()
    with pytest.raises(exc, match="repair_rounds"):
        plan_swarm3(starts, goals, d_sep=1.0, repair_rounds=value)


def test_reshape_candidates_obey_every_bound():
    # The reshape (the last repair kind) offers only paths re-checked
    # exactly; each is checked here independently, on a three-segment path.
    from phfast.swarm3.fleet import Fleet
    from phfast.swarm3.plan import _scene
    from phfast.swarm3.repair import RESHAPES, _reshape

    starts, goals = x_crossing()
    sp = plan_swarm3(starts, goals, [], KAPPA, D_SAFE, D_SEP, SPEED, gamma_max=GAMMA)
    sc = _scene(starts, goals, [], KAPPA, D_SAFE, D_SEP, SPEED, None, GAMMA)
    fleet = Fleet.of(sp.results, SPEED, D_SEP)
    k = max(range(4), key=lambda i: len(sp.results[i].path.segments))
    assert len(sp.results[k].path.segments) >= 2
    cands = list(_reshape(sc, fleet, k))
    assert 0 < len(cands) <= len(RESHAPES)
    for _, res, _ in cands:
        assert res.feasible and res.method == "reshape"
        check_vehicle(res, starts[k], goals[k], [], KAPPA, D_SAFE, gamma_max=GAMMA)
