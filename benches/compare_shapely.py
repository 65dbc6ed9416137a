"""phfast certified clearance vs the shapely polyline route, side by side in one run.

    python benches/compare_shapely.py [--quick] [--repeat K] [--seed S] [--budget SECONDS]

The shapely route is what one would write without phfast: sample each curve to a
1 000-point polyline (``PHQuintic.sample`` / ``QuinticBatch.point``), make a shapely
LineString and take ``shapely.distance`` to the obstacle (the exact 8-gon polygon;
for a circle the distance to its centre minus the radius, clipped at 0, which is
exact for the polyline, unlike ``Point.buffer``'s 32-gon).

Measures (best of K runs, ``time.perf_counter``):

(a) one curve vs one circle and (b) one curve vs one regular 8-gon: µs per curve,
    one Python call per curve (phfast ``PHQuintic.clearance``; shapely route
    including the sampling: ``sample(1000, "param")``, and ``sample(1000)``
    (arc-length uniform) for reference);
(c) 100 000 curves x 10 obstacles (5 circles, 5 8-gons): ``phfast.clearance_matrix``
    (rayon on all cores, and on one thread via chunks below the parallel threshold)
    vs the shapely route vectorised with shapely 2 (``QuinticBatch.point`` in chunks,
    ``shapely.linestrings``, broadcast ``shapely.distance``; single-threaded). If the
    shapely route would exceed ``--budget`` seconds, only a prefix of the curves is
    timed (once) and the time is extrapolated linearly: the table says so.

Agreement (the curve is compared with its own inscribed polyline):

- exact bound: the polyline's vertices lie on the curve, so the certified distance
  must be <= the distance of the sample points + 1e-9;
- the requested check ``phfast <= polyline distance + 1e-9``: not a theorem, because
  a chord cuts the inside of a bend and can come closer to an obstacle there than
  the curve does; it may fail by up to the sampling error bound;
- sampling error bound: every chord of arc length h is within kappa_max h^2 / 8 of
  its arc and vice versa (Hausdorff), so |phfast - polyline| <= e with
  e = kappa_max h_max^2 / 8; h_max = L / 999 for arc-uniform samples and
  h_max <= sigma_max / 999 for parameter-uniform ones, sigma_max = max |w_k|^2
  (the speed |w(t)|^2 is bounded by its Bernstein coefficients).
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import sys
import time

import numpy as np
import shapely

import phfast

N_PTS = 1000


def best_of(k: int, fn, *args):
    """Least wall time of ``k`` runs of ``fn(*args)`` and the last result."""
    best, out = float("inf"), None
    for _ in range(k):
        t0 = time.perf_counter()
        out = fn(*args)
        best = min(best, time.perf_counter() - t0)
    return best, out


# ----------------------------------------------------------------------------- scene

def local_pairs(rng: np.random.Generator, n: int, lo: float, hi: float):
    """``n`` "local planner" pose pairs: start uniform in ``[lo, hi]^2``, heading
    uniform, chord 5-30 m within 1 rad of the heading, goal heading within 1.5 rad
    (the distribution of ``benches/clearance.rs``)."""
    x, y, h = rng.uniform(lo, hi, n), rng.uniform(lo, hi, n), rng.uniform(-np.pi, np.pi, n)
    chord, dirn, dh = rng.uniform(5, 30, n), h + rng.uniform(-1, 1, n), rng.uniform(-1.5, 1.5, n)
    starts = np.column_stack([x, y, h])
    goals = np.column_stack([x + chord * np.cos(dirn), y + chord * np.sin(dirn), h + dh])
    return starts, goals


def octagon(center, r: float, phase: float) -> np.ndarray:
    a = phase + np.arange(8) * np.pi / 4
    return np.column_stack([center[0] + r * np.cos(a), center[1] + r * np.sin(a)])


def scene(rng: np.random.Generator, k: int = 10, extent: float = 100.0):
    """``k`` obstacles on a jittered grid over ``[0, extent]^2``: circles and 8-gons
    alternately, radius / circumradius 2-6 m. Returns the phfast obstacles and
    (circle centres, radii, circle columns, shapely polygons, polygon columns)."""
    side = math.ceil(math.sqrt(k))
    cell = extent / side
    obs, cc, cr, ci, polys, pi = [], [], [], [], [], []
    for i in range(k):
        c = ((i % side + rng.uniform(0.25, 0.75)) * cell, (i // side + rng.uniform(0.25, 0.75)) * cell)
        r = rng.uniform(2, 6)
        if i % 2 == 0:
            obs.append(phfast.Circle(c, r))
            cc.append(c), cr.append(r), ci.append(i)
        else:
            v = octagon(c, r, rng.uniform(0, 2 * np.pi))
            obs.append(phfast.Polygon(v))
            polys.append(shapely.Polygon(v)), pi.append(i)
    return obs, (np.array(cc), np.array(cr), np.array(ci), np.array(polys, dtype=object), np.array(pi))


# ----------------------------------------------------------------------------- error bounds

def sampling_error_param(batch) -> np.ndarray:
    """Bound on the Hausdorff distance curve <-> polyline through N_PTS
    parameter-uniform samples, per curve."""
    sigma_max = np.max(np.abs(np.asarray(batch.w)) ** 2, axis=1)
    h = sigma_max / (N_PTS - 1)
    return np.asarray(batch.max_curvature) * h * h / 8


def sampling_error_arc(curve) -> float:
    h = curve.length / (N_PTS - 1)
    return curve.max_curvature * h * h / 8


# ----------------------------------------------------------------------------- single-curve workloads

def ph_single(curves, obstacle):
    return np.array([c.clearance(obstacle).distance for c in curves])


def shp_single_circle(curves, center, r, uniform):
    pt = shapely.Point(center)
    out = np.empty(len(curves))
    for i, c in enumerate(curves):
        line = shapely.linestrings(c.sample(N_PTS, uniform))
        out[i] = max(shapely.distance(line, pt) - r, 0.0)
    return out


def shp_single_polygon(curves, poly, uniform):
    out = np.empty(len(curves))
    for i, c in enumerate(curves):
        out[i] = shapely.distance(shapely.linestrings(c.sample(N_PTS, uniform)), poly)
    return out


def single_points_distance(curves, center=None, r=None, poly=None):
    """Distance of the arc-uniform sample points themselves (exact upper bound on
    the true clearance)."""
    out = np.empty(len(curves))
    for i, c in enumerate(curves):
        p = c.sample(N_PTS)
        if poly is None:
            out[i] = max(np.min(np.hypot(p[:, 0] - center[0], p[:, 1] - center[1])) - r, 0.0)
        else:
            out[i] = shapely.distance(shapely.multipoints(p), poly)
    return out


# ----------------------------------------------------------------------------- batch workloads

def shp_matrix(batch_chunks, geo, n_obs: int, deadline: float | None = None):
    """The shapely route over a list of QuinticBatch chunks; stops after the
    chunk that passes ``deadline`` (perf_counter). Returns (distances of the
    processed curves, number processed)."""
    cc, cr, ci, polys, pi = geo
    ts = np.linspace(0.0, 1.0, N_PTS)
    centres = shapely.points(cc)
    rows = []
    for b in batch_chunks:
        lines = shapely.linestrings(b.point(ts))
        d = np.empty((len(b), n_obs))
        d[:, ci] = np.maximum(shapely.distance(lines[:, None], centres[None, :]) - cr[None, :], 0.0)
        d[:, pi] = shapely.distance(lines[:, None], polys[None, :])
        rows.append(d)
        if deadline is not None and time.perf_counter() > deadline:
            break
    d = np.concatenate(rows)
    return d, len(d)


def points_matrix(batch, geo, n_obs: int) -> np.ndarray:
    """Distances of the parameter-uniform sample points themselves (exact upper
    bound on the true clearance)."""
    cc, cr, ci, polys, pi = geo
    P = batch.point(np.linspace(0.0, 1.0, N_PTS))
    d = np.empty((len(batch), n_obs))
    for j, (c, r) in zip(ci, zip(cc, cr)):
        d[:, j] = np.maximum(np.min(np.hypot(P[..., 0] - c[0], P[..., 1] - c[1]), axis=1) - r, 0.0)
    mp = shapely.multipoints(P)
    d[:, pi] = shapely.distance(mp[:, None], polys[None, :])
    return d


def agreement_row(name, ph, poly, err, pts=None):
    """Agreement of phfast distances with the polyline (and sample-point) ones."""
    err = np.broadcast_to(np.asarray(err, dtype=float), np.shape(ph)).ravel()
    ph, poly = np.asarray(ph).ravel(), np.asarray(poly).ravel()
    excess = ph - poly
    ok_le = excess <= 1e-9
    ok_err = np.abs(excess) <= err + 1e-9
    both_zero = np.sum((ph == 0) & (poly == 0))
    hit_mismatch = np.sum((ph == 0) != (poly == 0))
    row = [
        name, f"{ph.size}",
        f"{ok_le.sum()}/{ph.size} (max excess {max(excess.max(initial=0), 0):.1e} m)",
        f"{ok_err.sum()}/{ph.size} (max abs diff {np.abs(excess).max(initial=0):.1e}, max bound {err.max(initial=0):.1e} m)",
        f"{both_zero} both 0, {hit_mismatch} differ",
    ]
    if pts is not None:
        pts = np.asarray(pts).ravel()
        row.append(f"{np.sum(ph <= pts + 1e-9)}/{pts.size} (max excess {max((ph - pts).max(initial=0), 0):.1e} m)")
    else:
        row.append("-")
    return row


# ----------------------------------------------------------------------------- main

def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller sizes and fewer repeats")
    ap.add_argument("--repeat", type=int, default=None, help="best-of-K (default 5, quick 3)")
    ap.add_argument("--seed", type=int, default=20240601)
    ap.add_argument("--budget", type=float, default=None,
                    help="max seconds for one shapely batch run before extrapolating (default 60, quick 10)")
    args = ap.parse_args(argv)

    k = args.repeat or (3 if args.quick else 5)
    n_single = 200 if args.quick else 1000
    n_batch = 20_000 if args.quick else 100_000
    budget = args.budget or (10.0 if args.quick else 60.0)
    n_check = 2_000 if args.quick else 10_000  # curves for the sample-point check
    rng = np.random.default_rng(args.seed)

    threads = os.environ.get("RAYON_NUM_THREADS")
    print(f"# phfast {phfast.__version__} certified clearance vs shapely {shapely.__version__} "
          f"(GEOS {shapely.geos_version_string}) polyline route\n")
    print(f"- threads (phfast/rayon): {threads or os.cpu_count()} "
          f"({'RAYON_NUM_THREADS=' + threads if threads else 'os.cpu_count()'}); shapely: one thread")
    print(f"- polylines of {N_PTS} points per curve; {platform.python_implementation()} "
          f"{platform.python_version()}, {platform.machine()}; best of {k}; seed {args.seed}"
          f"{'; --quick' if args.quick else ''}")
    if hasattr(os, "getloadavg"):
        print(f"- load average at start: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores (wall-clock figures; "
              f"other processes on the cores inflate them, the all-core phfast ones most)")
    print()

    # (a), (b): curves around one obstacle at (20, 20) -----------------------------
    centre = (20.0, 20.0)
    S1, G1 = local_pairs(rng, n_single, 0.0, 40.0)
    single = phfast.poses_batch(S1, G1).to_list()
    circle = phfast.Circle(centre, 4.0)
    oct_v = octagon(centre, 4.0, 0.3)
    poly_ph, poly_shp = phfast.Polygon(oct_v), shapely.Polygon(oct_v)

    ph_single(single[:10], circle), shp_single_circle(single[:10], centre, 4.0, "param")  # warm-up
    t_ph_c, d_ph_c = best_of(k, ph_single, single, circle)
    t_sh_c, d_sh_c = best_of(k, shp_single_circle, single, centre, 4.0, "param")
    t_sa_c, d_sa_c = best_of(k, shp_single_circle, single, centre, 4.0, "arc")
    t_ph_p, d_ph_p = best_of(k, ph_single, single, poly_ph)
    t_sh_p, d_sh_p = best_of(k, shp_single_polygon, single, poly_shp, "param")
    t_sa_p, d_sa_p = best_of(k, shp_single_polygon, single, poly_shp, "arc")
    t_samp, _ = best_of(k, lambda: [c.sample(N_PTS, "param") for c in single])
    t_samp_arc, _ = best_of(k, lambda: [c.sample(N_PTS) for c in single])
    us = lambda t: 1e6 * t / n_single  # noqa: E731
    hit_c, hit_p = np.mean(d_ph_c == 0), np.mean(d_ph_p == 0)

    # (c): batch ----------------------------------------------------------------
    obs, geo = scene(rng)
    S, G = local_pairs(rng, n_batch, 0.0, 100.0)
    batch = phfast.poses_batch(S, G)
    chunk = 1000  # below PARALLEL_THRESHOLD / 4 rows: clearance_matrix runs on the calling thread
    chunks = [phfast.poses_batch(S[i:i + chunk], G[i:i + chunk]) for i in range(0, n_batch, chunk)]
    phfast.clearance_matrix(chunks[0], obs)  # warm-up
    t_ph_m, D_ph = best_of(k, phfast.clearance_matrix, batch, obs)
    t_ph_1, _ = best_of(max(1, k // 2), lambda: [phfast.clearance_matrix(b, obs) for b in chunks])
    shp_matrix(chunks[:1], geo, len(obs))  # warm-up (and the first estimate)
    t0 = time.perf_counter()
    _, probe = shp_matrix(chunks[:5], geo, len(obs))
    est = (time.perf_counter() - t0) / probe * n_batch
    if est <= budget:
        k_sh = max(1, min(k, int(budget // max(est, 1e-9))))  # repeats that fit in the budget
        t_sh_m, D_sh = best_of(k_sh, lambda: shp_matrix(chunks, geo, len(obs)))
        D_sh, n_sh = D_sh
        t_sh_full, sh_note = t_sh_m, f"all {n_batch} curves, best of {k_sh}"
    else:
        t0 = time.perf_counter()
        D_sh, n_sh = shp_matrix(chunks, geo, len(obs), deadline=t0 + budget)
        t_sh_m = time.perf_counter() - t0
        t_sh_full = t_sh_m * n_batch / n_sh
        sh_note = f"first {n_sh} curves timed once ({t_sh_m:.1f} s), extrapolated x{n_batch / n_sh:.1f}"
    n_pairs = n_batch * len(obs)
    hit_m = np.mean(D_ph == 0)

    print("## Timings\n")
    print("| benchmark | phfast (certified) | shapely route (1 000-pt polyline) | ratio shapely/phfast |")
    print("|---|---:|---:|---:|")
    print(f"| (a) one curve vs one circle ({n_single} curves, {100 * hit_c:.0f} % crossing) | {us(t_ph_c):.2f} µs/curve | "
          f"{us(t_sh_c):.1f} µs/curve (param samples; arc samples {us(t_sa_c):.1f}) | "
          f"{t_sh_c / t_ph_c:.0f}x (arc {t_sa_c / t_ph_c:.0f}x) |")
    print(f"| (b) one curve vs one 8-gon ({n_single} curves, {100 * hit_p:.0f} % crossing) | {us(t_ph_p):.2f} µs/curve | "
          f"{us(t_sh_p):.1f} µs/curve (param samples; arc samples {us(t_sa_p):.1f}) | "
          f"{t_sh_p / t_ph_p:.0f}x (arc {t_sa_p / t_ph_p:.0f}x) |")
    print(f"| (c) clearance_matrix {n_batch} curves x {len(obs)} obstacles ({100 * hit_m:.1f} % of pairs crossing), "
          f"all cores | {1e3 * t_ph_m:.0f} ms ({n_pairs / t_ph_m / 1e6:.2f} M pairs/s) | "
          f"{t_sh_full:.1f} s ({n_pairs / t_sh_full / 1e6:.3f} M pairs/s; {sh_note}) | {t_sh_full / t_ph_m:.0f}x |")
    print(f"| (c') same, phfast on one thread (chunks of {chunk} curves) | {1e3 * t_ph_1:.0f} ms "
          f"({n_pairs / t_ph_1 / 1e6:.2f} M pairs/s) | (as above, one thread) | {t_sh_full / t_ph_1:.0f}x |")
    print(f"\nSampling alone (in the shapely figures of (a), (b)): `sample({N_PTS}, 'param')` {us(t_samp):.1f} µs/curve, "
          f"`sample({N_PTS})` (arc-length uniform) {us(t_samp_arc):.1f} µs/curve.")
    print("Ratio = shapely-route time / phfast time; >1 means phfast is faster. "
          "(a), (b): one Python call per curve on both sides.\n")

    # agreement -------------------------------------------------------------
    err_arc = np.array([sampling_error_arc(c) for c in single])
    err_par1 = sampling_error_param(phfast.poses_batch(S1, G1))
    rows = [
        agreement_row("(a) circle, param samples", d_ph_c, d_sh_c, err_par1),
        agreement_row("(a) circle, arc samples", d_ph_c, d_sa_c, err_arc,
                      single_points_distance(single, center=centre, r=4.0)),
        agreement_row("(b) 8-gon, param samples", d_ph_p, d_sh_p, err_par1),
        agreement_row("(b) 8-gon, arc samples", d_ph_p, d_sa_p, err_arc, single_points_distance(single, poly=poly_shp)),
    ]
    err_m = sampling_error_param(batch)[:n_sh, None] * np.ones((1, len(obs)))
    nc = min(n_check, n_sh)
    sub = phfast.poses_batch(S[:nc], G[:nc])
    pts_m = points_matrix(sub, geo, len(obs))
    rows.append(agreement_row(f"(c) matrix, {n_sh} curves x {len(obs)}", D_ph[:n_sh], D_sh, err_m))
    rows.append(agreement_row(f"(c) matrix, first {nc} curves, with sample points", D_ph[:nc], D_sh[:nc], err_m[:nc], pts_m))

    print("## Agreement\n")
    print("| data | pairs | phfast <= polyline + 1e-9 | \\|phfast - polyline\\| <= sampling bound | "
          "crossing (distance 0) | phfast <= sample points + 1e-9 (exact bound) |")
    print("|---|---:|---|---|---|---|")
    for r in rows:
        print("| " + " | ".join(r) + " |")
    D_sub = D_ph[:n_sh]
    bad = np.argwhere(D_sub - D_sh > 1e-9)
    if len(bad):
        i, j = bad[np.argmax((D_sub - D_sh)[tuple(bad.T)])]
        print(f"\nLargest `phfast > polyline` case: curve {i} (start {np.round(S[i], 6).tolist()}, goal "
              f"{np.round(G[i], 6).tolist()}) vs obstacle {j} ({type(obs[j]).__name__}): phfast {D_sub[i, j]:.9f}, "
              f"polyline {D_sh[i, j]:.9f}, sampling bound {err_m[i, j]:.1e} m (a chord inside a bend).")
    print(f"\nMedian sampling bound: batch {np.median(err_m[:, 0]):.1e} m (param samples), "
          f"single {np.median(err_arc):.1e} m (arc samples).")
    return 0


if __name__ == "__main__":
    sys.exit(main())
