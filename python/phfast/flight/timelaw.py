"""The time law of a path: speed limits and the time-optimal speed profile.

A profile is a speed V(s) (m/s) over arc length s (m) with V^2 linear in s
inside each cell ``[s_k, s_k+1]``: constant acceleration per cell, so time,
speed and arc length convert exactly (closed forms, no quadrature).

The lateral limit holds on the WHOLE of every cell: a cell is a piece of one
segment, its exact max |kappa| (1/m) comes from the core's root-based
maximum of the piece (the sub-curve's generators built here, all cells in
one batch call), and V^2 <= a_lat_max / max|kappa| at both cell ends bounds
V^2 |kappa| over the cell because V^2 is linear in between.

The cells are described in :mod:`phfast.flight.cells`. On these cells the classic forward-backward pass
gives the time-optimal law for the per-cell caps; the points inside a cell
where the law switches (reaches the cap, leaves it, or turns from
accelerating to braking) are inserted as knots, so that the law is exact, not
rounded to the grid: on a straight path it is the closed-form trapezoidal or
triangular law. A spatial path (``SpatialPHPath``, ``SpatialPHQuintic``)
has the same law on the same cells, their exact max |kappa| from the
spatial core batch (:mod:`phfast.flight.cells3`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from .. import args
from .._core import PHPath, PHQuintic, SpatialPHPath, SpatialPHQuintic
from ..errors import InvalidInputError
from .cells import Kernel, planar_kernel, profile_cells
from .cells3 import max_curvature_param3, spatial_kernel

__all__ = ["G0", "SpeedLimits", "SpeedProfile", "speed_profile"]

F64 = npt.NDArray[np.float64]
AnyPath = PHPath | PHQuintic | SpatialPHPath | SpatialPHQuintic
AnySegment = PHQuintic | SpatialPHQuintic

#: Standard gravity (m/s^2).
G0 = 9.80665

def _opt_positive(value: Any, name: str, unit: str) -> float | None:
    if value is None:
        return None
    return args.real(value, name, lo=0.0, lo_open=True, unit=unit)


@dataclass(frozen=True)
class SpeedLimits:
    """Speed limits of a vehicle, validated at construction.

    ``v_min``, ``v_max`` (m/s): ``0 <= v_min <= v_max``, ``v_max > 0``.
    ``a_lat_max`` (m/s^2, > 0) or ``bank_max`` (rad, in (0, pi/2); then the
    lateral limit is ``g tan(bank_max)``), not both; None for neither: no
    lateral limit. ``a_long_max`` (m/s^2, > 0; None = unlimited): the
    along-track acceleration and braking. ``g`` (m/s^2, > 0)."""

    v_min: float
    v_max: float
    a_lat_max: float | None = None
    bank_max: float | None = None
    a_long_max: float | None = None
    g: float = G0

    def __post_init__(self) -> None:
        v_min = args.real(self.v_min, "v_min", lo=0.0, hi=args.MAX_SPEED, unit="m/s")
        v_max = args.real(self.v_max, "v_max", lo=0.0, hi=args.MAX_SPEED, lo_open=True, unit="m/s")
        if v_min > v_max:
            raise InvalidInputError(f"v_min must be <= v_max = {v_max:g} m/s, got {v_min:g}")
        a_lat = _opt_positive(self.a_lat_max, "a_lat_max", "m/s^2")
        bank = None
        if self.bank_max is not None:
            bank = args.real(self.bank_max, "bank_max", lo=0.0, hi=math.pi / 2, lo_open=True, hi_open=True, unit="rad")
        if a_lat is not None and bank is not None:
            raise InvalidInputError("give a_lat_max or bank_max, not both (a_lat_max = g tan(bank_max))")
        a_long = _opt_positive(self.a_long_max, "a_long_max", "m/s^2")
        g = args.real(self.g, "g", lo=0.0, lo_open=True, unit="m/s^2")
        for name, v in (("v_min", v_min), ("v_max", v_max), ("a_lat_max", a_lat), ("bank_max", bank),
                        ("a_long_max", a_long), ("g", g)):
            object.__setattr__(self, name, v)

    @property
    def lateral(self) -> float | None:
        """The lateral acceleration limit (m/s^2), None for none."""
        if self.a_lat_max is not None:
            return self.a_lat_max
        return None if self.bank_max is None else self.g * math.tan(self.bank_max)


def _segments(path: Any, name: str = "path") -> list[AnySegment]:
    if isinstance(path, (PHQuintic, SpatialPHQuintic)):
        return [path]
    if isinstance(path, (PHPath, SpatialPHPath)):
        return list(path.segments)
    raise TypeError(f"{name} must be a PHPath, a PHQuintic, a SpatialPHPath or a SpatialPHQuintic, "
                    f"got {args.describe(path)}")


def _breakpoints(path: AnyPath) -> F64:
    """Arc lengths (m) of the segment ends, the path's own (its length last;
    a spatial path's: the cumulative segment lengths, as
    :func:`phfast.flight.spatial.locate` takes them)."""
    if isinstance(path, (PHQuintic, SpatialPHQuintic)):
        return np.array([0.0, path.length])
    if isinstance(path, SpatialPHPath):
        b = np.concatenate([[0.0], np.cumsum([q.length for q in path.segments])])
        b[-1] = path.length
        return b
    return np.asarray(path.breakpoints, dtype=float)


def _kernel(segs: list[AnySegment]) -> Kernel:
    if isinstance(segs[0], SpatialPHQuintic):
        return spatial_kernel([q for q in segs if isinstance(q, SpatialPHQuintic)])
    return planar_kernel([q for q in segs if isinstance(q, PHQuintic)])


def _max_curvature_param(q: AnySegment) -> float:
    return max_curvature_param3(q) if isinstance(q, SpatialPHQuintic) else q.max_curvature_param


@dataclass(frozen=True)
class SpeedProfile:
    """A piecewise constant-acceleration speed law along a path.

    ``s`` (m) knots ``(n+1,)`` from 0 to the path length; ``v`` (m/s) the
    speeds there; ``accel`` (m/s^2, ``(n,)``) per cell; ``kappa_max``
    (1/m, ``(n,)``) the exact max |kappa| of each cell's curve piece;
    ``t`` (s) the times at the knots (``t[0] = 0``); ``g`` (m/s^2) for the
    bank angle."""

    s: F64
    v: F64
    accel: F64
    kappa_max: F64
    t: F64
    g: float = G0

    def __post_init__(self) -> None:
        s, v, a, k, t = (np.asarray(x, dtype=float) for x in (self.s, self.v, self.accel, self.kappa_max, self.t))
        n = len(s) - 1
        if s.ndim != 1 or n < 1 or v.shape != s.shape or t.shape != s.shape or a.shape != (n,) or k.shape != (n,):
            raise InvalidInputError("SpeedProfile: s, v, t must be (n+1,) and accel, kappa_max (n,), n >= 1")
        if not (np.all(np.isfinite(s)) and s[0] == 0 and np.all(np.diff(s) > 0)):
            raise InvalidInputError("SpeedProfile: s must start at 0 and increase strictly")
        if not (np.all(np.isfinite(v)) and np.all(v >= 0) and np.all(np.isfinite(t)) and t[0] == 0
                and np.all(np.diff(t) >= 0) and t[-1] > 0):
            raise InvalidInputError("SpeedProfile: v must be finite >= 0 and t start at 0 and not decrease")
        for name, x in (("s", s), ("v", v), ("accel", a), ("kappa_max", k), ("t", t)):
            x.setflags(write=False)
            object.__setattr__(self, name, x)

    @staticmethod
    def constant(path: AnyPath, v: float, g: float = G0) -> SpeedProfile:
        """Constant speed ``v`` (m/s) over ``path``: one cell per segment."""
        segs = _segments(path)
        speed = args.as_speed(v, "v")
        s = _breakpoints(path)
        gg = args.real(g, "g", lo=0.0, lo_open=True, unit="m/s^2")
        return SpeedProfile(s, np.full(len(s), speed), np.zeros(len(segs)),
                            np.array([q.max_curvature for q in segs]), s / speed, gg)

    @property
    def length(self) -> float:
        """Path length (m)."""
        return float(self.s[-1])

    @property
    def duration(self) -> float:
        """The total time T (s)."""
        return float(self.t[-1])

    T = duration

    def _cell(self, x: F64, knots: F64) -> npt.NDArray[np.intp]:
        return np.clip(np.searchsorted(knots, x, side="right") - 1, 0, len(knots) - 2)

    def _arg(self, value: npt.ArrayLike, name: str, hi: float, unit: str) -> F64:
        x = np.asarray(value, dtype=float)
        if not np.all(np.isfinite(x)) or np.any(x < 0) or np.any(x > hi):
            raise InvalidInputError(f"{name} must lie in [0, {hi!r}] {unit}")
        return x

    def _u(self, i: npt.NDArray[np.intp], x: F64) -> F64:
        u0, u1 = self.v[i] ** 2, self.v[i + 1] ** 2
        u = u0 + 2 * self.accel[i] * x
        return np.asarray(np.clip(u, np.minimum(u0, u1), np.maximum(u0, u1)), dtype=float)

    def speed_at(self, s: npt.ArrayLike) -> F64:
        """V(s) (m/s) at arc lengths ``s`` (m, in [0, length])."""
        x = self._arg(s, "s", self.length, "m")
        i = self._cell(x, self.s)
        return np.sqrt(self._u(i, x - self.s[i]))

    def time_at(self, s: npt.ArrayLike) -> F64:
        """t(s) (s): the time the law reaches arc length ``s`` (m)."""
        x = self._arg(s, "s", self.length, "m")
        i = self._cell(x, self.s)
        d = x - self.s[i]
        vs = self.v[i] + np.sqrt(self._u(i, d))
        with np.errstate(divide="ignore", invalid="ignore"):
            dt = np.where(d > 0, 2 * d / vs, 0.0)
        return np.asarray(np.minimum(self.t[i] + dt, self.t[i + 1]), dtype=float)

    def length_at(self, t: npt.ArrayLike) -> F64:
        """s(t) (m): the arc length at times ``t`` (s, in [0, T])."""
        x = self._arg(t, "t", self.duration, "s")
        i = self._cell(x, self.t)
        tau = x - self.t[i]
        d = self.v[i] * tau + 0.5 * self.accel[i] * tau * tau
        return np.asarray(np.clip(self.s[i] + d, self.s[i], self.s[i + 1]), dtype=float)

    def speed_at_time(self, t: npt.ArrayLike) -> F64:
        """V(t) (m/s) at times ``t`` (s, in [0, T])."""
        x = self._arg(t, "t", self.duration, "s")
        i = self._cell(x, self.t)
        v = self.v[i] + self.accel[i] * (x - self.t[i])
        return np.asarray(np.clip(v, np.minimum(self.v[i], self.v[i + 1]), np.maximum(self.v[i], self.v[i + 1])),
                          dtype=float)

    def accel_at_time(self, t: npt.ArrayLike) -> F64:
        """dV/dt (m/s^2) at times ``t`` (s): the acceleration of the cell."""
        x = self._arg(t, "t", self.duration, "s")
        return np.asarray(self.accel[self._cell(x, self.t)], dtype=float)

    @property
    def max_lateral_accel(self) -> float:
        """max V^2 |kappa| (m/s^2) over the path, each cell bounded exactly
        by its larger end speed squared times its exact max |kappa|."""
        u = np.maximum(self.v[:-1], self.v[1:]) ** 2
        return float(np.max(u * self.kappa_max))

    @property
    def max_bank(self) -> float:
        """atan(max_lateral_accel / g) (rad)."""
        return math.atan(self.max_lateral_accel / self.g)


def _end_speed(value: Any, name: str, cap: float, limits: SpeedLimits) -> float:
    if value is None:
        return cap
    v = args.real(value, name, lo=limits.v_min, hi=limits.v_max, unit="m/s")
    if v > cap:
        raise InvalidInputError(f"{name} = {v:g} m/s is above {cap:.6g} m/s, the speed the lateral limit allows "
                                f"over the path's {'first' if name == 'v_start' else 'last'} cell")
    return v


def _check_reachable(segs: list[AnySegment], lat: float, v_min: float) -> None:
    """Refuse a path whose tight turn needs a speed below v_min (exact: the
    segment's max |kappa| is attained at its stated parameter; a spatial
    segment's located by halving, :func:`max_curvature_param3`)."""
    offset = 0.0
    for j, q in enumerate(segs):
        k = q.max_curvature
        need = math.sqrt(lat / k) if k > 0 else math.inf
        if need < v_min:
            s = offset + float(q.arc_length(_max_curvature_param(q)))
            raise InvalidInputError(
                f"limits: at s = {s:.6g} m (segment {j}, |kappa| = {k:.6g} 1/m) the lateral limit "
                f"a_lat_max = {lat:.6g} m/s^2 needs a speed <= {need:.6g} m/s, below v_min = {v_min:.6g} m/s")
        offset += q.length


#: Switching points closer than this (relative to the cell) to a cell end
#: are not knots.
SWITCH_MARGIN = 1e-9


def _merge_empty(s: F64, kmax: F64) -> tuple[F64, F64]:
    """Drop cells whose arc length rounds to 0 (their max |kappa| goes to
    the cell before, or after for the first)."""
    keep = np.diff(s) > 0
    if np.all(keep):
        return s, kmax
    group = np.maximum(np.cumsum(keep) - 1, 0)
    k = np.zeros(int(keep.sum()))
    np.maximum.at(k, group, kmax)
    return np.concatenate([[0.0], s[1:][keep]]), k


def _switch_knots(s: F64, kmax: F64, c2: F64, u_f: F64, u_b: F64, a: float) -> tuple[F64, F64, F64]:
    """Knots of the exact law min(cap, forward, backward) inside each cell:
    where it reaches the cap, leaves it, or turns from the forward line to
    the backward line. Returns (knots s, V^2 there, per-cell max |kappa|)."""
    h = np.diff(s)
    fk, bk = u_f[:-1], u_b[1:]
    x1 = (c2 - fk) / (2 * a)
    x2 = h - (c2 - bk) / (2 * a)
    x3 = (bk + 2 * a * h - fk) / (4 * a)
    flat = x1 < x2
    k1 = np.where(flat, x1, x3)
    k2 = np.where(flat, x2, np.nan)
    p1, p2 = s[:-1] + k1, s[:-1] + k2
    # a switch within SWITCH_MARGIN of a cell end is dropped: the straight
    # V^2 between the end values is then below the law, never above a cap
    # or steeper than a_long_max (both ends obey them)
    lo, hi = SWITCH_MARGIN * h, (1 - SWITCH_MARGIN) * h
    inside1 = (k1 > lo) & (k1 < hi) & (p1 > s[:-1]) & (p1 < s[1:])
    inside2 = (k2 > lo) & (k2 < hi) & (p2 > s[:-1]) & (p2 < s[1:]) & ~(inside1 & (p2 <= p1 + lo))

    def law(x: F64) -> F64:
        return np.asarray(np.minimum(c2, np.minimum(fk + 2 * a * x, bk + 2 * a * (h - x))), dtype=float)

    node_u = np.minimum(u_f, u_b)
    pos = np.stack([s[:-1], p1, p2], axis=1)
    val = np.stack([node_u[:-1], law(np.where(inside1, k1, 0.0)), law(np.where(inside2, k2, 0.0))], axis=1)
    mask = np.stack([np.ones(len(h), bool), inside1, inside2], axis=1)
    knots = np.concatenate([pos[mask], s[-1:]])
    u = np.concatenate([val[mask], node_u[-1:]])
    return knots, u, np.repeat(kmax, mask.sum(axis=1))


def speed_profile(path: AnyPath, limits: SpeedLimits, *, v_start: float | None = None,
                  v_end: float | None = None) -> SpeedProfile:
    """The time-optimal speed law over ``path`` within ``limits``: speeds in
    [v_min, v_max] (m/s), V^2 |kappa| <= lateral limit on every cell (the
    cell's exact max |kappa|), |dV/dt| <= a_long_max (m/s^2), from
    ``v_start`` to ``v_end`` (m/s; None: the fastest the limits allow there,
    the along-track limit included; a given one that braking or
    accelerating cannot hold is refused, ValueError naming it).

    Forward-backward pass on the cells: V^2 at a node is the smaller of the
    forward envelope (from the start, accelerating at a_long_max) and the
    backward one (braking into the end), each capped by the caps of the
    cells it crosses; the switching points inside cells are knots. With
    ``a_long_max`` None the node speeds are the caps, linear in V^2 between
    (finite, conservative accelerations). Refuses (ValueError naming
    ``limits``, with the place, the speed needed and the bound) a path
    whose tight turn needs a speed below v_min, and a path through a
    stationary point (infinite curvature; ValueError naming ``path``).
    ``path`` planar (``PHPath``, ``PHQuintic``) or spatial
    (``SpatialPHPath``, ``SpatialPHQuintic``: the same law, |kappa| the
    space curve's)."""
    segs = _segments(path)
    if not isinstance(limits, SpeedLimits):
        raise TypeError(f"limits must be a SpeedLimits, got {args.describe(limits)}")
    for name, value in (("v_start", v_start), ("v_end", v_end)):
        if value is not None:
            args.real(value, name, lo=limits.v_min, hi=limits.v_max, unit="m/s")
    for j, q in enumerate(segs):
        if not (q.is_regular if isinstance(q, PHQuintic) else math.isfinite(q.max_curvature)):
            raise InvalidInputError(f"path: segment {j} has a stationary point (infinite curvature): no speed law")
    lat = limits.lateral
    if lat is not None:
        _check_reachable(segs, lat, limits.v_min)
    s, kmax = _merge_empty(*profile_cells(segs, _breakpoints(path), lat, limits.v_max, _kernel(segs)))
    vmax2 = limits.v_max ** 2
    with np.errstate(divide="ignore"):
        c2 = np.full(len(kmax), vmax2) if lat is None else np.minimum(vmax2, lat / kmax)
    caps = np.concatenate([[c2[0]], np.minimum(c2[:-1], c2[1:]), [c2[-1]]])
    vs = _end_speed(v_start, "v_start", math.sqrt(caps[0]), limits)
    ve = _end_speed(v_end, "v_end", math.sqrt(caps[-1]), limits)
    caps[0], caps[-1] = min(caps[0], vs * vs), min(caps[-1], ve * ve)
    a = limits.a_long_max
    if a is None:
        knots, u, kc = s, caps, kmax
    else:
        u_f = 2 * a * s + np.minimum.accumulate(caps - 2 * a * s)
        u_b = np.minimum.accumulate((caps + 2 * a * s)[::-1])[::-1] - 2 * a * s
        u_f, u_b = np.minimum(u_f, caps), np.minimum(u_b, caps)
        for name, given, want, got in (("v_start", v_start, caps[0], u_b[0]), ("v_end", v_end, caps[-1], u_f[-1])):
            if given is not None and got < want * (1 - 1e-12):
                raise InvalidInputError(
                    f"{name} = {math.sqrt(want):.6g} m/s cannot be held: with a_long_max = {a:.6g} m/s^2 and "
                    f"the caps ahead the speed there can be at most {math.sqrt(got):.6g} m/s")
        knots, u, kc = _switch_knots(s, kmax, c2, u_f, u_b, a)
        with np.errstate(divide="ignore"):
            cell_cap = np.minimum(vmax2, lat / kc) if lat is not None else np.full(len(kc), vmax2)
        node_cap = np.concatenate([[cell_cap[0]], np.minimum(cell_cap[:-1], cell_cap[1:]), [cell_cap[-1]]])
        node_cap[0], node_cap[-1] = caps[0], caps[-1]
        u = np.minimum(u, node_cap)
    lo = limits.v_min ** 2
    u = np.maximum(u, min(lo, float(np.min(caps))))
    v = np.sqrt(u)
    h = np.diff(knots)
    vsum = v[:-1] + v[1:]
    if np.any(vsum <= 0):
        i = int(np.flatnonzero(vsum <= 0)[0])
        raise InvalidInputError(f"v_start, v_end: the law stays at speed 0 over s in [{knots[i]:.6g}, "
                                f"{knots[i + 1]:.6g}] m (infinite time); give a_long_max or a speed > 0")
    dt = 2 * h / vsum
    t = np.concatenate([[0.0], np.cumsum(dt)])
    return SpeedProfile(knots, v, (u[1:] - u[:-1]) / (2 * h), kc, t, limits.g)
