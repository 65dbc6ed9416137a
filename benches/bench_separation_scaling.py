"""Swarm separation: time of ``separation_matrix`` against the swarm size.

    python benches/bench_separation_scaling.py [--repeat K] [--sizes 50,100,200,400]

The swarm of ``benches/bench_planning.py`` ("pairwise separation" rows), grown:
N UAVs in formation 12 m apart flying 500 m north at 15 m/s, each goal moved
sideways by 30 sin(i) m. Per N: the full certified matrix (every pair) and the
check with the broad phase (cutoff 2 d_sep = 10 m), best of K runs; then the
scaling exponent of each between consecutive sizes, log(t2 / t1) / log(N2 / N1).
``--scene crossing``: two fans of lanes flown in opposite directions at mixed
speeds, whose paths' boxes overlap (the space-time broad phase's case).
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

import phfast


def swarm(n: int, scene: str = "formation"):
    if scene == "crossing":
        # Two fans of lanes crossing each other at mixed speeds: the paths'
        # boxes overlap (most pairs cross in space), few pairs meet in time.
        paths, speeds = [], []
        for i in range(n):
            k, side = i // 2, i % 2
            y0, y1 = 15.0 * k, 15.0 * (n // 2 - k)
            x0, x1 = (0.0, 400.0) if side == 0 else (400.0, 0.0)
            h = 0.0 if side == 0 else math.pi
            paths.append(phfast.PHPath.through_poses([(x0, y0, h), (x1, y1, h)]))
            speeds.append(10.0 + 2.0 * (i % 7))
        return paths, np.array(speeds)
    starts, goals = phfast.formation((0, 0), (0, 500), n, 12.0)
    paths = [phfast.PHPath.through_poses([s, (g.x + 30 * math.sin(i), g.y, g.heading)]) for i, (s, g) in enumerate(zip(starts, goals))]
    return paths, np.full(n, 15.0)


def best_of(k: int, fn) -> float:
    best = math.inf
    for _ in range(k):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--sizes", default="50,100,200,400")
    ap.add_argument("--no-full", action="store_true", help="skip the full certified matrix (slow at N = 400)")
    ap.add_argument("--scene", choices=("formation", "crossing"), default="formation")
    args = ap.parse_args(argv)
    sizes = [int(s) for s in args.sizes.split(",")]
    rows = []
    for n in sizes:
        paths, speeds = swarm(n, args.scene)
        full = math.nan if args.no_full else best_of(args.repeat, lambda: phfast.separation_matrix(paths, speeds))
        cut = best_of(args.repeat, lambda: phfast.separation_matrix(paths, speeds, cutoff=10.0))
        m = phfast.separation_matrix(paths, speeds, cutoff=10.0)
        rows.append((n, full, cut, int(np.sum(m <= 10.0) // 2)))
    print(f"{'N':>5} {'full (ms)':>10} {'cutoff 10 m (ms)':>17} {'pairs <= 10 m':>14} {'exp full':>9} {'exp cutoff':>11}")
    for k, (n, full, cut, near) in enumerate(rows):
        ef = ec = ""
        if k:
            n0, f0, c0, _ = rows[k - 1]
            ef = f"{math.log(full / f0) / math.log(n / n0):.2f}" if not math.isnan(full) else ""
            ec = f"{math.log(cut / c0) / math.log(n / n0):.2f}"
        print(f"{n:>5} {full * 1e3:>10.2f} {cut * 1e3:>17.2f} {near:>14} {ef:>9} {ec:>11}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
