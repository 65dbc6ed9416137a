"""The peers' side of the benchmark report: the same work done with numpy,
pyclothoids (Clothoids), bezier and shapely. Every peer is an optional
import: ``available()`` says which are installed, and a workload of a missing
peer is never called (``pip install ".[bench]"`` installs them all).

Each function takes plain numpy inputs prepared by ``report.py`` (the same
inputs phfast gets) and returns outputs of the same size as phfast's.
"""

from __future__ import annotations

import importlib
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy_reference as ref  # noqa: E402

INSTALL_HINT = 'pip install ".[bench]"'


def _try(name: str):
    try:
        return importlib.import_module(name)
    except ImportError:
        return None


pyclothoids = _try("pyclothoids")
bezier = _try("bezier")
shapely = _try("shapely")


def available() -> dict[str, str | None]:
    """Peer name -> version string, or None when it is not installed."""
    out: dict[str, str | None] = {"numpy": np.__version__}
    out["pyclothoids"] = _dist_version("pyclothoids") if pyclothoids else None
    out["bezier"] = getattr(bezier, "__version__", "?") if bezier else None
    out["shapely"] = f"{shapely.__version__} (GEOS {shapely.geos_version_string})" if shapely else None
    return out


def _dist_version(name: str) -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version(name)
    except PackageNotFoundError:
        return "?"


# ----------------------------------------------------------------------------- batch

def numpy_batch(starts: np.ndarray, goals: np.ndarray):
    """The numpy reference (``benches/numpy_reference.py``): the same PH
    quintics (same branch selection), lengths and exact max |curvature|."""
    c = ref.poses_batch(starts, goals)
    return c.length, c.max_curvature


def clothoid_batch(starts: np.ndarray, goals: np.ndarray):
    """Clothoids' G1 Hermite build for every pose pair (one reused C++
    ``ClothoidCurve``, the fastest route pyclothoids offers: it has no batch
    API), then the length and max |curvature|. A clothoid's curvature is
    linear in arc length, so its maximum is ``max(|k_start|, |k_end|)``:
    exact, like phfast's. (A different curve: a clothoid, not a PH quintic.)"""
    cc = pyclothoids._clothoids_cpp.ClothoidCurve()
    n = len(starts)
    length, kmax = np.empty(n), np.empty(n)
    s_rows, g_rows = starts.tolist(), goals.tolist()
    for i in range(n):
        s, g = s_rows[i], g_rows[i]
        cc.build_G1(s[0], s[1], s[2], g[0], g[1], g[2], 1e-10)
        length[i] = cc.length()
        kmax[i] = max(abs(cc.KappaStart()), abs(cc.KappaEnd()))
    return length, kmax


# ----------------------------------------------------------------------------- one call

def clothoid_single(start: tuple, goal: tuple) -> tuple[float, float]:
    """pyclothoids' public one-curve call ``Clothoid.G1Hermite``, its length
    and max |curvature|."""
    c = pyclothoids.Clothoid.G1Hermite(*start, *goal)
    return c.length, max(abs(c.KappaStart), abs(c.KappaEnd))


def clothoid_single_raw(start: tuple, goal: tuple) -> tuple[float, float]:
    """The C++ object directly (no Python wrapper): a new ``ClothoidCurve``
    per call, ``build_G1``, length and max |curvature|."""
    cc = pyclothoids._clothoids_cpp.ClothoidCurve()
    cc.build_G1(*start, *goal, 1e-10)
    return cc.length(), max(abs(cc.KappaStart()), abs(cc.KappaEnd()))


def numpy_single(start: tuple, goal: tuple) -> tuple[float, float]:
    """The numpy reference on a batch of one."""
    c = ref.from_poses(start, goal)
    return float(c.length[0]), float(c.max_curvature[0])


# ----------------------------------------------------------------------------- sampling

def numpy_points(control_points: np.ndarray, ts: np.ndarray) -> np.ndarray:
    """(N, M, 2) points from (N, 6, 2) control points: one batched matmul
    with the quintic Bernstein basis (``numpy_reference.points``)."""
    return np.matmul(ref.bernstein5(ts), control_points)


def bezier_curve(control_points: np.ndarray):
    """A ``bezier.Curve`` of degree 5 on (6, 2) control points (setup, untimed)."""
    return bezier.Curve(np.asfortranarray(control_points.T), degree=5)


def bezier_points(curve, ts: np.ndarray) -> np.ndarray:
    """(2, M) points: ``bezier.Curve.evaluate_multi`` (compiled de Casteljau)."""
    return curve.evaluate_multi(ts)


# ----------------------------------------------------------------------------- clearance

def shapely_lines(samples: list[np.ndarray]):
    """LineStrings through each curve's samples (setup, untimed)."""
    return [shapely.LineString(p) for p in samples]


def shapely_circle_distance(lines, center, radius: float) -> np.ndarray:
    """Distance of each LineString to a circle, as ``distance(line,
    Point(center)) - radius`` clipped at 0: exact for the polyline (a
    ``Point.buffer`` polygon adds its own chord error and is slower)."""
    pt = shapely.Point(center)
    return np.array([max(shapely.distance(line, pt) - radius, 0.0) for line in lines])


def shapely_buffer_distance(lines, disk) -> np.ndarray:
    """Distance of each LineString to a ``Point.buffer`` polygon."""
    return np.array([shapely.distance(line, disk) for line in lines])


def shapely_disk(center, radius: float, quad_segs: int = 16):
    return shapely.Point(center).buffer(radius, quad_segs=quad_segs)


def shapely_polygon(vertices: np.ndarray):
    return shapely.Polygon(vertices)


def shapely_polygon_distance(lines, poly) -> np.ndarray:
    """Distance of each LineString to a polygon (0 inside or crossing)."""
    return np.array([shapely.distance(line, poly) for line in lines])
