"""Hermite interpolation: the published reference case, the four
interpolants, the selection rules and geometric invariances."""

from __future__ import annotations

import cmath
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import phfast
from conftest import (
    REF_D0,
    REF_D1,
    REF_ENERGY,
    REF_LENGTH,
    REF_P0,
    REF_P2,
    REF_P3,
    REF_P5,
    angle_diff,
    hermite_data,
    mp_arc_length,
    mp_bending_energy,
    pose_problems,
    ref_cps_of,
    ref_derivative,
    rel_err,
)

P = phfast.PHQuintic
SELECTS = ["rotation", "energy"]


# ---------------------------------------------------------------------------
# Published reference case (Farouki & Dong 2015, Algorithm 952)
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("select", [None, "rotation", "energy"])
def test_published_reference_case(select):
    c = P.hermite(REF_P0, REF_P5, REF_D0, REF_D1, select=select) if select else P.hermite(REF_P0, REF_P5, REF_D0, REF_D1)
    cp = c.control_points
    # Published to 6 decimals: 1e-6 absolute (half a unit in the last digit
    # plus rounding).
    np.testing.assert_allclose(cp[2], REF_P2, rtol=0, atol=1e-6)
    np.testing.assert_allclose(cp[3], REF_P3, rtol=0, atol=1e-6)
    np.testing.assert_allclose(cp[0], REF_P0, rtol=0, atol=1e-15)
    np.testing.assert_allclose(cp[5], REF_P5, rtol=0, atol=1e-14)
    # p1 = p0 + d0/5, p4 = p5 - d1/5 (Hermite conditions on a quintic).
    np.testing.assert_allclose(cp[1], np.add(REF_P0, np.divide(REF_D0, 5)), rtol=0, atol=1e-14)
    np.testing.assert_allclose(cp[4], np.subtract(REF_P5, np.divide(REF_D1, 5)), rtol=0, atol=1e-14)
    # Published to 9 decimals: 1e-9 absolute.
    assert abs(c.length - REF_LENGTH) < 1e-9
    assert abs(c.bending_energy - REF_ENERGY) < 1e-9
    # and our own independent quadratures agree with the published values.
    assert abs(mp_arc_length(c) - REF_LENGTH) < 1e-9
    assert abs(mp_bending_energy(c) - REF_ENERGY) < 1e-9
    assert c.is_regular


def test_reference_case_is_symmetric_s_curve(ref_curve):
    # Symmetric data: the good interpolant is point-symmetric about the chord
    # midpoint, its total turning is 0 (the curvature changes sign at t=1/2).
    assert abs(ref_curve.total_turning) < 1e-12
    assert abs(ref_curve.curvature(0.5)) < 1e-12 * ref_curve.max_curvature
    mid = (np.array(REF_P0) + np.array(REF_P5)) / 2
    np.testing.assert_allclose(ref_curve.point(0.5), mid, atol=1e-14 * 5)


# ---------------------------------------------------------------------------
# The four interpolants
# ---------------------------------------------------------------------------
def _check_interpolates(cands, p0, p5, d0, d1):
    scale = max(np.max(np.abs(p0)), np.max(np.abs(p5)), np.max(np.abs(d0)), np.max(np.abs(d1)))
    for c in cands:
        # Relative 1e-12 of the data magnitude.
        np.testing.assert_allclose(c.point(0.0), p0, rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(c.point(1.0), p5, rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(c.derivative(0.0, 1), d0, rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(c.derivative(1.0, 1), d1, rtol=0, atol=1e-12 * scale)
        # And the same from our own Bezier evaluation of the control points.
        cps = ref_cps_of(c)
        for t, want in ((0.0, d0), (1.0, d1)):
            z = complex(ref_derivative(cps, t, 1))
            assert abs(z - complex(*want)) <= 1e-12 * scale
        assert abs(cps[5] - complex(*p5)) <= 1e-12 * scale
        # PH identity |r'(t)|^2 == sigma(t)^2, 1e-12 relative to the max.
        ts = np.linspace(0, 1, 33)
        sq = np.sum(c.derivative(ts, 1) ** 2, axis=1)
        np.testing.assert_allclose(sq, c.speed(ts) ** 2, rtol=0, atol=1e-12 * sq.max())


def test_hermite_all_reference_case():
    cands = P.hermite_all(REF_P0, REF_P5, REF_D0, REF_D1)
    assert isinstance(cands, list) and len(cands) == 4
    assert all(isinstance(c, P) for c in cands)
    _check_interpolates(cands, REF_P0, REF_P5, REF_D0, REF_D1)
    # The four are distinct curves.
    cps = [c.control_points for c in cands]
    for i in range(4):
        for j in range(i + 1, 4):
            assert np.max(np.abs(cps[i] - cps[j])) > 1e-6
    assert P.hermite(REF_P0, REF_P5, REF_D0, REF_D1) in cands


@given(hermite_data())
def test_hermite_all_interpolates_random_data(data):
    p0, p5, d0, d1 = data
    _check_interpolates(P.hermite_all(p0, p5, d0, d1), p0, p5, d0, d1)


def test_hermite_all_order_of_signs():
    # Documented order (w2 sign, w1 sign) = (+,+), (+,-), (-,+), (-,-):
    # candidates 0,1 share w2 and 2,3 share -w2 (up to the global sign of w,
    # which does not change the curve); within a pair w1 differs.
    cands = P.hermite_all(REF_P0, REF_P5, REF_D0, REF_D1)
    w = [c.w for c in cands]
    ratio = lambda a: a[2] / a[0]  # noqa: E731  invariant under w -> -w
    assert abs(ratio(w[0]) - ratio(w[1])) < 1e-12
    assert abs(ratio(w[2]) - ratio(w[3])) < 1e-12
    assert abs(ratio(w[0]) + ratio(w[2])) < 1e-12
    w0 = cmath.sqrt(complex(*REF_D0))
    for c in cands:
        assert abs(c.w[0] ** 2 - w0**2) < 1e-12


def test_hermite_accepts_complex_and_arrays():
    a = P.hermite(REF_P0, REF_P5, REF_D0, REF_D1)
    b = P.hermite(complex(*REF_P0), complex(*REF_P5), complex(*REF_D0), complex(*REF_D1))
    c = P.hermite(np.array(REF_P0), list(REF_P5), np.array(REF_D0, dtype=np.float32).astype(float), tuple(REF_D1))
    d = P.hermite(np.array([0.8, 1.4]), (42 / 10, 36 / 10), (8, -3), np.array([8, -3], dtype=np.int64))
    assert a == b == c == d


# ---------------------------------------------------------------------------
# Selection
# ---------------------------------------------------------------------------
@pytest.mark.parametrize(
    "p0,p5,d0,d1",
    [
        ((0, 0), (3, 0), (3, 0), (3, 0)),
        ((0, 0), (3, 0), (1.5, 0), (6, 0)),
        ((1, 2), (4, 8), (1, 2), (2, 4)),
        ((-1, -1), (-4, -5), (-3, -4), (-6, -8)),
        ((5, 5), (5, -5), (0, -10), (0, -7)),
    ],
)
@pytest.mark.parametrize("select", SELECTS)
def test_collinear_data_give_the_straight_line(p0, p5, d0, d1, select):
    c = P.hermite(p0, p5, d0, d1, select=select)
    chord = math.dist(p0, p5)
    assert c.is_regular
    assert c.max_curvature < 1e-12 / chord
    assert c.bending_energy == 0.0 or c.bending_energy < 1e-20
    assert c.rotation_index < 1e-12
    assert abs(c.length - chord) < 1e-12 * chord
    # every point lies on the chord line (1e-12 of the chord).
    u = np.subtract(p5, p0) / chord
    rel = c.point(np.linspace(0, 1, 21)) - np.array(p0)
    assert np.max(np.abs(rel[:, 0] * u[1] - rel[:, 1] * u[0])) < 1e-12 * chord
    # and three of the four interpolants are not straight-and-regular
    # (they pass through a cusp or leave the line).
    others = [k for k in P.hermite_all(p0, p5, d0, d1) if k != c]
    assert len(others) == 3
    assert all((not k.is_regular) or k.max_curvature > 1e-9 for k in others)


@given(
    st.floats(-math.pi, math.pi),
    st.floats(0.1, 50),
    st.floats(0.5, 2.0),
    st.floats(0.5, 2.0),
    st.tuples(st.floats(-50, 50), st.floats(-50, 50)),
)
def test_collinear_data_random(phi, chord, m0, m1, p0):
    u = np.array([math.cos(phi), math.sin(phi)])
    p5 = tuple(np.array(p0) + chord * u)
    d0, d1 = tuple(m0 * chord * u), tuple(m1 * chord * u)
    c = P.hermite(p0, p5, d0, d1)
    assert c.is_regular
    # Straight line: |kappa| at rounding level of 1/chord (1e-9 / chord).
    assert c.max_curvature < 1e-9 / chord
    assert abs(c.length - chord) < 1e-11 * chord
    assert c.rotation_index < 1e-9


def _regular(cands):
    return [c for c in cands if c.is_regular]


@given(hermite_data())
def test_select_energy_is_minimal_among_regular(data):
    cands = P.hermite_all(*data)
    reg = _regular(cands)
    c = P.hermite(*data, select="energy")
    assert c in cands
    if reg:
        assert c.is_regular
        # Ties are resolved by the documented 1e-9 relative closeness, so the
        # chosen energy may exceed the minimum by at most that.
        for k in reg:
            assert c.bending_energy <= k.bending_energy * (1 + 1e-9) + 1e-300


@given(hermite_data())
def test_select_rotation_is_minimal_among_regular(data):
    cands = P.hermite_all(*data)
    reg = _regular(cands)
    c = P.hermite(*data, select="rotation")
    assert c in cands
    assert P.hermite(*data) == c  # default is "rotation"
    if reg:
        assert c.is_regular
        for k in reg:
            assert c.rotation_index <= k.rotation_index * (1 + 1e-9) + 1e-12


@settings(max_examples=6)
@given(hermite_data())
def test_selected_metrics_against_mpmath(data):
    # The chosen curve's energy against our own 30-digit quadrature (1e-10 rel).
    c = P.hermite(*data, select="energy")
    assume(c.is_regular)
    e = mp_bending_energy(c)
    assert abs(c.bending_energy - e) <= 1e-10 * e + 1e-14 / c.length


@pytest.mark.parametrize("select", SELECTS)
@pytest.mark.parametrize("goal", [(0, 2), (3, 1), (-2, -5)])
def test_u_turn_plus_and_minus_pi_are_identical(select, goal):
    s = phfast.Pose(0, 0, 0)
    a = P.from_poses(s, (*goal, math.pi), select=select)
    b = P.from_poses(s, (*goal, -math.pi), select=select)
    c = P.from_poses(s, phfast.Pose(*goal, 3 * math.pi), select=select)
    assert a == b
    np.testing.assert_array_equal(a.control_points, b.control_points)
    assert angle_diff(a.end.heading, math.pi) < 1e-12
    assert abs(c.end.heading - a.end.heading) < 1e-12
    # And as start heading.
    x = P.from_poses((0, 0, math.pi), (*goal, 0.0), select=select)
    y = P.from_poses((0, 0, -math.pi), (*goal, 0.0), select=select)
    assert x == y


@pytest.mark.parametrize("select", SELECTS)
@given(
    alpha=st.floats(-math.pi, math.pi),
    chord=st.floats(0.1, 100),
    k0=st.one_of(st.none(), st.floats(0.1, 200)),
    k1=st.one_of(st.none(), st.floats(0.1, 200)),
    backwards=st.booleans(),
)
def test_mirror_image_tie_goes_to_left_turn(select, alpha, chord, k0, k1, backwards):
    # Data symmetric about the chord line: start heading along the chord,
    # goal heading against it (or vice versa). The candidates come in mirror
    # pairs with equal rotation index and energy; the left turn must win.
    e = cmath.exp(1j * alpha)
    p5 = chord * e
    h0, h1 = (alpha, alpha + math.pi) if not backwards else (alpha + math.pi, alpha)
    c = P.from_poses((0, 0, h0), (p5.real, p5.imag, h1), k0=k0, k1=k1, select=select)
    assert c.total_turning > 0
    # headings differ by pi, so the turning is pi modulo 2 pi (1e-9).
    assert angle_diff(c.total_turning, math.pi) < 1e-9
    # its mirror image about the chord line is among the candidates, with the
    # same rotation index and energy but turning right.
    d0 = (c.derivative(0.0) @ np.array([1, 1j]))
    d1 = (c.derivative(1.0) @ np.array([1, 1j]))
    cands = P.hermite_all((0, 0), (p5.real, p5.imag), d0, d1)
    refl = lambda z: e * np.conj(z / e)  # noqa: E731  reflection about the chord
    mine = refl(c.point(np.linspace(0, 1, 9)) @ np.array([1, 1j]))
    mirror = [k for k in cands if np.allclose(k.point(np.linspace(0, 1, 9)) @ np.array([1, 1j]), mine, rtol=0, atol=1e-9 * (chord + 1))]
    assert len(mirror) == 1
    m = mirror[0]
    assert m.total_turning < 0
    assert rel_err(m.rotation_index, c.rotation_index) < 1e-9


def test_mirror_image_tie_simple():
    c = P.from_poses((0, 0, 0), (1, 0, math.pi))
    assert c.total_turning > 0
    assert abs(c.total_turning - math.pi) < 1e-9
    # the mirror image (about the x-axis) is among the candidates
    cands = P.hermite_all((0, 0), (1, 0), (1, 0), (-1, 0))
    mirrors = [k for k in cands if np.allclose(k.control_points * [1, -1], c.control_points, atol=1e-14)]
    assert mirrors and mirrors[0].total_turning < 0


# ---------------------------------------------------------------------------
# From poses: end poses, invariances
# ---------------------------------------------------------------------------
@given(pose_problems(), st.sampled_from(SELECTS))
def test_end_poses_reproduced(prob, select):
    s, g, k0, k1 = prob
    c = P.from_poses(s, g, k0=k0, k1=k1, select=select)
    scale = max(map(abs, (*s[:2], *g[:2], 1.0)))
    # Positions 1e-12 of the coordinate scale; headings 1e-9 modulo 2 pi.
    np.testing.assert_allclose(c.start.position, s[:2], rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(c.end.position, g[:2], rtol=0, atol=1e-12 * scale)
    assert angle_diff(c.start.heading, s[2]) < 1e-9
    assert angle_diff(c.end.heading, g[2]) < 1e-9
    chord = math.dist(s[:2], g[:2])
    # tangent magnitudes are k0, k1 (chord by default), 1e-12 relative.
    assert rel_err(c.speed(0.0), chord if k0 is None else k0) < 1e-12
    assert rel_err(c.speed(1.0), chord if k1 is None else k1) < 1e-12
    for v in (c.length, c.max_curvature, c.bending_energy, c.rotation_index, c.total_turning):
        assert not math.isnan(v)


def test_from_poses_accepts_pose_objects_and_tuples():
    s, g = phfast.Pose(1, 2, 0.3), phfast.Pose(5, 7, 1.3)
    a = P.from_poses(s, g)
    assert a == P.from_poses((1, 2, 0.3), [5, 7, 1.3]) == P.from_poses(np.array([1.0, 2, 0.3]), g)
    assert a == P.from_poses(s, g, None, None, None)
    assert a == P.from_poses(s, g, k0=None, k1=None, select="rotation")
    chord = math.dist((1, 2), (5, 7))
    assert a == P.from_poses(s, g, k0=chord, k1=chord)
    # equals hermite with d = k e^{i theta}
    d0 = (chord * math.cos(0.3), chord * math.sin(0.3))
    d1 = (chord * math.cos(1.3), chord * math.sin(1.3))
    assert a == P.hermite((1, 2), (5, 7), d0, d1)


METRICS = ["length", "max_curvature", "bending_energy", "rotation_index"]


def _metrics(c):
    m = {k: getattr(c, k) for k in METRICS}
    # Rounding-noise scale of the curvature of a (nearly) straight curve:
    # kappa = 2N/D^2 amplifies rounding where the speed is small, so the floor
    # is L / min(speed)^2 (1/m).
    m["kscale"] = m["length"] / float(np.min(c.speed(np.linspace(0, 1, 257)))) ** 2
    # Rounding of the coordinates themselves grows with the distance from the
    # origin: a curve of chord L at distance R carries R / L times the noise
    # (a straight 0.25 m curve 512 m out: kappa 4.8e-12 1/m of pure noise).
    far = float(np.max(np.abs(c.control_points)))
    m["kscale"] *= max(1.0, far / max(m["length"], 1e-300))
    return m


def _similar(a, b, rel=1e-9, scale_len=1.0):
    # length scales with lambda, curvature and energy with 1/lambda; all to
    # `rel` relative. For (nearly) straight curves, where curvature is rounding
    # noise, the floors are 1e-3 * kscale (absolute 1e-12 * kscale) and 1e-3
    # turns (absolute 1e-12 turns).
    L = b["length"]
    fk = 1e-3 * b["kscale"]
    assert rel_err(a["length"] * scale_len, L) < rel
    assert rel_err(a["max_curvature"] / scale_len, b["max_curvature"], floor=fk) < rel
    assert rel_err(a["bending_energy"] / scale_len, b["bending_energy"], floor=fk) < rel
    assert rel_err(a["rotation_index"], b["rotation_index"], floor=1e-3) < rel


@given(pose_problems(), st.floats(-1000, 1000), st.floats(-1000, 1000), st.floats(-math.pi, math.pi), st.sampled_from(SELECTS))
def test_invariance_under_rigid_motion(prob, dx, dy, alpha, select):
    s, g, k0, k1 = prob
    c = P.from_poses(s, g, k0=k0, k1=k1, select=select)
    assume(c.is_regular)
    e = cmath.exp(1j * alpha)

    def move(p):
        z = complex(p[0], p[1]) * e + complex(dx, dy)
        return (z.real, z.imag, p[2] + alpha)

    m = P.from_poses(move(s), move(g), k0=k0, k1=k1, select=select)
    # Same shape: 1e-9 relative (translation by up to 1e3 costs ~1e-13).
    _similar(_metrics(c), _metrics(m))
    assert abs(c.total_turning - m.total_turning) < 1e-9 * max(1.0, abs(c.total_turning))
    # and the curve is the moved curve (pointwise, 1e-9 of the scale).
    scale = 1000.0 + max(map(abs, (*s[:2], *g[:2])))
    moved = (c.point(np.linspace(0, 1, 9)) @ np.array([1, 1j])) * e + complex(dx, dy)
    np.testing.assert_allclose(m.point(np.linspace(0, 1, 9)), np.stack([moved.real, moved.imag], 1), atol=1e-9 * scale)


@given(hermite_data(), st.floats(-math.pi, math.pi), st.sampled_from(SELECTS))
def test_hermite_invariance_under_rotation(data, alpha, select):
    p0, p5, d0, d1 = data
    c = P.hermite(p0, p5, d0, d1, select=select)
    assume(c.is_regular)
    e = cmath.exp(1j * alpha)
    rot = lambda v: complex(*v) * e  # noqa: E731
    m = P.hermite(rot(p0), rot(p5), rot(d0), rot(d1), select=select)
    _similar(_metrics(c), _metrics(m))


@given(pose_problems(), st.floats(0.001, 1000), st.sampled_from(SELECTS))
def test_scaling(prob, lam, select):
    s, g, k0, k1 = prob
    c = P.from_poses(s, g, k0=k0, k1=k1, select=select)
    assume(c.is_regular)
    sc = lambda p: (p[0] * lam, p[1] * lam, p[2])  # noqa: E731
    m = P.from_poses(sc(s), sc(g), k0=None if k0 is None else k0 * lam, k1=None if k1 is None else k1 * lam, select=select)
    # length x lambda, curvature / lambda, energy / lambda, rotation index
    # unchanged: 1e-9 relative.
    _similar(_metrics(c), _metrics(m), scale_len=lam)
    ts = np.linspace(0, 1, 7)
    np.testing.assert_allclose(m.curvature(ts) * lam, c.curvature(ts), rtol=1e-9, atol=1e-9 * c.max_curvature + 1e-12 * _metrics(c)["kscale"])




@pytest.mark.parametrize(
    "lam",
    [
        1e-300,
        1e-200,
        1e-170,
        1e-160,
        1e-158,
        1e-155,
        1e-150,
        1e-120,
        1e-110,
        1e-100,
        1e-50,
        1e50,
        1e90,
        1e99,
    ],
)
def test_extreme_scales_are_accurate_or_refused(lam):
    # The published case scaled by lam: either a clean InvalidInputError, or
    # the interpolation conditions hold (1e-12 relative) and length x lam,
    # energy / lam, max curvature / lam, rotation index unchanged (1e-9 rel).
    sc = lambda v: (v[0] * lam, v[1] * lam)  # noqa: E731
    data = (sc(REF_P0), sc(REF_P5), sc(REF_D0), sc(REF_D1))
    try:
        c = P.hermite(*data)
    except phfast.InvalidInputError:
        return
    ref = P.hermite(REF_P0, REF_P5, REF_D0, REF_D1)
    _check_interpolates([c], *data)
    assert rel_err(c.length / lam, REF_LENGTH) < 1e-9
    assert rel_err(c.bending_energy * lam, REF_ENERGY) < 1e-9
    assert rel_err(c.max_curvature * lam, ref.max_curvature) < 1e-9
    assert abs(c.rotation_index - ref.rotation_index) < 1e-9
    for v in (c.bending_energy_error, c.max_curvature_param, c.total_turning):
        assert not math.isnan(v)


@given(pose_problems())
def test_reversed_problem_gives_reversed_curve_metrics(prob):
    # Swapping start and goal and reversing the headings gives the reversed
    # traversal of the same curve set: same length, energy, max curvature.
    s, g, k0, k1 = prob
    c = P.from_poses(s, g, k0=k0, k1=k1, select="energy")
    assume(c.is_regular)
    r = P.from_poses((*g[:2], g[2] + math.pi), (*s[:2], s[2] + math.pi), k0=k1, k1=k0, select="energy")
    assume(r.is_regular)
    assert rel_err(c.bending_energy, r.bending_energy, floor=1e-12 / c.length) < 1e-9
    assert rel_err(c.length, r.length) < 1e-9
