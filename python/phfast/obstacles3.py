"""3-D obstacles: frozen value objects backed by exact shapes in the Rust core,
and the certified clearance of a spatial degree-5 curve from them.

All coordinates and sizes are in metres, angles in radians. A curve is given
by its six Bezier control points ``(6, 3)`` (m), or by any object with a
``control_points`` attribute of that shape (the spatial PH quintic). Every
obstacle has ``bounds`` ``(xmin, ymin, zmin, xmax, ymax, zmax)``,
``inflated(d)`` (grown by ``d`` m in every direction: a sphere's radius
grows, the other solids get a ``rounding``, the exact Minkowski sum with a
ball), ``distance_to(point)``, ``contains(point)`` and ``clearance(curve)``.

The clearance is the distance of the curve point it reports (so never below
the true minimum) and at most ``1e-9 x`` the scene scale above the true
minimum (for a sphere it is exact, from polynomial roots); touching or crossing gives distance 0 with ``t`` the first entry,
as the planar obstacles' (``phfast.planning.verify``: touching is not clear).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, fields
from typing import Any, Union

import numpy as np

from . import _core
from . import args
from .errors import InvalidInputError

__all__ = [
    "Sphere",
    "Cylinder",
    "Prism",
    "Box",
    "Obstacle3",
    "Clearance3",
    "clearance3",
    "clearance3_lower_bound",
    "clearance3_matrix",
    "clearance3_at_least",
    "core_shapes",
]

Clearance3 = _core.Clearance3


def _set(obj: Any, name: str, value: Any) -> None:
    object.__setattr__(obj, name, value)


def _coords(value: Any, name: str, n: int) -> tuple[float, ...]:
    """``n`` finite reals (m), each within ``args.MAX_COORD``."""
    what = "an (x, y) pair" if n == 2 else "an (x, y, z) triple"
    items = args._fixed(value, name, f"{what} of real numbers", n)
    return tuple(args.real(v, f"{name}[{i}]", lo=-args.MAX_COORD, hi=args.MAX_COORD, unit="m") for i, v in enumerate(items))


def _height(value: Any, name: str) -> float:
    return args.real(value, name, lo=-args.MAX_COORD, hi=args.MAX_COORD, unit="m")


def _heights(z_min: Any, z_max: Any) -> tuple[float, float]:
    lo, hi = _height(z_min, "z_min"), _height(z_max, "z_max")
    if not lo < hi:
        raise InvalidInputError(f"z_min must be < z_max, got z_min = {lo!r}, z_max = {hi!r}")
    return lo, hi


def _grown(rounding: float, d: Any) -> float:
    """``rounding + d`` for an inflation ``d >= 0`` (m), within ``args.MAX_COORD``."""
    d = args.distance(d, "d")
    if rounding + d > args.MAX_COORD:
        raise InvalidInputError(f"d = {d:g} m grows the rounding beyond the supported {args.MAX_COORD:g} m")
    return rounding + d


def _control_points(curve: Any, name: str) -> np.ndarray:
    """``(6, 3)`` control points (m) of ``curve``: an array, or an object with
    ``control_points`` of that shape."""
    cp = getattr(curve, "control_points", curve)
    return _within(args.as_real_array(cp, name, (6, 3)), name)


def _within(cp: np.ndarray, name: str) -> np.ndarray:
    """``cp`` unless a coordinate exceeds ``args.MAX_COORD`` (m)."""
    if cp.size and not float(np.abs(cp).max()) <= args.MAX_COORD:
        raise InvalidInputError(f"{name}: coordinates must be within {args.MAX_COORD:g} m, got {float(np.abs(cp).max()):g}")
    return cp


class _Shape3Backed:
    """Queries shared by every 3-D obstacle, answered by its core shape."""

    _shape: _core.Shape3

    @property
    def bounds(self) -> tuple[float, float, float, float, float, float]:
        """``(xmin, ymin, zmin, xmax, ymax, zmax)`` (m), rounding included."""
        return self._shape.bounds

    def distance_to(self, point: Sequence[float] | np.ndarray) -> float:
        """Distance (m) from a point (x, y, z) to the obstacle, 0 inside."""
        return self._shape.distance_to_point(_coords(point, "point", 3))

    def contains(self, point: Sequence[float] | np.ndarray) -> bool:
        """Whether the point is inside or on the boundary."""
        return self.distance_to(point) == 0.0

    def clearance(self, curve: Any) -> _core.Clearance3:
        """Certified clearance of ``curve`` (``(6, 3)`` control points, or an
        object with ``control_points`` of that shape) from this obstacle."""
        return _core.clearance3(_control_points(curve, "curve"), self._shape)

    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]:
        # Pickled by its public fields (the core shape is rebuilt).
        return type(self), tuple(getattr(self, f.name) for f in fields(self) if f.init)  # type: ignore[arg-type]


@dataclass(frozen=True)
class Sphere(_Shape3Backed):
    """A ball: ``center`` (x, y, z) and ``radius`` > 0 (m)."""

    center: tuple[float, float, float]
    radius: float
    _shape: _core.Shape3 = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        _set(self, "center", _coords(self.center, "center", 3))
        _set(self, "radius", args.distance(self.radius, "radius", positive=True))
        _set(self, "_shape", _core.Shape3.sphere(self.center, self.radius))

    def inflated(self, d: float) -> Sphere:
        return Sphere(self.center, _grown(self.radius, d))


@dataclass(frozen=True)
class Cylinder(_Shape3Backed):
    """A vertical cylinder: ``radius`` > 0 around ``center`` (x, y), from
    ``z_min`` to ``z_max`` > ``z_min`` (m); ``rounding`` (m) is an inflation."""

    center: tuple[float, float]
    radius: float
    z_min: float
    z_max: float
    rounding: float = 0.0
    _shape: _core.Shape3 = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        _set(self, "center", _coords(self.center, "center", 2))
        _set(self, "radius", args.distance(self.radius, "radius", positive=True))
        lo, hi = _heights(self.z_min, self.z_max)
        _set(self, "z_min", lo)
        _set(self, "z_max", hi)
        _set(self, "rounding", args.distance(self.rounding, "rounding"))
        base = _core.Shape3.cylinder(self.center, self.radius, lo, hi)
        _set(self, "_shape", base.inflated(self.rounding) if self.rounding else base)

    def inflated(self, d: float) -> Cylinder:
        return Cylinder(self.center, self.radius, self.z_min, self.z_max, _grown(self.rounding, d))


@dataclass(frozen=True)
class Prism(_Shape3Backed):
    """A no-fly zone: a simple polygon ``vertices`` ``(n, 2)`` (m, convex or
    not) extruded from the floor ``z_min`` to the ceiling ``z_max``.
    Fewer than 3 vertices, zero area or self-intersection is an
    ``InvalidInputError``. ``rounding`` (m) is an inflation."""

    vertices: tuple[tuple[float, float], ...]
    z_min: float
    z_max: float
    rounding: float = 0.0
    _shape: _core.Shape3 = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        pts = [_coords(v, f"vertices[{i}]", 2) for i, v in enumerate(args._vertex_items(self.vertices))]
        lo, hi = _heights(self.z_min, self.z_max)
        _set(self, "z_min", lo)
        _set(self, "z_max", hi)
        _set(self, "rounding", args.distance(self.rounding, "rounding"))
        base = _core.Shape3.prism(np.array(pts, dtype=float).reshape(-1, 2), lo, hi)
        kept = base.vertices
        assert kept is not None  # a prism's core shape has its footprint
        # Stored as the core keeps them: counter-clockwise, closing vertex dropped.
        _set(self, "vertices", tuple((float(x), float(y)) for x, y in kept))
        _set(self, "_shape", base.inflated(self.rounding) if self.rounding else base)

    def inflated(self, d: float) -> Prism:
        return Prism(self.vertices, self.z_min, self.z_max, _grown(self.rounding, d))


@dataclass(frozen=True)
class Box(_Shape3Backed):
    """A box of full sizes ``size`` (sx, sy, sz; m, each > 0) centred at
    ``center`` (x, y, z), turned by ``yaw`` (rad, counter-clockwise seen from
    above) about the vertical; ``rounding`` (m) is an inflation."""

    center: tuple[float, float, float]
    size: tuple[float, float, float]
    yaw: float = 0.0
    rounding: float = 0.0
    _shape: _core.Shape3 = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        _set(self, "center", _coords(self.center, "center", 3))
        items = args._fixed(self.size, "size", "an (sx, sy, sz) triple of real numbers", 3)
        _set(self, "size", tuple(args.distance(v, f"size[{i}]", positive=True) for i, v in enumerate(items)))
        _set(self, "yaw", args.real(self.yaw, "yaw"))
        _set(self, "rounding", args.distance(self.rounding, "rounding"))
        base = _core.Shape3.box(self.center, self.size, self.yaw)
        _set(self, "_shape", base.inflated(self.rounding) if self.rounding else base)

    def inflated(self, d: float) -> Box:
        return Box(self.center, self.size, self.yaw, _grown(self.rounding, d))


Obstacle3 = Union[Sphere, Cylinder, Prism, Box]


def _as_obstacle3(obj: Any, name: str) -> _core.Shape3:
    if isinstance(obj, (Sphere, Cylinder, Prism, Box)):
        return obj._shape
    if isinstance(obj, _core.Shape3):
        return obj
    raise TypeError(f"{name} must be a phfast.Sphere, Cylinder, Prism or Box, got {args.describe(obj)}")


def clearance3(curve: Any, obstacle: Obstacle3) -> _core.Clearance3:
    """Certified clearance of ``curve`` (``(6, 3)`` control points, m, or an
    object with ``control_points``) from ``obstacle``: ``distance`` (m; 0
    when touching or crossing), ``t`` (the first entry of a crossing),
    ``point`` (x, y, z), ``intersects``."""
    return _core.clearance3(_control_points(curve, "curve"), _as_obstacle3(obstacle, "obstacle"))


def clearance3_lower_bound(curve: Any, obstacle: Obstacle3) -> float:
    """A cheap certified lower bound (m) on :func:`clearance3`: the distance
    from the convex hull of the control points to ``obstacle``."""
    return _core.clearance3_lower_bound(_control_points(curve, "curve"), _as_obstacle3(obstacle, "obstacle"))


def core_shapes(obstacles: Sequence[Obstacle3]) -> list[_core.Shape3]:
    """The core shapes of ``obstacles`` (TypeError naming the entry), for a
    caller that makes many core queries on the same scene."""
    return [_as_obstacle3(o, f"obstacles[{i}]") for i, o in enumerate(obstacles)]


def _curves_and_shapes(curves: Any, obstacles: Sequence[Obstacle3]) -> tuple[np.ndarray, list[_core.Shape3]]:
    """``(N, 6, 3)`` control points (m) and the core shapes, checked."""
    cp = getattr(curves, "control_points", None)
    if cp is None and isinstance(curves, (list, tuple)) and curves and hasattr(curves[0], "control_points"):
        cp = np.stack([_control_points(c, f"curves[{i}]") for i, c in enumerate(curves)])
    arr = _within(args.as_real_array(curves if cp is None else cp, "curves", (None, 6, 3)), "curves")
    try:
        if isinstance(obstacles, (str, bytes)):
            raise TypeError
        items = list(obstacles)
    except TypeError:
        raise TypeError(f"obstacles must be a sequence of 3-D obstacles, got {args.describe(obstacles)}") from None
    return arr, core_shapes(items)


def clearance3_matrix(curves: Any, obstacles: Sequence[Obstacle3], cutoff: float | None = None) -> np.ndarray:
    """Clearance (m) of every curve from every obstacle, ``(N, K)`` float64,
    each entry :func:`clearance3`'s distance bit for bit (parallel, the same
    on any thread count). ``curves``: ``(N, 6, 3)`` control points, an object
    whose ``control_points`` has that shape, or a sequence of curves. With
    ``cutoff`` (m), pairs whose bounding boxes are farther apart than it are
    skipped and reported as ``inf``."""
    arr, shapes = _curves_and_shapes(curves, obstacles)
    cut = None if cutoff is None else args.distance(cutoff, "cutoff")
    return _core.clearance3_matrix(arr, shapes, cut)


def clearance3_at_least(curves: Any, obstacles: Sequence[Obstacle3], threshold: float) -> np.ndarray:
    """For every curve (as :func:`clearance3_matrix` takes them), whether its
    clearance from every obstacle is ``> 0`` and ``>= threshold`` (m, finite,
    may be negative): an ``(N,)`` bool array. The answer is the one
    :func:`clearance3`'s distance gives, decided far more cheaply: bounding
    boxes first, then a certified branch and bound that stops as soon as its
    bounds settle the question (a curve point closer than ``threshold`` less
    the tolerance, or lower bounds reaching ``threshold``); only a curve whose
    true minimum is within the tolerance (1e-9 x the scene scale) of
    ``threshold`` is searched exactly. Each curve stops at its first failing
    obstacle; the GIL is released."""
    arr, shapes = _curves_and_shapes(curves, obstacles)
    t = args.real(threshold, "threshold", lo=-args.MAX_COORD, hi=args.MAX_COORD, unit="m")
    return _core.clearance3_at_least(arr, shapes, t)
