"""Shared fixtures, hypothesis strategies and INDEPENDENT reference numerics.

Everything in the ``ref_*`` helpers below is computed here, from first
principles (Farouki & Neff's construction of the control points from the
generator ``w``, Bernstein/de Casteljau evaluation, forward differences for
derivatives, mpmath quadrature), never by calling phfast's own evaluation
routines. Tests compare phfast against these helpers.

Tests import the helpers with ``from conftest import ...`` (the tests
directory has no ``__init__.py``, so pytest puts it on ``sys.path``).
"""

from __future__ import annotations

import math
import os
from math import comb

import mpmath as mp
import numpy as np
import pytest
from hypothesis import HealthCheck, assume, settings
from hypothesis import strategies as st

import phfast

# ---------------------------------------------------------------------------
# Hypothesis profiles: no deadline (first calls build caches, mpmath is slow)
# and a moderate number of examples so the whole suite runs in well under 60 s.
# ---------------------------------------------------------------------------
settings.register_profile(
    "phfast",
    deadline=None,
    max_examples=40,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
    print_blob=True,
)
settings.register_profile(
    "thorough",
    deadline=None,
    max_examples=1000,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
    print_blob=True,
)
settings.load_profile(os.environ.get("PHFAST_HYPOTHESIS_PROFILE", "phfast"))

TAU = 2.0 * math.pi

# The published reference case (Farouki & Dong, ACM TOMS 41(4) 2015,
# Algorithm 952, sample data).
REF_P0 = (0.8, 1.4)
REF_P5 = (4.2, 3.6)
REF_D0 = (8.0, -3.0)
REF_D1 = (8.0, -3.0)
REF_P2 = (2.837719, 2.514034)
REF_P3 = (2.162281, 2.485966)
REF_LENGTH = 4.824164019
REF_ENERGY = 2.825698544


# ---------------------------------------------------------------------------
# Independent reference implementation
# ---------------------------------------------------------------------------
def ref_control_points(p0, w) -> np.ndarray:
    """Control points (complex, (6,)) from p0 and the generator w
    (Farouki & Neff 1995), written out independently of phfast."""
    p0 = complex(p0[0], p0[1]) if not isinstance(p0, complex) else p0
    w0, w1, w2 = (complex(z) for z in w)
    p = [p0]
    p.append(p[-1] + w0 * w0 / 5)
    p.append(p[-1] + w0 * w1 / 5)
    p.append(p[-1] + (2 * w1 * w1 + w0 * w2) / 15)
    p.append(p[-1] + w1 * w2 / 5)
    p.append(p[-1] + w2 * w2 / 5)
    return np.array(p, dtype=complex)


def ref_cps_of(c: phfast.PHQuintic) -> np.ndarray:
    """Independent complex control points of a phfast curve (from c.p0, c.w)."""
    return ref_control_points(c.p0, c.w)


def _forward_differences(cps: np.ndarray, k: int) -> np.ndarray:
    d = np.asarray(cps, dtype=complex)
    for _ in range(k):
        d = d[1:] - d[:-1]
    return d


def ref_bezier(cps: np.ndarray, t) -> np.ndarray:
    """Bezier curve value by the explicit Bernstein sum (complex, t's shape)."""
    t = np.asarray(t, dtype=float)
    n = len(cps) - 1
    out = np.zeros(t.shape, dtype=complex)
    for i in range(n + 1):
        out = out + cps[i] * comb(n, i) * t**i * (1 - t) ** (n - i)
    return out


def ref_derivative(cps: np.ndarray, t, k: int) -> np.ndarray:
    """k-th derivative of the Bezier curve: n!/(n-k)! * sum Delta^k P_i B_i^{n-k}."""
    n = len(cps) - 1
    t = np.asarray(t, dtype=float)
    if k > n:
        return np.zeros(t.shape, dtype=complex)
    factor = math.factorial(n) / math.factorial(n - k)
    return factor * ref_bezier(_forward_differences(cps, k), t)


def ref_derivative_scale(cps: np.ndarray, k: int) -> float:
    """A magnitude bound for the k-th derivative (for relative tolerances)."""
    n = len(cps) - 1
    if k > n:
        return 1.0
    factor = math.factorial(n) / math.factorial(n - k)
    return float(factor * np.max(np.abs(_forward_differences(cps, k)))) if k else float(np.max(np.abs(cps)))


def ref_curvature_from_cps(cps: np.ndarray, t) -> np.ndarray:
    """kappa = Im(conj r' r'') / |r'|^3 from our own Bezier derivatives."""
    d1 = ref_derivative(cps, t, 1)
    d2 = ref_derivative(cps, t, 2)
    return (np.conj(d1) * d2).imag / np.abs(d1) ** 3


def ref_w(w, t):
    """Generator w(t) (numpy, complex), Bernstein form."""
    w0, w1, w2 = (complex(z) for z in w)
    t = np.asarray(t, dtype=float)
    s = 1 - t
    return w0 * s * s + 2 * w1 * s * t + w2 * t * t


def ref_dw(w, t):
    w0, w1, w2 = (complex(z) for z in w)
    t = np.asarray(t, dtype=float)
    return 2 * ((w1 - w0) * (1 - t) + (w2 - w1) * t)


def ref_curvature_from_w(w, t):
    """kappa = 2 Im(conj(w) w') / |w|^4 (numpy)."""
    wt = ref_w(w, t)
    return 2 * (np.conj(wt) * ref_dw(w, t)).imag / np.abs(wt) ** 4


# --- mpmath versions --------------------------------------------------------
def _mpc(z) -> mp.mpc:
    z = complex(z)
    return mp.mpc(z.real, z.imag)


def mp_w(w, t):
    w0, w1, w2 = (_mpc(z) for z in w)
    s = 1 - t
    return w0 * s * s + 2 * w1 * s * t + w2 * t * t


def mp_dw(w, t):
    w0, w1, w2 = (_mpc(z) for z in w)
    return 2 * ((w1 - w0) * (1 - t) + (w2 - w1) * t)


def mp_speed_from_cps(cps, t):
    """|r'(t)| from the control points: r' = 5 sum (P_{i+1} - P_i) B_i^4(t)."""
    d = [_mpc(cps[i + 1]) - _mpc(cps[i]) for i in range(5)]
    s = 1 - t
    h = sum(d[i] * comb(4, i) * t**i * s ** (4 - i) for i in range(5)) * 5
    return abs(h)


def _breaks(n_roots=(), w=None):
    """Quadrature breakpoints: the given interior points, and, when w is
    given, a geometric cluster around the minimum of |w| (where kappa^2 sigma
    and |kappa| sigma peak on nearly singular curves)."""
    extra = []
    if w is not None:
        ts = np.linspace(0.0, 1.0, 20001)
        aw = np.abs(ref_w(w, ts))
        if aw.min() < 0.05 * np.max(np.abs(np.asarray(w))):
            tm = float(ts[np.argmin(aw)])
            extra = [tm] + [tm + s * 10.0**-k for k in range(1, 6) for s in (-1, 1)]
    pts = sorted({0.0, 1.0, *[float(r) for r in (*n_roots, *extra) if 0.0 < r < 1.0]})
    # Extra subdivision helps tanh-sinh on peaked integrands.
    out = []
    for a, b in zip(pts[:-1], pts[1:]):
        out.extend(np.linspace(a, b, 9 if extra else 4)[:-1].tolist())
    out.append(1.0)
    return [mp.mpf(x) for x in out]


def mp_arc_length(c: phfast.PHQuintic, t: float = 1.0, dps: int = 25) -> float:
    """integral_0^t |r'(u)| du by mpmath quadrature of our own Bezier derivative."""
    cps = ref_cps_of(c)
    with mp.workdps(dps):
        if t == 0:
            return 0.0
        pts = [mp.mpf(x) for x in np.linspace(0.0, t, 5)]
        return float(mp.quad(lambda u: mp_speed_from_cps(cps, u), pts))


def _checked_quad(f, pts, rel: float = 1e-14, abs_tol: float = 0.0):
    """mp.quad with its own error estimate checked: the reference must be far
    more accurate than the tolerances it is used with (rel * |v| + abs_tol)."""
    for degree in (6, 8, 10):
        v, err = mp.quad(f, pts, error=True, maxdegree=degree)
        if err <= rel * abs(v) + abs_tol:
            return float(v)
    raise AssertionError(f"mpmath reference did not converge: {v} +- {err}")


def mp_bending_energy(c: phfast.PHQuintic, dps: int = 30) -> float:
    """integral kappa^2 ds = integral kappa(t)^2 sigma(t) dt with kappa, sigma
    built from our own generator w(t) (mpmath, 30 digits)."""
    w = c.w
    with mp.workdps(dps):

        def f(t):
            wt = mp_w(w, t)
            dwt = mp_dw(w, t)
            sigma = abs(wt) ** 2
            kappa = 2 * mp.im(mp.conj(wt) * dwt) / sigma**2
            return kappa**2 * sigma

        # absolute 1e-16 / length: far below the tests' floors for ~straight curves
        return _checked_quad(f, _breaks(w=w), abs_tol=1e-16 / c.length)


def ref_n_roots(w) -> list[float]:
    """Roots in (0, 1) of N(t) = Im(conj w w') (a quadratic), found from its
    exact interpolation at three points."""
    ts = np.array([0.0, 0.5, 1.0])
    vals = (np.conj(ref_w(w, ts)) * ref_dw(w, ts)).imag
    coef = np.polyfit(ts, vals, 2)
    if np.all(coef == 0):
        return []
    roots = np.roots(np.trim_zeros(coef, "f")) if np.any(coef) else []
    return sorted(r.real for r in roots if abs(r.imag) < 1e-12 and 0.0 < r.real < 1.0)


def mp_turning(c: phfast.PHQuintic, dps: int = 20) -> tuple[float, float]:
    """(integral kappa ds, (1/2pi) integral |kappa| ds) by mpmath quadrature,
    split at the sign changes of kappa."""
    w = c.w
    with mp.workdps(dps):

        def kds(t):  # kappa * sigma = 2 Im(conj w w') / |w|^2
            wt = mp_w(w, t)
            return 2 * mp.im(mp.conj(wt) * mp_dw(w, t)) / abs(wt) ** 2

        pts = _breaks(ref_n_roots(w), w=w)
        signed = mp.quad(kds, pts)
        absolute = _checked_quad(lambda t: abs(kds(t)), pts, abs_tol=1e-16)
        return float(signed), float(absolute / (2 * math.pi))


def dense_abs_curvature(c: phfast.PHQuintic, n: int = 200_001) -> tuple[np.ndarray, np.ndarray]:
    """|kappa| on a dense grid from our own formula of w (numpy)."""
    ts = np.linspace(0.0, 1.0, n)
    return ts, np.abs(ref_curvature_from_w(c.w, ts))


def angle_diff(a: float, b: float) -> float:
    """Circular distance between two angles (radians), in [0, pi]."""
    d = (a - b) % TAU
    return min(d, TAU - d)


def rel_err(a, b, floor: float = 1e-300) -> float:
    """max |a - b| / max(|a|, |b|, floor); inf when either is NaN or only one
    is infinite, 0 where both are equal (including both zero)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if np.any(np.isnan(a)) or np.any(np.isnan(b)):
        return math.inf
    with np.errstate(invalid="ignore"):
        e = np.where(a == b, 0.0, np.abs(a - b) / np.maximum(np.maximum(np.abs(a), np.abs(b)), floor))
    e = np.where(np.isnan(e), math.inf, e)
    return float(np.max(e)) if e.size else 0.0


def min_speed_ratio(c: phfast.PHQuintic) -> float:
    """min |w(t)| / max |w_k| on a fine grid (own check of regularity)."""
    ts = np.linspace(0, 1, 2001)
    return float(np.min(np.abs(ref_w(c.w, ts))) / np.max(np.abs(c.w)))


# ---------------------------------------------------------------------------
# Hypothesis strategies
# ---------------------------------------------------------------------------
coords = st.floats(-100.0, 100.0, allow_nan=False, allow_infinity=False)
headings = st.floats(-4 * math.pi, 4 * math.pi, allow_nan=False, allow_infinity=False)


@st.composite
def vectors(draw, lo: float = 0.05, hi: float = 50.0):
    """A nonzero vector (x, y) with magnitude in [lo, hi]."""
    r = draw(st.floats(lo, hi))
    a = draw(st.floats(-math.pi, math.pi))
    return (r * math.cos(a), r * math.sin(a))


@st.composite
def pose_pairs(draw, min_chord: float = 0.1):
    """(start, goal) as (x, y, heading) triples, at least min_chord apart."""
    x0, y0, h0 = draw(coords), draw(coords), draw(headings)
    chord = draw(st.floats(min_chord, 100.0))
    phi = draw(st.floats(-math.pi, math.pi))
    h1 = draw(headings)
    return (x0, y0, h0), (x0 + chord * math.cos(phi), y0 + chord * math.sin(phi), h1)


@st.composite
def pose_problems(draw):
    """(start, goal, k0, k1): k's are None (chord) or a multiple of the chord."""
    s, g = draw(pose_pairs())
    chord = math.hypot(g[0] - s[0], g[1] - s[1])
    mult = st.one_of(st.none(), st.floats(0.3, 3.0))
    m0, m1 = draw(mult), draw(mult)
    k0 = None if m0 is None else m0 * chord
    k1 = None if m1 is None else m1 * chord
    return s, g, k0, k1


@st.composite
def hermite_data(draw):
    """(p0, p5, d0, d1) with end points at least 0.1 apart and |d| >= 0.05."""
    p0 = (draw(coords), draw(coords))
    chord = draw(st.floats(0.1, 100.0))
    phi = draw(st.floats(-math.pi, math.pi))
    p5 = (p0[0] + chord * math.cos(phi), p0[1] + chord * math.sin(phi))
    d0 = draw(vectors(0.05 * chord, 4.0 * chord))
    d1 = draw(vectors(0.05 * chord, 4.0 * chord))
    return p0, p5, d0, d1


@st.composite
def generators(draw, regular: bool = True):
    """A random curve (p0, w). With regular=True, |w(t)| stays well away from 0."""
    p0 = (draw(st.floats(-10, 10)), draw(st.floats(-10, 10)))
    # Coefficient parts are 0 or at least 1e-6 in magnitude: ratios like
    # 1e-94 between coefficients are covered by explicit tests instead.
    part = st.one_of(st.just(0.0), st.floats(1e-6, 3.0), st.floats(-3.0, -1e-6))
    w = [complex(draw(part), draw(part)) for _ in range(3)]
    scale = max(abs(z) for z in w)
    if scale < 0.1:
        w[0] += 1.0
        scale = max(abs(z) for z in w)
    if regular:
        ts = np.linspace(0, 1, 401)
        m = np.min(np.abs(ref_w(w, ts)))
        assume(m > 0.05 * scale)
    return p0, w


# ---------------------------------------------------------------------------
# Fixtures
# ---------------------------------------------------------------------------
@pytest.fixture(scope="session")
def ref_curve() -> phfast.PHQuintic:
    """The good interpolant of the published reference case."""
    return phfast.PHQuintic.hermite(REF_P0, REF_P5, REF_D0, REF_D1)


def _sample_curves() -> list[phfast.PHQuintic]:
    P = phfast.PHQuintic
    curves = [
        P.hermite(REF_P0, REF_P5, REF_D0, REF_D1),
        P((0.3, -0.2), [1 + 0.5j, 0.2 + 1.3j, -0.7 + 0.9j]),
        P((1.0, 2.0), [2.0 + 0.1j, 1.5 - 0.4j, 0.8 + 1.1j]),
        P.from_poses((14, 6, math.radians(60)), (17, 40, math.radians(60))),
        P.from_poses((0, 0, 0), (10, 5, math.pi / 2)),
        P.from_poses((0, 0, 0), (0, 2, math.pi)),  # U-turn
        P.from_poses((0, 0, 0.3), (5, -1, 2.5), k0=8.0, k1=3.0),
        P.hermite((0, 0), (1, 0), (3, 4), (-2, 1)),
        P.hermite((-5, 3), (2, 7), (1, -6), (0.5, 9), select="energy"),
    ]
    return curves


SAMPLE_CURVES = _sample_curves()
SAMPLE_IDS = [f"curve{i}" for i in range(len(SAMPLE_CURVES))]


@pytest.fixture(params=range(len(SAMPLE_CURVES)), ids=SAMPLE_IDS)
def curve(request) -> phfast.PHQuintic:
    """A handful of regular, curved test curves."""
    return SAMPLE_CURVES[request.param]


def fd_weights(offsets: np.ndarray, order: int) -> np.ndarray:
    """Finite-difference weights (step 1) of the ``order``-th derivative on
    the integer ``offsets``: exact for polynomials of degree < len(offsets)."""
    n = len(offsets)
    vander = np.vander(offsets.astype(float), n, increasing=True).T  # row j: offsets**j
    rhs = np.zeros(n)
    rhs[order] = math.factorial(order)
    return np.linalg.solve(vander, rhs)


def fd_curvature(seg: phfast.PHQuintic, ts: np.ndarray, h: float = 0.01) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(kappa, r', r'') at ``ts`` by 7-point finite differences of
    ``seg.point`` (step ``h``): exact on a quintic's degree-5 coordinates up
    to rounding (~1e-10 relative); one-sided within 3 steps of the ends
    (``point`` accepts t in [0, 1] only)."""
    ts = np.asarray(ts, dtype=float)
    kappa = np.empty(len(ts))
    d1 = np.empty((len(ts), 2))
    d2 = np.empty((len(ts), 2))
    groups = [
        ((ts >= 3 * h) & (ts <= 1 - 3 * h), np.arange(-3, 4)),
        (ts < 3 * h, np.arange(0, 7)),
        (ts > 1 - 3 * h, np.arange(-6, 1)),
    ]
    for mask, offs in groups:
        t = ts[mask]
        w1, w2 = fd_weights(offs, 1), fd_weights(offs, 2)
        a = np.zeros((len(t), 2))
        b = np.zeros((len(t), 2))
        for o, c1, c2 in zip(offs, w1, w2):
            p = seg.point(np.clip(t + o * h, 0.0, 1.0))
            a += c1 * p
            b += c2 * p
        a /= h
        b /= h * h
        d1[mask], d2[mask] = a, b
        kappa[mask] = (a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]) / np.hypot(a[:, 0], a[:, 1]) ** 3
    return kappa, d1, d2


# ---------------------------------------------------------------------------
# Our own arc-length inverse (swarm plans and flights are re-verified with it,
# never with point_at_length)
# ---------------------------------------------------------------------------
_GX, _GW = np.polynomial.legendre.leggauss(5)


def own_arc(w, t) -> np.ndarray:
    """Arc length of a segment from 0 to t (array): 5-point Gauss-Legendre
    of |w|^2 on [0, t], exact for the quartic."""
    t = np.asarray(t, dtype=float)
    u = t[..., None] * (_GX + 1) / 2
    return (np.abs(ref_w(w, u)) ** 2 @ _GW) * t / 2


class OwnPath:
    """A path's segments from our own control points, with our own
    arc-length inverse."""

    def __init__(self, path: phfast.PHPath):
        self.cps = [ref_cps_of(q) for q in path.segments]
        self.ws = [q.w for q in path.segments]
        lens = np.array([float(own_arc(w, 1.0)) for w in self.ws])
        self.cum = np.concatenate([[0.0], np.cumsum(lens)])
        self.length = float(self.cum[-1])

    def points(self, s) -> np.ndarray:
        """(M, 2) points at arc lengths s (clipped to [0, length])."""
        s = np.clip(np.asarray(s, dtype=float), 0.0, self.length)
        k = np.clip(np.searchsorted(self.cum, s, side="right") - 1, 0, len(self.ws) - 1)
        out = np.empty(s.shape, complex)
        for j, (w, cps) in enumerate(zip(self.ws, self.cps)):
            m = k == j
            if not m.any():
                continue
            target = s[m] - self.cum[j]
            lo, hi = np.zeros(m.sum()), np.ones(m.sum())
            for _ in range(60):  # bisection of own_arc(t) = target
                mid = (lo + hi) / 2
                below = own_arc(w, mid) < target
                lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
            out[m] = ref_bezier(cps, (lo + hi) / 2)
        return np.column_stack([out.real, out.imag])


def own_vehicle_positions(legs, times: np.ndarray) -> np.ndarray:
    """(M, 2): on the last leg with t0 <= t (the first before take-off)."""
    t0s = np.array([leg.t0 for leg in legs])
    k = np.clip(np.searchsorted(t0s, times, side="right") - 1, 0, len(legs) - 1)
    out = np.full((len(times), 2), np.nan)
    for j, leg in enumerate(legs):
        m = k == j
        if m.any():
            own = OwnPath(leg.path)
            out[m] = own.points(np.clip((times[m] - leg.t0) * leg.speed, 0.0, own.length))
    assert not np.isnan(out).any()
    return out


def own_flown_positions(legs_per_vehicle, times: np.ndarray) -> np.ndarray:
    """(n, M, 2) positions of every vehicle from its flown legs."""
    return np.stack([own_vehicle_positions(legs, times) for legs in legs_per_vehicle])


def end_curvature_from_cps(cps: np.ndarray, end: int) -> float:
    """Signed curvature of a degree-5 Bezier curve at t = 0 or 1 from its
    control points: (n-1)/n cross(D1, D2) / |D1|^3 with D1, D2 the first two
    legs at that end (traversed forwards)."""
    p = np.asarray(cps, dtype=complex)
    if end == 0:
        d1, d2 = p[1] - p[0], p[2] - p[1]
        return float(0.8 * (np.conj(d1) * d2).imag / abs(d1) ** 3)
    d1, d2 = p[5] - p[4], p[4] - p[3]  # legs into the end
    return float(0.8 * (np.conj(d2) * d1).imag / abs(d1) ** 3)


def fd_end_curvature(seg, end: int, h: float = 1e-3) -> float:
    """One-sided second-order finite differences of sampled points."""
    s = 1.0 if end == 0 else -1.0
    t0 = 0.0 if end == 0 else 1.0
    p = np.array([complex(*seg.point(t0 + s * k * h)) for k in range(4)])
    d1 = (-11 * p[0] + 18 * p[1] - 9 * p[2] + 2 * p[3]) / (6 * s * h)
    d2 = (2 * p[0] - 5 * p[1] + 4 * p[2] - p[3]) / h**2
    return float((np.conj(d1) * d2).imag / abs(d1) ** 3)


def assert_g2_joins(path, kappa_scale: float) -> None:
    """Independently: the curvature on both sides of every join, from the
    segments' own control points (agreeing within 1e-9 x ``kappa_scale``)
    and from finite differences of sampled points."""
    segs = path.segments
    for a, b in zip(segs, segs[1:]):
        left, right = end_curvature_from_cps(ref_cps_of(a), 1), end_curvature_from_cps(ref_cps_of(b), 0)
        assert abs(left - right) <= 1e-9 * kappa_scale, (left, right)
        fl, fr = fd_end_curvature(a, 1), fd_end_curvature(b, 0)
        assert abs(fl - left) <= 1e-3 * kappa_scale and abs(fr - right) <= 1e-3 * kappa_scale, (fl, fr, left)
