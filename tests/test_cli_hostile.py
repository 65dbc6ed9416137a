"""The command line against hostile input and hostile surroundings, end to
end in a subprocess: Ctrl-C (exit 130, one short line, no traceback, no
worker left behind), a reader that goes away (``phfast ... | head -c 10``:
quiet, exit 0), and bad arguments and files (exit 2 naming the argument, or
the file, the key and the value), refused before anything is computed."""

from __future__ import annotations

import os
import shlex
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import phfast
from phfast import cli

ROOT = Path(__file__).resolve().parent.parent
PAPER = str(ROOT / "examples" / "paper.toml")
POPUPS = str(ROOT / "examples" / "swarm_popups.toml")
CMD = [sys.executable, "-m", "phfast.cli"]
pytestmark = pytest.mark.skipif(os.name == "nt", reason="POSIX signals and pipes")


def _phfast(*argv: str, timeout: float = 60, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([*CMD, *argv], capture_output=True, text=True, timeout=timeout, **kw)


def _no_traceback(err: str) -> None:
    assert "Traceback" not in err and "Exception ignored" not in err, err


# ---------------------------------------------------------------------------
# Ctrl-C: exit 130
# ---------------------------------------------------------------------------
def _workers_left(session: int, wait: float = 3.0) -> str:
    """The sweep workers (multiprocessing ``spawn_main`` processes) still
    alive in ``session`` after ``wait`` seconds at most (the resource
    tracker, which ends by itself when its pipe closes, is not a worker)."""
    deadline = time.monotonic() + wait
    while True:
        ps = subprocess.run(["ps", "-o", "stat=,args=", "-s", str(session)], capture_output=True, text=True).stdout
        left = [line for line in ps.splitlines() if "spawn_main" in line and not line.strip().startswith("Z")]
        if not left or time.monotonic() > deadline:
            return "\n".join(left)
        time.sleep(0.1)


def _interrupt(tmp_path: Path, wait_for: str, group: bool) -> tuple[int, str, float, str]:
    """Starts ``phfast paper --out DIR`` (minutes of work), waits for a line
    of its output starting with ``wait_for``, sends SIGINT (to the process,
    or to its whole process group as a terminal's Ctrl-C does) and returns
    (exit code, stderr, seconds from the signal to the exit, the processes
    of its session still alive after it exited)."""
    p = subprocess.Popen([*CMD, "paper", "--out", str(tmp_path / "out"), "--workers", "2"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            line = p.stdout.readline()
            if not line or line.startswith(wait_for):
                break
        assert p.poll() is None, "phfast paper ended before it could be interrupted"
        t0 = time.monotonic()
        if group:
            os.killpg(p.pid, signal.SIGINT)
        else:
            p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=20)
        seconds = time.monotonic() - t0
        return p.returncode, err, seconds, _workers_left(p.pid)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()


def test_interrupt_exits_130_with_a_short_message(tmp_path):
    """SIGINT while the methods are planned (the first table is printed)."""
    code, err, seconds, _ = _interrupt(tmp_path, "|", group=False)
    assert code == 130, err
    assert err.endswith("phfast: error: interrupted\n"), err
    _no_traceback(err)
    assert seconds < 5


def test_ctrl_c_during_the_sweep_stops_the_workers(tmp_path):
    """SIGINT to the process group while the process pool sweeps: the
    workers ignore it (no traceback from each), the parent stops them and
    exits 130 at once instead of finishing the queued rows."""
    code, err, seconds, left = _interrupt(tmp_path, "sweep:", group=True)
    assert code == 130, err
    assert err.endswith("phfast: error: interrupted\n"), err
    _no_traceback(err)
    assert seconds < 5
    assert left == "", f"processes of the interrupted run still alive: {left}"  # no worker left behind


def test_interrupt_in_process_hook(monkeypatch, capsys):
    """The same handler in process: a command interrupted by Ctrl-C."""

    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "cmd_plan", interrupted)
    code = cli.main(["plan", PAPER])
    out, err = capsys.readouterr()
    assert code == 130 and err == "phfast: error: interrupted\n" and out == ""


def test_cleanup_failing_during_an_interrupt_is_still_an_interrupt(monkeypatch, capsys):
    """A cleanup that fails while Ctrl-C unwinds (its error's context is the
    KeyboardInterrupt) still exits 130, not 1 ("unexpected ...")."""

    def interrupted(args):
        try:
            raise KeyboardInterrupt
        finally:
            raise RuntimeError("cleanup failed")

    monkeypatch.setattr(cli, "cmd_plan", interrupted)
    code = cli.main(["plan", PAPER])
    out, err = capsys.readouterr()
    assert code == 130 and err == "phfast: error: interrupted\n"


def test_interrupt_lost_on_its_way_up_is_still_an_interrupt(monkeypatch, capsys):
    """A real SIGINT whose KeyboardInterrupt a library turns into a
    TypeError (the core's argument conversion does: see
    test_hostile_surface.test_interrupt_during_argument_conversion): exit
    130, not 1 with the library's message."""

    def swallowed(args):
        try:
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(1.0)  # the handler runs here
        except BaseException:
            raise TypeError("center must be an array of real numbers, got tuple (15.0, 15.0)") from None
        return 0

    monkeypatch.setattr(cli, "cmd_plan", swallowed)
    code = cli.main(["plan", PAPER])
    out, err = capsys.readouterr()
    assert code == 130 and err == "phfast: error: interrupted\n", err
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # restored


# ---------------------------------------------------------------------------
# A reader that goes away: quiet, exit 0
# ---------------------------------------------------------------------------
@pytest.mark.parametrize(
    "argv",
    [["plan", PAPER], ["sweep", PAPER, "--step", "90", "--workers", "1", "--out", "{tmp}"], ["--version"]],
    ids=["plan", "sweep", "version"],
)
def test_closed_stdout_is_quiet(tmp_path, argv):
    """stdout closed before phfast writes a byte: EPIPE on its first write
    or its final flush is a quiet exit 0, not a traceback."""
    argv = [a.replace("{tmp}", str(tmp_path / "o")) for a in argv]
    p = subprocess.Popen([*CMD, *argv], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    p.stdout.close()
    err = p.stderr.read()
    p.wait(timeout=60)
    assert p.returncode == 0, err
    _no_traceback(err)
    assert "error" not in err, err


def test_pipe_to_head(tmp_path):
    """``phfast sweep ... | head -c 10`` (the issue's example), in a shell."""
    out_dir = tmp_path / "o"
    cmd = " ".join(shlex.quote(c) for c in [*CMD, "sweep", PAPER, "--step", "90", "--workers", "1", "--out",
                                            str(out_dir)])
    script = f"set -o pipefail; {cmd} 2>{shlex.quote(str(tmp_path / 'err'))} | head -c 10"
    p = subprocess.run(["bash", "-c", script], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, (p.returncode, (tmp_path / "err").read_text())
    assert len(p.stdout) <= 10
    _no_traceback((tmp_path / "err").read_text())


# ---------------------------------------------------------------------------
# Bad arguments and files: exit 2, refused before the work
# ---------------------------------------------------------------------------
def test_tiny_sweep_step_exit_2_at_once(tmp_path):
    """--step 0.001 tried 1.3e11 pairs and died with an unexpected MemoryError."""
    t0 = time.monotonic()
    p = _phfast("sweep", PAPER, "--step", "0.001", "--out", str(tmp_path / "o"))
    assert p.returncode == 2, p.stderr
    assert p.stderr.startswith("phfast: error: --step 0.001") and "1,000,000" in p.stderr
    _no_traceback(p.stderr)
    assert not (tmp_path / "o").exists()
    assert time.monotonic() - t0 < 10


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["sweep", PAPER, "--step", "1e-300"], "--step"),
        (["sweep", PAPER, "--step", "nan"], "finite"),
        (["sweep", PAPER, "--start-range", "0", "inf"], "finite"),
        (["sweep", PAPER, "--workers", "0"], "--workers"),
        (["sweep", PAPER, "--workers", "1000000"], "--workers"),
        (["paper", "--workers", "1000000"], "--workers"),
        (["plan", PAPER, "--plot", "{tmp}/out.xyz"], "--plot"),
        (["plan", PAPER, "--plot", "{tmp}/dir/"], "--plot"),
        (["swarm", POPUPS, "--out", "{tmp}/s", "--dt", "1e-9", "--no-gif", "--quiet"], "--dt = 1e-09 s"),
    ],
)
def test_bad_arguments_exit_2(tmp_path, argv, fragment):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    p = _phfast(*argv)
    assert p.returncode == 2, (p.returncode, p.stderr)
    assert p.stderr.startswith("phfast: error: ") and fragment in p.stderr, p.stderr
    assert p.stderr.count("\n") == 1
    _no_traceback(p.stderr)
    assert not (tmp_path / "out.xyz").exists()


def test_plot_with_an_unknown_format_exit_2_before_planning(tmp_path, monkeypatch, capsys):
    """--plot out.xyz exited 1 (an unexpected error from matplotlib, after
    planning and printing); now 2, before anything is planned."""
    pytest.importorskip("matplotlib")

    def no_planning(*a, **k):
        raise AssertionError("planned despite a bad --plot")

    monkeypatch.setattr(phfast.experiments.Scenario, "plan", no_planning)
    code = cli.main(["plan", PAPER, "--plot", str(tmp_path / "out.xyz")])
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    assert "--plot" in err and "'.xyz'" in err and "png" in err


@pytest.mark.parametrize(
    "replace, key, value",
    [
        (("x = 14.0", "x = 1e200"), "start.x", "1e+200"),
        (("d_safe = 1.0", "d_safe = 1e308"), "d_safe", "1e+308"),
    ],
)
def test_huge_value_in_a_file_exit_2_naming_file_key_value(tmp_path, replace, key, value):
    """A coordinate of 1e200 printed "d0.x must be finite, got inf"."""
    text = Path(PAPER).read_text()
    assert replace[0] in text
    bad = tmp_path / "big.toml"
    bad.write_text(text.replace(replace[0], replace[1], 1))
    p = _phfast("plan", str(bad))
    assert p.returncode == 2, p.stderr
    assert p.stderr.startswith(f"phfast: error: {bad}: {key}: ") and value in p.stderr, p.stderr
    assert "d0" not in p.stderr and "cutoff" not in p.stderr
    _no_traceback(p.stderr)
