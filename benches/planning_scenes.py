"""Planning scenes that need several waypoints, shared by the tests
(``tests/test_g2.py``) and ``bench_continuity.py --scenes``."""

from __future__ import annotations

import numpy as np

import phfast


def several_obstacles(seed: int) -> tuple[tuple[float, float, float], tuple[float, float, float], list]:
    """``(start, goal, obstacles)``: 2-4 circles and rectangles spread along
    a 30-80 m chord, each near the straight line (m, rad)."""
    rng = np.random.default_rng(seed)
    length = rng.uniform(30, 80)
    goal = (length, rng.uniform(-10, 10), rng.uniform(-0.7, 0.7))
    start = (0.0, 0.0, rng.uniform(-0.7, 0.7))
    n = int(rng.integers(2, 5))
    obs = []
    for j in range(n):
        f = (j + 1) / (n + 1) + rng.uniform(-0.05, 0.05)
        c = (goal[0] * f, goal[1] * f + rng.uniform(-2, 2))
        obs.append(phfast.Circle(c, rng.uniform(1.0, 3.0)) if rng.random() < 0.5 else
                   phfast.Rectangle(c, rng.uniform(2, 6), rng.uniform(1.5, 4), angle=rng.uniform(0, 3)))
    return start, goal, obs
