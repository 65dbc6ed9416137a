"""Every value type pickles and comes back equal to the bit (the studies'
process pools and clusters send them between processes)."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import phfast
from phfast.experiments import paper_scenario
from phfast.experiments.sweeps import process_pool


def _cps(path: phfast.PHPath) -> list[np.ndarray]:
    return [q.control_points for q in path.segments]


def test_paths_results_and_batches_round_trip():
    sc = paper_scenario()
    r = phfast.plan(sc.start, sc.goal, sc.obstacles, sc.kappa_max, sc.d_safe)
    path = pickle.loads(pickle.dumps(r.path))
    assert isinstance(path, phfast.PHPath)
    assert all(np.array_equal(a, b) for a, b in zip(_cps(path), _cps(r.path)))
    assert path.length == r.path.length and path.max_curvature == r.path.max_curvature
    again = pickle.loads(pickle.dumps(r))
    assert again.summary() == r.summary() or np.isnan(r.curvature_jump)
    assert all(np.array_equal(a, b) for a, b in zip(_cps(again.path), _cps(r.path)))
    rng = np.random.default_rng(0)
    b = phfast.poses_batch(rng.uniform(-5, 5, (500, 3)), rng.uniform(10, 20, (500, 3)))
    _ = b.max_curvature  # a cached metric is not what travels: the curves are
    b2 = pickle.loads(pickle.dumps(b))
    assert len(b2) == 500 and np.array_equal(b2.control_points, b.control_points)
    for name in ("length", "max_curvature", "bending_energy", "max_curvature_rate"):
        assert np.array_equal(getattr(b2, name), getattr(b, name)), name
    empty = pickle.loads(pickle.dumps(b.take(np.array([], dtype=int))))
    assert len(empty) == 0


def test_batch_unpickling_checks_its_rows():
    with pytest.raises(ValueError, match="generators"):
        phfast.QuinticBatch._from_generators(np.full((2, 8), np.nan))
    with pytest.raises(ValueError, match="generators"):
        phfast.QuinticBatch._from_generators(np.zeros((2, 7)))


def _plan_in_worker(headings: tuple[float, float]) -> bytes:
    sc = paper_scenario().with_headings(*headings)
    return pickle.dumps(sc.plan())


def test_plans_made_in_other_processes_equal_the_serial_ones():
    pairs = [(60.0, 60.0), (30.0, 80.0), (85.0, 20.0)]
    with process_pool(2) as pool:  # spawned, as the sweeps' pools
        remote = [pickle.loads(b) for b in pool.map(_plan_in_worker, pairs)]
    for (hs, hg), r in zip(pairs, remote):
        local = paper_scenario().with_headings(hs, hg).plan()
        assert r.feasible == local.feasible and r.length == local.length
        if local.path is not None:
            assert all(np.array_equal(a, b) for a, b in zip(_cps(r.path), _cps(local.path)))
