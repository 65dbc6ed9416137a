"""The baseline, *curvature manipulation*, solved fairly: one PH quintic
between the fixed poses whose free parameters (the tangent magnitudes
``k0``, ``k1``, independently, and the Hermite branch) are chosen to
minimise ``objective`` subject to *both* constraints, clearance >= d_safe
and max |kappa| <= kappa_max (and, optionally, length <= a cap).

The solver, in (log k0, log k1) over ``k_range`` (multiples of the chord,
default [0.05, 12]) and all four branches:

1. a ``grid x grid`` log-spaced grid (default 64), scored by the core in one
   pass per call (length cap, end curvature, exact max curvature, then
   clearance, then the objective where feasible);
2. two finer passes, each 4 x finer over one step around the most promising
   points so far (the best feasible within 10 % of the best, and the least
   violating infeasible ones): feasible bands and islands thinner than a
   grid cell show up there;
3. window searches (9 x 9 points, recentred on every better point, shrunk
   by 3 when none is found) from the best distinct points, down to a step of
   ``tol`` (relative change of k, default 1e-3).

The best point wins. Feasible iff a feasible point is found: an island
thinner than the finest pass around no promising point can be missed. The
tests compare the solver with a brute-force grid of 300 x 300 per branch on
36 scenes (feasibility equal, objective within 1 %).
"""

from __future__ import annotations

import functools
import math
import threading
from collections.abc import Sequence
from typing import Any

import numpy as np

from .. import _core
from .. import args as v
from .._core import PHPath, PHQuintic, Pose
from ..cases import CaseInfo, Mode, classify
from ..errors import InvalidInputError
from ..geometry import Obstacle
from .chains import Objective
from .result import PlanResult, make_result
from .verify import KAPPA_RTOL, blocked_end, clear_mask, kappa_mask

__all__ = ["plan_curvature", "free_length", "DEFAULT_K_RANGE", "DEFAULT_GRID", "EFFORTS"]

DEFAULT_K_RANGE = (0.05, 12.0)
DEFAULT_GRID = 64
DEFAULT_TOL = 1e-3
# The refinement: windows of (2 half + 1)^2 points, at most
# _MAX_MOVES moves along a band (_MOVES_PER_STEP at one step size); basins
# above _DROP_ABOVE x the best stop.
_MAX_MOVES, _MOVES_PER_STEP, _DROP_ABOVE = 40, 12, 1.2
_FINE, _NEAR, _SEEDS = 4, 0.1, 6  # the finer passes: subdivision, seeding violation, seeds
#: What each ``effort`` does: finer passes, windows, window half-width.
EFFORTS = {"full": (2, 3, 4), "light": (0, 1, 1)}


class _Problem:
    """One baseline problem: the poses, constraints and objective, and a
    batch evaluator of magnitude pairs on all four branches at once."""

    def __init__(self, start: Pose, goal: Pose, obstacles: Sequence[Obstacle], kappa_max: float | None,
                 d_safe: float, objective: str, max_length: float) -> None:
        self.start, self.goal, self.obstacles = start, goal, list(obstacles)
        self.kappa_max, self.d_safe, self.objective, self.max_length = kappa_max, d_safe, objective, max_length
        self.chord = start.distance_to(goal)
        self._s = np.array([start.x, start.y, start.heading])
        self._g = np.array([goal.x, goal.y, goal.heading])

    def _scores(self, k0: np.ndarray, k1: np.ndarray, branches: np.ndarray | None, coarse: tuple[Any, ...] | None,
                row_length_caps: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The core's ``(length, kappa, clearance)`` of the candidates.
        ``coarse``: the grid's key when these are the coarse grid's
        candidates: its lengths and curvatures do not depend on the
        obstacles, so a problem without obstacles takes them from the last
        problem with obstacles on the same poses and caps (the baseline,
        then ``L_free`` of the same pair: a sweep's order), bit for bit."""
        cap = self.kappa_max * (1 + KAPPA_RTOL) if self.kappa_max is not None else None
        key = None if coarse is None else (self._s.tobytes(), self._g.tobytes(), cap, self.max_length, coarse)
        if key is not None and not self.obstacles:
            with _COARSE_LOCK:
                known = _COARSE.get(key)
            if known is not None:
                return known[0], known[1], np.full(known[0].shape, np.inf)
        length, kappa, clear = _core.pose_pair_grid_scores(
            self.start, self.goal, k0, k1, self.obstacles, kappa_cap=cap,
            length_cap=self.max_length if math.isfinite(self.max_length) else None,
            cutoff=self.d_safe, branches=branches,  # exact below d_safe: all the verdict needs
            row_length_caps=row_length_caps,
        )
        if key is not None and self.obstacles:
            length.flags.writeable = kappa.flags.writeable = False
            with _COARSE_LOCK:
                _COARSE.pop(key, None)
                _COARSE[key] = (length, kappa)
                while len(_COARSE) > _COARSE_KEPT:
                    _COARSE.pop(next(iter(_COARSE)))
        return length, kappa, clear

    def evaluate(
        self, k0: np.ndarray, k1: np.ndarray, branches: np.ndarray | None = None, violations: bool = True,
        coarse: tuple[Any, ...] | None = None, row_length_caps: np.ndarray | None = None,
    ) -> tuple[np.ndarray, np.ndarray | None]:
        """Objective values and constraint violations, each ``(4, N)``
        (branch, candidate), for magnitudes in metres: the value is inf where
        infeasible, the violation 0 where feasible and otherwise the summed
        relative excess of length, curvature and clearance (a clearance not
        computed counts 0: optimistic, it only seeds the search). The core
        scores all branches in one pass, cheap tests first (length cap, end
        curvature, exact max curvature, then clearance); the energy is
        computed only where feasible. The verdict is :mod:`.verify`'s rule.
        ``branches``: score only that branch of each candidate;
        ``violations=False`` skips them (None); ``coarse``: see
        :meth:`_scores`; ``row_length_caps`` (m, per candidate): a longer
        candidate is infeasible, its curvature and clearance not computed
        (only for ``violations=False``: its violation would be wrong)."""
        assert row_length_caps is None or not violations
        length, kappa, clear = self._scores(k0, k1, branches, coarse, row_length_caps)
        ok = (length <= self.max_length) & kappa_mask(kappa, self.kappa_max) & np.isfinite(kappa)
        if self.obstacles:
            ok &= clear_mask(clear, self.d_safe, self.chord)
        viol = self._violations(ok, length, kappa, clear) if violations else None
        if self.objective == "length":
            return np.where(ok, length, np.inf), viol
        if self.objective == "kappa":  # the least-bent clearing curve, behind an infeasible verdict
            return np.where(ok, kappa, np.inf), viol
        values = np.full(ok.shape, np.inf)
        for branch in range(4):
            idx = np.flatnonzero(ok[branch])
            if idx.size:
                n = idx.size
                b = _core.poses_batch(np.tile(self._s, (n, 1)), np.tile(self._g, (n, 1)), k0[idx], k1[idx], select=branch)
                values[branch, idx] = b.bending_energy
        return values, viol

    def _violations(self, ok: np.ndarray, length: np.ndarray, kappa: np.ndarray, clear: np.ndarray) -> np.ndarray:
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            viol = np.where(np.isfinite(length), np.maximum(length / self.max_length - 1.0, 0.0), np.inf)
            if self.kappa_max is not None:
                viol = viol + np.maximum(np.where(np.isfinite(kappa), kappa, 0.0) / self.kappa_max - 1.0, 0.0)
            if self.obstacles:
                known = np.isfinite(clear)
                short = np.maximum(self.d_safe - clear, 0.0) / max(self.d_safe, 1e-9 * self.chord) + (clear <= 0.0)
                viol = viol + np.where(known, short, 0.0)
        return np.where(ok, 0.0, np.maximum(viol, 1e-300))


#: The last coarse grids' lengths and curvatures (see ``_Problem._scores``),
#: oldest first: a few, one pair's worth per thread of a sweep.
_COARSE: dict[tuple[Any, ...], tuple[np.ndarray, np.ndarray]] = {}
_COARSE_KEPT = 4
_COARSE_LOCK = threading.Lock()


@functools.lru_cache(maxsize=64)
def _grid(k_range: tuple[float, float], grid: int) -> tuple[np.ndarray, np.ndarray, float]:
    """The grid's factors (k0, k1 as multiples of the chord, flattened,
    read-only) and its step in log k."""
    factors = np.geomspace(k_range[0], k_range[1], grid)
    f0, f1 = (a.ravel() for a in np.meshgrid(factors, factors, indexing="ij"))
    f0.flags.writeable = f1.flags.writeable = False
    return f0, f1, math.log(factors[1] / factors[0])


def _refine(problem: _Problem, starts: list[tuple[int, float, float, float]], cell: float, bounds, tol: float,
            half: int = 4):
    """A moving, zooming window search from each ``(branch, u0, u1, value)``
    (u = log k): a window of (2 ``half`` + 1)^2 points (9 x 9 by default;
    3 x 3 is a pattern search) of step ``cell`` recentred on every better
    point it finds (so it follows thin, curved feasible bands), shrunk by 3
    when it finds none, until the step is below ``tol``. Only the basins
    within 20 % of the best go on."""
    offsets = np.array([(a, b) for a in range(-half, half + 1) for b in range(-half, half + 1)], float)
    states = [[b, u0, u1, val, cell, 0, 0] for b, u0, u1, val in starts]  # ..., step, moves, moves at this step
    lo, hi = bounds
    while True:
        lowest = min(s[3] for s in states)  # basins well above the best cannot win
        if math.isfinite(lowest):
            states = [s for s in states if s[3] <= _DROP_ABOVE * lowest or s[5] == 0]
        active = [s for s in states if s[4] >= tol]
        if not active:
            break
        m = len(offsets)
        cand = np.clip(np.concatenate([np.array([s[1], s[2]]) + s[4] * offsets for s in active]), lo, hi)
        branches = np.repeat([int(s[0]) for s in active], m)
        # Shortest curve wanted: a candidate longer than its window's best
        # cannot move it, so the core skips its curvature and clearance.
        caps = np.repeat([s[3] for s in active], m) if problem.objective == "length" else None
        values = problem.evaluate(np.exp(cand[:, 0]), np.exp(cand[:, 1]), branches, violations=False,
                                  row_length_caps=caps)[0]
        for n, s in enumerate(active):
            part = values[int(s[0]), m * n : m * (n + 1)]
            j = int(np.argmin(part))
            moved = part[j] < s[3]
            if moved:
                s[1], s[2], s[3] = float(cand[m * n + j, 0]), float(cand[m * n + j, 1]), float(part[j])
            if moved and s[5] < _MAX_MOVES and s[6] < _MOVES_PER_STEP:
                s[5] += 1  # recentre on the better point (follows a band), same step
                s[6] += 1
            else:
                s[4] /= 3.0
                s[6] = 0
    winner = min(states, key=lambda s: s[3])
    return int(winner[0]), winner[1], winner[2], winner[3]


def _validate(start, goal, obstacles, kappa_max, d_safe, objective, k_range, grid, tol, max_length_ratio, mode,
              refine, explain, max_length=None, effort="full", case=None):
    s, g = v.as_pose(start, "start"), v.as_pose(goal, "goal")
    v.check_ends(s, g)
    k, d = v.check_bounds(kappa_max, d_safe)
    v.check_choice(objective, "objective", ("energy", "length"))
    v.check_choice(mode, "mode", ("paper", "chord"))
    kr = v.check_k_range(k_range)
    n = v.check_grid(grid)
    t = check_tol(tol)
    v.check_flag(refine, "refine")
    v.check_flag(explain, "explain")
    ratio = check_length_ratio(max_length_ratio)
    v.check_positive(max_length, "max_length", allow_none=True)
    v.check_choice(effort, "effort", tuple(EFFORTS))
    if case is not None and not isinstance(case, CaseInfo):
        raise TypeError(f"case must be a CaseInfo or None, got {v.describe(case)}")
    return s, g, v.as_obstacles(obstacles), k, d, kr, n, t, ratio


#: The smallest ``tol`` (relative change of k): below it float64 cannot
#: tell the steps apart.
MIN_TOL = 1e-12


def check_tol(value: Any) -> float:
    """The baseline's ``tol``: finite, ``>= MIN_TOL``."""
    t = v.check_positive(value, "tol")
    assert t is not None
    if t < MIN_TOL:
        raise InvalidInputError(f"tol must be >= {MIN_TOL:g} (a relative step of k), got {value!r}")
    return t


def check_length_ratio(value: Any) -> float | None:
    """``max_length_ratio``: None or finite and ``>= 1``."""
    ratio = v.check_positive(value, "max_length_ratio", allow_none=True)
    if ratio is not None and ratio < 1.0:
        raise InvalidInputError(f"max_length_ratio must be >= 1, got {value!r}")
    return ratio


def plan_curvature(
    start: Pose | Sequence[float],
    goal: Pose | Sequence[float],
    obstacles: Sequence[Any] = (),
    kappa_max: float | None = None,
    d_safe: float = 0.0,
    *,
    objective: Objective = "energy",
    k_range: tuple[float, float] = DEFAULT_K_RANGE,
    grid: int = DEFAULT_GRID,
    refine: bool = True,
    tol: float = DEFAULT_TOL,
    effort: str = "full",
    max_length_ratio: float | None = None,
    max_length: float | None = None,
    mode: Mode = "paper",
    case: CaseInfo | None = None,
    explain: bool = True,
) -> PlanResult:
    """The baseline (see the module docstring): the single PH quintic
    between ``start`` and ``goal`` that minimises ``objective`` (``"energy"``
    or ``"length"``) while keeping ``d_safe`` (m) from the obstacles and
    ``max |kappa| <= kappa_max`` (1/m). Feasible iff the solver finds such a
    curve. ``max_length_ratio`` caps the length at that multiple of
    :func:`free_length`; ``max_length`` (m) caps it absolutely (the smaller
    cap applies). ``refine=False`` keeps the best grid point; ``effort``:
    ``"full"`` (the solver above) or ``"light"`` (no finer passes, one
    pattern search from the best grid point: fast, not to the 1 % bound). An infeasible
    result explains itself with the least-bent clearing curve (its path is
    that curve); ``explain=False`` skips that search (faster, for sweeps)."""
    s, g, obs, kappa_max, d_safe, k_range, grid, tol, ratio = _validate(
        start, goal, obstacles, kappa_max, d_safe, objective, k_range, grid, tol, max_length_ratio, mode, refine, explain,
        max_length, effort, case,
    )
    case = case or classify(s, g, mode)
    chord = s.distance_to(g)
    stages = tuple(  # symmetric scaling k0 = k1, the paper's Figure 12
        PHPath([PHQuintic.from_poses(s, g, chord * f, chord * f)]) for f in (0.5, 1.0, 1.5, 2.0, 3.0)
    )
    cap = math.inf if max_length is None else float(v.check_positive(max_length, "max_length") or math.inf)
    if ratio is not None:
        cap = min(cap, ratio * free_length(s, g, kappa_max, k_range=k_range, grid=grid))
    blocked = blocked_end(s, g, obs, d_safe)
    if blocked is not None:
        return make_result(None, obs, kappa_max, d_safe, "curvature", case, stages=stages, reason=blocked)
    problem = _Problem(s, g, obs, kappa_max, d_safe, objective, cap)
    found = _solve(problem, k_range, grid, tol if refine else None, EFFORTS[v.check_choice(effort, "effort", tuple(EFFORTS))])
    if found is None:
        if not explain:
            reason = "no single PH quintic on the grid clears the obstacles within the bounds"
            return make_result(stages[1], obs, kappa_max, d_safe, "curvature", case, stages=stages, reason=reason)
        return _infeasible(problem, k_range, grid, stages, case, cap)
    branch, u0, u1, _ = found
    path = PHPath([PHQuintic.from_poses(s, g, math.exp(u0), math.exp(u1), select=branch)])
    return make_result(path, obs, kappa_max, d_safe, "curvature", case, stages=stages)


def _solve(problem: _Problem, k_range: tuple[float, float], grid: int, tol: float | None,
           effort: tuple[int, int, int] = EFFORTS["full"]):
    """The coarse grid, then (``tol`` given) the ``effort``'s finer passes
    around its most promising points, then window searches from the best:
    ``(branch, log k0, log k1, value)`` of the best feasible point, or None."""
    chord = problem.chord
    f0, f1, cell = _grid(k_range, grid)
    k0, k1 = chord * f0, chord * f1
    values, viol = problem.evaluate(k0, k1, violations=tol is not None, coarse=(k_range, grid))
    if tol is None or viol is None:  # the best grid point
        b, j = np.unravel_index(int(np.argmin(values)), values.shape)
        v = float(values[b, j])
        return (int(b), math.log(k0[j]), math.log(k1[j]), v) if math.isfinite(v) else None
    pts = _Points(np.repeat(np.arange(4), k0.size), np.tile(np.log(k0), 4), np.tile(np.log(k1), 4),
                  values.ravel(), viol.ravel())
    bounds = (math.log(chord * k_range[0]), math.log(chord * k_range[1]))
    step = cell
    passes, windows, half = effort
    for _ in range(passes):
        pts = pts.concat(_finer(problem, pts, step, bounds))
        step /= _FINE
    starts = pts.starts(windows, 4 * step)
    if not starts:
        return None
    best = _refine(problem, starts, step if passes else step / 2, bounds, tol, half)
    return best if math.isfinite(best[3]) else None


class _Points:
    """Evaluated candidates: branch, log k0, log k1, value, violation."""

    def __init__(self, b: np.ndarray, u0: np.ndarray, u1: np.ndarray, val: np.ndarray, viol: np.ndarray) -> None:
        self.b, self.u0, self.u1, self.val, self.viol = b, u0, u1, val, viol

    def concat(self, other: _Points) -> _Points:
        return _Points(*(np.concatenate([x, y]) for x, y in zip(self.fields(), other.fields())))

    def fields(self) -> tuple[np.ndarray, ...]:
        return self.b, self.u0, self.u1, self.val, self.viol

    def seeds(self) -> np.ndarray:
        """The most promising points: the best feasible (within 10 % of the
        best value) and the least violating infeasible ones (violation
        below :data:`_NEAR`), at most :data:`_SEEDS` of each."""
        feas = np.flatnonzero(np.isfinite(self.val))
        feas = feas[self.val[feas] <= 1.1 * self.val[feas].min()] if feas.size else feas
        feas = feas[np.argsort(self.val[feas], kind="stable")][:_SEEDS]
        near = np.flatnonzero(~np.isfinite(self.val) & (self.viol <= _NEAR))
        near = near[np.argsort(self.viol[near], kind="stable")][:_SEEDS]
        return np.concatenate([feas, near])

    def starts(self, n: int, apart: float) -> list[tuple[int, float, float, float]]:
        """The best ``n`` feasible points, then the ``n`` least violating
        infeasible ones (a window from there finds the feasible points of a
        band the grids only grazed), each at least ``apart`` from the others."""
        out: list[tuple[int, float, float, float]] = []
        for order, limit in ((np.argsort(self.val, kind="stable"), n), (np.argsort(self.viol, kind="stable"), 2 * n)):
            for k in order:
                if len(out) == limit or self.viol[k] > _NEAR:
                    break
                if all(b != self.b[k] or max(abs(a0 - self.u0[k]), abs(a1 - self.u1[k])) > apart
                       for b, a0, a1, _ in out):
                    out.append((int(self.b[k]), float(self.u0[k]), float(self.u1[k]), float(self.val[k])))
        return out


def _finer(problem: _Problem, pts: _Points, step: float, bounds) -> _Points:
    """Around each seed, a grid :data:`_FINE` times finer than ``step``
    spanning one step either way, on the seed's branch: thin feasible bands
    and islands between coarse points show up there."""
    seeds = pts.seeds()
    offs = np.arange(-_FINE, _FINE + 1) * (step / _FINE)
    d0, d1 = (a.ravel() for a in np.meshgrid(offs, offs, indexing="ij"))
    u0 = np.clip((pts.u0[seeds, None] + d0).ravel(), *bounds)
    u1 = np.clip((pts.u1[seeds, None] + d1).ravel(), *bounds)
    b = np.repeat(pts.b[seeds], len(d0))
    values, viol = problem.evaluate(np.exp(u0), np.exp(u1), b)
    assert viol is not None
    cols = np.arange(len(b))
    return _Points(b, u0, u1, values[b, cols], viol[b, cols])


def _infeasible(problem: _Problem, k_range, grid, stages, case, cap) -> PlanResult:
    """The explanation, and the path closest to flyable, when no curve is
    feasible: the least-bent clearing curve, solved like the optimum."""
    within = f"with k0, k1 in [{k_range[0]}, {k_range[1]}] x chord (any branch)"
    if math.isfinite(cap):
        within += f" and length <= {cap:.6g} m"
    args = (problem.obstacles, problem.kappa_max, problem.d_safe, "curvature", case)
    least_bent = _Problem(problem.start, problem.goal, problem.obstacles, None, problem.d_safe, "kappa", problem.max_length)
    # Twice as fine: the least-bent clearing curves often sit on thin islands.
    found = _solve(least_bent, k_range, min(2 * grid, 128), DEFAULT_TOL)
    if found is None:
        reason = f"no single PH quintic {within} keeps d_safe = {problem.d_safe} m from the obstacles"
        return make_result(stages[1], *args, stages=stages, reason=reason)
    branch, u0, u1, kappa = found
    path = PHPath([PHQuintic.from_poses(problem.start, problem.goal, math.exp(u0), math.exp(u1), select=branch)])
    reason = (f"the least-bent single PH quintic {within} that clears the obstacles (found to the solver's "
              f"tolerance) has max curvature {kappa:.4g} 1/m > kappa_max {problem.kappa_max} 1/m")
    return make_result(path, *args, stages=stages, reason=reason)


@functools.lru_cache(maxsize=4096)
def _free_length(start: Pose, goal: Pose, kappa_max: float | None, k_range: tuple[float, float], grid: int) -> float:
    r = plan_curvature(start, goal, (), kappa_max, 0.0, objective="length", k_range=k_range, grid=grid)
    return r.length if r.feasible else math.inf


def free_length(
    start: Pose | Sequence[float],
    goal: Pose | Sequence[float],
    kappa_max: float | None = None,
    *,
    k_range: tuple[float, float] = DEFAULT_K_RANGE,
    grid: int = DEFAULT_GRID,
) -> float:
    """``L_free`` (m): the length of the shortest flyable single PH quintic
    between the poses, obstacles ignored (the baseline's solver, objective
    length, no obstacles); ``inf`` if no single quintic in ``k_range`` obeys
    ``kappa_max``. The reference length of the capped definition of feasible."""
    s, g = v.as_pose(start, "start"), v.as_pose(goal, "goal")
    v.check_ends(s, g)
    k, _ = v.check_bounds(kappa_max, 0.0)
    return _free_length(s, g, k, v.check_k_range(k_range), v.check_grid(grid))
