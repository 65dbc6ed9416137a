"""The baseline's shortcuts change no result: the coarse grid shared by a
pair's baseline and its L_free, and the per-candidate length caps of the
window search for the shortest curve. Each is compared, to the bit, with
the solver run without it, on pairs of the paper's scene and random scenes."""

from __future__ import annotations

import math

import numpy as np
import pytest

import phfast
from phfast import _core
from phfast.experiments import paper_scenario
from phfast.planning import baseline

SC = paper_scenario()
PAIRS = [(60.0, 60.0), (0.0, 180.0), (200.0, 30.0), (300.0, 60.0), (90.0, 270.0), (45.0, 135.0)]


def _scenes():
    rng = np.random.default_rng(12)
    for sd, gd in PAIRS:
        s = SC.with_headings(sd, gd)
        yield s.start, s.goal, list(s.obstacles), s.kappa_max, s.d_safe
    for _ in range(6):
        start = phfast.Pose(0.0, 0.0, float(rng.uniform(0, 2 * math.pi)))
        chord, phi = float(rng.uniform(20, 50)), float(rng.uniform(0, 2 * math.pi))
        goal = phfast.Pose(chord * math.cos(phi), chord * math.sin(phi), float(rng.uniform(0, 2 * math.pi)))
        mid = (0.5 * goal.x + float(rng.uniform(-3, 3)), 0.5 * goal.y + float(rng.uniform(-3, 3)))
        yield start, goal, [phfast.Circle(mid, float(rng.uniform(1, 4)))], float(rng.uniform(0.15, 0.4)), 1.0


def _bits(r: phfast.PlanResult) -> tuple:
    cps = tuple(q.control_points.tobytes() for q in r.path.segments) if r.path is not None else ()
    return r.feasible, r.reason, np.float64(r.length).tobytes(), cps


def _plans(start, goal, obstacles, kappa_max, d_safe):
    base = phfast.plan_curvature(start, goal, obstacles, kappa_max, d_safe, objective="length", tol=1e-2, explain=False)
    full = phfast.plan_curvature(start, goal, obstacles, kappa_max, d_safe, objective="length")
    energy = phfast.plan_curvature(start, goal, obstacles, kappa_max, d_safe, objective="energy", explain=False)
    baseline._free_length.cache_clear()
    l_free = phfast.free_length(start, goal, kappa_max)
    return [_bits(base), _bits(full), _bits(energy), np.float64(l_free).tobytes()]


@pytest.mark.parametrize("k", range(len(PAIRS) + 6))
def test_shortcuts_change_no_result(k, monkeypatch):
    scene = list(_scenes())[k]
    fast = _plans(*scene)
    # Without them: every coarse grid computed, no row caps.
    real = _core.pose_pair_grid_scores

    def plain(*a, row_length_caps=None, **kw):
        return real(*a, **kw)

    monkeypatch.setattr(baseline._core, "pose_pair_grid_scores", plain)
    monkeypatch.setattr(baseline, "_COARSE_KEPT", 0)
    baseline._COARSE.clear()
    assert _plans(*scene) == fast


def test_row_length_caps_are_the_scalar_cap_per_row():
    s = SC.with_headings(60, 200)
    chord = s.start.distance_to(s.goal)
    f0, f1, _ = baseline._grid((0.05, 12.0), 16)
    k0, k1 = chord * f0, chord * f1
    caps = np.resize([40.0, 60.0, math.inf, 0.0, 45.0], len(k0))
    args = (s.start, s.goal, k0, k1, list(s.obstacles))
    kw = {"kappa_cap": 0.2, "cutoff": 1.0}
    length, kappa, clear = _core.pose_pair_grid_scores(*args, **kw, row_length_caps=caps)
    for i in range(0, len(k0), 7):
        one = _core.pose_pair_grid_scores(s.start, s.goal, k0[i:i + 1], k1[i:i + 1], list(s.obstacles), **kw,
                                          length_cap=caps[i])
        for got, want in zip((length, kappa, clear), one):
            assert got[:, i].tobytes() == want[:, 0].tobytes()
    assert (np.isinf(kappa) & (length > caps)).any() and (length <= caps).any()
    with pytest.raises(ValueError, match="row_length_caps"):
        _core.pose_pair_grid_scores(*args, row_length_caps=caps[1:])
    with pytest.raises(ValueError, match="row 3"):
        _core.pose_pair_grid_scores(*args, row_length_caps=np.where(np.arange(len(k0)) == 3, -1.0, 1.0))


def test_the_shared_coarse_grid_needs_the_same_poses_and_caps():
    s = SC.with_headings(30, 200)
    baseline._COARSE.clear()
    phfast.plan_curvature(s.start, s.goal, s.obstacles, s.kappa_max, s.d_safe, objective="length", explain=False)
    assert len(baseline._COARSE) == 1
    # Another kappa_max, another pose: computed, not taken.
    for args in ((s.start, s.goal, 0.3), (s.start, phfast.Pose(s.goal.x, s.goal.y, s.goal.heading + 1e-12), 0.2)):
        baseline._free_length.cache_clear()
        got = phfast.free_length(*args)
        baseline._COARSE.clear()
        baseline._free_length.cache_clear()
        assert np.float64(phfast.free_length(*args)).tobytes() == np.float64(got).tobytes()
        phfast.plan_curvature(s.start, s.goal, s.obstacles, s.kappa_max, s.d_safe, objective="length", explain=False)
