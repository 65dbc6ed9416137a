"""phfast.Pose: normalisation, accessors, equality/hash, pickling."""

from __future__ import annotations

import copy
import math
import pickle

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import phfast
from conftest import TAU, angle_diff

Pose = phfast.Pose

finite = st.floats(allow_nan=False, allow_infinity=False, min_value=-1e12, max_value=1e12)
any_heading = st.floats(allow_nan=False, allow_infinity=False, min_value=-1e15, max_value=1e15)


def test_basic_accessors():
    p = Pose(1.5, -2.0, 0.25)
    assert (p.x, p.y, p.heading) == (1.5, -2.0, 0.25)
    assert p.position == (1.5, -2.0)
    assert isinstance(p.position, tuple)
    # direction = (cos h, sin h): 1e-15 absolute (unit vector).
    np.testing.assert_allclose(p.direction, (math.cos(0.25), math.sin(0.25)), atol=1e-15)
    assert math.isclose(p.heading_degrees, math.degrees(0.25), rel_tol=1e-15)
    assert tuple(p) == (1.5, -2.0, 0.25)
    x, y, h = p
    assert (x, y, h) == (1.5, -2.0, 0.25)
    assert len(p) == 3


def test_keyword_construction_and_numpy_scalars():
    assert Pose(x=1, y=2, heading=3) == Pose(1.0, 2.0, 3.0)
    assert Pose(np.float64(1), np.int64(2), np.float32(0.5)) == Pose(1, 2, 0.5)
    assert type(Pose(1, 2, 3).x) is float


@given(finite, finite, any_heading)
def test_heading_normalised_to_0_2pi(x, y, h):
    p = Pose(x, y, h)
    assert 0.0 <= p.heading < TAU
    # Same direction as the raw heading. Reduction of a huge angle modulo 2 pi
    # loses about |h| * eps of absolute accuracy: tolerance 4 eps max(|h|, 1).
    assert angle_diff(p.heading, math.fmod(h, TAU)) <= 4e-16 * max(abs(h), 1.0) + 1e-15
    assert 0.0 <= p.heading_degrees < 360.0
    assert p.x == x and p.y == y


@pytest.mark.parametrize(
    "h,want",
    [
        (0.0, 0.0),
        (TAU, 0.0),
        (-TAU, 0.0),
        (2 * TAU, 0.0),
        (math.pi, math.pi),
        (-math.pi, math.pi),
        (3 * math.pi, math.pi),
        (-math.pi / 2, 1.5 * math.pi),
        (7 * math.pi / 2, 1.5 * math.pi),
        (-1e-300, 0.0),  # rounds up to 2 pi, which must wrap to 0
        (-5e-324, 0.0),
        (math.nextafter(TAU, 0.0), math.nextafter(TAU, 0.0)),
    ],
)
def test_heading_normalisation_edge_cases(h, want):
    p = Pose(0, 0, h)
    assert 0.0 <= p.heading < TAU
    # exact values, or within 4 eps of 2 pi scale for the reduced multiples.
    assert abs(p.heading - want) <= 4 * math.ulp(TAU)


def test_minus_pi_and_pi_are_the_same_pose():
    a, b = Pose(1, 2, math.pi), Pose(1, 2, -math.pi)
    assert a == b
    assert hash(a) == hash(b)
    assert a.heading == math.pi


def test_from_degrees():
    p = Pose.from_degrees(14, 6, 60)
    assert p.x == 14.0 and p.y == 6.0
    assert math.isclose(p.heading, math.pi / 3, rel_tol=1e-15)
    assert math.isclose(p.heading_degrees, 60.0, rel_tol=1e-14)
    assert abs(Pose.from_degrees(0, 0, -90).heading - 1.5 * math.pi) <= 4 * math.ulp(TAU)
    assert Pose.from_degrees(0, 0, 360).heading == 0.0
    assert Pose.from_degrees(0, 0, 180) == Pose(0, 0, math.pi)
    assert Pose.from_degrees(0, 0, -180) == Pose(0, 0, math.pi)
    assert isinstance(Pose.from_degrees(0, 0, 45), Pose)


@given(finite, finite, st.floats(-1e6, 1e6))
def test_from_degrees_matches_radians(x, y, deg):
    a = Pose.from_degrees(x, y, deg)
    b = Pose(x, y, math.radians(deg))
    # Both reduce the same radian value: 1e-15 * max(|angle|, 1) apart at most.
    assert angle_diff(a.heading, b.heading) <= 1e-15 * max(abs(math.radians(deg)), 1.0)


def test_equality_and_hash():
    a = Pose(1, 2, 0.5)
    b = Pose(1.0, 2.0, 0.5)
    c = Pose(1, 2, 0.5 + TAU)
    assert a == b and hash(a) == hash(b)
    assert a.heading == c.heading or abs(a.heading - c.heading) < 1e-15
    assert a != Pose(1, 2, 0.6)
    assert a != Pose(1.1, 2, 0.5)
    assert a != Pose(1, 2.1, 0.5)
    assert a != (1, 2, 0.5)  # not equal to a tuple
    assert (a == None) is False  # noqa: E711
    assert len({a, b, Pose(1, 2, 0.6)}) == 2
    assert Pose(0.0, 0.0, 0.0) == Pose(-0.0, -0.0, -0.0)
    assert hash(Pose(0.0, 0.0, 0.0)) == hash(Pose(-0.0, -0.0, -0.0))
    d = {a: "x"}
    assert d[b] == "x"


@given(finite, finite, any_heading)
def test_equal_poses_have_equal_hashes(x, y, h):
    a, b = Pose(x, y, h), Pose(x, y, h)
    assert a == b and hash(a) == hash(b)


@pytest.mark.parametrize("proto", range(pickle.HIGHEST_PROTOCOL + 1))
@pytest.mark.parametrize("p", [Pose(1, 2, 3), Pose(-1e300, 5e-324, 6.28), Pose(0, 0, -math.pi)])
def test_pickle_round_trip(p, proto):
    q = pickle.loads(pickle.dumps(p, protocol=proto))
    assert isinstance(q, Pose)
    assert q == p and hash(q) == hash(p)
    assert (q.x, q.y, q.heading) == (p.x, p.y, p.heading)
    assert copy.copy(p) == p and copy.deepcopy(p) == p


def test_repr_round_trips():
    p = Pose(1.25, -3.5, 2.0)
    r = repr(p)
    assert r.startswith("Pose(") and "heading=" in r
    assert eval(r, {"Pose": Pose}) == p


def test_distance_to():
    a = Pose(0, 0, 0)
    assert a.distance_to(Pose(3, 4, 1)) == 5.0
    assert a.distance_to((3, 4, 1)) == 5.0
    assert a.distance_to(a) == 0.0


def test_frozen():
    p = Pose(1, 2, 3)
    with pytest.raises(AttributeError):
        p.x = 5  # type: ignore[misc]
    with pytest.raises(AttributeError):
        p.heading = 0.0  # type: ignore[misc]
