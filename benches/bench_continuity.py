"""Curvature continuity: G2 planning against G1 in the same run, the C2 PH
spline and the exact curvature rate.

    python benches/bench_continuity.py [--quick]
    python benches/bench_continuity.py --scenes [N]

Prints a Markdown table: each timing with its target and, for G2, the
ratio to the same planner with G1 joins measured in this run. ``--scenes``
instead plans N (default 200) scenes that need two to four waypoints
(``planning_scenes.several_obstacles``) with G1 and with G2 joins and
prints feasibility, lengths, jumps and times side by side.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

import phfast
from phfast import experiments as ex

sys.path.insert(0, str(Path(__file__).resolve().parent))
from planning_scenes import several_obstacles  # noqa: E402


def median_of(fn, k: int = 21) -> float:
    times = []
    for _ in range(k):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--scenes", type=int, nargs="?", const=200, default=None, metavar="N")
    args = ap.parse_args()
    if args.scenes is not None:
        return scenes(args.scenes)
    k = 7 if args.quick else 21
    sc = ex.paper_scenario()
    rows: list[tuple[str, float, float, float]] = []  # name, seconds, target, ratio to G1
    for method in ("auto", "waypoint"):
        g1 = median_of(lambda: sc.plan(method, continuity="G1"), k)
        g2 = median_of(lambda: sc.plan(method, continuity="G2"), k)
        rows.append((f"paper scene, plan(method={method!r}), G1 joins, median", g1, math.nan, math.nan))
        rows.append((f"paper scene, plan(method={method!r}), G2 joins, median", g2, 2e-3, g2 / g1))
    rng = np.random.default_rng(3)
    pts = np.cumsum(rng.uniform(-1.0, 1.0, (100, 2)) + [4.0, 0.0], axis=0)
    rows.append(("ph_spline through 100 points, median", median_of(lambda: phfast.ph_spline(pts), 5 * k), 1e-3,
                 math.nan))
    n = 200_000 if args.quick else 1_000_000
    starts = np.c_[rng.uniform(-50, 50, (n, 2)), rng.uniform(-3, 3, n)]
    goals = np.c_[rng.uniform(-50, 50, (n, 2)), rng.uniform(-3, 3, n)]
    batches = [phfast.poses_batch(starts, goals) for _ in range(3)]  # a fresh batch per run (metrics are cached)
    t_rate = min(_timed(lambda b=b: b.max_curvature_rate) for b in batches)
    fresh = [phfast.poses_batch(starts, goals) for _ in range(3)]
    t_kappa = min(_timed(lambda b=b: b.max_curvature) for b in fresh)
    rows.append((f"QuinticBatch.max_curvature, {n} curves, best of 3 (same run)", t_kappa, math.nan, math.nan))
    rows.append((f"QuinticBatch.max_curvature_rate, {n} curves, best of 3", t_rate, n / 2e6, t_rate / t_kappa))
    print("| benchmark | measured | target | ratio to the G1 (or max_curvature) row |")
    print("|---|---:|---:|---:|")
    for name, t, target, ratio in rows:
        tgt = f"<= {target * 1e3:g} ms" if math.isfinite(target) else "—"
        rr = f"{ratio:.2f}x" if math.isfinite(ratio) else "—"
        print(f"| {name} | {t * 1e3:.3f} ms | {tgt} | {rr} |")
    print(f"\nmax_curvature_rate throughput: {n / t_rate / 1e6:.2f} M curves/s (target >= 2 M/s on 2 cores)")


def scenes(n: int) -> None:
    """G1 against G2, the waypoint method, on ``n`` several-obstacle scenes."""
    out: dict[str, list[tuple[bool, float, float, float]]] = {"G1": [], "G2": []}
    for seed in range(n):
        s, g, obs = several_obstacles(seed)
        for c in out:
            t0 = time.perf_counter()
            r = phfast.plan(s, g, obs, 0.3, 1.0, "waypoint", continuity=c)
            dt = time.perf_counter() - t0
            jump = r.curvature_jump / r.max_curvature if r.feasible else math.nan
            out[c].append((r.feasible, r.length if r.feasible else math.nan, dt, jump))
    a = {c: np.array(v, dtype=float) for c, v in out.items()}
    ok = {c: a[c][:, 0] > 0 for c in a}
    both = ok["G1"] & ok["G2"]
    print(f"{n} scenes, 2-4 obstacles each, kappa_max 0.3 1/m, d_safe 1 m, plan(method='waypoint')")
    print("| joins | feasible | mean length (m), both feasible | curvature jump / kappa_max | time median / 90th pct / max (ms) |")
    print("|---|---:|---:|---|---:|")
    for c in a:
        j = a[c][ok[c], 3]
        jumps = (f"median {np.median(j):.2f}, largest {np.max(j):.2f}, > 0.5 on {100 * np.mean(j > 0.5):.0f} %"
                 if c == "G1" else f"at most {np.max(j):.1e}")
        t = a[c][:, 2] * 1e3
        print(f"| {c} | {int(ok[c].sum())} of {n} | {np.mean(a[c][both, 1]):.2f} ({int(both.sum())}) | {jumps} | "
              f"{np.median(t):.2f} / {np.percentile(t, 90):.1f} / {np.max(t):.0f} |")
    print(f"\nG1 only: {int((ok['G1'] & ~ok['G2']).sum())}, G2 only: {int((ok['G2'] & ~ok['G1']).sum())}")


def _timed(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


if __name__ == "__main__":
    main()
