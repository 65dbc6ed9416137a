"""The heading sweep's time, and where it goes.

Run:
    python benches/bench_sweep.py                       # full 5-degree sweep, baseline + paper rule, 2 workers
    python benches/bench_sweep.py --methods all         # ... and the auto rule (the sweep of phfast paper)
    python benches/bench_sweep.py --save out.npz        # also the arrays (compare two builds with --compare)
    python benches/bench_sweep.py --compare a.npz b.npz # bitwise equality of two saved sweeps
    python benches/bench_sweep.py --profile 60          # one row (start 60 deg, 72 goals) in this process:
                                                        # the Rust calls by caller, their counts, rows and time

The wall time and the CPU time of this process and its workers are printed
(CPU time is steadier on a shared machine)."""

from __future__ import annotations

import argparse
import collections
import os
import sys
import time

import numpy as np

from phfast.experiments import SWEEP_METHODS, paper_scenario, sweep

BOTH = {k: SWEEP_METHODS[k] for k in ("baseline", "paper rule")}


def _cpu() -> float:
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def _save(res, path: str) -> None:
    arrays = {"case": res.case, "l_free": res.l_free}
    for m in res.feasible:
        arrays.update({f"feasible|{m}": res.feasible[m], f"length|{m}": res.length[m], f"energy|{m}": res.energy[m]})
    np.savez(path, **arrays)


def compare(a_path: str, b_path: str) -> bool:
    a, b = np.load(a_path), np.load(b_path)
    if sorted(a.files) != sorted(b.files):
        print(f"different columns: {sorted(a.files)} / {sorted(b.files)}")
        return False
    bad = []
    for k in a.files:
        x, y = a[k], b[k]
        same = x.dtype == y.dtype and x.shape == y.shape
        if same and x.dtype.kind == "f":
            same = bool(np.array_equal(x.view(np.uint64), y.view(np.uint64)))
        elif same:
            same = bool(np.array_equal(x, y))
        if not same:
            bad.append(k)
    print("bitwise identical" if not bad else f"DIFFERENT: {bad}")
    return not bad


#: The frames that say which stage of which planner called the core:
#: (stage names, planner names), innermost first.
_STAGES = {"_finer": "finer passes", "_refine": "window search", "_solve": "coarse grid", "g2_candidates": "G2 joins",
           "chain_scores": "chains"}
_PLANNERS = {"_free_length": "L_free", "_infeasible": "explanation", "plan_curvature": "baseline",
             "search_waypoint": "waypoint search", "_process": "waypoint rule rounds",
             "_tune_magnitudes": "waypoint magnitudes", "plan_waypoint": "waypoint"}


def _caller() -> str:
    names, f = [], sys._getframe(2)
    while f is not None:
        names.append(f.f_code.co_name)
        f = f.f_back
    stage = next((_STAGES[n] for n in names if n in _STAGES), "-")
    outer = [n for n in ("_free_length", "_infeasible") if n in names]  # planners called by the baseline itself
    planner = _PLANNERS[outer[0]] if outer else next((_PLANNERS[n] for n in names if n in _PLANNERS), "?")
    return f"{planner}: {stage}"


def profile_row(start_deg: float, step: float, methods: dict) -> None:
    """One row in this process, every call into phfast._core timed by its caller."""
    import phfast._core as core

    stats: dict[tuple[str, str], list[float]] = collections.defaultdict(lambda: [0, 0.0, 0])
    sizes = {"pose_pair_grid_scores": 2, "poses_batch": 0, "min_clearance": 0, "g2_chains": 2}
    for name, arg in sizes.items():
        real = getattr(core, name)

        def timed(*a, _real=real, _name=name, _arg=arg, **k):
            t0 = time.perf_counter()
            out = _real(*a, **k)
            s = stats[(_name, _caller())]
            s[0] += 1
            s[1] += time.perf_counter() - t0
            s[2] += len(a[_arg])
            return out

        setattr(core, name, timed)
    goals = np.arange(0.0, 360.0, step)
    t0 = time.perf_counter()
    sweep(paper_scenario(), [start_deg], goals, methods, workers=1)
    total = time.perf_counter() - t0
    print(f"row start {start_deg:g} deg x {len(goals)} goals, {list(methods)}: {total:.2f} s in this process")
    print("| call | caller | calls | rows | s | share |\n|---|---|---:|---:|---:|---:|")
    rust = 0.0
    for (name, caller), (n, t, rows) in sorted(stats.items(), key=lambda kv: -kv[1][1]):
        rust += t
        print(f"| {name} | {caller} | {n} | {rows} | {t:.3f} | {t / total:.1%} |")
    print(f"| (these calls) | | | | {rust:.3f} | {rust / total:.1%} |")
    print(f"| (the rest: Python, lazy batch metrics, other core calls) | | | | {total - rust:.3f} | "
          f"{(total - rust) / total:.1%} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--step", type=float, default=5.0, help="heading step, degrees (default: %(default)s)")
    ap.add_argument("--workers", type=int, default=2, help="spawned worker processes (default: %(default)s)")
    ap.add_argument("--methods", choices=("both", "all"), default="both",
                    help="both: baseline + paper rule (the target's); all: + the auto rule (phfast paper's)")
    ap.add_argument("--save", metavar="FILE.npz", help="save the sweep's arrays")
    ap.add_argument("--compare", nargs=2, metavar=("A.npz", "B.npz"), help="compare two saved sweeps and exit")
    ap.add_argument("--profile", type=float, metavar="START_DEG", help="profile one row in this process and exit")
    args = ap.parse_args()
    if args.compare:
        sys.exit(0 if compare(*args.compare) else 1)
    methods = BOTH if args.methods == "both" else dict(SWEEP_METHODS)
    if args.profile is not None:
        profile_row(args.profile, args.step, methods)
        return
    h = np.arange(0.0, 360.0, args.step)
    c0, t0 = _cpu(), time.perf_counter()
    res = sweep(paper_scenario(), h, h, methods, workers=args.workers)
    wall, cpu = time.perf_counter() - t0, _cpu() - c0
    print(f"sweep {len(h)} x {len(h)}, {', '.join(methods)}, {args.workers} workers: {wall:.1f} s wall, {cpu:.1f} s CPU")
    if args.save:
        _save(res, args.save)
        print(f"saved {args.save}")


if __name__ == "__main__":
    main()
