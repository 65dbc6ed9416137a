"""Reshaping a path with its Hermite branches held fixed: lengthening it
to a target length by its tangent magnitudes (the paper's group's way to
equal lengths). A G2 path's joins are re-tuned after every scaling
(:func:`phfast.planning.continuity.g2_poses`), so it stays G2."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .. import _core
from .. import args
from .._core import PHPath, PHQuintic, Pose
from ..geometry import Obstacle
from ..planning import check_path
from ..planning.chains import join
from ..planning.continuity import chain_of, g2_poses
from ..planning.verify import CONTINUITIES, check_start_curvature

__all__ = ["LENGTH_TOL", "lengthen_to"]

#: Relative tolerance of the equal-length matching.
LENGTH_TOL = 1e-9


@dataclass(frozen=True)
class _Segment:
    start: Pose
    end: Pose
    k0: float
    k1: float
    branch: int


def _segments_of(path: PHPath) -> list[_Segment]:
    """Each segment's end poses, tangent magnitudes and Hermite branch."""
    out = []
    for q in path.segments:
        w = q.w
        k0, k1 = abs(w[0]) ** 2, abs(w[2]) ** 2  # |r'(0)|, |r'(1)|
        s, e = q.start, q.end
        d0 = (k0 * math.cos(s.heading), k0 * math.sin(s.heading))
        d1 = (k1 * math.cos(e.heading), k1 * math.sin(e.heading))
        cands = PHQuintic.hermite_all(s.position, e.position, d0, d1)
        cp = q.control_points
        branch = int(np.argmin([np.abs(c.control_points - cp).max() for c in cands]))
        out.append(_Segment(s, e, k0, k1, branch))
    return out


def _build(segs: Sequence[_Segment], f0: float, f1: float) -> PHPath:
    """The path with every segment's start magnitude times f0 and end
    magnitude times f1 (the joins keep their poses, so G1 holds)."""
    return PHPath(
        [PHQuintic.from_poses(s.start, s.end, s.k0 * f0, s.k1 * f1, select=s.branch) for s in segs]
    )


def _lengths(segs: Sequence[_Segment], f0: np.ndarray, f1: np.ndarray) -> np.ndarray:
    """Path lengths for arrays of magnitude factors, one batch per segment."""
    total = np.zeros(len(f0))
    for sg in segs:
        m = len(f0)
        batch = _core.poses_batch(
            np.tile([sg.start.x, sg.start.y, sg.start.heading], (m, 1)),
            np.tile([sg.end.x, sg.end.y, sg.end.heading], (m, 1)),
            sg.k0 * f0,
            sg.k1 * f1,
            select=sg.branch,
        )
        total += batch.length
    return total


class _G2Shape:
    """A G2 path's poses and magnitudes (multiples of each chord): the path
    scaled by ``(f0, f1)`` with its joins (and its start curvature, when
    given) re-tuned, or None where they cannot be (the re-tuning may turn a
    waypoint's heading)."""

    def __init__(self, path: PHPath, start_curvature: float | None) -> None:
        self.poses, self.ks = chain_of(path)
        self.start_curvature = start_curvature

    def build(self, f0: float, f1: float) -> PHPath | None:
        tuned = g2_poses(self.poses, [(a * f0, b * f1) for a, b in self.ks], self.start_curvature)
        return None if tuned is None else join(*tuned)

    def lengths(self, f0: np.ndarray, f1: np.ndarray) -> np.ndarray:
        out = np.full(len(f0), np.nan)
        for i, (a, b) in enumerate(zip(f0, f1)):
            p = self.build(float(a), float(b))
            if p is not None:
                out[i] = p.length
        return out


def lengthen_to(
    path: PHPath,
    target: float,
    obstacles: Sequence[Obstacle],
    kappa_max: float | None,
    d_safe: float,
    ratio: float = 1.0,
    continuity: str = "G1",
    start_curvature: float | None = None,
) -> PHPath | None:
    """The path reshaped to length ``target`` (m, to a relative 1e-9) by
    scaling its tangent magnitudes — start magnitudes by ``f * ratio``, end
    magnitudes by ``f / ratio`` — with each segment's branch held fixed,
    feasible for the obstacles and ``kappa_max``; None if no scale works
    (e.g. a straight path, whose length no magnitude changes). With
    ``continuity="G2"`` the joins of every scaled path are re-tuned to
    G2 (a magnitude or a waypoint heading each), and the result is checked
    as G2; ``start_curvature`` (1/m, G2 only) is held at the start too (the
    path of an in-flight re-plan)."""
    if not isinstance(path, PHPath):
        raise TypeError(f"path must be a PHPath, got {args.describe(path)}")
    target = args.distance(target, "target", positive=True)
    obstacles = args.as_obstacles(obstacles)
    kappa_max, d_safe = args.check_bounds(kappa_max, d_safe)
    ratio = args.real(ratio, "ratio", lo=1e-3, hi=1e3)
    args.check_choice(continuity, "continuity", CONTINUITIES)
    kappa0 = check_start_curvature(start_curvature, continuity)
    if abs(path.length - target) <= LENGTH_TOL * target and ratio == 1.0:
        return path
    segs = _segments_of(path)
    g2 = _G2Shape(path, kappa0) if continuity == "G2" and (len(segs) > 1 or kappa0 is not None) else None

    def lengths(f0: np.ndarray, f1: np.ndarray) -> np.ndarray:
        return g2.lengths(f0, f1) if g2 is not None else _lengths(segs, f0, f1)

    grid = np.geomspace(0.2, 40.0, 64)
    # Magnitudes the core can build (args.K_RANGE_LIMITS chords): larger
    # ones would be refused (their end rounding moves), smaller ones vanish.
    lo_k, hi_k = args.K_RANGE_LIMITS
    f_lo, f_hi = 0.0, math.inf
    for sg in segs:
        chord = sg.start.distance_to(sg.end)
        for k, r in ((sg.k0, ratio), (sg.k1, 1.0 / ratio)):
            f_lo, f_hi = max(f_lo, lo_k * chord / (k * r)), min(f_hi, hi_k * chord / (k * r))
    grid = grid[(grid >= f_lo) & (grid <= f_hi)]
    if len(grid) < 2:
        return None
    lens = lengths(grid * ratio, grid / ratio) - target
    with np.errstate(invalid="ignore"):  # NaN: no G2 tuning at that scale
        crossings = np.flatnonzero(np.sign(lens[:-1]) * np.sign(lens[1:]) <= 0)
    # Prefer the crossing closest to the current magnitudes (factor 1).
    for i in sorted(crossings, key=lambda i: abs(math.log(grid[i]))):
        lo, hi, flo, fhi = grid[i], grid[i + 1], lens[i], lens[i + 1]
        f = lo
        for _ in range(100):
            # Illinois-style false position in log f, bisection as a guard.
            x = math.log(lo) + (math.log(hi) - math.log(lo)) * flo / (flo - fhi) if flo != fhi else 0.5 * (math.log(lo) + math.log(hi))
            if not (math.log(lo) < x < math.log(hi)):
                x = 0.5 * (math.log(lo) + math.log(hi))
            f = math.exp(x)
            fm = float(lengths(np.array([f * ratio]), np.array([f / ratio]))[0] - target)
            if not math.isfinite(fm) or abs(fm) <= 0.25 * LENGTH_TOL * target or hi / lo - 1 < 1e-15:
                break
            if (fm < 0) == (flo < 0):
                lo, flo = f, fm
                fhi *= 0.5
            else:
                hi, fhi = f, fm
                flo *= 0.5
        cand = g2.build(f * ratio, f / ratio) if g2 is not None else _build(segs, f * ratio, f / ratio)
        if cand is None or abs(cand.length - target) > LENGTH_TOL * target:
            continue
        ok, _, _ = check_path(cand, obstacles, kappa_max, d_safe, continuity, kappa0)
        if ok:
            return cand
    return None
