"""Scale-out of the studies: every value and result type pickles to the bit,
and sweeps, the continuity study and swarm studies give the serial run's
numbers on a Dask ``LocalCluster`` of spawned worker processes (through
``client.get_executor()``, from Python and from ``phfast sweep --dask``)."""

from __future__ import annotations

import csv
import math
import pickle
import sys
from pathlib import Path

import numpy as np
import pytest

import phfast
from phfast import cli
from phfast.experiments import (
    Scenario,
    SweepResult,
    continuity_study,
    paper_scenario,
    swarm_study,
    sweep,
)
from phfast.experiments.cluster import DASK_HINT, dask_executor

ROOT = Path(__file__).resolve().parents[1]
PAPER = str(ROOT / "examples" / "paper.toml")
sys.path.insert(0, str(ROOT / "benches"))
import swarm_scenes  # noqa: E402

SC = paper_scenario()
# A start within d_safe of the obstacle: no path at any headings (NaN lengths).
NEAR = Scenario(phfast.Pose(15.5, 20.0, 0.0), SC.goal, SC.obstacles, SC.kappa_max, 2.0, name="near")


def _bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def _same_sweep(a: SweepResult, b: SweepResult) -> None:
    assert list(a.feasible) == list(b.feasible)
    for m in a.feasible:
        assert np.array_equal(a.feasible[m], b.feasible[m]), m
        assert np.array_equal(_bits(a.length[m]), _bits(b.length[m])), m  # NaN and all, to the bit
        assert np.array_equal(_bits(a.energy[m]), _bits(b.energy[m])), m
    assert np.array_equal(a.case, b.case) and np.array_equal(_bits(a.l_free), _bits(b.l_free))


def _same_runs(a, b) -> None:
    assert [r.name for r in a] == [r.name for r in b]
    for x, y in zip(a, b):
        assert x.plan.feasible == y.plan.feasible and x.plan.reason == y.plan.reason
        assert x.plan.repairs == y.plan.repairs
        assert np.array_equal(_bits(x.plan.separations), _bits(y.plan.separations))
        for u, w in zip(x.plan.vehicles, y.plan.vehicles):
            assert u.speed == w.speed and len(u.path.segments) == len(w.path.segments)
            for p, q in zip(u.path.segments, w.path.segments):
                assert np.array_equal(_bits(p.control_points), _bits(q.control_points))
        assert (x.flight is None) == (y.flight is None)
        if x.flight is not None:
            f, g = x.flight, y.flight
            assert f.feasible == g.feasible and f.reason == g.reason
            assert np.array_equal(_bits(f.times), _bits(g.times))
            assert np.array_equal(_bits(f.positions), _bits(g.positions))  # NaN positions equal too
            assert np.array_equal(_bits(f.arrival_times), _bits(g.arrival_times))
            assert (f.min_separation, f.min_clearance) == (g.min_separation, g.min_clearance)
            assert [(e.time, e.vehicle, e.kind, e.detail) for e in f.events] == \
                   [(e.time, e.vehicle, e.kind, e.detail) for e in g.events]


# ---------------------------------------------------------------------------
# Every public value and result type pickles to the bit
# ---------------------------------------------------------------------------


def _values() -> dict[str, object]:
    q = phfast.PHQuintic.from_poses(SC.start, SC.goal)
    path = phfast.PHPath([q, phfast.PHQuintic.from_poses(SC.goal, (30.0, 60.0, 0.2))])
    other = phfast.PHPath([phfast.PHQuintic.from_poses((0.0, 30.0, 0.0), (40.0, 30.0, 0.0))])
    mover = phfast.MovingObstacle(phfast.Circle((0.0, 20.0), 2.0), velocity=(1.5, 0.5))
    return {
        "Clearance": q.clearance(SC.obstacles[0]),
        "path Clearance": path.clearance(SC.obstacles[0]),
        "Separation": phfast.path_distance(path, other),
        "TimedSeparation": phfast.timed_separation(path, 10.0, other, 12.0),
        "MovingClearance": phfast.moving_clearance(path, 10.0, mover),
        "MovingObstacle": mover,
        "CaseInfo": phfast.classify(SC.start, SC.goal),
        "Scenario": SC,
    }


@pytest.mark.parametrize("name", list(_values()))
def test_result_records_pickle_to_the_bit(name):
    value = _values()[name]
    back = pickle.loads(pickle.dumps(value))
    assert type(back) is type(value)
    fields = [f for f in dir(value) if not f.startswith("_") and not callable(getattr(value, f))]
    assert fields
    for f in fields:
        a, b = getattr(value, f), getattr(back, f)
        assert repr(a) == repr(b) and (a == b or (isinstance(a, float) and math.isnan(a))), f


def test_rational_offset_pickles_and_its_fields_are_checked():
    off = phfast.PHQuintic.from_poses(SC.start, SC.goal).offset(1.5)
    back = pickle.loads(pickle.dumps(off))
    assert back.distance == off.distance
    assert np.array_equal(_bits(back.weights), _bits(off.weights)) and np.array_equal(_bits(back.points), _bits(off.points))
    t = np.linspace(0, 1, 17)
    assert np.array_equal(_bits(back.point(t)), _bits(off.point(t)))
    fields = pickle.loads(pickle.dumps(off)).__reduce__()[1]
    cls = type(off)
    with pytest.raises(ValueError, match="weights > 0"):
        cls._from_fields(fields[0], [0.0] * 10, fields[2])
    with pytest.raises(ValueError, match="finite"):
        cls._from_fields(math.nan, fields[1], fields[2])


def test_study_results_pickle():
    for sc in (SC, NEAR):
        res = sweep(sc, [0.0, 90.0], [0.0, 180.0], workers=1)
        assert np.isnan(res.length["baseline"]).all() == (sc is NEAR)
        _same_sweep(res, pickle.loads(pickle.dumps(res)))
    runs = swarm_study([s for _, s in list(swarm_scenes.popup_scenes(2))], fly=True)
    _same_runs(runs, pickle.loads(pickle.dumps(runs)))
    tl = runs[0].flight
    assert tl is not None
    for leg in tl.legs[0]:
        again = pickle.loads(pickle.dumps(leg))
        assert (again.speed, again.t0, again.length) == (leg.speed, leg.t0, leg.length)
    assert pickle.loads(pickle.dumps(runs[0].plan.scenario)).summary() == runs[0].plan.scenario.summary()


# ---------------------------------------------------------------------------
# Local processes: the same numbers
# ---------------------------------------------------------------------------


def test_continuity_and_swarm_studies_in_processes_equal_serial():
    s, g = [30.0, 80.0], [20.0, 60.0]
    assert continuity_study(SC, s, g, workers=2) == continuity_study(SC, s, g)
    scenes = list(swarm_scenes.scenes())[:3]
    _same_runs(swarm_study(scenes, fly=True), swarm_study(scenes, fly=True, workers=2))


def test_studies_check_where_they_run():
    with pytest.raises(TypeError, match="executor"):
        sweep(SC, [0.0], [0.0], executor="tcp://host:8786")
    with pytest.raises(TypeError, match="executor"):
        continuity_study(SC, [0.0], [0.0], executor=object())
    with pytest.raises(ValueError, match="workers"):
        swarm_study(list(swarm_scenes.scenes())[:1], workers=0)
    with pytest.raises(TypeError, match="scenes"):
        swarm_study("swap")
    with pytest.raises(TypeError, match="address"):
        with dask_executor(""):
            pass


# ---------------------------------------------------------------------------
# A Dask LocalCluster of spawned worker processes
# ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed", reason="Dask's distributed is not installed (pip install 'phfast[dask]')")
    lc = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  silence_logs=50)
    try:
        yield lc
    finally:
        lc.close()


def test_dask_runs_equal_the_serial_runs(cluster):
    s, g = [0.0, 60.0, 200.0], [45.0, 180.0, 300.0]
    serial, blocked = sweep(SC, s, g, workers=1), sweep(NEAR, s[:2], g[:2], workers=1)
    scenes = [s for _, s in list(swarm_scenes.popup_scenes(2))] + [s for _, s in list(swarm_scenes.scenes())[5:7]]
    serial_runs = swarm_study(scenes, fly=True)
    with dask_executor(cluster.scheduler_address) as ex:
        _same_sweep(serial, sweep(SC, s, g, executor=ex))
        _same_sweep(blocked, sweep(NEAR, s[:2], g[:2], executor=ex))
        _same_runs(serial_runs, swarm_study(scenes, fly=True, executor=ex))
        assert continuity_study(SC, [30.0], [20.0, 60.0], executor=ex) == continuity_study(SC, [30.0], [20.0, 60.0])
    assert np.isnan(blocked.length["paper rule"]).all()  # NaN lengths compared too


def test_cli_sweep_on_dask_equals_the_local_run(cluster, capsys, tmp_path):
    args = [PAPER, "--step", "90", "--goal-range", "30", "60"]
    assert cli.main(["sweep", *args, "--workers", "1", "--out", str(tmp_path / "local")]) == 0
    assert cli.main(["sweep", *args, "--dask", cluster.scheduler_address, "--out", str(tmp_path / "dask")]) == 0
    capsys.readouterr()
    for name in ("sweep_pairs.csv", "sweep_summary.csv"):
        local = list(csv.reader(open(tmp_path / "local" / name)))
        remote = list(csv.reader(open(tmp_path / "dask" / name)))
        assert local == remote and len(local) > 1, name


def test_cli_dask_errors_are_one_line(capsys, monkeypatch, tmp_path):
    code = cli.main(["sweep", PAPER, "--workers", "2", "--dask", "tcp://127.0.0.1:1", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 2 and "not allowed with argument" in err
    monkeypatch.setattr("phfast.experiments.cluster.CONNECT_TIMEOUT", 1.0)
    pytest.importorskip("distributed")
    code = cli.main(["sweep", PAPER, "--step", "90", "--dask", "tcp://127.0.0.1:1", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 2 and "no Dask scheduler answers at 'tcp://127.0.0.1:1'" in err and "Traceback" not in err
    assert err.count("\n") == 2, err  # the sweep's heading line and the error


def test_cli_dask_without_distributed_names_the_extra(capsys, monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed -> ImportError
    code = cli.main(["paper", "--quick", "--dask", "tcp://127.0.0.1:8786", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 2 and DASK_HINT in err and "Traceback" not in err
