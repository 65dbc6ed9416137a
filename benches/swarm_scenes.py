"""Fair swarm scenes of the kinds operators fly: head-on swaps, crossings,
convergences, line-abreast transits through obstacle fields. Each has room
(vehicles start and end at least 2 d_sep apart, obstacles leave lanes) and
a known feasible solution exists (an offset or a sidestep within the speed
bounds). Seeded and deterministic: ``scenes(seed)`` yields (name, scenario)."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterator

import numpy as np

import phfast
from phfast import Circle, Pose, SwarmScenario

COMMON = dict(speed=15.0, v_min=9.0, v_max=21.0, kappa_max=0.05, d_safe=2.0, d_sep=5.0)


def swap(offset: float) -> SwarmScenario:
    """Two UAVs swapping sides head-on, ``offset`` m apart laterally."""
    s = (Pose(0, 0, 0), Pose(400, offset, math.pi))
    g = (Pose(400, 0, 0), Pose(0, offset, math.pi))
    return SwarmScenario(s, g, name=f"swap {offset:g} m", **COMMON)


def crossing(n: int, spacing: float = 25.0, angle_deg: float = 90.0) -> SwarmScenario:
    """Two groups of ``n`` in line abreast crossing at ``angle_deg``."""
    a = phfast.formation((-200, 0), (200, 0), n, spacing)
    h = math.radians(angle_deg)
    c, s = math.cos(h), math.sin(h)
    b0 = (-200 * c, -200 * s)
    b1 = (200 * c, 200 * s)
    b = phfast.formation(b0, b1, n, spacing)
    return SwarmScenario(a[0] + b[0], a[1] + b[1], name=f"crossing {n}+{n} at {angle_deg:g} deg", **COMMON)


def convergence(n: int, spread: float = 60.0, spacing: float = 12.0) -> SwarmScenario:
    """``n`` UAVs from a wide arc converging to a tight line abreast."""
    starts, goals = [], []
    for i in range(n):
        a = math.radians(-40 + 80 * i / max(1, n - 1))
        starts.append(Pose(-400 * math.cos(a), spread * n * math.sin(a) / 2, 0.0))
        goals.append(Pose(0.0, (i - (n - 1) / 2) * spacing, 0.0))
    return SwarmScenario(tuple(starts), tuple(goals), name=f"convergence {n}", **COMMON)


def transit(n: int, n_obstacles: int, seed: int) -> SwarmScenario:
    """``n`` UAVs in line abreast over 400 m through random circles."""
    starts, goals = phfast.formation((0, 0), (0, 400), n, 25.0)
    rng = np.random.default_rng(seed)
    obs: list[Circle] = []
    half = 12.5 * n + 40
    tries = 0
    while len(obs) < n_obstacles and tries < 10_000:
        tries += 1
        c = (float(rng.uniform(-half, half)), float(rng.uniform(60, 340)))
        r = float(rng.uniform(2, 5))
        if all(math.hypot(c[0] - o.center[0], c[1] - o.center[1]) > r + o.radius + 20 for o in obs):
            obs.append(Circle(c, r))
    return SwarmScenario(starts, goals, obstacles=tuple(obs), name=f"transit {n} x {n_obstacles} (seed {seed})", **COMMON)


def scenes(seed: int = 0) -> Iterator[tuple[str, SwarmScenario]]:
    for off in (0.0, 2.0, 4.0, 6.0, 10.0):
        sc = swap(off)
        yield sc.name, sc
    for n in (1, 2, 3):
        sc = crossing(n)
        yield sc.name, sc
    sc = crossing(2, angle_deg=45.0)
    yield sc.name, sc
    for n in (3, 5, 8):
        sc = convergence(n)
        yield sc.name, sc
    for k in range(6):
        sc = transit(2 + k % 5, 6 + 3 * k, seed + k)
        yield sc.name, sc


def popup_flight(n: int, n_popups: int, seed: int, moving: bool = False) -> SwarmScenario:
    """``n`` UAVs in line abreast over 400 m; ``n_popups`` pop-up circles
    (radius 3-5 m) on random vehicles' lanes between 120 and 320 m, at least
    60 m apart along the way; optionally a circle crossing the formation."""
    starts, goals = phfast.formation((0, 0), (0, 400), n, 25.0)
    rng = np.random.default_rng(seed)
    pops: list[Circle] = []
    ys = rng.permutation(np.arange(120.0, 321.0, 60.0))[:n_popups]
    for y in ys:
        lane = starts[int(rng.integers(n))].x
        pops.append(Circle((float(lane + rng.uniform(-3, 3)), float(y)), float(rng.uniform(3, 5))))
    mov: tuple[phfast.MovingObstacle, ...] = ()
    if moving:
        half = 12.5 * n + 60
        mov = (phfast.MovingObstacle(Circle((-half, 200.0), 4.0), velocity=(2 * half / 26.0, 0.0)),)
    return SwarmScenario(starts, goals, popups=tuple(pops), moving=mov, sensor_range=40.0,
                         name=f"pop-ups {n} UAVs x {len(pops)}{' + moving' if moving else ''} (seed {seed})", **COMMON)


def popup_scenes(count: int = 20, seed: int = 100) -> Iterator[tuple[str, SwarmScenario]]:
    """Flights with pop-ups: line-abreast transits (some with a moving
    circle across the formation) and interleaved crossings."""
    for k in range(count):
        sc = popup_flight(3 + k % 6, 1 + k % 3, seed + k, moving=k % 4 == 3)
        yield sc.name, sc
    for k in range(4):
        sc = crossing_popups(2 + k % 2, seed + 50 + k)
        yield sc.name, sc


def crossing_popups(n: int, seed: int) -> SwarmScenario:
    """Two groups of ``n`` crossing at right angles (interleaved at the
    centre), with two pop-ups on random lanes before the crossing."""
    base = crossing(n)
    rng = np.random.default_rng(seed)
    pops = []
    for _ in range(2):
        k = int(rng.integers(2 * n))
        s, g = base.starts[k], base.goals[k]
        f = float(rng.uniform(0.25, 0.4))
        pops.append(Circle((s.x + f * (g.x - s.x), s.y + f * (g.y - s.y)), float(rng.uniform(3, 5))))
    return dataclasses.replace(base, popups=tuple(pops), sensor_range=40.0, name=f"crossing {n}+{n} with pop-ups (seed {seed})")


def main(workers: int = 1) -> None:
    """Prints each fair scene's outcome, the feasible rates of plans and of
    flights with pop-ups, and the mean length over the vehicles' own paths.
    The scenes are planned (and flown) on ``workers`` spawned processes."""
    from phfast.experiments import swarm_study

    ok, ratios = 0, []
    for r in swarm_study(list(scenes()), workers=workers):
        p, sc = r.plan, r.plan.scenario
        ok += p.feasible
        own = [phfast.plan(sc.starts[i], sc.goals[i], sc.obstacles, sc.kappa_max, sc.d_safe).length for i in range(sc.n)]
        ratios.append(float(np.mean([v.length for v in p.vehicles]) / np.mean(own)))
        print(f"{r.name:44s} {'ok' if p.feasible else 'NO'} {r.plan_seconds * 1e3:8.1f} ms  L/L_own {ratios[-1]:.4f}  "
              f"{p.reason or ''}"[:170])
    flights = swarm_study(list(popup_scenes()), fly=True, workers=workers)
    for r in flights:
        print(f"{r.name:44s} flight {'ok' if r.flown_feasibly else 'NO'}  "
              f"{(r.flight.reason if r.flight else r.plan.reason) or ''}"[:170])
    done = sum(r.flown_feasibly for r in flights)
    print(f"plans feasible: {ok}/{len(ratios)}; flights with pop-ups completed feasibly: {done}/{len(flights)}; "
          f"mean length / vehicles' own paths: median {np.median(ratios):.4f}, worst {max(ratios):.4f}")


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--workers", type=int, default=1, help="spawned worker processes (default: %(default)s)")
    main(ap.parse_args().workers)
