"""Named regressions of the Python layer's escapes on hostile input (the
issue "Hostile input, huge sizes, interrupts: no abort, no panic, no silent
wrong answer"). Each test is one escape that was found, fixed, and must stay
fixed; the table-driven sweep over every public callable is
``test_hostile_surface.py``, the command line end to end
``test_cli_hostile.py``."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

import phfast
import phfast.experiments
import phfast.plots
from phfast import Circle, InvalidInputError, MovingObstacle, PHPath, PHQuintic, Pose, Rectangle, SwarmScenario
from phfast import args as pargs
from phfast.cli import ProgressBar, UsageError, heading_grid
from phfast.experiments import Scenario, sweep
from phfast.scenario import ScenarioError, loads_scenario
from phfast.swarm import Leg, lengthen_to
from phfast.swarm_io import loads_swarm

START = Pose.from_degrees(14, 6, 60)
GOAL = Pose.from_degrees(17, 40, 60)
OBST = Rectangle((15.5, 23), 8, 3)
NAN, INF = math.nan, math.inf


def raises(exc, fn, *fragments):
    """fn() raises exc whose message holds every fragment; returns it."""
    with pytest.raises(exc) as info:
        fn()
    msg = str(info.value)
    for f in fragments:
        assert f in msg, f"{f!r} not in {msg!r}"
    return info.value


def quick(fn, seconds=1.0):
    """fn() raises ValueError at once: nothing large was allocated first."""
    t0 = time.perf_counter()
    with pytest.raises(ValueError) as info:
        fn()
    assert time.perf_counter() - t0 < seconds
    return str(info.value)


# ---------------------------------------------------------------------------
# 1. MovingObstacle: non-finite times, its other methods, its constructor
# ---------------------------------------------------------------------------
MOVERS = [
    MovingObstacle(Circle((0, 0), 1), velocity=(2, -1)),
    MovingObstacle(Circle((0, 0), 1), waypoints=((0.0, (0, 0)), (2.0, (4, 2)))),
]


@pytest.mark.parametrize("m", MOVERS, ids=["velocity", "waypoints"])
@pytest.mark.parametrize("bad", [NAN, INF, -INF, np.float64("nan"), 1e300])
def test_position_offset_refuses_non_finite_time(m, bad):
    """position_offset(nan) returned (nan, nan) (and inf gave (inf, nan))."""
    raises(InvalidInputError, lambda: m.position_offset(bad), "time")
    raises(InvalidInputError, lambda: m.at(bad), "time")
    raises(InvalidInputError, lambda: m.from_time(bad), "t0")


@pytest.mark.parametrize("m", MOVERS, ids=["velocity", "waypoints"])
@pytest.mark.parametrize("bad", [None, "1", True, 1j, np.array([1.0, 2.0])])
def test_position_offset_refuses_non_real_time(m, bad):
    """position_offset("1") failed with "'>' not supported between ..."."""
    raises(TypeError, lambda: m.position_offset(bad), "time")


@pytest.mark.parametrize("m", MOVERS, ids=["velocity", "waypoints"])
def test_moving_obstacle_horizon_methods_validate(m):
    """offsets(nan) returned a NaN row and max_speed(nan) returned nan."""
    for bad in (NAN, INF, -1.0):
        raises(InvalidInputError, lambda: m.offsets(bad), "horizon")
        raises(InvalidInputError, lambda: m.max_speed(bad), "horizon")
    raises(TypeError, lambda: m.offsets("3"), "horizon")
    assert np.isfinite(m.offsets(1e6)).all() and math.isfinite(m.max_speed(1e6))


def test_moving_obstacle_positions_are_unchanged_by_the_checks():
    v, w = MOVERS
    assert v.position_offset(1.5) == (3.0, -1.5)
    assert v.position_offset(-1.0) == (0.0, 0.0)  # held at its place before time 0
    assert w.position_offset(1.0) == pytest.approx((2.0, 1.0))
    assert w.position_offset(10.0) == pytest.approx((4.0, 2.0))
    assert v.at(np.float32(2.0)) == Circle((4, -2), 1)


@pytest.mark.parametrize(
    "waypoints, fragment",
    [
        (((1.0, (0, 0)), (1.0, (1, 1))), "waypoints[1].time = 1.0 after 1.0"),  # equal times
        (((2.0, (0, 0)), (1.0, (1, 1))), "increase strictly"),  # decreasing
        (((0.0, (0, 0)), (2.0, (1, 1)), (1.0, (2, 2))), "waypoints[2]"),
        (((NAN, (0, 0)),), "waypoints[0].time"),
        (((0.0, (0, 0)), (1.0, (NAN, 0))), "waypoints[1].position"),
        (((0.0, (0, 0)), (1e300, (0, 0))), "waypoints[1].time"),  # beyond MAX_TIME
        (((0.0, (0, 0)), (1e-290, (1e10, 0))), "waypoints[1]"),  # 1e300 m/s between them
        ([], "waypoints"),
    ],
)
def test_moving_obstacle_refuses_bad_waypoints(waypoints, fragment):
    raises(InvalidInputError, lambda: MovingObstacle(Circle((0, 0), 1), waypoints=waypoints), fragment)


@pytest.mark.parametrize("waypoints", [np.array(3.0), np.array([[0.0, 1.0, 2.0]]), "abc", 5])
def test_moving_obstacle_refuses_wrong_shapes(waypoints):
    """An (N, 3) array failed with "The truth value of an array ... is ambiguous"."""
    raises((TypeError, InvalidInputError), lambda: MovingObstacle(Circle((0, 0), 1), waypoints=waypoints), "waypoints")


def test_moving_obstacle_refuses_overflowing_velocity():
    """velocity=(1e308, 1e308) gave an offset of (inf, inf) at t = 10."""
    raises(InvalidInputError, lambda: MovingObstacle(Circle((0, 0), 1), velocity=(1e308, 1e308)), "velocity[0]",
           "1e+09] m/s")


def test_moving_obstacle_at_beyond_the_scene_names_time():
    m = MovingObstacle(Circle((0, 0), 1), velocity=(1e9, 0))
    raises(InvalidInputError, lambda: m.at(1e19), "time = 1e+19 s")


def test_moving_obstacle_refuses_a_non_obstacle_shape_naming_it():
    raises(TypeError, lambda: MovingObstacle(None, velocity=(1, 0)), "shape")


# ---------------------------------------------------------------------------
# 2. d_safe = 1e308: the message named an internal value ("cutoff")
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("d_safe", [1e308, 1e200, 2e12])
@pytest.mark.parametrize(
    "call",
    [
        lambda d: phfast.plan(START, GOAL, [OBST], 0.2, d),
        lambda d: phfast.plan(START, GOAL, [OBST], 0.2, d, method="curvature", grid=8),
        lambda d: phfast.plan_waypoint(START, GOAL, [OBST], 0.2, d),
        lambda d: phfast.plan_curvature(START, GOAL, [OBST], 0.2, d, grid=8),
        lambda d: phfast.check_path(PHPath([PHQuintic.from_poses(START, GOAL)]), [OBST], 0.2, d),
        lambda d: Scenario(START, GOAL, (OBST,), 0.2, d),
    ],
    ids=["plan", "plan-curvature", "plan_waypoint", "plan_curvature", "check_path", "Scenario"],
)
def test_huge_d_safe_names_d_safe_and_the_limit(call, d_safe):
    msg = str(raises(ValueError, lambda: call(d_safe), "d_safe", "1e+12"))
    assert "cutoff" not in msg


def test_largest_d_safe_is_a_result_not_an_error():
    r = phfast.plan(START, GOAL, [OBST], 0.2, pargs.MAX_COORD)
    assert not r.feasible and "d_safe" in r.reason


@pytest.mark.parametrize("key", ["d_sep", "d_safe", "sensor_range"])
def test_swarm_distances_are_bounded(key):
    """d_sep feeds separation_matrix(cutoff=2 d_sep): 1e308 overflowed there."""
    s, g = phfast.formation((0, 0), (0, 100), 2, 10.0)
    raises(InvalidInputError, lambda: SwarmScenario(s, g, **{key: 1e308}), key, "1e+12")


def test_clearance_cutoff_is_finite_for_every_accepted_d_safe():
    from phfast.planning.chains import clearances

    batch = phfast.poses_batch(np.array([[14.0, 6.0, 1.0]]), np.array([[17.0, 40.0, 1.0]]))
    assert math.isfinite(clearances(batch, [OBST], pargs.MAX_COORD)[0])


# ---------------------------------------------------------------------------
# 3. Sizes: refused up front, naming the argument
# ---------------------------------------------------------------------------
def test_heading_grid_tiny_step_refused_before_building_the_list():
    """phfast sweep --step 0.001 tried 1.3e11 pairs and died with MemoryError."""
    assert "step" in quick(lambda: heading_grid(0.0, 360.0, 1e-6))
    assert "step" in quick(lambda: heading_grid(0.0, 360.0, 5e-324))
    e = raises(ValueError, lambda: heading_grid(0.0, 360.0, 0.0), "step")
    assert isinstance(e, (UsageError, InvalidInputError))
    assert len(heading_grid(0.0, 360.0, 0.001)) == 360_000  # within the limit: built


def test_sweep_refuses_too_many_pairs_before_allocating():
    sc = Scenario(START, GOAL, (OBST,), 0.2, 1.0)
    msg = quick(lambda: sweep(sc, np.zeros(20_000), np.zeros(20_000), workers=1))
    assert "start_deg x goal_deg" in msg and "1,000,000" in msg


def test_simulate_tiny_dt_refused_naming_dt():
    """simulate(dt=1e-12) sized T/dt samples without a bound."""
    s, g = phfast.formation((0, 0), (0, 100), 2, 10.0)
    p = phfast.plan_swarm(SwarmScenario(s, g))
    msg = quick(lambda: phfast.simulate(p, dt=1e-12))
    assert msg.startswith("dt = 1e-12 s") and "use dt >=" in msg
    assert "dt" in quick(lambda: phfast.simulate(p, dt=5e-324))
    assert phfast.simulate(p, dt=0.5).feasible


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: phfast.formation((0, 0), (0, 100), 10**9, 1.0), "n"),
        (lambda: phfast.plots.curvature_profile(PHPath([PHQuintic.from_poses(START, GOAL)]), 10**9), "n"),
        (lambda: phfast.plots.offset_points(PHPath([PHQuintic.from_poses(START, GOAL)]), 1.0, 10**9), "n"),
        (lambda: ProgressBar("x", width=10**9), "width"),
        (lambda: phfast.experiments.sensitivity(Scenario(START, GOAL), q1_step=1e-6), "q1_step"),
        (lambda: phfast.experiments.run_paper("unused", workers=10**6), "workers"),
        (lambda: phfast.plan(START, GOAL, grid=10**6), "grid"),
        (lambda: phfast.plan_curvature(START, GOAL, tol=5e-324), "tol"),
    ],
    ids=["formation", "curvature_profile", "offset_points", "ProgressBar", "sensitivity", "run_paper", "grid", "tol"],
)
def test_sizes_refused_up_front(call, name):
    assert name in quick(call)


# ---------------------------------------------------------------------------
# 4. Scenario files: the file, the key and the user's value
# ---------------------------------------------------------------------------
TOML = "[start]\nx = 14\ny = 6\nheading_deg = 60\n[goal]\nx = 17\ny = 40\nheading_deg = 60\n"


@pytest.mark.parametrize(
    "text, key, value",
    [
        (TOML.replace("x = 14", "x = 1e200"), "start.x", "1e+200"),
        (TOML.replace("y = 40", "y = -1e300"), "goal.y", "-1e+300"),
        ("d_safe = 1e300\n" + TOML, "d_safe", "1e+300"),
        (TOML + '[[obstacles]]\ntype = "circle"\ncenter = [1e200, 0]\nradius = 1\n', "obstacles[0].center[0]", "1e+200"),
        (TOML + '[[obstacles]]\ntype = "circle"\ncenter = [0, 0]\nradius = 1e200\n', "obstacles[0].radius", "1e+200"),
        (TOML + '[[obstacles]]\ntype = "rectangle"\ncenter = [0, 0]\nwidth = 1e200\nheight = 1\n',
         "obstacles[0].width", "1e+200"),
        (TOML + '[[obstacles]]\ntype = "polygon"\nvertices = [[0, 0], [1e200, 0], [0, 1]]\n',
         "obstacles[0].vertices[1][0]", "1e+200"),
        (TOML.replace("x = 17\ny = 40", "x = 14.000000000000002\ny = 6"), "goal", "too close"),
    ],
)
def test_scenario_file_messages_name_file_key_and_value(text, key, value):
    """A coordinate of 1e200 gave "d0.x must be finite, got inf" (no file,
    no key, the wrong value)."""
    e = raises(ScenarioError, lambda: loads_scenario(text, "big.toml"), value)
    assert e.key == key and str(e).startswith(f"big.toml: {key}: ")
    assert "d0" not in str(e) and "inf" not in str(e)


V0 = "[[vehicles]]\nstart = { x = 0, y = 0, heading_deg = 0 }\ngoal = { x = 100, y = 0, heading_deg = 0 }\n"


@pytest.mark.parametrize(
    "text, key, value",
    [
        (V0.replace("x = 100", "x = 1e200"), "vehicles[0].goal.x", "1e+200"),
        ("d_sep = 1e300\n" + V0, "d_sep", "1e+300"),
        ("speed = 1e300\nv_max = 1e301\n" + V0, "speed", "1e+300"),
        ("[formation]\nbase = [0, 0]\ntarget = [0, 100]\nn = 1000000000\nspacing = 1\n", "formation.n", "1000000000"),
        (V0 + '[[moving]]\nshape = { type = "circle", center = [5, 1], radius = 2 }\nvelocity = [1e300, 0]\n',
         "moving[0].velocity[0]", "1e+300"),
        (V0 + '[[moving]]\nshape = { type = "circle", center = [5, 1], radius = 2 }\nwaypoints = [[0, 5, 1], [1e300, 6, 1]]\n',
         "moving[0].waypoints[1][0]", "1e+300"),
        (V0 + '[[moving]]\nshape = { type = "circle", center = [5, 1], radius = 2 }\nwaypoints = [[1, 5, 1], [1, 6, 1]]\n',
         "moving[0]", "increase strictly"),
    ],
)
def test_swarm_file_messages_name_file_key_and_value(text, key, value):
    e = raises(ScenarioError, lambda: loads_swarm(text, "w.toml"), value)
    assert e.key == key and str(e).startswith(f"w.toml: {key}: ")


# ---------------------------------------------------------------------------
# 5. A figure file matplotlib cannot write: refused before anything is drawn
# ---------------------------------------------------------------------------
def test_plot_plan_refuses_an_unknown_format_before_drawing(tmp_path):
    r = phfast.plan(START, GOAL, method="direct")
    raises(InvalidInputError, lambda: phfast.plots.plot_plan(r, [], tmp_path / "out.xyz"), "path_or_file", "'.xyz'")
    raises(TypeError, lambda: phfast.plots.plot_plan(r, [], None), "path_or_file")
    assert not list(tmp_path.iterdir())


# ---------------------------------------------------------------------------
# 7. Public helpers that did not validate
# ---------------------------------------------------------------------------
@pytest.mark.parametrize(
    "call, exc, fragment",
    [
        (lambda: phfast.quadrant(NAN), InvalidInputError, "heading"),  # was "cannot convert float NaN to integer"
        (lambda: phfast.quadrant("x"), TypeError, "heading"),
        (lambda: phfast.intermediate_heading((0, 0, 0), (1, 1, 0), "paper"), None, None),  # tuples: was AttributeError
        (lambda: phfast.intermediate_heading((0, 0, 0), (1, 1, 0), case="g"), TypeError, "case"),
        (lambda: phfast.cases.frame_rotation(None, GOAL), TypeError, "start"),
        (lambda: phfast.planning.min_path_clearance(None, [OBST]), TypeError, "path"),
        (lambda: phfast.planning.min_path_clearance(PHPath([PHQuintic.from_poses(START, GOAL)]), [None]), TypeError,
         "obstacles[0]"),
        (lambda: phfast.plan_curvature(START, GOAL, case="g"), TypeError, "case"),
        (lambda: phfast.as_obstacle(None), TypeError, "obj"),
        (lambda: phfast.Circle((0, 0), 1).translated("a", 0), TypeError, "dx"),  # was "unsupported operand"
        (lambda: phfast.Circle((0, 0), 1).inflated(1e308), InvalidInputError, "d"),
        (lambda: phfast.Rectangle((0, 0), 1e300, 1e300), InvalidInputError, "width"),  # was "zero area (area inf)"
        (lambda: phfast.Rectangle((0, 0), 1e-200, 1e-200), InvalidInputError, "width x height"),
        (lambda: phfast.Rectangle((0, 0), 1, 1).distance_to((1e300, 0)), InvalidInputError, "point[0]"),
        (lambda: lengthen_to(PHPath([PHQuintic.from_poses(START, GOAL)]), NAN, [], None, 0.0), InvalidInputError,
         "target"),
        (lambda: lengthen_to(None, 40.0, [], None, 0.0), TypeError, "path"),
        (lambda: Leg(PHPath([PHQuintic.from_poses(START, GOAL)]), 10.0, 1e300), InvalidInputError, "t0"),
        (lambda: phfast.experiments.markdown_table(None), TypeError, "rows"),
        (lambda: phfast.experiments.write_csv([{"a": 1}], None), TypeError, "path"),
        (lambda: phfast.experiments.capped_ok(None, 1.0), TypeError, "r"),
        (lambda: Scenario(START, GOAL, kappa_max=-1.0), InvalidInputError, "kappa_max"),
        (lambda: Scenario(START, GOAL, method="fast"), InvalidInputError, "method"),
        (lambda: Scenario(START, GOAL, options={"grid": 10**6}), InvalidInputError, "grid"),
        (lambda: sweep(Scenario(START, GOAL), [60.0], [60.0], methods={"x": {"method": "direct"}}), InvalidInputError,
         "methods['x']"),
        (lambda: sweep(Scenario(START, GOAL), [60.0], [60.0], methods={"x": {"method": "curvature", "rule": "paper"}}),
         TypeError, "'rule'"),
        (lambda: sweep(Scenario(START, GOAL), [[60.0]], [60.0]), InvalidInputError, "start_deg"),
        (lambda: phfast.experiments.run_paper(None), TypeError, "out_dir"),
        (lambda: loads_scenario(None), TypeError, "text"),
        (lambda: phfast.scenario.load_scenario(None), TypeError, "path"),
        (lambda: phfast.plan((1e12, 1e12, 0), (1e12 - 1, 1e12, 0)), InvalidInputError, "too close"),
        (lambda: phfast.plan((0, 0, 0), (1e-300, 0, 0)), InvalidInputError, "too close"),
        (lambda: phfast.plan((1e200, 0, 0), GOAL), InvalidInputError, "start"),  # was "d0.x must be finite, got inf"
    ],
)
def test_public_helpers_validate(call, exc, fragment):
    if exc is None:
        call()
    else:
        raises(exc, call, fragment)


def test_timeline_queries_validate():
    s, g = phfast.formation((0, 0), (0, 100), 2, 10.0)
    tl = phfast.simulate(phfast.plan_swarm(SwarmScenario(s, g)), dt=0.5)
    raises(TypeError, lambda: tl.position(0, "x"), "t")  # was "must be real number, not str" from math.isnan
    raises(TypeError, lambda: tl.position(True, 1.0), "vehicle")
    raises(InvalidInputError, lambda: tl.position(0, NAN), "t")
    raises(TypeError, lambda: tl.positions_at(np.array(["a"])), "times")
    assert tl.positions_at(np.array([0, 1], dtype=np.int32)).shape == (2, 2, 2)
    assert np.isfinite(tl.position(0, INF)).all()


def test_replan_too_close_to_the_goal_is_a_reason_not_an_exception():
    """The current pose a few nanometres from the goal: plan() refuses the
    pair, the re-planner reports it instead of raising mid-flight."""
    from phfast.swarm.replan import _replan
    from phfast.swarm.timeline import Leg as _Leg

    s, g = phfast.formation((0, 0), (0, 100), 1, 10.0)
    sc = SwarmScenario(s, g)
    p = phfast.plan_swarm(sc)
    legs = [[_Leg(v.path, v.speed, 0.0)] for v in p.vehicles]
    leg, why = _replan(sc, p, legs, 0, p.arrival_time * (1 - 1e-15), p.vehicles[0].path.length, [])
    assert leg is None and isinstance(why, str)


def test_accepted_forms_are_unchanged():
    """The checks refuse bad input only: ints, numpy scalars and arrays of
    any real dtype, order and strides still plan the same."""
    ref = phfast.plan(START, GOAL, [OBST], 0.2, 1.0, method="waypoint")
    arr = np.asfortranarray(np.array([[14.0, 6.0, START.heading], [17.0, 40.0, GOAL.heading]]))
    r = phfast.plan(arr[0], arr[1], [OBST], np.float32(0.2), np.int64(1), method="waypoint")
    assert r.length == ref.length and r.feasible == ref.feasible
    s = SwarmScenario(np.array([[0, 0, 1], [10, 0, 1]], dtype=np.int32)[:, :3],
                      np.array([[0, 100, 1], [10, 100, 1]], dtype=np.float32))
    assert s.n == 2 and s.starts[1].x == 10.0
