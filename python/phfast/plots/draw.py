"""Drawing primitives: obstacles with their safety zones, poses, paths,
safety corridors, curvature profiles, and the finishing of a map panel.

Conventions in every panel: equal aspect; obstacles filled grey with their
safety zone (the obstacle grown by ``d_safe``, exact: a rounded polygon or a
larger disk) shaded around them; the start pose as a green arrow, the goal
pose as a red arrow (the paper's convention), intermediate poses in gold
(black edge); path labels give the length ``L`` (m), the bending energy
``E`` (1/m) and the maximum curvature (1/m).

Every helper checks its arguments before drawing (:mod:`.checks`): ``ax`` a
matplotlib Axes, ``path`` a PHPath or PHQuintic, poses a Pose or an
``(x, y, heading)`` triple (m, m, rad), lengths finite (m), labels str.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from .. import args
from .._core import PHPath, PHQuintic, Pose
from ..geometry import Circle, as_obstacle
from .base import GOAL_COLOR, OBSTACLE_COLOR, SAFETY_COLOR, START_COLOR, WAYPOINT_COLOR, pose_str
from .checks import (check_ax, check_color, check_kappa, check_length, check_props, check_result, check_tag,
                     check_text)

__all__ = [
    "draw_obstacles",
    "draw_pose",
    "draw_endpoints",
    "draw_waypoints",
    "draw_path",
    "draw_corridor",
    "draw_curvature",
    "curvature_profile",
    "path_label",
    "finish_map",
    "scene_arrow",
]

_PATH_SAMPLES = 400
_PROFILE_SAMPLES = 1200
_ARC_POINTS = 24

Curve = PHPath | PHQuintic


def _signed_area(poly: np.ndarray) -> np.ndarray:
    """Signed areas of polygons ``(..., n, 2)``."""
    x, y = poly[..., 0], poly[..., 1]
    return 0.5 * np.sum(x * np.roll(y, -1, axis=-1) - np.roll(x, -1, axis=-1) * y, axis=-1)


def _is_convex(v: np.ndarray) -> bool:
    e = np.roll(v, -1, axis=0) - v
    cross = e[:, 0] * np.roll(e[:, 1], -1) - e[:, 1] * np.roll(e[:, 0], -1)
    tol = 1e-12 * np.max(np.abs(v))
    return bool(np.all(cross >= -tol) or np.all(cross <= tol))


def rounded_outline(v: np.ndarray, r: float) -> np.ndarray:
    """Exact boundary of a convex polygon ``v`` (n, 2) grown by ``r``: its
    edges pushed out by ``r`` joined by circular arcs about the vertices."""
    v = args.as_real_array(v, "v", (None, 2), min_len=3)
    r = args.real(r, "r", lo=-args.MAX_COORD, hi=args.MAX_COORD, unit="m")
    if _signed_area(v) < 0:
        v = v[::-1]
    if r <= 0:
        return np.vstack([v, v[:1]])
    e = np.roll(v, -1, axis=0) - v  # edge i: v[i] -> v[i+1]
    out_angle = np.arctan2(-e[:, 0], e[:, 1])  # outward normal of a CCW edge
    a0 = np.roll(out_angle, 1)  # normal of the edge into vertex i
    sweep = np.mod(out_angle - a0, 2 * np.pi)
    ang = a0[:, None] + sweep[:, None] * np.linspace(0.0, 1.0, _ARC_POINTS)[None, :]
    pts = (v[:, None, :] + r * np.stack([np.cos(ang), np.sin(ang)], axis=-1)).reshape(-1, 2)
    return np.vstack([pts, pts[:1]])


def _minkowski_path(v: np.ndarray, r: float) -> Any:
    """A matplotlib Path whose (non-zero rule) fill is polygon ``v`` grown
    by ``r``: the polygon, one rectangle per edge and one disk per vertex,
    all counter-clockwise (works for non-convex polygons too)."""
    from matplotlib.path import Path

    if _signed_area(v) < 0:
        v = v[::-1]
    parts = [v]
    if r > 0:
        e = np.roll(v, -1, axis=0) - v
        n = np.stack([e[:, 1], -e[:, 0]], axis=1) / np.hypot(e[:, 0], e[:, 1])[:, None]
        w = np.roll(v, -1, axis=0)
        rects = np.stack([v - r * n, w - r * n, w + r * n, v + r * n], axis=1)  # (n, 4, 2)
        flip = _signed_area(rects) < 0
        rects[flip] = rects[flip, ::-1]
        t = np.linspace(0.0, 2 * np.pi, 4 * _ARC_POINTS, endpoint=False)
        disks = v[:, None, :] + r * np.stack([np.cos(t), np.sin(t)], axis=-1)[None]
        parts += list(rects) + list(disks)
    verts, codes = [], []
    for p in parts:
        verts.append(np.vstack([p, p[:1]]))
        c = np.full(len(p) + 1, Path.LINETO, dtype=np.uint8)
        c[0], c[-1] = Path.MOVETO, Path.CLOSEPOLY
        codes.append(c)
    return Path(np.vstack(verts), np.concatenate(codes))


def draw_obstacles(ax: Any, obstacles: Sequence[Any], d_safe: float = 0.0, *, safety_circle: bool = False,
                   label: bool = True) -> None:
    """Obstacles filled grey with their exact safety zone (grown by
    ``d_safe``) shaded and outlined; with ``safety_circle`` also the paper's
    safety circle (the enclosing circle grown by ``d_safe``, m), dashed."""
    check_ax(ax)
    obstacles = args.as_obstacles(obstacles)
    d_safe = args.distance(d_safe, "d_safe")
    args.check_flag(safety_circle, "safety_circle")
    label = args.check_flag(label, "label")
    from matplotlib.patches import Circle as CirclePatch
    from matplotlib.patches import PathPatch
    from matplotlib.patches import Polygon as PolygonPatch

    for i, o in enumerate(obstacles):
        first = label and i == 0
        lab_o = "obstacle" if first else None
        lab_s = f"safety zone (d_safe = {d_safe:g} m)" if (first and d_safe > 0) else None
        zone = {"facecolor": SAFETY_COLOR, "alpha": 0.12, "edgecolor": "none", "label": lab_s, "zorder": 1}
        if isinstance(o, Circle):
            if d_safe > 0:
                ax.add_patch(CirclePatch(o.center, o.radius + d_safe, **zone))
                ax.add_patch(CirclePatch(o.center, o.radius + d_safe, facecolor="none", edgecolor=SAFETY_COLOR,
                                         lw=0.8, alpha=0.7, zorder=1))
            ax.add_patch(CirclePatch(o.center, o.radius, facecolor=OBSTACLE_COLOR, edgecolor="k", lw=0.8,
                                     label=lab_o, zorder=2))
        else:
            v = np.asarray(o.vertices, dtype=float)
            rounding = float(getattr(o, "rounding", 0.0))
            if d_safe > 0:
                r = rounding + d_safe
                ax.add_patch(PathPatch(_minkowski_path(v, r), **zone))
                if _is_convex(v):
                    ring = rounded_outline(v, r)
                    ax.plot(ring[:, 0], ring[:, 1], color=SAFETY_COLOR, lw=0.8, alpha=0.7, zorder=1)
            if rounding > 0:
                ax.add_patch(PathPatch(_minkowski_path(v, rounding), facecolor=OBSTACLE_COLOR, edgecolor="none",
                                       label=lab_o, zorder=2))
            else:
                ax.add_patch(PolygonPatch(v, closed=True, facecolor=OBSTACLE_COLOR, edgecolor="k", lw=0.8,
                                          label=lab_o, zorder=2))
        if safety_circle:
            (cx, cy), rd = o.enclosing_circle()
            ax.add_patch(CirclePatch((cx, cy), rd + d_safe, facecolor="none", edgecolor="k", ls="--", lw=0.9,
                                     label="safety circle (radius r_d + d_safe)" if first else None, zorder=1))
            ax.plot([cx], [cy], "k+", ms=7, zorder=3)


def _arrow_length(ax: Any, scale: float | None) -> float:
    if scale is not None:
        return scale
    x0, x1 = ax.dataLim.intervalx
    y0, y1 = ax.dataLim.intervaly
    span = max(x1 - x0, y1 - y0)
    return 0.08 * span if np.isfinite(span) and span > 0 else 1.0


def draw_pose(ax: Any, pose: Pose | Sequence[float], color: Any = START_COLOR, label: str | None = None,
              length: float | None = None, **kw: Any) -> None:
    """A pose (a Pose or (x, y, heading), m, m, rad) as an arrow of
    ``length`` m (None: from the axes' data) with a dot at the position."""
    check_ax(ax)
    from matplotlib.patches import FancyArrow
    pose = args.as_pose(pose, "pose")
    check_color(color)
    check_text(label)
    L = _arrow_length(ax, check_length(length))
    dx, dy = L * math.cos(pose.heading), L * math.sin(pose.heading)
    edge = "k" if isinstance(color, str) and color == WAYPOINT_COLOR else color
    props = dict(width=0.06 * L, head_width=0.32 * L, head_length=0.36 * L, length_includes_head=True, facecolor=color,
                 edgecolor=edge, linewidth=0.7, label=label, zorder=6)
    check_props(lambda: FancyArrow(pose.x, pose.y, dx, dy, **props, **kw), kw, "draw_pose")
    ax.arrow(pose.x, pose.y, dx, dy, **props, **kw)
    ax.plot([pose.x], [pose.y], "o", color=color, mec=edge, ms=4, zorder=6)


def draw_endpoints(ax: Any, start: Pose | Sequence[float], goal: Pose | Sequence[float], length: float | None = None,
                   label: bool = True) -> None:
    """Start (green) and goal (red) arrows (poses or (x, y, heading); ``length`` m)."""
    check_ax(ax)
    start, goal = args.as_pose(start, "start"), args.as_pose(goal, "goal")
    check_length(length)
    label = args.check_flag(label, "label")
    draw_pose(ax, start, START_COLOR, f"start {pose_str(start)}" if label else None, length)
    draw_pose(ax, goal, GOAL_COLOR, f"goal {pose_str(goal)}" if label else None, length)


def draw_waypoints(ax: Any, waypoints: Sequence[Pose], length: float | None, label: bool | str = True) -> None:
    """Intermediate poses (Poses or (x, y, heading)) as gold arrows of
    ``length`` m (None: from the axes; ``label``: True, False or a tag)."""
    check_ax(ax)
    if isinstance(waypoints, (str, bytes)) or not hasattr(waypoints, "__iter__"):
        raise TypeError(f"waypoints must be a sequence of poses, got {args.describe(waypoints)}")
    waypoints = [args.as_pose(w, f"waypoints[{i}]") for i, w in enumerate(waypoints)]
    check_length(length)
    label = check_tag(label)
    tag = f" ({label})" if isinstance(label, str) else ""
    for i, w in enumerate(waypoints):
        lab = f"intermediate pose{tag} {pose_str(w)}" if (label and i == 0) else None
        draw_pose(ax, w, WAYPOINT_COLOR, lab, length)


def metrics_str(length: float, energy: float, kappa: float) -> str:
    return f"L = {length:.2f} m, E = {energy:.3g} 1/m, max|κ| = {kappa:.3g} 1/m"


def path_label(name: str | None, path: Curve | None = None, result: Any = None) -> str:
    """``name: L = .. m, E = .. 1/m, max|κ| = .. 1/m`` (from a result, with
    "(infeasible)" when it is not feasible, or from a path)."""
    check_text(name, "name")
    if path is not None:
        _check_curve(path)
    check_result(result, allow_none=True)
    if result is not None:
        txt = metrics_str(result.length, result.bending_energy, result.max_curvature)
        if not result.feasible:
            txt += " (infeasible)"
    elif path is not None:
        txt = metrics_str(path.length, path.bending_energy, path.max_curvature)
    else:
        return name or ""
    return f"{name}: {txt}" if name else txt


def draw_path(ax: Any, path: Curve, label: str | None = None, *, joints: bool = True, **kw: Any) -> Any:
    """The path (sampled by arc length); dots at segment joints. Returns the line."""
    check_ax(ax)
    from matplotlib.lines import Line2D
    _check_curve(path)
    check_text(label)
    args.check_flag(joints, "joints")
    check_props(lambda: Line2D([], [], **kw), kw, "draw_path")
    pts = np.asarray(path.sample(_PATH_SAMPLES))
    kw.setdefault("lw", 2.0)
    (line,) = ax.plot(pts[:, 0], pts[:, 1], label=label, zorder=kw.pop("zorder", 4), **kw)
    segs = getattr(path, "segments", None)
    if joints and segs is not None and len(segs) > 1:
        j = np.array([s.control_points[-1] for s in segs[:-1]], dtype=float)
        ax.plot(j[:, 0], j[:, 1], "o", color=line.get_color(), ms=4, mfc="white", zorder=5)
    return line


def _check_curve(path: Any) -> None:
    if not isinstance(path, (PHPath, PHQuintic)):
        raise TypeError(f"path must be a PHPath or PHQuintic, got {args.describe(path)}")


def offset_points(path: Curve, d: float, n: int = 200) -> np.ndarray:
    """Points of the exact (rational) offset curve of ``path`` at distance ``d``."""
    _check_curve(path)
    d = args.real(d, "d", lo=-args.MAX_COORD, hi=args.MAX_COORD, unit="m")
    n = int(args.check_count(n, "n", 2, maximum=args.MAX_SAMPLES) or 2)
    segs = path.segments if isinstance(path, PHPath) else [path]
    t = np.linspace(0.0, 1.0, n)
    return np.vstack([np.asarray(s.offset(d).point(t)) for s in segs])


def draw_corridor(ax: Any, path: Curve, d: float, color: Any = "tab:blue", label: str | None = None) -> None:
    """The safety corridor: the exact offset curves at ``±d`` (m, >= 0;
    nothing is drawn for 0) drawn thin, the band between them shaded."""
    check_ax(ax)
    _check_curve(path)
    d = args.distance(d, "d")
    check_color(color)
    check_text(label)
    if d == 0:
        return
    left, right = offset_points(path, d), offset_points(path, -d)
    band = np.vstack([left, right[::-1]])
    ax.fill(band[:, 0], band[:, 1], color=color, alpha=0.10, lw=0, zorder=3, label=label)
    for side in (left, right):
        ax.plot(side[:, 0], side[:, 1], color=color, lw=0.8, ls=":", zorder=3)


def curvature_profile(path: Curve, n: int = _PROFILE_SAMPLES) -> tuple[np.ndarray, np.ndarray]:
    """``(s, kappa)``: signed curvature (1/m) against arc length (m); joints
    of a path are included on both sides (the curvature may jump there)."""
    _check_curve(path)
    n = int(args.check_count(n, "n", 2, maximum=args.MAX_SAMPLES) or 2)
    if isinstance(path, PHQuintic):
        t = np.linspace(0.0, 1.0, n)
        return np.asarray(path.arc_length(t)), np.asarray(path.curvature(t))
    bps = np.asarray(path.breakpoints, dtype=float)
    per = max(8, n // max(1, len(bps) - 1))
    s_parts, k_parts = [], []
    for seg, s0, s1 in zip(path.segments, bps[:-1], bps[1:]):
        t = np.linspace(0.0, 1.0, per)
        # Clipped to the next breakpoint: s0 + L_seg may round one ulp past it.
        s_parts.append(np.minimum(s0 + np.asarray(seg.arc_length(t)), s1))
        k_parts.append(np.asarray(seg.curvature(t)))
    return np.concatenate(s_parts), np.concatenate(k_parts)


def draw_curvature(ax: Any, path: Curve, kappa_max: float | None = None, label: str | None = None, *,
                   bound: bool = True, **kw: Any) -> Any:
    """Signed curvature (1/m) against arc length (m), with the
    ``±kappa_max`` lines (1/m; none when None or not ``bound``)."""
    check_ax(ax)
    from matplotlib.lines import Line2D
    _check_curve(path)
    kappa_max = check_kappa(kappa_max)
    check_text(label)
    args.check_flag(bound, "bound")
    check_props(lambda: Line2D([], [], **kw), kw, "draw_curvature")
    s, k = curvature_profile(path)
    kw.setdefault("lw", 1.6)
    (line,) = ax.plot(s, k, label=label, **kw)
    if bound and kappa_max is not None:
        for sign in (1, -1):
            ax.axhline(sign * kappa_max, color="k", ls="--", lw=1.0,
                       label=f"±κ_max = ±{kappa_max:g} 1/m" if sign == 1 else None)
    ax.axhline(0.0, color="0.7", lw=0.6)
    ax.set_xlabel("arc length s (m)")
    ax.set_ylabel("signed curvature κ (1/m)")
    ax.grid(True, alpha=0.3)
    return line


def finish_map(ax: Any, title: str | None = None, legend: bool | str = "below", fontsize: float = 7.5,
               ncol: int = 1) -> None:
    """Equal aspect, axis labels (m), grid, title and a legend outside the
    map (``"below"`` or ``"right"``; ``False`` for none) so it hides nothing."""
    ax.set_aspect("equal", adjustable="datalim")
    ax.autoscale_view()
    ax.margins(0.06)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, alpha=0.25)
    if title:
        ax.set_title(title, fontsize=10)
    if legend == "right":
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=fontsize, frameon=False, ncol=ncol)
    elif legend:
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.08), fontsize=fontsize, frameon=False, ncol=ncol)


def scene_arrow(paths: Sequence[Any], obstacles: Sequence[Any]) -> float:
    """Arrow length from the size of the scene (data limits are not ready
    until patches are added)."""
    pts = [np.asarray(p.sample(64)) for p in paths if p is not None]
    for o in obstacles:
        x0, y0, x1, y1 = as_obstacle(o).bounds
        pts.append(np.array([[x0, y0], [x1, y1]]))
    if not pts:
        return 1.0
    a = np.vstack(pts)
    span = float(np.max(a.max(axis=0) - a.min(axis=0)))
    return 0.07 * span if span > 0 else 1.0


def magnitudes(path: Curve) -> list[float]:
    """Tangent magnitudes at the ends of every segment as multiples of its
    chord: ``[k0, k1]`` for a quintic, ``[k0, kW-, kW+, k1]`` for a chain."""
    out: list[float] = []
    for seg in (path.segments if isinstance(path, PHPath) else [path]):
        cp = np.asarray(seg.control_points)
        chord = float(np.hypot(*(cp[-1] - cp[0])))
        w = np.asarray(seg.w)
        out += [float(abs(w[0]) ** 2) / chord, float(abs(w[2]) ** 2) / chord] if chord > 0 else [math.nan, math.nan]
    return out


def joint_pose(path: Curve) -> Pose | None:
    """The intermediate pose of a two-segment chain (None for one segment)."""
    if isinstance(path, PHPath) and len(path.segments) > 1:
        return path.segments[0].end
    return None
