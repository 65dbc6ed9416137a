"""Every phfast call the benchmark report times, in one place.

``benches/report.py`` measures these functions and nothing else of phfast's
API, so a renamed or faster entry point is adjusted here only. Each function
does the whole unit of work of one report item (metrics are cached per
object, so every timed call builds a fresh curve or batch).
"""

from __future__ import annotations

import math

import numpy as np

import phfast


def version() -> str:
    return phfast.__version__


# ----------------------------------------------------------------------------- curves

def batch_metrics(starts: np.ndarray, goals: np.ndarray):
    """Batch item: N curves from (N, 3) pose arrays, their lengths (m) and
    exact max |curvature| (1/m), by the fused kernel (one pass)."""
    b = phfast.poses_batch(starts, goals, metrics=True)
    return b.length, b.max_curvature


def batch_metrics_lazy(starts: np.ndarray, goals: np.ndarray):
    """The same work through the lazy getters (a pass per metric)."""
    b = phfast.poses_batch(starts, goals)
    return b.length, b.max_curvature


def make_batch(starts: np.ndarray, goals: np.ndarray):
    return phfast.poses_batch(starts, goals)


def make_poses(rows: np.ndarray) -> list:
    return [phfast.Pose(*r) for r in rows]


def single_curve(start, goal):
    """One-call item, construction only: ``start``, ``goal`` a ``Pose`` or an
    ``(x, y, heading)`` tuple."""
    return phfast.PHQuintic.from_poses(start, goal)


def single_metrics(start, goal) -> tuple[float, float]:
    """One-call item: the curve, its length and exact max |curvature|."""
    c = phfast.PHQuintic.from_poses(start, goal)
    return c.length, c.max_curvature


def curve_length_kmax(curve) -> tuple[float, float]:
    return curve.length, curve.max_curvature


# ----------------------------------------------------------------------------- sampling

def batch_points(batch, ts: np.ndarray) -> np.ndarray:
    """(N, M, 2) points of every curve of a batch at parameters ``ts``."""
    return batch.point(ts)


def curve_points(curve, ts: np.ndarray) -> np.ndarray:
    """(M, 2) points of one curve at parameters ``ts``."""
    return curve.point(ts)


def control_points(curve) -> np.ndarray:
    """(6, 2) Bezier control points of one curve (m)."""
    return np.asarray(curve.control_points)


def arc_samples(curve, n: int) -> np.ndarray:
    """(n, 2) arc-length-uniform samples of one curve (m)."""
    return curve.sample(n)


# ----------------------------------------------------------------------------- clearance

def circle(center, radius: float):
    return phfast.Circle(center, radius)


def polygon(vertices: np.ndarray):
    return phfast.Polygon(vertices)


def clearance_distance(curve, obstacle) -> float:
    """Clearance item: certified distance (m) from one curve to one obstacle."""
    return curve.clearance(obstacle).distance


def certified_tolerance(curve, center, radius: float) -> float:
    """The accuracy phfast's clearance promises (m): 1e-9 relative to the
    scene's extent (the larger of the obstacle's and the curve's control-point
    box diagonals, at least 1e-4 x the distance from the origin;
    ``scene_tolerance`` in ``rust/phfast-core/src/clearance.rs``)."""
    cp = control_points(curve)
    lo, hi = cp.min(axis=0), cp.max(axis=0)
    extent = max(float(np.hypot(*(hi - lo))), 2.0 * math.sqrt(2.0) * radius)
    far = max(float(np.hypot(*lo)), float(np.hypot(*hi)), math.hypot(*center) + math.sqrt(2.0) * radius)
    return 1e-9 * max(extent, 1e-4 * far)


# ----------------------------------------------------------------------------- planning

def sweep_full(step_deg: float) -> tuple[int, float]:
    """Heading sweep of the paper's scenario, every method of
    ``phfast.experiments.SWEEP_METHODS`` (the fair baseline and the waypoint
    planners), start x goal headings every ``step_deg`` degrees, on the
    default 2 worker processes. Returns (headings per axis, seconds)."""
    import time

    from phfast import experiments as ex

    h = np.arange(0.0, 360.0, step_deg)
    t0 = time.perf_counter()
    ex.sweep(ex.paper_scenario(), h, h)
    return len(h), time.perf_counter() - t0


def swarm_paths(n: int = 100):
    """The 100-UAV scene of ``benches/bench_planning.py``: line abreast 12 m
    apart over 500 m, each goal shifted sideways by up to 30 m."""
    starts, goals = phfast.formation((0, 0), (0, 500), n, 12.0)
    paths = [phfast.PHPath.through_poses([s, (g.x + 30 * math.sin(i), g.y, g.heading)])
             for i, (s, g) in enumerate(zip(starts, goals))]
    return paths, np.full(n, 15.0)


def separation(paths, speeds, cutoff: float | None):
    """Swarm item: (n, n) certified closest approaches at constant speeds."""
    return phfast.separation_matrix(paths, speeds, cutoff=cutoff)
