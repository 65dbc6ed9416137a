"""A plain numpy implementation of planar PH quintics, for benchmarks and cross-checks.

Written from the formulas in ``/work/shared/PAPER-NOTES.md`` section 1 (Farouki & Neff
complex form), independently of the Rust core. Everything is vectorised over the
batch (and over the four Hermite candidates); the only Python loops are over
polynomial coefficient indices or polynomial degrees, never over curves.

Conventions (chosen to make results comparable with phfast, not copied from it):

* generator ``w(t) = w0 (1-t)^2 + 2 w1 (1-t) t + w2 t^2``, hodograph ``r' = w^2``;
* ``w0 = sqrt(d0)`` with numpy's principal complex square root;
* the four Hermite candidates are ordered ``(w2 sign, w1 sign) = (+,+), (+,-), (-,+), (-,-)``;
* a curve is *singular* when ``min |w(t)|`` on ``[0, 1]`` is at most ``1e-9 * max |w_k|``;
* the good candidate: regular curves first, then the least absolute rotation index
  ``(1/2pi) integral |kappa| ds``; candidates within a relative ``1e-9`` of the
  least rotation index are ties, broken by the least bending energy (Gauss-Legendre
  quadrature, only for the rows that tie), then by the larger signed turning
  (left turn), then by the lowest index.

Shapes: ``N`` curves; complex arrays carry points as ``x + i y``.
"""

from __future__ import annotations

import numpy as np

TAU = 2.0 * np.pi
SINGULAR_RATIO = 1e-9
TIE_REL = 1e-9


# --------------------------------------------------------------------------- polynomials
# Power-basis polynomials are arrays (..., deg+1), lowest coefficient first.

def polymul(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Row-wise product of polynomials (loop over coefficient indices only)."""
    out = np.zeros(np.broadcast_shapes(p.shape[:-1], q.shape[:-1]) + (p.shape[-1] + q.shape[-1] - 1,),
                   dtype=np.result_type(p, q))
    for i in range(p.shape[-1]):
        out[..., i:i + q.shape[-1]] += p[..., i:i + 1] * q
    return out


def polyder(p: np.ndarray) -> np.ndarray:
    k = np.arange(1, p.shape[-1], dtype=float)
    return p[..., 1:] * k


def polyval(p: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Horner; ``p`` (..., K) and ``t`` broadcastable against ``p[..., 0]``."""
    acc = np.zeros(np.broadcast_shapes(p.shape[:-1], np.shape(t)), dtype=np.result_type(p, t))
    for k in range(p.shape[-1] - 1, -1, -1):
        acc = acc * t + p[..., k]
    return acc


def real_parts_of_roots(p: np.ndarray, rel_zero: float = 1e-14) -> np.ndarray:
    """Real parts of all complex roots of each row of ``p`` (R, K), padded with NaN.

    Batched companion matrices and ``np.linalg.eigvals`` (LAPACK geev, with
    balancing) on a stacked (R, deg, deg) array. Rows whose leading coefficients
    vanish (relative ``rel_zero``) have a lower degree: rows are grouped by their
    effective degree and each group is solved in one call (loop over degrees, not
    over rows). Identically zero rows give no roots.
    """
    p = np.asarray(p, dtype=float)
    rows, k = p.shape
    out = np.full((rows, k - 1), np.nan)
    scale = np.max(np.abs(p), axis=1)
    nonzero = np.abs(p) > rel_zero * scale[:, None]
    # effective degree = index of the highest non-negligible coefficient
    deg = np.where(nonzero.any(axis=1), k - 1 - np.argmax(nonzero[:, ::-1], axis=1), 0)
    for d in range(1, k):
        idx = np.nonzero(deg == d)[0]
        if idx.size == 0:
            continue
        q = p[idx, : d + 1]
        monic = q[:, :d] / q[:, d:d + 1]          # c0 .. c_{d-1} of t^d + ...
        comp = np.zeros((idx.size, d, d))
        comp[:, 0, :] = -monic[:, ::-1]            # first row: -c_{d-1} .. -c0
        if d > 1:
            ar = np.arange(d - 1)
            comp[:, ar + 1, ar] = 1.0
        out[idx, :d] = np.linalg.eigvals(comp).real
    return out


def quadratic_real_roots(c0, c1, c2):
    """Real roots of ``c0 + c1 t + c2 t^2`` (elementwise), as two arrays padded
    with NaN (a linear or constant polynomial gives at most one root)."""
    c0, c1, c2 = np.broadcast_arrays(*(np.asarray(c, float) for c in (c0, c1, c2)))
    r1 = np.full(c0.shape, np.nan)
    r2 = np.full(c0.shape, np.nan)
    scale = np.maximum.reduce([np.abs(c0), np.abs(c1), np.abs(c2)])
    quad = np.abs(c2) > 1e-14 * scale
    lin = ~quad & (np.abs(c1) > 1e-14 * scale)
    with np.errstate(invalid="ignore", divide="ignore"):
        disc = c1 * c1 - 4.0 * c2 * c0
        ok = quad & (disc >= 0.0)
        sq = np.sqrt(np.where(ok, disc, 0.0))
        q = -0.5 * (c1 + np.copysign(sq, c1))   # stable form
        r1 = np.where(ok, q / c2, r1)
        r2 = np.where(ok & (q != 0.0), c0 / np.where(q != 0.0, q, 1.0), np.where(ok, q / c2, r2))
        r1 = np.where(lin, -c0 / np.where(lin, c1, 1.0), r1)
    return r1, r2


# --------------------------------------------------------------------------- PH quintics

def power_form(w: np.ndarray):
    """``w`` (..., 3) Bernstein -> power coefficients ``a0 + a1 t + a2 t^2``."""
    w0, w1, w2 = w[..., 0], w[..., 1], w[..., 2]
    return w0, 2.0 * (w1 - w0), w0 - 2.0 * w1 + w2


def numerator_denominator(w: np.ndarray):
    """``N = Im(conj(w) w')`` (..., 3) and ``D = |w|^2`` (..., 5), power basis.

    Curvature is ``kappa = 2 N / D^2``."""
    a0, a1, a2 = power_form(w)
    n = np.stack([(np.conj(a0) * a1).imag, 2.0 * (np.conj(a0) * a2).imag, (np.conj(a1) * a2).imag], axis=-1)
    d = np.stack([
        np.abs(a0) ** 2,
        2.0 * (np.conj(a0) * a1).real,
        np.abs(a1) ** 2 + 2.0 * (np.conj(a0) * a2).real,
        2.0 * (np.conj(a1) * a2).real,
        np.abs(a2) ** 2,
    ], axis=-1)
    return n, d


def w_at(w: np.ndarray, t: np.ndarray) -> np.ndarray:
    s = 1.0 - t
    return w[..., 0] * s * s + 2.0 * w[..., 1] * s * t + w[..., 2] * t * t


def hermite_candidates(p0, p5, d0, d1) -> np.ndarray:
    """All four PH quintic interpolants: ``w`` of shape (N, 4, 3), complex."""
    p0, p5, d0, d1 = (np.asarray(z, complex) for z in (p0, p5, d0, d1))
    w0 = np.sqrt(d0)
    r1 = np.sqrt(d1)
    w = np.empty(p0.shape + (4, 3), complex)
    k = 0
    for s2 in (1.0, -1.0):
        w2 = s2 * r1
        q = np.sqrt(120.0 * (p5 - p0) - 15.0 * (d0 + d1) + 10.0 * w0 * w2)
        for s1 in (1.0, -1.0):
            w[..., k, 0] = w0
            w[..., k, 1] = -0.75 * (w0 + w2) + 0.25 * s1 * q
            w[..., k, 2] = w2
            k += 1
    return w


def lengths(w: np.ndarray) -> np.ndarray:
    """Exact total arc length: mean of the speed's five Bernstein coefficients."""
    w0, w1, w2 = w[..., 0], w[..., 1], w[..., 2]
    s = (np.abs(w0) ** 2 + (w0 * np.conj(w1)).real
         + (2.0 * np.abs(w1) ** 2 + (w0 * np.conj(w2)).real) / 3.0
         + (w1 * np.conj(w2)).real + np.abs(w2) ** 2)
    return s / 5.0


def regularity(w: np.ndarray) -> np.ndarray:
    """``min_{[0,1]} |w(t)| / max_k |w_k|`` (0 for a curve through a stationary point).

    ``|w(t)| = |a2| |t - z1| |t - z2|`` with ``z1, z2`` the complex roots of the
    quadratic ``w``; it is small on [0, 1] only near the projection of a root onto
    the segment, so the minimum over the end points and the clamped real parts of
    the roots is exact when ``w`` vanishes on [0, 1] and close (never below the
    true minimum) whenever it is small, which is all a singularity test needs.
    (Closed-form roots: cheaper than eigvals of the cubic ``d|w|^2/dt``.)
    """
    a0, a1, a2 = power_form(w)
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = np.sqrt(a1 * a1 - 4.0 * a2 * a0)
        # stable quadratic formula: pick the sign avoiding cancellation
        sgn = np.where((np.conj(a1) * disc).real >= 0.0, 1.0, -1.0)
        q = -0.5 * (a1 + sgn * disc)
        quad = np.abs(a2) > 0.0
        z1 = np.where(quad, q / a2, -a0 / a1)             # linear w: its one root
        z2 = np.where(quad & (q != 0), a0 / q, z1)
    cands = [np.zeros(a0.shape), np.ones(a0.shape)]
    for z in (z1, z2):
        t = np.clip(z.real, 0.0, 1.0)
        cands.append(np.where(np.isfinite(t), t, 0.0))
    m = np.minimum.reduce([np.abs(w_at(w, t)) for t in cands])
    return m / np.max(np.abs(w), axis=-1)


def turning(w: np.ndarray):
    """Signed total turning ``integral kappa ds`` (rad) and absolute rotation index
    ``(1/2pi) integral |kappa| ds``, exact.

    ``kappa ds = 2 N / |w|^2 dt = d(2 arg w)``. Between consecutive roots of the
    quadratic ``N`` the argument of ``w`` is monotone with the sign of ``N``, and
    an arc of the parabola ``w([a, b])`` subtends less than ``2 pi`` seen from the
    origin, so each increment is ``arg(w(b) / w(a))`` taken modulo ``2 pi`` on
    the side fixed by that sign.
    """
    n, _ = numerator_denominator(w)
    r1, r2 = quadratic_real_roots(n[..., 0], n[..., 1], n[..., 2])
    lo, hi = np.fmin(r1, r2), np.fmax(r1, r2)
    inside = lambda r: np.where((r > 0.0) & (r < 1.0), r, np.nan)  # noqa: E731
    lo, hi = inside(lo), inside(hi)
    # breakpoints 0 <= b1 <= b2 <= 1 (a missing root collapses onto its neighbour)
    b1 = np.where(np.isnan(lo), np.where(np.isnan(hi), 1.0, hi), lo)
    b2 = np.where(np.isnan(hi), 1.0, hi)
    brk = np.stack([np.zeros_like(b1), b1, b2, np.ones_like(b1)], axis=-1)
    a, b = brk[..., :-1], brk[..., 1:]
    wa, wb = w_at(w[..., None, :], a), w_at(w[..., None, :], b)
    delta = np.angle(wb * np.conj(wa))
    sign = polyval(n[..., None, :], 0.5 * (a + b))
    tol = 1e-12
    delta = np.where((sign > 0) & (delta < -tol), delta + TAU, delta)
    delta = np.where((sign < 0) & (delta > tol), delta - TAU, delta)
    delta = np.where(b > a, delta, 0.0)
    signed = 2.0 * delta.sum(axis=-1)
    absolute = 2.0 * np.abs(delta).sum(axis=-1) / TAU
    return signed, absolute


_GL_X, _GL_W = np.polynomial.legendre.leggauss(64)


def bending_energy_quadrature(w: np.ndarray, pieces: int = 8) -> np.ndarray:
    """``integral 4 N^2 / D^3 dt`` by composite 64-point Gauss-Legendre (only used
    to break rotation-index ties; accurate for well-spread regular curves)."""
    n, d = numerator_denominator(w)
    edges = np.linspace(0.0, 1.0, pieces + 1)
    t = ((edges[:-1, None] + edges[1:, None]) / 2 + (edges[1:, None] - edges[:-1, None]) / 2 * _GL_X).ravel()
    wt = np.tile(_GL_W / (2 * pieces), pieces)
    nt = polyval(n[..., None, :], t)
    dt = polyval(d[..., None, :], t)
    return (4.0 * nt * nt / dt ** 3 * wt).sum(axis=-1)


def select(w: np.ndarray):
    """Index (N,) of the good candidate among ``w`` (N, 4, 3); also returns the
    rotation indices (N, 4) and regularity flags (N, 4)."""
    regular = regularity(w) > SINGULAR_RATIO
    signed, rot = turning(w)
    any_regular = regular.any(axis=1, keepdims=True)
    eligible = np.where(any_regular, regular, True)
    key = np.where(eligible, rot, np.inf)
    best = key.min(axis=1, keepdims=True)
    tied = eligible & (np.abs(key - best) <= TIE_REL * np.abs(best) + 1e-12)
    choice = np.argmax(tied, axis=1)                       # lowest tied index
    multi = tied.sum(axis=1) > 1
    if multi.any():
        # Ties (e.g. two inflection-free branches with the same net turning) are
        # rare and handled on their subset only: least bending energy, then
        # the left turn, then the lowest index.
        rows = np.nonzero(multi)[0]
        t = tied[rows]
        en = np.where(t, bending_energy_quadrature(w[rows]), np.inf)
        emin = en.min(axis=1, keepdims=True)
        t &= np.abs(en - emin) <= TIE_REL * np.abs(emin) + 1e-12
        st = np.where(t, signed[rows], -np.inf)
        smax = st.max(axis=1, keepdims=True)
        t &= np.abs(st - smax) <= TIE_REL * np.abs(smax) + 1e-12
        choice[rows] = np.argmax(t, axis=1)
    return choice, rot, regular


def max_curvature(w: np.ndarray) -> np.ndarray:
    """Exact ``max |kappa|`` on [0, 1] for ``w`` (N, 3).

    ``kappa = 2N/D^2``; ``kappa' = 2 (N'D - 2ND') / D^3``, so the critical points
    are real roots of the quintic ``P = N'D - 2ND'`` (batched companion eigvals).
    ``|kappa|`` is evaluated at the end points and at the real part of *every*
    root of ``P`` clipped to [0, 1]: true real roots are included without a
    realness tolerance, and spurious points can only give values below the
    maximum, never above it. Singular curves give ``inf``.
    """
    n, d = numerator_denominator(w)
    p = polymul(polyder(n), d) - 2.0 * polymul(n, polyder(d))
    crit = np.clip(real_parts_of_roots(p), 0.0, 1.0)
    ts = np.concatenate([np.zeros((len(w), 1)), np.ones((len(w), 1)), crit], axis=1)
    nt = polyval(n[:, None, :], ts)
    dt = polyval(d[:, None, :], ts)
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.abs(2.0 * nt / (dt * dt))
    k = np.where(np.isnan(k) & ~np.isnan(ts), np.inf, k)     # 0/0 at a stationary point
    return np.nanmax(k, axis=1)


def control_points(p0: np.ndarray, w: np.ndarray) -> np.ndarray:
    """The six Bezier control points (N, 6), complex."""
    w0, w1, w2 = w[..., 0], w[..., 1], w[..., 2]
    steps = np.stack([np.zeros_like(w0), w0 * w0 / 5.0, w0 * w1 / 5.0,
                      (2.0 * w1 * w1 + w0 * w2) / 15.0, w1 * w2 / 5.0, w2 * w2 / 5.0], axis=-1)
    return p0[..., None] + np.cumsum(steps, axis=-1)


def bernstein5(t: np.ndarray) -> np.ndarray:
    """Quintic Bernstein basis (M, 6)."""
    t = np.asarray(t, float)[:, None]
    k = np.arange(6)
    binom = np.array([1.0, 5.0, 10.0, 10.0, 5.0, 1.0])
    return binom * t ** k * (1.0 - t) ** (5 - k)


def points(cp: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Points (N, M, 2) of curves with control points ``cp`` (N, 6) at ``t`` (M,).

    One batched matrix product ``B (M, 6) @ P (N, 6, 2) -> (N, M, 2)`` (numpy
    loops over N inside matmul; BLAS threading, if any, depends on the build)."""
    b = bernstein5(t)
    return np.matmul(b, np.stack([cp.real, cp.imag], axis=-1))


# --------------------------------------------------------------------------- pipelines

class Curves:
    """Selected PH quintics of N pose pairs (the numpy counterpart of QuinticBatch)."""

    def __init__(self, p0: np.ndarray, w: np.ndarray, candidates: np.ndarray, index: np.ndarray):
        self.p0 = p0                  # (N,) complex
        self.w = w                    # (N, 3) complex, selected
        self.candidates = candidates  # (N, 4, 3) complex
        self.index = index            # (N,) selected candidate

    @property
    def length(self) -> np.ndarray:
        return lengths(self.w)

    @property
    def max_curvature(self) -> np.ndarray:
        return max_curvature(self.w)

    def control_points(self) -> np.ndarray:
        return control_points(self.p0, self.w)

    def point(self, t: np.ndarray) -> np.ndarray:
        return points(self.control_points(), np.asarray(t, float))


def poses_batch(starts: np.ndarray, goals: np.ndarray, k0=None, k1=None) -> Curves:
    """Good PH quintics between pose pairs ``(N, 3)`` of ``x, y, heading``;
    tangent magnitudes default to the chord length."""
    starts = np.asarray(starts, float)
    goals = np.asarray(goals, float)
    p0 = starts[:, 0] + 1j * starts[:, 1]
    p5 = goals[:, 0] + 1j * goals[:, 1]
    chord = np.abs(p5 - p0)
    k0 = chord if k0 is None else np.broadcast_to(np.asarray(k0, float), chord.shape)
    k1 = chord if k1 is None else np.broadcast_to(np.asarray(k1, float), chord.shape)
    d0 = k0 * np.exp(1j * starts[:, 2])
    d1 = k1 * np.exp(1j * goals[:, 2])
    cand = hermite_candidates(p0, p5, d0, d1)
    index, _, _ = select(cand)
    w = np.take_along_axis(cand, index[:, None, None], axis=1)[:, 0, :]
    return Curves(p0, w, cand, index)


def from_poses(start, goal, k0=None, k1=None) -> Curves:
    """One pose pair (a batch of one)."""
    return poses_batch(np.asarray(start, float)[None, :], np.asarray(goal, float)[None, :], k0, k1)
