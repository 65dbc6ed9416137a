"""Cooperative planning of a swarm of UAVs, and flight simulation.

n UAVs leave a base at the same time, each from its own start pose to its own
final pose at the target, at constant altitude (the paper's section 2). The
plan must give

* **simultaneous arrival**: equal path lengths flown at a common cruise
  speed — the shorter paths are lengthened to the longest by scaling their
  tangent magnitudes with every segment's Hermite branch held fixed, to a
  relative 1e-9; where a path cannot be matched, its speed is set within
  ``[v_min, v_max]`` instead;
* **no inter-collision**: the time-synchronised minimum distance between every
  pair of vehicles (certified by the Rust core) is at least ``d_sep``; a
  violating pair is repaired by reshaping one vehicle's path (the ratio of its
  tangent magnitudes, at the same length) and re-checked;
* every path obeys ``kappa_max`` and keeps ``d_safe`` from the known
  obstacles; moving obstacles with known trajectories are avoided in time.

:func:`simulate` flies the plan: when a pop-up obstacle comes within a
vehicle's sensor range, that vehicle alone re-plans from its current pose
(G1 at the switch) with the paper's method, keeps the common arrival time
(length matched, or speed within bounds), and its separation from every
other vehicle is re-checked for the rest of the flight. Units: metres,
seconds, radians, 1/m.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, cast

import numpy as np

from . import _core
from ._core import PHPath, PHQuintic, Pose
from .errors import InvalidInputError
from .geometry import MovingObstacle, Obstacle, as_obstacle, moving_clearance
from .planning import Method, PlanResult, check_path, min_path_clearance, plan

__all__ = [
    "SwarmScenario",
    "SwarmPlan",
    "VehiclePlan",
    "Event",
    "Timeline",
    "formation",
    "plan_swarm",
    "simulate",
    "lengthen_to",
]

#: Relative tolerance of the equal-length matching.
LENGTH_TOL = 1e-9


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


# ----------------------------------------------------------------------------
# Reshaping a path with its branches held fixed
# ----------------------------------------------------------------------------


@dataclass(frozen=True)
class _Segment:
    start: Pose
    end: Pose
    k0: float
    k1: float
    branch: int


def _segments_of(path: PHPath) -> list[_Segment]:
    """Each segment's end poses, tangent magnitudes and Hermite branch."""
    out = []
    for q in path.segments:
        w = q.w
        k0, k1 = abs(w[0]) ** 2, abs(w[2]) ** 2  # |r'(0)|, |r'(1)|
        s, e = q.start, q.end
        d0 = (k0 * math.cos(s.heading), k0 * math.sin(s.heading))
        d1 = (k1 * math.cos(e.heading), k1 * math.sin(e.heading))
        cands = PHQuintic.hermite_all(s.position, e.position, d0, d1)
        cp = q.control_points
        branch = int(np.argmin([np.abs(c.control_points - cp).max() for c in cands]))
        out.append(_Segment(s, e, k0, k1, branch))
    return out


def _build(segs: Sequence[_Segment], f0: float, f1: float) -> PHPath:
    """The path with every segment's start magnitude times f0 and end
    magnitude times f1 (the joins keep their poses, so G1 holds)."""
    return PHPath(
        [PHQuintic.from_poses(s.start, s.end, s.k0 * f0, s.k1 * f1, select=s.branch) for s in segs]
    )


def _lengths(segs: Sequence[_Segment], f0: np.ndarray, f1: np.ndarray) -> np.ndarray:
    """Path lengths for arrays of magnitude factors, one batch per segment."""
    total = np.zeros(len(f0))
    for sg in segs:
        m = len(f0)
        batch = _core.poses_batch(
            np.tile([sg.start.x, sg.start.y, sg.start.heading], (m, 1)),
            np.tile([sg.end.x, sg.end.y, sg.end.heading], (m, 1)),
            sg.k0 * f0,
            sg.k1 * f1,
            select=sg.branch,
        )
        total += batch.length
    return total


def lengthen_to(
    path: PHPath,
    target: float,
    obstacles: Sequence[Obstacle],
    kappa_max: float | None,
    d_safe: float,
    ratio: float = 1.0,
) -> PHPath | None:
    """The path reshaped to length ``target`` (m, to a relative 1e-9) by
    scaling its tangent magnitudes — start magnitudes by ``f * ratio``, end
    magnitudes by ``f / ratio`` — with each segment's branch held fixed,
    feasible for the obstacles and ``kappa_max``; None if no scale works
    (e.g. a straight path, whose length no magnitude changes)."""
    if abs(path.length - target) <= LENGTH_TOL * target and ratio == 1.0:
        return path
    segs = _segments_of(path)
    grid = np.geomspace(0.2, 40.0, 64)
    lens = _lengths(segs, grid * ratio, grid / ratio) - target
    crossings = np.flatnonzero(np.sign(lens[:-1]) * np.sign(lens[1:]) <= 0)
    # Prefer the crossing closest to the current magnitudes (factor 1).
    for i in sorted(crossings, key=lambda i: abs(math.log(grid[i]))):
        lo, hi, flo, fhi = grid[i], grid[i + 1], lens[i], lens[i + 1]
        f = lo
        for _ in range(100):
            # Illinois-style false position in log f, bisection as a guard.
            x = math.log(lo) + (math.log(hi) - math.log(lo)) * flo / (flo - fhi) if flo != fhi else 0.5 * (math.log(lo) + math.log(hi))
            if not (math.log(lo) < x < math.log(hi)):
                x = 0.5 * (math.log(lo) + math.log(hi))
            f = math.exp(x)
            fm = float(_lengths(segs, np.array([f * ratio]), np.array([f / ratio]))[0] - target)
            if abs(fm) <= 0.25 * LENGTH_TOL * target or hi / lo - 1 < 1e-15:
                break
            if (fm < 0) == (flo < 0):
                lo, flo = f, fm
                fhi *= 0.5
            else:
                hi, fhi = f, fm
                flo *= 0.5
        cand = _build(segs, f * ratio, f / ratio)
        if abs(cand.length - target) > LENGTH_TOL * target:
            continue
        ok, _, _ = check_path(cand, obstacles, kappa_max, d_safe)
        if ok:
            return cand
    return None


# ----------------------------------------------------------------------------
# Offline planning
# ----------------------------------------------------------------------------


@dataclass(frozen=True)
class VehiclePlan:
    """One vehicle's plan: its path, speed (m/s) and metrics."""

    index: int
    path: PHPath
    speed: float
    plan: PlanResult
    min_clearance: float
    max_curvature: float

    @property
    def length(self) -> float:
        return self.path.length

    @property
    def arrival_time(self) -> float:
        return self.path.length / self.speed


@dataclass(frozen=True)
class SwarmPlan:
    """The cooperative plan: per-vehicle plans, the common arrival time (s),
    the pairwise minimum separations (m, ``(n, n)``, inf on the diagonal),
    what was repaired, and whether everything holds (with the reason)."""

    scenario: SwarmScenario
    vehicles: tuple[VehiclePlan, ...]
    arrival_time: float
    separations: np.ndarray
    repairs: tuple[str, ...]
    feasible: bool
    reason: str | None = None

    @property
    def min_separation(self) -> float:
        return float(self.separations.min()) if self.scenario.n > 1 else math.inf

    def summary(self) -> dict[str, Any]:
        return {
            "feasible": self.feasible,
            "reason": self.reason,
            "arrival_time_s": self.arrival_time,
            "lengths_m": [v.length for v in self.vehicles],
            "speeds_mps": [v.speed for v in self.vehicles],
            "min_clearance_m": [v.min_clearance for v in self.vehicles],
            "max_curvature": [v.max_curvature for v in self.vehicles],
            "min_separation_m": self.min_separation,
            "repairs": list(self.repairs),
        }


def _virtual_obstacles(sc: SwarmScenario, path: PHPath, speed: float, known: list[Obstacle]) -> list[Obstacle]:
    """Static stand-ins for the moving obstacles this vehicle would meet: the
    obstacle where it is at the time of closest approach, grown by how far
    it moves in the time the vehicle needs to pass it."""
    extra = []
    for m in sc.moving:
        mc = moving_clearance(path, speed, m)
        if mc.distance < sc.d_safe:
            (_, r) = m.shape.enclosing_circle()
            pass_time = (2 * (r + sc.d_safe)) / speed
            extra.append(m.at(mc.time).inflated(m.max_speed(path.length / speed) * pass_time))
    return extra


def _plan_vehicle(sc: SwarmScenario, i: int, obstacles: list[Obstacle]) -> PlanResult:
    return plan(sc.starts[i], sc.goals[i], obstacles, sc.kappa_max, sc.d_safe, "auto")


def plan_swarm(scenario: SwarmScenario, progress: Callable[[str], None] | None = None) -> SwarmPlan:
    """Offline cooperative plan (see the module docstring)."""
    if not isinstance(scenario, SwarmScenario):
        raise TypeError(f"scenario must be a SwarmScenario, got {type(scenario).__name__}")
    sc = scenario
    repairs: list[str] = []
    known: list[list[Obstacle]] = [list(sc.obstacles) for _ in range(sc.n)]
    speeds_guess = [sc.speed] * sc.n
    for _round in range(4):
        results = []
        for i in range(sc.n):
            r = _plan_vehicle(sc, i, known[i])
            # Moving obstacles: re-plan around their stand-ins (a few rounds).
            for _ in range(3):
                if not sc.moving or r.path is None:
                    break
                extra = _virtual_obstacles(sc, r.path, speeds_guess[i], known[i])
                if not extra:
                    break
                known[i] = known[i] + extra
                repairs.append(f"vehicle {i}: re-planned around {len(extra)} moving obstacle(s)")
                r = _plan_vehicle(sc, i, known[i])
            results.append(r)
        bad = [i for i, r in enumerate(results) if not r.feasible]
        if bad:
            i = bad[0]
            return _infeasible(sc, results, repairs, f"vehicle {i} has no feasible path: {results[i].reason}")
        # Every result is feasible here, and a feasible result has a path.
        eq = _equalise(sc, [cast(PHPath, r.path) for r in results], known, repairs)
        if isinstance(eq, str):
            return _infeasible(sc, results, repairs, eq)
        paths, speeds, arrival = eq
        # The final speeds may differ from the cruise speed the moving
        # obstacles were avoided at: check again, and go round if needed.
        moved = False
        for i in range(sc.n):
            if sc.moving and _virtual_obstacles(sc, paths[i], speeds[i], known[i]):
                speeds_guess[i] = speeds[i]
                moved = True
        if not moved:
            break
    # No inter-collision: certified pairwise separations, repaired pairwise.
    seps = _separations(paths, speeds)
    for _round in range(sc.n):
        if sc.n < 2 or seps.min() >= sc.d_sep:
            break
        pi, pj = np.unravel_index(int(np.argmin(seps)), seps.shape)
        fixed = False
        for v in (int(max(pi, pj)), int(min(pi, pj))):
            other = int(pj) if v == int(pi) else int(pi)
            avoid = _avoidance_obstacle(sc, paths, speeds, v, other)
            # Take the first alternative that separates the pair without
            # making any other pair worse; else the best improvement seen.
            best_alt: tuple[float, str, list[PHPath], np.ndarray] | None = None
            for how, q in _reshapes(sc, v, paths[v], known[v], replan=_round < 3, avoid=avoid):
                trial = paths[:v] + [q] + paths[v + 1 :]
                s2 = _replace_row(seps, v, trial, speeds)
                if s2[pi, pj] >= sc.d_sep and s2.min() >= min(seps.min(), sc.d_sep):
                    best_alt = (math.inf, how, trial, s2)
                    break
                if s2.min() > seps.min() and (best_alt is None or s2.min() > best_alt[0]):
                    best_alt = (float(s2.min()), how, trial, s2)
            if best_alt is not None:
                _, how, paths, s2 = best_alt
                repairs.append(f"vehicles {pi},{pj}: separation {seps[pi, pj]:.4g} m < d_sep; vehicle {v} {how}")
                seps, fixed = s2, True
                break
        if not fixed:
            break
    def clearance(i: int) -> float:
        # Real obstacles only (the moving ones in time), not their stand-ins.
        c = min_path_clearance(paths[i], sc.obstacles)
        for m in sc.moving:
            c = min(c, moving_clearance(paths[i], speeds[i], m).distance)
        return c

    vehicles = tuple(
        VehiclePlan(i, paths[i], speeds[i], results[i], clearance(i), paths[i].max_curvature) for i in range(sc.n)
    )
    ok = bool(sc.n < 2 or seps.min() >= sc.d_sep)
    reason = None if ok else f"minimum separation {seps.min():.4g} m < d_sep = {sc.d_sep} m could not be repaired"
    # Moving obstacles, at the final speeds (which may differ from cruise).
    for veh in vehicles:
        for k, m in enumerate(sc.moving):
            mc = moving_clearance(veh.path, veh.speed, m)
            if mc.distance < sc.d_safe and ok:
                ok, reason = False, (
                    f"vehicle {veh.index} comes within {mc.distance:.4g} m of moving obstacle {k} "
                    f"at t = {mc.time:.4g} s (d_safe = {sc.d_safe} m)"
                )
    return SwarmPlan(sc, vehicles, arrival, seps, tuple(repairs), ok, reason)


def _equalise(
    sc: SwarmScenario, paths: list[PHPath], known: list[list[Obstacle]], repairs: list[str]
) -> tuple[list[PHPath], list[float], float] | str:
    """Simultaneous arrival: the shorter paths lengthened to the longest
    (branches held), else their speeds lowered; a common arrival time within
    the speed bounds. Returns (paths, speeds, arrival time) or a reason."""
    paths = list(paths)
    target = max(p.length for p in paths)
    speeds = [sc.speed] * sc.n
    for i, p in enumerate(paths):
        if abs(p.length - target) <= LENGTH_TOL * target:
            continue
        q = lengthen_to(p, target, known[i], sc.kappa_max, sc.d_safe)
        if q is not None:
            paths[i] = q
            repairs.append(f"vehicle {i}: lengthened {p.length:.6g} m -> {target:.6g} m")
        else:
            speeds[i] = sc.speed * p.length / target
            repairs.append(f"vehicle {i}: length kept ({p.length:.6g} m), speed {speeds[i]:.6g} m/s")
    arrival = target / sc.speed
    if any(not (sc.v_min <= v <= sc.v_max) for v in speeds):
        lens = np.array([p.length for p in paths])
        t_lo, t_hi = float((lens / sc.v_max).max()), float((lens / sc.v_min).min())
        if t_lo > t_hi:
            return "no common arrival time keeps every speed within [v_min, v_max]"
        arrival = min(max(arrival, t_lo), t_hi)
        speeds = list(lens / arrival)
    return paths, speeds, arrival


def _separations(paths: Sequence[PHPath], speeds: Sequence[float]) -> np.ndarray:
    if len(paths) < 2:
        return np.full((len(paths), len(paths)), np.inf)
    return _core.separation_matrix(list(paths), np.asarray(speeds, float))


def _avoidance_obstacle(sc: SwarmScenario, paths: Sequence[PHPath], speeds: Sequence[float], v: int, other: int) -> Obstacle:
    """A static stand-in for vehicle ``other`` as vehicle ``v`` sees it: a
    disk of radius d_sep around where ``other`` is at their closest
    approach (the moving-obstacle treatment, applied to a neighbour)."""
    sep = _core.timed_separation(paths[v], speeds[v], paths[other], speeds[other])
    from .geometry import Circle

    return Circle(sep.point_b, max(sc.d_sep, 1e-6))


def _reshapes(
    sc: SwarmScenario, v: int, path: PHPath, known: list[Obstacle], replan: bool = True, avoid: Obstacle | None = None
):
    """Alternative paths of the same length for vehicle ``v``, lazily: the
    same path with other tangent-magnitude ratios, then (if ``replan``)
    paths re-planned with the other waypoint rules, and around ``avoid`` (a
    stand-in for the conflicting neighbour), lengthened to the same length."""
    for ratio in (0.6, 1.6, 0.4, 2.5, 0.8, 1.25):
        q = lengthen_to(path, path.length, known, sc.kappa_max, sc.d_safe, ratio=ratio)
        if q is not None:
            yield f"reshaped (ratio {ratio})", q
    attempts = [(rule, known) for rule in ("search", "paper", "tangent")]
    if avoid is not None:
        attempts = [("auto", known + [avoid]), ("search", known + [avoid])] + attempts
    for rule, obs in attempts if replan else ():
        r = plan(sc.starts[v], sc.goals[v], obs, sc.kappa_max, sc.d_safe, "waypoint", rule=rule)
        if r.feasible and r.path is not None and r.path.length <= path.length:
            q = lengthen_to(r.path, path.length, known, sc.kappa_max, sc.d_safe)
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


def _infeasible(sc: SwarmScenario, results: list[PlanResult], repairs: list[str], reason: str) -> SwarmPlan:
    vehicles = tuple(
        VehiclePlan(i, r.path, sc.speed, r, r.min_clearance, r.max_curvature) for i, r in enumerate(results) if r.path is not None
    )
    n = len(vehicles)
    return SwarmPlan(sc, vehicles, math.nan, np.full((n, n), np.inf), tuple(repairs), False, reason)


# ----------------------------------------------------------------------------
# Flight simulation
# ----------------------------------------------------------------------------


@dataclass(frozen=True)
class Event:
    """Something that happened in flight."""

    time: float
    vehicle: int
    kind: str  # "detected", "replanned", "replan-failed", "arrived"
    detail: str
    position: tuple[float, float] = (math.nan, math.nan)


@dataclass
class _Leg:
    """A vehicle flying ``path`` from arc length 0 at time ``t0``."""

    path: PHPath
    speed: float
    t0: float

    def s_at(self, t: np.ndarray | float) -> np.ndarray | float:
        return np.clip((np.asarray(t) - self.t0) * self.speed, 0.0, self.path.length)

    @property
    def t_end(self) -> float:
        return self.t0 + self.path.length / self.speed


@dataclass
class Timeline:
    """The simulated flight: sample ``times`` (s), ``positions`` ``(n, M, 2)``,
    the ``legs`` flown by each vehicle, events and final metrics."""

    times: np.ndarray
    positions: np.ndarray
    legs: list[list[_Leg]]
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
        return float(self.arrival_times.max() - self.arrival_times.min())

    def position(self, vehicle: int, t: float) -> tuple[float, float]:
        """Position of a vehicle at any time ``t`` (s)."""
        legs = self.legs[vehicle]
        leg = next((l for l in legs if t < l.t_end), legs[-1])
        for l in legs:
            if l.t0 <= t:
                leg = l
        p = leg.path.point_at_length(float(leg.s_at(t)))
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


def simulate(
    swarm: SwarmPlan,
    dt: float = 0.05,
    replan: bool = True,
    progress: Callable[[int, int], None] | None = None,
) -> Timeline:
    """Flies the plan with time step ``dt`` (s) for sensing and sampling;
    re-plans a vehicle when a pop-up obstacle enters its sensor range (see
    the module docstring)."""
    if not isinstance(swarm, SwarmPlan):
        raise TypeError(f"swarm must be a SwarmPlan (from plan_swarm), got {type(swarm).__name__}")
    sc = swarm.scenario
    if not swarm.feasible:
        raise InvalidInputError(f"cannot fly an infeasible plan: {swarm.reason}")
    if isinstance(dt, bool) or not isinstance(dt, (int, float)) or not (dt > 0 and math.isfinite(dt)):
        raise InvalidInputError(f"dt must be finite and > 0, got {dt!r}")
    T = swarm.arrival_time
    legs = [[_Leg(v.path, v.speed, 0.0)] for v in swarm.vehicles]
    known = [list(sc.obstacles) for _ in range(sc.n)]
    undetected = [set(range(len(sc.popups))) for _ in range(sc.n)]
    events: list[Event] = []
    steps = int(math.ceil(T / dt))
    feasible, reason = True, None
    # Event-driven sensing: the exact first point of each leg within the
    # sensor range of each undetected pop-up (independent of dt), earliest
    # first; a re-plan changes that vehicle's leg and its future detections.
    now = 0.0
    while True:
        nxt: tuple[float, int, int] | None = None
        for i in range(sc.n):
            leg = legs[i][-1]
            for j in undetected[i]:
                fc = leg.path.first_contact(sc.popups[j], sc.sensor_range)
                if fc is None:
                    continue
                t_det = max(leg.t0 + fc[2] / leg.speed, leg.t0)
                if t_det >= now and (nxt is None or (t_det, i, j) < nxt):
                    nxt = (t_det, i, j)
        if nxt is None:
            break
        t_det, i, j = nxt
        now = t_det
        leg = legs[i][-1]
        pop = sc.popups[j]
        undetected[i].discard(j)
        s_det = float(leg.s_at(t_det))
        pd = leg.path.point_at_length(s_det)
        at = (float(pd[0]), float(pd[1]))
        events.append(Event(t_det, i, "detected", f"pop-up obstacle {j}", at))
        known[i].append(pop)
        rest = leg.path.sub_path(s_det, leg.path.length) if s_det < leg.path.length * (1 - 1e-12) else None
        if rest is None or min_path_clearance(rest, [pop]) >= sc.d_safe:
            continue  # the obstacle does not touch the remaining path
        if not replan:
            feasible, reason = False, f"vehicle {i} meets pop-up obstacle {j} and re-planning is off"
            continue
        new_leg, why = _replan(sc, swarm, legs, i, t_det, s_det, known[i])
        if new_leg is None:
            events.append(Event(t_det, i, "replan-failed", why, at))
            feasible, reason = False, f"vehicle {i}: {why}"
            continue
        # Cut the old leg at the switch and fly the new one from there.
        legs[i][-1] = _Leg(leg.path.sub_path(0.0, s_det), leg.speed, leg.t0) if s_det > 0 else leg
        legs[i].append(new_leg)
        events.append(Event(t_det, i, "replanned", why, at))
    if progress:
        progress(steps, steps)
    times = np.linspace(0.0, T, max(2, steps + 1))
    positions = np.stack([_sample_legs(legs[i], times) for i in range(sc.n)])
    arrival = np.array([legs[i][-1].t_end for i in range(sc.n)])
    for i in range(sc.n):
        end = cast("tuple[float, float]", tuple(map(float, positions[i, -1])))
        events.append(Event(float(arrival[i]), i, "arrived", "", end))
    events.sort(key=lambda e: (e.time, e.vehicle))
    if sc.n > 1:
        d = np.linalg.norm(positions[:, None, :, :] - positions[None, :, :, :], axis=-1)
        d[np.arange(sc.n), np.arange(sc.n)] = np.inf
        min_sep = float(d.min())
    else:
        min_sep = math.inf
    all_obs = list(sc.obstacles) + list(sc.popups)
    min_clear = min((min((min_path_clearance(l.path, all_obs) for l in ls), default=math.inf) for ls in legs), default=math.inf)
    # Moving obstacles: certified closest approach of every flown leg (the
    # obstacle seen from the leg's start time), in the core.
    for m in sc.moving:
        for ls in legs:
            for l in ls:
                if l.path.length > 0:
                    min_clear = min(min_clear, moving_clearance(l.path, l.speed, m.from_time(l.t0)).distance)
    feasible = bool(feasible)
    if feasible and min_clear < sc.d_safe * (1 - 1e-9):
        feasible, reason = False, f"clearance {min_clear:.4g} m < d_safe in flight"
    if feasible and sc.n > 1 and min_sep < sc.d_sep * (1 - 1e-9):
        feasible, reason = False, f"separation {min_sep:.4g} m < d_sep in flight"
    return Timeline(times, positions, legs, events, arrival, min_sep, min_clear, feasible, reason)


def _sample_legs(legs: list[_Leg], times: np.ndarray) -> np.ndarray:
    out = np.empty((len(times), 2))
    for k, leg in enumerate(legs):
        t_next = legs[k + 1].t0 if k + 1 < len(legs) else math.inf
        m = (times >= leg.t0) & (times < t_next) if k > 0 else (times < t_next)
        if m.any():
            out[m] = leg.path.point_at_length(leg.s_at(times[m]))
    return out


def _replan(
    sc: SwarmScenario, swarm: SwarmPlan, legs: list[list[_Leg]], i: int, t: float, s: float, known: list[Obstacle]
) -> tuple[_Leg | None, str]:
    """A new leg for vehicle ``i`` from its pose at time ``t`` (arc length
    ``s`` on its current leg) that keeps the common arrival time and the
    separation to every other vehicle."""
    leg = legs[i][-1]
    p = leg.path.point_at_length(s)
    u = leg.path.tangent_at_length(s)
    here = Pose(float(p[0]), float(p[1]), math.atan2(float(u[1]), float(u[0])))
    goal = sc.goals[i]
    remaining = swarm.arrival_time - t
    if remaining <= 0:
        return None, "no time left to re-plan"
    target = leg.speed * remaining
    reasons: list[str] = []  # why each attempt failed, reported together
    # The default planner first, then the other waypoint rules: each gives a
    # differently shaped path, which may keep the separation where another
    # does not.
    attempts: tuple[tuple[Method, dict[str, Any]], ...] = (
        ("auto", {}), ("waypoint", {"rule": "search"}), ("waypoint", {"rule": "paper"})
    )
    for method, opts in attempts:
        r = plan(here, goal, known, sc.kappa_max, sc.d_safe, method, **opts)
        if not r.feasible or r.path is None:
            reasons.append(f"no feasible path from the current pose ({opts.get('rule', method)}): {r.reason}")
            continue
        candidates: list[tuple[PHPath, float]] = []
        if r.path.length <= target:
            for ratio in (1.0, 0.6, 1.6, 0.4, 2.5):
                q = lengthen_to(r.path, target, known, sc.kappa_max, sc.d_safe, ratio=ratio)
                if q is not None:
                    candidates.append((q, leg.speed))
        v = r.path.length / remaining
        if sc.v_min <= v <= sc.v_max:
            candidates.append((r.path, v))
        if not candidates:
            reasons.append(f"new path of {r.path.length:.4g} m cannot arrive at {swarm.arrival_time:.4g} s within speed bounds")
            continue
        for path, speed in candidates:
            new = _Leg(path, speed, t)
            if not _moving_ok(sc, new):
                reasons.append("a re-planned path meets a moving obstacle")
                continue
            if _separation_ok(sc, legs, i, new, t):
                return new, f"new path {path.length:.4g} m at {speed:.4g} m/s, {len(r.waypoints)} waypoint(s)"
            reasons.append("a re-planned path comes closer than d_sep to another vehicle")
    return None, "; ".join(dict.fromkeys(reasons)) or "no feasible path from the current pose"


def _moving_ok(sc: SwarmScenario, leg: _Leg) -> bool:
    """The leg keeps d_safe from every moving obstacle, in time (the leg
    starts at ``leg.t0``, so the obstacles are taken from that time on)."""
    for m in sc.moving:
        if moving_clearance(leg.path, leg.speed, m.from_time(leg.t0)).distance < sc.d_safe:
            return False
    return True


def _separation_ok(sc: SwarmScenario, legs: list[list[_Leg]], i: int, new: _Leg, t: float) -> bool:
    """Certified separation of the new leg from every other vehicle's
    current leg over the rest of the flight."""
    for j in range(sc.n):
        if j == i:
            continue
        other = legs[j][-1]
        s0 = float(other.s_at(t))
        if s0 >= other.path.length:
            continue
        sep = _core.timed_separation(new.path, new.speed, other.path, other.speed, 0.0, s0)
        if sep.distance < sc.d_sep:
            return False
    return True
