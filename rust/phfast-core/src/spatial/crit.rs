//! Critical points and exact maxima of a ratio of polynomials on [0, 1]
//! (curvature, torsion) by Bernstein isolation on fixed-size arrays, the
//! number of coefficients `K` a compile-time constant (so the de Casteljau
//! triangle and the sign counts unroll): Descartes' rule of signs with de
//! Casteljau halving of the derivative's numerator `m`, each isolated sign
//! change refined by Newton's method kept inside its bracket (started where
//! the control polygon crosses zero, value and derivative in one Horner
//! pass) and stopped at the noise level; the objective is evaluated only at
//! the sign changes its caller accepts (the direction of a maximum).
//! Bounding the objective on the sub-intervals to skip them was tried and
//! dropped: the isolation visits about 3 to 7 sub-intervals per curve, and
//! carrying the objective's polynomials along cost more than it saved.

/// Highest number of coefficients handled (the torsion's `m` has 14).
pub const CRIT_MAX_COEFFS: usize = 17;

/// Power-to-Bernstein weights on [0, 1] for `K` coefficients (degree
/// `n = K - 1`): `b_k = sum_{j <= k} C(k, j) / C(n, j) c_j`.
struct Weights<const K: usize>;

impl<const K: usize> Weights<K> {
    const W: [[f64; K]; K] = weights::<K>();
}

const fn weights<const K: usize>() -> [[f64; K]; K] {
    let binom = crate::poly::pascal::<K>();
    let mut w = [[0.0f64; K]; K];
    let mut k = 0;
    while k < K {
        let mut j = 0;
        while j <= k {
            w[k][j] = binom[k][j] / binom[K - 1][j];
            j += 1;
        }
        k += 1;
    }
    w
}

/// Bernstein coefficients on [0, 1] of the power-form `c` (lowest first).
pub fn bernstein<const K: usize>(c: &[f64; K]) -> [f64; K] {
    let w = &Weights::<K>::W;
    let mut b = [0.0f64; K];
    for k in 0..K {
        let mut acc = 0.0;
        for j in 0..=k {
            acc += w[k][j] * c[j];
        }
        b[k] = acc;
    }
    b
}

/// The two halves of a Bernstein polynomial (de Casteljau at 1/2).
pub fn halves<const K: usize>(b: &[f64; K]) -> ([f64; K], [f64; K]) {
    let mut w = *b;
    let (mut l, mut r) = ([0.0f64; K], [0.0f64; K]);
    for k in 0..K {
        l[k] = w[0];
        r[K - 1 - k] = w[K - 1 - k];
        for i in 0..(K - 1 - k) {
            w[i] = 0.5 * (w[i] + w[i + 1]);
        }
    }
    (l, r)
}

/// Sign changes of the non-zero entries of `b`: without zeros (the usual
/// case) a branch-free count of differing sign bits.
fn variations<const K: usize>(b: &[f64; K]) -> usize {
    let mut v = 0u64;
    let mut zero = false;
    for k in 0..K - 1 {
        v += (b[k].to_bits() ^ b[k + 1].to_bits()) >> 63;
    }
    for x in b {
        zero |= *x == 0.0;
    }
    if zero {
        super::roots::variations(b)
    } else {
        v as usize
    }
}

/// Sign changes found: `t` ascending, `dir[k]` `-1` from positive to
/// negative, `+1` from negative to positive, `0` not known (a cluster of
/// roots, or a root on a split point).
#[derive(Debug, Clone, Copy)]
pub struct Crit {
    pub t: [f64; CRIT_MAX_COEFFS],
    pub dir: [i8; CRIT_MAX_COEFFS],
    pub len: usize,
}

impl Crit {
    fn push(&mut self, t: f64, dir: i8) {
        if self.len < CRIT_MAX_COEFFS {
            self.t[self.len] = t;
            self.dir[self.len] = dir;
            self.len += 1;
        }
    }
    /// The `(t, dir)` pairs found.
    pub fn iter(&self) -> impl Iterator<Item = (f64, i8)> + '_ {
        (0..self.len).map(|k| (self.t[k], self.dir[k]))
    }
}

/// All interior sign changes of the power-form `c` on (0, 1) (no pruning).
pub fn critical_points<const K: usize>(c: &[f64; K]) -> Crit {
    let mut out = Crit { t: [0.0; CRIT_MAX_COEFFS], dir: [0; CRIT_MAX_COEFFS], len: 0 };
    let mut best = (f64::NEG_INFINITY, 0.0);
    {
        let mut accept = |t: f64, dir: i8| {
            out.push(t, dir);
            None
        };
        max_by_critical_points(c, |_, _, _| true, &mut accept, &mut best);
    }
    out
}

/// The largest objective value over the sign changes of `m` (power form,
/// lowest first, `K <= CRIT_MAX_COEFFS` coefficients) in (0, 1), starting
/// from `best` (value, t): a sign change of direction `dir` isolated in
/// `(u0, u1)` is refined only when `wanted(dir, u0, u1)`, then `accept(t,
/// dir)` evaluates the objective there (`None` where it cannot be a
/// maximum). Returns how well the accepted maxima are known: the largest
/// relative change of the objective within a root's parameter uncertainty
/// (Horner's rounding bound of `m` over `|m'|`: a root of a power form
/// whose terms cancel there is known only that well), probed at both
/// sides; the caller takes the curve in halves ([`super::ends`]) when it
/// is too large.
pub fn max_by_critical_points<const K: usize>(
    m: &[f64; K],
    wanted: impl Fn(i8, f64, f64) -> bool,
    accept: &mut impl FnMut(f64, i8) -> Option<f64>,
    best: &mut (f64, f64),
) -> f64 {
    const { assert!(K >= 2 && K <= CRIT_MAX_COEFFS) };
    let scale = m.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    if scale == 0.0 || !scale.is_finite() {
        return 0.0;
    }
    let mb = bernstein(m);
    let bscale = mb.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    let abs_sum = m.iter().map(|v| v.abs()).sum();
    let ctx = Ctx { p: m, scale: bscale, abs_sum, wanted, worst: std::cell::Cell::new(0.0) };
    ctx.isolate(&mb, 0.0, 1.0, 0, accept, best);
    ctx.worst.get()
}

struct Ctx<'a, W, const K: usize> {
    p: &'a [f64; K],
    scale: f64,
    /// `sum |p_k|`: Horner's rounding bound on [0, 1] is below `2 K eps` times it.
    abs_sum: f64,
    wanted: W,
    /// The largest relative change of the objective within an accepted
    /// root's parameter uncertainty so far.
    worst: std::cell::Cell<f64>,
}

/// Where the control polygon of `b` (one sign change) first crosses zero,
/// as a fraction of the interval.
fn crossing<const K: usize>(b: &[f64; K]) -> f64 {
    for k in 0..K - 1 {
        if (b[k] > 0.0) != (b[k + 1] > 0.0) && b[k + 1] != 0.0 {
            let f = b[k] / (b[k] - b[k + 1]);
            return (k as f64 + f) / (K - 1) as f64;
        }
    }
    0.5
}

impl<W: Fn(i8, f64, f64) -> bool, const K: usize> Ctx<'_, W, K> {
    fn isolate(
        &self,
        b: &[f64; K],
        u0: f64,
        u1: f64,
        depth: u32,
        accept: &mut impl FnMut(f64, i8) -> Option<f64>,
        best: &mut (f64, f64),
    ) {
        let var = variations(b);
        if var == 0 {
            return;
        }
        let mut take = |t: f64, dir: i8, best: &mut (f64, f64)| {
            if let Some(v) = accept(t, dir) {
                if v > best.0 {
                    *best = (v, t);
                }
            }
        };
        let (f0, f1) = (b[0], b[K - 1]);
        if var == 1 && f0 != 0.0 && f1 != 0.0 {
            let dir = if f0 < 0.0 { 1 } else { -1 };
            if (self.wanted)(dir, u0, u1) {
                let t = self.newton(u0, u1, f0 < 0.0, crossing(b));
                if let Some(v) = accept(t, dir) {
                    // The objective one parameter uncertainty either side:
                    // how much the value could move (relative).
                    // Below 1e-10 the change, about (dt / width)^2 of the
                    // value, stays under 1e-10 for any peak wider than 1e-5
                    // in t; not probed (each probe is an objective evaluation).
                    let dt = self.uncertainty(t);
                    if dt > 1e-10 {
                        let (a, c) = (accept((t - dt).max(u0), dir), accept((t + dt).min(u1), dir));
                        let moved = match (a, c) {
                            (Some(a), Some(c)) => (a - v).abs().max((c - v).abs()) / v.abs().max(f64::MIN_POSITIVE),
                            _ => f64::INFINITY,
                        };
                        self.worst.set(self.worst.get().max(moved));
                    }
                    if v > best.0 {
                        *best = (v, t);
                    }
                }
            }
            return;
        }
        if u1 - u0 <= 1e-12 || depth > 60 {
            let t = 0.5 * (u0 + u1);
            if crate::poly::eval(self.p, t).abs() <= 1e-10 * self.scale {
                take(t, 0, best);
            }
            return;
        }
        let (l, r) = halves(b);
        let mid = 0.5 * (u0 + u1);
        self.isolate(&l, u0, mid, depth + 1, accept, best);
        if r[0] == 0.0 && mid > 0.0 && mid < 1.0 {
            if let Some(v) = accept(mid, 0) {
                if v > best.0 {
                    *best = (v, mid);
                }
            }
        }
        self.isolate(&r, mid, u1, depth + 1, accept, best);
    }

    /// Horner's rounding bound of `p` at `t` over `|p'(t)|`: how well a
    /// root found at `t` is known (`+inf` where `p'` vanishes).
    fn uncertainty(&self, t: f64) -> f64 {
        let (mut v, mut d, mut bound) = (0.0f64, 0.0f64, 0.0f64);
        for &ci in self.p.iter().rev() {
            d = d * t + v;
            v = v * t + ci;
            bound = bound * t + v.abs();
        }
        let dt = 2.0 * f64::EPSILON * bound / d.abs();
        if dt.is_nan() {
            f64::INFINITY
        } else {
            dt
        }
    }

    /// Whether `v = p(t)` is within Horner's rounding bound (the value is
    /// noise: Newton stops); the bound is computed only for small values.
    fn at_noise(&self, t: f64, v: f64) -> bool {
        let (mut acc, mut bound) = (0.0f64, 0.0f64);
        for &ci in self.p.iter().rev() {
            acc = acc * t + ci;
            bound = bound * t + acc.abs();
        }
        v.abs() <= 2.0 * f64::EPSILON * bound
    }

    /// The one sign change in `(a, b)`; `rising` when negative at `a`;
    /// the first iterate at the fraction `start` of the bracket.
    fn newton(&self, mut a: f64, mut b: f64, rising: bool, start: f64) -> f64 {
        let mut t = a + (b - a) * start;
        if !(t > a && t < b) {
            t = 0.5 * (a + b);
        }
        for _ in 0..100 {
            // Value and derivative in one Horner pass.
            let (mut v, mut d) = (0.0f64, 0.0f64);
            for &ci in self.p.iter().rev() {
                d = d * t + v;
                v = v * t + ci;
            }
            if v == 0.0 {
                return t;
            }
            if (v < 0.0) == rising {
                a = t;
            } else {
                b = t;
            }
            if b - a <= 2.0 * f64::EPSILON || (v.abs() <= 1e-10 * self.abs_sum && self.at_noise(t, v)) {
                return t;
            }
            let next = t - v / d;
            let next = if next > a && next < b { next } else { 0.5 * (a + b) };
            if (next - t).abs() <= 2.0 * f64::EPSILON * t.abs().max(f64::MIN_POSITIVE) {
                return next;
            }
            t = next;
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bernstein_weights_and_halves_reproduce_the_polynomial() {
        let c = [0.3, -1.2, 2.5, 0.7, -3.1, 1.9, 0.4];
        let b = bernstein(&c);
        let de_casteljau = |b: &[f64; 7], t: f64| {
            let mut w = *b;
            for k in (1..7).rev() {
                for i in 0..k {
                    w[i] = (1.0 - t) * w[i] + t * w[i + 1];
                }
            }
            w[0]
        };
        let (l, r) = halves(&b);
        for i in 0..=20 {
            let t = i as f64 / 20.0;
            let p = crate::poly::eval(&c, t);
            assert!((de_casteljau(&b, t) - p).abs() < 1e-13, "{t}");
            let (h, u) = if t <= 0.5 { (&l, 2.0 * t) } else { (&r, 2.0 * t - 1.0) };
            assert!((de_casteljau(h, u) - p).abs() < 1e-13, "{t}");
        }
        // With a zero coefficient the general sign count applies.
        assert_eq!(variations(&[1.0, 0.0, -1.0, 0.0, 2.0]), 2);
        assert_eq!(variations(&[1.0, -1.0, -1.0, 3.0, 2.0]), 2);
    }
}
