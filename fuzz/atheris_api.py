#!/usr/bin/env python3
"""atheris fuzz target over phfast's public Python API.

Each input draws one callable from ``OPS`` (constructors, queries, batch
functions, ``plan``...) and its arguments from the fuzz data: mostly
well-typed values (so calls get past validation) and, one time in eight per
argument, a hostile one (NaN, inf, huge or tiny floats, str, None, bytes,
nested lists, numpy arrays of odd shapes and dtypes, huge ints).

A crash is:
- any exception other than ValueError, TypeError, MemoryError or
  phfast.errors.PhFastError (BaseException subclasses such as
  pyo3_runtime.PanicException included);
- NaN in a numeric result (also in the metrics of a returned curve, path or
  result object) when every float of the input was finite;
- a curve from ``PHQuintic.from_poses`` / ``PHPath.through_poses`` that does
  not end at its goal (within 1e-6 of the positions' scale).

Sizes the fuzzer can ask for (sample counts, batch rows, polygon vertices)
are capped at MAX_SIZE = 10**5: huge-size handling is tested elsewhere.

Run:   python fuzz/atheris_api.py -max_total_time=60 [corpus_dir]
Replay: python fuzz/atheris_api.py crash-file   (prints the call as a Python expression)
With PHFAST_FUZZ_KEEP_GOING=1 a crash is printed (once per kind) and the run
goes on; the kinds are summarised at exit.
"""

from __future__ import annotations

import atexit
import math
import os
import re
import sys

import atheris
import numpy as np

with atheris.instrument_imports(include=["phfast"]):
    import phfast
    import phfast.errors

ALLOWED = (ValueError, TypeError, MemoryError, phfast.errors.PhFastError)
MAX_SIZE = 10**5
KEEP_GOING = os.environ.get("PHFAST_FUZZ_KEEP_GOING") == "1"

SPECIAL = [
    0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 5e-324, -5e-324, 2.2250738585072014e-308, 1e-300, 1e-200, 1e-162,
    1e-154, 1e-100, 1e-20, 1e-12, 1e-9, 1e9, 1e12, 1e20, 1e50, 1e100, 1e154, 1.5e154, 1e200, 1e300, 1e308,
    sys.float_info.max, -sys.float_info.max, math.inf, -math.inf, math.nan, math.pi, -math.pi, 2 * math.pi,
]


class FuzzCrash(Exception):
    """An invariant of the API was violated (reported by atheris as a crash)."""


class V:
    """A generated value with the Python expression that rebuilds it."""

    __slots__ = ("value", "src")

    def __init__(self, value: object, src: str) -> None:
        self.value = value
        self.src = src


def fr(x: float) -> str:
    if math.isnan(x):
        return 'float("nan")'
    if math.isinf(x):
        return 'float("inf")' if x > 0 else '-float("inf")'
    return repr(x)


class Gen:
    """Draws typed and hostile values from the fuzz data."""

    def __init__(self, data: bytes) -> None:
        self.fdp = atheris.FuzzedDataProvider(data)

    def int_in(self, lo: int, hi: int) -> int:
        return self.fdp.ConsumeIntInRange(lo, hi)

    def pick(self, seq):
        return seq[self.int_in(0, len(seq) - 1)]

    def hostile(self) -> bool:
        return self.int_in(0, 7) == 0

    # ---- scalars -------------------------------------------------------
    def float_raw(self) -> float:
        tag = self.int_in(0, 15)
        if tag == 0:
            return self.fdp.ConsumeFloat()
        if tag in (1, 2):
            return self.pick(SPECIAL)
        if tag == 3:
            return float(self.int_in(-32768, 32767)) * 10.0 ** self.int_in(-320, 308)
        if tag in (4, 5):
            return self.int_in(-(2**31), 2**31 - 1) / 4096.0
        return self.int_in(-2048, 2047) / 16.0

    def real(self) -> V:
        if self.hostile():
            return self.any()
        x = self.float_raw()
        return V(x, fr(x))

    def positive(self) -> V:
        if self.hostile():
            return self.any()
        x = abs(self.float_raw()) or 1.0
        return V(x, fr(x))

    def param(self) -> V:
        if self.hostile():
            return self.any()
        tag = self.int_in(0, 7)
        if tag == 0:
            x = self.pick([0.0, 1.0, 0.5, 5e-324, 1e-300, 1e-16, 1 - 1e-16])
        elif tag == 1:
            x = 2.0 ** -self.int_in(1, 1074)
        else:
            x = self.int_in(0, 65535) / 65535
        return V(x, fr(x))

    def size(self) -> V:
        if self.hostile():
            return self.any()
        n = self.int_in(0, 64) if self.int_in(0, 15) else self.int_in(0, MAX_SIZE)
        return V(n, repr(n))

    def int_any(self) -> V:
        tag = self.int_in(0, 5)
        if tag == 0:
            n = self.pick([2**31, 2**63, 2**64, 2**70, -(2**63) - 1, 10**30])
        elif tag == 1:
            n = self.int_in(-(2**40), 2**40)
        else:
            n = self.int_in(-3, 10)
        return V(n, repr(n))

    def select(self) -> V:
        if self.hostile():
            return self.any()
        tag = self.int_in(0, 5)
        if tag == 0:
            return V(None, "None")
        if tag <= 2:
            s = self.pick(["rotation", "energy"])
            return V(s, repr(s))
        if tag == 3:
            return self.int_any()
        n = self.int_in(0, 3)
        return V(n, repr(n))

    # ---- hostile values --------------------------------------------------
    def any(self, depth: int = 0) -> V:
        tag = self.int_in(0, 15)
        if tag == 0:
            return V(None, "None")
        if tag == 1:
            s = self.fdp.ConsumeUnicodeNoSurrogates(self.int_in(0, 8))
            return V(s, repr(s))
        if tag == 2:
            b = self.fdp.ConsumeBytes(self.int_in(0, 8))
            return V(b, repr(b))
        if tag == 3:
            b = bool(self.int_in(0, 1))
            return V(b, repr(b))
        if tag == 4:
            return self.int_any()
        if tag in (5, 6, 7):
            x = self.float_raw()
            return V(x, fr(x))
        if tag == 8:
            x, y = self.float_raw(), self.float_raw()
            return V(complex(x, y), f"complex({fr(x)}, {fr(y)})")
        if tag == 9 and depth < 2:
            items = [self.any(depth + 1) for _ in range(self.int_in(0, 4))]
            return V([i.value for i in items], "[" + ", ".join(i.src for i in items) + "]")
        if tag == 10 and depth < 2:
            items = [self.any(depth + 1) for _ in range(self.int_in(0, 4))]
            return V(tuple(i.value for i in items), "(" + "".join(i.src + ", " for i in items) + ")")
        if tag == 11:
            return self.array()
        if tag == 12:
            return V({}, "{}")
        if tag == 13:
            return self.pose(hostile=False)
        if tag == 14:
            return self.curve(hostile=False)
        return self.obstacle(hostile=False)

    def array(self) -> V:
        dtype = self.pick(["float64", "float32", "int64", "complex128", "bool", "object", "uint8"])
        shape = self.pick([(), (0,), (2,), (3,), (1, 2), (2, 2), (3, 3), (0, 2), (4, 2), (2, 3), (1, 1, 2), (7,)])
        n = int(np.prod(shape)) if shape else 1
        vals = [self.float_raw() for _ in range(n)]
        with np.errstate(all="ignore"):
            try:
                arr = np.array(vals, dtype=dtype).reshape(shape)
            except (ValueError, OverflowError, TypeError):
                arr = np.array(vals, dtype="float64").reshape(shape)
                dtype = "float64"
        src = f"np.array([{', '.join(fr(v) for v in vals)}], dtype={dtype!r}).reshape({shape!r})"
        return V(arr, src)

    # ---- phfast values ---------------------------------------------------
    def point(self) -> V:
        if self.hostile():
            return self.any()
        x, y = self.real(), self.real()
        form = self.int_in(0, 3)
        if form == 0:
            return V((x.value, y.value), f"({x.src}, {y.src})")
        if form == 1:
            return V([x.value, y.value], f"[{x.src}, {y.src}]")
        if form == 2 and all(isinstance(v.value, float) for v in (x, y)):
            return V(np.array([x.value, y.value]), f"np.array([{x.src}, {y.src}])")
        if all(isinstance(v.value, float) for v in (x, y)):
            return V(complex(x.value, y.value), f"complex({x.src}, {y.src})")
        return V((x.value, y.value), f"({x.src}, {y.src})")

    def pose(self, hostile: bool = True) -> V:
        if hostile and self.hostile():
            return self.any()
        x, y, h = self.float_raw(), self.float_raw(), self.float_raw()
        if self.int_in(0, 1):
            return V((x, y, h), f"({fr(x)}, {fr(y)}, {fr(h)})")
        try:
            return V(phfast.Pose(x, y, h), f"phfast.Pose({fr(x)}, {fr(y)}, {fr(h)})")
        except ALLOWED:
            return V((x, y, h), f"({fr(x)}, {fr(y)}, {fr(h)})")

    def curve(self, hostile: bool = True) -> V:
        if hostile and self.hostile():
            return self.any()
        for _ in range(4):
            a, b = self.pose(hostile=False), self.pose(hostile=False)
            try:
                return V(phfast.PHQuintic.from_poses(a.value, b.value), f"phfast.PHQuintic.from_poses({a.src}, {b.src})")
            except ALLOWED:
                continue
        return V(phfast.PHQuintic.from_poses((0, 0, 0), (1, 1, 0)), "phfast.PHQuintic.from_poses((0, 0, 0), (1, 1, 0))")

    def path(self, hostile: bool = True, curve_ok: bool = True) -> V:
        """A PHPath (or, when ``curve_ok``, sometimes a PHQuintic)."""
        if hostile and self.hostile():
            return self.any()
        if curve_ok and self.int_in(0, 2) == 0:
            return self.curve(hostile=False)
        for _ in range(4):
            poses = [self.pose(hostile=False) for _ in range(self.int_in(2, 4))]
            src = "[" + ", ".join(p.src for p in poses) + "]"
            try:
                return V(phfast.PHPath.through_poses([p.value for p in poses]), f"phfast.PHPath.through_poses({src})")
            except ALLOWED:
                continue
        return V(phfast.PHPath.through_poses([(0, 0, 0), (1, 1, 0)]), "phfast.PHPath.through_poses([(0, 0, 0), (1, 1, 0)])")

    def vertices(self) -> V:
        n = self.int_in(0, 8) if self.int_in(0, 31) else self.int_in(0, 1000)
        pts = [(self.float_raw(), self.float_raw()) for _ in range(n)]
        return V(tuple(pts), "(" + "".join(f"({fr(x)}, {fr(y)}), " for x, y in pts) + ")")

    def obstacle(self, hostile: bool = True) -> V:
        if hostile and self.hostile():
            return self.any()
        for _ in range(4):
            kind = self.int_in(0, 2)
            try:
                if kind == 0:
                    c, r = self.point(), self.positive()
                    return V(phfast.Circle(c.value, r.value), f"phfast.Circle({c.src}, {r.src})")
                if kind == 1:
                    c, w, h, a = self.point(), self.positive(), self.positive(), self.real()
                    return V(phfast.Rectangle(c.value, w.value, h.value, a.value), f"phfast.Rectangle({c.src}, {w.src}, {h.src}, {a.src})")
                vs = self.vertices()
                return V(phfast.Polygon(vs.value), f"phfast.Polygon({vs.src})")
            except ALLOWED:
                continue
        return V(phfast.Circle((0.0, 0.0), 1.0), "phfast.Circle((0.0, 0.0), 1.0)")

    def obstacles(self) -> V:
        if self.hostile():
            return self.any()
        obs = [self.obstacle() for _ in range(self.int_in(0, 3))]
        return V([o.value for o in obs], "[" + ", ".join(o.src for o in obs) + "]")

    def params(self) -> V:
        """A float or an array of parameters (up to MAX_SIZE)."""
        if self.int_in(0, 1):
            return self.param()
        n = self.size().value
        if type(n) is not int or n < 0:
            n = 3
        n = min(n, MAX_SIZE)
        vals = [self.param().value for _ in range(min(n, 8))]
        vals = [v if isinstance(v, float) else 0.5 for v in vals]
        arr = np.resize(np.array(vals or [0.5], dtype=float), n)
        return V(arr, f"np.resize(np.array([{', '.join(fr(v) for v in (vals or [0.5]))}], dtype=float), {n})")

    def pose_array(self) -> V:
        if self.hostile():
            return self.any()
        n = self.size().value
        if type(n) is not int or n < 0:
            n = 1
        n = min(n, MAX_SIZE)
        vals = [self.float_raw() for _ in range(min(3 * n, 24))] or [0.0]
        arr = np.resize(np.array(vals, dtype=float), (n, 3))
        return V(arr, f"np.resize(np.array([{', '.join(fr(v) for v in vals)}]), ({n}, 3))")


def kw(**pairs: V) -> dict:
    return pairs


def O(fn, *args: V, **kwargs: V):
    return fn, list(args), kwargs


# (name, builder) pairs: builder(g) -> (callable, [V args], {name: V}).
OPS = [
    ("Pose", lambda g: O(phfast.Pose, g.real(), g.real(), g.real())),
    ("Pose.from_degrees", lambda g: O(phfast.Pose.from_degrees, g.real(), g.real(), g.real())),
    ("Pose.distance_to", lambda g: O(lambda p, q: phfast.Pose(*p).distance_to(q), g.pose(), g.pose())),
    ("PHQuintic", lambda g: O(phfast.PHQuintic, g.point(), V(None, "None") if g.hostile() else g.w())),
    ("PHQuintic.from_poses", lambda g: O(phfast.PHQuintic.from_poses, g.pose(), g.pose(), **opt(g, k0=g.positive, k1=g.positive, select=g.select))),
    ("PHQuintic.hermite", lambda g: O(phfast.PHQuintic.hermite, g.point(), g.point(), g.point(), g.point(), **opt(g, select=g.select))),
    ("PHQuintic.hermite_all", lambda g: O(phfast.PHQuintic.hermite_all, g.point(), g.point(), g.point(), g.point())),
    ("PHPath.through_poses", lambda g: O(phfast.PHPath.through_poses, g.pose_list(), **opt(g, k=g.positive))),
    ("PHPath", lambda g: O(phfast.PHPath, g.curve_list())),
    ("Circle", lambda g: O(phfast.Circle, g.point(), g.real())),
    ("Rectangle", lambda g: O(phfast.Rectangle, g.point(), g.real(), g.real(), **opt(g, angle=g.real, rounding=g.real))),
    ("Polygon", lambda g: O(phfast.Polygon, g.any() if g.hostile() else g.vertices(), **opt(g, rounding=g.real))),
    ("obstacle.distance_to", lambda g: O(lambda o, p: o.distance_to(p), g.obstacle(hostile=False), g.point())),
    ("obstacle.contains", lambda g: O(lambda o, p: o.contains(p), g.obstacle(hostile=False), g.point())),
    ("obstacle.inflated", lambda g: O(lambda o, d: o.inflated(d), g.obstacle(hostile=False), g.real())),
    ("obstacle.enclosing_circle", lambda g: O(lambda o: o.enclosing_circle(), g.obstacle(hostile=False))),
    ("curve.point", lambda g: O(lambda c, t: c.point(t), g.curve(hostile=False), g.params())),
    ("curve.derivative", lambda g: O(lambda c, t, k: c.derivative(t, k), g.curve(hostile=False), g.params(), g.int_any())),
    ("curve.tangent", lambda g: O(lambda c, t: c.tangent(t), g.curve(hostile=False), g.params())),
    ("curve.normal", lambda g: O(lambda c, t: c.normal(t), g.curve(hostile=False), g.params())),
    ("curve.curvature", lambda g: O(lambda c, t: c.curvature(t), g.curve(hostile=False), g.params())),
    ("curve.speed", lambda g: O(lambda c, t: c.speed(t), g.curve(hostile=False), g.params())),
    ("curve.arc_length", lambda g: O(lambda c, t: c.arc_length(t), g.curve(hostile=False), g.params())),
    ("curve.param_at_length", lambda g: O(lambda c, s: c.param_at_length(s), g.curve(hostile=False), g.real())),
    ("curve.sample", lambda g: O(lambda c, n, u: c.sample(n, u), g.curve(hostile=False), g.size(), g.uniform())),
    ("curve.sub_curve", lambda g: O(lambda c, a, b: c.sub_curve(a, b), g.curve(hostile=False), g.param(), g.param())),
    ("curve.reversed", lambda g: O(lambda c: c.reversed(), g.curve(hostile=False))),
    ("curve.offset", lambda g: O(lambda c, d, t: c.offset(d).point(t), g.curve(hostile=False), g.real(), g.params())),
    ("curve.clearance", lambda g: O(lambda c, o: c.clearance(o), g.curve(hostile=False), g.obstacle())),
    ("curve.first_contact", lambda g: O(lambda c, o, m: c.first_contact(o, m), g.curve(hostile=False), g.obstacle(), g.real())),
    ("path.point_at_length", lambda g: O(lambda p, s: p.point_at_length(s), g.path(hostile=False, curve_ok=False), g.real())),
    ("path.curvature_at_length", lambda g: O(lambda p, s: p.curvature_at_length(s), g.path(hostile=False, curve_ok=False), g.real())),
    ("path.locate", lambda g: O(lambda p, s: p.locate(s), g.path(hostile=False, curve_ok=False), g.real())),
    ("path.sample", lambda g: O(lambda p, n: p.sample(n), g.path(hostile=False, curve_ok=False), g.size())),
    ("path.sub_path", lambda g: O(lambda p, a, b: p.sub_path(a, b), g.path(hostile=False, curve_ok=False), g.real(), g.real())),
    ("path.min_clearance", lambda g: O(lambda p, o: p.min_clearance(o), g.path(hostile=False, curve_ok=False), g.obstacles())),
    ("path.first_contact", lambda g: O(lambda p, o, m: p.first_contact(o, m), g.path(hostile=False, curve_ok=False), g.obstacle(), g.real())),
    ("hermite_batch", lambda g: O(phfast.hermite_batch, *g.point_arrays(4), **opt(g, select=g.select))),
    ("poses_batch", lambda g: O(phfast.poses_batch, g.pose_array(), g.pose_array(), **opt(g, k0=g.positive, k1=g.positive, select=g.select))),
    ("batch.point", lambda g: O(lambda s, goal, t: phfast.poses_batch(s, goal).point(t), g.pose_array(), g.pose_array(), g.params())),
    ("min_clearance", lambda g: O(phfast.min_clearance, g.curve_list(), g.obstacles(), **opt(g, cutoff=g.real))),
    ("clearance_matrix", lambda g: O(phfast.clearance_matrix, g.curve_list(), g.obstacles(), **opt(g, cutoff=g.real))),
    ("path_distance", lambda g: O(phfast.path_distance, g.path(), g.path(), **opt(g, tol=g.positive))),
    ("timed_separation", lambda g: O(phfast.timed_separation, g.path(), g.positive(), g.path(), g.positive(), **opt(g, s0_a=g.real, s0_b=g.real, tol=g.positive))),
    ("separation_matrix", lambda g: O(phfast.separation_matrix, g.path_list(), g.speeds(), **opt(g, tol=g.positive, cutoff=g.real))),
    ("moving_clearance", lambda g: O(moving, g.path(), g.positive(), g.obstacle(), g.point(), **opt(g, s0=g.real, tol=g.positive))),
    ("plan", lambda g: O(phfast.plan, g.pose(), g.pose(), g.obstacles(), **opt(g, kappa_max=g.positive, d_safe=g.real, method=g.method))),
    ("check_path", lambda g: O(phfast.check_path, g.path(), g.obstacles(), g.positive(), g.real())),
    ("classify", lambda g: O(phfast.classify, g.pose(), g.pose())),
    ("intermediate_heading", lambda g: O(phfast.intermediate_heading, g.pose(), g.pose())),
]


def moving(path, speed, obstacle, velocity, s0=0.0, tol=None):
    return phfast.moving_clearance(path, speed, phfast.MovingObstacle(obstacle, velocity=velocity), s0, tol)


def opt(g: Gen, **makers) -> dict:
    """Each keyword argument is passed or left out, by the fuzz data."""
    return {k: m() for k, m in makers.items() if g.int_in(0, 1)}


def _w(self: Gen) -> V:
    ws = [(self.float_raw(), self.float_raw()) for _ in range(3)]
    form = self.int_in(0, 2)
    if form == 0:
        return V([complex(a, b) for a, b in ws], "[" + ", ".join(f"complex({fr(a)}, {fr(b)})" for a, b in ws) + "]")
    if form == 1:
        return V(np.array([complex(a, b) for a, b in ws]), "np.array([" + ", ".join(f"complex({fr(a)}, {fr(b)})" for a, b in ws) + "])")
    return V([(a, b) for a, b in ws], "[" + ", ".join(f"({fr(a)}, {fr(b)})" for a, b in ws) + "]")


def _uniform(self: Gen) -> V:
    if self.hostile():
        return self.any()
    u = self.pick(["arc", "param"])
    return V(u, repr(u))


def _method(self: Gen) -> V:
    if self.hostile():
        return self.any()
    m = self.pick(["auto", "direct", "waypoint", "direct", "curvature"])
    return V(m, repr(m))


def _pose_list(self: Gen) -> V:
    if self.hostile():
        return self.any()
    ps = [self.pose() for _ in range(self.int_in(0, 5))]
    return V([p.value for p in ps], "[" + ", ".join(p.src for p in ps) + "]")


def _curve_list(self: Gen) -> V:
    if self.hostile():
        return self.any()
    cs = [self.curve() for _ in range(self.int_in(0, 4))]
    return V([c.value for c in cs], "[" + ", ".join(c.src for c in cs) + "]")


def _path_list(self: Gen) -> V:
    if self.hostile():
        return self.any()
    ps = [self.path() for _ in range(self.int_in(0, 4))]
    return V([p.value for p in ps], "[" + ", ".join(p.src for p in ps) + "]")


def _speeds(self: Gen) -> V:
    if self.hostile():
        return self.any()
    vals = [self.float_raw() for _ in range(self.int_in(0, 4))]
    return V(np.array(vals, dtype=float), f"np.array([{', '.join(fr(v) for v in vals)}], dtype=float)")


def _point_arrays(self: Gen, k: int) -> list[V]:
    n = self.size().value
    if type(n) is not int or n < 0:
        n = 1
    n = min(n, MAX_SIZE)
    out = []
    for _ in range(k):
        if self.hostile():
            out.append(self.any())
            continue
        vals = [self.float_raw() for _ in range(min(2 * n, 16))] or [0.0]
        out.append(V(np.resize(np.array(vals), (n, 2)), f"np.resize(np.array([{', '.join(fr(v) for v in vals)}]), ({n}, 2))"))
    return out


Gen.w = _w
Gen.uniform = _uniform
Gen.method = _method
Gen.pose_list = _pose_list
Gen.curve_list = _curve_list
Gen.path_list = _path_list
Gen.speeds = _speeds
Gen.point_arrays = _point_arrays


def expr(name: str, a: list[str], k: dict[str, str]) -> str:
    """The call as a Python expression (with ``import numpy as np, phfast``)."""
    def join(items: list[str]) -> str:
        return ", ".join(items + [f"{key}={val}" for key, val in k.items()])

    head, _, method = name.partition(".")
    if name == "Pose.distance_to":
        return f"phfast.Pose(*{a[0]}).distance_to({a[1]})"
    if name == "curve.offset":
        return f"{a[0]}.offset({a[1]}).point({a[2]})"
    if name == "batch.point":
        return f"phfast.poses_batch({a[0]}, {a[1]}).point({a[2]})"
    if name == "moving_clearance":
        return f"phfast.moving_clearance({a[0]}, {a[1]}, phfast.MovingObstacle({a[2]}, velocity={a[3]}), {join([])})"
    if head in ("curve", "path", "obstacle"):
        return f"{a[0]}.{method}({join(a[1:])})"
    return f"phfast.{name}({join(a)})"


# ---- invariant checks ------------------------------------------------------

def all_finite(x: object, depth: int = 0) -> bool:
    """True when every float inside ``x`` (an argument) is finite."""
    if depth > 4:
        return True
    if isinstance(x, float):
        return math.isfinite(x)
    if isinstance(x, complex):
        return math.isfinite(x.real) and math.isfinite(x.imag)
    if isinstance(x, np.ndarray):
        if x.dtype.kind in "fc":
            return bool(np.isfinite(x).all())
        if x.dtype.kind == "O":
            return all(all_finite(v, depth + 1) for v in x.flat[:64])
        return True
    if isinstance(x, np.floating):
        return bool(np.isfinite(x))
    if isinstance(x, (list, tuple)):
        return all(all_finite(v, depth + 1) for v in x[:64])
    if isinstance(x, dict):
        return all(all_finite(v, depth + 1) for v in x.values())
    return True


CURVE_PROPS = ("length", "p0", "w", "control_points", "max_curvature", "max_curvature_param", "bending_energy",
               "rotation_index", "total_turning")
PATH_PROPS = ("length", "bending_energy", "max_curvature", "join_defects", "breakpoints")
BATCH_PROPS = ("length", "max_curvature", "bending_energy", "rotation_index", "control_points")
RESULT_ATTRS = ("distance", "t", "point", "s", "s_a", "s_b", "point_a", "point_b", "time", "weights", "points",
                "x", "y", "heading", "length", "min_clearance", "max_curvature", "bending_energy")


def find_nan(x: object, where: str, depth: int = 0) -> str | None:
    """Path to a NaN inside a result, or None."""
    if depth > 4 or x is None:
        return None
    if isinstance(x, (bool, int, str)):
        return None
    if isinstance(x, float):
        return where if math.isnan(x) else None
    if isinstance(x, complex):
        return where if (math.isnan(x.real) or math.isnan(x.imag)) else None
    if isinstance(x, np.ndarray):
        if x.dtype.kind in "fc" and np.isnan(x).any():
            return f"{where}[{np.argwhere(np.isnan(x))[0].tolist()}]"
        return None
    if isinstance(x, (list, tuple)):
        for i, v in enumerate(x[:16]):
            r = find_nan(v, f"{where}[{i}]", depth + 1)
            if r:
                return r
        return None
    props: tuple[str, ...]
    if isinstance(x, phfast.PlanResult):
        # Without a path the metrics are NaN by design.
        return find_nan(x.path, f"{where}.path", depth + 1) if x.path is not None else None
    if isinstance(x, phfast.PHQuintic):
        props = CURVE_PROPS
    elif isinstance(x, phfast.PHPath):
        props = PATH_PROPS
    elif isinstance(x, phfast.QuinticBatch):
        props = BATCH_PROPS if len(x) <= 4096 else ()
    else:
        props = RESULT_ATTRS
    for p in props:
        try:
            v = getattr(x, p)
        except AttributeError:
            continue
        r = find_nan(v, f"{where}.{p}", depth + 1)
        if r:
            return r
    return None


def pose_xy(p: object) -> tuple[float, float] | None:
    if isinstance(p, phfast.Pose):
        return (p.x, p.y)
    try:
        return (float(p[0]), float(p[1]))  # type: ignore[index]
    except Exception:
        return None


def check_ends(name: str, args: list, result: object) -> str | None:
    """from_poses / through_poses: the curve must end at its goal."""
    if name == "PHQuintic.from_poses":
        pts = [pose_xy(args[0]), pose_xy(args[1])]
    elif name == "PHPath.through_poses":
        pts = [pose_xy(p) for p in args[0]]
    else:
        return None
    if len(pts) < 2 or any(p is None for p in pts):
        return None
    start, goal = pts[0], pts[-1]
    end = result.end  # type: ignore[attr-defined]
    # The positions' scale: a path through a far way-point comes back with its round-off.
    scale = max([math.hypot(*p) for p in pts] + [math.hypot(goal[0] - start[0], goal[1] - start[1])])
    err = math.hypot(end.x - goal[0], end.y - goal[1])
    if not err <= 1e-6 * scale:
        return f"ends at ({end.x!r}, {end.y!r}), not the goal {goal!r} (error {err:.3e}, scale {scale:.3e})"
    return None


# ---- the target ---------------------------------------------------------------

SEEN: dict[str, int] = {}


def signature(name: str, kind: str, msg: str) -> str:
    return f"{name}: {kind}: " + re.sub(r"[-+]?\d[\d.e+-]*", "#", msg)[:120]


def report(name: str, kind: str, msg: str, call: str) -> None:
    text = f"{kind} in {name}: {msg}\n  repro: {call}"
    if not KEEP_GOING:
        raise FuzzCrash(text)
    sig = signature(name, kind, msg)
    SEEN[sig] = SEEN.get(sig, 0) + 1
    if SEEN[sig] == 1:
        print(f"\n=== CRASH {text}", file=sys.stderr, flush=True)


def _summary() -> None:
    if KEEP_GOING and SEEN:
        print(f"\n=== {len(SEEN)} crash kind(s):", file=sys.stderr)
        for sig, n in sorted(SEEN.items()):
            print(f"  {n:7d}  {sig}", file=sys.stderr)


atexit.register(_summary)


def TestOneInput(data: bytes) -> None:
    g = Gen(data)
    name, build = OPS[g.int_in(0, len(OPS) - 1)]
    fn, args, kwargs = build(g)
    values = [a.value for a in args]
    kvalues = {k: v.value for k, v in kwargs.items()}
    call = expr(name, [a.src for a in args], {k: v.src for k, v in kwargs.items()})
    finite_in = all_finite(values) and all_finite(kvalues)
    try:
        with np.errstate(all="ignore"):
            result = fn(*values, **kvalues)
    except ALLOWED:
        return
    except BaseException as e:  # noqa: BLE001 - PanicException is a BaseException
        if isinstance(e, KeyboardInterrupt):
            raise
        report(name, type(e).__name__, str(e)[:300], call)
        return
    try:
        nan = find_nan(result, "result") if finite_in else None
        ends = check_ends(name, values, result) if finite_in else None
    except ALLOWED:
        return
    except BaseException as e:  # noqa: BLE001
        if isinstance(e, KeyboardInterrupt):
            raise
        report(name, type(e).__name__ + " (reading the result)", str(e)[:300], call)
        return
    if nan:
        report(name, "NaN from finite input", nan, call)
    if ends:
        report(name, "wrong end point", ends, call)


def main() -> None:
    atheris.Setup(sys.argv, TestOneInput)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
