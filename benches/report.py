"""The benchmark report: phfast and its peers side by side in one run.

    python benches/report.py [--quick] [--sweep] [--out benches/README.md] [--json benches/report.json]

Installs nothing. Peers (numpy, pyclothoids, bezier, shapely) are optional:
a missing one gets "not installed" in its cells (``pip install ".[bench]"``).
phfast is measured in two subprocesses, ``RAYON_NUM_THREADS=1`` and ``=2``
(rayon's pool is sized at first use), the peers in this process; every
figure of one report comes from the same run. Timing: each sample repeats
the work until it lasts >= 0.2 s (``--quick``: 0.02 s), the best of k
samples (``time.perf_counter_ns``) divided by the repetitions.

phfast's calls are all in ``report_api.py``, the peers' in
``report_peers.py``, the tables in ``report_render.py``; the items (what is
timed, on which inputs) are defined here.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import report_api as api  # noqa: E402
import report_peers as peers  # noqa: E402
import report_render as render  # noqa: E402

THREADS = (1, 2)
CIRCLE_CENTER, CIRCLE_R = (20.0, 20.0), 4.0


# ----------------------------------------------------------------------------- timing

def per_call(fn, min_sample: float, k: int, units: int = 1) -> float:
    """Seconds per unit of work: ``fn()`` does ``units`` units; each of ``k``
    samples repeats it until the sample lasts >= ``min_sample`` s; best sample."""
    t0 = time.perf_counter_ns()
    fn()  # warm-up, and the repetition count
    one = max(time.perf_counter_ns() - t0, 1) * 1e-9
    reps = max(1, math.ceil(min_sample / one))
    best = math.inf
    for _ in range(k):
        t0 = time.perf_counter_ns()
        for _ in range(reps):
            fn()
        best = min(best, (time.perf_counter_ns() - t0) * 1e-9 / reps)
    return best / units


# ----------------------------------------------------------------------------- inputs

def sizes(quick: bool) -> dict[str, int]:
    if quick:
        return dict(batch=10_000, single=200, curves=2_000, points=500, m_single=1_000, clear=10, clear_shapely=4)
    return dict(batch=100_000, single=1_000, curves=10_000, points=1_000, m_single=1_000, clear=200, clear_shapely=40)


def random_pairs(n: int, seed: int, extent: float = 100.0) -> tuple[np.ndarray, np.ndarray]:
    """``n`` pose pairs (x, y, heading): positions uniform in a square, any heading."""
    rng = np.random.default_rng(seed)

    def poses():
        return np.column_stack([rng.uniform(-extent, extent, n), rng.uniform(-extent, extent, n),
                                rng.uniform(0.0, 2.0 * np.pi, n)])
    return poses(), poses()


def local_pairs(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """``compare_shapely.py``'s "local planner" pairs around (20, 20): start in
    [0, 40]^2, chord 5-30 m within 1 rad of the heading, goal heading within 1.5 rad."""
    rng = np.random.default_rng(seed)
    x, y, h = rng.uniform(0, 40, n), rng.uniform(0, 40, n), rng.uniform(-np.pi, np.pi, n)
    chord, dirn, dh = rng.uniform(5, 30, n), h + rng.uniform(-1, 1, n), rng.uniform(-1.5, 1.5, n)
    return (np.column_stack([x, y, h]),
            np.column_stack([x + chord * np.cos(dirn), y + chord * np.sin(dirn), h + dh]))


def octagon(center, r: float, phase: float = 0.3) -> np.ndarray:
    a = phase + np.arange(8) * np.pi / 4
    return np.column_stack([center[0] + r * np.cos(a), center[1] + r * np.sin(a)])


# ----------------------------------------------------------------------------- phfast (worker)

def measure_phfast(quick: bool) -> dict[str, float]:
    """Every phfast figure (seconds per unit), in this process's thread count."""
    sz, (ms, k) = sizes(quick), ((0.02, 3) if quick else (0.2, 5))
    out: dict[str, float] = {}
    S, G = random_pairs(sz["batch"], 1)
    out["batch"] = per_call(lambda: api.batch_metrics(S, G), ms, k, len(S))
    out["batch_lazy"] = per_call(lambda: api.batch_metrics_lazy(S, G), ms, k, len(S))
    s1, g1 = random_pairs(sz["single"], 2)
    tup = [(tuple(a), tuple(b)) for a, b in zip(s1.tolist(), g1.tolist())]
    pos = list(zip(api.make_poses(s1), api.make_poses(g1)))
    for name, pairs in (("pose", pos), ("tuple", tup)):
        out[f"single_{name}"] = per_call(lambda p=pairs: [api.single_metrics(a, b) for a, b in p], ms, k, len(pairs))
        out[f"build_{name}"] = per_call(lambda p=pairs: [api.single_curve(a, b) for a, b in p], ms, k, len(pairs))
    batch = api.make_batch(*random_pairs(sz["curves"], 3))
    ts = np.linspace(0.0, 1.0, sz["points"])
    out["sample_batch"] = per_call(lambda: api.batch_points(batch, ts), ms, k, len(batch) * len(ts))
    one = batch[0]
    ts1 = np.linspace(0.0, 1.0, sz["m_single"])
    out["sample_single"] = per_call(lambda: api.curve_points(one, ts1), ms, k, len(ts1))
    curves = api.make_batch(*local_pairs(sz["clear"], 4)).to_list()
    for name, obs in (("circle", api.circle(CIRCLE_CENTER, CIRCLE_R)),
                      ("octagon", api.polygon(octagon(CIRCLE_CENTER, CIRCLE_R)))):
        out[f"clear_{name}"] = per_call(lambda o=obs: [api.clearance_distance(c, o) for c in curves], ms, k, len(curves))
    paths, speeds = api.swarm_paths()
    out["separation_cutoff"] = per_call(lambda: api.separation(paths, speeds, 10.0), ms, k)
    out["separation_all"] = per_call(lambda: api.separation(paths, speeds, None), ms, max(1, k - 2))
    return out


def run_workers(quick: bool) -> dict[int, dict[str, float]]:
    """``measure_phfast`` in a subprocess per thread count."""
    res = {}
    for n in THREADS:
        env = dict(os.environ, RAYON_NUM_THREADS=str(n))
        cmd = [sys.executable, str(Path(__file__).resolve()), "--worker"] + (["--quick"] if quick else [])
        proc = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
        res[n] = json.loads(proc.stdout.strip().splitlines()[-1])
    return res


# ----------------------------------------------------------------------------- peers

def measure_peers(quick: bool, have: dict[str, str | None]) -> tuple[dict[str, float | None], dict[str, str]]:
    """Each peer's seconds per unit on the same inputs (None: not installed),
    and the agreement notes (peers against phfast, computed untimed)."""
    sz, (ms, k) = sizes(quick), ((0.02, 3) if quick else (0.2, 5))
    t: dict[str, float | None] = {}
    notes: dict[str, str] = {}
    S, G = random_pairs(sz["batch"], 1)
    L_ph, K_ph = api.batch_metrics(S, G)
    n_np = min(len(S), 20_000)  # the numpy batch is slow; a prefix (curves/s does not depend on N here)
    t["numpy_batch"] = per_call(lambda: peers.numpy_batch(S[:n_np], G[:n_np]), ms, k, n_np)
    L_np, _ = peers.numpy_batch(S[:n_np], G[:n_np])
    notes["batch_numpy"] = f"lengths equal phfast's to {np.max(np.abs(L_np - L_ph[:n_np]) / L_ph[:n_np]):.0e} rel"
    if have["pyclothoids"]:
        t["clothoid_batch"] = per_call(lambda: peers.clothoid_batch(S, G), ms, k, len(S))
        L_cl, K_cl = peers.clothoid_batch(S, G)
        notes["batch_clothoid"] = (f"a different curve (clothoid): median length / phfast's "
                                   f"{np.median(L_cl / L_ph):.3f}, median max-curvature ratio {np.median(K_cl / K_ph):.2f}")
    else:
        t["clothoid_batch"] = None
    s1, g1 = random_pairs(sz["single"], 2)
    tup = [(tuple(a), tuple(b)) for a, b in zip(s1.tolist(), g1.tolist())]
    few = tup[:max(20, len(tup) // 20)]
    t["numpy_single"] = per_call(lambda: [peers.numpy_single(a, b) for a, b in few], ms, k, len(few))
    for name, fn in (("clothoid_single", peers.clothoid_single), ("clothoid_single_raw", peers.clothoid_single_raw)):
        t[name] = per_call(lambda f=fn: [f(a, b) for a, b in tup], ms, k, len(tup)) if have["pyclothoids"] else None
    paths, speeds = api.swarm_paths()
    d_cut, d_all = api.separation(paths, speeds, 10.0), api.separation(paths, speeds, None)
    near = d_all < 10.0
    notes["separation"] = (f"{int(near.sum()) // 2} pairs come within 10 m; with the cutoff their distances are "
                           f"{'bitwise equal to' if (d_cut[near] == d_all[near]).all() else 'NOT equal to'} the "
                           f"all-pairs ones, and every other pair gets a value >= 10 m: "
                           f"{bool((d_cut[~near] >= 10.0).all())}")
    measure_sampling(sz, ms, k, have, t, notes)
    measure_clearance(sz, ms, k, have, t, notes)
    return t, notes


def measure_sampling(sz, ms, k, have, t, notes) -> None:
    batch = api.make_batch(*random_pairs(sz["curves"], 3))
    ts = np.linspace(0.0, 1.0, sz["points"])
    cps = np.asarray(batch.control_points)
    t["numpy_points"] = per_call(lambda: peers.numpy_points(cps, ts), ms, k, len(cps) * len(ts))
    size = float(np.max(np.abs(cps)))
    notes["sample_numpy"] = (f"max |numpy - phfast| / coordinate scale "
                             f"{np.max(np.abs(peers.numpy_points(cps, ts) - api.batch_points(batch, ts))) / size:.0e}")
    one = batch[0]
    ts1 = np.linspace(0.0, 1.0, sz["m_single"])
    if have["bezier"]:
        curve = peers.bezier_curve(api.control_points(one))
        t["bezier_points"] = per_call(lambda: peers.bezier_points(curve, ts1), ms, k, len(ts1))
        diff = np.max(np.abs(peers.bezier_points(curve, ts1).T - api.curve_points(one, ts1)))
        notes["sample_bezier"] = f"max |bezier - phfast| {diff:.0e} m (curve size {np.ptp(api.control_points(one)):.0f} m)"
    else:
        t["bezier_points"] = None


def certified_samples(curve) -> tuple[int, float]:
    """Arc-uniform sample count whose inscribed polyline is within phfast's
    certified tolerance of the curve: a chord of arc length h is within
    kappa_max h^2 / 8 of its arc, so h = sqrt(8 tol / kappa_max)."""
    tol = api.certified_tolerance(curve, CIRCLE_CENTER, CIRCLE_R)
    length, kmax = api.curve_length_kmax(curve)
    n = 2 if kmax <= 0 else math.ceil(length * math.sqrt(kmax / (8.0 * tol))) + 1
    return max(n, 2), tol


def measure_clearance(sz, ms, k, have, t, notes) -> None:
    curves = api.make_batch(*local_pairs(sz["clear"], 4)).to_list()
    circle, poly = api.circle(CIRCLE_CENTER, CIRCLE_R), api.polygon(octagon(CIRCLE_CENTER, CIRCLE_R))
    d_c = np.array([api.clearance_distance(c, circle) for c in curves])
    d_p = np.array([api.clearance_distance(c, poly) for c in curves])
    notes["clear_crossing"] = (f"{np.mean(d_c == 0):.0%} of the curves cross the circle, "
                               f"{np.mean(d_p == 0):.0%} the octagon")
    if not have["shapely"]:
        for key in ("shapely_circle", "shapely_octagon", "shapely_buffer", "shapely_circle_1k", "shapely_octagon_1k"):
            t[key] = None
        return
    sub = curves[:sz["clear_shapely"]]
    counts, tols = zip(*(certified_samples(c) for c in sub))
    lines = peers.shapely_lines([api.arc_samples(c, n) for c, n in zip(sub, counts)])
    lines_1k = peers.shapely_lines([api.arc_samples(c, 1000) for c in sub])
    disk, spoly = peers.shapely_disk(CIRCLE_CENTER, CIRCLE_R), peers.shapely_polygon(octagon(CIRCLE_CENTER, CIRCLE_R))
    n = len(sub)
    t["shapely_circle"] = per_call(lambda: peers.shapely_circle_distance(lines, CIRCLE_CENTER, CIRCLE_R), ms, k, n)
    t["shapely_octagon"] = per_call(lambda: peers.shapely_polygon_distance(lines, spoly), ms, k, n)
    t["shapely_buffer"] = per_call(lambda: peers.shapely_buffer_distance(lines, disk), ms, k, n)
    t["shapely_circle_1k"] = per_call(lambda: peers.shapely_circle_distance(lines_1k, CIRCLE_CENTER, CIRCLE_R), ms, k, n)
    t["shapely_octagon_1k"] = per_call(lambda: peers.shapely_polygon_distance(lines_1k, spoly), ms, k, n)
    tol = np.array(tols)
    e_c = np.abs(peers.shapely_circle_distance(lines, CIRCLE_CENTER, CIRCLE_R) - d_c[:n])
    e_p = np.abs(peers.shapely_polygon_distance(lines, spoly) - d_p[:n])
    notes["clear_shapely"] = (f"{n} curves, polylines of {min(counts)}-{max(counts)} points (median "
                              f"{int(np.median(counts))}); |shapely - phfast| max {e_c.max():.0e} m (circle), "
                              f"{e_p.max():.0e} m (octagon), within 2x the tolerance "
                              f"({np.median(tol):.0e} m median) for {np.sum(e_c <= 2 * tol + 1e-12)}/{n} and "
                              f"{np.sum(e_p <= 2 * tol + 1e-12)}/{n}")


# ----------------------------------------------------------------------------- main

def machine(have: dict[str, str | None], args) -> dict[str, object]:
    model = "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        commit = subprocess.run(["git", "-C", str(HERE), "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True, timeout=10).stdout.strip() or "?"
    except (OSError, subprocess.SubprocessError):
        commit = "?"
    import platform

    return dict(date=time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), cpu_count=os.cpu_count(), cpu_model=model,
                load_average=os.getloadavg()[0] if hasattr(os, "getloadavg") else None,
                python=platform.python_version(), phfast=api.version(), commit=commit,
                peers=have, quick=args.quick, label=args.label,
                openblas_threads=os.environ.get("OPENBLAS_NUM_THREADS", "unset"))


def sweep_figure(args) -> dict[str, object]:
    """The 5-degree sweep with ``--sweep``; otherwise a coarse one, reported
    as an estimate only (seconds per heading pair times 72 x 72)."""
    step = 5.0 if args.sweep else 30.0
    n, sec = api.sweep_full(step)
    return dict(step=step, n=n, seconds=sec, full=args.sweep, estimate=sec * (72 * 72) / (n * n))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small sizes, 0.02 s samples (< 60 s in all)")
    ap.add_argument("--sweep", action="store_true", help="run the full 72 x 72 heading sweep (minutes)")
    ap.add_argument("--out", type=Path, default=HERE / "README.md", help="the Markdown report")
    ap.add_argument("--json", type=Path, default=None, help="the JSON figures (default: report.json beside --out)")
    ap.add_argument("--label", default="", help="a line saying what code this measures (e.g. before / after)")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.worker:
        print(json.dumps(measure_phfast(args.quick)))
        return 0
    have = peers.available()
    t_start, load0 = time.perf_counter(), os.getloadavg()[0] if hasattr(os, "getloadavg") else None
    ph = run_workers(args.quick)
    peer_t, notes = measure_peers(args.quick, have)
    sw = sweep_figure(args)
    report = render.build(machine(have, args), sizes(args.quick), ph, peer_t, notes, sw)
    report["meta"]["elapsed_s"] = round(time.perf_counter() - t_start, 1)
    report["meta"]["load_average_start"] = load0
    out_json = args.json or args.out.with_name("report.json")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    out_json.write_text(json.dumps(report, indent=1) + "\n")
    args.out.write_text(render.markdown(report))
    print(f"wrote {args.out} and {out_json} in {report['meta']['elapsed_s']} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
