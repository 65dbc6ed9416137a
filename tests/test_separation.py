"""Separation between paths in space (path_distance), between vehicles in
time (timed_separation, separation_matrix) and against moving obstacles
(moving_clearance), against brute force with rigorous sampling-error bounds,
shapely, and exact hand-made cases; plus argument validation."""

from __future__ import annotations

import cmath
import math
import re

import numpy as np
import pytest

import phfast
from conftest import ref_bezier, ref_cps_of
from phfast import Circle, InvalidInputError, MovingObstacle, Polygon, Rectangle

P = phfast.PHQuintic
PHPath = phfast.PHPath


def line(p0, p1) -> phfast.PHQuintic:
    """The straight PH quintic r(t) = p0 + t (p1 - p0): constant generator."""
    d = complex(*p1) - complex(*p0)
    return P(p0, [cmath.sqrt(d)] * 3)


PA = PHPath.through_poses([(0, 0, 0.3), (10, 2, -0.2), (20, 0, 0.1)])
PB = PHPath.through_poses([(0, 6, -0.4), (9, 4, 0.5), (20, 5, 0.0)])
PC = PHPath.through_poses([(0, -3, 0.8), (10, 8, 0.6)])  # crosses PA
PD = PHPath.through_poses([(2, 12, -1.2), (8, 3.5, -0.3), (15, 7, 0.9), (22, 4, -0.4)])
PE = PHPath([P.from_poses((25, 0, math.pi / 2), (5, 1, math.pi), k0=30, k1=20)])
PATHS = [PA, PB, PC, PD, PE]


# ---------------------------------------------------------------------------
# Independent references
# ---------------------------------------------------------------------------
def speed_bound(c) -> float:
    return 5.0 * float(np.max(np.abs(np.diff(ref_cps_of(c)))))


def accel_bound(c) -> float:
    return 20.0 * float(np.max(np.abs(np.diff(ref_cps_of(c), 2))))


def path_samples(path, n_per: int) -> tuple[np.ndarray, float]:
    """Points of every segment from its own control points (uniform in t),
    and the largest distance from a path point to the nearest sample."""
    t = np.linspace(0.0, 1.0, n_per)
    z = np.concatenate([ref_bezier(ref_cps_of(c), t) for c in path.segments])
    return z, max(speed_bound(c) for c in path.segments) * 0.5 / (n_per - 1)


def brute_min_distance(za: np.ndarray, zb: np.ndarray) -> float:
    best = math.inf
    for k in range(0, len(za), 512):
        best = min(best, float(np.min(np.abs(za[k : k + 512, None] - zb[None, :]))))
    return best


def xy(z: complex) -> tuple[float, float]:
    return (z.real, z.imag)


def cz(p) -> complex:
    return complex(p[0], p[1])


def _rect_vertices(ob: Rectangle) -> np.ndarray:
    c, s = math.cos(ob.angle), math.sin(ob.angle)
    hw, hh = ob.width / 2, ob.height / 2
    local = np.array([(-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh)])
    return np.array(ob.center) + local @ np.array([[c, s], [-s, c]])


def ref_distance(ob, z) -> np.ndarray:
    """Distance from complex points z to the (rounded) obstacle (numpy)."""
    z = np.asarray(z, dtype=complex).ravel()
    if isinstance(ob, Circle):
        return np.maximum(0.0, np.abs(z - cz(ob.center)) - ob.radius)
    v = _rect_vertices(ob) if isinstance(ob, Rectangle) else np.asarray(ob.vertices, dtype=float)
    vc = v[:, 0] + 1j * v[:, 1]
    best = np.full(z.shape, np.inf)
    inside = np.zeros(z.shape, dtype=bool)
    for a, b in zip(vc, np.roll(vc, -1)):
        e = b - a
        u = np.clip(((z - a) * np.conj(e)).real / abs(e) ** 2, 0.0, 1.0)
        best = np.minimum(best, np.abs(z - (a + u * e)))
        straddle = (a.imag > z.imag) != (b.imag > z.imag)
        with np.errstate(divide="ignore", invalid="ignore"):
            x = a.real + (z.imag - a.imag) * (b.real - a.real) / (b.imag - a.imag)
        inside ^= straddle & (z.real < x)
    return np.maximum(0.0, np.where(inside, 0.0, best) - ob.rounding)


def positions(path, speed, times, s0=0.0) -> np.ndarray:
    """Vehicle positions (complex) at the given times."""
    s = np.minimum(s0 + speed * np.asarray(times), path.length)
    xy_ = path.point_at_length(s)
    return xy_[..., 0] + 1j * xy_[..., 1]


# ---------------------------------------------------------------------------
# path_distance
# ---------------------------------------------------------------------------
PAIRS = [(0, 1), (0, 3), (2, 4), (1, 3), (3, 4), (0, 4)]  # three apart, three crossing


@pytest.mark.parametrize("i, j", PAIRS)
def test_path_distance_matches_brute_force(i, j):
    a, b = PATHS[i], PATHS[j]
    sep = phfast.path_distance(a, b)
    assert sep.certified
    za, ea = path_samples(a, 1501)
    zb, eb = path_samples(b, 1501)
    brute = brute_min_distance(za, zb)
    tol = 1e-9 * max(a.length + abs(cz(a.segments[0].p0)), b.length + abs(cz(b.segments[0].p0)), 1.0)
    # The result is attained by a pair of points, so it is >= the true
    # minimum >= brute - ea - eb; certified, it is <= the true minimum + tol.
    assert sep.distance <= brute + tol + 1e-12, (sep, brute)
    assert sep.distance >= brute - ea - eb - 1e-12, (sep, brute, ea, eb)
    # The reported pair is on the paths, at the reported distance.
    assert a.point_at_length(sep.s_a) == pytest.approx(sep.point_a, abs=1e-9)
    assert b.point_at_length(sep.s_b) == pytest.approx(sep.point_b, abs=1e-9)
    assert abs(cz(sep.point_a) - cz(sep.point_b)) == pytest.approx(sep.distance, abs=1e-12)
    assert 0.0 <= sep.s_a <= a.length + 1e-12 and 0.0 <= sep.s_b <= b.length + 1e-12
    # Symmetric.
    rev = phfast.path_distance(b, a)
    assert rev.distance == pytest.approx(sep.distance, abs=2 * tol)


def test_path_distance_tight_local_check():
    """Near the reported pair, no sampled pair is closer than the result
    minus tol (dense local sampling around s_a, s_b)."""
    for i, j in PAIRS[:3]:
        a, b = PATHS[i], PATHS[j]
        sep = phfast.path_distance(a, b, tol=1e-10)
        sa = np.clip(sep.s_a + np.linspace(-0.5, 0.5, 2001), 0, a.length)
        sb = np.clip(sep.s_b + np.linspace(-0.5, 0.5, 2001), 0, b.length)
        za = positions(a, 1.0, sa)
        zb = positions(b, 1.0, sb)
        local = brute_min_distance(za, zb)
        assert sep.distance <= local + 1e-10 + 1e-12
        assert sep.distance >= local - (0.5 / 2000) * 2 - 1e-12


def test_path_distance_matches_shapely():
    pytest.importorskip("shapely")
    from shapely.geometry import LineString

    n = 4001
    for i, j in PAIRS:
        a, b = PATHS[i], PATHS[j]
        za, _ = path_samples(a, n)
        zb, _ = path_samples(b, n)
        la = LineString(np.column_stack([za.real, za.imag]))
        lb = LineString(np.column_stack([zb.real, zb.imag]))
        # Chords are within max|r''| h^2 / 8 of the curve.
        dev = sum(max(accel_bound(c) for c in p.segments) / (8.0 * (n - 1) ** 2) for p in (a, b))
        got = phfast.path_distance(a, b).distance
        assert abs(got - la.distance(lb)) <= dev + 1e-7, (i, j, got, la.distance(lb), dev)


@pytest.mark.parametrize("other", [PC, PHPath([line((5, -5), (5, 5))]), PHPath.through_poses([(0, 4, -1.0), (20, -2, -0.2)])])
def test_crossing_paths_have_distance_zero(other):
    sep = phfast.path_distance(PA, other)  # default tol: 1e-9 of the scene
    tol = 1e-9 * max(PA.length, other.length + abs(cz(other.segments[0].p0)))
    assert sep.certified
    assert 0.0 <= sep.distance <= tol
    sep = phfast.path_distance(PA, other, tol=1e-13)
    assert 0.0 <= sep.distance <= 1e-12
    assert sep.point_a == pytest.approx(sep.point_b, abs=1e-12)


def test_path_distance_exact_cases():
    # Parallel segments 1 apart; collinear segments 2 apart; perpendicular.
    a = line((0, 0), (10, 0))
    tol = 1e-12
    assert phfast.path_distance(a, line((3, 1), (7, 1)), tol=tol).distance == pytest.approx(1.0, abs=1e-11)
    sep = phfast.path_distance(a, line((12, 0), (20, 0)), tol=tol)
    assert sep.distance == pytest.approx(2.0, abs=1e-11)
    assert sep.s_a == pytest.approx(10.0, abs=1e-9) and sep.s_b == pytest.approx(0.0, abs=1e-9)
    sep = phfast.path_distance(a, line((4, 3), (4, 9)), tol=tol)
    assert sep.distance == pytest.approx(3.0, abs=1e-11)
    assert sep.point_a == pytest.approx((4.0, 0.0), abs=1e-5)
    # With the default tolerance (1e-9 of the scene size, here 13 m).
    assert phfast.path_distance(a, line((4, 3), (4, 9))).distance == pytest.approx(3.0, abs=1.3e-8)
    # A curve and a point-like short segment near its apex.
    c = P.from_poses((0, 0, 0.8), (10, 0, -0.8))
    top = max(c.point(np.linspace(0, 1, 100001))[:, 1])
    sep = phfast.path_distance(c, line((4.99, top + 1.0), (5.01, top + 1.0)))
    assert sep.distance == pytest.approx(1.0, abs=1e-4)
    # A PHQuintic and its one-segment path give the same result.
    assert phfast.path_distance(c, PB).distance == phfast.path_distance(PHPath([c]), PB).distance


def test_path_distance_with_explicit_tolerance():
    za, ea = path_samples(PA, 1501)
    zb, eb = path_samples(PD, 1501)
    brute = brute_min_distance(za, zb)
    for tol in (1e-2, 1e-5, 1e-12):
        sep = phfast.path_distance(PA, PD, tol=tol)
        assert sep.certified
        assert sep.distance <= brute + tol + 1e-12
        assert sep.distance >= brute - ea - eb - 1e-12


# ---------------------------------------------------------------------------
# timed_separation
# ---------------------------------------------------------------------------
EAST = PHPath([line((0, 0), (10, 0))])
WEST = PHPath([line((10, 1), (0, 1))])  # parallel, 1 m to the left, head-on


@pytest.mark.parametrize(
    "va, vb, s0a, s0b",
    [(1.0, 1.0, 0.0, 0.0), (1.0, 3.0, 0.0, 0.0), (2.0, 0.5, 0.0, 0.0), (1.0, 1.0, 2.0, 3.0), (0.7, 1.3, 4.0, 0.5)],
)
def test_head_on_on_parallel_lines(va, vb, s0a, s0b):
    # x_a = s0a + va t, x_b = 10 - s0b - vb t: they pass at t* with distance 1.
    t_star = (10.0 - s0a - s0b) / (va + vb)
    horizon = min((10.0 - s0a) / va, (10.0 - s0b) / vb)
    assert 0 < t_star < horizon
    r = phfast.timed_separation(EAST, va, WEST, vb, s0_a=s0a, s0_b=s0b, tol=1e-10)
    assert r.certified
    assert r.distance == pytest.approx(1.0, abs=1e-9)
    assert r.time == pytest.approx(t_star, abs=1e-4)
    assert r.point_a == pytest.approx((s0a + va * r.time, 0.0), abs=1e-9)
    assert r.point_b == pytest.approx((10.0 - s0b - vb * r.time, 1.0), abs=1e-9)


def test_closest_approach_at_the_end_of_the_common_flight():
    short = PHPath([line((10, 1), (7, 1))])  # 3 m: the common flight lasts 3 s
    r = phfast.timed_separation(EAST, 1.0, short, 1.0, tol=1e-12)
    assert r.time == pytest.approx(3.0, abs=1e-12)
    assert r.distance == pytest.approx(math.sqrt(17.0), abs=1e-9)
    # Following on the same line at the same speed: the gap never changes.
    ahead = PHPath([line((3, 0), (20, 0))])
    r = phfast.timed_separation(EAST, 2.0, ahead, 2.0)
    assert r.distance == pytest.approx(3.0, abs=1e-9)
    # Catching up from behind: distance 0 when they meet.
    r = phfast.timed_separation(EAST, 2.0, ahead, 1.0, tol=1e-12)
    assert r.distance == pytest.approx(0.0, abs=1e-9) and r.time == pytest.approx(3.0, abs=1e-6)
    # Starting at the very end: a zero-length common flight.
    r = phfast.timed_separation(EAST, 1.0, WEST, 1.0, s0_a=EAST.length)
    assert r.time == 0.0 and r.distance == pytest.approx(1.0, abs=1e-12)  # (10, 0) vs (10, 1)
    r = phfast.timed_separation(EAST, 1.0, WEST, 1.0, s0_b=WEST.length)
    assert r.time == 0.0 and r.distance == pytest.approx(math.hypot(0, 1), abs=1e-12)  # (0, 0) vs (0, 1)


@pytest.mark.parametrize(
    "i, j, va, vb, s0a, s0b",
    [(0, 1, 2.0, 2.2, 0.0, 0.0), (0, 2, 1.0, 1.5, 0.0, 0.0), (0, 3, 3.0, 1.0, 2.0, 0.0), (1, 3, 1.0, 1.0, 0.0, 5.0), (3, 4, 2.5, 2.0, 1.0, 3.0), (2, 3, 1.0, 4.0, 0.0, 0.0)],
)
def test_timed_separation_matches_dense_time_sampling(i, j, va, vb, s0a, s0b):
    a, b = PATHS[i], PATHS[j]
    r = phfast.timed_separation(a, va, b, vb, s0_a=s0a, s0_b=s0b)
    assert r.certified
    horizon = min((a.length - s0a) / va, (b.length - s0b) / vb)
    n = 100_001
    t = np.linspace(0.0, horizon, n)
    d = np.abs(positions(a, va, t, s0a) - positions(b, vb, t, s0b))
    sampled = float(d.min())
    # |pa - pb| is Lipschitz in time with constant va + vb.
    bound = (va + vb) * 0.5 * horizon / (n - 1)
    tol = 1e-9 * max(a.length + abs(cz(a.segments[0].p0)), b.length + abs(cz(b.segments[0].p0)), 1.0)
    # Attained at a time (>= true minimum >= sampled - bound), certified to tol.
    assert r.distance <= sampled + tol + 1e-12, (r, sampled)
    assert r.distance >= sampled - bound - 1e-12, (r, sampled, bound)
    assert 0.0 <= r.time <= horizon
    assert r.point_a == pytest.approx(xy(positions(a, va, r.time, s0a)), abs=1e-9)
    assert r.point_b == pytest.approx(xy(positions(b, vb, r.time, s0b)), abs=1e-9)
    assert abs(cz(r.point_a) - cz(r.point_b)) == pytest.approx(r.distance, abs=1e-12)
    # Swapping the vehicles changes nothing.
    s = phfast.timed_separation(b, vb, a, va, s0_a=s0b, s0_b=s0a)
    assert s.distance == pytest.approx(r.distance, abs=2 * tol)


def test_timed_separation_is_at_least_the_spatial_distance():
    for i, j in PAIRS:
        a, b = PATHS[i], PATHS[j]
        space = phfast.path_distance(a, b).distance
        for va, vb in ((1.0, 1.0), (2.0, 0.7)):
            assert phfast.timed_separation(a, va, b, vb).distance >= space - 1e-7


def test_separation_matrix_is_symmetric_and_equals_pairwise():
    speeds = np.array([2.0, 2.2, 1.0, 1.5, 3.0])
    tol = 1e-9
    m = phfast.separation_matrix(PATHS, speeds, tol=tol)
    n = len(PATHS)
    assert m.shape == (n, n) and m.dtype == np.float64
    assert np.array_equal(m, m.T)
    assert np.all(np.isinf(np.diag(m)))
    for i in range(n):
        for j in range(i + 1, n):
            r = phfast.timed_separation(PATHS[i], speeds[i], PATHS[j], speeds[j], tol=tol)
            assert m[i, j] == r.distance
    # With the default tolerance, equal within it.
    md = phfast.separation_matrix(PATHS, list(speeds))
    off = ~np.eye(n, dtype=bool)
    np.testing.assert_allclose(md[off], m[off], rtol=0, atol=1e-7)
    assert phfast.separation_matrix([], []).shape == (0, 0)
    one = phfast.separation_matrix([PA], [1.0])
    assert one.shape == (1, 1) and np.isinf(one[0, 0])


# ---------------------------------------------------------------------------
# moving_clearance
# ---------------------------------------------------------------------------
def obstacle_offsets(m: MovingObstacle, times) -> np.ndarray:
    """Translation of the shape at each time (complex), computed here."""
    times = np.asarray(times, dtype=float)
    if m.velocity is not None:
        return times * cz(m.velocity)
    tw = np.array([w[0] for w in m.waypoints])
    cx = np.interp(times, tw, [w[1][0] for w in m.waypoints])
    cy = np.interp(times, tw, [w[1][1] for w in m.waypoints])
    centre = m.shape.center
    return (cx - centre[0]) + 1j * (cy - centre[1])


def obstacle_max_speed(m: MovingObstacle) -> float:
    if m.velocity is not None:
        return abs(cz(m.velocity))
    w = m.waypoints
    return max([abs(cz(b[1]) - cz(a[1])) / (b[0] - a[0]) for a, b in zip(w, w[1:])], default=0.0)


def check_moving(path, speed, m: MovingObstacle, s0=0.0, tol=1e-7):
    r = phfast.moving_clearance(path, speed, m, s0=s0, tol=tol)
    assert r.certified
    horizon = (path.length - s0) / speed
    n = 100_001
    t = np.linspace(0.0, horizon, n)
    d = ref_distance(m.shape, positions(path, speed, t, s0) - obstacle_offsets(m, t))
    sampled = float(d.min())
    # The distance is Lipschitz in time with constant speed + obstacle speed.
    bound = (speed + obstacle_max_speed(m)) * 0.5 * horizon / (n - 1)
    # Attained at a time (>= true minimum >= sampled - bound), certified to tol.
    assert r.distance <= sampled + tol + 1e-12, (r, sampled)
    assert r.distance >= sampled - bound - 1e-12, (r, sampled, bound)
    assert 0.0 <= r.time <= horizon
    assert r.point == pytest.approx(xy(positions(path, speed, r.time, s0)), abs=1e-9)
    here = ref_distance(m.shape, cz(r.point) - obstacle_offsets(m, r.time))[0]
    assert here == pytest.approx(r.distance, abs=1e-9)
    assert r.intersects == (r.distance == 0.0)
    return r, sampled


STRAIGHT = PHPath([line((0, 0), (20, 0))])  # at 2 m/s: x = 2 t for 10 s


def test_moving_disk_crossing_at_the_right_time_intersects():
    # The disk crosses the x axis at x = 10 at t = 5 s, when the vehicle is there.
    by_velocity = MovingObstacle(Circle((10, -10), 1.0), velocity=(0, 2))
    by_waypoints = MovingObstacle(Circle((0, 0), 1.0), waypoints=[(0, (10, -10)), (5, (10, 0)), (10, (10, 10))])
    for m in (by_velocity, by_waypoints):
        r, sampled = check_moving(STRAIGHT, 2.0, m)
        assert r.intersects and r.distance == 0.0 and sampled == 0.0
        assert 4.0 < r.time < 6.0


def test_moving_disk_passing_behind_the_vehicle():
    # Two seconds late: the disk is at y = -4 when the vehicle passes x = 10.
    late = MovingObstacle(Circle((10, -14), 1.0), velocity=(0, 2))
    late_wp = MovingObstacle(Circle((0, 0), 1.0), waypoints=[(0, (10, -14)), (10, (10, 6))])
    r1, s1 = check_moving(STRAIGHT, 2.0, late)
    r2, s2 = check_moving(STRAIGHT, 2.0, late_wp)
    assert not r1.intersects and not r2.intersects
    assert r1.distance == pytest.approx(r2.distance, abs=1e-6)
    # Closed form: relative position (10 - 2t, -14 + 2t), |.| minimal at t = 6
    # where it is (-2, -2): distance 2 sqrt 2 - 1 from the disk.
    assert r1.distance == pytest.approx(2 * math.sqrt(2) - 1, abs=1e-6)
    assert r1.time == pytest.approx(6.0, abs=1e-2)
    # The static geometry would collide: the motion is what keeps them apart.
    assert STRAIGHT.clearance(Circle((10, 0), 1.0)).intersects


@pytest.mark.parametrize("s0", [0.0, 3.5])
def test_moving_polygons_against_dense_sampling(s0):
    L = Polygon([(0, 0), (4, 0), (4, 1), (1, 1), (1, 4), (0, 4)])
    cases = [
        MovingObstacle(Rectangle((10, 12), 3, 1, 0.4), velocity=(0.3, -1.5)),
        MovingObstacle(Rectangle((10, 12), 3, 1, 0.4, 0.5), velocity=(-0.5, -0.8)),
        MovingObstacle(L, waypoints=[(0, (15, 15)), (4, (12, 8)), (7, (8, 6)), (12, (2, -6))]),
        MovingObstacle(L.inflated(0.3), waypoints=[(1, (25, 0)), (6, (18, 12))]),
        MovingObstacle(Circle((5, 5), 2.0), waypoints=[(0, (30, 10))]),  # parked
    ]
    # Sweeping across the path exactly when the vehicle reaches the way-point (8, 3.5).
    t_hit = (PD.breakpoints[1] - s0) / 2.0
    cases.append(MovingObstacle(Rectangle((0, 0), 1.0, 0.5, 0.3), waypoints=[(0.0, (8 - 0.2 * t_hit, 3.5 - t_hit)), (t_hit, (8, 3.5)), (2 * t_hit, (8 + 0.2 * t_hit, 3.5 + t_hit))]))
    cases.append(MovingObstacle(Circle((8.0, 3.5 - 1.5 * t_hit), 0.4), velocity=(0.0, 1.5)))
    hits = 0
    for m in cases:
        r, _ = check_moving(PD, 2.0, m, s0=s0)
        hits += r.intersects
    assert 0 < hits < len(cases)


def test_moving_clearance_of_a_parked_obstacle_is_the_static_clearance():
    ob = Rectangle((12, 9), 3, 2, 0.2)
    m = MovingObstacle(ob, velocity=(0, 0))
    r = phfast.moving_clearance(PD, 1.5, m, tol=1e-9)
    assert r.distance == pytest.approx(PD.clearance(ob).distance, abs=2e-9)
    m2 = MovingObstacle(ob, waypoints=[(0, ob.center)])
    assert phfast.moving_clearance(PD, 1.5, m2, tol=1e-9).distance == pytest.approx(r.distance, abs=2e-9)


def test_moving_clearance_accepts_a_quintic():
    c = line((0, 0), (20, 0))
    m = MovingObstacle(Circle((10, -14), 1.0), velocity=(0, 2))
    assert phfast.moving_clearance(c, 2.0, m).distance == pytest.approx(phfast.moving_clearance(STRAIGHT, 2.0, m).distance, abs=1e-12)


# ---------------------------------------------------------------------------
# Bad inputs
# ---------------------------------------------------------------------------
@pytest.mark.parametrize(
    "kwargs, exc, match",
    [
        (dict(tol=0.0), InvalidInputError, "tol"),
        (dict(tol=-1e-3), InvalidInputError, "tol"),
        (dict(tol=math.nan), InvalidInputError, "tol"),
        (dict(tol=math.inf), InvalidInputError, "tol"),
        (dict(a="path"), TypeError, r"\ba\b"),
        (dict(b=None), TypeError, r"\bb\b"),
        (dict(a=[PA]), TypeError, r"\ba\b"),
        (dict(b=Circle((0, 0), 1)), TypeError, r"\bb\b"),
    ],
)
def test_path_distance_bad_inputs(kwargs, exc, match):
    kw = dict(a=PA, b=PB)
    kw.update(kwargs)
    with pytest.raises(exc, match=match):
        phfast.path_distance(**kw)


@pytest.mark.parametrize(
    "kwargs, exc, match",
    [
        (dict(speed_a=0.0), InvalidInputError, "speed"),
        (dict(speed_a=-1.0), InvalidInputError, "speed"),
        (dict(speed_b=0.0), InvalidInputError, "speed"),
        (dict(speed_b=-2.0), InvalidInputError, "speed"),
        (dict(speed_a=math.nan), InvalidInputError, "speed"),
        (dict(speed_b=math.inf), InvalidInputError, "speed"),
        (dict(tol=0.0), InvalidInputError, "tol"),
        (dict(tol=-1.0), InvalidInputError, "tol"),
        (dict(s0_a=-1.0), InvalidInputError, "s0|start arc length"),
        (dict(s0_b=1e6), InvalidInputError, "s0|start arc length"),
        (dict(s0_a=math.nan), InvalidInputError, "s0|start arc length"),
        (dict(a="x"), TypeError, r"\ba\b"),
        (dict(b=3), TypeError, r"\bb\b"),
    ],
)
def test_timed_separation_bad_inputs(kwargs, exc, match):
    kw = dict(a=PA, speed_a=1.0, b=PB, speed_b=1.0)
    kw.update(kwargs)
    with pytest.raises(exc, match=match):
        phfast.timed_separation(**kw)




@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: phfast.timed_separation(PA, "fast", PB, 1.0), "speed_a"),
        (lambda: phfast.timed_separation(PA, 1.0, PB, None), "speed_b"),
        (lambda: phfast.timed_separation(PA, 1.0, PB, 1.0, s0_a="0"), "s0_a"),
        (lambda: phfast.path_distance(PA, PB, tol="1e-6"), "tol"),
        (lambda: phfast.moving_clearance(PA, 1.0, MovingObstacle(Circle((0, 9), 1), velocity=(0, 0)), tol="x"), "tol"),
        (lambda: phfast.separation_matrix([PA, PB], [1.0, 1.0], tol="x"), "tol"),
        (lambda: phfast.moving_clearance(PA, "fast", MovingObstacle(Circle((0, 9), 1), velocity=(0, 0))), "speed"),
        (lambda: phfast.moving_clearance(PA, 1.0, MovingObstacle(Circle((0, 9), 1), velocity=(0, 0)), s0="0"), "s0"),
        (lambda: phfast.separation_matrix([PA, PB], ["a", "b"]), "speeds"),
        (lambda: phfast.separation_matrix([PA, "x"], [1.0, 1.0]), r"paths\[1\]"),
        (lambda: phfast.separation_matrix(5, [1.0]), "paths"),
        # Regression: moving_clearance used to read path.length first (AttributeError).
        (lambda: phfast.moving_clearance("path", 1.0, MovingObstacle(Circle((0, 9), 1), velocity=(0, 0))), r"\bpath\b"),
        (lambda: phfast.moving_clearance(PA, 1.0, Circle((0, 9), 1)), "obstacle"),
    ],
)
def test_wrong_types_raise_type_error_naming_the_argument(call, match):
    # pyo3 names an f64 argument in the exception's notes ("while processing
    # 'speed_a'"), which pytest's match covers (and tracebacks show).
    with pytest.raises(TypeError, match=match) as info:
        call()
    text = " ".join([str(info.value), *getattr(info.value, "__notes__", [])])
    assert re.search(match, text)


@pytest.mark.parametrize(
    "call",
    [
        (lambda: phfast.timed_separation(PA, True, PB, 1.0)),
        (lambda: phfast.timed_separation(PA, 1.0, PB, 1.0, s0_b=True)),
        (lambda: phfast.path_distance(PA, PB, tol=True)),
        (lambda: phfast.moving_clearance(PA, True, MovingObstacle(Circle((0, 9), 1), velocity=(0, 0)))),
        (lambda: phfast.moving_clearance(PA, 1.0, MovingObstacle(Circle((0, 9), 1), velocity=(0, 0)), s0=False)),
        (lambda: phfast.separation_matrix([PA, PB], [True, True])),
    ],
)
def test_bool_is_not_a_number(call):
    # Regression: plain f64 arguments used to take True as 1.0 silently.
    with pytest.raises(TypeError):
        call()


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(speed=0.0), "speed"),
        (dict(speed=-3.0), "speed"),
        (dict(speed=math.nan), "speed"),
        (dict(tol=0.0), "tol"),
        (dict(tol=-1.0), "tol"),
        (dict(tol=math.nan), "tol"),
        (dict(s0=-1.0), "s0|start arc length"),
        (dict(s0=1e6), "s0|start arc length"),
    ],
)
def test_moving_clearance_bad_inputs(kwargs, match):
    kw = dict(path=PA, speed=1.0, obstacle=MovingObstacle(Circle((5, 9), 1), velocity=(0, -1)))
    kw.update(kwargs)
    with pytest.raises(InvalidInputError, match=match):
        phfast.moving_clearance(**kw)


@pytest.mark.parametrize(
    "speeds, match",
    [([1.0], "speeds"), ([1.0, 2.0, 3.0], "speeds"), ([1.0, 0.0], "speed"), ([-1.0, 1.0], "speed"), ([1.0, math.nan], "speed")],
)
def test_separation_matrix_bad_speeds(speeds, match):
    with pytest.raises(InvalidInputError, match=match):
        phfast.separation_matrix([PA, PB], speeds)
    with pytest.raises(InvalidInputError, match="tol"):
        phfast.separation_matrix([PA, PB], [1.0, 1.0], tol=0.0)


def test_separation_matrix_broad_phase_cutoff():
    """With a cutoff, pairs within it are the certified values bit for bit;
    the others are lower bounds above the cutoff (their boxes' distance)."""
    import phfast

    starts, goals = phfast.formation((0, 0), (0, 300), 12, 9.0)
    paths = [phfast.PHPath.through_poses([s, (g.x + 6 * math.sin(i), g.y, g.heading)]) for i, (s, g) in enumerate(zip(starts, goals))]
    speeds = np.linspace(12, 16, 12)
    full = phfast.separation_matrix(paths, speeds)
    cut = phfast.separation_matrix(paths, speeds, cutoff=10.0)
    near = full <= 10.0
    assert near.any() and (~near).any()
    assert np.array_equal(cut[near], full[near])
    off = ~near & np.isfinite(full)
    assert np.all(cut[off] > 10.0) and np.all(cut[off] <= full[off] + 1e-12)
    with pytest.raises(ValueError, match="cutoff"):
        phfast.separation_matrix(paths, speeds, cutoff=-1.0)


def test_separation_matrix_space_time_broad_phase():
    """Lanes that cross the same places at different times: their paths'
    boxes overlap, but they never meet. With a cutoff, every pair within
    it is certified bit for bit as without; the others (found close in
    neither space nor time) get a lower bound above the cutoff, never above
    their certified separation."""
    import phfast

    paths, speeds = [], []
    for i in range(24):
        y0, y1 = 4.0 * i, 90.0 - 3.5 * i
        paths.append(phfast.PHPath.through_poses([(0.0, y0, 0.08 * (i - 12)), (120.0 + i, y1, -0.03 * i)]))
        speeds.append(6.0 + 1.7 * (i % 5))
    speeds = np.array(speeds)
    cutoff = 5.0
    full = phfast.separation_matrix(paths, speeds)
    cut = phfast.separation_matrix(paths, speeds, cutoff=cutoff)
    assert np.array_equal(cut, cut.T) and np.all(np.isinf(np.diag(cut)))
    near = full <= cutoff
    assert near.sum() >= 6
    assert np.array_equal(cut[near], full[near])
    off = ~near & np.isfinite(full)
    assert np.all(cut[off] > cutoff) and np.all(cut[off] <= full[off])
    # Pairs whose boxes are within the cutoff but were not searched (the
    # old broad phase searched them all): the space-time boxes pruned them
    # and they carry the smallest float above the cutoff.
    pruned = cut == np.nextafter(cutoff, np.inf)
    assert pruned.sum() >= 20 and np.all(full[pruned] > cutoff)
    again = phfast.separation_matrix(paths, list(speeds), cutoff=cutoff)
    assert np.array_equal(again, cut)
