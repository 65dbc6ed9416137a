"""phfast vs a plain numpy reference, side by side in one run.

    python benches/compare_numpy.py [--quick] [--repeat K] [--seed S]

Measures (best of K runs, ``time.perf_counter``):

(a) one Python call building a curve from two poses and reading its length and
    max curvature (µs per call; the numpy reference handles a single pair as a
    batch of one);
(b) a batch of 100 000 pose pairs with lengths and exact max curvature (curves/s);
(c) 1 000 points on each of 10 000 curves (points/s; curve construction excluded).

Then checks that the two implementations agree: same selected branch, lengths to
a relative 1e-9, max curvature to a relative 1e-6 where both chose the same
branch, points to 1e-9 of the curve's size. Prints Markdown tables.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy_reference as ref  # noqa: E402
import phfast  # noqa: E402


def best_of(k: int, fn, *args):
    """Least wall time of ``k`` runs of ``fn(*args)`` and the last result."""
    best, out = float("inf"), None
    for _ in range(k):
        t0 = time.perf_counter()
        out = fn(*args)
        best = min(best, time.perf_counter() - t0)
    return best, out


def random_pairs(rng: np.random.Generator, n: int, extent: float = 100.0):
    """``n`` pose pairs: positions uniform in a square, headings uniform."""
    def poses():
        return np.column_stack([rng.uniform(-extent, extent, n), rng.uniform(-extent, extent, n),
                                rng.uniform(0.0, 2.0 * np.pi, n)])
    return poses(), poses()


def grid_pairs():
    """Structured pairs: start at the origin, goal on an integer grid, headings in
    steps of 15 degrees. Rich in symmetric configurations (selection ties)."""
    hs = np.deg2rad(np.arange(0, 360, 15))
    pos = [(x, y) for x in range(-3, 4) for y in range(-3, 4) if (x, y) != (0, 0)]
    starts, goals = [], []
    for a in hs:
        for b in hs:
            for x, y in pos:
                starts.append((0.0, 0.0, a))
                goals.append((float(x), float(y), b))
    return np.array(starts), np.array(goals)


# ----------------------------------------------------------------------------- workloads

def ph_single(pairs):
    for s, g in pairs:
        c = phfast.PHQuintic.from_poses(s, g)
        c.length, c.max_curvature
    return c


def np_single(pairs):
    for s, g in pairs:
        c = ref.from_poses(s, g)
        float(c.length[0]), float(c.max_curvature[0])
    return c


def ph_batch(starts, goals):
    b = phfast.poses_batch(starts, goals)
    return b, b.length, b.max_curvature


def np_batch(starts, goals):
    c = ref.poses_batch(starts, goals)
    return c, c.length, c.max_curvature


# ----------------------------------------------------------------------------- agreement

def same_branch(w_ph: np.ndarray, w_np: np.ndarray) -> np.ndarray:
    """Rows where both chose the same interpolant (``w`` and ``-w`` are one curve)."""
    scale = np.max(np.abs(w_ph), axis=1)
    diff = np.minimum(np.max(np.abs(w_ph - w_np), axis=1), np.max(np.abs(w_ph + w_np), axis=1))
    return diff <= 1e-9 * scale


def agreement(name, starts, goals, b, L_ph, K_ph, c, L_np, K_np, out_rows, details):
    n = len(starts)
    same = same_branch(np.asarray(b.w), c.w)
    rel_L = np.abs(L_ph - L_np) / np.abs(L_ph)
    # curvature: relative 1e-6, with an absolute floor for (numerically) straight
    # curves whose max |kappa| is round-off (~1e-16 / length)
    both_inf = np.isinf(K_ph) & np.isinf(K_np)
    with np.errstate(invalid="ignore"):
        err_K = np.abs(K_ph - K_np)
        tol_K = 1e-6 * np.maximum(np.abs(K_ph), np.abs(K_np)) + 1e-12 / L_ph
        ok_K = both_inf | (err_K <= tol_K)
        rel_K = np.where(both_inf, 0.0, err_K / np.maximum(np.abs(K_ph), np.abs(K_np)))
    finite = same & ~both_inf & (np.maximum(K_ph, K_np) > 1e-9 / L_ph)
    out_rows.append((
        name, n,
        f"{same.mean():.6f} ({(~same).sum()} differ)",
        f"{np.mean(rel_L[same] <= 1e-9):.6f} (max rel {np.max(rel_L[same], initial=0):.1e})",
        f"{np.mean(ok_K[same]):.6f} (max rel {np.max(rel_K[finite], initial=0):.1e})",
    ))
    for i in np.nonzero(~same)[0][:5]:
        cand = c.candidates[i]
        w = np.asarray(b.w)[i]
        j = int(np.argmin(np.minimum(np.abs(cand - w).max(1), np.abs(cand + w).max(1))))
        _, rot, reg = ref.select(cand[None])
        details.append(
            f"- {name} row {i}: start={tuple(np.round(starts[i], 12))} goal={tuple(np.round(goals[i], 12))}: "
            f"phfast chose candidate {j}, numpy {c.index[i]}; rotation indices {np.round(rot[0], 12).tolist()}, "
            f"regular {reg[0].tolist()}")
    return same


# ----------------------------------------------------------------------------- main

def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller sizes and fewer repeats")
    ap.add_argument("--repeat", type=int, default=None, help="best-of-K (default 5, quick 3)")
    ap.add_argument("--seed", type=int, default=20240601)
    args = ap.parse_args(argv)

    k = args.repeat or (3 if args.quick else 5)
    n_single = 200 if args.quick else 1000
    n_batch = 20_000 if args.quick else 100_000
    n_curves, n_pts = (2_000, 1_000) if args.quick else (10_000, 1_000)
    rng = np.random.default_rng(args.seed)

    threads = os.environ.get("RAYON_NUM_THREADS")
    thread_note = f"RAYON_NUM_THREADS={threads}" if threads else f"os.cpu_count()={os.cpu_count()}"
    print(f"# phfast {phfast.__version__} vs numpy {np.__version__} reference\n")
    print(f"- threads (phfast/rayon): {threads or os.cpu_count()} ({thread_note}); "
          f"batches below PARALLEL_THRESHOLD={phfast.PARALLEL_THRESHOLD} run on one thread")
    print(f"- numpy reference: single-threaded numpy/LAPACK calls except BLAS inside matmul "
          f"(OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', 'unset')})")
    print(f"- {platform.python_implementation()} {platform.python_version()}, {platform.machine()}; "
          f"best of {k}; seed {args.seed}{'; --quick' if args.quick else ''}\n")

    # (a) single call -------------------------------------------------------
    s1, g1 = random_pairs(rng, n_single)
    ph_pairs = [(phfast.Pose(*s), phfast.Pose(*g)) for s, g in zip(s1, g1)]
    np_pairs = [(tuple(s), tuple(g)) for s, g in zip(s1, g1)]
    ph_single(ph_pairs[:10]), np_single(np_pairs[:10])  # warm-up
    t_ph_a, _ = best_of(k, ph_single, ph_pairs)
    t_np_a, _ = best_of(k, np_single, np_pairs)
    us_ph, us_np = 1e6 * t_ph_a / n_single, 1e6 * t_np_a / n_single

    # (b) batch metrics -----------------------------------------------------
    S, G = random_pairs(rng, n_batch)
    ph_batch(S[:1000], G[:1000]), np_batch(S[:1000], G[:1000])  # warm-up
    t_ph_b, (b, L_ph, K_ph) = best_of(k, ph_batch, S, G)
    t_np_b, (c, L_np, K_np) = best_of(k, np_batch, S, G)

    # (c) sampling ----------------------------------------------------------
    Sc, Gc = S[:n_curves], G[:n_curves]
    bc = phfast.poses_batch(Sc, Gc)
    cc = ref.poses_batch(Sc, Gc)
    ts = np.linspace(0.0, 1.0, n_pts)
    bc.point(ts[:10]), cc.point(ts[:10])  # warm-up
    t_ph_c, P_ph = best_of(k, bc.point, ts)
    t_np_c, P_np = best_of(k, cc.point, ts)
    n_points = n_curves * n_pts

    print("## Timings\n")
    print("| benchmark | phfast | numpy reference | phfast/numpy (throughput ratio) |")
    print("|---|---:|---:|---:|")
    print(f"| (a) from_poses + length + max_curvature, one pair | {us_ph:.2f} µs/call | "
          f"{us_np:.1f} µs/call | {us_np / us_ph:.1f}x |")
    print(f"| (b) poses_batch({n_batch}) + length + max_curvature | {n_batch / t_ph_b / 1e6:.3f} M curves/s "
          f"({1e3 * t_ph_b:.1f} ms) | {n_batch / t_np_b / 1e6:.3f} M curves/s ({1e3 * t_np_b:.1f} ms) | "
          f"{t_np_b / t_ph_b:.1f}x |")
    print(f"| (c) point(t): {n_pts} points x {n_curves} curves | {n_points / t_ph_c / 1e6:.1f} M points/s "
          f"({1e3 * t_ph_c:.1f} ms) | {n_points / t_np_c / 1e6:.1f} M points/s ({1e3 * t_np_c:.1f} ms) | "
          f"{t_np_c / t_ph_c:.2f}x |")
    print("\nRatio = phfast throughput / numpy throughput (= numpy time / phfast time); >1 means phfast is faster.\n")
    del P_ph, P_np

    # agreement -------------------------------------------------------------
    rows, details = [], []
    agreement(f"random ({n_batch})", S, G, b, L_ph, K_ph, c, L_np, K_np, rows, details)
    gS, gG = grid_pairs()
    gb, gc = phfast.poses_batch(gS, gG), ref.poses_batch(gS, gG)
    agreement(f"grid ({len(gS)}, 15° headings)", gS, gG, gb, gb.length, gb.max_curvature,
              gc, gc.length, gc.max_curvature, rows, details)
    # single-call path (PHQuintic) against the batch path of the reference
    single = [phfast.PHQuintic.from_poses(p, q) for p, q in ph_pairs]
    c1 = ref.poses_batch(s1, g1)
    w1 = np.array([np.asarray(x.w) for x in single])
    same1 = same_branch(w1, c1.w)
    L1 = np.array([x.length for x in single])
    K1 = np.array([x.max_curvature for x in single])
    ok1 = (np.abs(L1 - c1.length) <= 1e-9 * L1) & (np.abs(K1 - c1.max_curvature) <= 1e-6 * K1 + 1e-12 / L1)
    rows.append((f"single PHQuintic ({n_single})", n_single, f"{same1.mean():.6f} ({(~same1).sum()} differ)",
                 f"{np.mean(ok1[same1]):.6f} (length and kappa)", "(see left)"))
    # points
    P_ph = bc.point(ts[::10])
    P_np = cc.point(ts[::10])
    same_c = same_branch(np.asarray(bc.w), cc.w)
    size = np.abs(cc.control_points()).max(axis=1)[:, None, None]
    pt_err = np.abs(P_ph - P_np)[same_c] / size[same_c]

    # published reference case (PAPER-NOTES 1: Farouki & Dong 2015, Algorithm 952)
    cand = ref.hermite_candidates(np.array([0.8 + 1.4j]), np.array([4.2 + 3.6j]),
                                  np.array([8 - 3j]), np.array([8 - 3j]))
    idx, _, _ = ref.select(cand)
    w_ref = cand[:, idx[0]]
    cp_ref = ref.control_points(np.array([0.8 + 1.4j]), w_ref)[0]
    ph_ref = phfast.PHQuintic.hermite((0.8, 1.4), (4.2, 3.6), (8, -3), (8, -3))
    ref_ok = (abs(cp_ref[2] - (2.837719 + 2.514034j)) < 1e-6 and abs(cp_ref[3] - (2.162281 + 2.485966j)) < 1e-6
              and abs(ref.lengths(w_ref)[0] - 4.824164019) < 1e-9 and abs(ph_ref.length - 4.824164019) < 1e-9
              and bool(same_branch(np.asarray(ph_ref.w)[None], w_ref)[0]))

    print("## Agreement\n")
    print(f"Published case (Farouki & Dong 2015: p2, p3, length 4.824164019): "
          f"numpy reference and phfast {'both reproduce it' if ref_ok else 'MISMATCH'} "
          f"(numpy length {ref.lengths(w_ref)[0]:.9f}, phfast {ph_ref.length:.9f}).\n")
    print("| data | N | same branch selected | lengths within 1e-9 rel (same branch) | "
          "max curvature within 1e-6 rel (same branch) |")
    print("|---|---:|---|---|---|")
    for r in rows:
        print("| " + " | ".join(str(x) for x in r) + " |")
    print(f"\nPoints ({n_curves} curves x {len(ts[::10])} params, same branch): max |difference| / curve size = "
          f"{pt_err.max(initial=0):.1e}")
    if details:
        print("\nSelection disagreements (first few):\n")
        print("\n".join(details))
    else:
        print("\nNo selection disagreements.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
