"""The ``phfast`` command line (phfast.cli), run in-process through main()
and once as a separate process."""

from __future__ import annotations

import csv
import io
import json
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import phfast
from phfast import cli
from phfast.cli import ProgressBar, heading_grid, main
from phfast.experiments import paper_scenario
from phfast.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
PAPER = str(EXAMPLES / "paper.toml")
TWO = str(EXAMPLES / "two_obstacles.toml")


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def field(out: str, name: str) -> str:
    for line in out.splitlines():
        if line.startswith(name + " "):
            return line[len(name):].strip()
    raise AssertionError(f"no line {name!r} in\n{out}")


def _strict_json(text: str):
    def no_constants(c):
        raise AssertionError(f"non-standard JSON constant {c}")

    return json.loads(text, parse_constant=no_constants)


# ---------------------------------------------------------------------------
# plan
# ---------------------------------------------------------------------------


def test_plan_paper_summary(capsys):
    code, out, err = run(capsys, "plan", PAPER)
    assert code == 0, err
    r = paper_scenario().plan()
    assert field(out, "feasible") == "yes"
    assert field(out, "reason") == "-"
    assert field(out, "case") == "g"
    assert field(out, "waypoints").startswith(f"{len(r.waypoints)}")
    assert field(out, "length") == f"{r.length:.6g} m"
    assert field(out, "energy").startswith(f"{r.bending_energy:.6g} 1/m")
    assert field(out, "max curv.").startswith(f"{r.max_curvature:.6g} 1/m")
    assert field(out, "clearance").startswith(f"{r.min_clearance:.6g} m")
    assert field(out, "iterations") == str(r.iterations)
    assert len(out.splitlines()) <= 24  # one screen
    assert err == ""


def test_plan_json_and_method_override(capsys, tmp_path):
    js = tmp_path / "r.json"
    code, out, err = run(capsys, "plan", TWO, "--json", str(js), "--method", "waypoint")
    assert code == 0, err
    data = _strict_json(js.read_text())
    sc = load_scenario(TWO)
    r = sc.plan("waypoint")
    for k, v in r.summary().items():
        if isinstance(v, float):
            assert data[k] == pytest.approx(v, rel=1e-12)
        else:
            assert data[k] == v, k
    assert data["scenario"] == "two obstacles" and data["requested_method"] == "waypoint"
    cps = data["control_points"]
    assert len(cps) == len(r.path.segments) == len(r.waypoints) + 1
    for seg in cps:
        assert len(seg) == 6 and all(len(p) == 2 for p in seg)
    for a, b in zip(cps, cps[1:]):  # the segments join
        assert a[-1] == pytest.approx(b[0], abs=1e-9)
    assert cps[0][0] == pytest.approx([sc.start.x, sc.start.y], abs=1e-12)
    assert cps[-1][-1] == pytest.approx([sc.goal.x, sc.goal.y], abs=1e-9)
    assert str(js) in out


def test_plan_infeasible_is_a_result(capsys, tmp_path):
    js = tmp_path / "r.json"
    code, out, err = run(capsys, "plan", TWO, "--method", "direct", "--json", str(js))
    assert code == 0
    assert field(out, "feasible") == "NO"
    assert "crosses" in field(out, "reason")
    assert "no feasible path" in err
    data = _strict_json(js.read_text())
    assert data["feasible"] is False and data["method"] == "direct"


def test_plan_without_obstacles_writes_null_clearance(capsys, tmp_path):
    p = tmp_path / "free.toml"
    p.write_text("[start]\nx = 0\ny = 0\nheading_deg = 0\n[goal]\nx = 10\ny = 5\nheading_deg = 90\n")
    js = tmp_path / "free.json"
    code, out, err = run(capsys, "plan", str(p), "--json", str(js))
    assert code == 0, err
    assert field(out, "clearance").startswith("inf")
    data = _strict_json(js.read_text())
    assert data["min_clearance"] is None and data["feasible"] is True and data["scenario"] == "free"


def test_plan_plot(capsys, tmp_path):
    png = tmp_path / "p.png"
    plotting, why = cli._plotting()
    code, out, err = run(capsys, "plan", PAPER, "--plot", str(png))
    if plotting is None:
        assert code == 2
        assert "--plot" in err and "Traceback" not in err
        assert not png.exists()
    else:
        assert code == 0, err
        assert png.exists() and png.stat().st_size > 0


def test_plan_without_plotting_module_says_how_to_get_it(capsys, monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "phfast.plots", None)  # import raises ImportError
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda n, *a: None if n == "matplotlib" else real(n, *a))
    code, out, err = run(capsys, "plan", PAPER, "--plot", str(tmp_path / "p.png"))
    assert code == 2
    assert 'pip install "phfast[plot]"' in err


# ---------------------------------------------------------------------------
# Bad input: exit code 2, a message naming the key, no traceback
# ---------------------------------------------------------------------------

GOOD = "[start]\nx = 0\ny = 0\nheading_deg = 0\n[goal]\nx = 10\ny = 5\nheading_deg = 90\n"
BAD_FILES = {
    "syntax": ('name = "x"\nkappa_max = \n' + GOOD, ["line 2", "invalid TOML"]),
    "missing_key": (GOOD.replace("y = 5\n", ""), ["goal.y", "missing"]),
    "unknown_key": ('nmae = "x"\n' + GOOD, ["nmae", "unknown key", "did you mean 'name'"]),
    "negative_radius": (GOOD + '[[obstacles]]\ntype = "circle"\ncenter = [5, 1]\nradius = -1\n',
                        ["obstacles[0].radius", "> 0"]),
    "string_number": (GOOD.replace("x = 10", 'x = "10"'), ["goal.x", "must be a number", "string"]),
    "bool_number": ("d_safe = true\n" + GOOD, ["d_safe", "boolean"]),
}


@pytest.mark.parametrize("name", list(BAD_FILES))
@pytest.mark.parametrize("command", ["plan", "sweep"])
def test_bad_files_exit_2(capsys, tmp_path, name, command):
    text, fragments = BAD_FILES[name]
    p = tmp_path / f"{name}.toml"
    p.write_text(text)
    code, out, err = run(capsys, command, str(p), *(["--out", str(tmp_path / "o")] if command == "sweep" else []))
    assert code == 2
    assert err.startswith("phfast: error: ") and err.count("\n") == 1, err
    assert str(p) in err
    for f in fragments:
        assert f in err, err
    assert "Traceback" not in err
    assert out == ""


def test_missing_file_and_directory(capsys, tmp_path):
    code, out, err = run(capsys, "plan", str(tmp_path / "nope.toml"))
    assert code == 2 and "no such file" in err
    code, out, err = run(capsys, "plan", str(tmp_path))
    assert code == 2 and "directory" in err


def test_bad_arguments_exit_2(capsys):
    assert run(capsys, "plan", PAPER, "--method", "fastest")[0] == 2
    assert run(capsys, "plan")[0] == 2
    assert run(capsys, "fly")[0] == 2
    code, out, err = run(capsys)
    assert code == 2 and "command is required" in err
    assert run(capsys, "sweep", PAPER, "--step", "abc")[0] == 2
    code, out, err = run(capsys, "sweep", PAPER, "--step", "0")
    assert code == 2 and "--step" in err
    code, out, err = run(capsys, "sweep", PAPER, "--start-range", "90", "10")
    assert code == 2 and "A <= B" in err


def test_unwritable_output_exit_2(capsys, tmp_path):
    code, out, err = run(capsys, "plan", PAPER, "--json", str(tmp_path / "no" / "such" / "dir.json"))
    assert code == 2 and "No such file" in err and "Traceback" not in err


def test_version_and_help(capsys):
    code, out, err = run(capsys, "--version")
    assert code == 0 and out.strip() == f"phfast {phfast.__version__}"
    code, out, err = run(capsys, "--help")
    assert code == 0 and "paper" in out and "plan" in out and "sweep" in out


def test_unexpected_error_exit_1(capsys, monkeypatch):
    def boom(path):
        raise RuntimeError("kaboom")

    monkeypatch.setattr(cli, "_scenario", boom)
    code, out, err = run(capsys, "plan", PAPER)
    assert code == 1
    assert "unexpected RuntimeError: kaboom" in err and "Traceback" not in err
    code, out, err = run(capsys, "--debug", "plan", PAPER)
    assert code == 1 and "Traceback" in err


# ---------------------------------------------------------------------------
# sweep
# ---------------------------------------------------------------------------


def test_heading_grid():
    assert heading_grid(0, 360, 90) == [0, 90, 180, 270]
    assert heading_grid(30, 60, 10) == [30, 40, 50, 60]
    assert heading_grid(30, 65, 10) == [30, 40, 50, 60]
    assert heading_grid(45, 45, 5) == [45]
    assert heading_grid(-180, 180, 120) == [-180, -60, 60]
    assert heading_grid(0, 0.3, 0.1) == pytest.approx([0, 0.1, 0.2, 0.3])


def test_sweep(capsys, tmp_path):
    out_dir = tmp_path / "sw"
    code, out, err = run(capsys, "sweep", PAPER, "--step", "90", "--goal-range", "30", "60", "--out", str(out_dir))
    assert code == 0, err
    assert "| method |" in out and "| baseline |" in out and "| paper rule |" in out and "| waypoint, auto rule |" in out
    assert "4 start x 1 goal headings = 4 pairs" in err
    assert "4/4" in err  # the progress bar
    with open(out_dir / "sweep_summary.csv") as f:
        rows = list(csv.DictReader(f))
    methods = ["baseline", "paper rule", "waypoint, auto rule"]
    assert [r["method"] for r in rows] == [m for m in methods for _ in range(2)]
    assert [r["feasible if"] for r in rows] == ["any length", "L <= 1.25 L_free"] * 3
    assert all(r["pairs"] == "4" for r in rows)
    with open(out_dir / "sweep_pairs.csv") as f:
        pairs = list(csv.DictReader(f))
    assert [(float(p["start_deg"]), float(p["goal_deg"])) for p in pairs] == [(s, 30.0) for s in (0, 90, 180, 270)]
    # The waypoint method's numbers match a direct plan of the same pair.
    sc = load_scenario(PAPER).with_headings(90, 30)
    r = phfast.plan_waypoint(sc.start, sc.goal, sc.obstacles, sc.kappa_max, sc.d_safe, continuity="G1")  # the sweep's
    assert pairs[1]["feasible_waypoint, auto rule"] == str(r.feasible)
    assert float(pairs[1]["energy_waypoint, auto rule"]) == pytest.approx(r.bending_energy, rel=1e-9)
    capped = r.feasible and r.length <= 1.25 * phfast.free_length(sc.start, sc.goal, sc.kappa_max) * (1 + 1e-9)
    assert pairs[1]["feasible_capped_waypoint, auto rule"] == str(capped)


# ---------------------------------------------------------------------------
# paper
# ---------------------------------------------------------------------------


def test_paper_quick(capsys, tmp_path):
    out_dir = tmp_path / "paper"
    code, out, err = run(capsys, "paper", "--quick", "--out", str(out_dir))
    assert code == 0, err
    assert f"report: {out_dir / 'report.md'}" in out
    assert "| waypoint, tangent rule |" in out
    for name in ("report.md", "paper_table.md", "paper_table.csv", "placements.csv", "sweep_summary.csv"):
        assert (out_dir / name).exists(), name
    assert "# phfast: the paper's experiment" in (out_dir / "report.md").read_text()
    assert "100%" in err  # the progress bars ran to the end
    if cli._plotting()[0] is None:
        assert 'pip install "phfast[plot]"' in err
    assert "Traceback" not in err


def test_paper_quick_without_plotting(capsys, monkeypatch, tmp_path):
    """Without matplotlib the tables are still written and the message says
    how to get figures."""
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda n, *a: None if n == "matplotlib" else real(n, *a))
    try:
        from phfast import plots as plotting
    except ImportError:
        pass
    else:
        monkeypatch.setattr(plotting, "available", lambda: False)
    out_dir = tmp_path / "paper"
    code, out, err = run(capsys, "paper", "--quick", "--out", str(out_dir))
    assert code == 0, err
    assert (out_dir / "report.md").exists() and (out_dir / "sweep_summary.md").exists()
    assert not list(out_dir.glob("*.png")) and not list(out_dir.glob("*.pdf"))
    assert 'pip install "phfast[plot]"' in err
    assert "no figures" in err and "Traceback" not in err


# ---------------------------------------------------------------------------
# The progress bar
# ---------------------------------------------------------------------------


def test_progress_bar_not_a_tty():
    s = io.StringIO()
    bar = ProgressBar("work", stream=s)
    for i in range(1, 9):
        bar(i, 8)
    for i in range(1, 3):  # a second run restarts the bar
        bar(i, 2)
    bar.close()
    lines = s.getvalue().splitlines()
    assert len(lines) == 4 + 2
    assert lines[3].startswith("work [") and "8/8 100%" in lines[3]
    assert "2/2 100%" in lines[-1]


def test_progress_bar_tty():
    class Tty(io.StringIO):
        def isatty(self):
            return True

    s = Tty()
    bar = ProgressBar("x", stream=s, width=10)
    bar(1, 3)
    bar.clear()  # other output in between ends the line
    bar(3, 3)
    text = s.getvalue()
    assert text.startswith("\rx [###-------] 1/3")
    assert "\n\rx [##########] 3/3 100% " in text
    assert text.endswith("\n") and text.count("\n") == 2


# ---------------------------------------------------------------------------
# As a separate process (the installed console script when there is one)
# ---------------------------------------------------------------------------


def _command() -> list[str]:
    script = Path(sys.executable).parent / ("phfast.exe" if os.name == "nt" else "phfast")
    if script.exists():
        return [str(script)]
    found = shutil.which("phfast")
    return [found] if found else [sys.executable, "-m", "phfast.cli"]


def test_subprocess(tmp_path):
    cmd = _command()
    p = subprocess.run([*cmd, "plan", PAPER], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    assert "feasible    yes" in p.stdout
    bad = tmp_path / "bad.toml"
    bad.write_text(GOOD + '[[obstacles]]\ntype = "circle"\ncenter = [5, 1]\nradius = "big"\n')
    p = subprocess.run([*cmd, "plan", str(bad)], capture_output=True, text=True, timeout=60)
    assert p.returncode == 2
    assert "obstacles[0].radius" in p.stderr and "Traceback" not in p.stderr
    p = subprocess.run([sys.executable, "-m", "phfast.cli", "--version"], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0 and p.stdout.strip() == f"phfast {phfast.__version__}"
