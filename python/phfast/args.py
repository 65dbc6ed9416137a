"""Argument validation shared by the public functions above the core
(planning, cases, experiments): poses as ``Pose`` or ``(x, y, heading)``,
bounds, counts, choices. Bad input raises ``InvalidInputError`` (a
``ValueError``) or ``TypeError`` naming the argument. (A geometric
impossibility, such as an obstacle over the start, is not bad input: it is a
plan result with a reason.)"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from typing import Any

import numpy as np

from ._core import Pose
from .errors import InvalidInputError
from .geometry import Obstacle, as_obstacle

__all__ = [
    "as_pose",
    "check_bounds",
    "check_choice",
    "check_flag",
    "check_grid",
    "MAX_GRID",
    "check_count",
    "check_k_range",
    "check_positive",
    "as_obstacles",
]


def _is_real(v: Any) -> bool:
    return isinstance(v, (numbers.Real, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_))


def as_pose(p: Any, name: str) -> Pose:
    """A ``Pose`` from a ``Pose`` or an ``(x, y, heading)`` sequence (m, m, rad)."""
    if isinstance(p, Pose):
        return p
    if isinstance(p, (str, bytes)) or not hasattr(p, "__len__") or len(p) != 3:
        raise TypeError(f"{name} must be a Pose or (x, y, heading), got {p!r}")
    for v in p:
        if not _is_real(v):
            raise TypeError(f"{name} must hold three real numbers, got {p!r}")
    x, y, h = (float(v) for v in p)
    if not all(math.isfinite(v) for v in (x, y, h)):
        raise InvalidInputError(f"{name} must be finite, got {p!r}")
    return Pose(x, y, h)


def _number(value: Any, name: str, what: str) -> float:
    if not _is_real(value):
        raise TypeError(f"{name} must be {what}, got {value!r}")
    return float(value)


def check_bounds(kappa_max: Any, d_safe: Any) -> tuple[float | None, float]:
    """``kappa_max`` (1/m): finite and > 0, or None; ``d_safe`` (m): finite and >= 0."""
    k: float | None = None
    if kappa_max is not None:
        k = _number(kappa_max, "kappa_max", "a positive number or None")
        if not (k > 0 and math.isfinite(k)):
            raise InvalidInputError(f"kappa_max must be finite and > 0, got {kappa_max!r}")
    d = _number(d_safe, "d_safe", "a number >= 0")
    if not (d >= 0 and math.isfinite(d)):
        raise InvalidInputError(f"d_safe must be finite and >= 0, got {d_safe!r}")
    return k, d


def check_positive(value: Any, name: str, *, allow_none: bool = False) -> float | None:
    """A finite number > 0 (or None when allowed)."""
    if value is None and allow_none:
        return None
    v = _number(value, name, "a positive number" + (" or None" if allow_none else ""))
    if not (v > 0 and math.isfinite(v)):
        raise InvalidInputError(f"{name} must be finite and > 0, got {value!r}")
    return v


def check_count(value: Any, name: str, minimum: int = 0, *, allow_none: bool = False) -> int | None:
    """A whole number >= ``minimum`` (or None when allowed)."""
    if value is None and allow_none:
        return None
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Integral, np.integer)):
        raise TypeError(f"{name} must be a whole number >= {minimum}, got {value!r}")
    if int(value) < minimum:
        raise InvalidInputError(f"{name} must be >= {minimum}, got {value!r}")
    return int(value)


def check_flag(value: Any, name: str) -> bool:
    """True or False (numpy booleans too), nothing else."""
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, got {value!r}")
    return bool(value)


#: The largest magnitude grid of the baseline (4 x grid^2 curves are scored).
MAX_GRID = 2000


def check_grid(value: Any) -> int:
    """A grid size: a whole number in [2, MAX_GRID]."""
    n = int(check_count(value, "grid", 2) or 0)
    if n > MAX_GRID:
        raise InvalidInputError(f"grid must be <= {MAX_GRID} (4 x grid^2 curves), got {value!r}")
    return n


def check_choice(value: Any, name: str, choices: Sequence[str]) -> str:
    """One of ``choices``."""
    if not isinstance(value, str) or value not in choices:
        raise InvalidInputError(f"{name} must be one of {tuple(choices)}, got {value!r}")
    return value


def check_k_range(value: Any) -> tuple[float, float]:
    """``(lo, hi)`` multiples of the chord, ``0 < lo < hi``, finite."""
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 2:
        raise TypeError(f"k_range must be a pair (lo, hi), got {value!r}")
    lo, hi = (_number(v, "k_range", "a pair of positive numbers") for v in value)
    if not (0 < lo < hi and math.isfinite(hi)):
        raise InvalidInputError(f"k_range must satisfy 0 < lo < hi < inf, got {value!r}")
    return lo, hi


def as_obstacles(obstacles: Any, name: str = "obstacles") -> list[Obstacle]:
    """The obstacles as phfast obstacles (shapely polygons accepted); a bad
    one is reported by its index in ``name``."""
    if obstacles is None or isinstance(obstacles, (str, bytes)) or not hasattr(obstacles, "__iter__"):
        raise TypeError(f"{name} must be a sequence of obstacles, got {obstacles!r}")
    out = []
    for i, o in enumerate(obstacles):
        try:
            out.append(as_obstacle(o))
        except TypeError as e:
            raise TypeError(f"{name}[{i}]: {e}") from None
        except InvalidInputError as e:
            raise InvalidInputError(f"{name}[{i}]: {e}") from None
    return out
