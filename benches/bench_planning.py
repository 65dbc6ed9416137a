"""Timings of the planners and the swarm against the issues' targets.

Run: python benches/bench_planning.py [--quick] [--no-sweep]

Prints a Markdown table: measured time, target, and the ratio target/measured
(> 1 means under target). Baselines measured in the same run are given where
a comparison exists (the baseline planner vs the proposed one).
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

import phfast
from phfast import experiments as ex


def best_of(fn, k: int = 5) -> float:
    ts = []
    for _ in range(k):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return min(ts)


def swarm_10_20(seed: int = 1) -> phfast.SwarmScenario:
    """10 UAVs in line abreast (25 m apart) over 400 m, 20 random circular
    obstacles (radius 2-5 m, 20 m apart) in a 400 m x 280 m field."""
    starts, goals = phfast.formation((0, 0), (0, 400), 10, 25.0)
    rng = np.random.default_rng(seed)
    obs: list[phfast.Circle] = []
    while len(obs) < 20:
        c = (float(rng.uniform(-200, 200)), float(rng.uniform(60, 340)))
        r = float(rng.uniform(2, 5))
        if all(math.hypot(c[0] - o.center[0], c[1] - o.center[1]) > r + o.radius + 20 for o in obs):
            obs.append(phfast.Circle(c, r))
    return phfast.SwarmScenario(starts, goals, speed=15, v_min=8, v_max=25, kappa_max=0.05, d_safe=2.0, d_sep=5.0, obstacles=tuple(obs))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--no-sweep", action="store_true")
    args = ap.parse_args()
    rows = []
    sc = ex.paper_scenario()
    t_wp = best_of(lambda: sc.plan("waypoint"))
    t_base = best_of(lambda: sc.plan("curvature"), 3)
    rows.append(("paper scenario, proposed method (iterations included)", t_wp, 2e-3))
    rows.append(("paper scenario, baseline (same run, for comparison)", t_base, math.nan))
    if not args.no_sweep:
        step = 30.0 if args.quick else 5.0
        h = np.arange(0, 360, step)
        t0 = time.perf_counter()
        ex.sweep(sc, h, h)
        t_full = time.perf_counter() - t0
        rows.append((f"heading sweep {len(h)}x{len(h)}, both methods", t_full, 60.0 if step == 5.0 else math.nan))
    times, feasible, first_ok = [], 0, None
    for seed in range(1, 9):
        sw_s = swarm_10_20(seed)
        t_s = best_of(lambda: phfast.plan_swarm(sw_s), 3)
        ok = phfast.plan_swarm(sw_s).feasible
        times.append(t_s)
        feasible += ok
        if ok and first_ok is None:
            first_ok = sw_s
    rows.append((f"offline plan, 10 UAVs x 20 obstacles, median of 8 random fields ({feasible}/8 feasible)", float(np.median(times)), 0.1))
    rows.append(("  same, slowest of the 8 fields", float(np.max(times)), 0.1))
    sw = first_ok or swarm_10_20(4)
    starts, goals = phfast.formation((0, 0), (0, 500), 100, 12.0)
    paths = [phfast.PHPath.through_poses([s, (g.x + 30 * math.sin(i), g.y, g.heading)]) for i, (s, g) in enumerate(zip(starts, goals))]
    speeds = np.full(100, 15.0)
    t_sep = best_of(lambda: phfast.separation_matrix(paths, speeds), 3)
    rows.append(("pairwise separation check, 100 UAVs (4950 certified pairs)", t_sep, 1.0))
    pops = (phfast.Circle((12.5, 150), 4), phfast.Circle((-37.5, 230), 4), phfast.Circle((62.5, 300), 4))
    sw3 = phfast.SwarmScenario(sw.starts, sw.goals, speed=15, v_min=8, v_max=25, kappa_max=0.05, d_safe=2.0, d_sep=5.0, obstacles=sw.obstacles, popups=pops, sensor_range=30)
    p3 = phfast.plan_swarm(sw3)
    if p3.feasible:
        t_sim = best_of(lambda: phfast.simulate(p3), 3)
        tl = phfast.simulate(p3)
        n_re = sum(e.kind == "replanned" for e in tl.events)
        rows.append((f"flight simulation, 10 UAVs, 3 pop-ups ({n_re} re-plans)", t_sim, 1.0))
    print("| benchmark | measured | target | target / measured |")
    print("|---|---:|---:|---:|")
    for name, t, target in rows:
        ratio = "" if math.isnan(target) else f"{target / t:.1f}x"
        tgt = "" if math.isnan(target) else f"{target * 1e3:.0f} ms"
        print(f"| {name} | {t * 1e3:.2f} ms | {tgt} | {ratio} |")


if __name__ == "__main__":
    main()
