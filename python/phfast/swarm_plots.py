"""Figures of swarm plans and flights: the planned swarm, the flown paths
with their re-planning points, and an animated GIF of the flight.

matplotlib (the ``phfast[plot]`` extra) is imported lazily, so this module
imports without it.
"""

from __future__ import annotations

from pathlib import Path as FsPath
from typing import Any

import numpy as np

from .geometry import Circle, Obstacle
from .swarm import SwarmPlan, Timeline

__all__ = ["plot_swarm_plan", "plot_flight", "animate_flight"]


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _draw_obstacle(ax: Any, o: Obstacle, d_safe: float, **kw: Any) -> None:
    from matplotlib.patches import Circle as CirclePatch
    from matplotlib.patches import Polygon as PolygonPatch

    face = kw.pop("facecolor", "#c0392b")
    alpha = kw.pop("alpha", 0.6)
    if isinstance(o, Circle):
        ax.add_patch(CirclePatch(o.center, o.radius, facecolor=face, alpha=alpha, **kw))
        if d_safe > 0:
            ax.add_patch(CirclePatch(o.center, o.radius + d_safe, fill=False, ls=":", ec=face, lw=0.8))
    else:
        ax.add_patch(PolygonPatch(np.asarray(o.vertices), closed=True, facecolor=face, alpha=alpha, **kw))
        if d_safe > 0:
            (c, r) = o.inflated(d_safe).enclosing_circle()
            ax.add_patch(CirclePatch(c, r, fill=False, ls=":", ec=face, lw=0.6))


def _colors(n: int) -> list:
    plt = _plt()
    cmap = plt.get_cmap("tab10" if n <= 10 else "viridis")
    return [cmap(i % 10 if n <= 10 else i / max(1, n - 1)) for i in range(n)]


def _frame(ax: Any, plan: SwarmPlan) -> None:
    sc = plan.scenario
    for o in sc.obstacles:
        _draw_obstacle(ax, o, sc.d_safe)
    for m in sc.moving:
        _draw_obstacle(ax, m.shape, 0.0, facecolor="#8e44ad", alpha=0.3)
        off = m.offsets(max(plan.arrival_time, 1e-9))
        cx, cy = m.shape.enclosing_circle()[0]
        ax.plot(cx + off[:, 1], cy + off[:, 2], color="#8e44ad", ls="--", lw=0.8)
    for s in sc.starts:
        ax.annotate("", xy=(s.x + 4 * np.cos(s.heading), s.y + 4 * np.sin(s.heading)), xytext=(s.x, s.y),
                    arrowprops={"arrowstyle": "->", "color": "green"})
    for g in sc.goals:
        ax.annotate("", xy=(g.x + 4 * np.cos(g.heading), g.y + 4 * np.sin(g.heading)), xytext=(g.x, g.y),
                    arrowprops={"arrowstyle": "->", "color": "red"})
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def plot_swarm_plan(plan: SwarmPlan, path: str | FsPath) -> str:
    """The planned paths, obstacles and the pairwise minimum separation."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 7))
    _frame(ax, plan)
    for v, col in zip(plan.vehicles, _colors(len(plan.vehicles))):
        pts = v.path.sample(400)
        ax.plot(pts[:, 0], pts[:, 1], color=col, lw=1.5, label=f"UAV {v.index}: {v.length:.1f} m at {v.speed:.2f} m/s")
    ax.set_title(
        f"{plan.scenario.name}: arrival {plan.arrival_time:.2f} s, min separation {plan.min_separation:.2f} m"
        + ("" if plan.feasible else " (INFEASIBLE)"),
        fontsize=9,
    )
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return str(path)


def plot_flight(plan: SwarmPlan, tl: Timeline, path: str | FsPath) -> str:
    """The flown paths, pop-up obstacles and the re-planning points."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 7))
    _frame(ax, plan)
    for o in plan.scenario.popups:
        _draw_obstacle(ax, o, plan.scenario.d_safe, facecolor="#e67e22")
    cols = _colors(plan.scenario.n)
    for i, col in enumerate(cols):
        ax.plot(tl.positions[i, :, 0], tl.positions[i, :, 1], color=col, lw=1.5, label=f"UAV {i}")
        planned = plan.vehicles[i].path.sample(300)
        ax.plot(planned[:, 0], planned[:, 1], color=col, lw=0.7, ls="--", alpha=0.6)
    for e in tl.events:
        if e.kind in ("replanned", "replan-failed", "detected"):
            marker = {"replanned": "o", "replan-failed": "x", "detected": "^"}[e.kind]
            ax.plot(*e.position, marker=marker, color=cols[e.vehicle], ms=7, mec="k")
    ax.set_title(
        f"flown: spread {tl.arrival_spread:.2e} s, min separation {tl.min_separation:.2f} m, "
        f"min clearance {tl.min_clearance:.2f} m  (^ detected, o re-planned, x failed)",
        fontsize=8,
    )
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return str(path)


def animate_flight(plan: SwarmPlan, tl: Timeline, path: str | FsPath, frames: int = 80, fps: int = 12) -> str:
    """An animated GIF of the flight (pillow writer)."""
    plt = _plt()
    from matplotlib.animation import FuncAnimation, PillowWriter

    fig, ax = plt.subplots(figsize=(5.5, 5.5))
    _frame(ax, plan)
    sc = plan.scenario
    for o in sc.popups:
        _draw_obstacle(ax, o, 0.0, facecolor="#e67e22", alpha=0.25)
    cols = _colors(sc.n)
    idx = np.linspace(0, tl.positions.shape[1] - 1, frames).astype(int)
    trails = [ax.plot([], [], color=c, lw=1.2)[0] for c in cols]
    dots = [ax.plot([], [], "o", color=c, ms=5)[0] for c in cols]
    movers = []
    from matplotlib.patches import Circle as CirclePatch

    for m in sc.moving:
        (c, r) = m.shape.enclosing_circle()
        p = CirclePatch(c, r, color="#8e44ad", alpha=0.5)
        ax.add_patch(p)
        movers.append((m, p, c))
    title = ax.set_title("", fontsize=9)
    allpts = tl.positions.reshape(-1, 2)
    pad = 10.0
    ax.set_xlim(allpts[:, 0].min() - pad, allpts[:, 0].max() + pad)
    ax.set_ylim(allpts[:, 1].min() - pad, allpts[:, 1].max() + pad)

    def update(k: int):
        j = idx[k]
        for i in range(sc.n):
            trails[i].set_data(tl.positions[i, : j + 1, 0], tl.positions[i, : j + 1, 1])
            dots[i].set_data([tl.positions[i, j, 0]], [tl.positions[i, j, 1]])
        t = tl.times[j]
        for m, patch, c in movers:
            dx, dy = m.position_offset(t)
            patch.center = (c[0] + dx, c[1] + dy)
        title.set_text(f"t = {t:.1f} s")
        return trails + dots + [title]

    anim = FuncAnimation(fig, update, frames=frames, blit=False)
    anim.save(str(path), writer=PillowWriter(fps=fps))
    plt.close(fig)
    return str(path)
