"""Spatial PH quintics between poses with the three metrics (issue 14, performance).

    python benches/bench_spatial.py [--rows N] [--repeat K]

In one run: one call (``SpatialPHQuintic.from_poses`` + ``length`` + ``max_curvature`` +
``max_torsion``, default rule "cubic"; "equal" and "energy" for reference), the batch
``spatial_poses_batch`` on 1 and 2 threads (one subprocess per thread count,
``RAYON_NUM_THREADS``), and the numpy implementation of the same curves and metrics
(``benches/numpy_spatial.py``, vectorised over the batch), whose results are checked against
phfast's before the ratios are printed. Every figure is the best of K runs
(``time.perf_counter``); the machine's load average is printed with them (figures on a shared
machine are indicative).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


def data(n: int, seed: int = 14) -> tuple[np.ndarray, np.ndarray]:
    """Random pose pairs (x, y, z, heading, pitch), m and rad; no planar rows."""
    rng = np.random.default_rng(seed)

    def rows() -> np.ndarray:
        return np.column_stack([rng.uniform(-50, 50, (n, 3)), rng.uniform(0, 2 * np.pi, n), rng.uniform(-1.2, 1.2, n)])

    return rows(), rows()


def best_s(fn, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def single(repeat: int) -> dict[str, float]:
    from phfast import Pose3, SpatialPHQuintic

    starts, goals = data(64, seed=3)
    pairs = [(Pose3(*s), Pose3(*g)) for s, g in zip(starts, goals)]
    out = {}
    for rule, loops in (("cubic", 20), ("equal", 2), ("energy", 1)):

        def run() -> None:
            for _ in range(loops):
                for s, g in pairs:
                    c = SpatialPHQuintic.from_poses(s, g, angles=rule)
                    c.length, c.max_curvature, c.max_torsion

        out[rule] = 1e6 * best_s(run, repeat) / (loops * len(pairs))
    return out


def batch_child(rows: int, repeat: int) -> None:
    """Run in a subprocess (RAYON_NUM_THREADS set): prints ns per row as JSON."""
    from phfast import spatial_poses_batch

    starts, goals = data(rows)
    t = best_s(lambda: spatial_poses_batch(starts, goals), repeat)
    print(json.dumps({"ns_per_row": 1e9 * t / rows}))


def batch(rows: int, repeat: int, threads: int) -> float:
    env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
    cmd = [sys.executable, os.path.abspath(__file__), "--child", "--rows", str(rows), "--repeat", str(repeat)]
    res = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
    return float(json.loads(res.stdout.strip().splitlines()[-1])["ns_per_row"])


def numpy_side(rows: int, repeat: int) -> tuple[float, dict[str, float]]:
    """ns per row of the numpy implementation, and its largest differences from phfast."""
    import numpy_spatial as ns
    from phfast import spatial_poses_batch

    starts, goals = data(rows)

    def run() -> tuple[np.ndarray, ...]:
        a, _, ang = ns.cubic_generators(starts, goals)
        return (ang, *ns.metrics(a))

    t = best_s(run, repeat)
    ang, length, kappa, tau = run()
    b = spatial_poses_batch(starts, goals)
    diff = {
        "angles (rad)": float(np.max(np.abs(np.angle(np.exp(1j * (ang - b.angles)))))),
        "length (rel)": float(np.max(np.abs(length - b.length) / b.length)),
        "max_curvature (rel)": float(np.max(np.abs(kappa - b.max_curvature) / b.max_curvature)),
        "max_torsion (rel)": float(np.max(np.abs(tau - b.max_torsion) / np.maximum(b.max_torsion, 1e-300))),
    }
    # The worst torsion row judged by a third computation: dense sampling refined by golden section.
    i = int(np.argmax(np.abs(tau - b.max_torsion) / np.maximum(b.max_torsion, 1e-300)))
    diff["max_torsion, worst row: dense refinement vs phfast (rel)"] = abs(dense_max_torsion(b[i]) - b.max_torsion[i]) / b.max_torsion[i]
    diff["max_torsion, worst row: dense refinement vs numpy (rel)"] = abs(dense_max_torsion(b[i]) - tau[i]) / b.max_torsion[i]
    return 1e9 * t / rows, diff


def dense_max_torsion(curve) -> float:
    """max |tau| (1/m) of one curve: 200 001 samples, the best refined by golden section."""
    t = np.linspace(0.0, 1.0, 200_001)
    f = np.abs(curve.torsion(t))
    j = int(np.argmax(f))
    lo, hi = t[max(j - 1, 0)], t[min(j + 1, len(t) - 1)]
    for _ in range(100):
        m1, m2 = lo + 0.382 * (hi - lo), lo + 0.618 * (hi - lo)
        if abs(curve.torsion(m1)) < abs(curve.torsion(m2)):
            lo = m1
        else:
            hi = m2
    return max(float(f[j]), abs(float(curve.torsion(0.5 * (lo + hi)))))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rows", type=int, default=200_000)
    ap.add_argument("--numpy-rows", type=int, default=20_000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.rows < 1 or a.repeat < 1 or a.numpy_rows < 1:
        ap.error("--rows, --numpy-rows and --repeat must be positive")
    if a.child:
        batch_child(a.rows, a.repeat)
        return
    print(f"load average before: {os.getloadavg()}")
    one = single(a.repeat)
    for rule, us in one.items():
        print(f"one call + length + max curvature + max torsion, angles={rule!r}: {us:9.2f} us")
    per_row = {k: batch(a.rows, a.repeat, k) for k in (1, 2)}
    for k, v in per_row.items():
        print(f"spatial_poses_batch, {k} thread(s), {a.rows} rows: {v:8.1f} ns/row = {1e3 / v:6.2f} M curves/s")
    np_ns, diff = numpy_side(a.numpy_rows, a.repeat)
    print(f"numpy (benches/numpy_spatial.py), {a.numpy_rows} rows: {np_ns:8.1f} ns/row = {1e3 / np_ns:6.3f} M curves/s")
    print("numpy vs phfast, largest difference: " + ", ".join(f"{k} {v:.1e}" for k, v in diff.items()))
    print(f"ratios: numpy / phfast batch = {np_ns / per_row[1]:.1f} x (1 thread), {np_ns / per_row[2]:.1f} x (2 threads); "
          f"2-thread speed-up {per_row[1] / per_row[2]:.2f}; one call / batch row (1 thread) = {1e3 * one['cubic'] / per_row[1]:.1f}")
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
