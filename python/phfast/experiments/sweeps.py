"""Sweeps over heading pairs: every (start heading, goal heading) of a grid
planned by each method, feasibility under both definitions
(:mod:`.methods`), lengths, energies and the case of every pair."""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import args as v
from ..cases import SAFE_CASES
from ..errors import InvalidInputError
from ..planning.api import _CURVATURE_OPTIONS, _WAYPOINT_OPTIONS, check_options
from ..planning import free_length, plan_curvature, plan_waypoint
from .cluster import abort_pool, check_where, process_pool, task_map
from .methods import CAP_RATIO
from .scenes import Scenario

__all__ = ["SWEEP_METHODS", "PAPER_METHOD", "SweepResult", "sweep", "band_mask", "PAPER_BAND", "process_pool", "abort_pool"]

Progress = Callable[[int, int], None]

#: The methods of a sweep: label -> planner arguments. The baseline is
#: solved for the *shortest* feasible curve: feasibility at any length does
#: not depend on the objective, and the shortest decides the capped one.
#: The waypoint methods join with G1, as the paper's do (the paper's claims
#: are about G1 paths); G2 over the same pairs is the continuity study's.
SWEEP_METHODS: dict[str, dict[str, Any]] = {
    "baseline": {"method": "curvature", "objective": "length", "tol": 1e-2, "explain": False},
    "paper rule": {"method": "waypoint", "rule": "paper", "continuity": "G1"},
    "waypoint, auto rule": {"method": "waypoint", "rule": "auto", "continuity": "G1"},
}

#: A derived column: the paper's procedure, curvature manipulation for the
#: safe cases and its literal waypoint rule for the unsafe ones.
PAPER_METHOD = "paper's procedure"

#: The paper's band of baseline success on the first quadrant (degrees).
PAPER_BAND = ((40.0, 60.0), (30.0, 55.0))


@dataclass
class SweepResult:
    """Outcome of every (start heading, goal heading) pair, per method:
    arrays of shape ``(len(start_deg), len(goal_deg))``. Lengths in m,
    energies in 1/m, NaN where a method returned no path."""

    start_deg: np.ndarray
    goal_deg: np.ndarray
    feasible: dict[str, np.ndarray]
    energy: dict[str, np.ndarray]
    length: dict[str, np.ndarray]
    case: np.ndarray
    l_free: np.ndarray
    seconds: float = 0.0

    def capped(self, method: str) -> np.ndarray:
        """Feasible with length <= CAP_RATIO x L_free."""
        with np.errstate(invalid="ignore"):
            return self.feasible[method] & (self.length[method] <= CAP_RATIO * self.l_free * (1 + 1e-9))

    def ok(self, method: str, definition: str) -> np.ndarray:
        """Feasible under ``definition``: ``"any"`` or ``"capped"``."""
        return self.feasible[method] if definition == "any" else self.capped(method)

    def with_paper_method(self) -> SweepResult:
        """This result with the derived :data:`PAPER_METHOD` column (needs
        the ``baseline`` and ``paper rule`` columns)."""
        safe = np.isin(np.char.rstrip(self.case, "'"), list(SAFE_CASES))
        out = SweepResult(self.start_deg, self.goal_deg, dict(self.feasible), dict(self.energy), dict(self.length),
                          self.case, self.l_free, self.seconds)
        for d in (out.feasible, out.energy, out.length):
            d[PAPER_METHOD] = np.where(safe, d["baseline"], d["paper rule"])
        return out

    def summary(self) -> list[dict[str, Any]]:
        """Per method and definition: pairs, feasible count and fraction,
        mean and worst length and energy over the feasible pairs."""
        rows = []
        for m in self.feasible:
            for definition in ("any", "capped"):
                ok = self.ok(m, definition)
                e, ln = self.energy[m][ok], self.length[m][ok]
                rows.append(
                    {
                        "method": m,
                        "feasible if": "any length" if definition == "any" else f"L <= {CAP_RATIO} L_free",
                        "pairs": int(ok.size),
                        "feasible": int(ok.sum()),
                        "feasible_fraction": float(ok.mean()) if ok.size else math.nan,
                        "mean_length_m": float(ln.mean()) if ln.size else math.nan,
                        "worst_length_m": float(ln.max()) if ln.size else math.nan,
                        "mean_energy_per_m": float(e.mean()) if e.size else math.nan,
                        "worst_energy_per_m": float(e.max()) if e.size else math.nan,
                    }
                )
        return rows


def check_band(band: Any) -> tuple[tuple[float, float], tuple[float, float]]:
    """``((start lo, start hi), (goal lo, goal hi))`` in degrees."""
    if isinstance(band, (str, bytes)) or not isinstance(band, Sequence) or len(band) != 2:
        raise TypeError(f"band must be ((start lo, start hi), (goal lo, goal hi)) degrees, got {v.describe(band)}")
    s0, s1 = v.as_point(band[0], "band[0]", limit=math.inf, unit="deg")
    g0, g1 = v.as_point(band[1], "band[1]", limit=math.inf, unit="deg")
    return (s0, s1), (g0, g1)


def band_mask(res: SweepResult, band: tuple[tuple[float, float], tuple[float, float]] = PAPER_BAND) -> np.ndarray:
    """Which pairs lie inside the paper's band (start and goal headings)."""
    if not isinstance(res, SweepResult):
        raise TypeError(f"res must be a SweepResult, got {v.describe(res)}")
    (s0, s1), (g0, g1) = check_band(band)
    s, g = np.meshgrid(res.start_deg, res.goal_deg, indexing="ij")
    return (s >= s0) & (s <= s1) & (g >= g0) & (g <= g1)


def _plan_pair(sc: Scenario, sd: float, gd: float, methods: dict[str, dict[str, Any]]):
    s2 = sc.with_headings(sd, gd)
    out = {}
    case = ""
    for label, args in methods.items():
        args = dict(args)
        method = args.pop("method")
        planner = plan_curvature if method == "curvature" else plan_waypoint
        r = planner(s2.start, s2.goal, s2.obstacles, s2.kappa_max, s2.d_safe, **args)
        out[label] = (r.feasible, r.length, r.bending_energy)
        case = r.case.letter + ("'" if r.case.inverted else "")
    return out, case, free_length(s2.start, s2.goal, s2.kappa_max)


def _plan_row(sc: Scenario, sd: float, gdeg: np.ndarray, methods: dict[str, dict[str, Any]]):
    """One start heading against every goal heading (a worker's task)."""
    return [_plan_pair(sc, sd, gd, methods) for gd in gdeg]


def check_methods(methods: Any, kinds: Sequence[str]) -> dict[str, dict[str, Any]]:
    """``methods``: label -> planner arguments (``method`` one of ``kinds``
    and valid options for it), checked before anything runs."""
    if not isinstance(methods, Mapping) or not methods:
        raise TypeError(f"methods must be a non-empty dict of label -> planner arguments, got {v.describe(methods)}")
    out: dict[str, dict[str, Any]] = {}
    for label, opts in methods.items():
        if not isinstance(opts, Mapping):
            raise TypeError(f"methods[{label!r}] must be a dict of planner arguments, got {v.describe(opts)}")
        if opts.get("method") not in kinds:
            raise InvalidInputError(f"methods[{label!r}]: method must be one of {tuple(kinds)}, got {opts.get('method')!r}")
        rest = {k: val for k, val in opts.items() if k != "method"}
        allowed = ("continuity",) + {"curvature": _CURVATURE_OPTIONS, "waypoint": _WAYPOINT_OPTIONS}.get(
            opts["method"], _CURVATURE_OPTIONS + _WAYPOINT_OPTIONS
        )
        for k in rest:
            if k not in allowed:
                raise TypeError(f"methods[{label!r}]: {k!r} is not an option of the {opts['method']} method")
        try:
            check_options(rest)
        except (InvalidInputError, TypeError) as e:
            raise type(e)(f"methods[{label!r}]: {e}") from None
        out[str(label)] = dict(opts)
    return out


def sweep(
    sc: Scenario,
    start_deg: Sequence[float] | np.ndarray,
    goal_deg: Sequence[float] | np.ndarray,
    methods: dict[str, dict[str, Any]] | None = None,
    progress: Progress | None = None,
    workers: int = 2,
    executor: Executor | None = None,
) -> SweepResult:
    """Plans ``sc`` for every pair of start and goal headings (degrees)
    with each of ``methods`` (default :data:`SWEEP_METHODS`; each a
    ``"curvature"`` or ``"waypoint"`` method with its options).

    Rows (one start heading each) run on ``executor`` if given (any
    ``concurrent.futures.Executor``), else on ``workers`` processes (spawned:
    the planners are partly Python, so threads would share one core), or in
    this process for ``workers=1``. Results do not depend on how they run."""
    if not isinstance(sc, Scenario):
        raise TypeError(f"sc must be an experiments.Scenario, got {v.describe(sc)}")
    methods = check_methods(methods if methods is not None else SWEEP_METHODS, ("curvature", "waypoint"))
    sdeg = v.as_real_array(start_deg, "start_deg", (None,), min_len=1, max_len=v.MAX_PAIRS)
    gdeg = v.as_real_array(goal_deg, "goal_deg", (None,), min_len=1, max_len=v.MAX_PAIRS)
    v.check_size(len(sdeg) * len(gdeg), "start_deg x goal_deg", v.MAX_PAIRS, "heading pairs")
    v.check_callable(progress, "progress")
    workers = check_where(workers, executor)
    shape = (len(sdeg), len(gdeg))
    feas = {m: np.zeros(shape, bool) for m in methods}
    energy = {m: np.full(shape, np.nan) for m in methods}
    length = {m: np.full(shape, np.nan) for m in methods}
    case = np.empty(shape, dtype="<U2")
    l_free = np.full(shape, np.inf)
    t0 = time.perf_counter()
    with task_map(workers, executor, len(sdeg)) as run:
        rows = run(_plan_row, *zip(*[(sc, s, gdeg, methods) for s in sdeg]))
        for i, row in enumerate(rows):
            for j, (res, c, lf) in enumerate(row):
                for m, (ok, ln, en) in res.items():
                    feas[m][i, j], length[m][i, j], energy[m][i, j] = ok, ln, en
                case[i, j], l_free[i, j] = c, lf
            if progress:
                progress((i + 1) * shape[1], shape[0] * shape[1])
    return SweepResult(sdeg, gdeg, feas, energy, length, case, l_free, time.perf_counter() - t0)
