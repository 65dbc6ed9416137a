"""No inter-collision: certified pairwise separations and the repairs
of a conflicting pair."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from .. import _core
from .._core import PHPath
from ..geometry import Circle, Obstacle
from ..planning import plan
from ..planning.verify import clear_mask
from .reshape import lengthen_to
from .scenario import SWARM_CONTINUITY, SwarmScenario


def _separations(paths: Sequence[PHPath], speeds: Sequence[float], d_sep: float) -> np.ndarray:
    """Certified pairwise separations (m), exact up to ``2 d_sep``; pairs
    whose paths' boxes are farther apart get that box distance (a lower
    bound above the cutoff: the broad phase)."""
    if len(paths) < 2:
        return np.full((len(paths), len(paths)), np.inf)
    return _core.separation_matrix(list(paths), np.asarray(speeds, float), cutoff=2.0 * d_sep)


def _avoidance_obstacle(sc: SwarmScenario, paths: Sequence[PHPath], speeds: Sequence[float], v: int, other: int) -> Obstacle:
    """A static stand-in for vehicle ``other`` as vehicle ``v`` sees it: a
    disk of radius d_sep around where ``other`` is at their closest
    approach (the moving-obstacle treatment, applied to a neighbour)."""
    sep = _core.timed_separation(paths[v], speeds[v], paths[other], speeds[other])
    return Circle(sep.point_b, max(sc.d_sep, 1e-6))


def _reshapes(
    sc: SwarmScenario, v: int, path: PHPath, known: list[Obstacle], replan: bool = True, avoid: Obstacle | None = None
):
    """Alternative paths of the same length for vehicle ``v``, lazily: the
    same path with other tangent-magnitude ratios, then (if ``replan``)
    paths re-planned with the other waypoint rules, and around ``avoid`` (a
    stand-in for the conflicting neighbour), lengthened to the same length."""
    for ratio in (0.6, 1.6, 0.4, 2.5, 0.8, 1.25):
        q = lengthen_to(path, path.length, known, sc.kappa_max, sc.d_safe, ratio=ratio, continuity=SWARM_CONTINUITY)
        if q is not None:
            yield f"reshaped (ratio {ratio})", q
    attempts = [(rule, known) for rule in ("search", "extended", "tangent")]
    if avoid is not None:
        attempts = [("auto", known + [avoid]), ("search", known + [avoid])] + attempts
    for rule, obs in attempts if replan else ():
        r = plan(sc.starts[v], sc.goals[v], obs, sc.kappa_max, sc.d_safe, "waypoint", rule=rule,
                 continuity=SWARM_CONTINUITY)
        if r.feasible and r.path is not None and r.path.length <= path.length:
            q = lengthen_to(r.path, path.length, known, sc.kappa_max, sc.d_safe, continuity=SWARM_CONTINUITY)
            if q is not None:
                what = "re-planned around the neighbour" if obs is not known else f"re-planned ({rule} rule)"
                yield what, q


def _replace_row(seps: np.ndarray, v: int, paths: Sequence[PHPath], speeds: Sequence[float]) -> np.ndarray:
    """The separation matrix with vehicle ``v``'s row and column recomputed."""
    out = seps.copy()
    for j in range(len(paths)):
        if j != v:
            d = _core.timed_separation(paths[v], speeds[v], paths[j], speeds[j]).distance
            out[v, j] = out[j, v] = d
    return out


# ----------------------------------------------------------------------------
# Deconfliction: cheap repairs at the same length, then sidesteps
# ----------------------------------------------------------------------------

Assign = Callable[[list[PHPath]], "tuple[list[PHPath], list[float], float] | str"]


def _conflicts(seps: np.ndarray, d_sep: float, scale: float) -> int:
    """How many pairs are closer than ``d_sep`` (the one separation rule)."""
    if len(seps) < 2:
        return 0
    iu = np.triu_indices(len(seps), 1)
    # The clearance rule, read for separations: > 0, and >= d_sep to 1e-9 of the scene.
    return int(np.count_nonzero(~clear_mask(seps[iu], d_sep, scale)))


def _deficit(seps: np.ndarray, d_sep: float) -> float:
    """Summed shortfall (m) of the pairs below d_sep."""
    iu = np.triu_indices(len(seps), 1)
    return float(np.maximum(d_sep - seps[iu], 0.0).sum()) if len(seps) > 1 else 0.0


def _better(new: np.ndarray, old: np.ndarray, d_sep: float, scale: float) -> bool:
    """Fewer conflicting pairs, or as many and a summed shortfall smaller by
    a margin (1e-3 d_sep: a no-op reshape of a straight path does not count)."""
    a, b = _conflicts(new, d_sep, scale), _conflicts(old, d_sep, scale)
    return a < b or (a == b and _deficit(new, d_sep) < _deficit(old, d_sep) - 1e-3 * max(d_sep, 1e-9 * scale))


def neighbour_standins(
    sc: SwarmScenario, paths: Sequence[PHPath], speeds: Sequence[float], v: int, grow: float = 1.0
) -> list[Obstacle]:
    """Static stand-ins for the neighbours vehicle ``v`` comes too close to:
    a disk where the neighbour is at their closest approach (certified),
    grown by how far it moves while ``v`` passes (radius ``grow d_sep (1 +
    speed_j / speed_v)``), kept clear of ``v``'s own start and goal."""
    out: list[Obstacle] = []
    start, goal = sc.starts[v].position, sc.goals[v].position
    for j in range(sc.n):
        if j == v:
            continue
        sep = _core.timed_separation(paths[v], speeds[v], paths[j], speeds[j])
        if sep.distance >= sc.d_sep:
            continue
        c = sep.point_b
        room = min(math.dist(c, start), math.dist(c, goal)) - sc.d_safe
        r = min(grow * sc.d_sep * (1.0 + speeds[j] / speeds[v]), 0.9 * room)
        if r > 0:
            out.append(Circle(c, r))
    return out


_SMALL_SIDESTEP = 1.25  # a sidestep adding at most this factor to the path is taken at once


def _SIDESTEPS(pi: int, pj: int):
    """The sidestep attempts in order: the search (shortest), then the default
    planner; the later vehicle, then the earlier; stand-ins grown x1, x1.6,
    x2.5, x4."""
    for grow in (1.0, 1.6, 2.5, 4.0):
        for rule in ("search", None):
            for v in (max(pi, pj), min(pi, pj)):
                yield v, grow, rule


def deconflict(
    sc: SwarmScenario,
    paths: list[PHPath],
    speeds: list[float],
    arrival: float,
    known: list[list[Obstacle]],
    repairs: list[str],
    assign: Assign,
) -> tuple[list[PHPath], list[float], float, np.ndarray]:
    """Repairs the closest pair until every pair keeps ``d_sep``:

    1. cheap repairs of one vehicle at the same length (other tangent-
       magnitude ratios), keeping the speeds;
    2. a sidestep: the vehicle later in the priority order (then the other)
       re-planned at any length around stand-ins for every neighbour it
       conflicts with (:func:`neighbour_standins`), the arrival re-assigned
       (``assign``) and every separation re-certified.

    A change is kept only if it lowers the number of conflicting pairs, or
    keeps it and lowers their summed shortfall below d_sep. Stand-ins a vehicle has
    avoided stay in its obstacle list (``known``), so later re-plans keep
    them. Returns paths, speeds, arrival time and the separation matrix."""
    scale = max(p.length for p in paths)
    seps = _separations(paths, speeds, sc.d_sep)
    for _round in range(3 * sc.n):
        if sc.n < 2 or _conflicts(seps, sc.d_sep, scale) == 0:
            break
        pi, pj = (int(x) for x in np.unravel_index(int(np.argmin(seps)), seps.shape))
        done = False
        for v in (max(pi, pj), min(pi, pj)):  # cheap: same length, same speeds
            for how, q in _reshapes(sc, v, paths[v], known[v], replan=False):
                trial = paths[:v] + [q] + paths[v + 1 :]
                s2 = _replace_row(seps, v, trial, speeds)
                if _better(s2, seps, sc.d_sep, scale):
                    repairs.append(f"vehicles {pi},{pj}: separation {seps[pi, pj]:.4g} m < d_sep; vehicle {v} {how}")
                    paths, seps, done = trial, s2, True
                    break
            if done:
                break
        if done:
            continue
        # Sidesteps around the neighbours' stand-ins: the first one that helps
        # and adds at most a quarter to the path wins; else the shortest that helps.
        best: tuple[float, int, list[Obstacle], PHPath, tuple, np.ndarray, int] | None = None
        for v, grow, rule in _SIDESTEPS(pi, pj):
            stand = neighbour_standins(sc, paths, speeds, v, grow)
            if not stand:
                continue
            obs = known[v] + stand
            # The shortest way round: a sidestep should cost little length.
            r = plan(sc.starts[v], sc.goals[v], obs, sc.kappa_max, sc.d_safe, "waypoint" if rule else "auto",
                     objective="length", continuity=SWARM_CONTINUITY, **({"rule": rule} if rule else {}))
            if not r.feasible or r.path is None:
                continue
            eq = assign(paths[:v] + [r.path] + paths[v + 1 :])
            if isinstance(eq, str):
                continue
            s2 = _separations(eq[0], eq[1], sc.d_sep)
            if not _better(s2, seps, sc.d_sep, scale):
                continue
            extra = r.path.length / paths[v].length
            if best is None or extra < best[0]:
                best = (extra, v, obs, r.path, eq, s2, len(stand))
            if extra <= _SMALL_SIDESTEP:
                break
        if best is not None:
            _, v, obs, new_path, (tp, ts, ta), s2, k = best
            known[v] = obs
            repairs.append(
                f"vehicles {pi},{pj}: separation {seps[pi, pj]:.4g} m < d_sep; vehicle {v} sidestepped "
                f"around {k} neighbour stand-in(s): {paths[v].length:.6g} m -> {new_path.length:.6g} m"
            )
            paths, speeds, arrival, seps, done = tp, ts, ta, s2, True
        if not done:
            break
    return paths, speeds, arrival, seps
