"""Pickling and exact equality of the spatial types (issue 14): Pose3,
SpatialPHQuintic (free angles kept), SpatialQuinticBatch, SpatialPHPath, the
3-D obstacles, Clearance3, PlanResult3 and SwarmPlan3. Round trips are
checked to the bit, and re-read by a second parser (pickle's pure-Python
unpickler); the metrics of the unpickled objects are recomputed and must
equal the originals' bitwise; hostile payloads go through the constructors
and are refused naming the argument."""

from __future__ import annotations

import dataclasses
import io
import math
import pickle
from typing import Any

import numpy as np
import pytest

import phfast
from phfast import Box, Cylinder, Pose3, Prism, SpatialPHPath, SpatialPHQuintic, Sphere, plan3, spatial_poses_batch
from phfast.obstacles3 import clearance3
from phfast.planning3 import PlanResult3
from phfast.swarm3 import SwarmPlan3, plan_swarm3

PROTOCOLS = [2, pickle.DEFAULT_PROTOCOL, pickle.HIGHEST_PROTOCOL]
Q = SpatialPHQuintic.from_poses


def _curves() -> list[SpatialPHQuintic]:
    """Default, energy and fixed angles; a tight turn; 1 mm and 40 km
    curves; near-vertical pitch; one built from its coefficients (no angles)."""
    s, g = Pose3(0, 0, 10, 0, 0.1), Pose3(60, 25, 18, 1.2, -0.2)
    built = Q(s, g)
    return [
        built,
        Q(s, g, angles="energy"),
        Q(s, g, angles=(0.7, -2.9)),
        Q(Pose3(0, 0, 0, 0, 0), Pose3(3, 1, 0.5, 3.0, 0.3), angles="equal"),
        Q(Pose3(0, 0, 0, 0, 0), Pose3(1e-3, 2e-3, 1e-4, 2.0, 0.1)),
        Q(Pose3(1e5, -2e5, 500, 0, 0), Pose3(1.4e5, -1.9e5, 2500, 4.0, -0.3)),
        Q(Pose3(0, 0, 0, 0, math.pi / 2 - 1e-9), Pose3(5, 1, 40, 1.0, -(math.pi / 2 - 1e-6))),
        SpatialPHQuintic(built.p0, built.a),
    ]


def _path(n: int) -> SpatialPHPath:
    poses = [Pose3(20.0 * i, 6.0 * (-1) ** i, 3.0 * math.sin(i), 0.4 * (-1) ** i, 0.1 * (-1) ** i) for i in range(n + 1)]
    return SpatialPHPath.through_poses(poses)


def _batch(n: int) -> phfast.SpatialQuinticBatch:
    rng = np.random.default_rng(14)
    starts = np.column_stack([rng.uniform(-5, 5, (n, 3)), rng.uniform(0, 6, n), rng.uniform(-0.5, 0.5, n)])
    goals = np.column_stack([rng.uniform(20, 40, (n, 3)), rng.uniform(0, 6, n), rng.uniform(-0.5, 0.5, n)])
    return spatial_poses_batch(starts, goals)


def _obstacles() -> list[Any]:
    return [
        Sphere((30, 5, 12), 4.0),
        Cylinder((20, -3), 2.5, 0.0, 30.0, 0.5),
        Prism([(0, 0), (4, 0), (4, 3), (2, 1), (0, 3)], 1.0, 9.0, 0.25),
        Box((40, 10, 15), (6, 3, 8), 0.6, 0.4),
    ]


def _plans() -> tuple[PlanResult3, PlanResult3, SwarmPlan3]:
    s, g = Pose3(0, 0, 10, 0, 0), Pose3(60, 0, 12, 0, 0)
    wall = Prism([(25, -400), (35, -400), (35, 400), (25, 400)], 0.0, 15.0)
    over = plan3(s, g, [wall], 0.2, 1.0, gamma_max=math.radians(30))
    assert over.feasible and len(over.waypoints) >= 1
    no_path = PlanResult3(None, False, "no path", "direct")
    starts = [Pose3(0, 0, 20, 0, 0), Pose3(60, 3, 27, math.pi, 0)]
    goals = [Pose3(60, 0, 20, 0, 0), Pose3(0, 3, 27, math.pi, 0)]
    swarm = plan_swarm3(starts, goals, [Sphere((30, -8, 20), 2)], 0.2, 1.0, 5.0, 12.0)
    return over, no_path, swarm


@pytest.fixture(scope="module")
def values() -> list[Any]:
    cps = _curves()[0].control_points
    over, no_path, swarm = _plans()
    return [Pose3(1, 2, 3, 0.5, -0.3), Pose3(0, 0, 0, 6.0, math.pi / 2 - 1e-11), *_curves(), _path(1), _path(30),
            _batch(40), _batch(0), *_obstacles(), clearance3(cps, _obstacles()[0]), over, no_path, swarm]


def _arrays(v: Any) -> list[np.ndarray]:
    """The arrays a value is made of, to compare to the bit."""
    if isinstance(v, SpatialPHQuintic):
        return [np.asarray(v.p0), v.a, v.control_points, np.asarray(v.angles if v.angles is not None else [])]
    if isinstance(v, SpatialPHPath):
        return [a for s in v.segments for a in _arrays(s)]
    if isinstance(v, phfast.SpatialQuinticBatch):
        return [v.control_points, v.angles, v.length, v.max_curvature, v.max_torsion]
    if isinstance(v, PlanResult3):
        return [] if v.path is None else _arrays(v.path) + [a for st in v.stages for a in _arrays(st)]
    if isinstance(v, SwarmPlan3):
        return [a for r in v.results for a in _arrays(r)]
    if isinstance(v, (Sphere, Cylinder, Prism, Box)):
        return [np.asarray(v.bounds)] + ([np.asarray(v.vertices)] if isinstance(v, Prism) else [])
    return []


def _same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def _pure_python_loads(data: bytes) -> Any:
    """The second parser: pickle's pure-Python unpickler, not the C one."""
    return pickle._Unpickler(io.BytesIO(data)).load()  # type: ignore[attr-defined]


@pytest.mark.parametrize("protocol", PROTOCOLS)
def test_every_spatial_value_round_trips_exactly(values: list[Any], protocol: int) -> None:
    for v in values:
        data = pickle.dumps(v, protocol=protocol)
        for again in (pickle.loads(data), _pure_python_loads(data)):
            assert type(again) is type(v)
            assert again == v and not (again != v), type(v).__name__
            arrays, want = _arrays(again), _arrays(v)
            assert len(arrays) == len(want)
            assert all(_same_bits(a, b) for a, b in zip(arrays, want)), type(v).__name__
        if isinstance(v, SpatialPHQuintic):
            assert again.angles == v.angles  # the free angles kept, None included
            if v.angles is not None:
                assert all(np.float64(x).tobytes() == np.float64(y).tobytes() for x, y in zip(again.angles, v.angles))
    kinds = {type(v) for v in values}
    assert len(kinds) == 11, kinds  # Pose3, quintic, path, batch, 4 obstacles, Clearance3, PlanResult3, SwarmPlan3


def _metrics(c: SpatialPHQuintic) -> list[float]:
    t = np.linspace(0, 1, 33)
    return [c.length, c.max_curvature, c.max_torsion, c.max_climb_angle, c.bending_energy,
            *c.curvature(t), *c.torsion(t), *c.climb_angle(t), *c.frame(t).ravel(), *c.point(t).ravel()]


def test_unpickled_curves_compute_the_same_bits() -> None:
    """Metrics are recomputed after the round trip (nothing cached travels)
    and must equal the original's to the bit."""
    for c in _curves():
        want = _metrics(c)
        again = pickle.loads(pickle.dumps(c))
        assert np.array_equal(np.array(_metrics(again)), np.array(want), equal_nan=False)
        assert [again.start, again.end] == [c.start, c.end]
    path = _path(30)
    again = pickle.loads(pickle.dumps(path))
    s = np.linspace(0, path.length, 257)
    assert again.length == path.length and again.max_curvature == path.max_curvature
    assert again.max_torsion == path.max_torsion
    assert _same_bits(again.point_at_length(s), path.point_at_length(s))
    assert _same_bits(again.curvature_at_length(s), path.curvature_at_length(s))
    batch = _batch(40)
    again = pickle.loads(pickle.dumps(batch))
    for i in (0, 17, 39):  # each row the single curve's, metrics recomputed
        assert again[i] == batch[i] and again[i].angles == batch[i].angles
        single = SpatialPHQuintic(again[i].p0, again[i].a)  # the single curve's own metric code
        assert again.max_torsion[i] == single.max_torsion and again.max_curvature[i] == single.max_curvature
        assert again.length[i] == single.length
    for o in _obstacles():
        back = pickle.loads(pickle.dumps(o))
        for c in _curves()[:6]:
            a, b = o.clearance(c), back.clearance(c)
            assert a == b and a.distance == b.distance and a.t == b.t
        assert back.distance_to((1.0, 2.0, 3.0)) == o.distance_to((1.0, 2.0, 3.0))


def test_a_fixed_angle_curve_rebuilt_from_its_angles_is_the_same_curve() -> None:
    """The angles a pickle keeps are the ones that make the curve."""
    s, g = Pose3(0, 0, 10, 0, 0.1), Pose3(60, 25, 18, 1.2, -0.2)
    for rule in ("cubic", "energy", "equal", (0.7, -2.9)):
        c = Q(s, g, angles=rule)
        again = pickle.loads(pickle.dumps(c))
        assert Q(s, g, angles=again.angles) == c


def test_plans_round_trip_and_keep_their_paths(values: list[Any]) -> None:
    over, no_path, swarm = values[-3], values[-2], values[-1]
    again = pickle.loads(pickle.dumps(over))
    assert again.summary() == over.summary() and again.waypoints == over.waypoints
    assert again.path == over.path and again.stages == over.stages
    assert math.isnan(no_path.length) and pickle.loads(pickle.dumps(no_path)) == no_path
    back = pickle.loads(pickle.dumps(swarm))
    assert back == swarm and back.results[0].path == swarm.results[0].path


def test_equality_is_not_vacuous(values: list[Any]) -> None:
    """Each type's == tells a different value apart (so the round trips above can fail)."""
    c = _curves()[0]
    a = c.a.copy()
    a[1, 2] = np.nextafter(a[1, 2], np.inf)
    assert c != SpatialPHQuintic(c.p0, a) and c != c.p0 and c == SpatialPHQuintic(c.p0, c.a)
    p = Pose3(1, 2, 3, 0.5, -0.3)
    assert p != Pose3(1, 2, 3, 0.5, np.nextafter(-0.3, 0)) and p == Pose3(1, 2, 3, 0.5, -0.3)
    path = _path(30)
    assert path != SpatialPHPath(path.segments[:-1]) and path == SpatialPHPath(path.segments)
    batch = _batch(40)
    assert batch != _batch(39) and batch != _batch(0) and batch == _batch(40)
    assert Sphere((30, 5, 12), 4.0) != Sphere((30, 5, 12), np.nextafter(4.0, 5))
    assert Box((40, 10, 15), (6, 3, 8), 0.6, 0.4) != Box((40, 10, 15), (6, 3, 8), 0.6, 0.0)
    over, no_path, swarm = values[-3], values[-2], values[-1]
    assert over != no_path and over != dataclasses.replace(over, iterations=over.iterations + 1)
    assert over != dataclasses.replace(over, path=SpatialPHPath(over.path.segments[:1]))
    assert swarm != dataclasses.replace(swarm, arrival_time=np.nextafter(swarm.arrival_time, np.inf))


class _Payload:
    """Pickles as ``func(*args)``: a hand-made (hostile) ``__reduce__``."""

    def __init__(self, func: Any, *args: Any) -> None:
        self.func, self.args = func, args

    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]:
        return self.func, self.args


_C = _curves()[0]
_GOOD_P0, _GOOD_A = np.asarray(_C.p0), _C.a


def _a_with(row: int, col: int, value: float) -> np.ndarray:
    a = _GOOD_A.copy()
    a[row, col] = value
    return a


_SEGS = _path(3).segments

HOSTILE = [
    ((Pose3, math.nan, 0.0, 0.0, 0.0, 0.0), ValueError, "x"),
    ((Pose3, 0.0, 0.0, 0.0, 0.0, 2.0), ValueError, "pitch"),
    ((Pose3, "0", 0.0, 0.0, 0.0, 0.0), TypeError, "x"),
    ((SpatialPHQuintic._from_parts, np.zeros(2), _GOOD_A, None), ValueError, "p0"),
    ((SpatialPHQuintic._from_parts, _GOOD_P0, np.zeros((3, 3)), None), ValueError, "a must have shape"),
    ((SpatialPHQuintic._from_parts, _GOOD_P0, _a_with(1, 2, math.nan), None), ValueError, r"a\[1, 2\]"),
    ((SpatialPHQuintic._from_parts, _GOOD_P0, np.zeros((3, 4)), None), ValueError, "A must not be identically zero"),
    ((SpatialPHQuintic._from_parts, [math.inf, 0, 0], _GOOD_A, None), ValueError, "p0"),
    ((SpatialPHQuintic._from_parts, _GOOD_P0, _GOOD_A, (math.nan, 0.0)), ValueError, r"angles\[0\]"),
    ((SpatialPHQuintic._from_parts, _GOOD_P0, _GOOD_A, (0.0, 1.0, 2.0)), ValueError, "angles"),
    ((SpatialPHQuintic._from_parts, _GOOD_P0, _GOOD_A, "cubic"), TypeError, "angles"),
    ((SpatialPHQuintic, _GOOD_P0, _a_with(0, 0, math.inf)), ValueError, r"a\[0, 0\]"),
    ((phfast.SpatialQuinticBatch._from_curves, np.zeros((2, 2)), np.ones((2, 3, 4)), np.zeros((2, 2))), ValueError, "p0"),
    ((phfast.SpatialQuinticBatch._from_curves, np.zeros((2, 3)), np.ones((2, 3, 3)), np.zeros((2, 2))), ValueError, "a must have shape"),
    ((phfast.SpatialQuinticBatch._from_curves, np.zeros((2, 3)), np.ones((3, 3, 4)), np.zeros((2, 2))), ValueError, "same number of rows"),
    ((phfast.SpatialQuinticBatch._from_curves, np.zeros((1, 3)), _a_with(2, 3, math.nan)[None], np.zeros((1, 2))), ValueError, r"a\[0, 2, 3\]"),
    ((phfast.SpatialQuinticBatch._from_curves, np.zeros((1, 3)), np.zeros((1, 3, 4)), np.zeros((1, 2))), ValueError, "row 0"),
    ((phfast.SpatialQuinticBatch._from_curves, np.zeros((1, 3)), _GOOD_A[None], np.full((1, 2), math.nan)), ValueError, "angles"),
    ((phfast.SpatialQuinticBatch._from_curves, "p0", _GOOD_A[None], np.zeros((1, 2))), TypeError, "p0"),
    ((SpatialPHPath, [_SEGS[0], _SEGS[2]]), ValueError, r"segments\[1\]"),
    ((SpatialPHPath, [1.0]), TypeError, r"segments\[0\]"),
    ((SpatialPHPath, []), ValueError, "segments"),
    ((Sphere, (0.0, 0.0, math.nan), 1.0), ValueError, "center"),
    ((Sphere, (0.0, 0.0, 0.0), -1.0), ValueError, "radius"),
    ((Cylinder, (0.0, 0.0), 1.0, 5.0, 2.0), ValueError, "z_min"),
    ((Cylinder, (0.0, 0.0), 1.0, 0.0, 2.0, math.nan), ValueError, "rounding"),
    ((Prism, ((0.0, 0.0), (1.0, 0.0)), 0.0, 1.0), ValueError, "vertices"),
    ((Prism, ((0.0, 0.0), (1.0, 0.0), (0.0, math.inf)), 0.0, 1.0), ValueError, "vertices"),
    ((Box, (0.0, 0.0, 0.0), (1.0, -2.0, 1.0)), ValueError, r"size\[1\]"),
    ((Box, (0.0, 0.0, 0.0), (1.0, 2.0)), ValueError, "size"),
]


@pytest.mark.parametrize(("payload", "error", "match"), HOSTILE)
def test_hostile_pickles_are_refused_naming_the_argument(payload: tuple[Any, ...], error: type, match: str) -> None:
    data = pickle.dumps(_Payload(*payload))
    with pytest.raises(error, match=match):
        pickle.loads(data)
    with pytest.raises(error, match=match):
        _pure_python_loads(data)


def test_an_empty_batch_round_trips() -> None:
    b = _batch(0)
    again = pickle.loads(pickle.dumps(b))
    assert len(again) == 0 and again == b and again.control_points.shape == (0, 6, 3)
    assert again.angles.shape == (0, 2) and again.length.shape == (0,)


def test_core_shapes_round_trip_with_their_rounding() -> None:
    """``_core.Shape3`` (what the obstacles hold, accepted by the clearance
    functions) pickles as its constructor's arguments and its rounding."""
    core = phfast._core.Shape3
    for o in [*_obstacles(), Box((1, 2, 3), (1e-3, 4e5, 2), -7.0), Cylinder((0, 0), 1e-6, -1e-6, 1e-6)]:
        shape = o._shape
        for protocol in PROTOCOLS:
            data = pickle.dumps(shape, protocol=protocol)
            for back in (pickle.loads(data), _pure_python_loads(data)):
                assert type(back) is core and back.kind == shape.kind and back.rounding == shape.rounding
                assert _same_bits(np.asarray(back.bounds), np.asarray(shape.bounds))
                if shape.vertices is not None:
                    assert _same_bits(back.vertices, shape.vertices)
                for c in _curves()[:6]:
                    a, b = phfast._core.clearance3(c.control_points, shape), phfast._core.clearance3(c.control_points, back)
                    assert a == b
                p = (1.5, -2.0, 4.0)
                assert back.distance_to_point(p) == shape.distance_to_point(p)


@pytest.mark.parametrize(
    ("args", "error", "match"),
    [
        (("cone", ((0, 0, 0), 1.0), 0.0), ValueError, "kind"),
        (("sphere", ((0, 0, 0),), 0.0), ValueError, "parts"),
        (("sphere", [(0, 0, 0), 1.0], 0.0), TypeError, "parts"),
        (("sphere", ((0, 0, math.nan), 1.0), 0.0), ValueError, "center"),
        (("sphere", ((0, 0, 0), 1.0), 0.5), ValueError, "rounding"),
        (("cylinder", ((0, 0), 1.0, 2.0, 1.0), 0.0), ValueError, "z_min"),
        (("box", ((0, 0, 0), (1, 1, 1), 0.0), -1.0), ValueError, "d"),
        (("box", ((0, 0, 0), (1, 0, 1), 0.0), 0.0), ValueError, r"size\[1\]"),
        (("prism", (np.zeros((2, 2)), 0.0, 1.0), 0.0), ValueError, "vertices"),
        (("prism", (np.array([[0, 0], [1, 0], [0, 1]]), 0.0, 1.0), math.inf), ValueError, "rounding"),
    ],
)
def test_hostile_core_shape_pickles_are_refused(args: tuple[Any, ...], error: type, match: str) -> None:
    data = pickle.dumps(_Payload(phfast._core.Shape3._rebuild, *args))
    with pytest.raises(error, match=match):
        pickle.loads(data)
