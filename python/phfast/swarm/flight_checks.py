"""The certified checks of flown legs: separations over time windows of
flying and parked vehicles, clearances to moving obstacles, the scales of
the tolerance rule (see :mod:`.simulate`)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from .. import _core
from .._core import PHPath
from ..errors import InvalidInputError
from ..geometry import Circle, MovingObstacle, moving_clearance
from .results import SwarmPlan
from .timeline import Leg


#: Radius (m) of the point obstacle that stands for a parked vehicle.
POINT_RADIUS = 1e-300


@dataclass(frozen=True)
class _Phase:
    """A vehicle over ``[ta, tb]`` (s): flying ``leg``, or parked at ``point``."""

    ta: float
    tb: float
    leg: Leg | None
    point: tuple[float, float]


def _end_point(leg: Leg) -> tuple[float, float]:
    p = leg.path.point_at_length(leg.path.length)
    return (float(p[0]), float(p[1]))


def _phases(legs: Sequence[Leg], t_from: float, t_to: float) -> list[_Phase]:
    """The flight of one vehicle over ``[t_from, t_to]`` as flying / parked
    phases, in time order (the motion model of :mod:`.timeline`)."""
    raw: list[_Phase] = []
    p0 = legs[0].path.point_at_length(0.0)
    raw.append(_Phase(-math.inf, legs[0].t0, None, (float(p0[0]), float(p0[1]))))
    for k, leg in enumerate(legs):
        nxt = legs[k + 1].t0 if k + 1 < len(legs) else math.inf
        stop = min(leg.t_end, nxt)
        if stop > leg.t0:
            raw.append(_Phase(leg.t0, stop, leg, (math.nan, math.nan)))
        if nxt > leg.t_end:
            raw.append(_Phase(max(leg.t_end, leg.t0), nxt, None, _end_point(leg)))
    out = []
    for ph in raw:
        ta, tb = max(ph.ta, t_from), min(ph.tb, t_to)
        if tb > ta:
            out.append(_Phase(ta, tb, ph.leg, ph.point))
    return out


def _flown_piece(leg: Leg, ta: float, tb: float) -> tuple[PHPath | None, float, float]:
    """The piece of ``leg`` flown in ``[ta, tb]``: ``(path or None for a
    single point, s at ta, s at tb)``."""
    s0, s1 = leg.s_at(ta), leg.s_at(tb)
    if not s1 > s0:
        return None, s0, s0
    if s0 <= 0.0 and s1 >= leg.path.length:
        return leg.path, s0, s1
    return leg.path.sub_path(s0, s1), s0, s1


def _point_distance(leg: Leg, ta: float, tb: float, point: tuple[float, float]) -> tuple[float, float, bool]:
    """Minimum distance (m) between a vehicle flying ``leg`` in ``[ta, tb]``
    and a static ``point``, with its time (s): exact clearance to a point
    obstacle."""
    s0, s1 = leg.s_at(ta), leg.s_at(tb)
    if s1 - s0 <= 1e-12 * max(1.0, leg.path.length):
        # a piece too short to cut: its distance is within s1 - s0 of its start's
        p = leg.path.point_at_length(s0)
        d0 = math.hypot(float(p[0]) - point[0], float(p[1]) - point[1])
        return max(0.0, d0 - (s1 - s0)), ta, True
    piece, _, _ = _flown_piece(leg, ta, tb)
    assert piece is not None
    c = piece.clearance(Circle(point, POINT_RADIUS))
    d = c.distance + POINT_RADIUS if c.distance > 0.0 else 0.0
    return d, ta + c.s / leg.speed, True


def _pair_separation(
    legs_a: Sequence[Leg], legs_b: Sequence[Leg], t_from: float, t_to: float
) -> tuple[float, float, bool]:
    """Certified minimum distance (m) between two vehicles over ``[t_from,
    t_to]`` (s), the time it happens and whether every search certified its
    result (see the module docstring)."""
    pa, pb = _phases(legs_a, t_from, t_to), _phases(legs_b, t_from, t_to)
    best, when, certified = math.inf, t_from, True
    i = j = 0
    while i < len(pa) and j < len(pb):
        a, b = pa[i], pb[j]
        ta, tb = max(a.ta, b.ta), min(a.tb, b.tb)
        if tb > ta:
            d, t, ok = _window_distance(a, b, ta, tb)
            certified &= ok
            if d < best:
                best, when = d, t
        if a.tb <= b.tb:
            i += 1
        else:
            j += 1
    return best, when, certified


def _window_distance(a: _Phase, b: _Phase, ta: float, tb: float) -> tuple[float, float, bool]:
    if a.leg is not None and b.leg is not None:
        ds_a, ds_b = a.leg.s_at(tb) - a.leg.s_at(ta), b.leg.s_at(tb) - b.leg.s_at(ta)
        if max(ds_a, ds_b) <= 1e-12 * max(1.0, a.leg.path.length, b.leg.path.length):
            # a window too short to cut (rounding at a switch): the distance
            # at its start, less how far both move in it
            pa = a.leg.path.point_at_length(a.leg.s_at(ta))
            pb = b.leg.path.point_at_length(b.leg.s_at(ta))
            d0 = math.hypot(float(pa[0] - pb[0]), float(pa[1] - pb[1]))
            return max(0.0, d0 - ds_a - ds_b), ta, True
        flights = []
        for leg in (a.leg, b.leg):
            s0 = leg.s_at(ta)
            if (leg.path.length - s0) / leg.speed > (tb - ta) * (1 + 1e-9) + 1e-12:
                # the leg runs on past the window: fly only the piece in it
                piece, _, _ = _flown_piece(leg, ta, tb)
                if piece is not None:
                    flights.append((piece, 0.0))
                    continue
            flights.append((leg.path, s0))
        (path_a, s0_a), (path_b, s0_b) = flights
        r = _core.timed_separation(path_a, a.leg.speed, path_b, b.leg.speed, s0_a, s0_b)
        return r.distance, ta + r.time, r.certified
    if a.leg is not None:
        return _point_distance(a.leg, ta, tb, b.point)
    if b.leg is not None:
        return _point_distance(b.leg, ta, tb, a.point)
    return math.hypot(a.point[0] - b.point[0], a.point[1] - b.point[1]), ta, True


def _leg_moving_clearance(leg: Leg, m: MovingObstacle) -> tuple[float, bool]:
    """Certified closest approach (m) of a leg to a moving obstacle, the
    obstacle seen from the leg's start time."""
    if leg.path.length <= 0:
        return math.inf, True
    mc = moving_clearance(leg.path, leg.speed, m.from_time(leg.t0))
    return mc.distance, mc.certified


def _parked_moving_clearance(ph: _Phase, m: MovingObstacle) -> float:
    """A lower bound (m) of the distance between a parked vehicle and a
    moving obstacle over the phase: at its start, less the obstacle's
    largest displacement in it."""
    dx, dy = m._position_offset(ph.ta)
    seen_from = (ph.point[0] - dx, ph.point[1] - dy)  # the point moved instead of the obstacle
    try:
        d0 = m.shape.distance_to(seen_from)
    except InvalidInputError:  # beyond the supported coordinates: a lower bound from the enclosing circle
        (cx, cy), r = m.shape.enclosing_circle()
        d0 = max(0.0, math.hypot(seen_from[0] - cx, seen_from[1] - cy) - r)
    return max(0.0, d0 - m.max_speed(ph.tb) * (ph.tb - ph.ta))


def _scale(swarm: SwarmPlan, legs: Sequence[Leg], i: int) -> float:
    """Vehicle ``i``'s scale (m) of the tolerance rule: the longest of its
    planned path and its flown legs (1 m at least)."""
    return max(1.0, swarm.vehicles[i].path.length, *(leg.path.length for leg in legs))
