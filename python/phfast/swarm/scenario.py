"""The swarm problem as a value: poses, speed bounds, limits, obstacles."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .._core import Pose
from ..errors import InvalidInputError
from ..geometry import MovingObstacle, Obstacle, as_obstacle

__all__ = ["SwarmScenario", "formation"]


@dataclass(frozen=True)
class SwarmScenario:
    """The swarm problem. ``starts``/``goals``: one pose per vehicle;
    ``speed`` the cruise speed and ``[v_min, v_max]`` its bounds (m/s);
    ``obstacles`` known before take-off; ``popups`` unknown until a vehicle's
    sensor (range ``sensor_range``, m) reaches them; ``moving`` obstacles
    with known trajectories."""

    starts: tuple[Pose, ...]
    goals: tuple[Pose, ...]
    speed: float = 10.0
    v_min: float = 5.0
    v_max: float = 15.0
    kappa_max: float | None = None
    d_safe: float = 0.0
    d_sep: float = 0.0
    obstacles: tuple[Obstacle, ...] = ()
    popups: tuple[Obstacle, ...] = ()
    moving: tuple[MovingObstacle, ...] = ()
    sensor_range: float = 10.0
    name: str = "swarm"

    def __post_init__(self) -> None:
        if len(self.starts) != len(self.goals):
            raise InvalidInputError(f"{len(self.starts)} start poses but {len(self.goals)} goal poses")
        if not self.starts:
            raise InvalidInputError("a swarm needs at least one vehicle")
        for name in ("speed", "v_min", "v_max", "sensor_range"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and v > 0):
                raise InvalidInputError(f"{name} must be a finite number > 0, got {v!r}")
        if not (self.v_min <= self.speed <= self.v_max):
            raise InvalidInputError(f"speed {self.speed} must lie in [v_min, v_max] = [{self.v_min}, {self.v_max}]")
        for name in ("d_safe", "d_sep"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and v >= 0):
                raise InvalidInputError(f"{name} must be a finite number >= 0, got {v!r}")
        object.__setattr__(self, "obstacles", tuple(as_obstacle(o) for o in self.obstacles))
        object.__setattr__(self, "popups", tuple(as_obstacle(o) for o in self.popups))
        for m in self.moving:
            if not isinstance(m, MovingObstacle):
                raise TypeError(f"moving obstacles must be MovingObstacle, got {type(m).__name__}")

    @property
    def n(self) -> int:
        return len(self.starts)


def formation(
    base: Sequence[float], target: Sequence[float], n: int, spacing: float, arrival_spacing: float | None = None
) -> tuple[tuple[Pose, ...], tuple[Pose, ...]]:
    """Start poses in a line abreast at ``base`` and final poses in a line
    abreast at ``target`` (both perpendicular to base -> target, ``spacing``
    metres apart), all headed from base to target."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise InvalidInputError(f"n must be an integer >= 1, got {n!r}")
    bx, by = float(base[0]), float(base[1])
    tx, ty = float(target[0]), float(target[1])
    if bx == tx and by == ty:
        raise InvalidInputError(f"base and target coincide at {(bx, by)}: the heading is undefined")
    h = math.atan2(ty - by, tx - bx)
    nx, ny = -math.sin(h), math.cos(h)
    arr = spacing if arrival_spacing is None else arrival_spacing
    offs = (np.arange(n) - (n - 1) / 2)
    starts = tuple(Pose(bx + o * spacing * nx, by + o * spacing * ny, h) for o in offs)
    goals = tuple(Pose(tx + o * arr * nx, ty + o * arr * ny, h) for o in offs)
    return starts, goals
