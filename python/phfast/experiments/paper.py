"""The paper's experiment, end to end: the scene with every method, the
placements, the sweeps, the claims and their verdicts, the sensitivity to
the bounds, the figures and ``report.md``."""

from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import Executor
from contextlib import ExitStack
from pathlib import Path
from typing import Any

import numpy as np

from .. import args as va
from ..planning import free_length
from .claims import DEFINITIONS, band_row, case_premise_row, claim1, claim_rows, like_with_like
from .continuity import continuity_study
from .methods import METHODS, PAPER_RULE, method_table, run_methods
from .report import report
from .scenes import paper_scenario, placements
from .sensitivity import sensitivity
from .sweeps import SweepResult, abort_pool, process_pool, sweep
from .tables import markdown_table, write_csv

__all__ = ["run_paper", "PLACEMENT_METHODS", "PROPOSED"]

Progress = Callable[[int, int], None]

#: The waypoint rules judged by claim 2: the paper's, then phfast's.
PROPOSED = [PAPER_RULE, "waypoint, extended rule", "waypoint, tangent rule", "waypoint, search", "plan() default (auto)"]
PLACEMENT_METHODS = ["baseline, least energy", "baseline, shortest", PAPER_RULE, "waypoint, tangent rule", "plan() default (auto)"]


def _save(rows: list[dict[str, Any]], out: Path, name: str) -> str:
    write_csv(rows, out / f"{name}.csv")
    text = markdown_table(rows)
    (out / f"{name}.md").write_text(text)
    return text


def _save_sweep(sw: SweepResult, out: Path, name: str) -> None:
    arrays: dict[str, Any] = {"start_deg": sw.start_deg, "goal_deg": sw.goal_deg, "l_free": sw.l_free, "case": sw.case}
    for m in sw.feasible:
        key = m.replace(" ", "_").replace("(", "").replace(")", "").replace("'", "")
        arrays.update({f"feasible_{key}": sw.feasible[m], f"length_{key}": sw.length[m], f"energy_{key}": sw.energy[m]})
    np.savez_compressed(out / f"sweep_{name}.npz", **arrays)


def _stop_on_error(pool: Any) -> Callable[..., bool]:
    def stop(exc_type: Any, exc: Any, tb: Any) -> bool:
        if exc_type is not None:
            abort_pool(pool)
        return False  # the exception goes on

    return stop


def run_paper(
    out_dir: str | Path = "phfast-paper",
    quick: bool = False,
    progress: Progress | None = None,
    log: Callable[[str], None] = print,
    workers: int = 2,
    executor: Executor | None = None,
) -> dict[str, Any]:
    """Runs the experiment and writes tables (Markdown, CSV), sweep arrays
    (``.npz``), figures (with matplotlib) and ``report.md`` to ``out_dir``.
    ``quick`` uses coarse sweeps and a reduced sensitivity grid (for tests).
    The sweeps, the sensitivity and the continuity study run on
    ``executor`` (any ``concurrent.futures.Executor``, e.g. a Dask client's
    ``get_executor()``; left open) if given, else on a pool of ``workers``
    spawned processes (in this process for ``workers=1``): the tables do not
    depend on which. Returns the tables it wrote."""
    if isinstance(out_dir, bool) or not isinstance(out_dir, (str, os.PathLike)):
        raise TypeError(f"out_dir must be a directory name (str or os.PathLike), got {va.describe(out_dir)}")
    quick = va.check_flag(quick, "quick")
    va.check_callable(progress, "progress")
    va.check_callable(log, "log", allow_none=False)
    workers = int(va.check_count(workers, "workers", 1, maximum=va.MAX_WORKERS) or 1)
    if executor is not None and not isinstance(executor, Executor):
        raise TypeError(f"executor must be a concurrent.futures.Executor or None, got {va.describe(executor)}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    sc = paper_scenario()
    l_free = free_length(sc.start, sc.goal, sc.kappa_max)
    results = run_methods(sc)
    table = method_table(sc, results)
    log(_save(table, out, "paper_table"))
    claims = claim_rows(results, l_free, PROPOSED)

    place_rows, place_results, place_claims = [], {}, []
    for name, s in placements():
        rs = run_methods(s, {k: METHODS[k] for k in PLACEMENT_METHODS})
        place_results[name] = rs
        place_rows += [{"placement": name, **row} for row in method_table(s, rs)]
        lf = free_length(s.start, s.goal, s.kappa_max)
        for d, dname in DEFINITIONS.items():
            v, nums = claim1(rs["baseline, shortest"][0], d, lf)
            place_claims.append({"placement": name, "feasible if": dname, "claim 1 verdict": v, "numbers": nums})
    _save(place_rows, out, "placements")
    _save(place_claims, out, "placements_claim1")

    full = np.arange(0.0, 360.0, 30.0 if quick else 5.0)
    q1 = np.arange(0.0, 90.0, 15.0 if quick else 2.5)
    with ExitStack() as stack:
        pool = executor if executor is not None else process_pool(workers) if workers > 1 else None
        if pool is not None and executor is None:
            stack.callback(pool.shutdown)
            # On Ctrl-C or an error, the workers are stopped, not waited for.
            stack.push(_stop_on_error(pool))
        log(f"sweep: {len(full)} x {len(full)} heading pairs over the full circle ...")
        sw_full = sweep(sc, full, full, progress=progress, workers=workers, executor=pool).with_paper_method()
        log(f"sweep: {len(q1)} x {len(q1)} heading pairs over the first quadrant ...")
        sw_q1 = sweep(sc, q1, q1, progress=progress, workers=workers, executor=pool)
        log("sensitivity: kappa_max x d_safe ...")
        sens_kw: dict[str, Any] = {"q1_step": 30.0, "kappas": (0.2, 0.3), "d_safes": (1.0,)} if quick else {"q1_step": 10.0}
        sens = sensitivity(sc, progress=progress, workers=workers, executor=pool, **sens_kw)
        q1_g2 = np.arange(0.0, 90.0, 30.0 if quick else 5.0)
        log(f"continuity: G1 and G2 joins over {len(q1_g2)} x {len(q1_g2)} first-quadrant heading pairs ...")
        continuity = continuity_study(sc, q1_g2, q1_g2, progress=progress, workers=workers, executor=pool)
    _save(continuity, out, "continuity")
    summary = [dict(r, grid="full circle") for r in sw_full.summary()] + [dict(r, grid="first quadrant") for r in sw_q1.summary()]
    _save(summary, out, "sweep_summary")
    bands = [band_row(sw_q1, d) for d in DEFINITIONS]
    _save(bands, out, "band_check")
    premise = [case_premise_row(sw_full, d) for d in DEFINITIONS]
    _save(premise, out, "case_premise")
    lengths = [like_with_like(sw, "baseline", "waypoint, auto rule", d) | {"grid": g}
               for g, sw in (("full circle", sw_full), ("first quadrant", sw_q1)) for d in DEFINITIONS]
    _save(lengths, out, "lengths_like_with_like")
    _save_sweep(sw_full, out, "full")
    _save_sweep(sw_q1, out, "q1")
    _save(sens, out, "sensitivity")
    _save(claims, out, "claims")

    figures: list[tuple[str, str]] = []
    try:
        from .. import plots
    except ImportError:  # matplotlib missing
        plots = None  # type: ignore[assignment]
    if plots is not None and plots.available():
        figures = plots.paper_figures(out, sc, results, place_results, sw_full, sw_q1, sens, dict(placements()))
    else:
        log("matplotlib is not installed: tables written, no figures. Install figures with: pip install 'phfast[plot]'")
    seconds = sw_full.seconds + sw_q1.seconds
    tables = {"table": table, "claims": claims, "placements": place_rows, "placement_claims": place_claims,
              "summary": summary, "bands": bands, "premise": premise, "lengths": lengths, "sensitivity": sens,
              "continuity": continuity}
    (out / "report.md").write_text(report(sc, l_free, tables, figures, seconds, quick))
    log(f"wrote {out / 'report.md'}")
    return {**tables, "figures": [f for f, _ in figures]}


