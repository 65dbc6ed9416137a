"""Figures of PH paths, obstacles and the paper's experiment (matplotlib).

matplotlib is an optional extra (``pip install "phfast[plot]"``): it is
imported only inside functions, so ``import phfast.plots`` works without it;
:func:`available` says whether figures can be drawn, and every figure
function raises an ImportError naming the extra when they cannot.

Modules: :mod:`.base` (plumbing, colours, the protocols of the data drawn),
:mod:`.draw` (obstacles, poses, paths, corridors, curvature profiles),
:mod:`.plan_fig` (:func:`plot_plan`, ``phfast plan --plot``),
:mod:`.paper_figs` (the paper's figures 11-13), :mod:`.waypoint_figs`
(figures 14-17), :mod:`.cases_fig` (the cases a-j), :mod:`.maps`
(feasibility, energy and sensitivity maps), :mod:`.placements_fig`, and
:mod:`.report_figs` (:func:`paper_figures`, every figure of ``phfast paper``
with its caption).

Functions drawing one panel take an output file or a matplotlib ``Axes``;
functions drawing several panels take an output file or a ``Figure``. They
return the file name written (``None`` when drawing into an Axes/Figure).
"""

from .base import INSTALL_HINT, Scene, Sweep, available, figure_format, new_figure, require
from .cases_fig import case_example, fig_cases
from .draw import (curvature_profile, draw_corridor, draw_curvature, draw_endpoints, draw_obstacles, draw_path,
                   draw_pose, draw_waypoints, offset_points, path_label, rounded_outline)
from .maps import fig_energy, fig_feasibility, fig_sensitivity
from .paper_figs import fig_baseline_final, fig_baseline_stages, fig_path_obstacle
from .placements_fig import fig_placements
from .plan_fig import plot_plan
from .report_figs import paper_figures
from .waypoint_figs import fig_curvature_constraint, fig_final, fig_iterations, fig_proposed

__all__ = [
    "INSTALL_HINT",
    "Scene",
    "Sweep",
    "available",
    "require",
    "new_figure",
    "figure_format",
    "plot_plan",
    "paper_figures",
    "draw_obstacles",
    "draw_pose",
    "draw_endpoints",
    "draw_waypoints",
    "draw_path",
    "draw_corridor",
    "draw_curvature",
    "curvature_profile",
    "offset_points",
    "rounded_outline",
    "path_label",
    "case_example",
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
    "fig_sensitivity",
    "fig_placements",
]
