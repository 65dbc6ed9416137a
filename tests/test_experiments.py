"""The experiment's machinery: sweeps (any executor, same numbers), the two
definitions of feasible, and the verdict rules of the claims on results
built by hand (so each rule is seen to decide both ways)."""

from __future__ import annotations

import math
import pickle
from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace

import numpy as np
import pytest

from phfast import Circle, Polygon, Rectangle, free_length
from phfast.cases import classify
from phfast.experiments import CAP_RATIO, SweepResult, capped_ok, paper_scenario, sweep
from phfast.experiments.claims import band_row, case_premise_row, claim1, claim2, like_with_like
from phfast.planning import PlanResult

SC = paper_scenario()
L_FREE = free_length(SC.start, SC.goal, SC.kappa_max)


def _result(feasible: bool, length: float, energy: float = 0.3) -> PlanResult:
    return PlanResult(None, feasible, None if feasible else "why", "curvature", classify(SC.start, SC.goal),
                      length=length, bending_energy=energy)


@pytest.mark.parametrize("obstacle", [Circle((1, 2), 3), Rectangle((1, 2), 3, 4, 0.3, 0.5), Polygon(((0, 0), (4, 0), (1, 3)), 0.2)])
def test_obstacles_pickle_exactly(obstacle):
    back = pickle.loads(pickle.dumps(obstacle))
    assert back == obstacle
    assert back.distance_to((10, 10)) == obstacle.distance_to((10, 10))


def _same(a: SweepResult, b: SweepResult) -> None:
    for m in a.feasible:
        assert np.array_equal(a.feasible[m], b.feasible[m])
        assert np.array_equal(a.length[m], b.length[m], equal_nan=True)
        assert np.array_equal(a.energy[m], b.energy[m], equal_nan=True)
    assert np.array_equal(a.case, b.case) and np.array_equal(a.l_free, b.l_free)


def test_sweep_is_the_same_in_one_process_in_processes_and_on_threads():
    s, g = [30.0, 60.0, 200.0], [45.0, 300.0]
    serial = sweep(SC, s, g, workers=1)
    _same(serial, sweep(SC, s, g, workers=2))
    with ThreadPoolExecutor(2) as ex:
        _same(serial, sweep(SC, s, g, executor=ex))
    assert serial.case[2, 1] == classify(SC.with_headings(200, 300).start, SC.with_headings(200, 300).goal).letter


def test_capped_definition_is_length_against_l_free():
    assert L_FREE >= SC.start.distance_to(SC.goal)
    assert capped_ok(_result(True, CAP_RATIO * L_FREE), L_FREE)
    assert not capped_ok(_result(True, CAP_RATIO * L_FREE * 1.001), L_FREE)
    assert not capped_ok(_result(False, L_FREE), L_FREE)


def test_claim1_rules():
    assert claim1(_result(False, math.nan), "any", L_FREE)[0] == "agree"
    assert claim1(_result(True, 2.5 * L_FREE), "any", L_FREE)[0] == "partly"   # flyable, tremendously long
    assert claim1(_result(True, 1.1 * L_FREE), "any", L_FREE)[0] == "disagree"
    assert claim1(_result(True, 2.5 * L_FREE), "capped", L_FREE)[0] == "agree"  # too long to count


def test_claim2_rules():
    base = _result(True, 3 * L_FREE, energy=1.0)
    assert claim2(_result(True, 1.05 * L_FREE, 0.4), base, "any", L_FREE)[0] == "agree"
    assert claim2(_result(True, 1.3 * L_FREE, 0.4), base, "any", L_FREE)[0] == "partly"   # not near-optimal
    assert claim2(_result(True, 1.05 * L_FREE, 0.8), base, "any", L_FREE)[0] == "partly"  # energy not much lower
    assert claim2(_result(False, 1.05 * L_FREE, 0.1), base, "any", L_FREE)[0] == "disagree"
    assert claim2(_result(True, 1.3 * L_FREE, 0.4), base, "capped", L_FREE)[0] == "disagree"  # over the cap


def _synthetic(feasible_baseline: np.ndarray, cases: np.ndarray | None = None) -> SweepResult:
    deg = np.arange(0.0, 90.0, 10.0)
    shape = (len(deg), len(deg))
    ones = np.ones(shape, bool)
    lengths = np.full(shape, 40.0)
    return SweepResult(deg, deg, {"baseline": feasible_baseline, "paper rule": ones, "waypoint, auto rule": ones},
                       {m: np.ones(shape) for m in ("baseline", "paper rule", "waypoint, auto rule")},
                       {m: lengths for m in ("baseline", "paper rule", "waypoint, auto rule")},
                       cases if cases is not None else np.full(shape, "g"), np.full(shape, 34.0))


def test_band_verdicts_both_ways():
    res = _synthetic(np.zeros((9, 9), bool))
    s, g = np.meshgrid(res.start_deg, res.goal_deg, indexing="ij")
    inside = (s >= 40) & (s <= 60) & (g >= 30) & (g <= 55)
    assert band_row(_synthetic(inside), "any")["band verdict"] == "agree"
    assert band_row(_synthetic(np.ones((9, 9), bool)), "any")["band verdict"] == "disagree"
    half = inside | ((s < 40) & (g <= 55))  # feasible inside and below, failing above: a weaker form
    row = band_row(_synthetic(half), "any")
    assert row["band verdict"] == "partly" and row["baseline inside band"] == 1.0 and row["above band"] == 0.0
    assert row["paper rule verdict"] == "agree"


def test_case_premise_verdicts():
    cases = np.full((9, 9), "g")
    cases[:4] = "a"
    safe = cases == "a"
    assert case_premise_row(_synthetic(safe, cases), "any")["verdict"] == "agree"
    assert case_premise_row(_synthetic(np.ones((9, 9), bool), cases), "any")["verdict"] == "disagree"


def test_like_with_like_uses_the_common_pairs():
    res = _synthetic(np.eye(9, dtype=bool))
    res.length["baseline"] = np.where(np.eye(9, dtype=bool), 100.0, 1.0)
    row = like_with_like(res, "baseline", "waypoint, auto rule", "any")
    assert row["pairs both feasible"] == 9
    assert row["baseline mean L (m)"] == 100.0 and row["waypoint, auto rule worst L (m)"] == 40.0


def test_with_bounds_and_headings_keep_the_scene():
    s2 = SC.with_bounds(0.3, 2.0).with_headings(10, 20)
    assert s2.obstacles == SC.obstacles and s2.kappa_max == 0.3 and s2.d_safe == 2.0
    assert s2 == replace(s2)
