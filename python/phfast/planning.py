"""Obstacle avoidance with PH quintics: the paper's baseline and its method.

Two methods, both returning a :class:`PlanResult` (an infeasible problem is a
result with a ``reason``, never an exception):

* ``"curvature"`` — the baseline, *curvature manipulation*: one PH quintic
  between the fixed poses whose free parameters (tangent magnitudes ``k0``,
  ``k1`` independently, and the Hermite branch) are searched for the
  lowest-energy curve that keeps ``d_safe`` from every obstacle; then the
  curvature bound is checked.
* ``"waypoint"`` — the paper's method: an intermediate pose is inserted for
  an obstacle that blocks the path, joined to its neighbours by two PH
  quintics (a G1 ``PHPath``). Its heading comes from the case table
  (section 4.2) and its position from one of three rules (``rule=``):

  - ``"paper"``: the literal section 4.1 rule, ``W = c + (r_d + d_safe)
    (cos xi, sin xi)`` with ``xi`` fixed by the side from which the path
    first meets the safety circle;
  - ``"tangent"``: ``W`` where the heading is tangent to the safety circle,
    on the side that clears (the better of the two);
  - ``"search"``: a batch search over the waypoint's angle, heading, radial
    margin and the four tangent magnitudes that minimises bending energy (or
    length, ``objective=``) subject to clearance and ``kappa_max``.

  When the first choice violates clearance or the curvature bound, the
  "iterative process" of the paper's Figure 16 adjusts the tangent
  magnitudes, the safety margin and the waypoint angle and re-checks; the
  number of rounds is reported in ``iterations``. Several obstacles get one
  waypoint each, inserted in the order the path meets them and re-checked
  against all.

All evaluation is done in batches by the Rust core (lengths, exact max
curvature, bending energy, exact clearance).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from . import _core
from ._core import PHPath, PHQuintic, Pose
from .cases import CaseInfo, Mode, classify, intermediate_heading
from .errors import InvalidInputError
from .geometry import Obstacle, as_obstacle

__all__ = ["PlanResult", "plan", "plan_curvature", "plan_waypoint", "check_path", "DEFAULT_RULE"]

Method = Literal["auto", "curvature", "waypoint", "direct"]
Rule = Literal["paper", "tangent", "search", "auto"]
Objective = Literal["energy", "length"]

#: The waypoint rule used when none is given: "auto" = the tangent rule with
#: its iterative process first (about a millisecond), the search only when that
#: finds nothing (chosen by the sweep measurement reported in the README).
DEFAULT_RULE: Rule = "auto"

# Tolerances of the feasibility checks (relative).
_CLEAR_TOL = 1e-9
_KAPPA_TOL = 1e-12


@dataclass(frozen=True)
class PlanResult:
    """The outcome of a planning call.

    ``path`` is the best path found (also when infeasible, if any path was
    built); ``feasible`` says whether it keeps ``d_safe`` from every obstacle
    and obeys ``kappa_max``; ``reason`` explains an infeasible result.
    Metrics are in metres and 1/m; ``min_clearance`` is ``inf`` without
    obstacles. ``stages`` holds intermediate paths (baseline stages, the
    iterations of the waypoint method) for figures.
    """

    path: PHPath | None
    feasible: bool
    reason: str | None
    method: str
    case: CaseInfo
    waypoints: tuple[Pose, ...] = ()
    iterations: int = 0
    length: float = math.nan
    bending_energy: float = math.nan
    max_curvature: float = math.nan
    min_clearance: float = math.nan
    stages: tuple[PHPath, ...] = field(default=(), repr=False)

    def summary(self) -> dict[str, Any]:
        """The scalar fields as a plain dict (for tables and JSON)."""
        return {
            "method": self.method,
            "feasible": self.feasible,
            "reason": self.reason,
            "case": self.case.letter + ("'" if self.case.inverted else ""),
            "waypoints": [[w.x, w.y, w.heading] for w in self.waypoints],
            "iterations": self.iterations,
            "length": self.length,
            "bending_energy": self.bending_energy,
            "max_curvature": self.max_curvature,
            "min_clearance": self.min_clearance,
        }


# ----------------------------------------------------------------------------
# Checks shared by all methods
# ----------------------------------------------------------------------------


def min_path_clearance(path: PHPath, obstacles: Sequence[Obstacle]) -> float:
    """Smallest clearance (m) of ``path`` over ``obstacles`` (inf for none)."""
    if not obstacles:
        return math.inf
    return path.min_clearance(list(obstacles))[0]


def check_path(
    path: PHPath, obstacles: Sequence[Obstacle], kappa_max: float | None, d_safe: float
) -> tuple[bool, str | None, float]:
    """Whether ``path`` keeps ``d_safe`` (m) from every obstacle and obeys
    ``kappa_max`` (1/m): ``(ok, reason, min_clearance)``."""
    clearance = min_path_clearance(path, obstacles)
    scale = max(1.0, path.length)
    # Touching (clearance 0) is a contact even when d_safe = 0.
    if clearance <= 0.0:
        return False, "the path touches or crosses an obstacle", clearance
    if clearance < d_safe - _CLEAR_TOL * scale:
        return False, f"clearance {clearance:.6g} m < d_safe {d_safe:.6g} m", clearance
    if kappa_max is not None and path.max_curvature > kappa_max * (1 + _KAPPA_TOL):
        return False, f"max curvature {path.max_curvature:.6g} 1/m > kappa_max {kappa_max:.6g} 1/m", clearance
    return True, None, clearance


def _result(
    path: PHPath | None,
    obstacles: Sequence[Obstacle],
    kappa_max: float | None,
    d_safe: float,
    method: str,
    case: CaseInfo,
    waypoints: Sequence[Pose] = (),
    iterations: int = 0,
    stages: Sequence[PHPath] = (),
    reason: str | None = None,
) -> PlanResult:
    if path is None:
        return PlanResult(None, False, reason or "no path", method, case, tuple(waypoints), iterations, stages=tuple(stages))
    ok, why, clearance = check_path(path, obstacles, kappa_max, d_safe)
    return PlanResult(
        path,
        ok,
        None if ok else (reason or why),
        method,
        case,
        tuple(waypoints),
        iterations,
        path.length,
        path.bending_energy,
        path.max_curvature,
        clearance,
        tuple(stages),
    )


# ----------------------------------------------------------------------------
# Batch evaluation of candidate chains
# ----------------------------------------------------------------------------


@dataclass
class _Scores:
    clearance: np.ndarray
    kappa: np.ndarray
    length: np.ndarray
    energy: np.ndarray | None = None


def _score_segments(
    batch: _core.QuinticBatch, obstacles: Sequence[Obstacle], d_safe: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Clearance (exact up to d_safe; beyond it a lower bound), max
    curvature and length of every curve of the batch."""
    n = len(batch)
    # 2 d_safe: the violation measure only looks below d_safe.
    cutoff = 2.0 * d_safe if d_safe > 0 else 0.0
    clear = _core.min_clearance(batch, list(obstacles), cutoff)[0] if obstacles else np.full(n, np.inf)
    return clear, batch.max_curvature, batch.length


def _feasible_mask(clear: np.ndarray, kappa: np.ndarray, kappa_max: float | None, d_safe: float, scale: float) -> np.ndarray:
    ok = (clear >= d_safe - _CLEAR_TOL * scale) & (clear > 0.0)
    if kappa_max is not None:
        ok &= kappa <= kappa_max * (1 + _KAPPA_TOL)
    return ok


def _objective_values(batch: _core.QuinticBatch, idx: np.ndarray, objective: Objective) -> np.ndarray:
    sub = batch.take(idx)
    return sub.bending_energy if objective == "energy" else sub.length


# ----------------------------------------------------------------------------
# Baseline: curvature manipulation
# ----------------------------------------------------------------------------


def plan_curvature(
    start: Pose,
    goal: Pose,
    obstacles: Sequence[Obstacle] = (),
    kappa_max: float | None = None,
    d_safe: float = 0.0,
    *,
    grid: int = 24,
    k_range: tuple[float, float] = (0.1, 6.0),
    refine: bool = True,
    mode: Mode = "paper",
) -> PlanResult:
    """The baseline: one PH quintic between the fixed poses, with ``k0``,
    ``k1`` (as multiples of the chord, log-spaced over ``k_range``, ``grid``
    values each, independently) and the four Hermite branches searched for
    the lowest-energy curve that keeps ``d_safe`` from the obstacles; among
    those, the curvature bound is then imposed. A pattern search refines the
    best grid point (``refine``)."""
    obstacles = [as_obstacle(o) for o in obstacles]
    case = classify(start, goal, mode)
    chord = start.distance_to(goal)
    if chord == 0.0:
        return _result(None, obstacles, kappa_max, d_safe, "curvature", case, reason="start and goal coincide")
    ks = chord * np.geomspace(k_range[0], k_range[1], grid)
    k0, k1 = (a.ravel() for a in np.meshgrid(ks, ks, indexing="ij"))
    n = k0.size
    starts = np.tile([start.x, start.y, start.heading], (n, 1))
    goals = np.tile([goal.x, goal.y, goal.heading], (n, 1))
    # Stages for the figure: symmetric scaling k0 = k1 (the paper's Figure 12).
    stages = tuple(
        PHPath([PHQuintic.from_poses(start, goal, chord * f, chord * f)]) for f in (0.5, 1.0, 1.5, 2.0, 3.0)
    )
    best: tuple[float, int, float, float] | None = None  # (energy, branch, k0, k1)
    best_clear_only: tuple[float, int, float, float, float] | None = None  # ignoring kappa
    scale = max(1.0, chord)
    for branch in range(4):
        batch = _core.poses_batch(starts, goals, k0, k1, select=branch)
        clear, kappa, _ = _score_segments(batch, obstacles, d_safe)
        clear_ok = _feasible_mask(clear, kappa, None, d_safe, scale)
        if not clear_ok.any():
            continue
        idx = np.flatnonzero(clear_ok)
        energy = _objective_values(batch, idx, "energy")
        j = int(np.argmin(energy))
        cand = (float(energy[j]), branch, float(k0[idx[j]]), float(k1[idx[j]]), float(kappa[idx[j]]))
        if best_clear_only is None or cand[0] < best_clear_only[0]:
            best_clear_only = cand
        full_ok = _feasible_mask(clear[idx], kappa[idx], kappa_max, d_safe, scale)
        if full_ok.any():
            e = np.where(full_ok, energy, np.inf)
            j = int(np.argmin(e))
            c2 = (float(e[j]), branch, float(k0[idx[j]]), float(k1[idx[j]]))
            if best is None or c2[0] < best[0]:
                best = c2
    if best is None:
        if best_clear_only is None:
            reason = (
                f"no single PH quintic with k0, k1 in [{k_range[0]}, {k_range[1]}] x chord "
                f"(any branch) keeps d_safe = {d_safe} m from the obstacles"
            )
            path = stages[1]
            return _result(path, obstacles, kappa_max, d_safe, "curvature", case, stages=stages, reason=reason)
        _energy, branch, a, b, kap = best_clear_only
        path = PHPath([PHQuintic.from_poses(start, goal, a, b, select=branch)])
        reason = f"the obstacle is cleared only with max curvature {kap:.4g} 1/m > kappa_max {kappa_max} 1/m"
        return _result(path, obstacles, kappa_max, d_safe, "curvature", case, stages=stages, reason=reason)
    _, branch, a, b = best
    if refine:
        a, b = _pattern_search_k(start, goal, branch, a, b, obstacles, kappa_max, d_safe, scale)
    path = PHPath([PHQuintic.from_poses(start, goal, a, b, select=branch)])
    return _result(path, obstacles, kappa_max, d_safe, "curvature", case, stages=stages)


def _pattern_search_k(
    start: Pose, goal: Pose, branch: int, a: float, b: float, obstacles, kappa_max, d_safe, scale, rounds: int = 12
) -> tuple[float, float]:
    """Shrinking log-step pattern search on (k0, k1), batch-evaluated."""
    step = 0.25
    cur = (a, b)
    cur_e = None
    for _ in range(rounds):
        offs = np.array([(i, j) for i in (-1, 0, 1) for j in (-1, 0, 1)], dtype=float) * step
        cand = np.exp(np.log(np.array(cur)) + offs)
        m = len(cand)
        batch = _core.poses_batch(
            np.tile([start.x, start.y, start.heading], (m, 1)),
            np.tile([goal.x, goal.y, goal.heading], (m, 1)),
            cand[:, 0],
            cand[:, 1],
            select=branch,
        )
        clear, kappa, _ = _score_segments(batch, obstacles, d_safe)
        ok = _feasible_mask(clear, kappa, kappa_max, d_safe, scale)
        e = np.where(ok, batch.bending_energy, np.inf)
        j = int(np.argmin(e))
        if cur_e is None:
            cur_e = e[4]
        if np.isfinite(e[j]) and e[j] < cur_e:
            cur, cur_e = (float(cand[j, 0]), float(cand[j, 1])), e[j]
        else:
            step /= 2
    return cur


# ----------------------------------------------------------------------------
# The paper's method: an intermediate pose
# ----------------------------------------------------------------------------

_SIDE_XI = {"bottom": math.pi / 2, "right": math.pi, "top": 3 * math.pi / 2, "left": 0.0}


def approach_side(angle: float) -> str:
    """The side of the obstacle (seen from its centre, angle in radians) on
    which the path first meets the safety circle."""
    a = math.degrees(angle) % 360.0
    if 45.0 <= a < 135.0:
        return "top"
    if 135.0 <= a < 225.0:
        return "left"
    if 225.0 <= a < 315.0:
        return "bottom"
    return "right"


def _travel_heading(a: Pose, b: Pose, center: tuple[float, float], xi: float) -> float:
    """Heading tangent to a circle at angle ``xi`` oriented along a -> b."""
    t1 = xi + math.pi / 2
    chord = math.atan2(b.y - a.y, b.x - a.x)
    return t1 if math.cos(t1 - chord) >= 0 else t1 - math.pi


def _waypoint_candidates(
    a: Pose, b: Pose, obstacle: Obstacle, d_safe: float, rule: Rule, mode: Mode, margin: float, xi_shift: float
) -> list[tuple[float, float, float]]:
    """Waypoint poses ``(x, y, heading)`` proposed by ``rule`` for the segment
    a -> b around ``obstacle``; ``margin`` multiplies the radial safety
    distance, ``xi_shift`` turns the waypoint around the circle."""
    (cx, cy), rd = obstacle.enclosing_circle()
    radius = rd + max(d_safe, 1e-9 * max(1.0, rd)) * margin
    seg = PHQuintic.from_poses(a, b)
    heading = intermediate_heading(a, b, mode)
    out: list[tuple[float, float, float]] = []
    if rule == "paper":
        from .geometry import Circle

        contact = seg.first_contact(Circle((cx, cy), radius))
        if contact is None:
            contact = seg.first_contact(obstacle, d_safe)
        if contact is None:
            return []
        _, (px, py) = contact
        xi = _SIDE_XI[approach_side(math.atan2(py - cy, px - cx))] + xi_shift
        h = heading if heading is not None else _travel_heading(a, b, (cx, cy), xi)
        out.append((cx + radius * math.cos(xi), cy + radius * math.sin(xi), h))
    else:  # tangent
        hs = [heading] if heading is not None else []
        if heading is None:
            chord = math.atan2(b.y - a.y, b.x - a.x)
            hs = [chord]
        for h in hs:
            for side in (+1.0, -1.0):
                # W = c + side * R * n, n the left normal of the heading: the
                # heading is tangent to the safety circle at W.
                xi = math.atan2(side * math.cos(h), -side * math.sin(h)) + xi_shift
                out.append((cx + radius * math.cos(xi), cy + radius * math.sin(xi), h))
    return out


def _chains_batch(
    a: Pose, b: Pose, wps: np.ndarray, kscale: np.ndarray
) -> tuple[_core.QuinticBatch, _core.QuinticBatch]:
    """For M waypoints ``wps`` (M, 3) and tangent scales ``kscale`` (M, 4)
    (multiples of each segment's chord for k0, k_w-, k_w+, k1), the two
    segment batches a -> W and W -> b."""
    m = len(wps)
    A = np.tile([a.x, a.y, a.heading], (m, 1))
    B = np.tile([b.x, b.y, b.heading], (m, 1))
    c1 = np.hypot(wps[:, 0] - a.x, wps[:, 1] - a.y)
    c2 = np.hypot(b.x - wps[:, 0], b.y - wps[:, 1])
    c1 = np.where(c1 > 0, c1, 1.0)
    c2 = np.where(c2 > 0, c2, 1.0)
    first = _core.poses_batch(A, wps, c1 * kscale[:, 0], c1 * kscale[:, 1])
    second = _core.poses_batch(wps, B, c2 * kscale[:, 2], c2 * kscale[:, 3])
    return first, second


def _chain_scores(
    a: Pose,
    b: Pose,
    wps: np.ndarray,
    kscale: np.ndarray,
    obstacles: Sequence[Obstacle],
    kappa_max: float | None,
    d_safe: float,
    objective: Objective,
    second_obstacles: Sequence[Obstacle] | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per candidate chain: feasible, objective value (inf if infeasible or
    degenerate) and violation measure. The first half is checked against
    ``obstacles``, the second against ``second_obstacles`` (default: the
    same): a waypoint is inserted for one obstacle at a time, and obstacles
    further along are handled by the next waypoint."""
    if second_obstacles is None:
        second_obstacles = obstacles
    m = len(wps)
    feasible = np.zeros(m, bool)
    value = np.full(m, np.inf)
    violation = np.full(m, np.inf)
    ok_w = (np.hypot(wps[:, 0] - a.x, wps[:, 1] - a.y) > 1e-9) & (np.hypot(b.x - wps[:, 0], b.y - wps[:, 1]) > 1e-9)
    if not ok_w.any():
        return feasible, value, violation
    idx = np.flatnonzero(ok_w)
    first, second = _chains_batch(a, b, wps[idx], kscale[idx])
    c1, k1, l1 = _score_segments(first, obstacles, d_safe)
    c2, k2, l2 = _score_segments(second, second_obstacles, d_safe)
    clear, kappa = np.minimum(c1, c2), np.maximum(k1, k2)
    scale = max(1.0, a.distance_to(b))
    ok = _feasible_mask(clear, kappa, kappa_max, d_safe, scale)
    viol = np.maximum(d_safe - clear, 0.0) / max(d_safe, 1e-9 * scale)
    if kappa_max is not None:
        viol = viol + np.maximum(kappa / kappa_max - 1.0, 0.0)
    violation[idx] = viol
    feasible[idx] = ok
    good = np.flatnonzero(ok)
    if good.size:
        if objective == "energy":
            val = first.take(good).bending_energy + second.take(good).bending_energy
        else:
            val = l1[good] + l2[good]
        value[idx[good]] = val
    return feasible, value, violation


def _insert_waypoint(
    a: Pose,
    b: Pose,
    obstacle: Obstacle,
    obstacles: Sequence[Obstacle],
    kappa_max: float | None,
    d_safe: float,
    rule: Rule,
    mode: Mode,
    objective: Objective,
    max_iterations: int,
) -> tuple[tuple[float, float, float, np.ndarray] | None, int, list[tuple[float, float, float, np.ndarray]]]:
    """A waypoint (x, y, heading, kscale(4)) for a -> b around ``obstacle``,
    the rounds it took, and the tried configurations (for figures)."""
    history: list[tuple[float, float, float, np.ndarray]] = []
    if rule == "search":
        wps, ks = _search_candidates(a, b, obstacle, d_safe)
        feasible, value, _ = _chain_scores(a, b, wps, ks, obstacles, kappa_max, d_safe, objective, [obstacle])
        if not feasible.any():
            return None, 1, history
        j = int(np.argmin(value))
        best = (float(wps[j, 0]), float(wps[j, 1]), float(wps[j, 2]), ks[j])
        best = _refine_waypoint(a, b, best, obstacles, kappa_max, d_safe, objective, [obstacle])
        return best, 1, [best]
    # The iterative process: magnitudes, then the safety margin, then the
    # waypoint angle, widening each round until a feasible chain appears.
    k_sets = [(1.0, 1.0, 1.0, 1.0), (0.7, 0.7, 0.7, 0.7), (1.4, 1.4, 1.4, 1.4), (1.0, 0.6, 0.6, 1.0), (1.0, 1.6, 1.6, 1.0), (0.5, 1.0, 1.0, 0.5), (2.0, 1.0, 1.0, 2.0)]
    margins = [1.0, 1.25, 1.5, 2.0, 3.0, 4.0]
    shifts = [0.0] + [s * math.radians(d) for d in (10, 20, 30, 45, 60, 90) for s in (1, -1)]
    schedule = [(margin, shift) for shift in shifts for margin in margins][:max_iterations]
    # Rounds are evaluated in growing batches (1, 8, 24, the rest): the first
    # round, in schedule order, with a feasible chain wins, and its number is
    # the iteration count. Cheap when the first round already works.
    lo = 0
    for size in (1, 8, 24, len(schedule)):
        hi = min(lo + size, len(schedule))
        if hi <= lo:
            break
        rows, ks_rows, round_of = [], [], []
        for r in range(lo, hi):
            margin, shift = schedule[r]
            for c in _waypoint_candidates(a, b, obstacle, d_safe, rule, mode, margin, shift):
                for k in k_sets:
                    rows.append(c)
                    ks_rows.append(k)
                    round_of.append(r)
        lo = hi
        if not rows:
            continue
        wps, ks, rounds = np.array(rows, float), np.array(ks_rows, float), np.array(round_of)
        feasible, value, violation = _chain_scores(a, b, wps, ks, obstacles, kappa_max, d_safe, objective, [obstacle])
        for r in range(rounds.min(), rounds.max() + 1):
            in_round = np.flatnonzero(rounds == r)
            if in_round.size == 0:
                continue
            ok = in_round[feasible[in_round]]
            if ok.size:
                j = int(ok[int(np.argmin(value[ok]))])
                history.append((float(wps[j, 0]), float(wps[j, 1]), float(wps[j, 2]), ks[j]))
                return (float(wps[j, 0]), float(wps[j, 1]), float(wps[j, 2]), ks[j]), r + 1, history
            if r < 8 or r == len(schedule) - 1:  # keep the figure readable
                jj = int(in_round[int(np.argmin(violation[in_round]))])
                history.append((float(wps[jj, 0]), float(wps[jj, 1]), float(wps[jj, 2]), ks[jj]))
    return None, len(schedule), history


def _search_candidates(a: Pose, b: Pose, obstacle: Obstacle, d_safe: float) -> tuple[np.ndarray, np.ndarray]:
    """The search rule's candidate set: waypoint angle every 15 degrees,
    both tangent headings and the table's heading, four radial margins and
    eight tangent-magnitude patterns."""
    (cx, cy), rd = obstacle.enclosing_circle()
    table = intermediate_heading(a, b, "paper")
    rows = []
    for xi in np.radians(np.arange(0, 360, 15)):
        hs = [xi + math.pi / 2, xi - math.pi / 2] + ([table] if table is not None else [])
        for f in (1.0, 1.5, 2.5, 4.0):
            # Radial margin: d_safe, then growing with the obstacle's size.
            r = rd + max(d_safe, 1e-9) * f + (f - 1.0) * 0.5 * rd
            for h in hs:
                rows.append((cx + r * math.cos(xi), cy + r * math.sin(xi), h))
    k_sets = np.array(
        [(1, 1, 1, 1), (0.7, 0.7, 0.7, 0.7), (1.4, 1.4, 1.4, 1.4), (1.0, 0.6, 0.6, 1.0),
         (2.0, 1.0, 1.0, 2.0), (2.5, 1.5, 1.5, 2.5), (1.5, 2.0, 2.0, 1.5), (3.0, 3.0, 3.0, 3.0)],
        dtype=float,
    )
    wps = np.repeat(np.array(rows), len(k_sets), axis=0)
    ks = np.tile(k_sets, (len(rows), 1))
    return wps, ks


def _refine_waypoint(a, b, best, obstacles, kappa_max, d_safe, objective, second_obstacles=None, rounds: int = 10):
    """Coordinate pattern search on (x, y, heading, 4 magnitudes) of a
    feasible waypoint, batch-evaluated, keeping feasibility."""
    x = np.array([best[0], best[1], best[2], *np.log(best[3])], dtype=float)
    scale = max(1.0, a.distance_to(b))
    steps = np.array([0.05 * scale, 0.05 * scale, math.radians(5), 0.2, 0.2, 0.2, 0.2])

    def value(xs: np.ndarray) -> np.ndarray:
        return _chain_scores(a, b, xs[:, :3], np.exp(xs[:, 3:]), obstacles, kappa_max, d_safe, objective, second_obstacles)[1]

    cur = value(x[None, :])[0]
    for _ in range(rounds):
        cands = [x]
        for d in range(len(x)):
            for s in (-1, 1):
                y = x.copy()
                y[d] += s * steps[d]
                cands.append(y)
        cand_arr = np.array(cands)
        vals = value(cand_arr)
        j = int(np.argmin(vals))
        if vals[j] < cur:
            x, cur = cand_arr[j], vals[j]
        else:
            steps /= 2
    return (float(x[0]), float(x[1]), float(x[2]), np.exp(x[3:]))


def plan_waypoint(
    start: Pose,
    goal: Pose,
    obstacles: Sequence[Obstacle] = (),
    kappa_max: float | None = None,
    d_safe: float = 0.0,
    *,
    rule: Rule | None = None,
    mode: Mode = "paper",
    objective: Objective = "energy",
    max_iterations: int = 200,
    max_waypoints: int | None = None,
) -> PlanResult:
    """The paper's method (see the module docstring): one intermediate pose
    per blocking obstacle, two PH quintics around each."""
    rule = rule or DEFAULT_RULE
    if rule not in ("paper", "tangent", "search", "auto"):
        raise InvalidInputError(f"rule must be 'paper', 'tangent', 'search' or 'auto', got {rule!r}")
    if objective not in ("energy", "length"):
        raise InvalidInputError(f"objective must be 'energy' or 'length', got {objective!r}")
    if mode not in ("paper", "chord"):
        raise InvalidInputError(f"mode must be 'paper' or 'chord', got {mode!r}")
    if rule == "auto":
        first = plan_waypoint(start, goal, obstacles, kappa_max, d_safe, rule="tangent", mode=mode,
                              objective=objective, max_iterations=max_iterations, max_waypoints=max_waypoints)
        if first.feasible:
            return first
        second = plan_waypoint(start, goal, obstacles, kappa_max, d_safe, rule="search", mode=mode,
                               objective=objective, max_iterations=max_iterations, max_waypoints=max_waypoints)
        if second.feasible:
            return PlanResult(**{**second.__dict__, "iterations": first.iterations + second.iterations})
        return first
    obstacles = [as_obstacle(o) for o in obstacles]
    case = classify(start, goal, mode)
    poses: list[Pose] = [start, goal]
    kscales: list[tuple[float, float]] = [(1.0, 1.0)]  # per segment (k_start, k_end) x chord
    waypoints: list[Pose] = []
    iterations = 0
    stages: list[PHPath] = []
    limit = max_waypoints if max_waypoints is not None else max(1, 2 * len(obstacles))
    handled: set[tuple[Any, ...]] = set()
    while True:
        path = _join(poses, kscales)
        stages.append(path)
        ok, _, _ = check_path(path, obstacles, kappa_max, d_safe)
        if ok or len(waypoints) >= limit:
            break
        # The first obstacle the path meets (within d_safe), and its segment.
        hit = _first_violation(path, obstacles, d_safe)
        if hit is None:
            # Clearance holds but the curvature bound does not: tune magnitudes.
            kscales, it = _tune_magnitudes(poses, kscales, obstacles, kappa_max, d_safe)
            iterations += it
            path = _join(poses, kscales)
            stages.append(path)
            if check_path(path, obstacles, kappa_max, d_safe)[0] or not obstacles:
                break
            # Still too curved (e.g. a turn-around at the goal): a searched
            # waypoint around the nearest obstacle gives the shape freedom a
            # single quintic lacks; its segment is the most curved one.
            seg = int(np.argmax([q.max_curvature for q in path.segments]))
            obs_index = int(path.min_clearance(list(obstacles))[1])
            if (seg, obs_index, "kappa") in handled:
                break
            handled.add((seg, obs_index, "kappa"))
            a, b = poses[seg], poses[seg + 1]
            wp, it, _ = _insert_waypoint(
                a, b, obstacles[obs_index], obstacles, kappa_max, d_safe, "search", mode, objective, max_iterations
            )
            iterations += it
            if wp is None:
                break
            w = Pose(wp[0], wp[1], wp[2])
            poses.insert(seg + 1, w)
            kscales[seg : seg + 1] = [(wp[3][0], wp[3][1]), (wp[3][2], wp[3][3])]
            waypoints.append(w)
            continue
        seg, obs_index = hit
        if (seg, obs_index) in handled:
            break
        handled.add((seg, obs_index))
        a, b = poses[seg], poses[seg + 1]
        wp, it, hist = _insert_waypoint(
            a, b, obstacles[obs_index], obstacles, kappa_max, d_safe, rule, mode, objective, max_iterations
        )
        iterations += it
        for h in hist:
            stages.append(_join([a, Pose(h[0], h[1], h[2]), b], [(h[3][0], h[3][1]), (h[3][2], h[3][3])]))
        if wp is None:
            # Keep the least-bad attempt, if any, so the result shows it.
            if hist:
                h = hist[-1]
                poses.insert(seg + 1, Pose(h[0], h[1], h[2]))
                kscales[seg : seg + 1] = [(h[3][0], h[3][1]), (h[3][2], h[3][3])]
                waypoints.append(poses[seg + 1])
            path = _join(poses, kscales)
            reason = f"no intermediate pose found around obstacle {obs_index} ({rule} rule, {it} rounds)"
            return _result(path, obstacles, kappa_max, d_safe, "waypoint", case, waypoints, iterations, stages, reason)
        w = Pose(wp[0], wp[1], wp[2])
        poses.insert(seg + 1, w)
        kscales[seg : seg + 1] = [(wp[3][0], wp[3][1]), (wp[3][2], wp[3][3])]
        waypoints.append(w)
    path = _join(poses, kscales)
    return _result(path, obstacles, kappa_max, d_safe, "waypoint", case, waypoints, iterations, stages)


def _join(poses: Sequence[Pose], kscales: Sequence[tuple[float, float]]) -> PHPath:
    segs = []
    for (a, b), (s0, s1) in zip(zip(poses, poses[1:]), kscales):
        chord = a.distance_to(b)
        segs.append(PHQuintic.from_poses(a, b, chord * s0, chord * s1))
    return PHPath(segs)


def _first_violation(path: PHPath, obstacles: Sequence[Obstacle], d_safe: float) -> tuple[int, int] | None:
    """(segment, obstacle index) of the first place where the path comes
    within ``d_safe`` of an obstacle, or None."""
    best: tuple[float, int, int] | None = None
    margin = max(d_safe * (1 - 1e-9), 0.0)
    for j, o in enumerate(obstacles):
        c = path.first_contact(o, margin)
        if c is not None and (best is None or c[2] < best[0]):
            best = (c[2], c[0], j)
    return None if best is None else (best[1], best[2])


def _tune_magnitudes(poses, kscales, obstacles, kappa_max, d_safe):
    """Imposes ``kappa_max`` by scaling every segment's tangent magnitudes
    (a batch over common factors); returns the best scales and rounds."""
    factors = np.geomspace(0.3, 4.0, 40)
    best = (math.inf, kscales)
    for f in factors:
        ks = [(s0 * f, s1 * f) for s0, s1 in kscales]
        path = _join(poses, ks)
        ok, _, _ = check_path(path, obstacles, kappa_max, d_safe)
        if ok and path.bending_energy < best[0]:
            best = (path.bending_energy, ks)
    return best[1], len(factors)


# ----------------------------------------------------------------------------
# The front door
# ----------------------------------------------------------------------------


def _check_args(start: Any, goal: Any, kappa_max: Any, d_safe: Any) -> tuple[Pose, Pose, float | None, float]:
    def pose(p: Any, name: str) -> Pose:
        if isinstance(p, Pose):
            return p
        if isinstance(p, (str, bytes)) or not hasattr(p, "__len__") or len(p) != 3:
            raise TypeError(f"{name} must be a Pose or (x, y, heading), got {p!r}")
        return Pose(*p)

    s, g = pose(start, "start"), pose(goal, "goal")
    if s.distance_to(g) == 0.0:
        raise InvalidInputError(f"start and goal positions coincide: {s.position}")
    if kappa_max is not None:
        if isinstance(kappa_max, bool) or not isinstance(kappa_max, (int, float, np.integer, np.floating)):
            raise TypeError(f"kappa_max must be a positive number or None, got {kappa_max!r}")
        kappa_max = float(kappa_max)
        if not (kappa_max > 0 and math.isfinite(kappa_max)):
            raise InvalidInputError(f"kappa_max must be finite and > 0, got {kappa_max}")
    if isinstance(d_safe, bool) or not isinstance(d_safe, (int, float, np.integer, np.floating)):
        raise TypeError(f"d_safe must be a number >= 0, got {d_safe!r}")
    d_safe = float(d_safe)
    if not (d_safe >= 0 and math.isfinite(d_safe)):
        raise InvalidInputError(f"d_safe must be finite and >= 0, got {d_safe}")
    return s, g, kappa_max, d_safe


_OPTION_CHOICES = {
    "rule": ("paper", "tangent", "search", "auto"),
    "mode": ("paper", "chord"),
    "objective": ("energy", "length"),
}


def _check_options(method: Any, options: dict[str, Any]) -> None:
    """Validates ``method`` and the options up front, whatever method runs."""
    if method not in ("auto", "direct", "curvature", "waypoint"):
        raise InvalidInputError(f"method must be 'auto', 'direct', 'curvature' or 'waypoint', got {method!r}")
    allowed = set(_OPTION_CHOICES) | {"max_iterations", "max_waypoints", "grid", "k_range", "refine"}
    for key, value in options.items():
        if key not in allowed:
            raise TypeError(f"plan() got an unexpected option {key!r}")
        choices = _OPTION_CHOICES.get(key)
        if choices is not None and value is not None and value not in choices:
            raise InvalidInputError(f"{key} must be one of {choices}, got {value!r}")


def plan(
    start: Pose | Sequence[float],
    goal: Pose | Sequence[float],
    obstacles: Sequence[Any] = (),
    kappa_max: float | None = None,
    d_safe: float = 0.0,
    method: Method = "auto",
    **options: Any,
) -> PlanResult:
    """Plans a PH path from ``start`` to ``goal`` (poses in metres and
    radians) around ``obstacles``, keeping ``d_safe`` metres from them and
    the curvature at most ``kappa_max`` (1/m, None for no bound).

    ``method``: ``"direct"`` (the plain PH quintic), ``"curvature"`` (the
    baseline), ``"waypoint"`` (the paper's method; ``rule=``, ``mode=``,
    ``objective=`` are passed on) or ``"auto"``: the plain quintic if it is
    feasible, else the shorter feasible result of the two methods (ties: the
    lower bending energy; the waypoint method's result when neither is
    feasible). Shortest, not least energy: the baseline's least-energy
    curve is often a wide loop many times the chord long, which bends
    little but is no sensible path."""
    s, g, kappa_max, d_safe = _check_args(start, goal, kappa_max, d_safe)
    _check_options(method, options)
    try:
        obs = [as_obstacle(o) for o in obstacles]
    except TypeError as e:
        raise TypeError(f"obstacles: {e}") from None
    mode = options.get("mode", "paper")
    if method == "direct":
        path = PHPath([PHQuintic.from_poses(s, g)])
        return _result(path, obs, kappa_max, d_safe, "direct", classify(s, g, mode))
    if method == "curvature":
        return plan_curvature(s, g, obs, kappa_max, d_safe, **{k: v for k, v in options.items() if k in ("grid", "k_range", "refine", "mode")})
    wp_options = {k: v for k, v in options.items() if k in ("rule", "mode", "objective", "max_iterations", "max_waypoints")}
    if method == "waypoint":
        return plan_waypoint(s, g, obs, kappa_max, d_safe, **wp_options)
    direct = _result(PHPath([PHQuintic.from_poses(s, g)]), obs, kappa_max, d_safe, "direct", classify(s, g, mode))
    if direct.feasible:
        return direct
    base = plan_curvature(s, g, obs, kappa_max, d_safe, mode=mode)
    wp = plan_waypoint(s, g, obs, kappa_max, d_safe, **wp_options)
    feasible = [r for r in (base, wp) if r.feasible]
    if feasible:
        return min(feasible, key=lambda r: (r.length, r.bending_energy))
    return wp
