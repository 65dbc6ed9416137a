"""The ``phfast`` command line.

::

    phfast paper [--out DIR] [--quick] [--workers N | --dask ADDRESS]   # the paper's experiment
    phfast plan SCENARIO.toml [--method M] [--json FILE] [--plot FILE]
                [--export FMT FILE]... [--origin LAT,LON[,ALT]] [--tolerance M] [--rate HZ] [--speed M/S]
    phfast swarm SWARM.toml [--out DIR] [--dt S] [--export FMT FILE]... [--origin ...] [--tolerance M] [--rate HZ]
    phfast sweep SCENARIO.toml [--step DEG] [--start-range A B] [--goal-range A B] [--out DIR]
                 [--workers N | --dask ADDRESS]
    phfast --version

Scenario files: see :mod:`phfast.scenario` (and ``examples/README.md``).
Exports (csv, geojson, qgc, wpl, json): see :mod:`phfast.cli_export`.

Exit codes: 0 success (an infeasible plan is a result, reported as such, and
also exits 0); 2 bad arguments or bad input files (a one-line message on
stderr, no traceback); 1 an unexpected error (``--debug`` shows the
traceback); 130 interrupted.
"""

from __future__ import annotations

import argparse
import inspect
import math
import os
import signal
import sys
import threading
import time
import traceback
from collections.abc import Iterator, Sequence
from concurrent.futures import Executor
from contextlib import ExitStack, contextmanager
from pathlib import Path
from typing import Any

import numpy as np

from . import __version__
from .args import MAX_PAIRS, MAX_WORKERS, describe, is_real
from .cli_common import (  # noqa: F401 (re-exported: tests and cli_* use them from here)
    PLOT_HINT,
    UsageError,
    _err,
    _exports,
    _fmt,
    _note,
    _plot_target,
    _plotting,
    _write_exports,
)
from .cli_progress import ProgressBar
from .cli_swarm import cmd_swarm
from .errors import InvalidInputError

__all__ = ["main", "ProgressBar", "heading_grid"]



# ----------------------------------------------------------------------------
# Helpers
# ----------------------------------------------------------------------------


def heading_grid(lo: float, hi: float, step: float) -> list[float]:
    """Headings (degrees) from ``lo`` to ``hi`` by ``step``, ``hi`` included
    unless the range spans a full turn (then ``lo + 360`` would repeat ``lo``).
    At most :data:`phfast.args.MAX_PAIRS` headings (checked before the list
    is built)."""
    for name, val in (("lo", lo), ("hi", hi), ("step", step)):
        if isinstance(val, (bool, np.bool_)) or not is_real(val):
            raise TypeError(f"heading range and step must be real numbers, got {name} = {describe(val)}")
    try:
        lo, hi, step = float(lo), float(hi), float(step)
    except OverflowError:  # an int beyond float64
        raise UsageError(f"heading range and step must be finite, got {lo} {hi} step {step}") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and math.isfinite(step)):
        raise UsageError(f"heading range and step must be finite, got {lo} {hi} step {step}")
    if step <= 0:
        raise UsageError(f"--step must be > 0 degrees, got {step:g}")
    if hi < lo:
        raise UsageError(f"a heading range must be A <= B, got {lo:g} {hi:g}")
    full = hi - lo >= 360.0 - 1e-9
    end = lo + 360.0 if full else hi
    count = (end - lo) / step + 1  # a float: an enormous count is refused, not floored
    if not count <= MAX_PAIRS:
        raise UsageError(f"--step {step:g} gives {count:.4g} headings from {lo:g} to {hi:g} degrees, more than the "
                         f"limit {MAX_PAIRS:,}: use a larger step")
    n = int(math.floor((end - lo) / step + 1e-9))
    vals = [lo + k * step for k in range(n + 1)]
    if full:
        vals = [v for v in vals if v < lo + 360.0 - 1e-9]
    return vals


def _check_workers(n: int) -> None:
    if not 1 <= n <= MAX_WORKERS:
        raise UsageError(f"--workers must be in [1, {MAX_WORKERS}], got {n}")


def _workers(args: argparse.Namespace) -> int:
    return DEFAULT_WORKERS if args.workers is None else args.workers


@contextmanager
def _executor(args: argparse.Namespace) -> Iterator[Executor | None]:
    """The executor of ``--dask ADDRESS`` (its client closed after), or None:
    the study then runs on ``--workers`` local processes."""
    if not getattr(args, "dask", None):
        _check_workers(_workers(args))
        yield None
        return
    from .experiments.cluster import dask_executor

    with ExitStack() as stack:
        try:
            executor = stack.enter_context(dask_executor(args.dask))
        except (ImportError, InvalidInputError) as e:  # no distributed, no scheduler there
            raise UsageError(f"--dask: {e}") from None
        yield executor


def _scenario(path: str):
    """A planar or 3-D plan scenario (:func:`phfast.scenario3.load_any`)."""
    from .scenario3 import load_any

    return load_any(path)


# ----------------------------------------------------------------------------
# Subcommands
# ----------------------------------------------------------------------------


def cmd_paper(args: argparse.Namespace) -> int:
    from .experiments import run_paper

    out = Path(args.out)
    bar = ProgressBar("sweep")
    no_plot_said = False

    def log(msg: str) -> None:
        nonlocal no_plot_said
        if "matplotlib is not installed" in msg:  # said below, with the exact command
            no_plot_said = True
            return
        bar.clear()
        print(msg, flush=True)

    with _executor(args) as executor:
        t0 = time.perf_counter()
        res = run_paper(out, quick=args.quick, progress=bar, log=log, workers=_workers(args), executor=executor)
    bar.close()
    figures = res.get("figures") or []
    print(f"report: {out / 'report.md'}  ({time.perf_counter() - t0:.1f} s)")
    print(f"tables: {', '.join(sorted(p.name for p in out.iterdir() if p.suffix in ('.md', '.csv')))}")
    if figures:
        print(f"figures: {len(figures)} in {out}")
    else:
        why = _plotting()[1]
        if no_plot_said or why:
            _note(f"no figures: {why or 'matplotlib is not installed: ' + PLOT_HINT}; the tables are written")
    return 0


def _summary_text(sc, src: str, requested: str, r, seconds: float) -> str:
    s, g = sc.start, sc.goal
    kmax = "none" if sc.kappa_max is None else f"{sc.kappa_max:g} 1/m"
    lines = [
        f"scenario    {sc.name} ({src})",
        f"start       ({s.x:g}, {s.y:g}) heading {s.heading_degrees:g} deg",
        f"goal        ({g.x:g}, {g.y:g}) heading {g.heading_degrees:g} deg",
        f"limits      kappa_max {kmax}, d_safe {sc.d_safe:g} m, {len(sc.obstacles)} obstacle(s)",
        f"method      {r.method}" + (f" (chosen by {requested})" if requested != r.method else ""),
        f"continuity  {r.continuity}" + (f", largest curvature jump {r.curvature_jump:.3g} 1/m" if r.path else ""),
        f"feasible    {'yes' if r.feasible else 'NO'}",
        f"reason      {r.reason or '-'}",
        f"case        {r.case.letter}{chr(39) if r.case.inverted else ''}",
    ]
    if r.waypoints:
        wps = "; ".join(f"({w.x:.4g}, {w.y:.4g}, {w.heading_degrees:.4g} deg)" for w in r.waypoints)
        lines.append(f"waypoints   {len(r.waypoints)}: {wps}")
    else:
        lines.append("waypoints   0")
    lines += [
        f"length      {_fmt(r.length, 'm')}",
        f"energy      {_fmt(r.bending_energy, '1/m')}  (bending energy, integral of kappa^2 ds)",
        f"max curv.   {_fmt(r.max_curvature, '1/m')}" + (f"  (bound {sc.kappa_max:g})" if sc.kappa_max is not None else ""),
        f"curv. rate  {_fmt(r.max_curvature_rate, '1/m^2')}  (max |dkappa/ds|"
        + (f", bound {sc.options['kappa_rate_max']:g})" if "kappa_rate_max" in sc.options else ")"),
        f"clearance   {_fmt(r.min_clearance, 'm')}  (d_safe {sc.d_safe:g})",
        f"iterations  {r.iterations}",
        f"time        {seconds * 1e3:.1f} ms",
    ]
    return "\n".join(lines)


def cmd_plan(args: argparse.Namespace) -> int:
    req = _exports(args)
    from .scenario3 import Scenario3

    sc = _scenario(args.scenario)
    if isinstance(sc, Scenario3):
        from .cli_plan3 import cmd_plan3

        if args.method not in (None, "auto", "direct"):
            raise UsageError(f"--method: a 3-D scenario takes 'auto' or 'direct', got {args.method!r}")
        return cmd_plan3(args, sc, _plot_target(args), print, _note, req)
    plotting = _plot_target(args)
    requested = args.method or sc.method
    t0 = time.perf_counter()
    try:
        r = sc.plan(requested)
    except InvalidInputError as e:  # named by the scenario file (the loader lets nothing through; a safety net)
        raise UsageError(f"{args.scenario}: {e}") from None
    dt = time.perf_counter() - t0
    print(_summary_text(sc, args.scenario, requested, r, dt))
    from .flight.export import plan_data, write_control_points_json

    data = plan_data(r, scenario=sc.name, source=str(args.scenario), requested=requested, seconds=dt,
                     altitude_m=sc.altitude_m)
    if args.json:
        write_control_points_json(data, args.json)
        print(f"json        {args.json}")
    if req.exports:
        from .cli_export import write_plan_exports

        _write_exports(write_plan_exports, req, sc, r, data)
    if plotting is not None:
        title = f"{sc.name}: {r.method}, {'feasible' if r.feasible else 'infeasible'}"
        extra = {"d_safe": sc.d_safe, "kappa_max": sc.kappa_max}  # passed when plot_plan takes them
        try:
            params = inspect.signature(plotting.plot_plan).parameters
            extra = {k: v for k, v in extra.items() if k in params}
        except (TypeError, ValueError):
            extra = {}
        plotting.plot_plan(r, list(sc.obstacles), args.plot, title=title, **extra)
        print(f"plot        {args.plot}")
    if not r.feasible:
        _note(f"no feasible path: {r.reason or 'unknown reason'} (the best attempt is reported above)")
    return 0


def cmd_sweep(args: argparse.Namespace) -> int:
    from .experiments import SWEEP_METHODS, markdown_table, sweep, write_csv

    if not getattr(args, "dask", None):
        _check_workers(_workers(args))
    sdeg = heading_grid(args.start_range[0], args.start_range[1], args.step)
    gdeg = heading_grid(args.goal_range[0], args.goal_range[1], args.step)
    if len(sdeg) * len(gdeg) > MAX_PAIRS:
        raise UsageError(f"--step {args.step:g} gives {len(sdeg)} x {len(gdeg)} = {len(sdeg) * len(gdeg):,} heading "
                         f"pairs, more than the limit {MAX_PAIRS:,}: use a larger step or narrower ranges")
    sc = _scenario(args.scenario)
    from .scenario3 import Scenario3

    if isinstance(sc, Scenario3):
        raise UsageError(f"{args.scenario}: a 3-D scenario: phfast sweep takes planar scenarios only")
    # The scenario's planner options go to the methods that take them.
    methods = {k: dict(v) for k, v in SWEEP_METHODS.items()}
    for label, m in methods.items():
        keys = ("mode",) if m["method"] == "curvature" else ("rule", "mode", "objective")
        m.update({k: v for k, v in sc.options.items() if k in keys})
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    n = len(sdeg) * len(gdeg)
    print(
        f"sweep of {sc.name}: {len(sdeg)} start x {len(gdeg)} goal headings = {n} pairs "
        f"(positions and obstacles from {args.scenario}; its headings are replaced)",
        file=sys.stderr,
    )
    bar = ProgressBar("sweep")
    with _executor(args) as executor:
        res = sweep(sc, sdeg, gdeg, methods=methods, progress=bar, workers=_workers(args), executor=executor)
    bar.close()
    rows = res.summary()
    print(markdown_table(rows), end="")
    write_csv(rows, out / "sweep_summary.csv")
    pairs = []
    for i, s in enumerate(res.start_deg):
        for j, g in enumerate(res.goal_deg):
            row: dict[str, Any] = {"start_deg": float(s), "goal_deg": float(g), "case": str(res.case[i, j]),
                                   "l_free_m": float(res.l_free[i, j])}
            for meth in res.feasible:
                row[f"feasible_{meth}"] = bool(res.feasible[meth][i, j])
                row[f"feasible_capped_{meth}"] = bool(res.capped(meth)[i, j])
                row[f"energy_{meth}"] = float(res.energy[meth][i, j])
                row[f"length_m_{meth}"] = float(res.length[meth][i, j])
            pairs.append(row)
    write_csv(pairs, out / "sweep_pairs.csv")
    print(f"\n{n} pairs in {res.seconds:.1f} s; wrote {out / 'sweep_summary.csv'} and {out / 'sweep_pairs.csv'}")
    return 0


# ----------------------------------------------------------------------------
# Parser and entry point
# ----------------------------------------------------------------------------


def _method_choices() -> tuple[str, ...]:
    from .scenario import METHODS

    return METHODS


#: Local worker processes of ``phfast paper`` and ``phfast sweep``.
DEFAULT_WORKERS = 2


def _add_where(p: argparse.ArgumentParser, what: str) -> None:
    """``--workers N`` or (exclusive) ``--dask ADDRESS``: where ``what`` runs."""
    where = p.add_mutually_exclusive_group()
    # default None, not 2: argparse takes an explicit value equal to the
    # default for "not given" and would then allow it with --dask.
    where.add_argument("--workers", type=int, default=None, metavar="N",
                       help=f"local worker processes for {what} (spawned; 1: in this process; default: {DEFAULT_WORKERS})")
    where.add_argument("--dask", metavar="ADDRESS",
                       help=f"run {what} on a Dask cluster: its scheduler's address, e.g. tcp://host:8786 (the workers "
                       "need phfast; needs pip install 'phfast[dask]'); the numbers equal a local run's")


def build_parser() -> argparse.ArgumentParser:
    from .cli_export import add_export_args

    p = argparse.ArgumentParser(
        prog="phfast",
        description="Pythagorean-hodograph path planning for UAVs (the paper's experiment, scenario files, sweeps).",
        epilog="Exit codes: 0 ok (an infeasible plan included), 2 bad arguments or input files, 1 unexpected error.",
    )
    p.add_argument("--version", action="version", version=f"phfast {__version__}")
    p.add_argument("--debug", action="store_true", help="show the traceback of an unexpected error")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")

    pp = sub.add_parser("paper", help="run the paper's experiment and write tables, figures and report.md",
                        description="Runs the paper's experiment (methods table, obstacle placements, heading sweeps) "
                        "and writes Markdown/CSV tables, figures (with matplotlib) and report.md to DIR.")
    pp.add_argument("--out", default="phfast-paper", metavar="DIR", help="output directory (default: %(default)s)")
    pp.add_argument("--quick", action="store_true", help="coarse sweeps (seconds instead of minutes)")
    _add_where(pp, "the sweeps")
    pp.set_defaults(func=cmd_paper)

    pl = sub.add_parser("plan", help="plan one scenario file and print a summary",
                        description="Plans the scenario of a TOML file and prints a summary; "
                        "an infeasible result is reported and still exits 0.")
    pl.add_argument("scenario", metavar="SCENARIO.toml")
    pl.add_argument("--method", choices=_method_choices(), help="override the scenario's method")
    pl.add_argument("--json", metavar="FILE", help="write the result (summary and control points) as JSON")
    pl.add_argument("--plot", metavar="FILE", help="draw the path and obstacles to FILE (needs matplotlib)")
    add_export_args(pl, speed=True)
    pl.set_defaults(func=cmd_plan)

    sw = sub.add_parser("sweep", help="plan a scenario for a grid of start and goal headings",
                        description="Plans the scenario's positions and obstacles for every pair of start and goal "
                        "headings (degrees; a range includes B unless it spans a full turn) with the baseline and "
                        "the waypoint method, prints the summary table and writes CSV.")
    sw.add_argument("scenario", metavar="SCENARIO.toml")
    sw.add_argument("--step", type=float, default=15.0, metavar="DEG", help="heading step (default: %(default)s)")
    sw.add_argument("--start-range", type=float, nargs=2, default=(0.0, 360.0), metavar=("A", "B"),
                    help="start headings, degrees (default: 0 360)")
    sw.add_argument("--goal-range", type=float, nargs=2, default=(0.0, 360.0), metavar=("A", "B"),
                    help="goal headings, degrees (default: 0 360)")
    _add_where(sw, "the sweep")
    sw.add_argument("--out", default="phfast-sweep", metavar="DIR", help="output directory (default: %(default)s)")
    sw.set_defaults(func=cmd_sweep)

    sm = sub.add_parser("swarm", help="plan a swarm scenario cooperatively and simulate its flight",
                        description="Plans every UAV of a swarm TOML file (simultaneous arrival, separation), flies "
                        "the plan re-planning around pop-up obstacles, prints the metrics and writes swarm.json "
                        "(always) and, with matplotlib (pip install \"phfast[plot]\"), figures and an animated GIF "
                        "to DIR. An infeasible plan is a result and exits 0.")
    sm.add_argument("scenario", metavar="SWARM.toml")
    sm.add_argument("--out", default="phfast-swarm", metavar="DIR", help="output directory (default: %(default)s)")
    sm.add_argument("--dt", type=float, default=0.05,
                    help="simulation time step for the sampled positions, s, > 0 (default: %(default)s)")
    sm.add_argument("--no-gif", action="store_true", help="skip the animation (the slowest output)")
    sm.add_argument("--quiet", action="store_true", help="no progress bar")
    add_export_args(sm, speed=False)
    sm.set_defaults(func=cmd_swarm)
    return p


def _quiet_stdout() -> None:
    """stdout to /dev/null: the reader has gone (a broken pipe), and the
    interpreter's final flush must not fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass


class _SigintSeen:
    """Records a Ctrl-C (SIGINT) while the command runs, and raises
    KeyboardInterrupt as Python's own handler does. A KeyboardInterrupt
    can be lost on its way up (a library that turns every error raised
    while it converts an argument into a TypeError): the record still makes
    the command end as interrupted (130), never with a wrong message or a
    result computed after the interrupt. Installed only over Python's
    default handler, in the main thread."""

    def __init__(self) -> None:
        self.seen = False
        self._previous: Any = None

    def __enter__(self) -> _SigintSeen:
        if (threading.current_thread() is threading.main_thread()
                and signal.getsignal(signal.SIGINT) is signal.default_int_handler):
            self._previous = signal.signal(signal.SIGINT, self._handler)
        return self

    def _handler(self, signum: int, frame: Any) -> None:
        self.seen = True
        raise KeyboardInterrupt

    def __exit__(self, *exc: Any) -> None:
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the command line; returns the exit code: 0 success, 2 bad
    arguments or input, 1 an unexpected error, 130 interrupted (Ctrl-C, a
    short message and no traceback). A closed output pipe (``phfast ... |
    head``) ends the command quietly with 0."""
    with _SigintSeen() as sigint:
        try:
            code = _main(argv, sigint)
        except KeyboardInterrupt:  # also outside a command (parsing, imports)
            code = 130
        except BrokenPipeError:
            _quiet_stdout()
            return 0
        if code != 130 and sigint.seen:  # an interrupt that was lost on its way up
            code = 130
        if code == 130:
            _interrupted()
        return code


def _during_interrupt(e: BaseException) -> bool:
    """Whether ``e`` was raised while a KeyboardInterrupt was handled."""
    seen: set[int] = set()
    cur: BaseException | None = e
    while cur is not None and id(cur) not in seen:
        if isinstance(cur, KeyboardInterrupt):
            return True
        seen.add(id(cur))
        cur = cur.__context__ or cur.__cause__
    return False


def _interrupted() -> None:
    try:
        _err("interrupted")
    except (OSError, ValueError):
        pass


def _main(argv: Sequence[str] | None, sigint: _SigintSeen) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(list(argv) if argv is not None else None)
    except SystemExit as e:  # --help, --version, argparse errors (code 2)
        return e.code if isinstance(e.code, int) else (0 if e.code is None else 2)
    if not getattr(args, "command", None):
        parser.print_usage(sys.stderr)
        _err("a command is required: paper, plan, sweep or swarm (see phfast --help)")
        return 2
    try:
        code = args.func(args)
        sys.stdout.flush()  # a closed pipe shows here, inside the handlers below
        return code
    except (UsageError, InvalidInputError) as e:  # includes ScenarioError
        if sigint.seen:
            return 130
        _err(str(e))
        return 2
    except BrokenPipeError:  # e.g. phfast sweep ... | head
        _quiet_stdout()
        return 0
    except OSError as e:  # cannot write an output file, ...
        if sigint.seen:
            return 130
        if getattr(e, "filename", None) and e.strerror:
            _err(f"{e.filename}: {e.strerror}")
        else:
            _err(str(e))
        return 2
    except KeyboardInterrupt:
        return 130
    except Exception as e:
        if sigint.seen or _during_interrupt(e):  # a Ctrl-C lost on its way up, or a cleanup that failed in it
            return 130
        if args.debug or os.environ.get("PHFAST_DEBUG"):
            traceback.print_exc()
        _err(f"unexpected {type(e).__name__}: {e}" + ("" if args.debug else " (run with --debug for the traceback)"))
        return 1


if __name__ == "__main__":
    sys.exit(main())
