"""The Rust boundary itself: sizes checked before allocating, no panic
crossing into Python, far points and extreme curves computed or refused,
Ctrl-C answered by long batches, results independent of the thread count.

Each found case of the hostile-input issue is a named test here. Anything
that could abort the interpreter if it regressed runs in a subprocess."""

from __future__ import annotations

import hashlib
import math
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import phfast
from phfast import Circle, PHPath, PHQuintic, Polygon, Pose, Rectangle, _core
from phfast.errors import PhFastError


def run_python(code: str, env: dict[str, str] | None = None, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True, timeout=timeout,
        env={**os.environ, **(env or {})},
    )


# --- sizes: MemoryError naming the argument, before allocating -----------------------------
@pytest.mark.parametrize(
    "name, call, argument",
    [
        ("quintic-sample-1e10", "phfast.PHQuintic.from_poses((0,0,0),(10,5,1)).sample(10**10)", "n"),
        ("quintic-sample-2^62", "phfast.PHQuintic.from_poses((0,0,0),(10,5,1)).sample(2**62)", "n"),
        ("path-sample-1e12", "phfast.PHPath.through_poses([(0,0,0),(10,5,1),(20,0,0)]).sample(10**12)", "n"),
        ("batch-point-1e10", "phfast._core.poses_batch(np.zeros((1000,3)), np.ones((1000,3))).point(np.linspace(0,1,10**7))", "t"),
    ],
)
def test_huge_outputs_raise_memory_error_naming_the_argument(name, call, argument):
    r = run_python(f"""
        import numpy as np, phfast
        try:
            {call}
        except MemoryError as e:
            print("MemoryError:", e)
    """)
    assert r.returncode == 0, r.stderr[-2000:]
    assert r.stdout.startswith("MemoryError:"), r.stdout
    assert r.stdout.split(":", 2)[1].strip() == argument
    assert "GiB" in r.stdout


def test_the_size_rule_is_one_limit_per_array():
    assert _core.MAX_OUTPUT_BYTES == 8 << 30
    c = PHQuintic.from_poses((0, 0, 0), (10, 5, 1))
    n = _core.MAX_OUTPUT_BYTES // 16 + 1  # (n, 2) float64: just over the limit
    with pytest.raises(MemoryError, match="^n: "):
        c.sample(n)


# --- no panic crosses -----------------------------------------------------------------------
def test_a_panic_arrives_as_phfast_error():
    with pytest.raises(PhFastError, match="internal error in phfast core.*on purpose") as e:
        _core._panic_for_tests("on purpose")
    assert isinstance(e.value, Exception)


@pytest.mark.parametrize("x", [1.5e154, 1e200, 1.7e308, -1.7e308])
def test_far_points_have_exact_distances_from_rectangles_and_polygons(x):
    """Beyond ~1.34e154 squared norms overflow (parry's projection panicked):
    the core computes in a scaled frame. (The Python shapes refuse points
    beyond phfast.args.MAX_COORD first; the core must hold on its own.)"""
    rect = _core.Shape.rectangle((0, 0), 1, 1, 0.0)
    tri = _core.Shape.polygon(np.array([(0, 0), (1, 0), (0, 1)], dtype=float))
    # The nearest point of the unit square centred at 0 is at x = +-0.5.
    assert rect.distance_to_point((x, 0.0)) == pytest.approx(abs(x) - 0.5, rel=1e-15)
    near = 1.0 if x > 0 else 0.0
    assert tri.distance_to_point((x, 0.0)) == pytest.approx(abs(x - near), rel=1e-15)
    assert rect.distance_to_point((x, x)) == pytest.approx(math.hypot(abs(x) - 0.5, abs(x) - 0.5), rel=1e-15)
    with pytest.raises(ValueError, match="point"):
        Rectangle((0, 0), 1, 1).distance_to((x, 0.0))


# --- accepted input is exact, or refused ----------------------------------------------------
def test_a_tangent_magnitude_that_would_miss_the_goal_is_refused():
    """from_poses((0,0,0), (10,5,1), k0=1e20) used to end at (-657, 502)."""
    with pytest.raises(ValueError, match="k0 = 1e20"):
        PHQuintic.from_poses((0, 0, 0), (10, 5, 1), k0=1e20)
    # Large but representable magnitudes end at the goal to 1e-12 x chord.
    for k in (1e2, 1e3):
        c = PHQuintic.from_poses((0, 0, 0), (10, 5, 1), k0=k, k1=k)
        end = c.control_points[-1]
        assert math.hypot(end[0] - 10, end[1] - 5) <= 1e-12 * math.hypot(10, 5)


def test_a_generator_whose_control_points_overflow_is_refused():
    """PHQuintic((0,0), [1e200,1,1]) used to have length inf and energy 0."""
    with pytest.raises(ValueError, match="^w: .*overflow"):
        PHQuintic((0, 0), [1e200, 1, 1])


def test_a_curve_too_small_for_its_position_is_refused():
    """PHQuintic((1e308,1e308), [1,1,1]) used to collapse onto p0: now
    beyond the supported magnitude (hermite.MAX_COORD = 1e100); within it, a
    curve too small for its position is refused too."""
    with pytest.raises(ValueError, match=r"p0 = \(1e308, 1e308\) is beyond the supported magnitude 1e100"):
        PHQuintic((1e308, 1e308), [1, 1, 1])
    with pytest.raises(ValueError, match="too small for its position"):
        PHQuintic((1e90, 1e90), [1, 1, 1])
    # A millimetre curve at UTM-like coordinates is fine.
    c = PHQuintic((6.4e6, 6.4e6), [0.03, 0.03, 0.03])
    assert np.isfinite(c.length) and c.length > 0


def test_a_sub_curve_too_short_to_represent_is_refused():
    """sub_curve(0, 5e-324).max_curvature used to be NaN."""
    c = PHQuintic.from_poses((0, 0, 0), (10, 5, 1))
    with pytest.raises(ValueError, match="^t1 - t0: "):
        c.sub_curve(0, 5e-324)
    piece = c.sub_curve(0.25, 0.25 + 1e-9)
    assert np.isfinite(piece.max_curvature)


def test_an_offset_that_overflows_is_refused():
    """offset(1e308).points used to be NaN."""
    c = PHQuintic.from_poses((0, 0, 0), (10, 5, 1))
    with pytest.raises(ValueError, match="d = 1e308"):
        c.offset(1e308)
    assert np.isfinite(c.offset(1e6).points).all()


@pytest.mark.parametrize("k", [1, 2, 4, 8, 1024])
def test_headings_of_minus_2pi_k_normalise_to_plus_zero(k):
    """-2 pi k with k a power of two is an exact multiple of 2 pi in float64:
    it used to normalise to -0.0."""
    h = Pose(0, 0, -2 * math.pi * k).heading
    assert h == 0.0 and math.copysign(1.0, h) == 1.0


@pytest.mark.parametrize("k", [3, 10, 1000])
def test_headings_of_other_multiples_land_in_zero_to_2pi(k):
    # -2 pi k rounded is not an exact multiple: a tiny positive residue.
    h = Pose(0, 0, -2 * math.pi * k).heading
    assert 0.0 <= h < 2 * math.pi and math.copysign(1.0, h) == 1.0
    assert min(h, 2 * math.pi - h) < 1e-9


def test_separation_matrix_reports_the_certified_flags():
    paths = [PHPath([PHQuintic.from_poses((0, 5 * i, 0), (100, 5 * i, 0))]) for i in range(4)]
    d, ok = _core.separation_matrix(paths, [10.0] * 4, return_certified=True)
    plain = _core.separation_matrix(paths, [10.0] * 4)
    assert ok.dtype == np.bool_ and ok.shape == (4, 4) and ok.all()
    assert np.array_equal(d, plain)
    assert d[0, 1] == pytest.approx(5.0, rel=1e-9)


# --- polygons: sweep-line simplicity, without the GIL ---------------------------------------
def test_a_large_polygon_is_built_fast_and_without_the_gil():
    """10^5 vertices took 75 s with the O(n^2) test holding the GIL."""
    th = np.linspace(0, 2 * np.pi, 100_000, endpoint=False)
    verts = np.c_[np.cos(th), np.sin(th)] * 100
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    t0 = time.perf_counter()
    poly = Polygon(verts)
    elapsed = time.perf_counter() - t0
    stop.set()
    t.join()
    assert elapsed < 5.0
    assert poly.distance_to((0.0, 0.0)) == 0.0
    during = [x for x in ticks if t0 <= x <= t0 + elapsed]
    assert len(during) >= 0.2 * elapsed / 0.001 * 0.1  # the other thread ran meanwhile


def test_the_sweep_finds_the_same_crossings_as_all_pairs():
    """Random polygons: the sweep-line test agrees with a brute-force
    all-pairs segment test of our own."""

    def own_crossing(v):
        n = len(v)

        def orient(a, b, c):
            return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])

        def on_seg(a, b, p):
            return min(a[0], b[0]) <= p[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= p[1] <= max(a[1], b[1])

        def meet(a, b, c, d):
            o1, o2, o3, o4 = orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b)
            if ((o1 > 0) != (o2 > 0)) and ((o3 > 0) != (o4 > 0)) and o1 and o2 and o3 and o4:
                return True
            return (o1 == 0 and on_seg(a, b, c)) or (o2 == 0 and on_seg(a, b, d)) or (
                o3 == 0 and on_seg(c, d, a)) or (o4 == 0 and on_seg(c, d, b))

        for i in range(n):
            for j in range(i + 1, n):
                if j == i + 1 or (i == 0 and j == n - 1):
                    continue
                if meet(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]):
                    return (i, j)
        return None

    rng = np.random.default_rng(3)
    simple = crossing = 0
    for _ in range(300):
        n = int(rng.integers(4, 12))
        v = [tuple(p) for p in rng.integers(-5, 6, size=(n, 2)).astype(float)]
        if len(set(v)) < n:
            continue
        want = own_crossing(v)
        try:
            Polygon(v)
            got = None
        except ValueError as e:
            msg = str(e)
            if "self-intersecting" not in msg:
                continue  # zero area or repeated vertex: another rule
            got = tuple(int(x) for x in msg.split("edges ")[1].split(" cross")[0].split(" and "))
        assert got == want, (v, got, want)
        simple += got is None
        crossing += got is not None
    assert simple > 20 and crossing > 100


# --- Ctrl-C ---------------------------------------------------------------------------------
def test_ctrl_c_interrupts_a_long_batch_within_half_a_second():
    code = """
        import sys, time, numpy as np, phfast
        n = 5_000_000
        s = np.zeros((n, 3)); g = np.ones((n, 3)); g[:, 2] = 0.3
        print("ready", flush=True)
        t = None
        try:
            while True:
                b = phfast._core.poses_batch(s, g)
                b.length; b.max_curvature
        except KeyboardInterrupt:
            print("interrupted", time.perf_counter(), flush=True)
    """
    p = subprocess.Popen([sys.executable, "-c", textwrap.dedent(code)], stdout=subprocess.PIPE, text=True)
    assert p.stdout is not None
    assert p.stdout.readline().strip() == "ready"
    time.sleep(1.5)  # well inside a core call
    sent = time.perf_counter()
    p.send_signal(signal.SIGINT)
    line = p.stdout.readline().split()
    p.wait(timeout=30)
    assert line and line[0] == "interrupted"
    latency = float(line[1]) - sent  # perf_counter is system-wide (CLOCK_MONOTONIC)
    assert latency < 0.5, f"Ctrl-C took {latency:.3f} s"


# --- results independent of the thread count ------------------------------------------------
def test_batches_are_bitwise_equal_with_1_2_and_4_threads():
    code = """
        import hashlib, numpy as np, phfast
        rng = np.random.default_rng(5)
        n = 50_000
        s = np.c_[rng.uniform(-50, 50, (n, 2)), rng.uniform(0, 6.3, n)]
        g = np.c_[rng.uniform(-50, 50, (n, 2)), rng.uniform(0, 6.3, n)]
        b = phfast._core.poses_batch(s, g)
        obs = [phfast.Circle((0, 0), 3), phfast.Rectangle((10, 10), 4, 2, 0.3)]
        h = hashlib.sha256()
        for a in (b.length, b.bending_energy, b.max_curvature, b.control_points, b.point(np.linspace(0, 1, 7)),
                  phfast._core.min_clearance(b, obs, 0.0)[0]):
            h.update(np.ascontiguousarray(a).tobytes())
        paths = [phfast.PHPath([b[i]]) for i in range(40)]
        h.update(phfast._core.separation_matrix(paths, np.full(40, 10.0)).tobytes())
        print(h.hexdigest())
    """
    digests = {}
    for threads in ("1", "2", "4"):
        r = run_python(code, env={"RAYON_NUM_THREADS": threads})
        assert r.returncode == 0, r.stderr[-2000:]
        digests[threads] = r.stdout.strip()
    assert len(set(digests.values())) == 1, digests


def test_a_huge_branch_index_is_a_value_error():
    """select=2**63 raised OverflowError (found by the atheris target)."""
    with pytest.raises(ValueError, match="select as a branch index must be 0..3"):
        PHQuintic.hermite((0, 0), (1, 1), (1, 0), (1, 0), select=2**63)
    with pytest.raises(ValueError, match="select"):
        _core.poses_batch(np.zeros((2, 3)), np.ones((2, 3)), select=2**63)


@pytest.mark.parametrize("speed", [1e-310, 1e-7, 1e7])
def test_speeds_outside_the_supported_range_are_refused_naming_the_argument(speed):
    """Speeds of 1e-310 gave a false certificate (found by the fuzz targets)."""
    a = PHPath([PHQuintic.from_poses((0, 0, 0), (10, 0, 0))])
    b = PHPath([PHQuintic.from_poses((5, -5, math.pi / 2), (5, 5, math.pi / 2))])
    with pytest.raises(ValueError, match="^speed_a must lie in"):
        _core.timed_separation(a, speed, b, 1.0)
    with pytest.raises(ValueError, match=r"^speeds\[1\] must lie in"):
        _core.separation_matrix([a, b], [1.0, speed])


def test_a_message_about_a_long_non_ascii_value_does_not_panic():
    """The value shown in a message was cut at byte 60, inside a character:
    a panic (found by the atheris target)."""
    value = ("\U000e6e60\U0010ddff\U00103c2a\U0010b1b1\U0010b1b1\u2ab1", "\ufbd9\u3c2a\ub1b1\ub10e\ub1b1")
    with pytest.raises(TypeError, match="must be a real number"):
        Pose.from_degrees(value, None, None)
