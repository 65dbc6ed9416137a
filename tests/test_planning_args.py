"""Bad input for every public planning function.

``phfast.plan``, ``phfast.plan_curvature``, ``phfast.plan_waypoint``,
``phfast.check_path``, ``phfast.classify`` and ``phfast.planning.free_length``
must reject bad arguments with a ``ValueError`` (``InvalidInputError`` is
one) or a ``TypeError`` whose message names the argument. A geometric
impossibility (an obstacle over the start or the goal) is not bad input: it
is an infeasible result with a reason, never an exception.

Where a function does not validate today, the test states the expected
behaviour and is marked ``xfail(strict=True)`` with the observed behaviour.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import phfast
from phfast import Circle, InvalidInputError, PHPath, PHQuintic, PlanResult, Pose, Rectangle
from phfast.planning import free_length

START = Pose.from_degrees(14, 6, 60)
GOAL = Pose.from_degrees(17, 40, 60)
OBST = Rectangle((15.5, 23), 8, 3)
KAPPA = 0.2
DSAFE = 1.0
PATH = PHPath([PHQuintic.from_poses(START, GOAL)])

# Fast settings for the baseline where it actually runs.
FAST_CV = {"grid": 8, "explain": False}


# ---------------------------------------------------------------------------
# Callers: every function under one signature, f(**overrides)
# ---------------------------------------------------------------------------
def _plan(method):
    def call(start=START, goal=GOAL, obstacles=(OBST,), kappa_max=KAPPA, d_safe=DSAFE, **opts):
        return phfast.plan(start, goal, obstacles, kappa_max, d_safe, method=method, **opts)

    call.__name__ = f"plan[{method}]"
    return call


def _plan_curvature(start=START, goal=GOAL, obstacles=(OBST,), kappa_max=KAPPA, d_safe=DSAFE, **opts):
    return phfast.plan_curvature(start, goal, obstacles, kappa_max, d_safe, **opts)


def _plan_waypoint(start=START, goal=GOAL, obstacles=(OBST,), kappa_max=KAPPA, d_safe=DSAFE, **opts):
    return phfast.plan_waypoint(start, goal, obstacles, kappa_max, d_safe, **opts)


def _check_path(path=PATH, obstacles=(OBST,), kappa_max=KAPPA, d_safe=DSAFE):
    return phfast.check_path(path, obstacles, kappa_max, d_safe)


def _classify(start=START, goal=GOAL, mode="paper"):
    return phfast.classify(start, goal, mode)


def _free_length(start=START, goal=GOAL, kappa_max=KAPPA, **opts):
    return free_length(start, goal, kappa_max, **opts)


FUNCS = {
    **{f"plan-{m}": _plan(m) for m in ("auto", "direct", "curvature", "waypoint")},
    "plan_curvature": _plan_curvature,
    "plan_waypoint": _plan_waypoint,
    "check_path": _check_path,
    "classify": _classify,
    "free_length": _free_length,
}


def _xfail(reason: str):
    return pytest.mark.xfail(strict=True, reason=reason)


# Known failures: (test, param id) -> what happens instead of the expected
# rejection. Empty: the ones found when this file was written (plan()'s grid
# cap, plan_curvature's flags, plan_waypoint(rule=''), classify in the chord
# frame with coincident positions) are fixed, and their cases stay below.
KNOWN_FAILURES: dict[tuple[str, str], str] = {}


def _cases(values, funcs, test):
    """pytest params (func_name, value) for every function and bad value,
    the known failures of ``test`` marked xfail(strict)."""
    out = []
    for fname in funcs:
        for val in values:
            pid = f"{fname}-{val!r}"
            reason = KNOWN_FAILURES.get((test, pid))
            marks = (_xfail(reason),) if reason else ()
            out.append(pytest.param(fname, val, marks=marks, id=pid))
    return out


def _expect_rejected(fname, name, **kwargs):
    with pytest.raises((ValueError, TypeError)) as info:
        FUNCS[fname](**kwargs)
    assert name in str(info.value), f"message does not name {name!r}: {info.value}"
    return info.value


# ---------------------------------------------------------------------------
# kappa_max and d_safe
# ---------------------------------------------------------------------------
BAD_KAPPA = [math.nan, -0.2, 0.0, 0, math.inf, -math.inf, True, False, "0.2", [0.2], np.float64("nan"), 1j]
KAPPA_FUNCS = ["plan-auto", "plan-direct", "plan-curvature", "plan-waypoint", "plan_curvature", "plan_waypoint",
               "check_path", "free_length"]


@pytest.mark.parametrize("fname, value", _cases(BAD_KAPPA, KAPPA_FUNCS, "kappa_max"))
def test_bad_kappa_max(fname, value):
    _expect_rejected(fname, "kappa_max", kappa_max=value)


BAD_DSAFE = [math.nan, -1.0, -1e-12, math.inf, True, "1", None, [1.0], np.float64("inf")]
DSAFE_FUNCS = ["plan-auto", "plan-direct", "plan-curvature", "plan-waypoint", "plan_curvature", "plan_waypoint",
               "check_path"]


@pytest.mark.parametrize("fname, value", _cases(BAD_DSAFE, DSAFE_FUNCS, "d_safe"))
def test_bad_d_safe(fname, value):
    _expect_rejected(fname, "d_safe", d_safe=value)


@pytest.mark.parametrize("fname", KAPPA_FUNCS)
def test_kappa_max_none_is_allowed(fname):
    kw = FAST_CV if fname in ("plan_curvature", "plan-curvature") else {}
    FUNCS[fname](kappa_max=None, **kw)


# ---------------------------------------------------------------------------
# max_iterations (waypoint), grid and k_range (baseline)
# ---------------------------------------------------------------------------
BAD_ITERATIONS = [-1, -100, 2.5, 3.0, "3", None, True, math.nan]


@pytest.mark.parametrize(
    "fname, value",
    _cases(BAD_ITERATIONS, ["plan_waypoint", "plan-waypoint", "plan-auto", "plan-direct", "plan-curvature"],
           "max_iterations"),
)
def test_bad_max_iterations(fname, value):
    _expect_rejected(fname, "max_iterations", max_iterations=value)


BAD_WAYPOINTS = [-1, 1.5, "2", True]


@pytest.mark.parametrize(
    "fname, value",
    _cases(BAD_WAYPOINTS, ["plan_waypoint", "plan-waypoint", "plan-auto", "plan-direct", "plan-curvature"],
           "max_waypoints"),
)
def test_bad_max_waypoints(fname, value):
    _expect_rejected(fname, "max_waypoints", max_waypoints=value)


BAD_GRID = [None, 1, 0, -5, True, False, 2.0, 16.5, "16", 10**6]
GRID_FUNCS = ["plan_curvature", "free_length", "plan-curvature", "plan-auto", "plan-waypoint", "plan-direct"]


@pytest.mark.parametrize(
    "fname, value",
    _cases(BAD_GRID, GRID_FUNCS, "grid"),
)
def test_bad_grid(fname, value):
    _expect_rejected(fname, "grid", grid=value)


BAD_K_RANGE = [(0, 1), (2, 1), (1, 1), (1, math.nan), (math.nan, 1), (1, math.inf), (-1, 2), (True, 2), "ab",
               (1,), (1, 2, 3), None, 5.0, ("1", "2")]


@pytest.mark.parametrize(
    "fname, value",
    _cases(BAD_K_RANGE, GRID_FUNCS, "k_range"),
)
def test_bad_k_range(fname, value):
    _expect_rejected(fname, "k_range", k_range=value)


@pytest.mark.parametrize("fname", ["plan_curvature", "plan-curvature"])
@pytest.mark.parametrize(
    "name, value",
    [("tol", 0.0), ("tol", -1e-3), ("tol", math.nan), ("tol", "1e-3"), ("max_length_ratio", 0.5),
     ("max_length_ratio", math.nan), ("max_length_ratio", "1.2"), ("max_length", -1.0), ("max_length", 0.0),
     ("max_length", math.nan), ("max_length", True)],
)
def test_bad_baseline_numbers(fname, name, value):
    _expect_rejected(fname, name, **{name: value})


def _flag_cases():
    out = []
    for fname in ("plan_curvature", "plan-curvature"):
        for name, val in (("refine", "no"), ("refine", None), ("refine", 1), ("explain", "no"), ("explain", None)):
            out.append(pytest.param(fname, name, val, id=f"{fname}-{name}={val!r}"))
    return out


@pytest.mark.parametrize("fname, name, value", _flag_cases())
def test_bad_baseline_flags(fname, name, value):
    _expect_rejected(fname, name, **{name: value}, grid=8)


# ---------------------------------------------------------------------------
# Choice strings: rule, mode, objective, method
# ---------------------------------------------------------------------------
BAD_RULES = ["bogus", "", "Paper", "TANGENT", 3, True, ["paper"]]


RULE_FUNCS = ["plan_waypoint", "plan-waypoint", "plan-auto", "plan-direct", "plan-curvature"]


@pytest.mark.parametrize("fname, value", _cases(BAD_RULES, RULE_FUNCS, "rule"))
def test_bad_rule(fname, value):
    _expect_rejected(fname, "rule", rule=value)


BAD_MODES = ["bogus", "", "Paper", "CHORD", None, 3, True]
MODE_FUNCS = ["plan-auto", "plan-direct", "plan-curvature", "plan-waypoint", "plan_curvature", "plan_waypoint",
              "classify"]


@pytest.mark.parametrize("fname, value", _cases(BAD_MODES, MODE_FUNCS, "mode"))
def test_bad_mode(fname, value):
    _expect_rejected(fname, "mode", mode=value)


BAD_OBJECTIVES = ["bogus", "", "Energy", "LENGTH", None, 0, True]
OBJECTIVE_FUNCS = ["plan-auto", "plan-direct", "plan-curvature", "plan-waypoint", "plan_curvature", "plan_waypoint"]


@pytest.mark.parametrize("fname, value", _cases(BAD_OBJECTIVES, OBJECTIVE_FUNCS, "objective"))
def test_bad_objective(fname, value):
    _expect_rejected(fname, "objective", objective=value)


@pytest.mark.parametrize("value", ["bogus", "", "Auto", "DIRECT", None, 3, True, ["auto"]])
def test_bad_method(value):
    with pytest.raises((ValueError, TypeError)) as info:
        phfast.plan(START, GOAL, [OBST], KAPPA, DSAFE, method=value)
    assert "method" in str(info.value)


def test_invalid_input_error_is_a_value_error():
    assert issubclass(InvalidInputError, ValueError)


def test_unknown_option_rejected():
    with pytest.raises(TypeError, match="bogus_option"):
        phfast.plan(START, GOAL, [OBST], KAPPA, DSAFE, bogus_option=1)


# ---------------------------------------------------------------------------
# Poses
# ---------------------------------------------------------------------------
BAD_POSES = [
    (1.0, 2.0),
    (1.0, 2.0, 3.0, 4.0),
    (),
    "abc",
    "1,2,3",
    b"abc",
    None,
    5.0,
    (math.nan, 6.0, 1.0),
    (14.0, math.nan, 1.0),
    (14.0, 6.0, math.nan),
    (math.inf, 6.0, 1.0),
    (14.0, 6.0, -math.inf),
    (True, 6.0, 1.0),
    (14.0, 6.0, True),
    (14.0, 6.0, np.bool_(False)),
    ("14", 6.0, 1.0),
    (14.0, 6.0, None),
    (14.0, 6.0, 1j),
    np.array([[14.0, 6.0, 1.0]]),
    {"x": 14.0, "y": 6.0, "heading": 1.0},
]
POSE_FUNCS = ["plan-auto", "plan-direct", "plan-curvature", "plan-waypoint", "plan_curvature", "plan_waypoint",
              "classify", "free_length"]


def _pose_cases():
    out = []
    for name in ("start", "goal"):
        for fname in POSE_FUNCS:
            for i, val in enumerate(BAD_POSES):
                out.append(pytest.param(fname, name, val, id=f"{fname}-{name}-{i}-{val!r}"[:80]))
    return out


@pytest.mark.parametrize("fname, name, value", _pose_cases())
def test_bad_pose(fname, name, value):
    _expect_rejected(fname, name, **{name: value})


@pytest.mark.parametrize("fname", ["plan-auto", "plan-direct", "plan-curvature", "plan-waypoint", "plan_curvature",
                                   "plan_waypoint", "free_length"])
def test_coincident_positions_rejected(fname):
    """Start and goal at the same place (different headings): no chord."""
    with pytest.raises(ValueError, match="coincide"):
        FUNCS[fname](start=Pose(14, 6, 0.3), goal=Pose(14, 6, 2.0))


def test_classify_coincident_positions_in_chord_mode():
    with pytest.raises(ValueError, match="coincide"):
        phfast.classify(Pose(14, 6, 0.3), Pose(14, 6, 2.0), "chord")


# ---------------------------------------------------------------------------
# check_path: the path and the obstacles
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("value", [None, (1.0, 2.0, 3.0), "path", [PHQuintic.from_poses(START, GOAL)], START, 3.0])
def test_check_path_bad_path(value):
    _expect_rejected("check_path", "path", path=value)


def test_check_path_accepts_a_quintic():
    ok, reason, clearance = phfast.check_path(PHQuintic.from_poses(START, GOAL), [OBST], KAPPA, DSAFE)
    assert (ok, reason, clearance) == phfast.check_path(PATH, [OBST], KAPPA, DSAFE)


BAD_OBSTACLES = [None, "obstacles", 3.0, [OBST, "not an obstacle"], [OBST, (15.0, 23.0)], [None], [OBST, 3.0]]


@pytest.mark.parametrize("fname, value", _cases(BAD_OBSTACLES, ["plan-auto", "plan-direct", "plan-curvature",
                                                                "plan-waypoint", "plan_curvature", "plan_waypoint",
                                                                "check_path"], "obstacles"))
def test_bad_obstacles(fname, value):
    _expect_rejected(fname, "obstacles", obstacles=value)


# ---------------------------------------------------------------------------
# Accepted input: tuple poses wherever plan() accepts them
# ---------------------------------------------------------------------------
TUPLE_START = (14, 6, 1.047)
TUPLE_GOAL = (17, 40, 1.047)
POSE_START = Pose(14.0, 6.0, 1.047)
POSE_GOAL = Pose(17.0, 40.0, 1.047)


@pytest.mark.parametrize(
    "fname, kw",
    [("plan-auto", {}), ("plan-direct", {}), ("plan-curvature", FAST_CV), ("plan-waypoint", {}),
     ("plan_curvature", FAST_CV), ("plan_waypoint", {}), ("plan_waypoint", {"rule": "paper"})],
)
@pytest.mark.parametrize("form", ["tuple", "list", "numpy"])
def test_tuple_poses_accepted(fname, kw, form):
    conv = {"tuple": tuple, "list": list, "numpy": np.array}[form]
    r = FUNCS[fname](start=conv(TUPLE_START), goal=conv(TUPLE_GOAL), **kw)
    ref = FUNCS[fname](start=POSE_START, goal=POSE_GOAL, **kw)
    assert isinstance(r, PlanResult)
    assert r.feasible == ref.feasible
    assert r.reason == ref.reason
    assert r.case == ref.case
    assert (r.length == ref.length) or (math.isnan(r.length) and math.isnan(ref.length))
    if r.path is not None:
        assert np.array_equal(np.asarray(r.path.segments[0].control_points),
                              np.asarray(ref.path.segments[0].control_points))


@pytest.mark.parametrize("form", ["tuple", "list", "numpy"])
def test_tuple_poses_accepted_by_classify_and_free_length(form):
    conv = {"tuple": tuple, "list": list, "numpy": np.array}[form]
    assert phfast.classify(conv(TUPLE_START), conv(TUPLE_GOAL)) == phfast.classify(POSE_START, POSE_GOAL)
    assert phfast.classify(conv(TUPLE_START), conv(TUPLE_GOAL), "chord") == phfast.classify(POSE_START, POSE_GOAL,
                                                                                           "chord")
    assert free_length(conv(TUPLE_START), conv(TUPLE_GOAL), KAPPA, grid=8) == free_length(POSE_START, POSE_GOAL,
                                                                                         KAPPA, grid=8)


def test_numpy_scalars_accepted():
    r = phfast.plan(START, GOAL, [OBST], np.float64(KAPPA), np.float32(DSAFE), method="waypoint",
                    max_iterations=np.int64(50))
    assert isinstance(r, PlanResult)
    phfast.plan_curvature(START, GOAL, [OBST], np.float32(0.35), np.int32(1), grid=np.int64(8), explain=False)


# ---------------------------------------------------------------------------
# An obstacle over an end: an infeasible result with the reason, never an
# exception, never "no intermediate pose found".
# ---------------------------------------------------------------------------
RULES = ["paper", "extended", "tangent", "search", "auto"]
END_CALLERS = (
    [("plan-auto", {}), ("plan-curvature", {}), ("plan_curvature", {}), ("plan_curvature", {"explain": False}),
     ("plan_curvature", {"max_length_ratio": 1.25})]
    + [("plan_waypoint", {"rule": r}) for r in RULES]
    + [("plan-waypoint", {"rule": r}) for r in RULES]
    + [("plan-auto", {"rule": r}) for r in RULES]
)
END_IDS = [f"{f}-" + "-".join(f"{k}={v}" for k, v in kw.items()) for f, kw in END_CALLERS]

COVERING = {
    "start": [Rectangle((14, 6), 3, 3), Circle((14, 6), 0.5), Rectangle((15.5, 6), 3, 3)],  # last: start on its edge
    "goal": [Rectangle((17, 40), 4, 4), Circle((17.2, 39.8), 1.5), Circle((17, 41), 1.0)],  # last: goal on the circle
}


@pytest.mark.parametrize("fname, kw", END_CALLERS, ids=END_IDS)
@pytest.mark.parametrize("end", ["start", "goal"])
@pytest.mark.parametrize("which", [0, 1, 2], ids=["inside-rect", "inside-circle", "on-boundary"])
def test_obstacle_over_an_end(fname, kw, end, which):
    cover = COVERING[end][which]
    assert cover.distance_to((START if end == "start" else GOAL).position) == 0.0
    for obstacles, index in (([cover], 0), ([OBST, cover], 1)):
        r = FUNCS[fname](obstacles=obstacles, **kw)
        assert isinstance(r, PlanResult)
        assert r.feasible is False
        assert r.reason is not None
        assert f"{end} lies inside (or on) obstacle {index}" in r.reason, r.reason
        assert "no intermediate pose found" not in r.reason


@pytest.mark.parametrize("fname, kw", END_CALLERS, ids=END_IDS)
def test_end_within_d_safe(fname, kw):
    near = Rectangle((17, 41.2), 2, 1)  # bottom edge 0.7 m from the goal, d_safe = 1
    r = FUNCS[fname](obstacles=[near], **kw)
    assert r.feasible is False
    assert "goal lies within d_safe of obstacle 0" in r.reason, r.reason
