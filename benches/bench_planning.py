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


def _times(fn, k: int) -> list[float]:
    ts = []
    for _ in range(k):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return ts


def best_of(fn, k: int = 5) -> float:
    return min(_times(fn, k))


def median_of(fn, k: int = 21) -> float:
    return float(np.median(_times(fn, k)))


def swarm_field(n: int, n_obstacles: int, seed: int = 1) -> phfast.SwarmScenario:
    """``n`` UAVs in line abreast (25 m apart) over 400 m through random
    circular obstacles (radius 2-5 m, 20 m apart) across the formation."""
    starts, goals = phfast.formation((0, 0), (0, 400), n, 25.0)
    rng = np.random.default_rng(seed)
    obs: list[phfast.Circle] = []
    half = max(200.0, 12.5 * n + 40)
    while len(obs) < n_obstacles:
        c = (float(rng.uniform(-half, half)), float(rng.uniform(60, 340)))
        r = float(rng.uniform(2, 5))
        if all(math.hypot(c[0] - o.center[0], c[1] - o.center[1]) > r + o.radius + 20 for o in obs):
            obs.append(phfast.Circle(c, r))
    return phfast.SwarmScenario(starts, goals, speed=15, v_min=8, v_max=25, kappa_max=0.05, d_safe=2.0, d_sep=5.0, obstacles=tuple(obs))


def swarm_10_20(seed: int = 1) -> phfast.SwarmScenario:
    """10 UAVs x 20 obstacles in a 400 m x 280 m field."""
    return swarm_field(10, 20, seed)


def one_obstacle_scenes(n: int = 40, seed: int = 7) -> list[tuple[phfast.Pose, phfast.Pose, object]]:
    """Random one-obstacle scenes around the paper's: chords 20-60 m, any
    headings, a circle or a rectangle on or near the chord."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        chord, phi = rng.uniform(20, 60), rng.uniform(0, 2 * math.pi)
        s = phfast.Pose(0.0, 0.0, rng.uniform(0, 2 * math.pi))
        g = phfast.Pose(chord * math.cos(phi), chord * math.sin(phi), rng.uniform(0, 2 * math.pi))
        f, off = rng.uniform(0.3, 0.7), rng.uniform(-3, 3)
        c = (f * g.x - off * math.sin(phi), f * g.y + off * math.cos(phi))
        o = phfast.Circle(c, rng.uniform(1, 4)) if rng.random() < 0.5 else phfast.Rectangle(c, rng.uniform(3, 9), rng.uniform(1, 3), rng.uniform(0, math.pi))
        out.append((s, g, o))
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--no-sweep", action="store_true")
    args = ap.parse_args()
    rows = []
    sc = ex.paper_scenario()
    t_default = median_of(lambda: sc.plan())
    t_wp = median_of(lambda: sc.plan("waypoint"))
    t_base = median_of(lambda: sc.plan("curvature"), 5)
    rows.append(("paper scenario, default plan() (method auto), median", t_default, 1e-3))
    rows.append(("paper scenario, waypoint method (rule auto), median", t_wp, 2e-3))
    rows.append(("paper scenario, fair baseline (least energy), median (same run)", t_base, math.nan))
    scenes = one_obstacle_scenes(20 if args.quick else 40)
    per_scene = [median_of(lambda s=s, g=g, o=o: phfast.plan(s, g, [o], 0.2, 1.0), 5) for s, g, o in scenes]
    rows.append((f"default plan(), median over {len(scenes)} random one-obstacle scenes", float(np.median(per_scene)), 2e-3))
    rows.append((f"  same, slowest of the {len(scenes)}", float(np.max(per_scene)), math.nan))
    if not args.no_sweep:
        step = 30.0 if args.quick else 5.0
        h = np.arange(0, 360, step)
        t0 = time.perf_counter()
        ex.sweep(sc, h, h)
        t_full = time.perf_counter() - t0
        rows.append((f"heading sweep {len(h)}x{len(h)}, baseline + paper rule + auto", t_full, 60.0 if step == 5.0 else math.nan))
    first_ok = None
    for keep in (True, False):
        times, feasible = [], 0
        for seed in range(1, 9):
            sw_s = swarm_10_20(seed)
            times.append(best_of(lambda: phfast.plan_swarm(sw_s, keep_lanes=keep), 3))
            ok = phfast.plan_swarm(sw_s, keep_lanes=keep).feasible
            feasible += ok
            if ok and first_ok is None:
                first_ok = sw_s
        how = "lane preference on (default)" if keep else "keep_lanes=False, same run"
        rows.append((f"offline plan, 10 UAVs x 20 obstacles, {how}, median of 8 fields ({feasible}/8 feasible)",
                     float(np.median(times)), 0.05))
        rows.append(("  same, slowest of the 8 fields", float(np.max(times)), 0.15))
    sw = first_ok or swarm_10_20(4)
    starts, goals = phfast.formation((0, 0), (0, 500), 100, 12.0)
    paths = [phfast.PHPath.through_poses([s, (g.x + 30 * math.sin(i), g.y, g.heading)]) for i, (s, g) in enumerate(zip(starts, goals))]
    speeds = np.full(100, 15.0)
    t_sep = best_of(lambda: phfast.separation_matrix(paths, speeds), 3)
    t_sep_cut = best_of(lambda: phfast.separation_matrix(paths, speeds, cutoff=10.0), 3)
    rows.append(("pairwise separation, 100 UAVs, all 4950 pairs certified", t_sep, math.nan))
    rows.append(("pairwise separation check, 100 UAVs, broad phase (cutoff 2 d_sep = 10 m), same run", t_sep_cut, 0.01))
    big_times, big_ok = [], 0
    for seed in range(1, 6):
        big = swarm_field(100, 50, seed=seed)
        t0 = time.perf_counter()
        big_ok += phfast.plan_swarm(big).feasible
        big_times.append(time.perf_counter() - t0)
    rows.append((f"offline plan, 100 UAVs x 50 obstacles, median of 5 fields ({big_ok}/5 feasible)", float(np.median(big_times)), 1.0))
    rows.append(("  same, slowest of the 5 fields", float(np.max(big_times)), 1.0))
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
