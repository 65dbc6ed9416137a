"""Independent references for the 3-D flight tests: Bernstein evaluation of
a spatial quintic's control points and of its derivatives (numpy, not the
core's evaluation), Gauss-Legendre arc length with bisection, the Frenet
quantities from the derivatives, and the spatial paths the tests share."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from phfast._core import SpatialPHPath, SpatialPHQuintic

ROOT = Path(__file__).resolve().parents[1]
CLIMB = ROOT / "examples" / "climb_over.toml"


def pose3(x: float, y: float, z: float, heading_deg: float, pitch_deg: float) -> tuple[float, ...]:
    return (x, y, z, math.radians(heading_deg), math.radians(pitch_deg))


def spatial_paths() -> dict[str, SpatialPHPath]:
    """Tight climbing turns, a tiny and a 40 km path, many segments, a
    hairpin (the curve runs past its chord's end and back), and the plan of
    examples/climb_over.toml."""
    from phfast.scenario3 import load_scenario3

    plan = load_scenario3(CLIMB).plan()
    assert plan.feasible and plan.path is not None
    hairpin = SpatialPHQuintic.hermite((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (30.0, 0.0, 0.0), (-30.0, 0.0, 2.0))
    return {
        "climb_over": plan.path,
        "tight": SpatialPHPath.through_poses([pose3(0, 0, 0, 0, 0), pose3(20, 10, 5, 90, 20), pose3(0, 25, 10, 180, 0),
                                              pose3(-5, 0, 2, -90, -20)]),
        "tiny": SpatialPHPath([SpatialPHQuintic.from_poses(pose3(0, 0, 0, 0, 0), pose3(1e-3, 2e-3, 1e-3, 170, 30))]),
        "far": SpatialPHPath([SpatialPHQuintic.from_poses(pose3(0, 0, 100, 0, 0), pose3(4e4, 1e4, 2000, -30, 5))]),
        "many": SpatialPHPath.through_poses([pose3(10 * k, 5 * (-1) ** k, 40 + 3 * (-1) ** k, 20 * (-1) ** k,
                                                   10 * (-1) ** (k // 2)) for k in range(40)]),
        "hairpin": SpatialPHPath([hairpin]),
    }


def bezier(cp: np.ndarray, t: np.ndarray, order: int = 0) -> np.ndarray:
    """The ``order``-th derivative of the Bezier curve ``cp`` ``(n+1, d)``
    at parameters ``t`` (any shape): ``t.shape + (d,)``."""
    c = np.asarray(cp, dtype=float)
    for _ in range(order):
        c = (len(c) - 1) * (c[1:] - c[:-1])
    n = len(c) - 1
    t = np.asarray(t, dtype=float)[..., None]
    basis = np.stack([math.comb(n, k) * t[..., 0] ** k * (1 - t[..., 0]) ** (n - k) for k in range(n + 1)], axis=-1)
    return basis @ c


_GL_X, _GL_W = np.polynomial.legendre.leggauss(24)


def arc_length(cp: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Arc length (m) from 0 to each ``t`` by 24-point Gauss-Legendre on
    the Bezier speed (a polynomial's square root: smooth for regular curves)."""
    t = np.asarray(t, dtype=float)
    u = 0.5 * (_GL_X + 1.0) * t[..., None]
    speed = np.linalg.norm(bezier(cp, u, 1), axis=-1)
    return 0.5 * t * (speed @ _GL_W)


def param_at_length(cp: np.ndarray, s: np.ndarray, iterations: int = 60) -> np.ndarray:
    """The parameter at arc length ``s`` (m) by bisection on :func:`arc_length`."""
    s = np.asarray(s, dtype=float)
    lo, hi = np.zeros_like(s), np.ones_like(s)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        below = arc_length(cp, mid) < s
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    return 0.5 * (lo + hi)


def frenet(cp: np.ndarray, t: np.ndarray) -> dict[str, np.ndarray]:
    """Heading (rad, (-pi, pi]), climb angle (rad), curvature and torsion
    (1/m) from the Bezier derivatives."""
    d1, d2, d3 = (bezier(cp, t, k) for k in (1, 2, 3))
    c = np.cross(d1, d2)
    cc = np.sum(c * c, axis=-1)
    sp = np.linalg.norm(d1, axis=-1)
    h = np.arctan2(d1[..., 1], d1[..., 0])
    return {"heading": np.where(h <= -math.pi, math.pi, h), "climb_angle": np.arcsin(d1[..., 2] / sp),
            "curvature": np.sqrt(cc) / sp ** 3, "torsion": np.sum(c * d3, axis=-1) / cc}


def locate(path: SpatialPHPath, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(segment, offset, local arc length) of path arc lengths ``s``: the
    segment starting at or before s (the last at the end)."""
    offsets = np.concatenate([[0.0], np.cumsum([q.length for q in path.segments])])
    seg = np.clip(np.searchsorted(offsets, s, side="right") - 1, 0, len(path.segments) - 1)
    return seg, offsets[seg], np.asarray(s) - offsets[seg]
