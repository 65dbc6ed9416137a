"""The binding's fast paths (issue 12): poses, points and rows read straight
from tuples and lists, and points sampled straight into numpy's memory.

Each fast path is checked against the general path it short-cuts: the same
curves to the bit for every accepted spelling of the same numbers, the same
error class and message for every refused one (the general path is reached
with a tuple or list *subclass*, which the fast path leaves alone), and the
sampled points against an independent de Casteljau evaluation in numpy."""

from __future__ import annotations

import collections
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
from phfast import PHPath, PHQuintic, Pose

START, GOAL = (14.0, 6.0, 1.0471975511965976), (17.0, 40.0, -0.4)
XYH = collections.namedtuple("XYH", "x y h")


class SubList(list):
    """A list the fast path does not read (it may override item access)."""


def spellings(v):
    """The same numbers as every input kind the binding accepts for a pose or point."""
    return {
        "tuple": tuple(v),
        "list": list(v),
        "ndarray": np.array(v, dtype=float),
        "strided ndarray": np.array([x for x in v for _ in range(2)], dtype=float)[::2],
        "np.float64 items": tuple(np.float64(x) for x in v),
        "read-only ndarray": np.array(v, dtype=float).copy().setflags(write=False) or np.array(v, dtype=float),
        "sublist (general path)": SubList(v),
        "namedtuple (general path)" if len(v) == 3 else "tuple of Python floats": (
            XYH(*v) if len(v) == 3 else tuple(float(x) for x in v)
        ),
    }


def same_curve(a: PHQuintic, b: PHQuintic) -> bool:
    return a == b and np.asarray(a.w).tobytes() == np.asarray(b.w).tobytes() and a.p0 == b.p0


# --- the same numbers give the same curve, to the bit --------------------------------------
def test_every_pose_spelling_gives_the_same_curve_to_the_bit():
    ref = PHQuintic.from_poses(Pose(*START), Pose(*GOAL))
    for (ka, a), (kb, b) in zip(spellings(START).items(), spellings(GOAL).items()):
        assert same_curve(PHQuintic.from_poses(a, b), ref), (ka, kb)
        assert same_curve(PHQuintic.from_poses(a, Pose(*GOAL), k0=3.0), PHQuintic.from_poses(Pose(*START), GOAL, k0=3.0))
        assert Pose(*START).distance_to(b) == math.dist(START[:2], GOAL[:2])


def test_integer_items_read_as_numpy_reads_them():
    # Exact ints (within 64 bits), mixed with floats; 2**53 + 1 rounds the same way as numpy's cast.
    for s, g in [((0, 0, 0), (10, 5, 1)), ((0, 0.0, 0), [10, 5.0, 1]), ((2**53 + 1, 0, 0), (2**53 + 1e6, 7, 2))]:
        ref = PHQuintic.from_poses(np.asarray(s, dtype=float), np.asarray(g, dtype=float))
        assert same_curve(PHQuintic.from_poses(s, g), ref)
        assert same_curve(PHQuintic.from_poses(SubList(s), SubList(g)), ref)
    # Beyond 64 bits the general path decides (numpy: an object array, refused).
    for make in (tuple, SubList):
        with pytest.raises(TypeError, match="start must be an array of real numbers"):
            PHQuintic.from_poses(make((2**70, 0, 0)), (1.0, 1.0, 0.0))


def test_every_point_spelling_gives_the_same_curve_to_the_bit():
    p0, p5, d0, d1 = (0.5, -1.0), (4.0, 1.0), (2.0, 3.0), (1.0, -2.0)
    ref = PHQuintic.hermite(np.array(p0), np.array(p5), np.array(d0), np.array(d1))
    for kind in spellings(p0):
        args = [spellings(v)[kind] for v in (p0, p5, d0, d1)]
        assert same_curve(PHQuintic.hermite(*args), ref), kind
    assert same_curve(PHQuintic.hermite(complex(*p0), p5, d0, d1), ref)
    assert same_curve(PHQuintic(list(ref.p0), ref.w), ref)


def test_through_poses_reads_tuples_lists_and_poses_alike():
    poses = [(0.0, 0.0, 0.0), (10.0, 5.0, 1.0), (20.0, 0.0, 0.0)]
    ref = PHPath.through_poses([Pose(*p) for p in poses])
    for conv in (tuple, list, np.array, SubList):
        got = PHPath.through_poses([conv(p) for p in poses])
        assert all(same_curve(a, b) for a, b in zip(got.segments, ref.segments)), conv


@pytest.mark.parametrize("outer", [list, tuple, np.array, SubList])
@pytest.mark.parametrize("inner", [tuple, list, SubList])
def test_batch_rows_given_as_lists_of_tuples_equal_the_array_rows(outer, inner):
    rng = np.random.default_rng(3)
    n = 300
    S = np.c_[rng.uniform(-50, 50, (n, 2)), rng.uniform(0, 6.3, n)]
    G = np.c_[rng.uniform(-50, 50, (n, 2)), rng.uniform(0, 6.3, n)]
    S[5] = (1, 2, 3)  # integer-valued rows too
    rows = lambda a: outer([inner(r) for r in a.tolist()])  # noqa: E731
    ref = phfast.poses_batch(S, G)
    got = phfast.poses_batch(rows(S), rows(G))
    assert np.asarray(got.w).tobytes() == np.asarray(ref.w).tobytes()
    assert got.control_points.tobytes() == ref.control_points.tobytes()
    P = [S[:, :2], G[:, :2], np.full((n, 2), 1.5), np.c_[np.ones(n), -np.ones(n)]]
    ref = phfast.hermite_batch(*P)
    got = phfast.hermite_batch(*[rows(p) for p in P])
    assert np.asarray(got.w).tobytes() == np.asarray(ref.w).tobytes()


# --- the same refusals, naming the argument ------------------------------------------------
nan, inf = float("nan"), float("inf")
BAD_POSES = [
    (nan, 0.0, 0.0), (0.0, inf, 0.0), (0.0, 0.0, -inf), (1e308 * 10, 0.0, 0.0), (0.0, 0.0),
    (0.0, 0.0, 0.0, 0.0), (), (True, 0.0, 0.0), (0.0, "1", 0.0), (0.0, None, 0.0), ((0.0, 1.0), 0.0, 0.0),
    (0.0, 1j, 0.0), (np.bool_(True), 0.0, 0.0), (2**70, 0.0, 0.0),
]


def refusal(fn, obj=None):
    """The class and message of what ``fn()`` raises; the description of the
    bad object ``obj`` (its type and repr, which differ between a tuple and
    its general-path twin) is replaced by ``<obj>``."""
    try:
        fn()
    except Exception as e:  # noqa: BLE001 - compared below
        msg = str(e)
        return type(e), msg if obj is None else msg.replace(f"{type(obj).__name__} {obj!r}", "<obj>")
    return None


@pytest.mark.parametrize("bad", BAD_POSES, ids=repr)
def test_a_bad_pose_is_refused_as_the_general_path_refuses_it(bad):
    ok = (1.0, 2.0, 0.5)
    twin = SubList(bad)
    general = refusal(lambda: PHQuintic.from_poses(ok, twin), twin)
    assert general is not None and issubclass(general[0], (TypeError, ValueError)), general
    assert general[1].startswith("goal"), general
    for fast in (tuple(bad), list(bad)):
        assert refusal(lambda: PHQuintic.from_poses(ok, fast), fast) == general, fast
        assert refusal(lambda: PHQuintic.from_poses(fast, ok), fast) == (general[0], "start" + general[1][4:])
        assert refusal(lambda: PHPath.through_poses([ok, fast]), fast) == (general[0], "poses[1]" + general[1][4:])


@pytest.mark.parametrize("bad", [(nan, 0.0), (0.0, -inf), (0.0,), (0.0, 1.0, 2.0), (False, 1.0), ("a", 1.0),
                                 (None, 1.0), ((1.0,), 2.0)], ids=repr)
def test_a_bad_point_is_refused_as_the_general_path_refuses_it(bad):
    ok = (1.0, 0.5)
    twin = SubList(bad)
    general = refusal(lambda: PHQuintic.hermite(ok, (3.0, 1.0), ok, twin), twin)
    assert general is not None and issubclass(general[0], (TypeError, ValueError)), general
    assert general[1].startswith("d1"), general
    for fast in (tuple(bad), list(bad)):
        assert refusal(lambda: PHQuintic.hermite(ok, (3.0, 1.0), ok, fast), fast) == general, fast


@pytest.mark.parametrize("bad_row", [(nan, 0.0, 0.0), (0.0, 0.0, inf), (0.0, 0.0), (0.0, True, 0.0),
                                     (0.0, "x", 0.0), (1.0, 1.0, 1.0, 1.0)], ids=repr)
def test_a_bad_row_is_refused_as_the_general_path_refuses_it(bad_row):
    rows = [(0.0, 0.0, 0.0), (1.0, 2.0, 0.3), (5.0, 5.0, 1.0)]
    goals = [(10.0, 0.0, 0.0)] * 3
    bad = rows[:1] + [bad_row] + rows[2:]
    twin = SubList(bad)
    general = refusal(lambda: phfast.poses_batch(twin, goals), twin)
    assert general is not None and general[1].startswith("starts"), general
    for fast in (bad, tuple(bad), [list(r) for r in bad]):
        assert refusal(lambda: phfast.poses_batch(fast, goals), fast) == general, fast
    if all(isinstance(x, float) for x in bad_row) and len(bad_row) == 3:
        assert general[1].startswith("starts[1, ")  # the value is named


def test_empty_and_ragged_row_lists_take_the_general_path():
    for starts in ([], [()], [(0.0, 0.0, 0.0), (1.0, 1.0)]):
        twin = SubList(starts)
        goals = [(1.0, 1.0, 0.0)] * len(starts)
        general = refusal(lambda: phfast.poses_batch(twin, goals), twin)
        assert general is not None
        assert refusal(lambda: phfast.poses_batch(starts, goals), starts) == general


# --- sampled points ---------------------------------------------------------------------------
def de_casteljau(cp: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Independent evaluation: de Casteljau on the control points ``(6, 2)``."""
    q = np.broadcast_to(cp, t.shape + cp.shape).copy()
    for r in range(5, 0, -1):
        q[..., :r, :] = q[..., :r, :] + (q[..., 1:r + 1, :] - q[..., :r, :]) * t[..., None, None]
    return q[..., 0, :]


def random_batch(n: int, seed: int = 9):
    rng = np.random.default_rng(seed)
    S = np.c_[rng.uniform(-80, 80, (n, 2)), rng.uniform(0, 6.3, n)]
    G = np.c_[rng.uniform(-80, 80, (n, 2)), rng.uniform(0, 6.3, n)]
    return phfast.poses_batch(S, G)


@pytest.mark.parametrize("m", [1, 7, 255, 257, 40_000])
def test_sampled_points_equal_de_casteljau_and_the_single_curve_kernel(m):
    b = random_batch(40)
    ts = np.random.default_rng(m).random(m)
    ts[0] = 0.0
    ts[-1] = 1.0
    pts = b.point(ts)
    assert pts.shape == (40, m, 2) and pts.flags.c_contiguous
    cps = b.control_points
    for i in range(40):
        scale = np.abs(cps[i]).max()
        np.testing.assert_allclose(pts[i], de_casteljau(cps[i], ts), rtol=0, atol=2e-14 * scale)
        single = b[i].point(ts)
        assert single.tobytes() == pts[i].tobytes()
        for j in (0, m // 2, m - 1):
            assert b[i].point(float(ts[j])).tobytes() == pts[i, j].tobytes()
            np.testing.assert_allclose(b[i].derivative(float(ts[j]), 0), pts[i, j], rtol=0, atol=2e-14 * scale)
    # the ends are the end control points exactly
    assert m == 1 or np.array_equal(pts[:, 0], cps[:, 0]) and np.array_equal(pts[:, -1], cps[:, 5])


def test_a_long_single_curve_is_split_across_chunks_without_a_seam():
    c = random_batch(1)[0]
    m = (1 << 20) + 12_345  # more than one chunk of the binding and many rayon tasks
    ts = np.linspace(0.0, 1.0, m)
    pts = c.point(ts)
    idx = np.r_[0:5, (1 << 20) - 3:(1 << 20) + 3, m - 5:m]
    np.testing.assert_allclose(pts[idx], de_casteljau(c.control_points, ts[idx]), rtol=0,
                               atol=2e-14 * np.abs(c.control_points).max())
    sub = ts[idx]
    assert c.point(sub).tobytes() == pts[idx].tobytes()
    assert c.sample(m, "param")[idx].tobytes() == c.point(np.arange(m)[idx] / (m - 1)).tobytes()


def test_any_array_layout_and_shape_gives_the_same_points():
    c = random_batch(1)[0]
    t = np.random.default_rng(4).random((3, 5, 4))
    ref = c.point(np.ascontiguousarray(t))
    assert ref.shape == (3, 5, 4, 2)
    for view in (np.asfortranarray(t), t.transpose(1, 0, 2).copy().transpose(1, 0, 2), t.tolist()):
        assert c.point(view).tobytes() == ref.tobytes()
    strided = np.repeat(t.ravel(), 3)[::3]
    assert c.point(strided).tobytes() == ref.reshape(-1, 2).tobytes()
    assert c.point(np.array([], dtype=float)).shape == (0, 2)
    assert c.point(np.zeros((2, 0))).shape == (2, 0, 2)


def test_path_sampling_equals_its_pointwise_evaluation():
    path = PHPath.through_poses([(0, 0, 0), (10, 5, 1), (20, 0, 0), (30, 3, 0.5)])
    n = 5_001
    pts = path.sample(n)
    s = path.length * np.arange(n) / (n - 1)
    assert pts.tobytes() == path.point_at_length(s).tobytes()
    for j in (0, 1234, n - 1):
        assert path.point_at_length(float(s[j])).tobytes() == pts[j].tobytes()
        seg, t = path.locate(float(min(s[j], path.length)))
        np.testing.assert_allclose(pts[j], de_casteljau(path[seg].control_points, np.array(t)), atol=1e-12)
    k = path.curvature_at_length(s[::7].reshape(-1, 1))
    assert k.shape == (len(s[::7]), 1)
    assert [path.curvature_at_length(float(x)) for x in s[::7][:50]] == k[:50, 0].tolist()


def test_sampling_is_bitwise_equal_with_1_and_2_threads():
    code = """
        import hashlib, numpy as np, phfast
        rng = np.random.default_rng(2)
        n = 3000
        S = np.c_[rng.uniform(-50, 50, (n, 2)), rng.uniform(0, 6.3, n)]
        G = np.c_[rng.uniform(-50, 50, (n, 2)), rng.uniform(0, 6.3, n)]
        b = phfast.poses_batch(S, G)
        h = hashlib.sha256()
        h.update(b.point(np.linspace(0, 1, 301)).tobytes())
        c = b[7]
        h.update(c.point(rng.random(300_001)).tobytes())
        h.update(c.sample(200_001).tobytes())
        h.update(c.sample(200_001, "param").tobytes())
        p = phfast.PHPath.through_poses([(0, 0, 0), (10, 5, 1), (20, 0, 0)])
        h.update(p.sample(100_001).tobytes())
        print(h.hexdigest())
    """
    digests = set()
    for threads in ("1", "2"):
        r = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                           env={**os.environ, "RAYON_NUM_THREADS": threads}, timeout=300)
        assert r.returncode == 0, r.stderr[-2000:]
        digests.add(r.stdout.strip())
    assert len(digests) == 1, digests


# --- sizes, the GIL and Ctrl-C -------------------------------------------------------------------
@pytest.mark.parametrize("call, argument", [
    (lambda c: c.point(np.broadcast_to(0.5, (2**29 + 1,))), "t"),  # 8 GiB + 16 B: a zero-stride view, no memory
    (lambda c: phfast.poses_batch([(0, 0, 0)] * 3, [(1, 1, 1)] * 3).point(np.broadcast_to(0.5, (2**28,))), "t"),
    (lambda c: PHPath([c]).point_at_length(np.broadcast_to(0.5, (2**29 + 1,))), "s"),
    (lambda c: PHPath([c]).curvature_at_length(np.broadcast_to(0.5, (2**30 + 1,))), "s"),
])
def test_huge_sampling_outputs_raise_memory_error_before_any_work(call, argument):
    c = PHQuintic.from_poses((0, 0, 0), (10, 5, 1))
    t0 = time.perf_counter()
    with pytest.raises(MemoryError, match=f"^{argument}: .*GiB"):
        call(c)
    assert time.perf_counter() - t0 < 0.5  # refused from the shape, before reading 2**29 values


def test_long_sampling_releases_the_gil():
    c = PHQuintic.from_poses((0, 0, 0), (10, 5, 1))
    ts = np.random.default_rng(0).random(8_000_000)
    ticks: list[float] = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    th = threading.Thread(target=count)
    th.start()
    time.sleep(0.01)
    t0 = time.perf_counter()
    c.point(ts)
    elapsed = time.perf_counter() - t0
    stop.set()
    th.join()
    during = [x for x in ticks if t0 <= x <= t0 + elapsed]
    assert len(during) >= 3, (len(during), elapsed)  # the other thread ran meanwhile


def test_ctrl_c_interrupts_a_long_sampling_call():
    code = """
        import time, numpy as np, phfast
        rng = np.random.default_rng(0)
        S = np.c_[rng.uniform(-50, 50, (400, 2)), rng.uniform(0, 6.3, 400)]
        b = phfast.poses_batch(S, S[::-1] + 1.0)
        ts = np.linspace(0, 1, 100_000)  # 4 * 10^7 points, 640 MB: many chunks
        print("ready", flush=True)
        try:
            while True:
                b.point(ts)
        except KeyboardInterrupt:
            print("interrupted", time.perf_counter(), flush=True)
    """
    p = subprocess.Popen([sys.executable, "-c", textwrap.dedent(code)], stdout=subprocess.PIPE, text=True)
    assert p.stdout is not None
    assert p.stdout.readline().strip() == "ready"
    time.sleep(1.0)
    sent = time.perf_counter()
    p.send_signal(signal.SIGINT)
    line = p.stdout.readline().split()
    p.wait(timeout=60)
    assert line and line[0] == "interrupted"
    assert float(line[1]) - sent < 0.5, f"Ctrl-C took {float(line[1]) - sent:.3f} s"


def test_sampled_arrays_are_fresh_writable_float64():
    c = PHQuintic.from_poses((0, 0, 0), (10, 5, 1))
    for a in (c.point(np.linspace(0, 1, 5)), c.point(0.5), c.sample(9), random_batch(3).point([0.0, 0.5]),
              PHPath([c]).sample(4), PHPath([c]).point_at_length([0.0, 1.0])):
        assert a.dtype == np.float64 and a.flags.c_contiguous and a.flags.writeable and a.flags.owndata
        assert np.all(np.isfinite(a))
    h = hashlib.sha256(c.point(np.linspace(0, 1, 9)).tobytes()).hexdigest()
    assert h == hashlib.sha256(c.point(np.linspace(0, 1, 9)).tobytes()).hexdigest()
