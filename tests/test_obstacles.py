"""Obstacles (Circle, Rectangle, Polygon, MovingObstacle): construction and
validation, value semantics, enclosing circles against brute force,
inflation, point queries against an independent numpy implementation and
against shapely, shapely conversion, non-convex and clockwise polygons."""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import phfast
from phfast import Circle, InvalidInputError, MovingObstacle, Polygon, Rectangle

L_SHAPE = [(0.0, 0.0), (4.0, 0.0), (4.0, 1.0), (1.0, 1.0), (1.0, 4.0), (0.0, 4.0)]
SQUARE = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
# A comb: deep, narrow notches (strongly non-convex).
COMB = [(0, 0), (5, 0), (5, 3), (4, 3), (4, 1), (3, 1), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3), (0, 3)]


# ---------------------------------------------------------------------------
# Independent reference point queries (numpy, from the definitions)
# ---------------------------------------------------------------------------
def signed_area(verts) -> float:
    v = np.asarray(verts, dtype=float)
    x, y = v[:, 0], v[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def ref_boundary_distance(pts, verts) -> np.ndarray:
    """Distance from each point (N, 2) to the closed polygonal ring."""
    p = np.atleast_2d(np.asarray(pts, dtype=float))
    v = np.asarray(verts, dtype=float)
    best = np.full(len(p), np.inf)
    for a, b in zip(v, np.roll(v, -1, axis=0)):
        e = b - a
        u = np.clip(((p - a) @ e) / (e @ e), 0.0, 1.0)
        q = a + u[:, None] * e
        best = np.minimum(best, np.hypot(p[:, 0] - q[:, 0], p[:, 1] - q[:, 1]))
    return best


def ref_inside(pts, verts) -> np.ndarray:
    """Even-odd rule."""
    p = np.atleast_2d(np.asarray(pts, dtype=float))
    v = np.asarray(verts, dtype=float)
    inside = np.zeros(len(p), dtype=bool)
    for a, b in zip(v, np.roll(v, -1, axis=0)):
        straddle = (a[1] > p[:, 1]) != (b[1] > p[:, 1])
        with np.errstate(divide="ignore", invalid="ignore"):
            x = a[0] + (p[:, 1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
        inside ^= straddle & (p[:, 0] < x)
    return inside


def ref_rect_vertices(center, width, height, angle) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    hw, hh = width / 2, height / 2
    local = np.array([(-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh)])
    return np.array(center) + local @ np.array([[c, s], [-s, c]])


def ref_distance(ob, pts) -> np.ndarray:
    p = np.atleast_2d(np.asarray(pts, dtype=float))
    if isinstance(ob, Circle):
        return np.maximum(0.0, np.hypot(p[:, 0] - ob.center[0], p[:, 1] - ob.center[1]) - ob.radius)
    if isinstance(ob, Rectangle):
        verts = ref_rect_vertices(ob.center, ob.width, ob.height, ob.angle)
    else:
        verts = np.asarray(ob.vertices)
    d = np.where(ref_inside(p, verts), 0.0, ref_boundary_distance(p, verts))
    return np.maximum(0.0, d - ob.rounding)


def circle2(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    c = (a + b) / 2
    return c, float(np.hypot(*(a - c)))


def circle3(a, b, c):
    (ax, ay), (bx, by), (cx, cy) = a, b, c
    d = 2 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by))
    if abs(d) < 1e-14:
        return None
    a2, b2, c2 = ax * ax + ay * ay, bx * bx + by * by, cx * cx + cy * cy
    ux = (a2 * (by - cy) + b2 * (cy - ay) + c2 * (ay - by)) / d
    uy = (a2 * (cx - bx) + b2 * (ax - cx) + c2 * (bx - ax)) / d
    return np.array([ux, uy]), float(math.hypot(ax - ux, ay - uy))


def brute_force_min_circle(pts) -> float:
    pts = np.asarray(pts, dtype=float)
    best = math.inf

    def encloses(c, r):
        return np.all(np.hypot(pts[:, 0] - c[0], pts[:, 1] - c[1]) <= r * (1 + 1e-10) + 1e-12)

    for i, j in itertools.combinations(range(len(pts)), 2):
        c, r = circle2(pts[i], pts[j])
        if r < best and encloses(c, r):
            best = r
    for i, j, k in itertools.combinations(range(len(pts)), 3):
        cc = circle3(pts[i], pts[j], pts[k])
        if cc is not None and cc[1] < best and encloses(*cc):
            best = cc[1]
    return best


# ---------------------------------------------------------------------------
# Strategies
# ---------------------------------------------------------------------------
@st.composite
def star_polygons(draw, n_min=3, n_max=9):
    """A simple polygon: vertices at increasing angles around a centre with
    random radii (star-shaped, hence simple; often non-convex)."""
    n = draw(st.integers(n_min, n_max))
    cx, cy = draw(st.floats(-50, 50)), draw(st.floats(-50, 50))
    cuts = sorted(draw(st.lists(st.floats(0.0, 1.0), min_size=n, max_size=n, unique=True)))
    # Spread the angles so consecutive ones differ by a reasonable amount.
    angles = [2 * math.pi * (k + 0.8 * u) / n for k, u in enumerate(cuts)]
    radii = draw(st.lists(st.floats(0.5, 10.0), min_size=n, max_size=n))
    return [(cx + r * math.cos(a), cy + r * math.sin(a)) for r, a in zip(radii, angles)]


@st.composite
def obstacles(draw):
    kind = draw(st.sampled_from(["circle", "rectangle", "polygon"]))
    rounding = draw(st.sampled_from([0.0, 0.0, 0.3, 1.7]))
    if kind == "circle":
        return Circle((draw(st.floats(-50, 50)), draw(st.floats(-50, 50))), draw(st.floats(0.1, 10.0)))
    if kind == "rectangle":
        return Rectangle(
            (draw(st.floats(-50, 50)), draw(st.floats(-50, 50))),
            draw(st.floats(0.1, 10.0)),
            draw(st.floats(0.1, 10.0)),
            draw(st.floats(-math.pi, math.pi)),
            rounding,
        )
    return Polygon(draw(star_polygons()), rounding)


def sample_points(ob, n=400, seed=0) -> np.ndarray:
    xmin, ymin, xmax, ymax = ob.bounds
    pad = 0.5 * max(xmax - xmin, ymax - ymin) + 1.0
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(xmin - pad, xmax + pad, n), rng.uniform(ymin - pad, ymax + pad, n)])


# ---------------------------------------------------------------------------
# Construction and validation
# ---------------------------------------------------------------------------
def test_circle_fields_are_normalised_to_floats():
    c = Circle(np.array([1, 2]), np.int64(3))
    assert c.center == (1.0, 2.0) and type(c.center[0]) is float
    assert c.radius == 3.0 and type(c.radius) is float


@pytest.mark.parametrize(
    "center, radius, exc, name",
    [
        ((math.nan, 0.0), 1.0, InvalidInputError, "center"),
        ((0.0, math.inf), 1.0, InvalidInputError, "center"),
        ((0.0, 0.0), math.nan, InvalidInputError, "radius"),
        ((0.0, 0.0), math.inf, InvalidInputError, "radius"),
        ((0.0, 0.0), -1.0, InvalidInputError, "radius"),
        ((0.0, 0.0), 0.0, InvalidInputError, "radius"),
        ((0.0, 0.0), None, TypeError, "radius"),
        ((0.0, 0.0), "1", TypeError, "radius"),
        ((0.0, 0.0), True, TypeError, "radius"),
        ((0.0, 0.0), np.bool_(True), TypeError, "radius"),
        (None, 1.0, (TypeError, InvalidInputError), "center"),
        ("ab", 1.0, (TypeError, InvalidInputError), "center"),
        ((0.0, 0.0, 0.0), 1.0, (TypeError, InvalidInputError), "center"),
        ((True, 0.0), 1.0, TypeError, "center"),
        ((None, 0.0), 1.0, TypeError, "center"),
    ],
)
def test_circle_validation(center, radius, exc, name):
    with pytest.raises(exc, match=name):
        Circle(center, radius)


@pytest.mark.parametrize(
    "kwargs, exc, name",
    [
        (dict(width=-1.0, height=1.0), InvalidInputError, "width"),
        (dict(width=0.0, height=1.0), InvalidInputError, "width"),
        (dict(width=1.0, height=-2.0), InvalidInputError, "height"),
        (dict(width=math.nan, height=1.0), InvalidInputError, "width"),
        (dict(width=1.0, height=math.inf), InvalidInputError, "height"),
        (dict(width=1.0, height=1.0, angle=math.nan), InvalidInputError, "angle"),
        (dict(width=1.0, height=1.0, angle=math.inf), InvalidInputError, "angle"),
        (dict(width=1.0, height=1.0, rounding=-0.1), InvalidInputError, "rounding"),
        (dict(width=1.0, height=1.0, rounding=math.nan), InvalidInputError, "rounding"),
        (dict(width=None, height=1.0), TypeError, "width"),
        (dict(width=1.0, height="2"), TypeError, "height"),
        (dict(width=True, height=1.0), TypeError, "width"),
        (dict(width=1.0, height=1.0, angle=False), TypeError, "angle"),
        (dict(width=1.0, height=1.0, rounding=None), TypeError, "rounding"),
        (dict(width=1.0, height=1.0, center=(math.nan, 0)), InvalidInputError, "center"),
        (dict(width=1.0, height=1.0, center=None), (TypeError, InvalidInputError), "center"),
        (dict(width=1.0, height=1.0, center="xy"), (TypeError, InvalidInputError), "center"),
    ],
)
def test_rectangle_validation(kwargs, exc, name):
    kw = dict(center=(0.0, 0.0))
    kw.update(kwargs)
    with pytest.raises(exc, match=name):
        Rectangle(**kw)


@pytest.mark.parametrize(
    "vertices, exc, match",
    [
        ([], InvalidInputError, "3 vertices"),
        ([(0, 0), (1, 0)], InvalidInputError, "3 vertices"),
        ([(0, 0), (1, 0), (0, 0)], InvalidInputError, "3 vertices"),  # closing vertex dropped
        # bowties: signed area nonzero and exactly zero
        ([(0, 0), (2, 2), (2, 0), (0, 1)], InvalidInputError, "self-intersecting"),
        ([(0, 0), (1, 1), (1, 0), (0, 1)], InvalidInputError, "self-intersecting|zero area"),
        ([(0, 0), (1, 0), (2, 0)], InvalidInputError, "zero area|self-intersecting"),
        ([(0, 0), (1, 1), (2, 2), (3, 3)], InvalidInputError, "zero area|self-intersecting"),
        ([(0, 0), (1, 0), (1, 1), (1, 1), (0, 1)], InvalidInputError, "repeated|self-intersecting"),
        ([(0, 0), (1, 0), (math.nan, 1)], InvalidInputError, r"vertices\[2\]"),
        ([(0, 0), (1, 0), (1, math.inf)], InvalidInputError, r"vertices\[2\]"),
        ([(0, 0), (1, 0), (True, 1)], TypeError, r"vertices\[2\]"),
        ([(0, 0), (1, 0), (None, 1)], TypeError, r"vertices\[2\]"),
        ([(0, 0), (1, 0), "ab"], (TypeError, InvalidInputError), r"vertices\[2\]"),
        ([(0, 0), (1, 0), (1, 1, 1)], (TypeError, InvalidInputError), r"vertices\[2\]"),
        (None, TypeError, "vertices"),
        ("abc", TypeError, "vertices"),
        (5, TypeError, "vertices"),
    ],
)
def test_polygon_validation(vertices, exc, match):
    with pytest.raises(exc, match=match):
        Polygon(vertices)


@pytest.mark.parametrize("rounding, exc", [(-1.0, InvalidInputError), (math.nan, InvalidInputError), ("1", TypeError), (True, TypeError)])
def test_polygon_rounding_validation(rounding, exc):
    with pytest.raises(exc, match="rounding"):
        Polygon(SQUARE, rounding)


def test_invalid_input_error_is_a_value_error():
    with pytest.raises(ValueError):
        Circle((0, 0), -1)
    assert issubclass(InvalidInputError, phfast.PhFastError)


def test_polygon_accepts_numpy_and_closed_rings():
    p = Polygon(np.array(SQUARE))
    q = Polygon(SQUARE + [SQUARE[0]])
    assert len(q.vertices) == 4
    assert p == q
    assert all(type(x) is float for v in p.vertices for x in v)


# ---------------------------------------------------------------------------
# Value semantics
# ---------------------------------------------------------------------------
@pytest.mark.parametrize(
    "ob, field",
    [(Circle((0, 0), 1), "radius"), (Rectangle((0, 0), 1, 2), "width"), (Polygon(SQUARE), "vertices"), (Polygon(SQUARE), "_shape")],
)
def test_obstacles_are_frozen(ob, field):
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(ob, field, getattr(ob, field))
    with pytest.raises(dataclasses.FrozenInstanceError):
        delattr(ob, field)
    with pytest.raises(dataclasses.FrozenInstanceError):
        ob.new_attribute = 1


def test_moving_obstacle_is_frozen():
    m = MovingObstacle(Circle((0, 0), 1), velocity=(1, 0))
    with pytest.raises(dataclasses.FrozenInstanceError):
        m.velocity = (0, 0)


def test_equality_and_hash():
    assert Circle((0, 0), 1) == Circle([0.0, 0.0], 1.0) == Circle(np.array([0, 0]), np.float32(1))
    assert hash(Circle((0, 0), 1)) == hash(Circle([0.0, 0.0], 1.0))
    assert Circle((0, 0), 1) != Circle((0, 0), 1.5)
    assert Circle((0, 0), 1) != Circle((0, 1e-9), 1)
    assert Rectangle((1, 2), 3, 4, 0.5) == Rectangle((1.0, 2.0), 3.0, 4.0, 0.5)
    assert Rectangle((1, 2), 3, 4, 0.5) != Rectangle((1, 2), 3, 4, 0.5, 0.1)
    assert Rectangle((1, 2), 3, 4) != Rectangle((1, 2), 4, 3)
    assert Polygon(SQUARE) == Polygon(np.array(SQUARE, dtype=float))
    assert hash(Polygon(SQUARE)) == hash(Polygon(np.array(SQUARE, dtype=float)))
    assert Polygon(SQUARE) != Polygon(SQUARE, 0.1)
    # Different kinds are never equal, even for the same region.
    assert Rectangle((0.5, 0.5), 1, 1) != Polygon(SQUARE)
    assert len({Circle((0, 0), 1), Circle((0, 0), 1.0), Circle((1, 0), 1)}) == 2
    m1 = MovingObstacle(Circle((0, 0), 1), velocity=(1, 0))
    assert m1 == MovingObstacle(Circle((0.0, 0.0), 1.0), velocity=[1.0, 0.0])
    assert m1 != MovingObstacle(Circle((0, 0), 1), velocity=(0, 1))


def test_inflated_and_translated_are_new_equal_values():
    c = Circle((1, 2), 1)
    assert c.inflated(0.5) == Circle((1, 2), 1.5)
    assert c.inflated(0) == c
    r = Rectangle((1, 2), 3, 4, 0.2)
    assert r.inflated(0.5) == Rectangle((1, 2), 3, 4, 0.2, 0.5)
    assert r.inflated(0.5).inflated(0.25) == Rectangle((1, 2), 3, 4, 0.2, 0.75)
    p = Polygon(L_SHAPE)
    assert p.inflated(0.5) == Polygon(L_SHAPE, 0.5)
    assert p.translated(1, -2) == Polygon([(x + 1, y - 2) for x, y in L_SHAPE])
    assert c.translated(1, 1) == Circle((2, 3), 1)
    assert r.translated(1, 1) == Rectangle((2, 3), 3, 4, 0.2)


@pytest.mark.parametrize("ob", [Circle((0, 0), 1), Rectangle((0, 0), 1, 1), Polygon(SQUARE)])
@pytest.mark.parametrize("d, exc", [(-0.1, InvalidInputError), (math.nan, InvalidInputError), (math.inf, InvalidInputError), ("1", TypeError), (None, TypeError), (True, TypeError)])
def test_inflated_validation(ob, d, exc):
    with pytest.raises(exc, match=r"\bd\b"):
        ob.inflated(d)


# ---------------------------------------------------------------------------
# Enclosing circles
# ---------------------------------------------------------------------------
def test_enclosing_circle_of_simple_shapes():
    assert Circle((1, 2), 3).enclosing_circle() == ((1.0, 2.0), 3.0)
    (c, r) = Rectangle((1, 2), 6, 8, 0.7).enclosing_circle()
    assert np.allclose(c, (1, 2), atol=1e-13) and r == pytest.approx(5.0, rel=1e-14)
    (c, r) = Rectangle((1, 2), 6, 8, 0.7, rounding=0.5).enclosing_circle()
    assert r == pytest.approx(5.5, rel=1e-14)
    (c, r) = Polygon(SQUARE).enclosing_circle()
    assert np.allclose(c, (0.5, 0.5), atol=1e-14) and r == pytest.approx(math.sqrt(0.5), rel=1e-14)
    # An obtuse triangle: the circle on the longest side, not the circumcircle.
    (c, r) = Polygon([(0, 0), (10, 0), (5, 1)]).enclosing_circle()
    assert np.allclose(c, (5, 0), atol=1e-12) and r == pytest.approx(5.0, rel=1e-13)


@given(star_polygons(3, 10), st.sampled_from([0.0, 0.25, 2.0]))
def test_enclosing_circle_matches_brute_force(verts, rounding):
    p = Polygon(verts, rounding)
    (c, r) = p.enclosing_circle()
    v = np.asarray(p.vertices)
    dist = np.hypot(v[:, 0] - c[0], v[:, 1] - c[1])
    assert np.all(dist + rounding <= r * (1 + 1e-9) + 1e-12), "a vertex lies outside the enclosing circle"
    best = brute_force_min_circle(v)
    assert r - rounding == pytest.approx(best, rel=1e-9, abs=1e-12)
    # Every point of the rounded shape is inside: test points on its boundary.
    for (x, y) in v:
        for a in np.linspace(0, 2 * np.pi, 16, endpoint=False):
            q = (x + rounding * math.cos(a), y + rounding * math.sin(a))
            assert math.hypot(q[0] - c[0], q[1] - c[1]) <= r * (1 + 1e-9) + 1e-12


@given(
    st.floats(-50, 50), st.floats(-50, 50), st.floats(0.1, 20), st.floats(0.1, 20), st.floats(-4, 4), st.sampled_from([0.0, 0.5])
)
def test_rectangle_enclosing_circle_is_half_diagonal(x, y, w, h, a, rounding):
    (c, r) = Rectangle((x, y), w, h, a, rounding).enclosing_circle()
    assert math.hypot(c[0] - x, c[1] - y) <= 1e-12 * (1 + abs(x) + abs(y) + w + h)
    assert r == pytest.approx(math.hypot(w, h) / 2 + rounding, rel=1e-12)


# ---------------------------------------------------------------------------
# Point queries and inflation
# ---------------------------------------------------------------------------
@given(obstacles(), st.integers(0, 2**32 - 1))
def test_distance_and_contains_match_reference(ob, seed):
    pts = sample_points(ob, 300, seed)
    scale = 1.0 + max(abs(b) for b in ob.bounds)
    got = np.array([ob.distance_to(p) for p in pts])
    want = ref_distance(ob, pts)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * scale)
    inside = np.array([ob.contains(p) for p in pts])
    assert not np.any(inside[want > 1e-9 * scale])
    # Strictly inside (not within round-off of the boundary): contained.
    if isinstance(ob, Circle):
        deep = np.hypot(pts[:, 0] - ob.center[0], pts[:, 1] - ob.center[1]) < ob.radius - 1e-9 * scale
    else:
        verts = np.asarray(ob.vertices) if isinstance(ob, Polygon) else ref_rect_vertices(ob.center, ob.width, ob.height, ob.angle)
        bd = ref_boundary_distance(pts, verts)
        deep = (ref_inside(pts, verts) & (bd > 1e-9 * scale)) | (~ref_inside(pts, verts) & (bd < ob.rounding - 1e-9 * scale))
    assert np.all(inside[deep])
    assert ob.distance_to(tuple(pts[0])) == ob.distance_to(np.asarray(pts[0]))


@given(obstacles(), st.floats(0.0, 5.0), st.integers(0, 2**32 - 1))
def test_inflated_distance_shrinks_by_d(ob, d, seed):
    big = ob.inflated(d)
    pts = sample_points(ob, 200, seed)
    scale = 1.0 + max(abs(b) for b in big.bounds)
    base = np.array([ob.distance_to(p) for p in pts])
    grown = np.array([big.distance_to(p) for p in pts])
    np.testing.assert_allclose(grown, np.maximum(0.0, base - d), rtol=0, atol=1e-12 * scale)
    # Points that were inside stay inside, and the box grows by exactly d.
    assert np.all(grown[base == 0.0] == 0.0)
    b0, b1 = ob.bounds, big.bounds
    np.testing.assert_allclose(b1, (b0[0] - d, b0[1] - d, b0[2] + d, b0[3] + d), rtol=0, atol=1e-12 * scale)


def test_distance_point_argument_validation():
    c = Circle((0, 0), 1)
    for bad, exc in [((math.nan, 0), InvalidInputError), ("xy", TypeError), ((1, 2, 3), InvalidInputError), (None, TypeError)]:
        with pytest.raises(exc, match="point"):
            c.distance_to(bad)


def test_non_convex_l_shape_queries():
    p = Polygon(L_SHAPE)
    assert not p.contains((1.5, 1.5)) and not p.contains((3.0, 3.0))
    assert p.contains((0.5, 3.5)) and p.contains((3.5, 0.5)) and p.contains((0.5, 0.5))
    assert p.distance_to((1.5, 1.5)) == pytest.approx(0.5, abs=1e-15)
    assert p.distance_to((1.2, 1.3)) == pytest.approx(0.2, abs=1e-15)
    assert p.distance_to((3.0, 3.0)) == pytest.approx(2.0, abs=1e-15)
    assert p.distance_to((4.5, 1.5)) == pytest.approx(math.sqrt(0.5), abs=1e-15)  # the vertex (4, 1)
    assert p.distance_to((4.5, 0.5)) == pytest.approx(0.5, abs=1e-15)
    # Inflated: rounded at the convex corners, the notch filled near its corner.
    q = p.inflated(0.5)
    assert q.distance_to((3.0, 3.0)) == pytest.approx(1.5, abs=1e-15)
    assert q.distance_to((4.5, 1.5)) == pytest.approx(math.sqrt(0.5) - 0.5, abs=1e-15)
    assert q.contains((1.3, 1.3))
    # Its centre is the area centroid (bottom bar [0,4]x[0,1], upright [0,1]x[1,4]).
    assert signed_area(L_SHAPE) == 7.0
    cx = (4 * 2.0 + 3 * 0.5) / 7.0
    cy = (4 * 0.5 + 3 * 2.5) / 7.0
    assert p.center == pytest.approx((cx, cy), abs=1e-14)


def test_comb_polygon_queries():
    p = Polygon(COMB)
    assert not p.contains((1.5, 2.0)) and not p.contains((3.5, 2.5))
    assert p.contains((0.5, 2.5)) and p.contains((2.5, 2.5)) and p.contains((2.5, 0.5))
    assert p.distance_to((1.5, 2.0)) == pytest.approx(0.5, abs=1e-15)
    assert p.distance_to((3.5, 1.2)) == pytest.approx(0.2, abs=1e-15)
    pts = sample_points(p, 2000, 7)
    np.testing.assert_allclose([p.distance_to(q) for q in pts], ref_distance(p, pts), rtol=0, atol=1e-13)


def test_clockwise_input_is_normalised():
    cw = L_SHAPE[::-1]
    assert signed_area(cw) < 0
    p = Polygon(cw)
    assert signed_area(p.vertices) > 0
    assert sorted(p.vertices) == sorted(map(lambda v: (float(v[0]), float(v[1])), L_SHAPE))
    # Same cyclic order as the counter-clockwise input.
    q = Polygon(L_SHAPE)
    k = q.vertices.index(p.vertices[0])
    assert p.vertices == q.vertices[k:] + q.vertices[:k]
    assert p == Polygon(cw[::-1])
    pts = sample_points(q, 300, 3)
    assert [p.distance_to(x) for x in pts] == [q.distance_to(x) for x in pts]
    assert p.enclosing_circle()[1] == pytest.approx(q.enclosing_circle()[1], rel=1e-15)


def test_rectangle_vertices_are_the_rotated_corners_ccw():
    r = Rectangle((1, -2), 4, 2, 0.3)
    v = np.asarray(r.vertices)
    assert v.shape == (4, 2)
    assert signed_area(v) == pytest.approx(8.0, rel=1e-13)
    want = ref_rect_vertices((1, -2), 4, 2, 0.3)
    np.testing.assert_allclose(v, want, atol=1e-13)
    assert r.bounds == pytest.approx((v[:, 0].min(), v[:, 1].min(), v[:, 0].max(), v[:, 1].max()), abs=1e-13)


def test_circle_queries_exact():
    c = Circle((1, 1), 2)
    assert c.distance_to((4, 5)) == 3.0
    assert c.distance_to((1, 1)) == 0.0 and c.contains((1, 1)) and c.contains((3, 1))
    assert not c.contains((3.000001, 1))
    assert c.bounds == (-1.0, -1.0, 3.0, 3.0)


# ---------------------------------------------------------------------------
# shapely
# ---------------------------------------------------------------------------
def _shapely_of(ob):
    shapely = pytest.importorskip("shapely")
    from shapely.geometry import Polygon as SPolygon

    if isinstance(ob, Rectangle):
        base = SPolygon(ref_rect_vertices(ob.center, ob.width, ob.height, ob.angle))
    elif isinstance(ob, Polygon):
        base = SPolygon(ob.vertices)
    else:
        base = shapely.geometry.Point(ob.center).buffer(ob.radius, quad_segs=512)
    return base


@given(obstacles(), st.integers(0, 2**32 - 1))
def test_distance_and_contains_match_shapely(ob, seed):
    shapely = pytest.importorskip("shapely")
    pts = sample_points(ob, 300, seed)
    got = np.array([ob.distance_to(p) for p in pts])
    geom = _shapely_of(ob)
    scale = 1.0 + max(abs(b) for b in ob.bounds)
    if isinstance(ob, Circle):
        # The buffer is an inscribed 2048-gon: it lies inside the disk, within
        # r (1 - cos(pi / 2048)) of its boundary (x 1.5: GEOS's arc vertices
        # are not exactly on the circle).
        err = 1.5 * ob.radius * (1 - math.cos(math.pi / 2048)) + 1e-12 * scale
        want = shapely.distance(geom, shapely.points(pts))
        assert np.all(got <= want + 1e-12 * scale) and np.all(got >= want - err)
        return
    rounding = ob.rounding
    base_d = shapely.distance(geom, shapely.points(pts))
    np.testing.assert_allclose(got, np.maximum(0.0, base_d - rounding), rtol=0, atol=1e-12 * scale)
    if rounding == 0.0:
        inside = np.array([ob.contains(p) for p in pts])
        clear = shapely.distance(geom.exterior, shapely.points(pts)) > 1e-9 * scale
        assert np.array_equal(inside[clear], shapely.contains_xy(geom, pts[:, 0], pts[:, 1])[clear])
    else:
        # Against shapely's polygonal buffer: inscribed in the rounded shape,
        # within about rounding (1 - cos(pi / 1024)) of it (x 1.5 as above).
        buf = geom.buffer(rounding, quad_segs=256)
        want = shapely.distance(buf, shapely.points(pts))
        err = 1.5 * rounding * (1 - math.cos(math.pi / 1024)) + 1e-9 * scale
        assert np.all(got <= want + 1e-9 * scale) and np.all(got >= want - err)


def test_from_shapely_and_as_obstacle():
    pytest.importorskip("shapely")
    from shapely.geometry import LineString, MultiPolygon, Point
    from shapely.geometry import Polygon as SPolygon

    sp = SPolygon(L_SHAPE)
    p = Polygon.from_shapely(sp)
    assert p == Polygon(L_SHAPE)
    assert len(p.vertices) == 6  # the closing coordinate is dropped
    a = phfast.as_obstacle(sp)
    assert isinstance(a, Polygon) and a == p
    # Clockwise shapely rings are normalised too.
    q = Polygon.from_shapely(SPolygon(L_SHAPE[::-1]))
    assert signed_area(q.vertices) > 0 and sorted(q.vertices) == sorted(p.vertices)
    # phfast obstacles pass through unchanged.
    for ob in (Circle((0, 0), 1), Rectangle((0, 0), 1, 2), p):
        assert phfast.as_obstacle(ob) is ob
    with pytest.raises(InvalidInputError, match="holes"):
        Polygon.from_shapely(SPolygon([(0, 0), (10, 0), (10, 10), (0, 10)], [[(2, 2), (3, 2), (3, 3)]]))
    with pytest.raises(TypeError):
        Polygon.from_shapely(LineString([(0, 0), (1, 1)]))
    with pytest.raises(TypeError):
        phfast.as_obstacle(Point(0, 0))
    with pytest.raises(TypeError):
        phfast.as_obstacle(MultiPolygon([SPolygon(SQUARE)]))
    for bad in (None, "circle", (0, 0, 1), 3.0):
        with pytest.raises(TypeError):
            phfast.as_obstacle(bad)
    # A self-intersecting shapely polygon is refused like any other.
    with pytest.raises(InvalidInputError, match="self-intersecting"):
        Polygon.from_shapely(SPolygon([(0, 0), (2, 2), (2, 0), (0, 1)]))
    # A shapely polygon works directly as a MovingObstacle shape.
    m = MovingObstacle(sp, velocity=(1, 0))
    assert m.shape == p


def test_clearance_accepts_shapely_converted_obstacles():
    pytest.importorskip("shapely")
    from shapely.geometry import Polygon as SPolygon

    c = phfast.PHQuintic.from_poses((-5, 6, 0), (10, 6, 0))
    p = phfast.as_obstacle(SPolygon(L_SHAPE))
    assert c.clearance(p).distance == pytest.approx(2.0, abs=1e-9)


# ---------------------------------------------------------------------------
# MovingObstacle
# ---------------------------------------------------------------------------
@pytest.mark.parametrize(
    "kwargs, exc, match",
    [
        (dict(), InvalidInputError, "exactly one"),
        (dict(velocity=(1, 0), waypoints=[(0, (0, 0))]), InvalidInputError, "exactly one"),
        (dict(velocity=(math.nan, 0)), InvalidInputError, "velocity"),
        (dict(velocity=(1, True)), TypeError, "velocity"),
        (dict(velocity="ab"), (TypeError, InvalidInputError), "velocity"),
        (dict(velocity=(1, 2, 3)), (TypeError, InvalidInputError), "velocity"),
        (dict(waypoints=[]), InvalidInputError, "waypoints"),
        (dict(waypoints=[(0, (0, 0)), (0, (1, 0))]), InvalidInputError, "increase"),
        (dict(waypoints=[(1, (0, 0)), (0.5, (1, 0))]), InvalidInputError, "increase"),
        (dict(waypoints=[(math.nan, (0, 0))]), InvalidInputError, r"waypoints\[0\]"),
        (dict(waypoints=[(0, (0, 0)), (1, (math.inf, 0))]), InvalidInputError, r"waypoints\[1\]"),
        (dict(waypoints=[(0, (0, 0)), (None, (1, 0))]), TypeError, r"waypoints\[1\]"),
        (dict(waypoints=[(0, (0, 0)), 5]), InvalidInputError, r"waypoints\[1\]"),
        (dict(waypoints=[(0, 0, 0)]), InvalidInputError, r"waypoints\[0\]"),
    ],
)
def test_moving_obstacle_validation(kwargs, exc, match):
    with pytest.raises(exc, match=match):
        MovingObstacle(Circle((0, 0), 1), **kwargs)


@pytest.mark.parametrize("shape", [None, "circle", (0, 0, 1), 3])
def test_moving_obstacle_needs_an_obstacle(shape):
    with pytest.raises(TypeError):
        MovingObstacle(shape, velocity=(1, 0))


def test_moving_obstacle_positions():
    r = Rectangle((1, 1), 2, 2)
    m = MovingObstacle(r, velocity=(2, -1))
    assert m.at(0.0) == r
    assert m.at(3.0) == Rectangle((7, -2), 2, 2)
    assert m.position_offset(1.5) == pytest.approx((3.0, -1.5))
    wp = MovingObstacle(Circle((100, 100), 1), waypoints=[(1.0, (0, 0)), (3.0, (4, 2)), (4.0, (4, 5))])
    # Held still before the first and after the last way-point; linear between.
    assert wp.at(0.0) == Circle((0, 0), 1)
    assert wp.at(2.0).center == pytest.approx((2.0, 1.0))
    assert wp.at(3.5).center == pytest.approx((4.0, 3.5))
    assert wp.at(10.0).center == pytest.approx((4.0, 5.0))
    # A polygon is moved by its area centroid.
    lp = MovingObstacle(Polygon(L_SHAPE), waypoints=[(0.0, (10, 10))])
    assert lp.at(5.0).center == pytest.approx((10.0, 10.0), abs=1e-12)
    with pytest.raises(TypeError, match="time"):
        m.at("now")
