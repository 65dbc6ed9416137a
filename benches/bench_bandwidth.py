"""Is sampling into a fresh array bound by memory? One run compares
``QuinticBatch.point`` with numpy writing the same fresh array.

    python benches/bench_bandwidth.py [--curves N] [--points M] [--repeat K]

Prints ns per point (16 bytes written per point) for: ``np.empty(...).fill``
(the floor for a fresh output: page faults plus one write pass), ``np.ones``,
and ``QuinticBatch.point``; run it with ``RAYON_NUM_THREADS=1`` and ``=2``.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

import phfast


def best(fn, k):
    b = float("inf")
    for _ in range(k):
        t0 = time.perf_counter()
        fn()
        b = min(b, time.perf_counter() - t0)
    return b


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--curves", type=int, default=10_000)
    ap.add_argument("--points", type=int, default=1_000)
    ap.add_argument("--repeat", type=int, default=7)
    a = ap.parse_args()
    rng = np.random.default_rng(1)
    S = np.c_[rng.uniform(-50, 50, (a.curves, 2)), rng.uniform(0, 6.3, a.curves)]
    b = phfast.poses_batch(S, S[::-1] + 1.0)
    ts = np.linspace(0, 1, a.points)
    n = a.curves * a.points
    rows = [
        ("np.empty((N, M, 2)).fill(1.0)", lambda: np.empty((a.curves, a.points, 2)).fill(1.0)),
        ("np.ones((N, M, 2))", lambda: np.ones((a.curves, a.points, 2))),
        ("QuinticBatch.point(ts)", lambda: b.point(ts)),
    ]
    print(f"RAYON_NUM_THREADS={os.environ.get('RAYON_NUM_THREADS', 'unset')}, {a.curves} x {a.points} points, "
          f"{16 * n / 2**20:.0f} MiB out, best of {a.repeat}")
    for label, fn in rows:
        t = best(fn, a.repeat)
        print(f"  {label:32s} {1e9 * t / n:6.2f} ns/point  {n / t / 1e6:7.0f} M points/s  {16 * n / t / 1e9:5.1f} GB/s")


if __name__ == "__main__":
    main()
