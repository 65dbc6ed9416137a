"""Certified polylines and timed setpoints of spatial paths
(phfast.flight.polyline on SpatialPHPath, phfast.flight.spatial) against
independent computations: Bernstein evaluation of the control points in
numpy with refinement, Gauss-Legendre arc length with bisection, the Frenet
quantities from the Bezier derivatives (tests/flight3_ref.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from flight3_ref import arc_length, bezier, frenet, locate, param_at_length, pose3, spatial_paths
from phfast._core import SpatialPHPath, SpatialPHQuintic
from phfast.errors import InvalidInputError
from phfast.flight import SpeedLimits, chord_deviation_bound, polyline, setpoints
from phfast.flight.interpolator import MAX_SETPOINTS
from phfast.flight.polyline3 import split_bezier, sub_control_points
from phfast.flight.spatial import COLUMNS3, Setpoints3, spatial_setpoints

PATHS = spatial_paths()


def _segment_distance(pts: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance (m) of points ``(M, K, 3)`` to segments ``a``-``b`` ``(M, 3)``."""
    e = (b - a)[:, None, :]
    d = pts - a[:, None, :]
    ee = np.maximum(np.sum(e * e, axis=-1), 1e-300)
    u = np.clip(np.sum(d * e, axis=-1) / ee, 0.0, 1.0)
    return np.linalg.norm(d - u[..., None] * e, axis=-1)


def _legs(path: SpatialPHPath, pl) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Per segment: the control points and the parameters ``(M,)`` at the
    start and end of each of its legs (a leg's segment is that of its
    midpoint; parameters by the independent arc-length inverse)."""
    seg, offset, _ = locate(path, 0.5 * (pl.s[:-1] + pl.s[1:]))
    out = []
    for j, q in enumerate(path.segments):
        m = np.flatnonzero(seg == j)
        cp = q.control_points
        ta = param_at_length(cp, np.clip(pl.s[m] - offset[m], 0.0, q.length))
        tb = param_at_length(cp, np.clip(pl.s[m + 1] - offset[m], 0.0, q.length))
        ta[0], tb[-1] = 0.0, 1.0
        out.append((cp, ta, tb))
    return out


def _curve_to_leg(cp: np.ndarray, ta: np.ndarray, tb: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """max over the pieces of the distance of a curve point to its own leg:
    257 parameters a piece, then 257 about each piece's worst sample."""
    k = np.linspace(0.0, 1.0, 257)
    t = ta[:, None] + (tb - ta)[:, None] * k
    d = _segment_distance(bezier(cp, t), a, b)
    i = np.clip(np.argmax(d, axis=1), 1, len(k) - 2)
    rows = np.arange(len(ta))
    lo, hi = t[rows, i - 1], t[rows, i + 1]
    t2 = lo[:, None] + (hi - lo)[:, None] * k
    return float(max(np.max(d), np.max(_segment_distance(bezier(cp, t2), a, b))))


def _leg_to_curve(cp: np.ndarray, ta: np.ndarray, tb: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """max over 9 points of each leg of their distance to the curve piece:
    the nearest of 65 samples, refined by the chords of 65 samples about it."""
    k = np.linspace(0.0, 1.0, 65)
    t = ta[:, None] + (tb - ta)[:, None] * k  # (M, K)
    curve = bezier(cp, t)  # (M, K, 3)
    u = np.linspace(0.0, 1.0, 9)
    leg = a[:, None, :] + u[None, :, None] * (b - a)[:, None, :]  # (M, U, 3)
    d = np.linalg.norm(leg[:, :, None, :] - curve[:, None, :, :], axis=-1)  # (M, U, K)
    i = np.clip(np.argmin(d, axis=2), 1, len(k) - 2)
    rows = np.arange(len(ta))[:, None]
    lo, hi = t[rows, i - 1], t[rows, i + 1]  # (M, U)
    t2 = lo[..., None] + (hi - lo)[..., None] * k  # (M, U, K)
    c2 = bezier(cp, t2)  # (M, U, K, 3): the refined samples, as short chords (deviation ~ h^2 kappa / 8)
    e = c2[..., 1:, :] - c2[..., :-1, :]
    r = leg[:, :, None, :] - c2[..., :-1, :]
    u2 = np.clip(np.sum(r * e, axis=-1) / np.maximum(np.sum(e * e, axis=-1), 1e-300), 0.0, 1.0)
    d2 = np.linalg.norm(r - u2[..., None] * e, axis=-1)
    return float(np.max(np.minimum(np.min(d, axis=2), np.min(d2, axis=2))))


@pytest.mark.parametrize("name", list(PATHS))
@pytest.mark.parametrize("rel", [1e-2, 1e-4, 1e-6])
def test_spatial_polyline_is_within_the_tolerance_both_ways_per_leg(name: str, rel: float) -> None:
    path = PATHS[name]
    tol = rel * path.length
    pl = polyline(path, tol)
    assert pl.points.shape[1] == 3 and pl.deviation <= tol
    # Every vertex on the curve at its arc length (the independent inverse), ends included.
    seg, _, local = locate(path, pl.s)
    for j, q in enumerate(path.segments):
        m = seg == j
        on = bezier(q.control_points, param_at_length(q.control_points, np.minimum(local[m], q.length)))
        np.testing.assert_allclose(pl.points[m], on, atol=1e-9 * max(1.0, path.length))
    assert pl.s[0] == 0.0 and abs(pl.s[-1] - path.length) <= 1e-12 * path.length and np.all(np.diff(pl.s) > 0)
    # Segment ends are vertices.
    ends = np.cumsum([q.length for q in path.segments])
    assert all(np.min(np.abs(pl.s - e)) <= 1e-9 * path.length for e in ends)
    worst_out, worst_back, start = 0.0, 0.0, 0
    for cp, ta, tb in _legs(path, pl):
        m = len(ta)
        a, b = pl.points[start:start + m], pl.points[start + 1:start + m + 1]
        worst_out = max(worst_out, _curve_to_leg(cp, ta, tb, a, b))
        worst_back = max(worst_back, _leg_to_curve(cp, ta, tb, a, b))
        start += m
    assert start == len(pl.points) - 1
    slack = 1e-9 * max(1.0, path.length)
    assert worst_out <= pl.deviation + slack and worst_back <= pl.deviation + slack
    # Not vacuous: the bound is used (the polyline is not needlessly dense).
    if len(pl.points) > len(path.segments) + 1:
        assert worst_out >= 0.2 * tol, (worst_out, tol)


@pytest.mark.parametrize("tol", [1.6, 1.0, 0.3])
def test_the_hairpin_runs_past_its_chord(tol: float) -> None:
    """The hairpin lies in the vertical x-z plane, within 1.6 m of its
    chord's LINE (its control points too) but 4.6 m past the chord's end:
    a bound from the distance to the line (the projection not clipped to
    the segment) or from the horizontal coordinates only would accept legs
    that leave the tolerance."""
    q = PATHS["hairpin"].segments[0]
    cp = q.control_points
    x = bezier(cp, np.linspace(0, 1, 4001))
    assert np.max(np.abs(x[:, 1])) < 1e-12 and np.max(np.linalg.norm(cp[:, 1:], axis=1)) < 1.6
    assert np.max(x[:, 0]) > 5.5
    pl = polyline(q, tol)
    (cp, ta, tb), = _legs(PATHS["hairpin"], pl)
    worst = _curve_to_leg(cp, ta, tb, pl.points[:-1], pl.points[1:])
    assert worst <= pl.deviation * (1 + 1e-12) + 1e-12 and pl.deviation <= tol
    assert worst >= 0.2 * tol


def test_de_casteljau_pieces_are_the_curve() -> None:
    rng = np.random.default_rng(7)
    for _ in range(20):
        cp = rng.normal(size=(6, 3)) * 10
        t0, t1 = np.sort(rng.uniform(size=2))
        sub = sub_control_points(cp, float(t0), float(t1))
        u = np.linspace(0, 1, 33)
        np.testing.assert_allclose(bezier(sub, u), bezier(cp, t0 + (t1 - t0) * u), atol=1e-11)
        left, right = split_bezier(cp, 0.3)
        np.testing.assert_allclose(bezier(left, u), bezier(cp, 0.3 * u), atol=1e-11)
        np.testing.assert_allclose(bezier(right, u), bezier(cp, 0.3 + 0.7 * u), atol=1e-11)
        # The bound covers the piece (dense distances to the chord segment, independent).
        dense = bezier(sub, np.linspace(0, 1, 2001))
        d = _segment_distance(dense[None], sub[:1], sub[-1:])
        assert np.max(d) <= chord_deviation_bound(sub) * (1 + 1e-12)


def test_zero_chord_piece_bound_is_the_radius() -> None:
    """A closed Bezier piece (first = last control point): the bound is the
    largest control-point distance from that point."""
    cp = np.array([[0, 0, 0], [3, 0, 1], [3, 4, 1], [0, 4, -2], [-1, 1, 0], [0, 0, 0]], dtype=float)
    assert chord_deviation_bound(cp) == pytest.approx(math.sqrt(26.0))
    dense = bezier(cp, np.linspace(0, 1, 2001))
    assert np.max(np.linalg.norm(dense, axis=1)) <= chord_deviation_bound(cp)


def test_polyline_refusals_name_the_argument() -> None:
    path = PATHS["tight"]
    for tol in (0.0, -1.0, math.nan, 1e-12):
        with pytest.raises(ValueError, match="tolerance"):
            polyline(path, tol)
    with pytest.raises(TypeError, match="tolerance"):
        polyline(path, "0.1")  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="path"):
        polyline([path], 0.1)  # type: ignore[arg-type]


# ---------------------------------------------------------------------------
# Setpoints
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["climb_over", "tight", "many", "tiny"])
def test_spatial_setpoints_against_independent_arc_length_and_frenet(name: str) -> None:
    path = PATHS[name]
    speed = 15.0 if name != "tiny" else 1e-2
    rate = 20.0 if name != "tiny" else 1e3
    sp = setpoints(path, rate, speed=speed)
    assert isinstance(sp, Setpoints3) and tuple(sp.columns()) == COLUMNS3
    duration = path.length / speed
    n = math.floor(duration * rate)
    assert sp.t[-1] == duration and len(sp) in (n + 1, n + 2)
    np.testing.assert_array_equal(sp.t[:n + 1], np.arange(n + 1) / rate)
    np.testing.assert_allclose(sp.s, np.minimum(sp.t * speed, path.length), rtol=1e-15, atol=1e-12 * path.length)
    assert sp.s[-1] == path.length and np.all(sp.speed == speed) and np.all(sp.vehicle == 0)
    pos = np.column_stack([sp.x, sp.y, sp.z])
    np.testing.assert_array_equal(pos, path.point_at_length(sp.s))  # the positions are point_at_length(s(t))
    seg, _, local = locate(path, sp.s)
    for j, q in enumerate(path.segments):  # and the independent inverse agrees
        m = seg == j
        cp = q.control_points
        t = param_at_length(cp, np.minimum(local[m], q.length))
        np.testing.assert_allclose(pos[m], bezier(cp, t), atol=1e-9 * max(1.0, path.length))
        ref = frenet(cp, t)
        dh = (sp.heading[m] - ref["heading"] + math.pi) % (2 * math.pi) - math.pi
        assert np.max(np.abs(dh)) <= 1e-7
        np.testing.assert_allclose(sp.climb_angle[m], ref["climb_angle"], atol=1e-7)
        scale = max(1.0, float(np.max(ref["curvature"])))
        np.testing.assert_allclose(sp.curvature[m], ref["curvature"], atol=1e-7 * scale, rtol=1e-6)
        np.testing.assert_allclose(sp.torsion[m], ref["torsion"], atol=1e-6 * scale ** 2, rtol=1e-5)
    assert np.all(sp.heading > -math.pi) and np.all(sp.heading <= math.pi)
    assert np.max(np.abs(np.diff(sp.curvature))) > 0  # not a constant column


def test_arc_length_reference_is_the_core_length() -> None:
    for path in PATHS.values():
        for q in path.segments:
            assert abs(float(arc_length(q.control_points, np.array(1.0))) - q.length) <= 1e-9 * max(1.0, q.length)


def test_setpoints_at_a_join_take_the_next_segment() -> None:
    path = PATHS["tight"]
    q0, q1 = path.segments[:2]
    speed = q0.length  # the join at t = 1 s exactly on a 1 Hz grid
    sp = spatial_setpoints(path, 1.0, speed=speed)
    k = int(np.flatnonzero(sp.t == 1.0)[0])
    assert sp.s[k] == q0.length
    assert sp.curvature[k] == pytest.approx(q1.curvature(0.0), rel=1e-12)
    assert sp.torsion[k] == pytest.approx(q1.torsion(0.0), rel=1e-9)


def test_spatial_setpoints_refusals_name_the_argument() -> None:
    path = PATHS["climb_over"]
    with pytest.raises(ValueError, match="rate_hz"):
        setpoints(path, 1e12, speed=10.0)  # > MAX_SETPOINTS: refused before allocating
    assert math.floor(path.length / 10.0 * 1e12) > MAX_SETPOINTS
    for bad in (0.0, -1.0, math.nan, math.inf):
        with pytest.raises(ValueError, match="rate_hz"):
            setpoints(path, bad, speed=10.0)
        with pytest.raises(ValueError, match="speed"):
            setpoints(path, 10.0, speed=bad)
    with pytest.raises(InvalidInputError, match="speed"):
        setpoints(path, 10.0)
    with pytest.raises(InvalidInputError, match="exactly one of speed, profile, limits"):
        setpoints(path, 10.0, speed=10.0, limits=SpeedLimits(5.0, 20.0))  # a law each: which one?
    with pytest.raises(InvalidInputError, match="interpolator"):
        setpoints(path, 10.0, speed=10.0, interpolator="farouki_shah")
    with pytest.raises(TypeError, match="path"):
        spatial_setpoints("path", 10.0, speed=10.0)  # type: ignore[arg-type]


def test_a_spatial_quintic_is_a_one_segment_path() -> None:
    q = SpatialPHQuintic.from_poses(pose3(0, 0, 10, 0, 0), pose3(50, 20, 30, 45, 10))
    a, b = setpoints(q, 10.0, speed=12.0), setpoints(SpatialPHPath([q]), 10.0, speed=12.0)
    np.testing.assert_array_equal(a.as_array(), b.as_array())
    assert a.as_array().shape == (len(a), len(COLUMNS3))
    np.testing.assert_array_equal(polyline(q, 0.01).points, polyline(SpatialPHPath([q]), 0.01).points)
