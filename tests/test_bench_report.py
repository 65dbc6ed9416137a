"""``benches/report.py``: the benchmark report runs end to end in --quick mode
and writes every item with finite positive times; its parts (the timer, the
summary's verdicts, a missing peer's cells) do what they say."""

from __future__ import annotations

import importlib.util
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import pytest

BENCHES = Path(__file__).resolve().parent.parent / "benches"
sys.path.insert(0, str(BENCHES))

import report  # noqa: E402
import report_render as render  # noqa: E402

ITEMS = {"batch", "single", "sampling_batch", "sampling_single", "clear_circle", "clear_octagon", "sweep", "separation"}
PEER_ROWS = {"pyclothoids": "pyclothoids", "bezier": "bezier", "shapely": "shapely"}


def _installed(name: str) -> bool:
    return importlib.util.find_spec(name) is not None


@pytest.fixture(scope="module")
def quick_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, str(BENCHES / "report.py"), "--quick", "--out", str(out / "README.md")],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return json.loads((out / "report.json").read_text()), (out / "README.md").read_text(), time.perf_counter() - t0


def test_quick_report_has_every_item_with_finite_positive_times(quick_report):
    rep, md, _ = quick_report
    assert set(rep["items"]) == ITEMS
    for key, item in rep["items"].items():
        assert item["rows"], key
        for row in item["rows"]:
            peer = next((p for p in PEER_ROWS if row["impl"].startswith(p)), None)
            if peer is not None and not _installed(peer):
                assert row["seconds"] is None, (key, row["impl"])
                continue
            s = row["seconds"]
            assert s is not None and math.isfinite(s) and s > 0, (key, row["impl"], s)
        assert f"## {item['title']}" in md
        if item["scaling"] is not None:
            sc = item["scaling"]
            assert sc["speedup"] == pytest.approx(sc["t1"] / sc["t2"])
    # thread scaling comes from two processes: both thread counts for every phfast row
    threads = {r["threads"] for r in rep["items"]["batch"]["rows"] if r["impl"].startswith("phfast")}
    assert threads == {"1", "2"}


def test_quick_report_summary_and_machine(quick_report):
    rep, md, elapsed = quick_report
    names = [r["item"] for r in rep["summary"]]
    assert len(names) == 12 and len(set(names)) == 12
    for r in rep["summary"]:
        assert r["met"] in {"met", "**not met**", "not measured", "n/a (comparison)", "peer not installed"}
        assert f"| {r['item']} |" in md
    # the sweep is not run in --quick: its target is never judged from the estimate
    sweep = next(r for r in rep["summary"] if "sweep" in r["item"])
    assert sweep["met"] == "not measured" and sweep["measured"] is None
    meta = rep["meta"]
    assert meta["cpu_count"] >= 1 and meta["quick"] is True and meta["phfast"]
    # the --quick budget is 60 s on a quiet machine (~25 s measured at load average 10 on 2 cores);
    # not asserted: a test must not fail on a loaded machine
    assert meta["elapsed_s"] > 0 and elapsed > 0


class _FakeClock:
    """Stands in for the ``time`` module inside ``report``: time moves only
    when the timed work says so (no dependence on the machine's load)."""

    def __init__(self) -> None:
        self.now = 0

    def perf_counter_ns(self) -> int:
        return self.now


def test_per_call_is_the_best_sample_per_unit(monkeypatch):
    clock = _FakeClock()
    monkeypatch.setattr(report, "time", clock)
    # warm-up 2 ms; then sample 1 at 3 ms per call, sample 2 at 2 ms, sample 3 at 4 ms
    steps = iter([2] + [3] * 5 + [2] * 5 + [4] * 5)
    calls = []

    def work():
        calls.append(1)
        clock.now += next(steps) * 1_000_000

    t = report.per_call(work, min_sample=0.01, k=3, units=4)
    assert len(calls) == 16  # warm-up, then 3 samples of ceil(10 ms / 2 ms) = 5 repetitions
    assert t == pytest.approx(0.002 / 4, rel=1e-12)  # the best sample, per unit


def _fake_figures(t: float):
    keys = ["batch", "batch_lazy", "single_pose", "single_tuple", "build_pose", "build_tuple", "sample_batch", "sample_single",
            "clear_circle", "clear_octagon", "separation_cutoff", "separation_all"]
    return {n: {k: t for k in keys} for n in (1, 2)}


def test_summary_verdicts_against_the_targets():
    sz = report.sizes(True)
    sw = dict(step=5.0, n=72, seconds=29.0, full=True, estimate=29.0)
    fast = render.summary(_fake_figures(1e-10), {"clothoid_batch": 1e-6, "shapely_circle": 1e-6,
                                                  "shapely_octagon": 1e-6, "bezier_points": 1e-6}, sw)
    assert all(r["met"] in {"met", "n/a (comparison)"} for r in fast), fast
    slow = render.summary(_fake_figures(1.0), {"clothoid_batch": 1e-6, "shapely_circle": 1e-6,
                                                "shapely_octagon": 1e-6, "bezier_points": 1e-6},
                          dict(sw, seconds=31.0))
    assert all(r["met"] in {"**not met**", "n/a (comparison)"} for r in slow), slow
    assert sz["batch"] > 0


def test_a_missing_peer_says_not_installed_with_the_hint():
    none = dict.fromkeys(["numpy_batch", "clothoid_batch", "numpy_single", "clothoid_single", "clothoid_single_raw",
                          "numpy_points", "bezier_points", "shapely_circle", "shapely_octagon", "shapely_buffer",
                          "shapely_circle_1k", "shapely_octagon_1k"])
    meta = dict(date="d", cpu_count=2, cpu_model="m", load_average=0.0, python="3", phfast="0", commit="c",
                peers={"numpy": "2", "pyclothoids": None, "bezier": None, "shapely": None}, quick=True, label="",
                openblas_threads="unset", elapsed_s=1.0)
    sw = dict(step=30.0, n=12, seconds=3.0, full=False, estimate=100.0)
    rep = render.build(meta, report.sizes(True), _fake_figures(1e-6), none, {}, sw)
    md = render.markdown(rep)
    assert 'not installed (`pip install ".[bench]"`)' in md
    assert "pyclothoids not installed" in md
    verdicts = {r["item"]: r["met"] for r in rep["summary"]}
    assert verdicts["batch vs Clothoids' batch build"] == "peer not installed"
    assert verdicts["5-degree heading sweep, both methods, 2 processes"] == "not measured"
