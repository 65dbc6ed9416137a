"""Clearance of PH quintics and paths from obstacles, first contact, batch
clearance and exact offsets, against independent computations: the curve is
evaluated from its own Bezier control points (conftest), distances to
obstacles by an independent numpy implementation (and shapely), and every
sampled comparison carries a rigorous sampling-error bound."""

from __future__ import annotations

import cmath
import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

import phfast
from conftest import SAMPLE_CURVES, SAMPLE_IDS, generators, ref_bezier, ref_cps_of, ref_derivative
from phfast import Circle, InvalidInputError, Polygon, Rectangle

P = phfast.PHQuintic
N_DENSE = 100_001  # >= 100k samples per curve



# ---------------------------------------------------------------------------
# Independent reference geometry
# ---------------------------------------------------------------------------


def _rect_vertices(ob: Rectangle) -> np.ndarray:
    c, s = math.cos(ob.angle), math.sin(ob.angle)
    hw, hh = ob.width / 2, ob.height / 2
    local = np.array([(-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh)])
    return np.array(ob.center) + local @ np.array([[c, s], [-s, c]])


def _base_vertices(ob) -> np.ndarray:
    return _rect_vertices(ob) if isinstance(ob, Rectangle) else np.asarray(ob.vertices, dtype=float)


def ref_distance(ob, z) -> np.ndarray:
    """Distance (numpy) from complex points z to the (rounded) obstacle."""
    z = np.asarray(z, dtype=complex).ravel()
    if isinstance(ob, Circle):
        return np.maximum(0.0, np.abs(z - complex(*ob.center)) - ob.radius)
    v = _base_vertices(ob)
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


def ref_depth(ob, z) -> np.ndarray:
    """Signed depth of points inside the (rounded) obstacle: > 0 inside,
    < 0 outside (minus the distance)."""
    z = np.asarray(z, dtype=complex).ravel()
    if isinstance(ob, Circle):
        return ob.radius - np.abs(z - complex(*ob.center))
    v = _base_vertices(ob)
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
    return np.where(inside, best, -best) + ob.rounding


def cplx(p) -> complex:
    return complex(p[0], p[1])


def ref_points(c: phfast.PHQuintic, t) -> np.ndarray:
    return ref_bezier(ref_cps_of(c), t)


def speed_bound(c: phfast.PHQuintic) -> float:
    """max |r'| <= 5 max |P_{i+1} - P_i| (convex hull of the hodograph)."""
    return 5.0 * float(np.max(np.abs(np.diff(ref_cps_of(c)))))


def accel_bound(c: phfast.PHQuintic) -> float:
    """max |r''| <= 20 max |second differences of P|."""
    return 20.0 * float(np.max(np.abs(np.diff(ref_cps_of(c), 2))))


def dense_min(c: phfast.PHQuintic, ob, n: int = N_DENSE) -> tuple[float, float, float]:
    """(sampled minimum distance, its parameter, sampling error bound).

    With spacing h = 1/(n-1) every t is within h/2 of a sample, the curve
    moves at most max|r'| h / 2 in between and the distance to a set is
    1-Lipschitz, so  sampled - bound <= true minimum <= sampled."""
    t = np.linspace(0.0, 1.0, n)
    d = ref_distance(ob, ref_points(c, t))
    i = int(np.argmin(d))
    return float(d[i]), float(t[i]), speed_bound(c) * 0.5 / (n - 1)


def scene_scale(c, ob) -> float:
    cps = ref_cps_of(c)
    return 1.0 + float(np.max(np.abs(cps))) + max(abs(b) for b in ob.bounds)


def check_certified(c: phfast.PHQuintic, ob, n: int = N_DENSE) -> phfast.Clearance:
    cl = c.clearance(ob)
    sampled, _, bound = dense_min(c, ob, n)
    rnd = 1e-14 * scene_scale(c, ob)  # round-off of the reference evaluation
    assert cl.distance <= sampled + 1e-12, (cl, sampled)
    assert cl.distance >= sampled - bound - rnd, (cl, sampled, bound)
    assert cl.distance >= 0.0
    # The reported point is the curve point at t, at the reported distance.
    assert abs(cplx(cl.point) - ref_points(c, cl.t)) <= 1e-12 * scene_scale(c, ob)
    assert ref_distance(ob, cplx(cl.point))[0] == pytest.approx(cl.distance, abs=1e-9)
    assert cl.intersects == (cl.distance == 0.0)
    assert cl.s == pytest.approx(c.arc_length(cl.t), rel=1e-12, abs=1e-12)
    # A sample inside the obstacle by more than round-off: they intersect.
    # (Exact tangency is decided by round-off either way.)
    t = np.linspace(0.0, 1.0, n)
    if np.max(ref_depth(ob, ref_points(c, t))) > 1e-9 * scene_scale(c, ob):
        assert cl.intersects
    return cl


def obstacles_around(c: phfast.PHQuintic, seed: int) -> list:
    """Circles, rectangles and polygons (some rounded) placed near the
    curve, on both sides, at various gaps; some of them hit it."""
    rng = np.random.default_rng(seed)
    L = c.length
    out = []
    for t0 in (0.15, 0.5, 0.85):
        p = c.point(t0)
        n = c.normal(t0)
        for side in (1.0, -1.0):
            size = rng.uniform(0.05, 0.3) * L
            gap = rng.uniform(-0.05, 0.3) * L
            q = p + side * n * (size + gap)
            kind = rng.integers(0, 4)
            rounding = float(rng.choice([0.0, 0.0, 0.1 * size]))
            if kind == 0:
                out.append(Circle(tuple(q), size))
            elif kind == 1:
                out.append(Rectangle(tuple(q), 1.6 * size, 0.9 * size, rng.uniform(-3, 3), rounding))
            elif kind == 2:
                k = rng.integers(3, 8)
                ang = np.sort(rng.uniform(0, 2 * np.pi, k))
                ang = 2 * np.pi * (np.arange(k) + 0.7 * (ang / (2 * np.pi))) / k
                rad = rng.uniform(0.4, 1.0, k) * size
                out.append(Polygon([tuple(q + r * np.array([math.cos(a), math.sin(a)])) for r, a in zip(rad, ang)], rounding))
            else:
                s = size / 2
                out.append(Polygon([tuple(q + s * np.array(v)) for v in [(0, 0), (2, 0), (2, 0.5), (0.5, 0.5), (0.5, 2), (0, 2)]], rounding))
    return out


# ---------------------------------------------------------------------------
# Certified clearance against dense brute force
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("idx", range(len(SAMPLE_CURVES)), ids=SAMPLE_IDS)
def test_clearance_matches_dense_sampling(idx):
    c = SAMPLE_CURVES[idx]
    obs = obstacles_around(c, idx)
    results = [check_certified(c, ob) for ob in obs]
    assert any(not r.intersects for r in results)


def test_obstacles_around_cover_hits_misses_and_kinds():
    kinds, hits, misses = set(), 0, 0
    for idx, c in enumerate(SAMPLE_CURVES):
        for ob in obstacles_around(c, idx):
            kinds.add((type(ob).__name__, getattr(ob, "rounding", 0.0) > 0))
            cl = c.clearance(ob)
            hits += cl.intersects
            misses += not cl.intersects
    assert hits >= 3 and misses >= 30
    assert {("Circle", False), ("Rectangle", False), ("Rectangle", True), ("Polygon", False), ("Polygon", True)} <= kinds


@given(generators(), st.floats(0.01, 1.5), st.floats(0.05, 0.95), st.floats(-1.0, 1.0), st.floats(0.05, 2.0), st.integers(0, 3), st.floats(-3, 3))
def test_clearance_matches_dense_sampling_random(gen, phi, t0, side, size, kind, angle):
    # Generic position (turned by phi); exact axis-parallel end tangents
    # (a root at an end of an isolating interval) have their own tests below.
    p0, w = gen
    c = P(p0, [z * cmath.exp(1j * phi) for z in w])
    q = c.point(t0) + c.normal(t0) * (side * 2.0 + math.copysign(size, side))
    ob = [
        Circle(tuple(q), size),
        Rectangle(tuple(q), 2 * size, size, angle),
        Rectangle(tuple(q), size, size, angle, 0.3 * size),
        Polygon([tuple(q + size * np.array(v)) for v in [(0, 0), (2, 0), (2, 0.5), (0.5, 0.5), (0.5, 2), (0, 2)]]),
    ][kind]
    check_certified(c, ob, 100_001)


def test_clearance_matches_shapely_polyline():
    pytest.importorskip("shapely")
    from shapely.geometry import LineString, Point
    from shapely.geometry import Polygon as SPolygon

    n = 20_001
    t = np.linspace(0.0, 1.0, n)
    for idx, c in enumerate(SAMPLE_CURVES):
        z = ref_points(c, t)
        line = LineString(np.column_stack([z.real, z.imag]))
        # The chord of each piece is within max|r''| h^2 / 8 of the curve.
        dev = accel_bound(c) / (8.0 * (n - 1) ** 2)
        for ob in obstacles_around(c, 100 + idx):
            if isinstance(ob, Circle):
                want = max(0.0, line.distance(Point(ob.center)) - ob.radius)
            else:
                want = max(0.0, line.distance(SPolygon(_base_vertices(ob))) - ob.rounding)
            got = c.clearance(ob).distance
            assert abs(got - want) <= dev + 1e-11 * scene_scale(c, ob), (idx, ob, got, want, dev)


# ---------------------------------------------------------------------------
# Hand-made cases
# ---------------------------------------------------------------------------
LINE = P((0.0, 0.0), [math.sqrt(10.0)] * 3)  # r(t) = (10 t, 0), exactly straight


def test_straight_reference_curve_is_straight():
    t = np.linspace(0, 1, 11)
    np.testing.assert_allclose(ref_points(LINE, t), 10 * t, atol=1e-14)


def test_tangent_circle_touching_straight_path():
    cl = LINE.clearance(Circle((5.0, 1.0), 1.0))
    assert cl.distance <= 1e-9
    assert cl.point == pytest.approx((5.0, 0.0), abs=1e-6)
    # Just off: the exact gap is reported.
    for gap in (1e-12, 1e-9, 1e-6, 0.25):
        cl = LINE.clearance(Circle((5.0, 1.0 + gap), 1.0))
        assert cl.distance == pytest.approx(gap, abs=1e-9)
        assert not cl.intersects or gap < 1e-9
        assert cl.t == pytest.approx(0.5, abs=1e-6)
    # From below, with a rectangle whose edge touches the path.
    cl = LINE.clearance(Rectangle((5.0, -1.0), 2.0, 2.0))
    assert cl.distance <= 1e-9 and cl.point[0] == pytest.approx(4.0, abs=1e-9)


@pytest.mark.parametrize("idx", [0, 1, 3, 4, 6])
@pytest.mark.parametrize("t0", [0.3, 0.6])
def test_tangent_circle_touching_curved_path(idx, t0):
    """A circle on the convex side of the curve, touching it at r(t0)."""
    c = SAMPLE_CURVES[idx]
    kappa = c.curvature(t0)
    n = c.normal(t0) * (1.0 if kappa <= 0 else -1.0)  # away from the centre of curvature
    R = 0.05 * c.length
    ob = Circle(tuple(c.point(t0) + R * n), R)
    _, ts, _ = dense_min(c, ob)
    if abs(ts - t0) > 1e-3:
        pytest.skip("the curve comes back near the circle elsewhere")
    cl = c.clearance(ob)
    assert cl.distance <= 1e-9
    assert cl.t == pytest.approx(t0, abs=1e-4)


def test_crossing_reports_first_entry_circle():
    ob = Circle((5.0, 0.5), 1.0)
    cl = LINE.clearance(ob)
    assert cl.intersects and cl.distance == 0.0
    x0 = 5.0 - math.sqrt(1 - 0.25)
    assert cl.point[0] == pytest.approx(x0, abs=1e-12) and cl.t == pytest.approx(x0 / 10, abs=1e-12)
    for idx, c in enumerate(SAMPLE_CURVES):
        ob = Circle(tuple(c.point(0.5)), 0.1 * c.length)
        cl = c.clearance(ob)
        assert cl.intersects and cl.distance == 0.0
        _check_first_entry(c, ob, cl.t)


def _check_first_entry(c, ob, t):
    """r(t) is on the obstacle's boundary and no earlier point is inside."""
    z = cplx(c.point(t))
    d_out = ref_distance(ob, z)[0]
    assert d_out <= 1e-9
    if t > 0:
        before = ref_distance(ob, ref_points(c, np.linspace(0.0, t, 20_001)[:-1]))
        assert np.all(before > 0.0)


@pytest.mark.parametrize(
    "ob",
    [
        Rectangle((5.0, 0.3), 2.0, 2.0),
        Rectangle((5.0, 0.3), 2.0, 2.0, 0.7),
        Polygon([(3, -1), (6, -1), (6, 2), (4.5, 0.5), (3, 2)]),
    ],
    ids=["rect", "rotated-rect", "nonconvex"],
)
def test_crossing_reports_first_entry_polygon(ob):
    cl = LINE.clearance(ob)
    assert cl.intersects and cl.distance == 0.0
    _check_first_entry(LINE, ob, cl.t)


# Regression (found by this suite): for a rounded polygon, clearance() used to
# report where the curve crosses the BASE polygon, not its first entry into
# the inflated obstacle.
@pytest.mark.parametrize(
    "ob",
    [Rectangle((5.0, 0.0), 2.0, 2.0).inflated(1.0), Polygon([(2, 0), (3, -1), (4, 0), (3, 1)]).inflated(0.5)],
    ids=["rounded-rect", "rounded-diamond"],
)
def test_crossing_reports_first_entry_rounded_polygon(ob):
    # Rectangle [4, 6] x [-1, 1] inflated by 1: the line y = 0 enters at x = 3.
    cl = LINE.clearance(ob)
    assert cl.intersects and cl.distance == 0.0
    _check_first_entry(LINE, ob, cl.t)


def test_first_contact_enters_a_rounded_polygon_at_its_boundary():
    """first_contact(margin=0) is correct for the same rounded obstacle (it is
    the reference the clearance should agree with)."""
    ob = Rectangle((5.0, 0.0), 2.0, 2.0).inflated(1.0)
    t, pt = LINE.first_contact(ob, 0.0)
    assert pt == pytest.approx((3.0, 0.0), abs=1e-12) and t == pytest.approx(0.3, abs=1e-12)




# Regressions (found by this suite): poly::roots_in used to miss a root when
# the polynomial vanishes exactly at an end of an isolating interval. That
# happens whenever r'(0) or r'(1) is exactly parallel to an edge (heading 0
# and an axis-aligned rectangle), the start lies on an edge's line, or a
# circle centre lies on an end normal: clearance was overestimated, crossings
# missed and first_contact returned None.
def test_clearance_below_a_horizontal_edge_with_horizontal_end_tangents():
    # r'(0) = 1 and r'(1) = -1 are horizontal; y(t) = 2t^2 - 2t^3 - t^4 + 6t^5/5
    # peaks at t = 2/3 with y = 52/243 + ... = 0.2567901234567901.
    c = P((0.0, 0.0), [1.0, 1.0 + 1.0j, -1.0j])
    ob = Rectangle((0.0, 1.525), 4.0, 2.0)  # bottom edge y = 0.525, x in [-2, 2]
    t = 2.0 / 3.0
    y_max = 2 * t**2 - 2 * t**3 - t**4 + 1.2 * t**5
    cl = c.clearance(ob)
    assert cl.distance == pytest.approx(0.525 - y_max, abs=1e-9)  # was 0.2701782 instead of 0.2682099
    assert cl.t == pytest.approx(t, abs=1e-6)


def test_curve_ending_inside_an_axis_aligned_rectangle_intersects():
    # Starts at (0, 0) heading east, on the line of the rectangle's top edge
    # y = 0; ends at (5, -0.5), inside [4, 6] x [-2, 0].
    c = P.from_poses((0.0, 0.0, 0.0), (5.0, -0.5, -math.pi / 2))
    ob = Rectangle((5.0, -1.0), 2.0, 2.0)
    assert ob.distance_to(c.end.position) == 0.0
    cl = c.clearance(ob)
    assert cl.intersects and cl.distance == 0.0  # was distance 0.0539, intersects False


def test_first_contact_of_curve_ending_inside_an_axis_aligned_rectangle():
    c = P.from_poses((0.0, 0.0, 0.0), (5.0, -0.5, -math.pi / 2))
    ob = Rectangle((5.0, -1.0), 2.0, 2.0)
    assert c.first_contact(ob, 0.0) is not None  # was None
    assert phfast.PHPath([c]).first_contact(ob, 0.0) is not None


def test_clearance_circle_centred_on_the_start_normal():
    c = P.from_poses((0.0, 0.0, 0.0), (10.0, 0.0, -math.pi / 2))
    ob = Circle((0.0, 5.0), 1.0)  # (r(0) - centre) . r'(0) = 0 exactly
    check_certified(c, ob)  # was 4.0 (the start); dense minimum 3.99556 at t = 0.0725


def test_clearance_with_goal_heading_parallel_to_an_edge():
    c = P.from_poses((0.0, 0.0, 1.0), (10.0, -4.0, 0.0), k0=15.0, k1=5.0)  # r'(1) = (5, 0)
    ob = Rectangle((0.0, 2.7), 80.0, 1.0)  # bottom edge y = 2.2
    y_max = float(np.max(ref_points(c, np.linspace(0.0, 1.0, 200_001)).imag))
    # The exact answer is 2.2 - max y (0.982896); phfast gives 1.045361 at t = 0.25.
    assert c.clearance(ob).distance == pytest.approx(2.2 - y_max, abs=1e-8)


def test_clearance_with_goal_heading_parallel_to_an_edge_turned_slightly():
    """The same scene with the rectangle turned by 1e-12 rad is right."""
    c = P.from_poses((0.0, 0.0, 1.0), (10.0, -4.0, 0.0), k0=15.0, k1=5.0)
    y_max = float(np.max(ref_points(c, np.linspace(0.0, 1.0, 200_001)).imag))
    assert c.clearance(Rectangle((0.0, 2.7), 80.0, 1.0, 1e-12)).distance == pytest.approx(2.2 - y_max, abs=1e-8)


def test_clearance_with_a_flat_horizontal_end():
    # w1 = w2: r'(1) = -0.25 is horizontal and the curvature vanishes there.
    c = P((0.0, 0.0), [1.000001 - 1.34375j, 0.5j, 0.5j])
    ob = Rectangle((0.0, -1.4), 2.0, 1.0)  # top edge y = -0.9
    check_certified(c, ob)  # phfast 0.4772131 at t = 0.5; dense minimum 0.4770033 at t = 0.479


def test_touching_at_an_end_point():
    # Circle externally tangent at the end point r(1) = (10, 0).
    for c, t_end in ((LINE, 1.0), (SAMPLE_CURVES[3], 1.0), (SAMPLE_CURVES[4], 0.0)):
        p, u = c.point(t_end), c.tangent(t_end)
        sgn = 1.0 if t_end == 1.0 else -1.0
        ob = Circle(tuple(p + sgn * 0.5 * u), 0.5)
        cl = c.clearance(ob)
        assert cl.distance <= 1e-9
        assert cl.t == pytest.approx(t_end, abs=1e-6)
        far = Circle(tuple(p + sgn * 0.6 * u), 0.5)
        assert c.clearance(far).distance == pytest.approx(0.1, abs=1e-9)
        assert c.clearance(far).t == pytest.approx(t_end, abs=1e-12)
    # A rectangle whose edge passes through the end point (10, 0).
    cl = LINE.clearance(Rectangle((11.0, 0.0), 2.0, 2.0))
    assert cl.distance == 0.0 and cl.intersects and cl.t == pytest.approx(1.0, abs=1e-12)
    cl = LINE.clearance(Rectangle((11.0 + 1e-3, 0.0), 2.0, 2.0))
    assert cl.distance == pytest.approx(1e-3, abs=1e-12) and cl.t == 1.0


def test_obstacle_containing_an_end_point():
    for ob in (Circle((0.5, 0.2), 1.0), Rectangle((0.0, 0.0), 1.0, 1.0), Polygon([(-1, -1), (1, -1), (1, 1), (0.5, 0), (-1, 1)])):
        cl = LINE.clearance(ob)
        assert cl.intersects and cl.distance == 0.0 and cl.t == 0.0 and cl.point == (0.0, 0.0)
    # The end point inside (the start outside): the first entry is reported.
    for ob in (Circle((10.0, 0.2), 1.0), Rectangle((10.0, 0.0), 1.0, 1.0), Polygon([(9, -1), (11, -1), (11, 1), (9.5, 0), (9, 1)])):
        cl = LINE.clearance(ob)
        assert cl.intersects and cl.distance == 0.0 and cl.t < 1.0
        _check_first_entry(LINE, ob, cl.t)


@pytest.mark.parametrize("idx", range(len(SAMPLE_CURVES)), ids=SAMPLE_IDS)
def test_obstacle_containing_the_whole_curve(idx):
    c = SAMPLE_CURVES[idx]
    xy = c.control_points
    mid = tuple(xy.mean(axis=0))
    big = 3.0 * float(np.max(np.abs(xy - mid))) + 1.0
    for ob in (Circle(mid, big), Rectangle(mid, 2 * big, 2 * big, 0.3), Polygon([(mid[0] + big * math.cos(a), mid[1] + big * math.sin(a)) for a in np.linspace(0, 2 * np.pi, 7)[:-1]])):
        cl = c.clearance(ob)
        assert cl.intersects and cl.distance == 0.0 and cl.t == 0.0
        assert cl.point == pytest.approx(c.p0, abs=1e-12)


def test_non_convex_l_polygon_with_the_curve_in_its_notch():
    L = Polygon([(0, 0), (10, 0), (10, 2), (2, 2), (2, 10), (0, 10)])
    c = P.from_poses((3.5, 9.0, -math.pi / 2), (9.0, 3.5, 0.0))
    z = ref_points(c, np.linspace(0, 1, 1001))
    assert np.all(z.real > 2.0) and np.all(z.imag > 2.0), "the curve must lie in the notch"
    # The curve is inside the polygon's convex hull, but does not touch it.
    cl = check_certified(c, L)
    assert not cl.intersects and cl.distance > 0.5
    want = float(np.min(np.minimum(z.real, z.imag) - 2.0))
    assert cl.distance == pytest.approx(want, abs=1e-2)
    assert c.clearance(L.inflated(cl.distance + 0.1)).intersects
    assert c.clearance(L.inflated(cl.distance - 0.1)).distance == pytest.approx(0.1, abs=1e-9)
    # The reflex corner (2, 2) is the nearest feature for a curve round it.
    d = P.from_poses((2.5, 9.0, -math.pi / 2), (9.0, 2.5, 0.0), k0=4.0, k1=4.0)
    check_certified(d, L)


# ---------------------------------------------------------------------------
# Properties
# ---------------------------------------------------------------------------
@st.composite
def scenes(draw, generic: bool = False):
    """(curve, obstacle) with the obstacle near the curve. With generic=True
    the curve is turned by an irregular angle and the obstacle placed away
    from the curve's ends, so that no end tangent is exactly parallel to an
    (axis-aligned) edge and no centre lies exactly on an end normal."""
    p0, w = draw(generators())
    if generic:
        rot = cmath.exp(1j * draw(st.floats(0.01, 1.5)))
        w = [z * rot for z in w]
    c = P(p0, w)
    t0 = draw(st.floats(0.02, 0.98) if generic else st.floats(0.0, 1.0))
    off = draw(st.floats(-3.0, 3.0))
    size = draw(st.floats(0.1, 2.0))
    q = tuple(c.point(t0) + c.normal(t0) * off)
    kind = draw(st.integers(0, 2))
    if kind == 0:
        ob = Circle(q, size)
    elif kind == 1:
        ob = Rectangle(q, size, 2 * size, draw(st.floats(-3, 3)), draw(st.sampled_from([0.0, 0.2])))
    else:
        ob = Polygon([(q[0] + size * x, q[1] + size * y) for x, y in [(0, 0), (2, 0), (2, 0.5), (0.5, 0.5), (0.5, 2), (0, 2)]])
    return c, ob


def _check_translation(scene, dx, dy):
    c, ob = scene
    a = c.clearance(ob)
    moved = P((c.p0[0] + dx, c.p0[1] + dy), c.w)
    b = moved.clearance(ob.translated(dx, dy))
    assert abs(a.distance - b.distance) <= 1e-9 * max(1.0, a.distance, b.distance)
    if a.intersects != b.intersects:
        # Only exact touching may be decided differently by round-off: then
        # both are ~0 and the curve does not really enter the obstacle.
        assert max(a.distance, b.distance) <= 1e-9
        depth = ref_depth(ob, ref_points(c, np.linspace(0.0, 1.0, 20_001)))
        assert np.max(depth) <= 1e-9 * scene_scale(c, ob)


# The properties are drawn in generic position (scenes(generic=True)); exact
# edge-parallel end tangents have their own regression tests.
@given(scenes(generic=True), st.floats(-100, 100), st.floats(-100, 100))
def test_clearance_is_translation_invariant(scene, dx, dy):
    _check_translation(scene, dx, dy)


def test_translation_invariance_when_the_start_lies_on_an_edge_line():
    # Moving the whole scene up by 1e-13 m used to turn "clear by 0.054 m"
    # into "intersects" (the end point (5, -0.5) is inside [4, 6] x [-2, 0]).
    c = P.from_poses((0.0, 0.0, 0.0), (5.0, -0.5, -math.pi / 2))
    ob = Rectangle((5.0, -1.0), 2.0, 2.0)
    a = c.clearance(ob)
    b = P((0.0, 1e-13), c.w).clearance(ob.translated(0.0, 1e-13))
    assert b.intersects
    assert a.intersects == b.intersects and a.distance == pytest.approx(b.distance, abs=1e-9)


@given(scenes(generic=True), st.floats(0.0, 3.0))
def test_inflating_lowers_clearance_by_exactly_d(scene, d):
    c, ob = scene
    base = c.clearance(ob).distance
    assume(abs(base - d) > 1e-7)
    grown = c.clearance(ob.inflated(d))
    if base > d:
        assert grown.distance == pytest.approx(base - d, abs=1e-9)
        assert not grown.intersects
    else:
        assert grown.distance == 0.0 and grown.intersects


@given(scenes(generic=True), st.floats(0.01, 1.0))
def test_first_contact_at_margin(scene, extra):
    c, ob = scene
    clear = c.clearance(ob).distance
    start = ref_distance(ob, cplx(c.point(0.0)))[0]
    # margin above the clearance: there is a first contact.
    margin = clear + extra
    assume(start > margin + 1e-6)
    res = c.first_contact(ob, margin)
    assert res is not None
    t, pt = res
    assert 0.0 <= t <= 1.0
    assert abs(cplx(pt) - ref_points(c, t)) <= 1e-12 * scene_scale(c, ob)
    assert ref_distance(ob, cplx(pt))[0] == pytest.approx(margin, abs=1e-9)
    before = ref_distance(ob, ref_points(c, np.linspace(0.0, t, 20_001)[:-1]))
    assert np.all(before > margin - 1e-9)
    # margin below the clearance: no contact at all.
    if clear > 0.02:
        assert c.first_contact(ob, clear - 0.01) is None
        assert c.first_contact(ob, clear * (1 - 1e-6)) is None


def test_first_contact_hand_made():
    ob = Circle((5.0, 2.0), 1.0)  # clearance 1 from the line y = 0
    t, pt = LINE.first_contact(ob, 1.5)
    x = 5.0 - math.sqrt(2.5**2 - 2.0**2)
    assert pt == pytest.approx((x, 0.0), abs=1e-12) and t == pytest.approx(x / 10, abs=1e-12)
    assert LINE.first_contact(ob, 0.999) is None
    assert LINE.first_contact(ob) is None
    # The start within the margin: t = 0.
    assert LINE.first_contact(Circle((-1.0, 0.0), 0.5), 0.6) == (0.0, (0.0, 0.0))
    r = Rectangle((5.0, 2.0), 2.0, 2.0)  # [4, 6] x [1, 3]
    assert LINE.first_contact(r, 0.5) is None  # its clearance is 1
    t, pt = LINE.first_contact(r, 1.5)  # reaches the corner (4, 1) first
    x = 4.0 - math.sqrt(1.5**2 - 1.0)
    assert pt == pytest.approx((x, 0.0), abs=1e-12) and t == pytest.approx(x / 10, abs=1e-12)
    # A rotated square met edge-first: its lower corner points at the line.
    d = Polygon([(5.0, 1.0), (6.0, 2.0), (5.0, 3.0), (4.0, 2.0)])
    t, pt = LINE.first_contact(d, 2.0)
    # Edge (4, 2)-(5, 1) has outward normal (-1, -1)/sqrt 2; its offset line
    # by 2 meets y = 0 at x = 6 - 2 sqrt 2, which projects inside the edge.
    x = 6.0 - 2.0 * math.sqrt(2.0)
    assert pt == pytest.approx((x, 0.0), abs=1e-12)


@pytest.mark.parametrize("margin, exc", [(-0.1, InvalidInputError), (math.nan, InvalidInputError), (math.inf, InvalidInputError), ("1", TypeError)])
def test_first_contact_validation(margin, exc):
    with pytest.raises(exc):
        LINE.first_contact(Circle((5, 2), 1), margin)


# ---------------------------------------------------------------------------
# Batch queries
# ---------------------------------------------------------------------------
def _batch_obstacles():
    obs = []
    for idx, c in enumerate(SAMPLE_CURVES[:5]):
        obs.extend(obstacles_around(c, 200 + idx)[:3])
    obs.append(Circle((500.0, 500.0), 1.0))
    return obs


def test_clearance_matrix_equals_single_calls():
    obs = _batch_obstacles()
    m = phfast.clearance_matrix(SAMPLE_CURVES, obs)
    assert m.shape == (len(SAMPLE_CURVES), len(obs)) and m.dtype == np.float64
    single = np.array([[c.clearance(o).distance for o in obs] for c in SAMPLE_CURVES])
    assert np.array_equal(m, single)
    d, i = phfast.min_clearance(SAMPLE_CURVES, obs)
    assert np.array_equal(d, single.min(axis=1))
    assert np.array_equal(i, single.argmin(axis=1))  # the first on ties
    assert i.dtype == np.int64
    # A QuinticBatch is accepted too, with the same results.
    starts = np.array([[0, 0, 0], [1, 2, 0.5], [-3, 4, 2.0]], dtype=float)
    goals = np.array([[10, 5, 1.0], [8, -2, -0.5], [3, 9, 0.0]], dtype=float)
    batch = phfast.poses_batch(starts, goals)
    mb = phfast.clearance_matrix(batch, obs)
    assert np.array_equal(mb, np.array([[c.clearance(o).distance for o in obs] for c in batch.to_list()]))


def test_clearance_matrix_cutoff():
    obs = _batch_obstacles()
    full = phfast.clearance_matrix(SAMPLE_CURVES, obs)
    for cutoff in (0.0, 0.5, 3.0):
        cut = phfast.clearance_matrix(SAMPLE_CURVES, obs, cutoff=cutoff)
        skipped = np.isinf(cut)
        assert np.array_equal(cut[~skipped], full[~skipped])
        assert np.all(full[skipped] > cutoff)
        assert np.all(cut[full <= cutoff] == full[full <= cutoff])
        assert skipped.any()
    assert np.isinf(phfast.clearance_matrix(SAMPLE_CURVES, obs, cutoff=0.5)[:, -1]).all()  # the far circle
    with pytest.raises(InvalidInputError, match="cutoff"):
        phfast.clearance_matrix(SAMPLE_CURVES, obs, cutoff=-1.0)


def test_batch_edge_cases_and_validation():
    d, i = phfast.min_clearance(SAMPLE_CURVES, [])
    assert np.all(np.isinf(d)) and np.all(i == -1)
    assert phfast.clearance_matrix(SAMPLE_CURVES, []).shape == (len(SAMPLE_CURVES), 0)
    assert phfast.clearance_matrix([], [Circle((0, 0), 1)]).shape == (0, 1)
    with pytest.raises(TypeError, match="obstacles"):
        phfast.clearance_matrix(SAMPLE_CURVES, [Circle((0, 0), 1), "x"])
    with pytest.raises(TypeError, match="curves"):
        phfast.clearance_matrix([LINE, 3], [Circle((0, 0), 1)])
    with pytest.raises(TypeError, match="obstacle"):
        LINE.clearance((0, 0, 1))
    with pytest.raises(TypeError, match="obstacles"):
        phfast.min_clearance(SAMPLE_CURVES, None)


# ---------------------------------------------------------------------------
# Paths
# ---------------------------------------------------------------------------
PATH = phfast.PHPath.through_poses([(0, 0, 0), (8, 4, 1.0), (14, 2, -0.8), (20, 6, 0.3)])


def _path_dense(path, n_per=50_001):
    """Independent dense samples of every segment, with (segment, t)."""
    zs, segs, ts, bound = [], [], [], 0.0
    t = np.linspace(0.0, 1.0, n_per)
    for k, c in enumerate(path.segments):
        zs.append(ref_points(c, t))
        segs.append(np.full(n_per, k))
        ts.append(t)
        bound = max(bound, speed_bound(c) * 0.5 / (n_per - 1))
    return np.concatenate(zs), np.concatenate(segs), np.concatenate(ts), bound


def test_path_clearance_matches_dense_sampling():
    z, segs, ts, bound = _path_dense(PATH)
    obs = [
        Circle((6.0, 6.5), 1.0),
        Rectangle((14.0, -1.0), 3.0, 1.0, 0.2),
        Polygon([(9, 9), (12, 9), (12, 11), (10, 10), (9, 11)], 0.3),
        Circle((14.0, 2.5), 0.5),  # crosses the path
        Rectangle((8.0, 4.0), 30.0, 0.4, 0.1),  # crosses several segments
    ]
    for ob in obs:
        cl = PATH.clearance(ob)
        d = ref_distance(ob, z)
        sampled = float(d.min())
        assert cl.distance <= sampled + 1e-12
        assert cl.distance >= sampled - bound - 1e-13
        assert PATH.point_at_length(cl.s) == pytest.approx(cl.point, abs=1e-9)
        seg = PATH.segments[cl.segment]
        assert seg.point(cl.t) == pytest.approx(cl.point, abs=1e-12)
        assert cl.s == pytest.approx(PATH.breakpoints[cl.segment] + seg.arc_length(cl.t), abs=1e-12)
        if cl.intersects:
            # The first contact along the whole path: nothing before it is inside.
            first = int(np.argmax(d == 0.0))
            assert (segs[first], ts[first]) >= (cl.segment, cl.t - 1e-4)
            before = (segs < cl.segment) | ((segs == cl.segment) & (ts < cl.t - 1e-9))
            assert np.all(d[before] > 0.0)
        else:
            assert sampled > 0.0
    dist, j = PATH.min_clearance(obs)
    singles = [PATH.clearance(o).distance for o in obs]
    assert dist == min(singles) and j == int(np.argmin(singles))
    assert PATH.min_clearance(obs[:3]) == (min(singles[:3]), int(np.argmin(singles[:3])))
    assert PATH.min_clearance([]) == (math.inf, -1)


def test_path_clearance_equals_segment_minimum():
    ob = Circle((10.0, 8.0), 1.0)
    per = [c.clearance(ob).distance for c in PATH.segments]
    cl = PATH.clearance(ob)
    assert cl.distance == min(per) and cl.segment == int(np.argmin(per))
    # A one-segment path and its curve agree.
    c = SAMPLE_CURVES[3]
    ob = Circle((20.0, 20.0), 2.0)
    a, b = phfast.PHPath([c]).clearance(ob), c.clearance(ob)
    assert (a.distance, a.t, a.point, a.intersects, a.s) == (b.distance, b.t, b.point, b.intersects, b.s)


def test_path_first_contact():
    ob = Circle((14.0, 6.0), 1.0)
    clear = PATH.clearance(ob).distance
    assert PATH.first_contact(ob, clear * 0.999) is None
    seg, t, s, pt = PATH.first_contact(ob, clear + 0.5)
    assert ref_distance(ob, cplx(pt))[0] == pytest.approx(clear + 0.5, abs=1e-9)
    assert PATH.point_at_length(s) == pytest.approx(pt, abs=1e-9)
    ss = np.linspace(0.0, s, 20_001)[:-1]
    pts = PATH.point_at_length(ss)
    assert np.all(ref_distance(ob, pts[:, 0] + 1j * pts[:, 1]) > clear + 0.5 - 1e-9)


# ---------------------------------------------------------------------------
# Offsets
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("idx", range(len(SAMPLE_CURVES)), ids=SAMPLE_IDS)
def test_offset_is_curve_moved_along_normal(idx):
    c = SAMPLE_CURVES[idx]
    t = np.linspace(0.0, 1.0, 101)
    cps = ref_cps_of(c)
    h = ref_derivative(cps, t, 1)
    normal = 1j * h / np.abs(h)  # own normal: tangent turned left
    for d in (-0.7, -0.05, 0.3, 2.0):
        o = c.offset(d)
        assert o.distance == d
        w = o.weights
        assert w.shape == (10,) and np.all(w > 0)
        assert o.points.shape == (10, 2)
        got = o.point(t)
        want = c.point(t) + d * c.normal(t)
        scale = np.abs(want[:, 0] + 1j * want[:, 1]) + 1.0
        err = np.hypot(*(got - want).T)
        assert np.all(err <= 1e-12 * scale)
        ind = ref_points(c, t) + d * normal
        assert np.all(np.abs(got[:, 0] + 1j * got[:, 1] - ind) <= 1e-12 * (np.abs(ind) + 1.0))
        # Scalar evaluation agrees with array evaluation.
        assert np.array_equal(o.point(0.37), o.point(np.array([0.37]))[0])
        # End points of the rational Bezier form are exact offsets.
        assert o.points[0] == pytest.approx(want[0], abs=1e-12 * scale[0])
        assert o.points[-1] == pytest.approx(want[-1], abs=1e-12 * scale[-1])


@pytest.mark.parametrize("idx", range(len(SAMPLE_CURVES)), ids=SAMPLE_IDS)
def test_offset_points_are_at_distance_d_from_the_curve(idx):
    c = SAMPLE_CURVES[idx]
    rho = 1.0 / c.max_curvature  # smallest radius of curvature
    d_abs = min(0.2 * rho, 0.05 * c.length)
    t_dense = np.linspace(0.0, 1.0, 200_001)
    z = ref_points(c, t_dense)
    dt = t_dense[1]
    for d in (d_abs, -d_abs):
        o = c.offset(d)
        for t in np.linspace(0.02, 0.98, 25):
            q = o.point(t)
            q = complex(q[0], q[1])
            dist = np.abs(z - q)
            i = int(np.argmin(dist))
            # Refine around the nearest sample.
            loc = np.linspace(max(0.0, t_dense[i] - dt), min(1.0, t_dense[i] + dt), 2001)
            best = float(np.min(np.abs(ref_points(c, loc) - q)))
            assert best == pytest.approx(abs(d), abs=1e-9), (t, d, best)
            assert t_dense[i] == pytest.approx(t, abs=1e-3)  # the foot point is r(t)


def test_offset_validation():
    with pytest.raises(InvalidInputError, match=r"\bd\b|offset"):
        LINE.offset(math.nan)
    with pytest.raises(InvalidInputError):
        LINE.offset(math.inf)
    with pytest.raises(TypeError, match=r"\bd\b"):
        LINE.offset("1")
    with pytest.raises(TypeError, match=r"\bd\b"):
        LINE.offset(True)
    with pytest.raises(InvalidInputError, match="stationary"):
        P((0.0, 0.0), [1.0, 0.0, -1.0]).offset(0.1)  # w(1/2) = 0
    # d = 0 is the curve itself.
    t = np.linspace(0, 1, 11)
    np.testing.assert_allclose(LINE.offset(0.0).point(t), LINE.point(t), atol=1e-14)
    with pytest.raises(InvalidInputError, match="t"):
        LINE.offset(0.5).point(1.5)


# ---------------------------------------------------------------------------
# Near contact and the cutoff (issue 12): refined brute force, same verdicts
# ---------------------------------------------------------------------------
def refined_min(c: phfast.PHQuintic, ob, n: int = 20_001) -> float:
    """Minimum distance by dense sampling, then golden-section refinement
    around every sampled local minimum (numpy only, no polynomials)."""
    t = np.linspace(0.0, 1.0, n)
    d = ref_distance(ob, ref_points(c, t))
    best = float(min(d[0], d[-1]))
    g = 0.5 * (math.sqrt(5.0) - 1.0)
    f = lambda u: float(ref_distance(ob, ref_points(c, np.array([u])))[0])  # noqa: E731
    for i in np.nonzero((d[1:-1] <= d[:-2]) & (d[1:-1] <= d[2:]))[0] + 1:
        a, b = t[i - 1], t[i + 1]
        for _ in range(80):
            x, y = b - g * (b - a), a + g * (b - a)
            if f(x) <= f(y):
                b = y
            else:
                a = x
        best = min(best, f(0.5 * (a + b)))
    return best


@pytest.mark.parametrize("idx", range(0, len(SAMPLE_CURVES), 2), ids=SAMPLE_IDS[::2])
@pytest.mark.parametrize("gap_rel", [1e-6, 1e-3, 0.2])
def test_near_contact_clearance_matches_refined_brute_force(idx, gap_rel):
    """Small gaps, where the distance is a small difference of large
    coordinates: circles, convex and non-convex polygons, also moved far
    from the origin."""
    base = SAMPLE_CURVES[idx]
    L = base.length
    for shift in (0.0, 700.0):
        p0, w = base.p0, base.w
        c = P((p0[0] + shift, p0[1] - shift), w) if shift else base
        for t0 in (0.3, 0.72):
            p = np.array(c.point(t0))
            n = np.array(c.normal(t0))
            size = 0.2 * L
            gap = gap_rel * L
            q = p + n * (size + gap)
            obs = [
                Circle(tuple(q), size),
                Polygon([tuple(p + n * gap + size * np.array(v)) for v in [(-1, 0.0), (1, 0.0), (0.3, 1.5)]]) if n[1] >= 0 else None,
                Rectangle(tuple(p + n * (gap + 0.5 * size)), size, size, math.atan2(n[1], n[0])),
            ]
            for ob in obs:
                if ob is None:
                    continue
                cl = c.clearance(ob)
                if cl.intersects:
                    continue
                ref = refined_min(c, ob)
                scale = scene_scale(c, ob)
                assert abs(cl.distance - ref) <= 1e-9 * ref + 1e-14 * scale, (idx, shift, t0, type(ob).__name__, cl.distance, ref)


def test_min_clearance_cutoff_gives_the_same_verdicts():
    """With a cutoff, curves within it get the exact minimum and index of
    the full query, bit for bit; the others a lower bound above it."""
    rng = np.random.default_rng(12)
    n = 400
    starts = np.column_stack([rng.uniform(0, 200, n), rng.uniform(0, 200, n), rng.uniform(-3, 3, n)])
    ang = starts[:, 2] + rng.uniform(-1, 1, n)
    chord = rng.uniform(5, 30, n)
    goals = np.column_stack([starts[:, 0] + chord * np.cos(ang), starts[:, 1] + chord * np.sin(ang), starts[:, 2] + rng.uniform(-1.5, 1.5, n)])
    curves = phfast.poses_batch(starts, goals)
    obs = []
    for k in range(60):
        q = rng.uniform(0, 200, 2)
        r = rng.uniform(2, 6)
        if k % 3 == 0:
            obs.append(Circle(tuple(q), r))
        elif k % 3 == 1:
            obs.append(Polygon([tuple(q + r * np.array([math.cos(a), math.sin(a)])) for a in np.linspace(0, 2 * np.pi, 8, endpoint=False) + k]))
        else:
            obs.append(Rectangle(tuple(q), r, 0.5 * r, float(k), 0.3))
    d_full, i_full = phfast.min_clearance(curves, obs)
    m = phfast.clearance_matrix(curves, obs)
    assert np.array_equal(d_full, m.min(axis=1)) and np.array_equal(i_full, m.argmin(axis=1))
    for cutoff in (0.0, 0.5, 2.0, 8.0):
        d_cut, i_cut = phfast.min_clearance(curves, obs, cutoff=cutoff)
        near = d_full <= cutoff
        assert near.any() and (~near).any()
        assert np.array_equal(d_cut[near], d_full[near]) and np.array_equal(i_cut[near], i_full[near])
        assert np.all(d_cut[~near] > cutoff) and np.all(d_cut[~near] <= d_full[~near] + 1e-12)
