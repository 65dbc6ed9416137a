"""Figures: phfast.plotting renders every paper figure and single plans.

Skipped when matplotlib (the optional ``plot`` extra) is not installed; the
import of phfast.plotting itself must work without it.
"""

from __future__ import annotations

import importlib
import sys

import numpy as np
import pytest

import phfast
from phfast import experiments

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"

PAPER_FIGURES = [
    "fig11_path_obstacle.png",
    "fig12_baseline_stages.png",
    "fig13_baseline_final.png",
    "fig14_proposed.png",
    "fig15_curvature_constraint.png",
    "fig16_iterations.png",
    "fig17_final.png",
    "cases_a_to_j.png",
    "feasibility_full.png",
    "feasibility_q1.png",
    "energy_maps.png",
    "placements.png",
]


def _is_png(path) -> bool:
    data = path.read_bytes()
    return len(data) > 1000 and data[:8] == PNG_MAGIC


def test_module_imports_without_matplotlib(monkeypatch):
    """The module imports (and ``available()`` answers False) when
    matplotlib cannot be imported."""
    for name in [m for m in sys.modules if m == "matplotlib" or m.startswith("matplotlib.")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.delitem(sys.modules, "phfast.plotting", raising=False)
    monkeypatch.delattr(phfast, "plotting", raising=False)
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import raises ImportError
    mod = importlib.import_module("phfast.plotting")
    assert mod.available() is False
    monkeypatch.delitem(sys.modules, "phfast.plotting")


@pytest.fixture(scope="module")
def plotting():
    pytest.importorskip("matplotlib")
    from phfast import plotting as mod

    assert mod.available()
    return mod


@pytest.fixture(scope="module")
def quick_experiment():
    sc = experiments.paper_scenario()
    results = experiments.run_methods(sc)
    keep = ("curvature (baseline)", "waypoint, tangent rule", "waypoint, search")
    place = {
        name: experiments.run_methods(s, {k: experiments.METHODS[k] for k in keep})
        for name, s in experiments.placements()[:2]
    }
    sw_full = experiments.sweep(sc, [0.0, 120.0, 240.0], [60.0, 180.0])
    sw_q1 = experiments.sweep(sc, [30.0, 50.0, 70.0], [40.0, 60.0])
    return sc, results, place, sw_full, sw_q1


def test_paper_figures(plotting, quick_experiment, tmp_path):
    sc, results, place, sw_full, sw_q1 = quick_experiment
    names = plotting.paper_figures(tmp_path / "figs", sc, results, place, sw_full, sw_q1)
    assert names == PAPER_FIGURES
    for n in names:
        assert _is_png(tmp_path / "figs" / n), n


def test_plot_plan_file_and_axes(plotting, tmp_path):
    sc = experiments.paper_scenario()
    r = sc.plan("waypoint")
    assert plotting.plot_plan(r, sc.obstacles, tmp_path / "plan.png", d_safe=sc.d_safe, kappa_max=sc.kappa_max) == "plan.png"
    assert _is_png(tmp_path / "plan.png")
    # Infeasible result, no bound, title given, str path.
    bad = sc.plan("direct")
    out = str(tmp_path / "sub" / "direct.png")
    assert plotting.plot_plan(bad, sc.obstacles, out, title="direct") == "direct.png"
    assert _is_png(tmp_path / "sub" / "direct.png")
    # Into an existing Axes: nothing written.
    fig = plotting._new_figure((4, 4))
    ax = fig.add_subplot()
    assert plotting.plot_plan(r, sc.obstacles, ax, d_safe=1.0) is None
    assert len(ax.lines) > 0


def test_plot_plan_other_obstacles(plotting, tmp_path):
    """Circles, rounded and non-convex polygons on the chord, an
    intermediate pose (feasible or not, the figure is drawn)."""
    obstacles = [
        phfast.Circle((4.0, 5.5), 1.5),
        phfast.Rectangle((10.5, 12.5), 3.0, 2.0, 0.4, rounding=0.5),
        phfast.Polygon(((14, 17), (18, 17), (18, 21), (16, 19), (14, 21))),  # non-convex
    ]
    r = phfast.plan((0, 0, 0.8), (20, 25, 1.0), obstacles, kappa_max=0.5, d_safe=0.5, method="waypoint")
    assert plotting.plot_plan(r, obstacles, tmp_path / "multi.png", d_safe=0.5, kappa_max=0.5) == "multi.png"
    assert _is_png(tmp_path / "multi.png")


def test_rounded_outline_is_exact(plotting):
    """The safety-zone outline of a convex polygon lies at distance d."""
    rect = phfast.Rectangle((1.0, 2.0), 4.0, 2.0, 0.3)
    ring = plotting._rounded_outline(np.asarray(rect.vertices), 0.7)
    d = np.array([rect.distance_to(p) for p in ring[::7]])
    np.testing.assert_allclose(d, 0.7, atol=1e-9)


def test_corridor_offsets_are_at_distance(plotting):
    """The corridor's offset curves lie d_safe from the path."""
    sc = experiments.paper_scenario()
    r = sc.plan("waypoint")
    for d in (1.0, -1.0):
        pts = plotting._offset_points(r.path, d, n=50)
        dense = r.path.sample(20001)
        dist = np.min(np.hypot(pts[:, None, 0] - dense[None, :, 0], pts[:, None, 1] - dense[None, :, 1]), axis=1)
        np.testing.assert_allclose(dist, 1.0, atol=5e-3)


def test_curvature_profile_matches_path(plotting):
    sc = experiments.paper_scenario()
    r = sc.plan("waypoint")
    s, k = plotting.curvature_profile(r.path)
    assert np.all(np.diff(s) >= 0) and s[0] == 0.0 and s[-1] == pytest.approx(r.path.length)
    assert np.max(np.abs(k)) <= r.max_curvature * (1 + 1e-9)
    assert np.max(np.abs(k)) >= 0.98 * r.max_curvature
