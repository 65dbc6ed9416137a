"""Repairs of a conflicting pair of a swarm with altitude, keeping the common
arrival and every per-vehicle bound.

Each round takes the conflicting pairs closest first (the certified bound,
:class:`~.fleet.Fleet`) and, for the first pair some repair helps, applies
the first kind of repair that helps, in this order:

1. **altitude**: one vehicle of the pair gets a waypoint above or below the
   other's altitude at their closest approach, by ``f x d_sep`` for ``f``
   in :data:`ALTITUDE_FACTORS` (away from the other first), at its own
   horizontal position then, level (pitch 0), heading along its path; the
   two legs ``start -> via`` and ``via -> goal`` are each planned by
   :func:`phfast.plan3` with the swarm's obstacles and bounds (so
   ``gamma_max`` limits the climb, and an obstacle's floor or ceiling refuses
   a via inside it or within ``d_safe``), joined at the via (G1). Then the
   same with a level stretch: two vias at that altitude (``f x d_sep`` beyond
   the other's highest or lowest altitude then) at the ends of the time
   window in which the two are horizontally closer than ``1.25 d_sep``,
   three legs (converging vehicles stay close for a while, and one hump
   is not enough).
2. **detour**: one vehicle re-planned by :func:`phfast.plan3` around a
   stand-in sphere at the other's closest-approach position, radius ``g x
   d_sep`` for ``g`` in :data:`DETOUR_GROWTH`, with every stand-in it
   avoided before (the planar swarm's moving-obstacle treatment).
3. **reshape** (timing): one vehicle's path with every segment's tangent
   magnitudes scaled by ``f x ratio`` at its start and ``f / ratio`` at its
   end (:data:`RESHAPES`), the same poses; a longer or differently shaped
   path changes where the vehicle is at each instant of the common time.

Every candidate path is re-checked exactly against the real obstacles and
bounds (:func:`phfast.planning3.result.make_result3`: the verdict of
``plan3``'s own results, the rules of :mod:`phfast.planning.verify`); only
feasible ones are tried. A candidate helps when the swarm, re-timed for the
common arrival and re-certified, has fewer conflicting pairs, or as many
and a smaller summed shortfall (:meth:`~.fleet.Fleet.better_than`).

**Which vehicle moves, and how far**: every candidate of the kind, for both
vehicles of the pair, is tried; of the helpful ones, the one leaving the
fewest conflicting pairs wins, then the one adding the least length to its
own path, then the later vehicle (the planar swarm's priority order).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Sequence

import numpy as np

from .._core import Pose3, SpatialPHPath, SpatialPHQuintic
from ..errors import InvalidInputError
from ..obstacles3 import Obstacle3, Sphere
from ..planning3 import DEFAULT_ANGLES, PlanResult3, plan3
from ..planning3.result import make_result3
from .fleet import Fleet, Scene3
from .separation import Approach

__all__ = ["ALTITUDE_FACTORS", "DETOUR_GROWTH", "RESHAPES", "KINDS", "repair"]

#: Vertical offsets of the altitude waypoint from the other vehicle, in d_sep.
ALTITUDE_FACTORS = (1.25, 1.75, 2.5)
#: Radii of the detour's stand-in sphere, in d_sep.
DETOUR_GROWTH = (1.0, 1.6, 2.5)
#: ``(f, ratio)`` tangent-magnitude scalings of the reshape.
RESHAPES = ((1.3, 1.0), (1.7, 1.0), (1.3, 0.6), (1.3, 1.6), (2.2, 1.0), (0.75, 1.0))
#: Instants sampled to find the window of an altitude stretch.
_WINDOW_SAMPLES = 401
#: The repair kinds, in the order they are tried.
KINDS = ("altitude", "detour", "reshape")

Candidate = tuple[str, PlanResult3, "Sphere | None"]


def _heading_at(path: SpatialPHPath, s: float) -> float:
    """The horizontal heading (rad) of ``path`` at arc length ``s`` (m),
    from two points 1e-4 of its length either side."""
    h = 1e-4 * path.length
    a, b = (np.asarray(path.point_at_length(min(max(x, 0.0), path.length)), float) for x in (s - h, s + h))
    return math.atan2(float(b[1] - a[1]), float(b[0] - a[0])) % (2 * math.pi)


def _legs(sc: Scene3, k: int, vias: Sequence[Pose3]) -> PlanResult3 | None:
    """Vehicle ``k``'s path through ``vias`` (one plan3 leg between each two
    consecutive poses, joined), re-checked exactly, or None when a leg or the
    joined path is infeasible."""
    obs = list(sc.obstacles)
    b = sc.bounds
    poses = [sc.starts[k], *vias, sc.goals[k]]
    legs: list[PlanResult3] = []
    segments: list[SpatialPHQuintic] = []
    for a, z in zip(poses, poses[1:]):
        try:
            r = plan3(a, z, obs, b.kappa_max, b.d_safe, tau_max=b.tau_max, gamma_max=b.gamma_max)
        except InvalidInputError:  # a via the planner refuses (too close to an end): not a candidate
            return None
        if not r.feasible or r.path is None:
            return None
        legs.append(r)
        segments += r.path.segments
    path = SpatialPHPath(segments)
    rule = "+".join(dict.fromkeys(r.rule for r in legs if r.rule)) or None
    waypoints = [w for r, via in zip(legs, (*vias, None)) for w in (*r.waypoints, *((via,) if via else ()))]
    res = make_result3(path, obs, b, "altitude", waypoints, sum(r.iterations for r in legs), rule=rule)
    return res if res.feasible else None


def _points(result: PlanResult3, u: np.ndarray) -> np.ndarray:
    """Points (m) of ``result``'s path at the fractions ``u`` of its length."""
    assert result.path is not None
    return np.asarray(result.path.point_at_length(result.length * u), float)


def _window(fleet: Fleet, k: int, other: int, u_star: float, reach: float) -> tuple[float, float] | None:
    """The interval of normalised time ``u = t / T`` around ``u_star`` in which
    the two vehicles are horizontally closer than ``reach`` (m), widened by
    1/50 each side, or None when it comes within 1/20 of either end."""
    u = np.linspace(0.0, 1.0, _WINDOW_SAMPLES)
    pk, po = (_points(fleet.results[x], u) for x in (k, other))
    near = np.hypot(*(pk[:, :2] - po[:, :2]).T) < reach
    c = int(round(u_star * (_WINDOW_SAMPLES - 1)))
    if not near[c]:
        return None
    lo, hi = c, c
    while lo > 0 and near[lo - 1]:
        lo -= 1
    while hi < _WINDOW_SAMPLES - 1 and near[hi + 1]:
        hi += 1
    a, b = u[lo] - 0.02, u[hi] + 0.02
    return (a, b) if a >= 0.05 and b <= 0.95 and b - a > 0.05 else None


def _altitude(sc: Scene3, fleet: Fleet, k: int, other: int, a: Approach, first: bool) -> Iterator[Candidate]:
    path = fleet.results[k].path
    assert path is not None
    mine, theirs = (a.point_a, a.point_b) if first else (a.point_b, a.point_a)
    away = 1.0 if mine[2] >= theirs[2] else -1.0
    if k < other and mine[2] == theirs[2]:
        away = -1.0  # level pairs: the earlier vehicle tries below first, the later above
    room = 1e-3 * path.length
    heading = _heading_at(path, fleet.speeds[k] * a.time)
    for f in ALTITUDE_FACTORS:
        for sign in (away, -away):
            z = theirs[2] + sign * f * sc.d_sep
            via = Pose3(mine[0], mine[1], z, heading, 0.0)
            if min(math.dist(via.position, p.position) for p in (sc.starts[k], sc.goals[k])) <= room:
                continue
            res = _legs(sc, k, [via])
            if res is not None:
                side = "above" if sign > 0 else "below"
                yield f"waypoint at z {z:.6g} m ({f:g} d_sep {side} vehicle {other})", res, None
    # A level stretch over the whole time the two are horizontally close.
    window = _window(fleet, k, other, a.time / fleet.arrival, ALTITUDE_FACTORS[0] * sc.d_sep)
    if window is None:
        return
    z_o = _points(fleet.results[other], np.linspace(*window, 64))[:, 2]
    ends = [fleet.results[k].length * u for u in window]
    points = np.asarray(path.point_at_length(np.array(ends)), float)
    for f in ALTITUDE_FACTORS:
        for sign in (away, -away):
            z = float(z_o.max() + f * sc.d_sep if sign > 0 else z_o.min() - f * sc.d_sep)
            vias = [Pose3(float(p[0]), float(p[1]), z, _heading_at(path, e), 0.0) for p, e in zip(points, ends)]
            res = _legs(sc, k, vias)
            if res is not None:
                side = "above" if sign > 0 else "below"
                yield f"level stretch at z {z:.6g} m ({f:g} d_sep {side} vehicle {other})", res, None


def _detour(sc: Scene3, fleet: Fleet, k: int, other: int, a: Approach, first: bool,
            standins: list[Sphere]) -> Iterator[Candidate]:
    theirs = a.point_b if first else a.point_a
    b = sc.bounds
    for g in DETOUR_GROWTH:
        sphere = Sphere(theirs, g * max(sc.d_sep, 1e-6))
        obs: list[Obstacle3] = [*sc.obstacles, *standins, sphere]
        try:
            r = plan3(sc.starts[k], sc.goals[k], obs, b.kappa_max, b.d_safe, tau_max=b.tau_max, gamma_max=b.gamma_max)
        except InvalidInputError:  # a stand-in the planner refuses: not a candidate
            continue
        if not r.feasible or r.path is None:
            continue
        res = make_result3(r.path, list(sc.obstacles), b, "detour", r.waypoints, r.iterations, rule=r.rule,
                           continuity=r.continuity)
        if res.feasible:
            yield f"re-planned around a stand-in sphere of radius {g:g} d_sep for vehicle {other} (rule {r.rule})", \
                res, sphere


def _reshape(sc: Scene3, fleet: Fleet, k: int) -> Iterator[Candidate]:
    path = fleet.results[k].path
    assert path is not None
    for f, ratio in RESHAPES:
        segs = [SpatialPHQuintic.from_poses(q.start, q.end, f * ratio * q.speed(0.0), f / ratio * q.speed(1.0),
                                            angles=DEFAULT_ANGLES) for q in path.segments]
        old = fleet.results[k]
        res = make_result3(SpatialPHPath(segs), list(sc.obstacles), sc.bounds, "reshape", old.waypoints,
                           old.iterations, rule=old.rule)
        if res.feasible:
            yield f"tangent magnitudes x {f:g} (ratio {ratio:g})", res, None


def _try_pair(sc: Scene3, fleet: Fleet, pair: tuple[int, int], standins: list[list[Sphere]]
              ) -> tuple[Fleet, str, int, Sphere | None] | None:
    """The repair of ``pair`` by the module's rules, or None."""
    i, j = pair
    a = fleet.approaches[pair]
    gens: dict[str, Callable[[int, int, bool], Iterator[Candidate]]] = {
        "altitude": lambda k, o, first: _altitude(sc, fleet, k, o, a, first),
        "detour": lambda k, o, first: _detour(sc, fleet, k, o, a, first, standins[k]),
        "reshape": lambda k, o, first: _reshape(sc, fleet, k),
    }
    for kind in KINDS:
        best: tuple[int, float, int, Fleet, str, Sphere | None] | None = None
        for k, o, first in ((j, i, False), (i, j, True)):
            for label, res, sphere in gens[kind](k, o, first):
                trial = fleet.with_vehicle(k, res, sc.speed, sc.d_sep)
                if trial.better_than(fleet, sc.d_sep):
                    added = res.length - fleet.results[k].length
                    key = (len(trial.conflicts(sc.d_sep)), added, -k)
                    if best is None or key < best[:3]:
                        text = (f"{kind}: vehicles {i},{j} {a.sampled:.4g} m apart < d_sep {sc.d_sep:.4g} m; "
                                f"vehicle {k} {label}: {fleet.results[k].length:.6g} m -> {res.length:.6g} m")
                        best = (*key, trial, text, sphere)
        if best is not None:
            return best[3], best[4], -best[2], best[5]
    return None


def repair(sc: Scene3, fleet: Fleet, rounds: int) -> tuple[Fleet, list[str], bool]:
    """Repairs the fleet for at most ``rounds`` rounds (one accepted repair
    each): ``(fleet, repairs made, whether it stopped because no repair
    helped any conflicting pair)``."""
    repairs: list[str] = []
    standins: list[list[Sphere]] = [[] for _ in range(sc.n)]
    for _ in range(rounds):
        bad = fleet.conflicts(sc.d_sep)
        if not bad:
            return fleet, repairs, False
        for pair in bad:
            done = _try_pair(sc, fleet, pair, standins)
            if done is not None:
                fleet, text, k, sphere = done
                repairs.append(text)
                if sphere is not None:
                    standins[k].append(sphere)
                break
        else:
            return fleet, repairs, True
    return fleet, repairs, False
