"""The swarm: formation, cooperative planning (plan_swarm), flight simulation
with pop-up re-planning (simulate), moving obstacles, input validation.

Every plan that says it is feasible is re-verified here INDEPENDENTLY of
phfast's separation / clearance / curvature / length routines:

* positions by dense time sampling (``DT`` = 0.01 s): vehicle i is at
  ``path.point_at_length(min(speed * t, length))`` (for a flown Timeline, on
  the leg it flies at t, from the leg's own start time);
* pairwise distances and obstacle clearances from those positions with our
  own numpy geometry (point-to-circle, point-to-polygon with even-odd
  inside test; rounded shapes as an offset; shapely as a cross-check);
* curvature by 7-point central finite differences of points we evaluate
  ourselves from each segment's control points (Bernstein sum, conftest),
  on a parameter grid that runs 3 steps past both ends of the segment;
* lengths by 5-point Gauss-Legendre quadrature of |w(t)|^2 (exact for the
  quartic speed of a PH quintic), end poses and G1 joins from the control
  points.

Tolerances. A sample is an exact position at an exact time, so a sampled
distance below ``d_sep`` (or a clearance below ``d_safe``) is a proven
violation; we require every sample to be at least the bound (minus 1e-9 m of
rounding). Between two samples the true distance can dip below the sampled
one by at most the relative displacement in half a step, so the continuous
minimum is then >= bound - ``(v_i + v_j) * DT / 2`` for a pair (``v * DT/2``
for an obstacle; plus the obstacle's own speed for a moving one): that is the
stated sampling tolerance, and also how far the library's certified minima
may lie below our sampled minima.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from conftest import angle_diff, assert_g2_joins, end_curvature_from_cps, ref_bezier, ref_cps_of, ref_w

from phfast import (
    Circle,
    InvalidInputError,
    MovingObstacle,
    PHPath,
    Polygon,
    Pose,
    Rectangle,
    SwarmPlan,
    SwarmScenario,
    Timeline,
    formation,
    plan_swarm,
    simulate,
)

try:  # optional cross-check of our own polygon distance
    import shapely
except ImportError:  # pragma: no cover
    shapely = None

DT = 0.01  # s, dense sampling step of our own checks
ROUND = 1e-9  # m, rounding slack on sampled distances
G1_TOL = 1e-9  # m and rad, at re-plan switch points and segment joins
ARRIVAL_REL = 1e-9  # relative, equal arrival times
KAPPA_REL = 1e-6  # relative slack on the finite-difference curvature
FD_STEPS = 4000  # parameter steps per segment of the curvature stencil


# ---------------------------------------------------------------------------
# Independent geometry
# ---------------------------------------------------------------------------
def _seg_dist(pts: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    t = np.clip(((pts - a) @ ab) / (ab @ ab), 0.0, 1.0)
    return np.hypot(*(pts - (a + t[:, None] * ab)).T)


def _inside(pts: np.ndarray, verts: np.ndarray) -> np.ndarray:
    """Even-odd point-in-polygon test."""
    x, y = pts[:, 0], pts[:, 1]
    out = np.zeros(len(pts), bool)
    for (x1, y1), (x2, y2) in zip(verts, np.roll(verts, -1, axis=0)):
        crosses = (y1 > y) != (y2 > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            xi = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
        out ^= crosses & (x < xi)
    return out


def rect_corners(center, width, height, angle) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    local = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], float) * [width / 2, height / 2]
    return np.asarray(center, float) + local @ np.array([[c, s], [-s, c]])


def polygon_of(ob) -> tuple[np.ndarray, float]:
    """(vertices, rounding) from the obstacle's defining data."""
    if isinstance(ob, Rectangle):
        return rect_corners(ob.center, ob.width, ob.height, ob.angle), ob.rounding
    return np.asarray(ob.vertices, float), ob.rounding


def signed_distance(ob, pts) -> np.ndarray:
    """Our own distance (m) from points ``(M, 2)`` to an obstacle, negative
    inside."""
    pts = np.atleast_2d(np.asarray(pts, float))
    if isinstance(ob, Circle):
        return np.hypot(*(pts - np.asarray(ob.center)).T) - ob.radius
    verts, rounding = polygon_of(ob)
    d = np.min([_seg_dist(pts, a, b) for a, b in zip(verts, np.roll(verts, -1, axis=0))], axis=0)
    return np.where(_inside(pts, verts), -d, d) - rounding


def test_own_distance_matches_shapely():
    if shapely is None:
        pytest.skip("shapely not installed")
    rng = np.random.default_rng(5)
    pts = rng.uniform(-20, 20, (400, 2))
    shapes = [
        Rectangle((1, 2), 8, 3, 0.4),
        Rectangle((-3, 0), 5, 2, -1.1, rounding=1.5),
        Polygon([(0, 0), (10, 0), (10, 8), (5, 3), (0, 8)]),
    ]
    for ob in shapes:
        verts, rounding = polygon_of(ob)
        sh = shapely.Polygon(verts).buffer(rounding, 256) if rounding else shapely.Polygon(verts)
        ref = shapely.distance(sh, shapely.points(pts))
        ours = np.maximum(signed_distance(ob, pts), 0.0)
        assert np.abs(ours - ref).max() < (2e-3 if rounding else 1e-9)
        # and phfast's own distance agrees with ours (a sanity check of the shape data)
        lib = np.array([ob.distance_to(p) for p in pts])
        assert np.abs(ours - lib).max() < 1e-9


def own_length(path: PHPath) -> float:
    """Sum over segments of the integral of |w(t)|^2 (5-point Gauss-Legendre,
    exact for the quartic)."""
    x, wts = np.polynomial.legendre.leggauss(5)
    t, wts = (x + 1) / 2, wts / 2
    return float(sum((np.abs(ref_w(q.w, t)) ** 2 * wts).sum() for q in path.segments))


def own_max_curvature(path: PHPath) -> float:
    """max |kappa| by 7-point finite differences of our own Bezier points, on
    each segment's parameter grid extended 3 steps past both ends."""
    h = 1.0 / FD_STEPS
    t = np.arange(-3, FD_STEPS + 4) * h
    best = 0.0
    for q in path.segments:
        z = ref_bezier(ref_cps_of(q), t)
        f = lambda k: z[3 + k : len(z) - 3 + k]  # noqa: E731 (shifted views)
        d1 = (-f(-3) + 9 * f(-2) - 45 * f(-1) + 45 * f(1) - 9 * f(2) + f(3)) / (60 * h)
        d2 = (2 * f(-3) - 27 * f(-2) + 270 * f(-1) - 490 * f(0) + 270 * f(1) - 27 * f(2) + 2 * f(3)) / (180 * h * h)
        kappa = np.abs((np.conj(d1) * d2).imag) / np.abs(d1) ** 3
        best = max(best, float(kappa.max()))
    return best


def cps_of(path: PHPath) -> list[np.ndarray]:
    return [ref_cps_of(q) for q in path.segments]


def start_pose_of(path: PHPath) -> tuple[complex, float]:
    c = cps_of(path)[0]
    return c[0], math.atan2((c[1] - c[0]).imag, (c[1] - c[0]).real)


def end_pose_of(path: PHPath) -> tuple[complex, float]:
    c = cps_of(path)[-1]
    return c[5], math.atan2((c[5] - c[4]).imag, (c[5] - c[4]).real)


def assert_g1_path(path: PHPath, start: Pose, goal: Pose, scale: float) -> None:
    """End poses and G1 joins from our own control points."""
    p, h = start_pose_of(path)
    assert abs(p - complex(start.x, start.y)) <= G1_TOL * scale
    assert angle_diff(h, start.heading) <= G1_TOL
    p, h = end_pose_of(path)
    assert abs(p - complex(goal.x, goal.y)) <= G1_TOL * scale
    assert angle_diff(h, goal.heading) <= G1_TOL
    cps = cps_of(path)
    for a, b in zip(cps, cps[1:]):
        assert abs(a[5] - b[0]) <= G1_TOL * scale
        ta, tb = a[5] - a[4], b[1] - b[0]
        assert angle_diff(math.atan2(ta.imag, ta.real), math.atan2(tb.imag, tb.real)) <= G1_TOL


# ---------------------------------------------------------------------------
# Dense time sampling
# ---------------------------------------------------------------------------
def sample_times(T: float) -> np.ndarray:
    t = np.arange(0.0, T, DT)
    return np.append(t, T)


def plan_positions(plan: SwarmPlan, times: np.ndarray) -> np.ndarray:
    """(n, M, 2): vehicle i at point_at_length(min(speed * t, length))."""
    return np.stack(
        [v.path.point_at_length(np.minimum(v.speed * times, v.path.length)) for v in plan.vehicles]
    )


def leg_positions(legs, times: np.ndarray) -> np.ndarray:
    """(M, 2): on each leg from its own start time t0 until the next leg's."""
    out = np.full((len(times), 2), np.nan)
    for k, leg in enumerate(legs):
        t_next = legs[k + 1].t0 if k + 1 < len(legs) else math.inf
        m = (times < t_next) if k == 0 else (times >= leg.t0) & (times < t_next)
        s = np.clip((times[m] - leg.t0) * leg.speed, 0.0, leg.path.length)
        out[m] = leg.path.point_at_length(s)
    assert not np.isnan(out).any()
    return out


def flown_positions(tl: Timeline, times: np.ndarray) -> np.ndarray:
    return np.stack([leg_positions(legs, times) for legs in tl.legs])


def pairwise_min(pos: np.ndarray) -> np.ndarray:
    """(n, n) minimum over the samples of the distance between vehicles."""
    n = len(pos)
    out = np.full((n, n), np.inf)
    for i in range(n):
        for j in range(i + 1, n):
            out[i, j] = out[j, i] = np.hypot(*(pos[i] - pos[j]).T).min()
    return out


def assert_separation(pos: np.ndarray, speeds, d_sep: float) -> np.ndarray:
    sep = pairwise_min(pos)
    n = len(pos)
    for i in range(n):
        for j in range(i + 1, n):
            # a sample below d_sep is a proven violation; passing this, the
            # continuous minimum is >= d_sep - (v_i + v_j) * DT / 2
            assert sep[i, j] >= d_sep - ROUND, f"vehicles {i},{j}: {sep[i, j]} m < d_sep {d_sep} m"
    return sep


def assert_clearance(pos: np.ndarray, obstacles, d_safe: float) -> float:
    worst = math.inf
    for ob in obstacles:
        for i in range(len(pos)):
            d = float(signed_distance(ob, pos[i]).min())
            assert d >= d_safe - ROUND, f"vehicle {i}: clearance {d} m < d_safe {d_safe} m from {ob}"
            worst = min(worst, d)
    return worst


def own_moving_offset(m: MovingObstacle, t: float) -> tuple[float, float]:
    """Translation of a moving obstacle at time t, from its definition."""
    if m.velocity is not None:
        return (m.velocity[0] * t, m.velocity[1] * t)
    ts = [w[0] for w in m.waypoints]
    xs = [w[1][0] for w in m.waypoints]
    ys = [w[1][1] for w in m.waypoints]
    c = m.shape.center
    return (float(np.interp(t, ts, xs)) - c[0], float(np.interp(t, ts, ys)) - c[1])


def moving_clearances(pos: np.ndarray, times: np.ndarray, m: MovingObstacle) -> np.ndarray:
    """(n, M): distance of each vehicle to the obstacle where MovingObstacle.at(t)
    puts it (checked against our own interpolation of its trajectory)."""
    out = np.empty(pos.shape[:2])
    c0 = np.asarray(m.shape.center, float)
    for k, t in enumerate(times):
        o = m.at(float(t))
        dx, dy = own_moving_offset(m, float(t))
        assert np.allclose(np.asarray(o.center) - c0, (dx, dy), atol=1e-9)
        out[:, k] = signed_distance(o, pos[:, k, :])
    return out


def verify_plan(plan: SwarmPlan) -> dict:
    """All the independent checks of a feasible plan; returns our metrics."""
    sc = plan.scenario
    assert plan.feasible and plan.reason is None
    assert len(plan.vehicles) == sc.n
    T = plan.arrival_time
    assert math.isfinite(T) and T > 0
    scale = max(1.0, *(abs(c) for p in sc.starts + sc.goals for c in (p.x, p.y)))
    lengths = []
    for i, v in enumerate(plan.vehicles):
        assert v.index == i
        assert_g1_path(v.path, sc.starts[i], sc.goals[i], scale)
        # G2 joins (the swarm's continuity), reshapes included
        assert_g2_joins(v.path, max(own_max_curvature(v.path), 1.0 / v.path.length))
        L = own_length(v.path)
        assert abs(L - v.path.length) <= 1e-12 * L
        lengths.append(L)
        # equal arrival times: length / speed, within 1e-9 relative
        assert abs(L / v.speed - T) <= ARRIVAL_REL * T, (i, L / v.speed, T)
        assert sc.v_min <= v.speed <= sc.v_max
        if sc.kappa_max is not None:
            k = own_max_curvature(v.path)
            assert k <= sc.kappa_max * (1 + KAPPA_REL), (i, k, sc.kappa_max)
            assert abs(k - v.max_curvature) <= KAPPA_REL * max(k, 1e-3)
    times = sample_times(T)
    pos = plan_positions(plan, times)
    assert np.allclose(pos[:, -1], [(g.x, g.y) for g in sc.goals], atol=1e-9 * scale)
    speeds = [v.speed for v in plan.vehicles]
    sep = assert_separation(pos, speeds, sc.d_sep)
    if sc.n > 1:
        # the certified matrix: never above what we sampled, at most the
        # sampling tolerance below it
        for i in range(sc.n):
            for j in range(i + 1, sc.n):
                tol = (speeds[i] + speeds[j]) * DT / 2
                assert plan.separations[i, j] <= sep[i, j] + 1e-6, (i, j)
                if plan.separations[i, j] <= 2 * sc.d_sep:  # certified below the broad phase's cutoff
                    assert plan.separations[i, j] >= sep[i, j] - tol - 1e-6, (i, j)
                else:  # a lower bound: the pair never comes within the cutoff
                    assert sep[i, j] >= 2 * sc.d_sep - tol
    clear = assert_clearance(pos, sc.obstacles, sc.d_safe)
    for i, v in enumerate(plan.vehicles):
        if sc.obstacles:
            mine = min(float(signed_distance(o, pos[i]).min()) for o in sc.obstacles)
            assert v.min_clearance <= mine + 1e-6  # known obstacles include the static ones
    for m in sc.moving:
        mc = moving_clearances(pos, times, m)
        assert mc.min() >= sc.d_safe - ROUND, f"moving obstacle: {mc.min()} m < d_safe"
    return {"times": times, "pos": pos, "sep": sep, "clear": clear, "lengths": lengths}


def test_checker_is_not_vacuous():
    """verify_plan rejects plans that break each property."""
    good = plan_swarm(straight_three())
    verify_plan(good)
    # separation: 10 m apart with d_sep = 12 (the plan's own verdict overridden)
    bad = plan_swarm(_d_sep_above_spacing())
    with pytest.raises(AssertionError, match="d_sep"):
        verify_plan(dataclasses.replace(bad, feasible=True, reason=None, arrival_time=300.0 / 12.0))
    # clearance: an obstacle on vehicle 1's line that the plan never saw
    sc = dataclasses.replace(good.scenario, obstacles=(Circle((0.5, 200), 3),))
    with pytest.raises(AssertionError, match="clearance"):
        verify_plan(dataclasses.replace(good, scenario=sc))
    # moving obstacle
    m = MovingObstacle(Circle((0, 100), 2), velocity=(0.0, 0.0))
    sc = dataclasses.replace(good.scenario, moving=(m,))
    with pytest.raises(AssertionError, match="moving"):
        verify_plan(dataclasses.replace(good, scenario=sc))
    # curvature: a curved plan against a bound below its curvature
    curved = plan_swarm(curved_three())
    k = max(v.max_curvature for v in curved.vehicles)
    sc = dataclasses.replace(curved.scenario, kappa_max=0.9 * k)
    with pytest.raises(AssertionError):
        verify_plan(dataclasses.replace(curved, scenario=sc))
    # arrival: one vehicle 1e-6 faster
    vs = list(good.vehicles)
    vs[0] = dataclasses.replace(vs[0], speed=vs[0].speed * (1 + 1e-6))
    with pytest.raises(AssertionError):
        verify_plan(dataclasses.replace(good, vehicles=tuple(vs)))


# ---------------------------------------------------------------------------
# Scenarios
# ---------------------------------------------------------------------------
KW = dict(speed=12.0, v_min=6.0, v_max=20.0, kappa_max=0.05, d_safe=2.0, d_sep=5.0)


def four_uavs() -> SwarmScenario:
    """4 UAVs in line abreast (x = 60, 20, -20, -60) flying 400 m north; a
    circle on vehicle 0's line, a rounded rotated rectangle on vehicle 2's, a
    triangle beside vehicle 3's (clear of it)."""
    st, go = formation((0, 0), (0, 400), 4, 40.0)
    x = [s.x for s in st]
    obs = (
        Circle((x[0], 150), 5),
        Rectangle((x[2] + 2, 260), 8, 6, 0.3, rounding=0.5),
        Polygon([(x[3] - 30, 80), (x[3] - 12, 90), (x[3] - 25, 110)]),
    )
    return SwarmScenario(st, go, obstacles=obs, name="four", **KW)


def curved_three(obstacles=(), popups=(), **kw) -> SwarmScenario:
    """3 UAVs at x = -40, 0, 40: the outer ones fly arcs bulging outwards
    (headings 45 degrees off north at both ends), the middle one straight."""
    r = math.radians
    st = (Pose(-40, 0, r(135)), Pose(0, 0, r(90)), Pose(40, 0, r(45)))
    go = (Pose(-40, 400, r(45)), Pose(0, 400, r(90)), Pose(40, 400, r(135)))
    args = {**KW, **kw}
    return SwarmScenario(st, go, obstacles=tuple(obstacles), popups=tuple(popups), **args)


def straight_three(**kw) -> SwarmScenario:
    """3 UAVs flying straight north, 40 m apart (x = 40, 0, -40)."""
    st, go = formation((0, 0), (0, 400), 3, 40.0)
    return SwarmScenario(st, go, **{**KW, **kw})


# ---------------------------------------------------------------------------
# formation()
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("n", [1, 2, 4, 5])
def test_formation_line_abreast(n):
    base, target, spacing, arr = (10.0, 20.0), (110.0, 220.0), 8.0, 5.0
    starts, goals = formation(base, target, n, spacing, arrival_spacing=arr)
    assert len(starts) == len(goals) == n
    h = math.atan2(200.0, 100.0)
    normal = np.array([-math.sin(h), math.cos(h)])
    for i, (s, g) in enumerate(zip(starts, goals)):
        assert isinstance(s, Pose) and isinstance(g, Pose)
        assert angle_diff(s.heading, h) < 1e-12 and angle_diff(g.heading, h) < 1e-12
        o = i - (n - 1) / 2
        assert np.allclose(s.position, np.array(base) + o * spacing * normal, atol=1e-12)
        assert np.allclose(g.position, np.array(target) + o * arr * normal, atol=1e-12)
    sp = np.array([s.position for s in starts])
    gp = np.array([g.position for g in goals])
    assert np.allclose(sp.mean(axis=0), base) and np.allclose(gp.mean(axis=0), target)
    if n > 1:
        assert np.allclose(np.hypot(*np.diff(sp, axis=0).T), spacing)
        assert np.allclose(np.hypot(*np.diff(gp, axis=0).T), arr)
        # the line is perpendicular to base -> target
        d = np.array(target) - np.array(base)
        assert abs((sp[-1] - sp[0]) @ d) < 1e-9 and abs((gp[-1] - gp[0]) @ d) < 1e-9


def test_formation_default_arrival_spacing_and_bad_n():
    s, g = formation((0, 0), (0, 100), 3, 7.5)
    assert np.allclose(np.hypot(*np.diff([p.position for p in g], axis=0).T), 7.5)
    assert np.allclose([p.x for p in s], [p.x for p in g])
    with pytest.raises(InvalidInputError, match="0"):
        formation((0, 0), (0, 100), 0, 5.0)


def test_formation_refuses_non_integer_n():
    with pytest.raises((TypeError, InvalidInputError), match="2.5"):
        formation((0, 0), (0, 100), 2.5, 5.0)


def test_formation_refuses_coincident_base_and_target():
    with pytest.raises(InvalidInputError, match="0"):
        formation((0, 0), (0, 0), 3, 5.0)


# ---------------------------------------------------------------------------
# Offline plans
# ---------------------------------------------------------------------------
def test_feasible_four_uavs_with_obstacles_verified():
    sc = four_uavs()
    p = plan_swarm(sc)
    assert p.feasible, p.reason
    m = verify_plan(p)
    # the obstacles are really on the way: the straight flights hit them
    for i, ob in ((0, sc.obstacles[0]), (2, sc.obstacles[1])):
        line = np.column_stack([np.full(401, sc.starts[i].x), np.linspace(0, 400, 401)])
        assert signed_distance(ob, line).min() < 0
    assert m["lengths"][0] > 400 + 1e-3 and m["lengths"][2] > 400 + 1e-3
    # metrics reported by the plan agree with ours
    assert abs(p.min_separation - m["sep"].min()) <= (2 * sc.v_max) * DT / 2 + 1e-6
    s = p.summary()
    assert s["feasible"] is True and s["reason"] is None
    assert len(s["lengths_m"]) == 4 and s["arrival_time_s"] == p.arrival_time


def test_single_vehicle_and_no_obstacles():
    st, go = formation((0, 0), (50, 300), 1, 10.0)
    p = plan_swarm(SwarmScenario(st, go, **KW))
    assert p.feasible and p.min_separation == math.inf
    m = verify_plan(p)
    assert abs(m["lengths"][0] - math.hypot(50, 300)) < 1e-9


def test_lengthening_when_an_obstacle_is_on_one_vehicles_way():
    """A circle on the middle vehicle's straight line: it detours. With
    arrival="length" (the paper's framework) every vehicle either flies the
    longest length at the cruise speed, or (a path its magnitudes cannot
    lengthen) keeps its length at a lower speed, with a repair saying so;
    the arrival times are equal to 1e-9 relative (verify_plan)."""
    ob = Circle((0, 200), 6)
    sc = curved_three([ob], arrival="length")
    free = plan_swarm(curved_three())
    assert free.feasible
    p = plan_swarm(sc)
    assert p.feasible, p.reason
    m = verify_plan(p)
    L = np.array(m["lengths"])
    # the middle vehicle detours (the straight line would cross the circle)
    line = np.column_stack([np.zeros(401), np.linspace(0, 400, 401)])
    assert signed_distance(ob, line).min() < 0
    assert L[1] > 400 + 1e-3
    for i, v in enumerate(p.vehicles):
        if abs(L[i] - L.max()) <= 1e-9 * L.max():
            assert v.speed == sc.speed
        else:
            assert v.speed < sc.speed
            assert any(r.startswith(f"vehicle {i}: length kept") for r in p.repairs), p.repairs
    assert abs(p.arrival_time - L.max() / sc.speed) <= 1e-9 * p.arrival_time


def test_straight_paths_get_speed_instead_of_length():
    """Straight flights cannot be lengthened by tangent magnitudes: a detour of
    one vehicle slows the others instead, with the common arrival time kept
    (arrival="length"; "auto" gives every vehicle its own speed anyway)."""
    sc = straight_three(obstacles=(Circle((0, 200), 6),), arrival="length")
    p = plan_swarm(sc)
    assert p.feasible, p.reason
    verify_plan(p)
    for i in (0, 2):
        assert p.vehicles[i].speed < sc.speed
        assert abs(own_length(p.vehicles[i].path) - 400.0) < 1e-9
        assert any(f"vehicle {i}" in r and "speed" in r for r in p.repairs)


def _goal_inside_obstacle():
    st, go = formation((0, 0), (0, 400), 3, 40.0)
    return SwarmScenario(st, go, obstacles=(Circle((go[2].x, go[2].y), 8),), **KW)


def _speed_bounds_too_tight():
    # the middle vehicle's detour is longer than 400 m; with speeds in
    # [11.999, 12.001] no common arrival time exists for a 400 m straight
    # flight and the detour
    return straight_three(obstacles=(Circle((0, 200), 6),), v_min=11.999, v_max=12.001)


def _d_sep_above_spacing():
    st, go = formation((0, 0), (0, 300), 3, 10.0)
    return SwarmScenario(st, go, **{**KW, "d_sep": 12.0})


@pytest.mark.parametrize(
    "make, words",
    [
        (_goal_inside_obstacle, ["vehicle 2"]),
        (_speed_bounds_too_tight, ["arrival time", "v_min"]),
        (_d_sep_above_spacing, ["separation", "d_sep"]),
    ],
    ids=["goal-in-obstacle", "speed-bounds", "d_sep-above-spacing"],
)
def test_no_cooperative_plan_is_reported_not_raised(make, words):
    sc = make()
    p = plan_swarm(sc)
    assert isinstance(p, SwarmPlan)
    assert p.feasible is False
    assert isinstance(p.reason, str) and p.reason
    for w in words:
        assert w in p.reason, p.reason
    assert len(p.vehicles) == sc.n  # every vehicle is listed, also without a path of its own
    p.summary()  # usable
    with pytest.raises(InvalidInputError, match="infeasible"):
        simulate(p)


def test_d_sep_above_spacing_is_really_infeasible():
    """Our own check that the straight parallel flights are 10 m apart."""
    sc = _d_sep_above_spacing()
    p = plan_swarm(sc)
    T = 300.0 / sc.speed
    times = sample_times(T)
    pos = np.stack([np.column_stack([np.full_like(times, s.x), s.y + sc.speed * times]) for s in sc.starts])
    assert pairwise_min(pos).min() == pytest.approx(10.0)
    assert not p.feasible


# ---------------------------------------------------------------------------
# Flight simulation with pop-up obstacles
# ---------------------------------------------------------------------------
def popup_scenarios():
    yield "straight", straight_three(popups=(Circle((0, 250), 5),), sensor_range=30.0), 1
    four = four_uavs()
    x = [s.x for s in four.starts]
    yield (
        "four+obstacles",
        SwarmScenario(
            four.starts, four.goals, obstacles=four.obstacles,
            popups=(Rectangle((x[1], 320), 6, 4, 0.2),), sensor_range=35.0, **KW,
        ),
        1,
    )
    yield "curved", curved_three(popups=(Circle((0, 300), 4),), sensor_range=30.0), 1


#: Re-plan switches seen by verify_flight: G2 (curvature held) and G1 (stepped).
FLIGHT_SWITCHES = {"G1": 0, "G2": 0}


def verify_flight(p: SwarmPlan, tl: Timeline) -> dict:
    """All the independent checks of a flown Timeline."""
    sc = p.scenario
    assert tl.feasible, tl.reason
    assert not [e for e in tl.events if e.kind == "replan-failed"]
    replans = [e for e in tl.events if e.kind == "replanned"]
    for i, legs in enumerate(tl.legs):
        mine = [e for e in replans if e.vehicle == i]
        assert len(legs) == 1 + len(mine)
        if not mine:
            # only re-planning vehicles change: this one flies its plan
            assert legs[0].t0 == 0.0 and legs[0].speed == p.vehicles[i].speed
            assert len(legs[0].path.segments) == len(p.vehicles[i].path.segments)
            for a, b in zip(legs[0].path.segments, p.vehicles[i].path.segments):
                assert np.array_equal(a.control_points, b.control_points)
            continue
        # the first leg is the planned path flown up to the first switch
        first = legs[0]
        assert first.t0 == 0.0 and first.speed == p.vehicles[i].speed
        ss = np.linspace(0, first.path.length, 50)
        assert np.abs(first.path.point_at_length(ss) - p.vehicles[i].path.point_at_length(ss)).max() < 1e-9
        assert abs(first.path.length - first.speed * mine[0].time) <= 1e-9 * first.path.length
        for (old, new), ev in zip(zip(legs, legs[1:]), mine):
            # G1 at the switch: same position and heading (own control points),
            # same time, at the detection event
            assert abs(new.t0 - ev.time) <= 1e-9
            assert abs(old.t0 + own_length(old.path) / old.speed - new.t0) <= 1e-9
            p_old, h_old = end_pose_of(old.path)
            p_new, h_new = start_pose_of(new.path)
            assert abs(p_old - p_new) <= G1_TOL, (i, abs(p_old - p_new))
            assert angle_diff(h_old, h_new) <= G1_TOL, (i, angle_diff(h_old, h_new))
            assert np.allclose(ev.position, (p_new.real, p_new.imag), atol=1e-9)
            # G2 at the switch (own control points): the new leg starts with
            # the curvature flown, unless the event says it steps (no path held it)
            k_old = end_curvature_from_cps(ref_cps_of(old.path.segments[-1]), 1)
            k_new = end_curvature_from_cps(ref_cps_of(new.path.segments[0]), 0)
            kscale = max(sc.kappa_max or 0.0, own_max_curvature(new.path), 1.0 / new.path.length)
            if "steps by" in ev.detail:
                FLIGHT_SWITCHES["G1"] += 1
                assert abs(k_new - k_old) > 1e-9 * kscale
            else:
                FLIGHT_SWITCHES["G2"] += 1
                assert abs(k_new - k_old) <= 1e-9 * kscale, (i, k_old, k_new)
            assert any(e.kind == "detected" and e.vehicle == i and e.time == pytest.approx(ev.time, abs=1e-12) for e in tl.events)
        for k, leg in enumerate(legs[1:]):
            # each new leg: G1 inside, ends at the goal, in bounds, curvature
            end = Pose(*sc.goals[i]) if k == len(legs) - 2 else Pose(*legs[k + 2].path.start)
            p0, h0 = start_pose_of(leg.path)
            assert_g1_path(leg.path, Pose(p0.real, p0.imag, h0), end, 400.0)
            assert_g2_joins(leg.path, max(own_max_curvature(leg.path), 1.0 / leg.path.length))
            assert sc.v_min <= leg.speed <= sc.v_max
            if sc.kappa_max is not None:
                assert own_max_curvature(leg.path) <= sc.kappa_max * (1 + KAPPA_REL)
    # the common arrival time is kept (own arithmetic on the legs, and the timeline's)
    own_arrival = np.array([ls[-1].t0 + own_length(ls[-1].path) / ls[-1].speed for ls in tl.legs])
    assert np.abs(own_arrival - p.arrival_time).max() < 1e-6
    assert tl.arrival_spread < 1e-6
    assert np.abs(tl.arrival_times - p.arrival_time).max() < 1e-6
    assert tl.all_arrived
    # dense checks on the flown positions
    times = sample_times(p.arrival_time)
    pos = flown_positions(tl, times)
    assert np.allclose(pos[:, -1], [(g.x, g.y) for g in sc.goals], atol=1e-6)
    # no jump anywhere (continuity through the switches): a step moves <= v dt
    steps = np.hypot(*np.diff(pos, axis=1).transpose(2, 0, 1))
    vmax = max(max(l.speed for l in ls) for ls in tl.legs)
    assert steps.max() <= vmax * DT * (1 + 1e-6)
    worst_pop = assert_clearance(pos, sc.popups, sc.d_safe)
    assert_clearance(pos, sc.obstacles, sc.d_safe)
    for m in sc.moving:
        assert moving_clearances(pos, times, m).min() >= sc.d_safe - ROUND
    speeds = [max(l.speed for l in ls) for ls in tl.legs]
    sep = assert_separation(pos, speeds, sc.d_sep)
    # the timeline's own sampling and metrics agree with ours
    mine = flown_positions(tl, tl.times)
    assert np.abs(mine - tl.positions).max() < 1e-9
    if sc.n > 1:
        # the certified minimum is never above any sample, and within the
        # sampling tolerance of the timeline's and of our denser samples
        step = vmax * (tl.times[1] - tl.times[0])
        assert -step - 1e-9 <= tl.min_separation - pairwise_min(mine).min() <= 1e-9
        assert tl.min_separation <= sep.min() + 1e-9
        assert abs(tl.min_separation - sep.min()) <= step + 1e-9
    if sc.popups or sc.obstacles:
        assert sc.d_safe - 1e-9 <= tl.min_clearance <= min(worst_pop, assert_clearance(pos, sc.obstacles, sc.d_safe)) + 1e-6
    return {"times": times, "pos": pos, "sep": sep}


def blocked(p: SwarmPlan, i: int, ob) -> bool:
    """Whether vehicle i's planned path comes within d_safe of ob (own check)."""
    v = p.vehicles[i]
    dense = v.path.point_at_length(np.linspace(0, v.length, 20001))
    return bool(signed_distance(ob, dense).min() < p.scenario.d_safe)


@pytest.mark.parametrize("name, sc, who", list(popup_scenarios()), ids=lambda v: v if isinstance(v, str) else "")
def test_popup_replanning(name, sc, who):
    p = plan_swarm(sc)
    assert p.feasible, p.reason
    verify_plan(p)  # the popups are unknown to the offline plan
    # the pop-up really blocks vehicle `who`'s planned path, and only its
    assert [i for i in range(sc.n) if blocked(p, i, sc.popups[0])] == [who]
    tl = simulate(p)
    assert isinstance(tl, Timeline)
    replans = [e for e in tl.events if e.kind == "replanned"]
    assert [e.vehicle for e in replans] == [who], tl.events
    assert [len(ls) for ls in tl.legs] == [2 if i == who else 1 for i in range(sc.n)]
    verify_flight(p, tl)
    # the switch agrees with the planned path's own pose there
    old = tl.legs[who][0]
    s_sw = old.speed * replans[0].time
    q = p.vehicles[who].path.point_at_length(s_sw)
    u = p.vehicles[who].path.tangent_at_length(s_sw)
    p_new, h_new = start_pose_of(tl.legs[who][1].path)
    assert abs(p_new - complex(*q)) <= G1_TOL
    assert angle_diff(h_new, math.atan2(u[1], u[0])) <= G1_TOL
    # detected at the sensor range
    assert sc.popups[0].distance_to(q) == pytest.approx(sc.sensor_range, abs=1e-6)


def test_two_popups_several_vehicles_replan():
    four = four_uavs()
    x = [s.x for s in four.starts]
    pops = (Circle((x[1], 300), 4), Circle((x[3], 200), 5))
    sc = SwarmScenario(four.starts, four.goals, obstacles=four.obstacles, popups=pops, sensor_range=35.0, **KW)
    p = plan_swarm(sc)
    assert p.feasible, p.reason
    tl = simulate(p)
    who = {e.vehicle for e in tl.events if e.kind == "replanned"}
    for i in range(sc.n):
        if any(blocked(p, i, ob) for ob in pops):
            assert i in who, (i, tl.events)
    assert len(who) >= 2
    assert who != set(range(sc.n))
    verify_flight(p, tl)


def test_popup_without_replanning_is_infeasible_flight():
    sc = straight_three(popups=(Circle((0, 250), 5),), sensor_range=30.0)
    tl = simulate(plan_swarm(sc), replan=False)
    assert tl.feasible is False and "re-planning is off" in tl.reason
    assert not [e for e in tl.events if e.kind == "replanned"]


def test_popup_off_every_path_changes_nothing():
    sc = straight_three(popups=(Circle((20, 250), 3),), sensor_range=30.0)
    p = plan_swarm(sc)
    tl = simulate(p)
    assert tl.feasible and all(len(ls) == 1 for ls in tl.legs)
    assert {e.kind for e in tl.events} <= {"detected", "arrived"}
    assert tl.arrival_spread < 1e-9


@pytest.mark.parametrize(
    "dt",
    [
        0.05,
        1.0,
        3.0,
        6.0,
    ],
)
def test_popup_detected_whatever_the_time_step(dt):
    """A pop-up on vehicle 1's line at y = 252 (sensor range 30 m): the planned
    path passes within sensor range, so it must be detected and avoided."""
    sc = straight_three(popups=(Circle((0, 252), 5),), sensor_range=30.0)
    p = plan_swarm(sc)
    dense = p.vehicles[1].path.point_at_length(np.linspace(0, p.vehicles[1].length, 20001))
    assert signed_distance(sc.popups[0], dense).min() < 0  # on the way
    tl = simulate(p, dt=dt)
    # firm: the sensing is event-driven, so the pop-up is detected and
    # avoided whatever the time step
    assert tl.feasible, tl.reason
    assert tl.min_clearance >= sc.d_safe - 1e-9, tl.min_clearance
    assert any(e.kind == "detected" and e.vehicle == 1 for e in tl.events), tl.events
    verify_flight(p, tl)


@pytest.mark.parametrize(
    "popup, sensor",
    [(Circle((0, 400), 5), 30.0), (Circle((0, 250), 5), 5.0)],
    ids=["popup-on-goal", "seen-too-late"],
)
def test_replan_failure_is_reported(popup, sensor):
    """No path from the detection pose exists (the goal is covered, or the pop-up
    is seen too late for kappa_max): a 'replan-failed' event and an infeasible
    Timeline with its reason, no exception."""
    sc = straight_three(popups=(popup,), sensor_range=sensor)
    tl = simulate(plan_swarm(sc))
    assert tl.feasible is False
    assert "vehicle 1" in tl.reason
    fails = [e for e in tl.events if e.kind == "replan-failed"]
    assert [e.vehicle for e in fails] == [1] and fails[0].detail
    tl.summary()


def test_replan_keeps_clear_of_known_moving_obstacles():
    sc = straight_three(popups=(Circle((0, 250), 5),), sensor_range=30.0)
    p = plan_swarm(sc)
    tl = simulate(p)
    new = tl.legs[1][-1]
    # a small obstacle moving north, timed to be where the new leg is furthest
    # from vehicle 1's straight line (the offline plan never meets it)
    ts = np.linspace(new.t0, new.t0 + new.path.length / new.speed, 2001)
    pts = new.path.point_at_length((ts - new.t0) * new.speed)
    k = int(np.argmax(np.abs(pts[:, 0])))
    tk, (px, py) = float(ts[k]), pts[k]
    assert abs(px) > 6.0
    m = MovingObstacle(
        Circle((px, py - 60), 1.5), waypoints=((0.0, (px, py - 60)), (tk, (px, py)), (tk + 5, (px, py + 60)))
    )
    sc2 = straight_three(popups=sc.popups, sensor_range=30.0, moving=(m,))
    p2 = plan_swarm(sc2)
    assert p2.feasible, p2.reason
    verify_plan(p2)
    tl2 = simulate(p2)
    # firm: the re-plan avoids the moving obstacle (around a stand-in if needed)
    assert tl2.feasible, tl2.reason
    verify_flight(p2, tl2)


# ---------------------------------------------------------------------------
# Timeline.position
# ---------------------------------------------------------------------------
def test_timeline_position_consistent():
    sc = straight_three(popups=(Circle((0, 250), 5),), sensor_range=30.0)
    p = plan_swarm(sc)
    tl = simulate(p, dt=0.05)
    assert tl.positions.shape == (sc.n, len(tl.times), 2)
    assert tl.times[0] == 0.0 and tl.times[-1] == pytest.approx(p.arrival_time)
    for i in range(sc.n):
        for k in range(0, len(tl.times), 37):
            assert np.allclose(tl.position(i, float(tl.times[k])), tl.positions[i, k], atol=1e-9)
        ts = np.random.default_rng(i).uniform(0, p.arrival_time, 200)
        ts = np.append(ts, [tl.legs[i][-1].t0, tl.legs[i][-1].t0 - 1e-7, tl.legs[i][-1].t0 + 1e-7])
        own = leg_positions(tl.legs[i], ts)
        got = np.array([tl.position(i, float(t)) for t in ts])
        assert np.abs(own - got).max() < 1e-9
        assert np.allclose(tl.position(i, 0.0), sc.starts[i].position, atol=1e-9)
        assert np.allclose(tl.position(i, p.arrival_time), sc.goals[i].position, atol=1e-6)
        # before take-off / after arrival: held at the ends
        assert np.allclose(tl.position(i, p.arrival_time + 5.0), sc.goals[i].position, atol=1e-6)


# ---------------------------------------------------------------------------
# Moving obstacles
# ---------------------------------------------------------------------------
def moving_cases():
    # crosses vehicle 1's line (x = 0) at y = 200 when it gets there at 12 m/s
    yield "velocity", MovingObstacle(Circle((-80, 200), 4), velocity=(4.8, 0.0)), 1
    # a rectangle sliding west along y = 216, crossing vehicle 0's line (x = 40)
    # at t = 18 s, when vehicle 0 is there at 12 m/s
    yield "waypoints", MovingObstacle(
        Rectangle((100, 150), 6, 4),
        waypoints=((0.0, (100.0, 150.0)), (10.0, (100.0, 216.0)), (18.0, (40.0, 216.0)), (30.0, (-40.0, 216.0))),
    ), 0


@pytest.mark.parametrize("name, m, who", list(moving_cases()), ids=lambda v: v if isinstance(v, str) else "")
def test_moving_obstacle_avoided_in_time(name, m, who):
    free = plan_swarm(straight_three())
    times = sample_times(free.arrival_time)
    pos = plan_positions(free, times)
    # without knowing it, vehicle `who` would be hit
    assert moving_clearances(pos, times, m)[who].min() < 0
    sc = straight_three(moving=(m,))
    p = plan_swarm(sc)
    assert p.feasible, p.reason
    verify_plan(p)  # includes the dense check against MovingObstacle.at(t)
    tl = simulate(p)
    assert tl.feasible, tl.reason
    times = sample_times(p.arrival_time)
    flown = flown_positions(tl, times)
    mc = moving_clearances(flown, times, m)
    # sampling tolerance: vehicle + obstacle speed over half a step
    tol = (sc.v_max + m.max_speed(p.arrival_time)) * DT / 2
    assert mc.min() >= sc.d_safe - ROUND, (mc.min(), tol)
    assert_separation(flown, [v.speed for v in p.vehicles], sc.d_sep)


def test_moving_obstacle_met_by_a_slowed_vehicle():
    """A detour of the middle vehicle slows the straight outer ones to
    ~9.93 m/s; an obstacle crossing vehicle 2's line (x = -40) at y = 300 is
    timed for the slowed vehicle (at cruise speed it would pass 20 m ahead).
    The plan must avoid it (dense check)."""
    detour = plan_swarm(straight_three(obstacles=(Circle((0, 200), 6),)))
    t_hit = 300.0 / detour.vehicles[2].speed
    m = MovingObstacle(
        Circle((-40 - 5 * t_hit, 300), 4),
        waypoints=((0.0, (-40 - 5 * t_hit, 300.0)), (t_hit + 3, (-25.0, 300.0))),
    )
    sc = straight_three(obstacles=(Circle((0, 200), 6),), moving=(m,))
    p = plan_swarm(sc)
    # firm: the plan avoids it, re-checked densely
    assert p.feasible, p.reason
    verify_plan(p)


# ---------------------------------------------------------------------------
# Bad inputs
# ---------------------------------------------------------------------------
def _sg(n=3):
    return formation((0, 0), (0, 100), n, 20.0)


def test_mismatched_starts_and_goals():
    s, _ = _sg(3)
    _, g = _sg(2)
    with pytest.raises(InvalidInputError, match=r"3 start poses but 2 goal poses"):
        SwarmScenario(s, g)
    with pytest.raises(InvalidInputError, match="at least one"):
        SwarmScenario((), ())


@pytest.mark.parametrize(
    "kw, pattern",
    [
        ({"speed": 30.0}, r"speed 30"),
        ({"speed": 2.0}, r"speed 2"),
        ({"v_min": 13.0, "v_max": 11.0, "speed": 12.0}, r"speed 12"),
        ({"speed": float("nan")}, r"speed.*nan"),
        ({"speed": True}, r"speed.*True"),
        ({"speed": 0.0}, r"speed.*0"),
        ({"v_max": -1.0}, r"v_max.*-1"),
        ({"sensor_range": 0.0}, r"sensor_range.*0"),
        ({"d_sep": -1.0}, r"d_sep.*-1"),
        ({"d_safe": -0.5}, r"d_safe.*-0.5"),
        ({"d_sep": float("inf")}, r"d_sep.*inf"),
    ],
)
def test_bad_numbers_raise_naming_the_value(kw, pattern):
    s, g = _sg()
    with pytest.raises(InvalidInputError, match=pattern):
        SwarmScenario(s, g, **{**KW, **kw})


@pytest.mark.parametrize("field", ["speed", "v_min", "v_max", "d_sep", "d_safe", "sensor_range"])
def test_none_numbers_raise(field):
    s, g = _sg()
    with pytest.raises((InvalidInputError, TypeError), match=f"{field}.*None"):
        SwarmScenario(s, g, **{**KW, field: None})


def test_none_and_wrong_types_raise():
    s, g = _sg()
    with pytest.raises(TypeError, match="None"):
        SwarmScenario(None, g)
    with pytest.raises(TypeError, match="NoneType"):
        SwarmScenario(s, g, obstacles=(None,))
    with pytest.raises(TypeError, match="NoneType"):
        SwarmScenario(s, g, popups=(None,))
    with pytest.raises(TypeError, match="MovingObstacle.*NoneType"):
        SwarmScenario(s, g, moving=(None,))
    with pytest.raises(TypeError, match="MovingObstacle.*Circle"):
        SwarmScenario(s, g, moving=(Circle((0, 0), 1),))
    # a None pose: refused at construction or at planning, naming it
    with pytest.raises(TypeError, match="None"):
        plan_swarm(SwarmScenario((None,) + s[1:], g))
    # kappa_max < 0: refused at construction or at planning, naming it
    with pytest.raises(InvalidInputError, match="kappa_max.*-1"):
        plan_swarm(SwarmScenario(s, g, kappa_max=-1.0))


def test_plan_swarm_refuses_none():
    with pytest.raises((TypeError, InvalidInputError), match="None"):
        plan_swarm(None)


def test_simulate_refuses_none():
    with pytest.raises((TypeError, InvalidInputError), match="None"):
        simulate(None)


def test_simulate_bad_dt_and_infeasible_plan():
    p = plan_swarm(straight_three())
    for dt in (0.0, -0.1, float("nan"), float("inf")):
        with pytest.raises(InvalidInputError, match="dt"):
            simulate(p, dt=dt)
    bad = plan_swarm(_d_sep_above_spacing())
    assert not bad.feasible
    with pytest.raises(InvalidInputError, match="infeasible"):
        simulate(bad)



@pytest.mark.parametrize("sensor, held", [(60.0, True), (80.0, True), (30.0, False), (45.0, False)])
def test_replan_holds_the_vehicle_curvature_given_room(sensor, held):
    """A vehicle flying straight (kappa 0) re-plans around a pop-up: with
    60 m of warning or more the new path starts straight too (G2 at the
    switch: no bank-angle step); with 30-45 m no path within kappa_max
    holds it, and the event says by how much the curvature steps (never a
    silent G1). verify_flight checks both against our own control points."""
    sc = straight_three(popups=(Circle((0, 250), 5),), sensor_range=sensor)
    p = plan_swarm(sc)
    tl = simulate(p)
    assert tl.feasible, tl.reason
    (ev,) = [e for e in tl.events if e.kind == "replanned"]
    assert ("steps by" not in ev.detail) == held, ev.detail
    before = dict(FLIGHT_SWITCHES)
    verify_flight(p, tl)
    assert FLIGHT_SWITCHES["G2" if held else "G1"] == before["G2" if held else "G1"] + 1
