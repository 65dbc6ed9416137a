"""Input validation: every bad input raises phfast.InvalidInputError (also a
ValueError) or TypeError, with a message naming the argument."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import phfast
from conftest import hermite_data, pose_problems

P = phfast.PHQuintic
Pose = phfast.Pose
IIE = phfast.InvalidInputError
NAN, INF = float("nan"), float("inf")

CURVE = P.hermite((0, 0), (1, 0), (1, 0), (0, 1))
BATCH = phfast.hermite_batch(np.zeros((2, 2)), np.ones((2, 2)), np.ones((2, 2)), [[0, 1], [1, 0]])


def raises(exc, fn, *substrings):
    """fn() raises exc and the message contains every substring."""
    with pytest.raises(exc) as info:
        fn()
    msg = str(info.value)
    for s in substrings:
        assert s in msg, f"{s!r} not in {msg!r}"
    return info.value


def test_exception_hierarchy():
    assert issubclass(IIE, ValueError)
    assert issubclass(IIE, phfast.PhFastError)
    assert issubclass(phfast.PhFastError, Exception)
    e = raises(ValueError, lambda: Pose(NAN, 0, 0), "x")
    assert isinstance(e, IIE)


# ---------------------------------------------------------------------------
# Real scalars: Pose, k0/k1, t, s
# ---------------------------------------------------------------------------
NON_FINITE = [NAN, INF, -INF, np.float64("nan"), np.float32("inf")]
NOT_REAL = [None, "1.5", True, False, np.bool_(True), 1j, np.complex128(1), [1.0], (1.0,), {}, object()]


@pytest.mark.parametrize("bad", NON_FINITE)
@pytest.mark.parametrize("pos,name", [(0, "x"), (1, "y"), (2, "heading")])
def test_pose_non_finite(pos, name, bad):
    args = [0.0, 0.0, 0.0]
    args[pos] = bad
    raises(IIE, lambda: Pose(*args), name, "finite")
    if name != "heading":
        raises(IIE, lambda: Pose.from_degrees(*args), name)
    else:
        raises(IIE, lambda: Pose.from_degrees(*args), "heading_deg")


@pytest.mark.parametrize("bad", NOT_REAL)
@pytest.mark.parametrize("pos,name", [(0, "x"), (1, "y"), (2, "heading")])
def test_pose_not_real(pos, name, bad):
    args = [0.0, 0.0, 0.0]
    args[pos] = bad
    raises(TypeError, lambda: Pose(*args), name)


def test_pose_huge_int():
    raises(IIE, lambda: Pose(10**400, 0, 0), "x")


@pytest.mark.parametrize("bad", [0.0, -1.0, -1e-300, NAN, INF, -INF])
@pytest.mark.parametrize("name", ["k0", "k1"])
def test_tangent_magnitude_must_be_finite_positive(name, bad):
    raises(IIE, lambda: P.from_poses((0, 0, 0), (1, 1, 0), **{name: bad}), name)


@pytest.mark.parametrize("bad", ["1.5", True, 1j, [1.0], np.array([1.0, 2.0])])
@pytest.mark.parametrize("name", ["k0", "k1"])
def test_tangent_magnitude_type(name, bad):
    raises(TypeError, lambda: P.from_poses((0, 0, 0), (1, 1, 0), **{name: bad}), name)


# ---------------------------------------------------------------------------
# Points and poses
# ---------------------------------------------------------------------------
GOOD = {"p0": (0.0, 0.0), "p5": (1.0, 1.0), "d0": (1.0, 0.0), "d1": (0.0, 1.0)}
BAD_POINT_VALUE = [(NAN, 0.0), (0.0, INF), (-INF, 1.0), complex(NAN, 0), complex(0, INF), np.array([1.0, np.nan])]
BAD_POINT_SHAPE = [(1.0,), (1.0, 2.0, 3.0), [[1.0, 2.0]], [[1.0], [2.0]], np.zeros((2, 2)), (), 5.0]
BAD_POINT_TYPE = [None, "12", "1.5", True, np.array([True, False]), np.array(["1", "2"]), np.array([1, 2], dtype=object), [None, 1.0], [1.0, "2"], np.array([1 + 1j, 2])]


@pytest.mark.parametrize("bad", BAD_POINT_VALUE)
@pytest.mark.parametrize("name", list(GOOD))
def test_hermite_non_finite(name, bad):
    for fn in (P.hermite, P.hermite_all):
        raises(IIE, lambda: fn(**{**GOOD, name: bad}), name, "finite")


@pytest.mark.parametrize("bad", BAD_POINT_SHAPE)
@pytest.mark.parametrize("name", list(GOOD))
def test_hermite_wrong_shape(name, bad):
    for fn in (P.hermite, P.hermite_all):
        e = raises((IIE, TypeError), lambda: fn(**{**GOOD, name: bad}), name)
        if not isinstance(bad, float):
            assert isinstance(e, IIE) and "(x, y)" in str(e)


@pytest.mark.parametrize("bad", BAD_POINT_TYPE)
@pytest.mark.parametrize("name", list(GOOD))
def test_hermite_wrong_type(name, bad):
    for fn in (P.hermite, P.hermite_all):
        raises(TypeError, lambda: fn(**{**GOOD, name: bad}), name)


def test_hermite_coincident_end_points():
    raises(IIE, lambda: P.hermite((1, 2), (1, 2), (1, 0), (0, 1)), "coincide", "p0", "p5")
    raises(IIE, lambda: P.hermite_all((1, 2), (1, 2), (1, 0), (0, 1)), "coincide")
    raises(IIE, lambda: P.from_poses((1, 2, 0), (1, 2, 1)), "coincide")
    # relative to the coordinate magnitude
    raises(IIE, lambda: P.hermite((1e6, 1e6), (1e6, 1e6 + 1e-9), (1, 0), (0, 1)), "coincide")


@pytest.mark.parametrize("name", ["d0", "d1"])
def test_hermite_zero_length_tangent(name):
    raises(IIE, lambda: P.hermite(**{**GOOD, name: (0.0, 0.0)}), name, "zero")
    raises(IIE, lambda: P.hermite(**{**GOOD, name: (-0.0, 0.0)}), name, "zero")
    raises(IIE, lambda: P.hermite(**{**GOOD, name: 0j}), name, "zero")


@pytest.mark.parametrize("name", list(GOOD))
def test_hermite_beyond_supported_magnitude(name):
    raises(IIE, lambda: P.hermite(**{**GOOD, name: (1e101, 1.0)}), name, "magnitude")


@pytest.mark.parametrize("bad", [(0, 0), (0, 0, 0, 0), "abc", None, (0, 0, NAN), (0, NAN, 0), (0, 0, INF), np.array([[0, 0, 0]])])
@pytest.mark.parametrize("name", ["start", "goal"])
def test_from_poses_bad_pose(name, bad):
    kw = {"start": (0, 0, 0), "goal": (1, 1, 0), name: bad}
    raises((IIE, TypeError), lambda: P.from_poses(**kw), name)




@pytest.mark.parametrize(
    "call",
    [
        pytest.param(lambda: P.from_poses((True, 0, 0), (2, 2, 0)), id="pose-tuple"),
        pytest.param(lambda: P.hermite((True, 0), (2, 2), (1, 0), (0, 1)), id="point-tuple"),
        pytest.param(lambda: P.hermite([True, 0.5], (2, 2), (1, 0), (0, 1)), id="point-list-float"),
        pytest.param(lambda: CURVE.curvature([True, 0.5]), id="t-list"),
        pytest.param(lambda: phfast.hermite_batch([[True, 0]], [[2, 2]], [[1, 0]], [[0, 1]]), id="batch-rows"),
    ],
)
def test_bool_inside_sequence_is_refused(call):
    with pytest.raises(TypeError):
        call()


def test_distance_to_bad_pose():
    raises((IIE, TypeError), lambda: Pose(0, 0, 0).distance_to((1, 2)), "other")
    raises(TypeError, lambda: Pose(0, 0, 0).distance_to("x"), "other")


# ---------------------------------------------------------------------------
# select
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("bad", ["", "bogus", "ENERGY", "Rotation", " energy", "length", "energy "])
def test_bad_select_string(bad):
    raises(IIE, lambda: P.hermite(**GOOD, select=bad), "select")
    raises(IIE, lambda: P.from_poses((0, 0, 0), (1, 1, 0), select=bad), "select")
    z = np.zeros((1, 2))
    raises(IIE, lambda: phfast.hermite_batch(z, z + 1, z + 1, z + 1, select=bad), "select")
    raises(IIE, lambda: phfast.poses_batch(np.zeros((1, 3)), np.ones((1, 3)), select=bad), "select")


@pytest.mark.parametrize("bad", [True, 1.0, b"energy", ["energy"], 1j])
def test_bad_select_type(bad):
    raises(TypeError, lambda: P.hermite(**GOOD, select=bad), "select")
    raises(TypeError, lambda: P.from_poses((0, 0, 0), (1, 1, 0), select=bad), "select")


@pytest.mark.parametrize("bad", [-1, 4, 100])
def test_bad_select_branch_index(bad):
    raises(IIE, lambda: P.hermite(**GOOD, select=bad), "select")


@pytest.mark.parametrize("k", range(4))
def test_select_branch_index_picks_that_interpolant(k):
    # select=<index> holds the Hermite branch fixed (order of hermite_all).
    assert P.hermite(**GOOD, select=k) == P.hermite_all(**GOOD)[k]


def test_select_branch_index_numpy_integer():
    assert P.hermite(**GOOD, select=np.int64(2)) == P.hermite(**GOOD, select=2)


# ---------------------------------------------------------------------------
# Curve parameters t, arc lengths s, sample n, derivative order
# ---------------------------------------------------------------------------
T_FUNCS = ["point", "derivative", "tangent", "normal", "curvature", "speed", "arc_length"]
T_OUT_OF_RANGE = [-0.1, 1.1, -1e-300, 1 + 1e-15, 2, -1, NAN, INF, -INF, np.float64(1.5), np.array([0.5, 1.5]), np.array([[0.2, np.nan]]), [0.0, -0.0001]]
T_NOT_REAL = [None, "0.5", True, np.bool_(False), 0.5j, np.array([0.5], dtype=complex), np.array([True]), np.array(["0.5"]), np.array([0.5, None], dtype=object), [0.5, "a"], object()]


@pytest.mark.parametrize("bad", T_OUT_OF_RANGE, ids=repr)
@pytest.mark.parametrize("name", T_FUNCS)
def test_t_outside_unit_interval(name, bad):
    raises(IIE, lambda: getattr(CURVE, name)(bad), "t must")


@pytest.mark.parametrize("bad", T_NOT_REAL, ids=repr)
@pytest.mark.parametrize("name", T_FUNCS)
def test_t_not_real(name, bad):
    raises(TypeError, lambda: getattr(CURVE, name)(bad), "t ")


def test_t_huge_integer():
    raises(IIE, lambda: CURVE.curvature(10**400), "t")


@pytest.mark.parametrize("bad", T_OUT_OF_RANGE, ids=repr)
def test_batch_point_t_outside(bad):
    raises(IIE, lambda: BATCH.point(bad), "t")


@pytest.mark.parametrize("bad", T_NOT_REAL, ids=repr)
def test_batch_point_t_not_real(bad):
    raises(TypeError, lambda: BATCH.point(bad), "t ")


def test_batch_point_t_must_be_1d():
    raises(IIE, lambda: BATCH.point(np.zeros((2, 2))), "t", "1-D")


@pytest.mark.parametrize("bad", [-1e-6, -1.0, 1.01, 1e9, NAN, INF, -INF, np.array([0.1, 100.0]), [0.0, NAN]], ids=repr)
def test_s_outside_length(bad):
    c = CURVE
    if isinstance(bad, float) and bad == 1.01:
        bad = c.length * 1.01
    raises(IIE, lambda: c.param_at_length(bad), "s must")


@pytest.mark.parametrize("bad", [None, "1", True, 1j, np.array([True]), np.array(["a"]), np.array([0.1, None], dtype=object)], ids=repr)
def test_s_not_real(bad):
    raises(TypeError, lambda: CURVE.param_at_length(bad), "s ")


@pytest.mark.parametrize("bad", [1, 0, -1, -(2**40), np.int64(1)])
def test_sample_n_too_small(bad):
    raises(IIE, lambda: CURVE.sample(bad), "n must")
    raises(IIE, lambda: CURVE.sample(bad, "param"), "n must")


@pytest.mark.parametrize("bad", [True, False, 2.5, 3.0, "3", None, [3]])
def test_sample_n_not_integer(bad):
    raises(TypeError, lambda: CURVE.sample(bad), "n must")


@pytest.mark.parametrize("bad", ["", "ARC", "length", "uniform"])
def test_sample_bad_uniform(bad):
    raises(IIE, lambda: CURVE.sample(5, bad), "uniform")
    raises(IIE, lambda: CURVE.sample(5, uniform=bad), "uniform")


def test_sample_uniform_wrong_type_names_argument():
    raises(TypeError, lambda: CURVE.sample(5, uniform=5), "uniform")


@pytest.mark.parametrize("bad", [-1, -100])
def test_derivative_negative_order(bad):
    raises(IIE, lambda: CURVE.derivative(0.5, bad), "order")


@pytest.mark.parametrize("bad", [1.0, 1.5, "2", None, True, 10**30, [1]])
def test_derivative_order_type(bad):
    if bad is None:
        # None means the default order 1.
        np.testing.assert_array_equal(CURVE.derivative(0.5, None), CURVE.derivative(0.5, 1))
        return
    raises(TypeError, lambda: CURVE.derivative(0.5, bad), "order")


# ---------------------------------------------------------------------------
# PHQuintic constructor
# ---------------------------------------------------------------------------
@pytest.mark.parametrize(
    "w,exc,msg",
    [
        ([1, 2], IIE, "w must have three"),
        ([1, 2, 3, 4], IIE, "w must have three"),
        ([], IIE, "w must have three"),
        (None, TypeError, "w must"),
        (5, TypeError, "w must"),
        ([complex(NAN, 0), 1, 1], IIE, "w0"),
        ([1, complex(0, INF), 1], IIE, "w1"),
        ([1, 1, NAN], IIE, "w[2]"),
        (["a", 1, 1], TypeError, "w[0]"),
        ([1, None, 1], TypeError, "w[1]"),
        ([1, 1, True], TypeError, "w[2]"),
        ("abc", TypeError, "w[0]"),
        (np.array([1, None, 2], dtype=object), TypeError, "w[1]"),
        ([0, 0j, 0.0], IIE, "identically zero"),
    ],
    ids=repr,
)
def test_constructor_bad_w(w, exc, msg):
    raises(exc, lambda: P((0, 0), w), msg)


@pytest.mark.parametrize("bad", [(NAN, 0), (0, INF), None, "ab", (1, 2, 3), True])
def test_constructor_bad_p0(bad):
    raises((IIE, TypeError), lambda: P(bad, [1, 1, 1]), "p0")


# ---------------------------------------------------------------------------
# Batches
# ---------------------------------------------------------------------------
def _hb(**over):
    args = {"p0": np.zeros((3, 2)), "p5": np.ones((3, 2)), "d0": np.tile([1.0, 0.0], (3, 1)), "d1": np.tile([0.0, 1.0], (3, 1))}
    args.update(over)
    return phfast.hermite_batch(**args)


@pytest.mark.parametrize("name", ["p0", "p5", "d0", "d1"])
def test_hermite_batch_bad_arrays(name):
    raises(IIE, lambda: _hb(**{name: np.zeros((3, 3))}), name, "(N, 2)")
    raises(IIE, lambda: _hb(**{name: np.zeros(6)}), name, "(N, 2)")
    raises(IIE, lambda: _hb(**{name: np.zeros((3, 2, 1))}), name, "(N, 2)")
    raises(IIE, lambda: _hb(**{name: 1.0}), name)
    bad = np.ones((3, 2))
    bad[1, 0] = np.nan
    raises(IIE, lambda: _hb(**{name: bad}), f"{name}[1, 0]", "finite")
    bad[1, 0] = np.inf
    raises(IIE, lambda: _hb(**{name: bad}), f"{name}[1, 0]", "finite")
    for t in (None, "x", np.ones((3, 2), dtype=bool), np.ones((3, 2), dtype=complex), np.ones((3, 2)).astype(object), np.full((3, 2), "1")):
        raises(TypeError, lambda: _hb(**{name: t}), name)
    raises(IIE, lambda: _hb(**{name: np.ones((2, 2))}), "lengths differ")


def test_hermite_batch_row_errors_name_the_row():
    p5 = np.ones((3, 2))
    p5[2] = 0.0
    raises(IIE, lambda: _hb(p5=p5), "row 2", "coincide")
    d0 = np.tile([1.0, 0.0], (3, 1))
    d0[1] = 0.0
    raises(IIE, lambda: _hb(d0=d0), "row 1", "d0", "zero")
    big = np.ones((3, 2))
    big[0, 1] = 1e101
    raises(IIE, lambda: _hb(p5=big), "row 0", "p5", "magnitude")


def _pb(**over):
    args = {"starts": np.zeros((3, 3)), "goals": np.column_stack([np.ones((3, 2)), np.zeros(3)])}
    args.update(over)
    return phfast.poses_batch(**args)


@pytest.mark.parametrize("name", ["starts", "goals"])
def test_poses_batch_bad_arrays(name):
    raises(IIE, lambda: _pb(**{name: np.zeros((3, 2))}), name, "(N, 3)")
    raises(IIE, lambda: _pb(**{name: np.zeros(9)}), name, "(N, 3)")
    bad = np.zeros((3, 3)) + (0 if name == "starts" else 1)
    bad[2, 2] = np.nan
    raises(IIE, lambda: _pb(**{name: bad}), f"{name}[2, 2]", "finite")
    for t in (None, "x", np.ones((3, 3), dtype=bool), np.ones((3, 3), dtype=complex), np.zeros((3, 3)).astype(object)):
        raises(TypeError, lambda: _pb(**{name: t}), name)


def test_poses_batch_count_mismatch_and_rows():
    raises(IIE, lambda: _pb(goals=np.ones((2, 3))), "3 start poses but 2 goal poses")
    raises(IIE, lambda: _pb(goals=np.zeros((3, 3))), "row 0", "coincide")


@pytest.mark.parametrize("name", ["k0", "k1"])
def test_poses_batch_bad_magnitudes(name):
    raises(IIE, lambda: _pb(**{name: -1.0}), "row 0", name)
    raises(IIE, lambda: _pb(**{name: 0.0}), name)
    raises(IIE, lambda: _pb(**{name: NAN}), name)
    raises(IIE, lambda: _pb(**{name: INF}), name)
    raises(IIE, lambda: _pb(**{name: np.array([1.0, np.nan, 1.0])}), "row 1", name)
    raises(IIE, lambda: _pb(**{name: np.array([1.0, 1.0])}), name, "2 values for 3")
    raises(IIE, lambda: _pb(**{name: np.ones((3, 1))}), name)
    for t in ("1", True, np.array([True, True, True]), 1j, np.ones(3, dtype=complex), np.ones(3).astype(object)):
        raises(TypeError, lambda: _pb(**{name: t}), name)


# ---------------------------------------------------------------------------
# Never NaN for valid input
# ---------------------------------------------------------------------------
def _no_nan(c):
    vals = [c.length, c.bending_energy, c.bending_energy_error, c.max_curvature, c.max_curvature_param, c.rotation_index, c.total_turning]
    assert not any(math.isnan(v) for v in vals), vals
    ts = np.linspace(0, 1, 65)
    for name in T_FUNCS:
        assert not np.any(np.isnan(getattr(c, name)(ts))), name
    assert not np.any(np.isnan(c.param_at_length(np.linspace(0, c.length, 9))))
    assert not np.any(np.isnan(c.sample(9)))
    for p in (c.start, c.end):
        assert not any(math.isnan(v) for v in p)


@given(hermite_data())
def test_no_nan_hermite_all(data):
    for c in P.hermite_all(*data):
        _no_nan(c)


@given(pose_problems(), st.sampled_from(["rotation", "energy"]))
def test_no_nan_from_poses(prob, select):
    s, g, k0, k1 = prob
    _no_nan(P.from_poses(s, g, k0=k0, k1=k1, select=select))


@pytest.mark.parametrize(
    "data",
    [
        ((0, 0), (1, 0), (1, 0), (1, 0)),  # straight
        ((0, 0), (1, 0), (1, 0), (-1, 0)),  # U-turn, mirror tie
        ((0, 0), (1, 0), (-1, 0), (-1, 0)),  # backwards
        ((0, 0), (1, 0), (1e-9, 0), (1e-9, 0)),  # tiny tangents
        ((0, 0), (1, 0), (1e3, 1e3), (1e3, -1e3)),  # large tangents (1400 x chord)
        ((0, 0), (1e-6, 0), (1e-4, 0), (0, 1e-4)),  # small chord (tangents 100 x)
        ((1e99, 1e99), (-1e99, -1e99), (1e99, 0), (0, 1e99)),  # supported maximum
    ],
)
def test_no_nan_extreme_but_valid(data):
    for c in P.hermite_all(*data):
        _no_nan(c)
        # and every interpolant ends where asked (hermite.END_TOLERANCE)
        p5 = complex(*data[1])
        scale = max(abs(p5 - complex(*data[0])), *map(abs, data[0]), *map(abs, data[1]))
        assert abs(complex(*c.control_points[-1]) - p5) <= 1e-12 * scale


@pytest.mark.parametrize(
    "data",
    [
        ((0, 0), (1, 0), (1e6, 1e6), (1e6, -1e6)),  # tangents 1.4e6 x the chord
        ((0, 0), (1e-12, 0), (1, 0), (0, 1)),  # chord 1e-12 x the tangents
    ],
    ids=["huge-tangents", "tiny-chord"],
)
def test_hermite_data_whose_curve_would_miss_its_end_is_refused(data):
    """Tangents far larger than the chord: the terms summing to the chord
    cancel, rounding moves the end by more than 1e-12 x the scale. Refused,
    naming the magnitudes, not returned wrong."""
    with pytest.raises(ValueError, match=r"tangent magnitudes too large.*\|d0\|"):
        P.hermite_all(*data)
