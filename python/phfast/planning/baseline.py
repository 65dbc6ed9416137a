"""The baseline, *curvature manipulation*, solved fairly: one PH quintic
between the fixed poses whose free parameters (the tangent magnitudes
``k0``, ``k1``, independently, and the Hermite branch) are chosen to
minimise ``objective`` subject to *both* constraints, clearance >= d_safe
and max |kappa| <= kappa_max (and, optionally, length <= a cap).

The solver: a log-spaced grid of ``grid x grid`` magnitudes over ``k_range``
(multiples of the chord, default [0.05, 12]) on each of the four branches;
curvature first, clearance only where the bound holds; every feasible basin
(each local minimum of the objective over the grid's feasible cells, 8
neighbours, per branch) refined by a pattern search in (log k0, log k1)
that keeps both constraints, down to a step of ``tol`` (relative change of
k); the best refined point wins. A tiny feasible island narrower than a grid
cell can be missed; the tests compare the solver with a brute-force grid of
300 x 300 per branch on 24 scenes (feasibility equal, objective within 1 %).
"""

from __future__ import annotations

import functools
import math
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

__all__ = ["plan_curvature", "free_length", "DEFAULT_K_RANGE", "DEFAULT_GRID"]

DEFAULT_K_RANGE = (0.05, 12.0)
DEFAULT_GRID = 48
DEFAULT_TOL = 1e-4
_MAX_BASINS = 8
# After this many rounds of refinement, basins whose value exceeds the best's
# by this factor are dropped (a refinement moves within about a grid cell).
_KEEP_ALL_ROUNDS, _DROP_ABOVE = 3, 1.2
_DIRECTIONS = np.array([(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)], float)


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

    def evaluate(self, k0: np.ndarray, k1: np.ndarray, branches: np.ndarray | None = None) -> np.ndarray:
        """Objective values ``(4, N)`` (branch, candidate; inf where
        infeasible) for magnitudes in metres. The core scores all branches
        in one pass, cheap tests first (length cap, end curvature, exact max
        curvature, then clearance); the energy is computed only where
        feasible. The verdict is :mod:`.verify`'s rule. ``branches``: score
        only that branch of each candidate (the others are inf)."""
        cap = self.kappa_max * (1 + KAPPA_RTOL) if self.kappa_max is not None else None
        length, kappa, clear = _core.pose_pair_grid_scores(
            self.start, self.goal, k0, k1, self.obstacles, kappa_cap=cap,
            length_cap=self.max_length if math.isfinite(self.max_length) else None,
            cutoff=self.d_safe, branches=branches,  # exact below d_safe: all the verdict needs
        )
        ok = (length <= self.max_length) & kappa_mask(kappa, self.kappa_max) & np.isfinite(kappa)
        if self.obstacles:
            ok &= clear_mask(clear, self.d_safe, self.chord)
        if self.objective == "length":
            return np.where(ok, length, np.inf)
        if self.objective == "kappa":  # the least-bent clearing curve, behind an infeasible verdict
            return np.where(ok, kappa, np.inf)
        values = np.full(ok.shape, np.inf)
        for branch in range(4):
            idx = np.flatnonzero(ok[branch])
            if idx.size:
                n = idx.size
                b = _core.poses_batch(np.tile(self._s, (n, 1)), np.tile(self._g, (n, 1)), k0[idx], k1[idx], select=branch)
                values[branch, idx] = b.bending_energy
        return values


def _local_minima(values: np.ndarray) -> np.ndarray:
    """Indices (branch, i, j) of the finite cells no larger than any of
    their 8 neighbours, per branch; best first."""
    padded = np.pad(values, ((0, 0), (1, 1), (1, 1)), constant_values=np.inf)
    g = values.shape[1]
    is_min = np.isfinite(values)
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            if di or dj:
                is_min &= values <= padded[:, 1 + di : 1 + di + g, 1 + dj : 1 + dj + g]
    cells = np.argwhere(is_min)
    order = np.argsort(values[is_min], kind="stable")
    return cells[order]


def _refine(problem: _Problem, starts: list[tuple[int, float, float, float]], step: float, bounds, tol: float):
    """Pattern search from each ``(branch, u0, u1, value)`` (u = log k) in
    8 directions, halving the step on failure until it is below ``tol``;
    after three rounds only the basins within 20 % of the best go on."""
    states = [[b, u0, u1, val, step] for b, u0, u1, val in starts]
    lo, hi = bounds
    rounds = 0
    while True:
        rounds += 1
        if rounds > _KEEP_ALL_ROUNDS:  # basins well above the best cannot win: stop refining them
            best = min(s[3] for s in states)
            states = [s for s in states if s[3] <= _DROP_ABOVE * best]
        active = [s for s in states if s[4] >= tol]
        if not active:
            break
        cand = np.clip(np.concatenate([np.array([s[1], s[2]]) + s[4] * _DIRECTIONS for s in active]), lo, hi)
        branches = np.repeat([int(s[0]) for s in active], len(_DIRECTIONS))
        values = problem.evaluate(np.exp(cand[:, 0]), np.exp(cand[:, 1]), branches)
        for n, s in enumerate(active):
            part = values[int(s[0]), 8 * n : 8 * n + 8]
            j = int(np.argmin(part))
            if part[j] < s[3]:
                s[1], s[2], s[3] = float(cand[8 * n + j, 0]), float(cand[8 * n + j, 1]), float(part[j])
            else:
                s[4] /= 2.0
    best = min(states, key=lambda s: s[3])
    return int(best[0]), best[1], best[2], best[3]


def _validate(start, goal, obstacles, kappa_max, d_safe, objective, k_range, grid, tol, max_length_ratio, mode):
    s, g = v.as_pose(start, "start"), v.as_pose(goal, "goal")
    if s.distance_to(g) == 0.0:
        raise InvalidInputError(f"start and goal positions coincide: {s.position}")
    k, d = v.check_bounds(kappa_max, d_safe)
    v.check_choice(objective, "objective", ("energy", "length"))
    v.check_choice(mode, "mode", ("paper", "chord"))
    kr = v.check_k_range(k_range)
    n = v.check_count(grid, "grid", 2)
    if n is not None and n > 2000:
        raise InvalidInputError(f"grid must be <= 2000 (4 x grid^2 curves), got {grid!r}")
    t = v.check_positive(tol, "tol")
    ratio = v.check_positive(max_length_ratio, "max_length_ratio", allow_none=True)
    if ratio is not None and ratio < 1.0:
        raise InvalidInputError(f"max_length_ratio must be >= 1, got {max_length_ratio!r}")
    return s, g, v.as_obstacles(obstacles), k, d, kr, n, t, ratio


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
    cap applies). ``refine=False`` keeps the best grid point. An infeasible
    result explains itself with the least-bent clearing curve (its path is
    that curve); ``explain=False`` skips that search (faster, for sweeps)."""
    s, g, obs, kappa_max, d_safe, k_range, grid, tol, ratio = _validate(
        start, goal, obstacles, kappa_max, d_safe, objective, k_range, grid, tol, max_length_ratio, mode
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
    found = _solve(problem, k_range, grid, tol if refine else None)
    if found is None:
        if not explain:
            reason = "no single PH quintic on the grid clears the obstacles within the bounds"
            return make_result(stages[1], obs, kappa_max, d_safe, "curvature", case, stages=stages, reason=reason)
        return _infeasible(problem, k_range, grid, stages, case, cap)
    branch, u0, u1, _ = found
    path = PHPath([PHQuintic.from_poses(s, g, math.exp(u0), math.exp(u1), select=branch)])
    return make_result(path, obs, kappa_max, d_safe, "curvature", case, stages=stages)


def _solve(problem: _Problem, k_range: tuple[float, float], grid: int, tol: float | None):
    """The grid, its feasible basins, each refined (``tol`` None: not):
    ``(branch, log k0, log k1, value)`` of the best, or None."""
    chord = problem.chord
    factors = np.geomspace(k_range[0], k_range[1], grid)
    k0, k1 = (chord * a.ravel() for a in np.meshgrid(factors, factors, indexing="ij"))
    values = problem.evaluate(k0, k1).reshape(4, grid, grid)
    minima = _local_minima(values)
    if len(minima) == 0:
        return None
    starts = [(int(b), math.log(k0[i * grid + j]), math.log(k1[i * grid + j]), float(values[b, i, j]))
              for b, i, j in minima[:_MAX_BASINS]]
    if tol is None:
        return starts[0]
    step = math.log(factors[1] / factors[0])
    bounds = (math.log(chord * k_range[0]), math.log(chord * k_range[1]))
    return _refine(problem, starts, step / 2, bounds, tol)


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
    reason = (f"every single PH quintic {within} that clears the obstacles has max curvature >= {kappa:.4g} 1/m "
              f"> kappa_max {problem.kappa_max} 1/m")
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
    k, _ = v.check_bounds(kappa_max, 0.0)
    return _free_length(s, g, k, v.check_k_range(k_range), int(v.check_count(grid, "grid", 2) or DEFAULT_GRID))
