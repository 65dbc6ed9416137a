"""Per-call and per-point costs of the Python-facing fast paths (issue 12).

    python benches/bench_calls.py [--repeat K] [--quick] [--threads 1,2]

Prints ns per call for the single-curve constructors with every kind of pose /
point input (``Pose``, tuple, list, numpy row, tuple of numpy floats), ns per
row for the batch constructors fed lists of tuples, and ns per point (and
M points/s) for sampling: ``QuinticBatch.point``, ``PHQuintic.point``,
``PHQuintic.sample``, ``PHPath.sample`` / ``point_at_length``. Every figure is
the best of K runs (``time.perf_counter``) of a loop; the sampling figures are
measured in one subprocess per thread count (``RAYON_NUM_THREADS``), the call
figures once (they are single-threaded).

Set ``PYTHONPATH`` to compare two builds of phfast in the same session.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np


def best_ns(fn, loops: int, repeat: int) -> float:
    """Least time of ``repeat`` runs of ``loops`` calls of ``fn``, ns per call."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(loops):
            fn()
        best = min(best, time.perf_counter() - t0)
    return 1e9 * best / loops


def calls(repeat: int, quick: bool) -> list[tuple[str, float, str]]:
    import phfast

    loops = 2_000 if quick else 20_000
    s, g = (14.0, 6.0, 1.0471975511965976), (17.0, 40.0, 1.0471975511965976)
    ps, pg = phfast.Pose(*s), phfast.Pose(*g)
    ls, lg = list(s), list(g)
    ns_, ng_ = np.array(s), np.array(g)
    fs, fg = tuple(np.float64(v) for v in s), tuple(np.float64(v) for v in g)
    fp = phfast.PHQuintic.from_poses
    out = []
    for label, a, b in (("Pose", ps, pg), ("tuple", s, g), ("list", ls, lg), ("ndarray (3,)", ns_, ng_),
                        ("tuple of np.float64", fs, fg)):
        out.append((f"PHQuintic.from_poses({label})", best_ns(lambda: fp(a, b), loops, repeat), "ns/call"))
    for label, a, b in (("Pose", ps, pg), ("tuple", s, g)):
        def single(a=a, b=b):
            c = fp(a, b)
            return c.length, c.max_curvature
        out.append((f"from_poses({label}) + length + max_curvature", best_ns(single, loops, repeat), "ns/call"))
    h = phfast.PHQuintic.hermite
    out.append(("PHQuintic.hermite(4 tuples)",
                best_ns(lambda: h((0.0, 0.0), (4.0, 1.0), (2.0, 3.0), (1.0, -2.0)), loops, repeat), "ns/call"))
    out.append(("Pose.distance_to(tuple)", best_ns(lambda: ps.distance_to(g), loops, repeat), "ns/call"))

    n = 2_000 if quick else 20_000
    rng = np.random.default_rng(7)
    S = np.column_stack([rng.uniform(-100, 100, n), rng.uniform(-100, 100, n), rng.uniform(0, 6.28, n)])
    G = np.column_stack([rng.uniform(-100, 100, n), rng.uniform(-100, 100, n), rng.uniform(0, 6.28, n)])
    St, Gt = [tuple(r) for r in S.tolist()], [tuple(r) for r in G.tolist()]
    for label, a, b in (("ndarray (N, 3)", S, G), ("list of tuples", St, Gt)):
        t = best_ns(lambda: phfast.poses_batch(a, b), 1, repeat) / n
        out.append((f"poses_batch({label}), N={n}", t, "ns/row"))
    P0 = [tuple(r) for r in S[:, :2].tolist()]
    P5 = [tuple(r) for r in G[:, :2].tolist()]
    D = [(1.0, 0.5)] * n
    for label, a, b, d in (("ndarray (N, 2)", S[:, :2].copy(), G[:, :2].copy(), np.array(D)),
                           ("list of tuples", P0, P5, D)):
        t = best_ns(lambda: phfast.hermite_batch(a, b, d, d), 1, repeat) / n
        out.append((f"hermite_batch({label}), N={n}", t, "ns/row"))
    return out


def sampling(repeat: int, quick: bool) -> list[tuple[str, float, str]]:
    import phfast

    rng = np.random.default_rng(11)
    nc, m = (1_000, 1_000) if quick else (10_000, 1_000)
    S = np.column_stack([rng.uniform(-100, 100, nc), rng.uniform(-100, 100, nc), rng.uniform(0, 6.28, nc)])
    G = np.column_stack([rng.uniform(-100, 100, nc), rng.uniform(-100, 100, nc), rng.uniform(0, 6.28, nc)])
    batch = phfast.poses_batch(S, G)
    ts = np.linspace(0.0, 1.0, m)
    out = []
    batch.point(ts[:10])
    out.append((f"QuinticBatch.point: {nc} curves x {m}", best_ns(lambda: batch.point(ts), 1, repeat) / (nc * m),
                "ns/point"))
    small = phfast.poses_batch(S[:1000], G[:1000])
    t200 = np.linspace(0.0, 1.0, 200)
    out.append(("QuinticBatch.point: 1000 curves x 200", best_ns(lambda: small.point(t200), 1, repeat) / 2e5,
                "ns/point"))
    c = batch[0]
    for mm in ((10_000, 100_000) if quick else (1_000, 1_000_000, 10_000_000)):
        tt = np.linspace(0.0, 1.0, mm)
        loops = max(1, 100_000 // mm)
        out.append((f"PHQuintic.point: M={mm}", best_ns(lambda: c.point(tt), loops, repeat) / mm, "ns/point"))
    mm = 100_000 if quick else 1_000_000
    out.append((f"PHQuintic.sample({mm}, 'param')", best_ns(lambda: c.sample(mm, "param"), 1, repeat) / mm,
                "ns/point"))
    out.append((f"PHQuintic.sample({mm}) (arc)", best_ns(lambda: c.sample(mm), 1, repeat) / mm, "ns/point"))
    path = phfast.PHPath.through_poses([(0, 0, 0), (10, 5, 1), (20, 0, 0), (30, 3, 0.5)])
    mp = mm // 10
    out.append((f"PHPath.sample({mp})", best_ns(lambda: path.sample(mp), 1, repeat) / mp, "ns/point"))
    ss = np.linspace(0.0, path.length, mp)
    out.append((f"PHPath.point_at_length: M={mp}", best_ns(lambda: path.point_at_length(ss), 1, repeat) / mp,
                "ns/point"))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--threads", default="1,2", help="thread counts for the sampling figures")
    ap.add_argument("--_sampling-child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args._sampling_child:
        print(json.dumps(sampling(args.repeat, args.quick)))
        return 0

    import phfast

    print(f"# phfast {phfast.__version__} from {os.path.dirname(phfast.__file__)}; best of {args.repeat}\n")
    print("| call (1 thread) | cost |")
    print("|---|---:|")
    for label, v, unit in calls(args.repeat, args.quick):
        print(f"| {label} | {v:.0f} {unit} |")
    threads = [t.strip() for t in args.threads.split(",") if t.strip()]
    results = {}
    for t in threads:
        cmd = [sys.executable, os.path.abspath(__file__), "--_sampling-child", "--repeat", str(args.repeat)]
        if args.quick:
            cmd.append("--quick")
        r = subprocess.run(cmd, capture_output=True, text=True, env={**os.environ, "RAYON_NUM_THREADS": t}, check=True)
        results[t] = json.loads(r.stdout)
    print("\n| sampling | " + " | ".join(f"{t} thread(s)" for t in threads) + " |")
    print("|---|" + "---:|" * len(threads))
    for i, (label, _, unit) in enumerate(results[threads[0]]):
        cells = [f"{results[t][i][1]:.2f} {unit} ({1e3 / results[t][i][1]:.0f} M/s)" for t in threads]
        print(f"| {label} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
