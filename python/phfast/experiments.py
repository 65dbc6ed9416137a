"""The paper's experiment, its claims measured, and heading sweeps.

The paper (section 5) plans from (14, 6, 60 deg) to (17, 40, 60 deg) — case g
— around a rectangular obstacle whose size and place it does not give.
phfast puts an 8 m x 3 m rectangle across the straight path, centred on the
chord's midpoint (15.5, 23), where the unmodified PH path passes; it uses
kappa_max = 0.2 1/m (a 5 m turn radius) and d_safe = 1 m (neither is given
in the paper either), and also runs other placements and sizes.

The claims measured (not assumed):
1. the baseline gives an unacceptable bending energy or an unflyable path;
2. the proposed path obeys the curvature bound with much lower bending
   energy and a near-optimal length;
3. the baseline fails outside a narrow band of first-quadrant headings
   (start 40-60 deg, goal 30-55 deg), while the proposed method works for
   all angles.
"""

from __future__ import annotations

import csv
import math
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path as FsPath
from typing import Any, cast

import numpy as np

from ._core import PHPath, PHQuintic, Pose
from .geometry import Circle, Obstacle, Polygon, Rectangle
from .planning import Method, PlanResult, plan, plan_curvature, plan_waypoint

__all__ = [
    "Scenario",
    "paper_scenario",
    "placements",
    "run_methods",
    "method_table",
    "SweepResult",
    "sweep",
    "run_paper",
]

Progress = Callable[[int, int], None]


@dataclass(frozen=True)
class Scenario:
    """A single-vehicle planning problem (metres, radians, 1/m)."""

    start: Pose
    goal: Pose
    obstacles: tuple[Obstacle, ...] = ()
    kappa_max: float | None = None
    d_safe: float = 0.0
    name: str = "scenario"
    method: str = "auto"
    options: dict[str, Any] = field(default_factory=dict, compare=False)

    def with_headings(self, start_deg: float, goal_deg: float) -> Scenario:
        s = Pose.from_degrees(self.start.x, self.start.y, start_deg)
        g = Pose.from_degrees(self.goal.x, self.goal.y, goal_deg)
        return Scenario(s, g, self.obstacles, self.kappa_max, self.d_safe, self.name, self.method, self.options)

    def plan(self, method: str | None = None, **options: Any) -> PlanResult:
        opts = {**self.options, **options}
        chosen = cast(Method, method or self.method)  # plan() checks the name at run time
        return plan(self.start, self.goal, self.obstacles, self.kappa_max, self.d_safe, chosen, **opts)


PAPER_OBSTACLE = Rectangle((15.5, 23.0), 8.0, 3.0)


def paper_scenario() -> Scenario:
    """The paper's experiment as phfast reads it (see the module docstring)."""
    return Scenario(
        Pose.from_degrees(14.0, 6.0, 60.0),
        Pose.from_degrees(17.0, 40.0, 60.0),
        (PAPER_OBSTACLE,),
        kappa_max=0.2,
        d_safe=1.0,
        name="paper",
    )


def placements() -> list[tuple[str, Scenario]]:
    """More placements and sizes of the obstacle around the paper's poses."""
    base = paper_scenario()
    variants: dict[str, Obstacle] = {
        "centred 8x3": PAPER_OBSTACLE,
        "centred 12x4": Rectangle((15.5, 23.0), 12.0, 4.0),
        "centred 4x2": Rectangle((15.5, 23.0), 4.0, 2.0),
        "low 8x3": Rectangle((15.0, 15.0), 8.0, 3.0),
        "high 8x3": Rectangle((16.5, 31.0), 8.0, 3.0),
        "offset left 6x3": Rectangle((13.5, 23.0), 6.0, 3.0),
        "tilted 10x3": Rectangle((15.5, 23.0), 10.0, 3.0, math.radians(30)),
        "circle r=3": Circle((15.5, 23.0), 3.0),
        "triangle": Polygon(((11.0, 21.0), (20.0, 21.0), (15.5, 26.0))),
    }
    return [
        (name, Scenario(base.start, base.goal, (o,), base.kappa_max, base.d_safe, name)) for name, o in variants.items()
    ]


#: The methods compared in the paper's table: label -> plan() arguments.
METHODS: dict[str, dict[str, Any]] = {
    "direct PH": {"method": "direct"},
    "curvature (baseline)": {"method": "curvature"},
    "waypoint, paper rule": {"method": "waypoint", "rule": "paper"},
    "waypoint, tangent rule": {"method": "waypoint", "rule": "tangent"},
    "waypoint, search": {"method": "waypoint", "rule": "search"},
}


def run_methods(sc: Scenario, methods: dict[str, dict[str, Any]] | None = None) -> dict[str, tuple[PlanResult, float]]:
    """Plans ``sc`` with each method: label -> (result, seconds)."""
    out: dict[str, tuple[PlanResult, float]] = {}
    for label, args in (methods or METHODS).items():
        args = dict(args)
        method = args.pop("method")
        t0 = time.perf_counter()
        r = sc.plan(method, **args)
        out[label] = (r, time.perf_counter() - t0)
    return out


def method_table(results: dict[str, tuple[PlanResult, float]]) -> list[dict[str, Any]]:
    """Rows: method, feasible, length, bending energy, max curvature,
    clearance, waypoints, iterations, time, reason."""
    rows = []
    for label, (r, dt) in results.items():
        rows.append(
            {
                "method": label,
                "feasible": r.feasible,
                "length_m": r.length,
                "bending_energy": r.bending_energy,
                "max_curvature": r.max_curvature,
                "min_clearance_m": r.min_clearance,
                "waypoints": len(r.waypoints),
                "iterations": r.iterations,
                "time_ms": dt * 1e3,
                "reason": r.reason or "",
            }
        )
    return rows


# ----------------------------------------------------------------------------
# Sweeps over heading pairs
# ----------------------------------------------------------------------------


@dataclass
class SweepResult:
    """Outcome of every (start heading, goal heading) pair, per method:
    arrays of shape ``(len(start_deg), len(goal_deg))``."""

    start_deg: np.ndarray
    goal_deg: np.ndarray
    feasible: dict[str, np.ndarray]
    energy: dict[str, np.ndarray]
    length: dict[str, np.ndarray]
    case: np.ndarray
    seconds: float = 0.0

    def summary(self) -> list[dict[str, Any]]:
        rows = []
        for m in self.feasible:
            ok = self.feasible[m]
            e, l = self.energy[m][ok], self.length[m][ok]
            rows.append(
                {
                    "method": m,
                    "pairs": int(ok.size),
                    "feasible": int(ok.sum()),
                    "feasible_fraction": float(ok.mean()) if ok.size else math.nan,
                    "mean_energy": float(e.mean()) if e.size else math.nan,
                    "worst_energy": float(e.max()) if e.size else math.nan,
                    "mean_length_m": float(l.mean()) if l.size else math.nan,
                    "worst_length_m": float(l.max()) if l.size else math.nan,
                }
            )
        return rows


SWEEP_METHODS: dict[str, dict[str, Any]] = {
    "curvature": {"method": "curvature", "grid": 12, "refine": False},
    "waypoint": {"method": "waypoint"},
}


def _plan_pair(sc: Scenario, sd: float, gd: float, methods: dict[str, dict[str, Any]]) -> dict[str, PlanResult]:
    s2 = sc.with_headings(sd, gd)
    out = {}
    for label, args in methods.items():
        args = dict(args)
        method = args.pop("method")
        if method == "curvature":
            out[label] = plan_curvature(s2.start, s2.goal, s2.obstacles, s2.kappa_max, s2.d_safe, **args)
        elif method == "waypoint":
            out[label] = plan_waypoint(s2.start, s2.goal, s2.obstacles, s2.kappa_max, s2.d_safe, **args)
        else:
            out[label] = plan(s2.start, s2.goal, s2.obstacles, s2.kappa_max, s2.d_safe, method, **args)
    return out


def sweep(
    sc: Scenario,
    start_deg: Sequence[float] | np.ndarray,
    goal_deg: Sequence[float] | np.ndarray,
    methods: dict[str, dict[str, Any]] | None = None,
    progress: Progress | None = None,
    workers: int = 2,
) -> SweepResult:
    """Plans ``sc`` for every pair of start and goal headings (degrees).
    Pairs run on ``workers`` threads: the batch work inside each planner runs
    in Rust without the GIL, so threads overlap it."""
    methods = methods or SWEEP_METHODS
    sdeg, gdeg = np.asarray(start_deg, float), np.asarray(goal_deg, float)
    shape = (len(sdeg), len(gdeg))
    feas = {m: np.zeros(shape, bool) for m in methods}
    energy = {m: np.full(shape, np.nan) for m in methods}
    length = {m: np.full(shape, np.nan) for m in methods}
    case = np.empty(shape, dtype="<U2")
    pairs = [(i, j) for i in range(shape[0]) for j in range(shape[1])]
    t0 = time.perf_counter()
    done = 0

    def work(ij: tuple[int, int]) -> tuple[tuple[int, int], dict[str, PlanResult]]:
        i, j = ij
        return ij, _plan_pair(sc, sdeg[i], gdeg[j], methods)

    with ThreadPoolExecutor(max_workers=max(1, workers)) as ex:
        for (i, j), res in ex.map(work, pairs):
            for m, r in res.items():
                feas[m][i, j] = r.feasible
                energy[m][i, j] = r.bending_energy
                length[m][i, j] = r.length
                case[i, j] = r.case.letter + ("'" if r.case.inverted else "")
            done += 1
            if progress:
                progress(done, len(pairs))
    return SweepResult(sdeg, gdeg, feas, energy, length, case, time.perf_counter() - t0)


# ----------------------------------------------------------------------------
# The whole experiment
# ----------------------------------------------------------------------------


def _fmt(v: Any) -> str:
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        if math.isnan(v):
            return "-"
        if math.isinf(v):
            return "inf"
        return f"{v:.4g}"
    return str(v)


def markdown_table(rows: list[dict[str, Any]]) -> str:
    if not rows:
        return ""
    keys = list(rows[0])
    lines = ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
    lines += ["| " + " | ".join(_fmt(r[k]) for k in keys) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def write_csv(rows: list[dict[str, Any]], path: FsPath) -> None:
    with open(path, "w", newline="") as f:
        if not rows:
            return
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def band_check(res: SweepResult, method: str, s_band=(40.0, 60.0), g_band=(30.0, 55.0)) -> dict[str, Any]:
    """How the feasible set of ``method`` on a first-quadrant grid compares
    with the paper's band (start in s_band, goal in g_band, degrees)."""
    S, G = np.meshgrid(res.start_deg, res.goal_deg, indexing="ij")
    inside = (S >= s_band[0]) & (S <= s_band[1]) & (G >= g_band[0]) & (G <= g_band[1])
    ok = res.feasible[method]
    return {
        "method": method,
        "feasible_inside_band": float(ok[inside].mean()) if inside.any() else math.nan,
        "feasible_outside_band": float(ok[~inside].mean()) if (~inside).any() else math.nan,
        "pairs_inside": int(inside.sum()),
        "pairs_outside": int((~inside).sum()),
    }


def run_paper(
    out_dir: str | FsPath = "phfast-paper",
    quick: bool = False,
    progress: Progress | None = None,
    log: Callable[[str], None] = print,
) -> dict[str, Any]:
    """Runs the experiment and writes tables (Markdown, CSV), figures (with
    matplotlib) and ``report.md`` to ``out_dir``. ``quick`` uses coarse
    sweeps (for tests). Returns the numbers it wrote."""
    out = FsPath(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    sc = paper_scenario()
    results = run_methods(sc)
    table = method_table(results)
    write_csv(table, out / "paper_table.csv")
    (out / "paper_table.md").write_text(markdown_table(table))
    log(markdown_table(table))

    place_rows = []
    place_results = {}
    for name, s in placements():
        rs = run_methods(s, {k: METHODS[k] for k in ("curvature (baseline)", "waypoint, tangent rule", "waypoint, search")})
        place_results[name] = rs
        place_rows += [{"placement": name, **row} for row in method_table(rs)]
    write_csv(place_rows, out / "placements.csv")
    (out / "placements.md").write_text(markdown_table(place_rows))

    step = 30.0 if quick else 5.0
    full = np.arange(0.0, 360.0, step)
    log(f"sweep: {len(full)} x {len(full)} heading pairs over the full circle ...")
    sw_full = sweep(sc, full, full, progress=progress)
    q1 = np.arange(0.0, 90.0, 15.0 if quick else 2.5)
    log(f"sweep: {len(q1)} x {len(q1)} heading pairs over the first quadrant ...")
    sw_q1 = sweep(sc, q1, q1, progress=progress)
    summary = [dict(r, grid="full circle") for r in sw_full.summary()] + [dict(r, grid="first quadrant") for r in sw_q1.summary()]
    write_csv(summary, out / "sweep_summary.csv")
    (out / "sweep_summary.md").write_text(markdown_table(summary))
    bands = [band_check(sw_q1, m) for m in sw_q1.feasible]
    (out / "band_check.md").write_text(markdown_table(bands))
    for name, sw in (("full", sw_full), ("q1", sw_q1)):
        # Typed as Any so mypy does not match the ** keys against allow_pickle.
        feasible_arrays: dict[str, Any] = {f"feasible_{m}": v for m, v in sw.feasible.items()}
        energy_arrays: dict[str, Any] = {f"energy_{m}": v for m, v in sw.energy.items()}
        length_arrays: dict[str, Any] = {f"length_{m}": v for m, v in sw.length.items()}
        np.savez_compressed(
            out / f"sweep_{name}.npz",
            start_deg=sw.start_deg,
            goal_deg=sw.goal_deg,
            **feasible_arrays,
            **energy_arrays,
            **length_arrays,
        )

    figures: list[str] = []
    try:
        from . import plotting
    except ImportError:  # matplotlib missing
        plotting = None  # type: ignore[assignment]
    if plotting is not None and plotting.available():
        figures = plotting.paper_figures(out, sc, results, place_results, sw_full, sw_q1)
    else:
        log("matplotlib is not installed: tables written, no figures. Install figures with: pip install 'phfast[plot]'")

    report = _report(sc, table, summary, bands, figures, sw_full.seconds + sw_q1.seconds)
    (out / "report.md").write_text(report)
    log(f"wrote {out / 'report.md'}")
    return {"table": table, "placements": place_rows, "summary": summary, "bands": bands, "figures": figures}


def _report(sc, table, summary, bands, figures, sweep_seconds) -> str:
    by = {r["method"]: r for r in table}
    base, wp = by["curvature (baseline)"], by["waypoint, tangent rule"]
    srch = by["waypoint, search"]
    lines = [
        "# phfast: the paper's experiment",
        "",
        "Start (14, 6, 60 deg), goal (17, 40, 60 deg) (case g); obstacle: an 8 m x 3 m rectangle centred",
        f"on the chord midpoint (15.5, 23); kappa_max = {sc.kappa_max} 1/m, d_safe = {sc.d_safe} m.",
        "",
        "## Methods",
        "",
        markdown_table(table),
        "## Claims",
        "",
        f"1. Baseline: feasible = {_fmt(base['feasible'])}; {base['reason'] or 'it clears and obeys the bound'}"
        f" (bending energy {_fmt(base['bending_energy'])}, max curvature {_fmt(base['max_curvature'])} 1/m).",
        f"2. Proposed (tangent rule): feasible = {_fmt(wp['feasible'])}, energy {_fmt(wp['bending_energy'])}, "
        f"length {_fmt(wp['length_m'])} m; with the search: energy {_fmt(srch['bending_energy'])}, "
        f"length {_fmt(srch['length_m'])} m (straight-line chord {sc.start.distance_to(sc.goal):.4g} m).",
        "3. Sweeps (feasible fraction by method):",
        "",
        markdown_table(summary),
        "Paper's band for the baseline (start 40-60 deg, goal 30-55 deg), first-quadrant grid:",
        "",
        markdown_table(bands),
        f"Sweeps took {sweep_seconds:.1f} s.",
        "",
    ]
    if figures:
        lines += ["## Figures", ""] + [f"![{f}]({f})" for f in figures]
    return "\n".join(lines) + "\n"
