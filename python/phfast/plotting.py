"""Figures of PH paths, obstacles and the paper's experiment (matplotlib).

matplotlib is an optional extra (``pip install 'phfast[plot]'``): this module
imports it only inside its functions, so ``import phfast.plotting`` works
without it and :func:`available` says whether figures can be drawn. Figures
are rendered with the Agg backend on their own ``Figure`` objects (pyplot's
global state is never touched), so they can be made from worker threads.

Conventions in every panel: equal aspect; obstacles filled grey with their
safety zone (the obstacle grown by ``d_safe``, exact: a rounded polygon or a
larger disk) shaded around them; the start pose as a green arrow, the goal
pose as a red arrow (the paper's convention), intermediate poses in gold (black edge);
legends give each path's length ``L`` (m), bending energy ``E`` (1/m) and
maximum curvature (1/m).

Functions drawing one panel take an output file or a matplotlib ``Axes``;
functions drawing several panels take an output file or a ``Figure``. They
return the file name written (``None`` when drawing into an Axes/Figure).
:func:`paper_figures` writes all figures of :func:`phfast.experiments.run_paper`
and returns their names.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path as FsPath
from typing import TYPE_CHECKING, Any

import numpy as np

from ._core import PHPath, PHQuintic, Pose
from .cases import CASES, classify, intermediate_heading
from .geometry import Circle, as_obstacle

if TYPE_CHECKING:  # pragma: no cover
    from .experiments import Scenario, SweepResult
    from .planning import PlanResult

__all__ = [
    "available",
    "draw_obstacles",
    "draw_pose",
    "draw_path",
    "draw_corridor",
    "draw_curvature",
    "path_label",
    "plot_plan",
    "fig_path_obstacle",
    "fig_baseline_stages",
    "fig_baseline_final",
    "fig_proposed",
    "fig_curvature_constraint",
    "fig_iterations",
    "fig_final",
    "fig_cases",
    "fig_feasibility",
    "fig_energy",
    "fig_placements",
    "paper_figures",
]

DPI = 120
START_COLOR = "tab:green"
GOAL_COLOR = "tab:red"
WAYPOINT_COLOR = "gold"  # drawn with a black edge
OBSTACLE_COLOR = "0.45"
SAFETY_COLOR = "tab:red"
#: Colours of the methods (labels of experiments.METHODS) in every figure.
METHOD_COLORS = {
    "direct PH": "0.35",
    "curvature (baseline)": "tab:purple",
    "waypoint, paper rule": "tab:orange",
    "waypoint, tangent rule": "tab:blue",
    "waypoint, search": "tab:brown",
}
_FALLBACK_COLORS = ("tab:blue", "tab:purple", "tab:brown", "tab:orange", "tab:pink", "tab:olive", "tab:cyan", "0.3")
_PATH_SAMPLES = 400
_PROFILE_SAMPLES = 1200
_ARC_POINTS = 24


def available() -> bool:
    """Whether matplotlib can be imported (figures can be drawn)."""
    try:
        import matplotlib  # noqa: F401
        from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: F401
    except ImportError:
        return False
    return True


# ----------------------------------------------------------------------------
# Figure plumbing
# ----------------------------------------------------------------------------


def _new_figure(figsize: tuple[float, float], **kw: Any):
    """A Figure with an Agg canvas (no pyplot, no global backend switch)."""
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError as e:  # pragma: no cover - exercised without matplotlib
        raise ImportError("phfast.plotting needs matplotlib: pip install 'phfast[plot]'") from e
    fig = Figure(figsize=figsize, layout="constrained", **kw)
    FigureCanvasAgg(fig)
    return fig


def _is_axes(obj: Any) -> bool:
    try:
        from matplotlib.axes import Axes
    except ImportError:  # pragma: no cover
        return False
    return isinstance(obj, Axes)


def _is_figure(obj: Any) -> bool:
    try:
        from matplotlib.figure import FigureBase
    except ImportError:  # pragma: no cover
        return False
    return isinstance(obj, FigureBase)


def _single(target: Any, figsize: tuple[float, float]):
    """(figure or None, axes) for a one-panel function."""
    if _is_axes(target):
        return None, target
    fig = _new_figure(figsize)
    return fig, fig.add_subplot()


def _multi(target: Any, figsize: tuple[float, float]):
    """(figure to save or None, figure to draw on) for a multi-panel function."""
    if _is_figure(target):
        return None, target
    fig = _new_figure(figsize)
    return fig, fig


def _save(fig: Any, target: Any) -> str | None:
    """Saves ``fig`` (if it was created here) to ``target``; its name."""
    if fig is None:
        return None
    path = FsPath(target)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    return path.name


def _color(label: str, i: int) -> str:
    return METHOD_COLORS.get(label, _FALLBACK_COLORS[i % len(_FALLBACK_COLORS)])


# ----------------------------------------------------------------------------
# Drawing primitives
# ----------------------------------------------------------------------------


def _signed_area(poly: np.ndarray) -> np.ndarray:
    """Signed areas of polygons ``(..., n, 2)``."""
    x, y = poly[..., 0], poly[..., 1]
    return 0.5 * np.sum(x * np.roll(y, -1, axis=-1) - np.roll(x, -1, axis=-1) * y, axis=-1)


def _is_convex(v: np.ndarray) -> bool:
    e = np.roll(v, -1, axis=0) - v
    cross = e[:, 0] * np.roll(e[:, 1], -1) - e[:, 1] * np.roll(e[:, 0], -1)
    return bool(np.all(cross >= -1e-12 * np.max(np.abs(v))) or np.all(cross <= 1e-12 * np.max(np.abs(v))))


def _rounded_outline(v: np.ndarray, r: float) -> np.ndarray:
    """Exact boundary of a convex polygon ``v`` (n, 2) grown by ``r``: its
    edges pushed out by ``r`` joined by circular arcs about the vertices."""
    if _signed_area(v) < 0:
        v = v[::-1]
    if r <= 0:
        return np.vstack([v, v[:1]])
    e = np.roll(v, -1, axis=0) - v  # edge i: v[i] -> v[i+1]
    out_angle = np.arctan2(-e[:, 0], e[:, 1])  # outward normal of a CCW edge
    a0 = np.roll(out_angle, 1)  # normal of the edge into vertex i
    sweep = np.mod(out_angle - a0, 2 * np.pi)
    ang = a0[:, None] + sweep[:, None] * np.linspace(0.0, 1.0, _ARC_POINTS)[None, :]
    pts = v[:, None, :] + r * np.stack([np.cos(ang), np.sin(ang)], axis=-1)
    pts = pts.reshape(-1, 2)
    return np.vstack([pts, pts[:1]])


def _minkowski_path(v: np.ndarray, r: float):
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


def draw_obstacles(
    ax: Any,
    obstacles: Sequence[Any],
    d_safe: float = 0.0,
    *,
    safety_circle: bool = False,
    label: bool = True,
) -> None:
    """Obstacles filled grey with their exact safety zone (grown by
    ``d_safe``) shaded and outlined; with ``safety_circle`` also the paper's
    safety circle (the enclosing circle grown by ``d_safe``), dashed."""
    from matplotlib.patches import Circle as CirclePatch
    from matplotlib.patches import PathPatch
    from matplotlib.patches import Polygon as PolygonPatch

    first = True
    for o in obstacles:
        o = as_obstacle(o)
        lab_o = "obstacle" if (label and first) else None
        lab_s = f"safety zone (d_safe = {d_safe:g} m)" if (label and first and d_safe > 0) else None
        if isinstance(o, Circle):
            if d_safe > 0:
                ax.add_patch(CirclePatch(o.center, o.radius + d_safe, facecolor=SAFETY_COLOR, alpha=0.12,
                                         edgecolor="none", label=lab_s, zorder=1))
                ax.add_patch(CirclePatch(o.center, o.radius + d_safe, facecolor="none", edgecolor=SAFETY_COLOR,
                                         lw=0.8, alpha=0.7, zorder=1))
            ax.add_patch(CirclePatch(o.center, o.radius, facecolor=OBSTACLE_COLOR, edgecolor="k", lw=0.8,
                                     label=lab_o, zorder=2))
        else:
            v = np.asarray(o.vertices, dtype=float)
            rounding = float(getattr(o, "rounding", 0.0))
            convex = _is_convex(v)
            if d_safe > 0:
                r = rounding + d_safe
                ax.add_patch(PathPatch(_minkowski_path(v, r), facecolor=SAFETY_COLOR, alpha=0.12, edgecolor="none",
                                       label=lab_s, zorder=1))
                if convex:
                    ring = _rounded_outline(v, r)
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
                                     label="safety circle (r_d + d_safe)" if (label and first) else None, zorder=1))
            ax.plot([cx], [cy], "k+", ms=6, zorder=2)
        first = False


def _arrow_length(ax: Any, scale: float | None) -> float:
    if scale is not None:
        return scale
    x0, x1 = ax.dataLim.intervalx
    y0, y1 = ax.dataLim.intervaly
    span = max(x1 - x0, y1 - y0)
    return 0.08 * span if np.isfinite(span) and span > 0 else 1.0


def draw_pose(ax: Any, pose: Pose, color: str = START_COLOR, label: str | None = None, length: float | None = None,
              **kw: Any) -> None:
    """A pose as an arrow (tail at the position) with a dot at the position."""
    L = _arrow_length(ax, length)
    dx, dy = L * math.cos(pose.heading), L * math.sin(pose.heading)
    edge = "k" if color == WAYPOINT_COLOR else color
    ax.arrow(pose.x, pose.y, dx, dy, width=0.06 * L, head_width=0.32 * L, head_length=0.36 * L,
             length_includes_head=True, facecolor=color, edgecolor=edge, linewidth=0.7, label=label,
             zorder=6, **kw)
    ax.plot([pose.x], [pose.y], "o", color=color, mec=edge, ms=4, zorder=6)


def _deg(p: Pose) -> str:
    return f"({p.x:.3g}, {p.y:.3g}, {math.degrees(p.heading) % 360:.0f}°)"


def draw_endpoints(ax: Any, start: Pose, goal: Pose, length: float | None = None, label: bool = True) -> None:
    """Start (green) and goal (red) arrows."""
    draw_pose(ax, start, START_COLOR, f"start {_deg(start)}" if label else None, length)
    draw_pose(ax, goal, GOAL_COLOR, f"goal {_deg(goal)}" if label else None, length)


def path_label(name: str | None, path: PHPath | PHQuintic | None = None, result: Any = None) -> str:
    """``name: L = .. m, E = .., max|κ| = ..`` (plus "infeasible" for a
    result that is not feasible)."""
    if result is not None:
        L, E, K = result.length, result.bending_energy, result.max_curvature
    elif path is not None:
        L, E, K = path.length, path.bending_energy, path.max_curvature
    else:
        return name or ""
    txt = f"L = {L:.2f} m, E = {E:.3g} 1/m, max|κ| = {K:.3g} 1/m"
    if result is not None and not result.feasible:
        txt += " (infeasible)"
    return f"{name}: {txt}" if name else txt


def draw_path(ax: Any, path: PHPath | PHQuintic, label: str | None = None, *, joints: bool = True, **kw: Any):
    """The path (sampled by arc length); dots at segment joints."""
    pts = np.asarray(path.sample(_PATH_SAMPLES))
    kw.setdefault("lw", 2.0)
    (line,) = ax.plot(pts[:, 0], pts[:, 1], label=label, zorder=kw.pop("zorder", 4), **kw)
    segs = getattr(path, "segments", None)
    if joints and segs is not None and len(segs) > 1:
        j = np.array([s.control_points[-1] for s in segs[:-1]], dtype=float)
        ax.plot(j[:, 0], j[:, 1], "o", color=line.get_color(), ms=4, mfc="white", zorder=5)
    return line


def _offset_points(path: PHPath | PHQuintic, d: float, n: int = 200) -> np.ndarray:
    segs = path.segments if hasattr(path, "segments") else [path]
    t = np.linspace(0.0, 1.0, n)
    return np.vstack([np.asarray(s.offset(d).point(t)) for s in segs])


def draw_corridor(ax: Any, path: PHPath | PHQuintic, d: float, color: str = "tab:blue", label: str | None = None) -> None:
    """The safety corridor: the exact (rational) offset curves at ``±d``,
    drawn thin, and the band between them shaded."""
    if d <= 0:
        return
    left, right = _offset_points(path, d), _offset_points(path, -d)
    band = np.vstack([left, right[::-1]])
    ax.fill(band[:, 0], band[:, 1], color=color, alpha=0.10, lw=0, zorder=3, label=label)
    for side in (left, right):
        ax.plot(side[:, 0], side[:, 1], color=color, lw=0.8, ls=":", zorder=3)


def curvature_profile(path: PHPath | PHQuintic, n: int = _PROFILE_SAMPLES) -> tuple[np.ndarray, np.ndarray]:
    """``(s, kappa)``: signed curvature (1/m) against arc length (m); joints
    of a path are included on both sides (the curvature may jump there)."""
    if isinstance(path, PHQuintic):
        t = np.linspace(0.0, 1.0, n)
        return np.asarray(path.arc_length(t)), np.asarray(path.curvature(t))
    bps = np.asarray(path.breakpoints, dtype=float)
    per = max(8, n // max(1, len(bps) - 1))
    s_parts, k_parts = [], []
    for seg, s0 in zip(path.segments, bps[:-1]):
        t = np.linspace(0.0, 1.0, per)
        s_parts.append(s0 + np.asarray(seg.arc_length(t)))
        k_parts.append(np.asarray(seg.curvature(t)))
    return np.concatenate(s_parts), np.concatenate(k_parts)


def draw_curvature(ax: Any, path: PHPath | PHQuintic, kappa_max: float | None = None, label: str | None = None,
                   *, bound: bool = True, **kw: Any):
    """Signed curvature against arc length, with the ``±kappa_max`` lines."""
    s, k = curvature_profile(path)
    kw.setdefault("lw", 1.6)
    (line,) = ax.plot(s, k, label=label, **kw)
    if bound and kappa_max is not None:
        for sign in (1, -1):
            ax.axhline(sign * kappa_max, color="k", ls="--", lw=1.0,
                       label=f"±κ_max = ±{kappa_max:g} 1/m" if sign == 1 else None)
    ax.axhline(0.0, color="0.7", lw=0.6)
    ax.set_xlabel("arc length s (m)")
    ax.set_ylabel("curvature κ (1/m)")
    ax.grid(True, alpha=0.3)
    return line


def _finish_map(ax: Any, title: str | None = None, legend: bool = True, legend_out: bool = False) -> None:
    """Equal aspect, labels, grid, title and a legend outside the map
    (right of it with ``legend_out``, else below it) so it hides nothing."""
    ax.set_aspect("equal", adjustable="datalim")
    ax.autoscale_view()
    ax.margins(0.06)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, alpha=0.25)
    if title:
        ax.set_title(title, fontsize=10)
    if legend:
        if legend_out:
            ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=7.5, frameon=False)
        else:
            ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.09), fontsize=7.5, frameon=False)


def _scene_arrow(paths: Sequence[Any], obstacles: Sequence[Any]) -> float:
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


# ----------------------------------------------------------------------------
# One plan
# ----------------------------------------------------------------------------


def _draw_waypoints(ax: Any, waypoints: Sequence[Pose], length: float, label: bool | str = True) -> None:
    """Intermediate poses as gold arrows (``label``: True, False or a tag)."""
    tag = f" ({label})" if isinstance(label, str) else ""
    for i, w in enumerate(waypoints):
        lab = f"intermediate pose{tag} {_deg(w)}" if (label and i == 0) else None
        draw_pose(ax, w, WAYPOINT_COLOR, lab, length)


def plot_plan(
    result: PlanResult,
    obstacles: Sequence[Any],
    path_or_file: Any,
    title: str | None = None,
    *,
    d_safe: float = 0.0,
    kappa_max: float | None = None,
    profile: bool = True,
) -> str | None:
    """One PlanResult: its path with the obstacles, poses and intermediate
    poses, and (when writing a file and ``profile``) the curvature profile
    against ``kappa_max`` in a second panel. ``path_or_file`` is an output
    file name or an Axes (then only the map is drawn)."""
    if _is_axes(path_or_file):
        fig, ax, axk = None, path_or_file, None
    else:
        fig = _new_figure((11, 6) if profile else (7, 6))
        if profile and result.path is not None:
            ax, axk = fig.subplots(1, 2, width_ratios=[1.2, 1])
        else:
            ax, axk = fig.add_subplot(), None
    label = result.method + ("" if result.feasible else " (infeasible)")
    draw_obstacles(ax, obstacles, d_safe)
    if result.path is not None:
        L = _scene_arrow([result.path], obstacles)
        draw_path(ax, result.path, path_label(result.method, result=result), color="tab:blue")
        draw_endpoints(ax, result.path.start, result.path.end, L)
        _draw_waypoints(ax, result.waypoints, L)
    t = title or f"{label} — case {_case_str(result.case)}"
    if result.reason:
        t += f"\n{result.reason}"
    _finish_map(ax, t)
    if axk is not None and result.path is not None:
        draw_curvature(axk, result.path, kappa_max, result.method, color="tab:blue")
        axk.legend(fontsize=8)
        axk.set_title("curvature profile", fontsize=10)
    return _save(fig, path_or_file)


# ----------------------------------------------------------------------------
# The paper's figures
# ----------------------------------------------------------------------------


def _res(results: Mapping[str, Any], label: str) -> PlanResult:
    r = results[label]
    return r[0] if isinstance(r, tuple) else r


def fig_path_obstacle(target: Any, sc: Scenario, results: Mapping[str, Any]) -> str | None:
    """Figure 11: the unmodified PH path through the obstacle, the poses and
    the safety circle."""
    fig, ax = _single(target, (6.5, 8.5))
    r = _res(results, "direct PH")
    assert r.path is not None  # plan() always builds a path
    draw_obstacles(ax, sc.obstacles, sc.d_safe, safety_circle=True)
    L = _scene_arrow([r.path], sc.obstacles)
    draw_path(ax, r.path, path_label("PH quintic", result=r), color=METHOD_COLORS["direct PH"])
    draw_endpoints(ax, sc.start, sc.goal, L)
    c = r.case
    _finish_map(ax, f"Fig. 11 — the PH path with the obstacle (case {c.letter}, {'safe' if c.safe else 'unsafe'})\n"
                    f"min clearance {r.min_clearance:.3g} m: {r.reason or 'clear'}")
    return _save(fig, target)


def _case_str(c: Any) -> str:
    return c.letter + ("'" if c.inverted else "")


def _k_over_chord(seg: PHQuintic) -> float:
    """Tangent magnitude k0 = |w0|^2 of a segment, as a multiple of its chord."""
    cp = np.asarray(seg.control_points)
    chord = float(np.hypot(*(cp[-1] - cp[0])))
    return float(abs(np.asarray(seg.w)[0]) ** 2) / chord if chord > 0 else math.nan


def fig_baseline_stages(target: Any, sc: Scenario, results: Mapping[str, Any]) -> str | None:
    """Figure 12: stages of the baseline (symmetric scaling k0 = k1)."""
    from matplotlib import colormaps

    fig, ax = _single(target, (9, 7))
    r = _res(results, "curvature (baseline)")
    draw_obstacles(ax, sc.obstacles, sc.d_safe)
    stages = list(r.stages)
    L = _scene_arrow(stages or [r.path], sc.obstacles)
    cmap = colormaps["viridis"]
    for i, p in enumerate(stages):
        f = _k_over_chord(p.segments[0])
        clear = p.min_clearance(list(sc.obstacles))[0] if sc.obstacles else math.inf
        ok = "clears" if clear >= sc.d_safe else ("crosses" if clear == 0 else f"clearance {clear:.2f} m")
        draw_path(ax, p, f"k0 = k1 = {f:.2g}·chord ({ok}): " + path_label(None, p),
                  color=cmap(i / max(1, len(stages) - 1) * 0.9), lw=1.6)
    draw_endpoints(ax, sc.start, sc.goal, L)
    _finish_map(ax, "Fig. 12 — curvature manipulation (baseline):\nsymmetric scaling of the tangent magnitudes k0 = k1",
                legend_out=True)
    return _save(fig, target)


def _map_and_profile(target: Any, figsize=(12, 7.5)):
    fig, f = _multi(target, figsize)
    ax, axk = f.subplots(1, 2, width_ratios=[1, 1.1])
    return fig, ax, axk


def fig_baseline_final(target: Any, sc: Scenario, results: Mapping[str, Any]) -> str | None:
    """Figure 13: the baseline's final path and its curvature profile."""
    fig, ax, axk = _map_and_profile(target)
    r = _res(results, "curvature (baseline)")
    assert r.path is not None  # plan() always builds a path
    col = METHOD_COLORS["curvature (baseline)"]
    draw_obstacles(ax, sc.obstacles, sc.d_safe)
    L = _scene_arrow([r.path], sc.obstacles)
    draw_path(ax, r.path, path_label("baseline", result=r), color=col)
    draw_endpoints(ax, sc.start, sc.goal, L)
    k = r.path.segments[0]
    w = np.asarray(k.w)
    chord = sc.start.distance_to(sc.goal)
    _finish_map(ax, f"Fig. 13 — baseline final path (k0 = {abs(w[0])**2 / chord:.2g}·chord, "
                    f"k1 = {abs(w[2])**2 / chord:.2g}·chord)\n{r.reason or 'feasible'}")
    draw_curvature(axk, r.path, sc.kappa_max, "baseline", color=col)
    axk.legend(fontsize=8)
    axk.set_title(f"curvature profile: max|κ| = {r.max_curvature:.3g} 1/m, E = {r.bending_energy:.3g} 1/m", fontsize=10)
    return _save(fig, target)


def fig_proposed(target: Any, sc: Scenario, results: Mapping[str, Any], label: str = "waypoint, paper rule") -> str | None:
    """Figure 14: the waypoint method with the paper's rule: the path, the
    intermediate pose on the safety circle."""
    fig, ax = _single(target, (7, 8.8))
    r = _res(results, label)
    assert r.path is not None  # plan() always builds a path
    draw_obstacles(ax, sc.obstacles, sc.d_safe, safety_circle=True)
    L = _scene_arrow([r.path], sc.obstacles)
    direct = results.get("direct PH")
    if direct is not None:
        direct_path = _res(results, "direct PH").path
        assert direct_path is not None  # plan() always builds a path
        draw_path(ax, direct_path, "unmodified PH path", color="0.6", lw=1.0, ls="--")
    draw_path(ax, r.path, path_label(label, result=r), color=METHOD_COLORS.get(label, "tab:orange"))
    draw_endpoints(ax, sc.start, sc.goal, L)
    _draw_waypoints(ax, r.waypoints, L)
    halves = ", ".join(_case_str(classify(a, b)) for a, b in zip([sc.start, *r.waypoints], [*r.waypoints, sc.goal]))
    _finish_map(ax, f"Fig. 14 — the proposed method ({label}); segment cases: {halves}\n"
                    f"{r.iterations} iteration(s), min clearance {r.min_clearance:.3g} m")
    return _save(fig, target)


def fig_curvature_constraint(target: Any, sc: Scenario, results: Mapping[str, Any],
                             label: str = "waypoint, tangent rule") -> str | None:
    """Figure 15: the proposed path with the curvature constraint: its
    curvature profile against ``kappa_max``."""
    fig, ax, axk = _map_and_profile(target)
    r = _res(results, label)
    assert r.path is not None  # plan() always builds a path
    col = METHOD_COLORS.get(label, "tab:blue")
    draw_obstacles(ax, sc.obstacles, sc.d_safe)
    L = _scene_arrow([r.path], sc.obstacles)
    draw_path(ax, r.path, path_label(label, result=r), color=col)
    draw_endpoints(ax, sc.start, sc.goal, L)
    _draw_waypoints(ax, r.waypoints, L)
    _finish_map(ax, f"Fig. 15 — the proposed path with the curvature constraint ({label})")
    draw_curvature(axk, r.path, sc.kappa_max, label, color=col)
    for s in np.asarray(r.path.breakpoints)[1:-1]:
        axk.axvline(s, color="0.3", lw=0.8, ls=":")
    axk.legend(fontsize=8)
    axk.set_title(f"max|κ| = {r.max_curvature:.3g} 1/m ≤ κ_max = {sc.kappa_max:g} 1/m: "
                  f"{'yes' if sc.kappa_max is None or r.max_curvature <= sc.kappa_max * (1 + 1e-12) else 'no'}"
                  "  (dotted: intermediate pose)", fontsize=9)
    return _save(fig, target)


def fig_iterations(target: Any, sc: Scenario, results: Mapping[str, Any], label: str = "waypoint, paper rule") -> str | None:
    """Figure 16: the iterative process: every stage of the waypoint method
    (light to dark), the final path thick."""
    from matplotlib import colormaps
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    fig, ax = _single(target, (8, 8.8))
    r = _res(results, label)
    assert r.path is not None  # plan() always builds a path
    draw_obstacles(ax, sc.obstacles, sc.d_safe, safety_circle=True)
    stages = list(r.stages)
    L = _scene_arrow(stages or [r.path], sc.obstacles)
    cmap = colormaps["plasma_r"]
    norm = Normalize(0, max(1, len(stages) - 1))
    obs = list(sc.obstacles)
    for i, p in enumerate(stages):
        draw_path(ax, p, None, color=cmap(0.15 + 0.7 * norm(i)), lw=1.0, alpha=0.9, zorder=3)
    # Intermediate poses of the stages (one marker array, no loop over points).
    joints = np.array([s.segments[0].control_points[-1] for s in stages if len(s.segments) > 1], dtype=float)
    if len(joints):
        ax.plot(joints[:, 0], joints[:, 1], "x", color="k", ms=5, label=f"tried intermediate poses ({len(joints)})", zorder=5)
    if stages:
        clear0 = stages[0].min_clearance(obs)[0] if obs else math.inf
        ax.plot([], [], color=cmap(0.15), lw=1.0, label=f"stage 1 (unmodified, clearance {clear0:.2g} m)")
    draw_path(ax, r.path, "final: " + path_label(None, result=r), color="k", lw=2.4)
    draw_endpoints(ax, sc.start, sc.goal, L)
    _draw_waypoints(ax, r.waypoints, L)
    sm = ScalarMappable(norm=norm, cmap=cmap)
    cb = ax.figure.colorbar(sm, ax=ax, shrink=0.6, pad=0.02)
    cb.set_label("stage")
    _finish_map(ax, f"Fig. 16 — the iterative process ({label}): {len(stages)} stages, "
                    f"{r.iterations} rounds")
    return _save(fig, target)


def fig_final(target: Any, sc: Scenario, results: Mapping[str, Any],
              labels: Sequence[str] = ("waypoint, search", "waypoint, tangent rule")) -> str | None:
    """Figure 17: the final obstacle-free paths with their safety corridor
    (exact offset curves at ±d_safe) and curvature profiles."""
    fig, ax, axk = _map_and_profile(target, (12.5, 8))
    draw_obstacles(ax, sc.obstacles, sc.d_safe)
    rs = [(lab, _res(results, lab)) for lab in labels if lab in results]
    L = _scene_arrow([r.path for _, r in rs], sc.obstacles)
    for i, (lab, r) in enumerate(rs):
        assert r.path is not None  # plan() always builds a path
        col = _color(lab, i)
        draw_corridor(ax, r.path, sc.d_safe, col, f"corridor ±{sc.d_safe:g} m ({lab})" if i == 0 else None)
        draw_path(ax, r.path, path_label(lab, result=r), color=col)
        _draw_waypoints(ax, r.waypoints, L, label=lab)
        draw_curvature(axk, r.path, sc.kappa_max, lab, bound=(i == 0), color=col)
    draw_endpoints(ax, sc.start, sc.goal, L)
    chord = sc.start.distance_to(sc.goal)
    _finish_map(ax, f"Fig. 17 — final obstacle-free paths (chord {chord:.2f} m)")
    axk.legend(fontsize=8)
    axk.set_title("curvature profiles", fontsize=10)
    return _save(fig, target)


# Example headings (degrees) per quadrant for the case grid: the chord points
# along +y (as in the paper's scenario), the headings sit inside each quadrant.
_QUADRANT_DEG = {1: 60.0, 2: 120.0, 3: 240.0, 4: 300.0}
_CASE_QUADRANTS = {"a": (1, 2), "b": (1, 3), "c": (1, 4), "d": (2, 3), "e": (2, 4), "f": (3, 4),
                   "g": (1, 1), "h": (2, 2), "i": (3, 3), "j": (4, 4)}


def _case_example(letter: str, chord: float = 10.0, radius: float = 1.6):
    """(start, goal, waypoint or None, obstacle circle) for a case: the start
    at the origin, the goal ``chord`` m up the y axis; for an unsafe case the
    intermediate pose has the section 4.2 heading and sits on a circle about
    the chord midpoint where that heading is tangent to it (the side with the
    lower bending energy)."""
    qs, qf = _CASE_QUADRANTS[letter]
    hs, hf = _QUADRANT_DEG[qs], _QUADRANT_DEG[qf]
    if qs == qf:  # spread same-quadrant headings a little
        hs, hf = hs - 10.0, hf + 10.0
    start, goal = Pose.from_degrees(0.0, 0.0, hs), Pose.from_degrees(0.0, chord, hf)
    circle = Circle((0.0, chord / 2), radius)
    h = intermediate_heading(start, goal)
    if h is None:
        return start, goal, None, circle
    best: tuple[float, Pose] | None = None
    for side in (1.0, -1.0):
        w = Pose(side * radius * -math.sin(h), chord / 2 + side * radius * math.cos(h), h)
        p = PHPath([PHQuintic.from_poses(start, w), PHQuintic.from_poses(w, goal)])
        if best is None or p.bending_energy < best[0]:
            best = (p.bending_energy, w)
    assert best is not None  # set by the first side
    return start, goal, best[1], circle


def fig_cases(target: Any) -> str | None:
    """The case table (section 3) as a 2x5 grid: an example pose pair per
    case a-j, its default PH quintic, and for the unsafe cases the
    intermediate pose (section 4.2) and the two-segment path through it."""
    from matplotlib.patches import Circle as CirclePatch

    fig, f = _multi(target, (17, 10.5))
    axes = f.subplots(2, 5).ravel()
    for ax, letter in zip(axes, CASES):
        start, goal, w, circle = _case_example(letter)
        info = classify(start, goal)
        direct = PHQuintic.from_poses(start, goal)
        L = 1.4
        if w is None:
            draw_path(ax, direct, "default PH: " + f"E = {direct.bending_energy:.3g}", color="tab:blue")
        else:
            ax.add_patch(CirclePatch(circle.center, circle.radius, facecolor="none", edgecolor="0.5", ls="--", lw=0.8,
                                     label="circle W is tangent to (illustrative)"))
            draw_path(ax, direct, f"default PH: E = {direct.bending_energy:.3g}", color="0.55", lw=1.2, ls="--")
            p = PHPath([PHQuintic.from_poses(start, w), PHQuintic.from_poses(w, goal)])
            c1, c2 = classify(start, w), classify(w, goal)
            draw_path(ax, p, f"via pose: E = {p.bending_energy:.3g} (halves {_case_str(c1)}, {_case_str(c2)})",
                      color="tab:blue")
            draw_pose(ax, w, WAYPOINT_COLOR, f"θ_iwp = {math.degrees(w.heading) % 360:.0f}°", L)
        draw_endpoints(ax, start, goal, L, label=False)
        inv = " inv." if info.inverted else ""
        ax.set_title(f"case {letter}{inv}: Q{info.start_quadrant} → Q{info.goal_quadrant} "
                     f"({'safe' if info.safe else 'unsafe'})\nθs = {math.degrees(start.heading):.0f}°, "
                     f"θf = {math.degrees(goal.heading):.0f}°", fontsize=9)
        ax.set_aspect("equal", adjustable="datalim")
        ax.margins(0.08)
        ax.grid(True, alpha=0.25)
        ax.tick_params(labelsize=7)
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.06), fontsize=7, frameon=False)
    f.suptitle("The paper's cases a–j (start green, goal red, intermediate pose gold; world-frame quadrants; ' = inverted)",
               fontsize=11)
    return _save(fig, target)


def _edges(c: np.ndarray) -> np.ndarray:
    """Cell edges from cell centres (uniform or not)."""
    c = np.asarray(c, dtype=float)
    if c.size == 1:
        return np.array([c[0] - 0.5, c[0] + 0.5])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])


def _heading_axes(ax: Any, sw: SweepResult) -> None:
    ax.set_xlabel("start heading (deg)")
    ax.set_ylabel("goal heading (deg)")
    ax.set_aspect("equal")


def _band_rect(ax: Any, s_band=(40.0, 60.0), g_band=(30.0, 55.0)) -> None:
    from matplotlib.patches import Rectangle as RectPatch

    ax.add_patch(RectPatch((s_band[0], g_band[0]), s_band[1] - s_band[0], g_band[1] - g_band[0], fill=False,
                           edgecolor="k", lw=2.0, ls="--", label="paper's band (start 40–60°, goal 30–55°)", zorder=5))


def fig_feasibility(target: Any, sw: SweepResult, title: str = "", band: bool = False) -> str | None:
    """Feasibility maps, one panel per method, over (start, goal) heading;
    with ``band`` the paper's claimed band of the baseline is drawn on the
    curvature method's panel."""
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    methods = list(sw.feasible)
    fig, f = _multi(target, (5.2 * len(methods) + 0.5, 5.4))
    axes = np.atleast_1d(f.subplots(1, len(methods)))
    xe, ye = _edges(sw.start_deg), _edges(sw.goal_deg)
    cmap = ListedColormap(["#e8a0a0", "#8fd18f"])
    for ax, m in zip(axes, methods):
        ok = np.asarray(sw.feasible[m], dtype=float)  # (start, goal)
        ax.pcolormesh(xe, ye, ok.T, cmap=cmap, vmin=0, vmax=1, edgecolors="face", lw=0)
        _heading_axes(ax, sw)
        ax.set_title(f"{m}: {int(ok.sum())}/{ok.size} feasible ({100 * ok.mean():.0f}%)", fontsize=10)
        handles = [Patch(color="#8fd18f", label="feasible"), Patch(color="#e8a0a0", label="infeasible")]
        if band and ("curvature" in m or m == methods[0]):
            _band_rect(ax)
            handles.append(ax.patches[-1])
        ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=len(handles), fontsize=7.5,
                  frameon=False)
    if title:
        f.suptitle(title, fontsize=11)
    return _save(fig, target)


def fig_energy(target: Any, sweeps: Sequence[tuple[str, SweepResult]]) -> str | None:
    """Bending-energy maps (log colour) per method (columns) and sweep
    (rows); infeasible pairs grey. One colour scale for the whole figure."""
    from matplotlib.colors import LogNorm

    sweeps = list(sweeps)
    methods = list(sweeps[0][1].feasible)
    fig, f = _multi(target, (5.2 * len(methods) + 1.5, 4.8 * len(sweeps)))
    axes = np.asarray(f.subplots(len(sweeps), len(methods), squeeze=False))
    vals = [np.where(sw.feasible[m], sw.energy[m], np.nan) for _, sw in sweeps for m in methods]
    allv = np.concatenate([v[np.isfinite(v) & (v > 0)].ravel() for v in vals]) if vals else np.array([])
    vmin, vmax = (float(allv.min()), float(allv.max())) if allv.size else (1e-3, 1.0)
    if vmax <= vmin:
        vmax = vmin * 10
    norm = LogNorm(vmin, vmax)
    mesh = None
    for row, (name, sw) in enumerate(sweeps):
        xe, ye = _edges(sw.start_deg), _edges(sw.goal_deg)
        for col, m in enumerate(methods):
            ax = axes[row, col]
            e = np.where(sw.feasible[m] & (sw.energy[m] > 0), sw.energy[m], np.nan)
            ax.set_facecolor("0.8")
            mesh = ax.pcolormesh(xe, ye, np.ma.masked_invalid(e).T, norm=norm, cmap="viridis")
            _heading_axes(ax, sw)
            fe = e[np.isfinite(e)]
            med = f"median E = {np.median(fe):.3g} 1/m" if fe.size else "none feasible"
            ax.set_title(f"{m} — {name}\n{med} (grey: infeasible)", fontsize=9.5)
    if mesh is not None:
        cb = f.colorbar(mesh, ax=axes.ravel().tolist(), shrink=0.8)
        cb.set_label("bending energy E (1/m, log scale)")
    return _save(fig, target)


def fig_placements(target: Any, place_results: Mapping[str, Mapping[str, Any]],
                   scenarios: Mapping[str, Scenario] | None = None) -> str | None:
    """One panel per obstacle placement with every method's path.
    ``scenarios`` (label -> Scenario) supplies the obstacles and d_safe;
    by default :func:`phfast.experiments.placements`."""
    if scenarios is None:
        from .experiments import placements

        scenarios = dict(placements())
    labels = list(place_results)
    n = len(labels)
    ncols = min(3, max(1, n))
    nrows = math.ceil(n / ncols) if n else 1
    fig, f = _multi(target, (5.6 * ncols, 6.4 * nrows))
    axes = np.asarray(f.subplots(nrows, ncols, squeeze=False)).ravel()
    for ax, lab in zip(axes, labels):
        sc = scenarios.get(lab)
        rs = place_results[lab]
        obstacles = sc.obstacles if sc is not None else ()
        d_safe = sc.d_safe if sc is not None else 0.0
        draw_obstacles(ax, obstacles, d_safe, label=False)
        paths = [_res(rs, m).path for m in rs]
        L = _scene_arrow(paths, obstacles)
        for i, m in enumerate(rs):
            r = _res(rs, m)
            if r.path is None:
                continue
            short = {"curvature (baseline)": "baseline"}.get(m, m.replace("waypoint, ", ""))
            tag = "" if r.feasible else " ✗"
            draw_path(ax, r.path, f"{short}{tag}: L = {r.length:.1f} m, E = {r.bending_energy:.3g}, "
                                  f"κ = {r.max_curvature:.3g}", color=_color(m, i), lw=1.6,
                      ls="-" if r.feasible else "--")
        first = next((_res(rs, m) for m in rs if _res(rs, m).path is not None), None)
        if first is not None:
            assert first.path is not None  # chosen for having one
            draw_endpoints(ax, first.path.start, first.path.end, L, label=False)
        _finish_map(ax, lab, legend=False)
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), fontsize=7, frameon=False)
    for ax in axes[n:]:
        ax.set_visible(False)
    f.suptitle("Obstacle placements and sizes (dashed ✗: infeasible; E in 1/m, κ = max|κ| in 1/m)", fontsize=11)
    return _save(fig, target)


def paper_figures(
    out: str | FsPath,
    sc: Scenario,
    results: Mapping[str, Any],
    place_results: Mapping[str, Mapping[str, Any]],
    sw_full: SweepResult,
    sw_q1: SweepResult,
) -> list[str]:
    """Writes the paper's figures (PNG) for :func:`phfast.experiments.run_paper`
    to ``out`` and returns their file names (relative to ``out``)."""
    out = FsPath(out)
    out.mkdir(parents=True, exist_ok=True)
    written: list[str] = []

    def put(name: str, fn: Any, *args: Any, **kw: Any) -> None:
        fn(out / name, *args, **kw)
        written.append(name)

    if "direct PH" in results:
        put("fig11_path_obstacle.png", fig_path_obstacle, sc, results)
    if "curvature (baseline)" in results:
        put("fig12_baseline_stages.png", fig_baseline_stages, sc, results)
        put("fig13_baseline_final.png", fig_baseline_final, sc, results)
    if "waypoint, paper rule" in results:
        put("fig14_proposed.png", fig_proposed, sc, results)
    if "waypoint, tangent rule" in results:
        put("fig15_curvature_constraint.png", fig_curvature_constraint, sc, results)
    if "waypoint, paper rule" in results:
        put("fig16_iterations.png", fig_iterations, sc, results)
    if "waypoint, search" in results or "waypoint, tangent rule" in results:
        put("fig17_final.png", fig_final, sc, results)
    put("cases_a_to_j.png", fig_cases)
    put("feasibility_full.png", fig_feasibility, sw_full,
        f"Feasibility over all heading pairs (step {_step(sw_full):g}°), paper's poses and obstacle")
    put("feasibility_q1.png", fig_feasibility, sw_q1,
        f"Feasibility over first-quadrant headings (step {_step(sw_q1):g}°)", band=True)
    put("energy_maps.png", fig_energy, [("full circle", sw_full), ("first quadrant", sw_q1)])
    if place_results:
        put("placements.png", fig_placements, place_results)
    return written


def _step(sw: SweepResult) -> float:
    d = np.diff(np.asarray(sw.start_deg, dtype=float))
    return float(d[0]) if d.size else math.nan
