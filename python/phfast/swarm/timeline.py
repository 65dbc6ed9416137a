"""The flown swarm as data: events, legs and the timeline.

Motion model (units: metres, seconds, m/s). A vehicle flies a list of
:class:`Leg` s, each a constant-speed piece: from arc length 0 of its path
at its start time ``t0`` to the path's end at ``t_end = t0 + length /
speed``. At time ``t`` a vehicle is on the *active* leg, the last one with
``t0 <= t`` (the first leg before take-off), at arc length
``clip((t - t0) * speed, 0, length)``. So

* before take-off (``t < 0``) a vehicle holds its start pose;
* after its arrival it is **parked**: it holds the end of its last leg (its
  goal) as a static point, also while the others still fly (and likewise
  for the rounding-sized pause if a leg ends just before the next starts).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, overload

import numpy as np
import numpy.typing as npt

from .. import args
from .._core import PHPath
from ..errors import InvalidInputError

__all__ = ["Event", "Leg", "Timeline"]


def _short(text: str, limit: int = 72) -> str:
    return text if len(text) <= limit else text[: limit - 3] + "..."


@dataclass(frozen=True)
class Event:
    """Something that happened in flight: at ``time`` (s), to ``vehicle``,
    of ``kind`` ``"detected"``, ``"replanned"``, ``"replan-failed"`` or
    ``"arrived"``, with a ``detail`` text and the vehicle's ``position``
    (m) then."""

    time: float
    vehicle: int
    kind: str  # "detected", "replanned", "replan-failed", "arrived"
    detail: str
    position: tuple[float, float] = (math.nan, math.nan)

    def __repr__(self) -> str:
        what = f"{self.kind}: {_short(self.detail)}" if self.detail else self.kind
        return f"Event(t = {self.time:.4g} s, vehicle {self.vehicle}, {what})"


@dataclass(frozen=True)
class Leg:
    """A vehicle flying ``path`` at constant ``speed`` (m/s) from arc length
    0 at time ``t0`` (s) to its end at :attr:`t_end`."""

    path: PHPath
    speed: float
    t0: float

    def __post_init__(self) -> None:
        if not isinstance(self.path, PHPath):
            raise TypeError(f"path must be a PHPath, got {type(self.path).__name__}")
        iie = InvalidInputError  # a boolean speed or time is a bad value
        object.__setattr__(self, "speed", args.as_speed(self.speed, "speed", bool_error=iie))
        t0 = args.real(self.t0, "t0", lo=-args.MAX_TIME, hi=args.MAX_TIME, unit="s", bool_error=iie)
        object.__setattr__(self, "t0", t0)

    @property
    def length(self) -> float:
        """Arc length of the leg's path (m)."""
        return self.path.length

    @property
    def t_end(self) -> float:
        """Time (s) the leg reaches the end of its path."""
        return self.t0 + self.path.length / self.speed

    @overload
    def s_at(self, t: float) -> float: ...
    @overload
    def s_at(self, t: npt.ArrayLike) -> float | np.ndarray: ...
    def s_at(self, t: Any) -> float | np.ndarray:
        """Arc length (m) flown at time(s) ``t`` (s), clipped to ``[0,
        length]`` (held at the ends before ``t0`` and after ``t_end``): a
        float for a scalar, an array of ``t``'s shape otherwise."""
        ts = _times(t, "t")
        s = np.clip((ts - self.t0) * self.speed, 0.0, self.path.length)
        return float(s) if s.ndim == 0 else s

    def __repr__(self) -> str:
        return f"Leg({self.length:.4g} m at {self.speed:.4g} m/s, t {self.t0:.4g} -> {self.t_end:.4g} s)"


def _times(t: Any, name: str) -> np.ndarray:
    """Times (s): a real scalar or array (any real dtype), no NaN (+-inf
    allowed: before take-off / after arrival)."""
    if isinstance(t, (bool, np.bool_)) or isinstance(t, (str, bytes)) or t is None:
        raise TypeError(f"{name} must be a real time or array of times (s), got {args.describe(t)}")
    arr = np.asarray(t) if not isinstance(t, np.ndarray) else t
    if arr.dtype == np.bool_ or not (np.issubdtype(arr.dtype, np.integer) or np.issubdtype(arr.dtype, np.floating)):
        raise TypeError(f"{name} must be a real time or array of times (s), got dtype {arr.dtype}")
    out = arr.astype(np.float64)
    if np.isnan(out).any():
        raise InvalidInputError(f"{name} must not be NaN")
    return out


_Leg = Leg  # the former private name, until every module uses Leg


def _leg_positions(legs: Sequence[Leg], times: np.ndarray) -> np.ndarray:
    """``(M, 2)`` positions (m) of one vehicle at ``times`` (s, 1-D): each
    time on its active leg (see the module docstring), one vectorised call
    per leg."""
    out = np.empty((len(times), 2))
    if len(times) == 0:
        return out
    starts = np.array([leg.t0 for leg in legs])
    # active leg: the last with t0 <= t, the first one before take-off
    idx = np.clip(np.searchsorted(starts, times, side="right") - 1, 0, len(legs) - 1)
    for k, leg in enumerate(legs):
        m = idx == k
        if m.any():
            out[m] = leg.path.point_at_length(np.clip((times[m] - leg.t0) * leg.speed, 0.0, leg.path.length))
    return out


def _sample_legs(legs: Sequence[Leg], times: np.ndarray) -> np.ndarray:
    """:func:`_leg_positions` (the former name)."""
    return _leg_positions(legs, np.asarray(times, dtype=float))


@dataclass
class Timeline:
    """The simulated flight: sample ``times`` (s, ``(M,)``), ``positions``
    (m, ``(n, M, 2)``) at them, the ``legs`` flown by each vehicle, the
    ``events``, each vehicle's ``arrival_times`` (s) and the final metrics:
    ``min_separation`` (m, certified minimum distance between any two
    vehicles over the whole flight, parked vehicles included),
    ``min_clearance`` (m, exact / certified minimum clearance to every
    static, pop-up and moving obstacle) and the verdict ``feasible`` with
    its ``reason``. The samples only serve output and animation: the metrics
    do not depend on them. Positions follow the motion model of the module
    docstring."""

    times: np.ndarray
    positions: np.ndarray
    legs: list[list[Leg]]
    events: list[Event]
    arrival_times: np.ndarray
    min_separation: float
    min_clearance: float
    feasible: bool
    reason: str | None = None

    @property
    def all_arrived(self) -> bool:
        return bool(np.all(np.isfinite(self.arrival_times)))

    @property
    def arrival_spread(self) -> float:
        """Latest minus earliest arrival time (s)."""
        return float(self.arrival_times.max() - self.arrival_times.min())

    def positions_at(self, times: npt.ArrayLike) -> np.ndarray:
        """Positions (m) of every vehicle at ``times`` (s, a 1-D array or a
        scalar; +-inf give the start / the goal): an ``(n, M, 2)`` array
        (``M = 1`` for a scalar), vectorised per leg."""
        ts = np.atleast_1d(_times(times, "times"))
        if ts.ndim != 1:
            raise InvalidInputError(f"times must be a scalar or 1-D, got shape {ts.shape}")
        args.check_size(len(ts) * max(1, len(self.legs)), "times", args.MAX_SAMPLES, "positions")
        return np.stack([_leg_positions(legs, ts) for legs in self.legs])

    def position(self, vehicle: int, t: float) -> tuple[float, float]:
        """Position (m) of ``vehicle`` at any time ``t`` (s), as
        :meth:`positions_at` gives it."""
        if isinstance(vehicle, (bool, np.bool_)) or not isinstance(vehicle, (int, np.integer)):
            raise TypeError(f"vehicle must be a vehicle index (int), got {args.describe(vehicle)}")
        if not -len(self.legs) <= vehicle < len(self.legs):
            raise IndexError(f"vehicle {vehicle} out of range for {len(self.legs)} vehicles")
        ts = _times(t, "t")
        if ts.ndim != 0:
            raise InvalidInputError(f"t must be one time (s), got an array of shape {ts.shape}")
        p = _leg_positions(self.legs[vehicle], ts.reshape(1))[0]
        return (float(p[0]), float(p[1]))

    def summary(self) -> dict[str, Any]:
        return {
            "feasible": self.feasible,
            "reason": self.reason,
            "all_arrived": self.all_arrived,
            "arrival_times_s": self.arrival_times.tolist(),
            "arrival_spread_s": self.arrival_spread,
            "min_separation_m": self.min_separation,
            "min_clearance_m": self.min_clearance,
            "events": [(e.time, e.vehicle, e.kind, e.detail) for e in self.events],
        }

    def __repr__(self) -> str:
        n = len(self.legs)
        verdict = "feasible" if self.feasible else f"infeasible: {_short(self.reason or '?', 60)}"
        replans = sum(1 for e in self.events if e.kind == "replanned")
        arrival = float(np.max(self.arrival_times)) if len(self.arrival_times) else math.nan
        return (
            f"Timeline({n} vehicle{'s' if n != 1 else ''}, {verdict}, arrival {arrival:.4g} s, "
            f"{replans} re-plan{'s' if replans != 1 else ''}, min separation {self.min_separation:.4g} m, "
            f"min clearance {self.min_clearance:.4g} m)"
        )
