//! Exact metrics of a spatial PH quintic, from polynomials built from its
//! generator. With `g(t) = vec(A*(t) A'(t))` (a vector quadratic; its
//! cubic term is real) and `g_perp = (g_y, g_z)` its part normal to `i`:
//! - `|r' x r''| = 2 sigma |g_perp|`, so `kappa = 2 |g_perp| / sigma^2` (1/m)
//!   and, with `R = |g_perp|^2` (quartic), the critical points of kappa
//!   are the roots of `R' sigma - 4 R sigma'` (degree 7);
//! - `tau = N / (4 sigma^2 R)` (1/m) with `N = (r' x r'') . r'''` (degree 6:
//!   the triple product of a degree-n polynomial curve has degree `3n - 9`,
//!   the products' higher terms cancel and are dropped), critical points the
//!   roots of `N' sigma R - N (2 sigma' R + sigma R')` (degree 13);
//! - bending energy `integral kappa^2 ds = integral 4 R / sigma^3 dt`
//!   (adaptive Gauss-Kronrod, relative 1e-13);
//! - climb angle `gamma = asin(z' / sigma)`: critical points of `z'/sigma`
//!   from `z'' sigma - z' sigma'` (degree 7), and the bound check
//!   `z'^2 - sin^2(gamma_max) sigma^2 <= 0` from the roots of its derivative.
//!
//! Every polynomial is built for the generator scaled by a power of two
//! `k ~ 1 / max |A_k|` (exact), curvature and torsion scale back by `k^2`.

use super::crit::max_by_critical_points;
use super::curve::SpatialPH;
use super::quat::{cross3, dot3, Quat};
use super::roots::roots_unit;
use crate::quadrature;

/// Relative tolerance of the bending-energy quadrature.
pub const ENERGY_REL_TOL: f64 = 1e-13;

/// `|g_perp|` (normalised curve) at or below which the curve is straight
/// to round-off there: torsion 0.
pub const STRAIGHT_G_PERP: f64 = 1e-200;

/// A curve counts as singular (a stationary point: unbounded curvature)
/// when `min sigma < SINGULAR_SPEED_RATIO * max |A_k|^2` on [0, 1].
pub const SINGULAR_SPEED_RATIO: f64 = 1e-18;

fn pmul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut r = vec![0.0; a.len() + b.len() - 1];
    for (i, &x) in a.iter().enumerate() {
        for (j, &y) in b.iter().enumerate() {
            r[i + j] += x * y;
        }
    }
    r
}

fn padd(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut r = vec![0.0; a.len().max(b.len())];
    for (i, &x) in a.iter().enumerate() {
        r[i] += x;
    }
    for (i, &y) in b.iter().enumerate() {
        r[i] += y;
    }
    r
}

/// `a b` into a fixed array (`M >= A + B - 1`); the sizes are constants
/// so the products unroll.
fn mul_into<const A: usize, const B: usize, const M: usize>(a: &[f64; A], b: &[f64; B]) -> [f64; M] {
    const { assert!(M + 1 >= A + B) };
    let mut r = [0.0; M];
    for i in 0..A {
        for j in 0..B {
            r[i + j] += a[i] * b[j];
        }
    }
    r
}

/// The derivative of a fixed array, one coefficient shorter (`D + 1 = A`).
fn derivative<const A: usize, const D: usize>(a: &[f64; A]) -> [f64; D] {
    const { assert!(D + 1 == A) };
    std::array::from_fn(|k| a[k + 1] * (k + 1) as f64)
}

fn pscale(a: &[f64], s: f64) -> Vec<f64> {
    a.iter().map(|x| x * s).collect()
}

fn pder(a: &[f64]) -> Vec<f64> {
    if a.len() <= 1 {
        return vec![0.0];
    }
    (1..a.len()).map(|k| a[k] * k as f64).collect()
}

fn eval(c: &[f64], t: f64) -> f64 {
    crate::poly::eval(c, t)
}

/// A power of two close to `1 / max |A_k|` (1 for a zero generator).
fn pow2_normaliser(a: &[Quat; 3]) -> f64 {
    let m = a.iter().fold(0.0f64, |m, q| m.max(q.w.abs()).max(q.x.abs()).max(q.y.abs()).max(q.z.abs()));
    if !m.is_normal() {
        return 1.0;
    }
    let e = (((m.to_bits() >> 52) & 0x7ff) as i64 - 1023).clamp(-1000, 1000);
    f64::from_bits(((1023 - e) as u64) << 52)
}

/// The polynomials of one curve (power form, lowest first), normalised.
#[derive(Debug, Clone)]
pub struct Shape {
    /// The curve with its generator scaled by `k` (a power of two).
    pub norm: SpatialPH,
    /// `k^2`: curvature and torsion of the original are `k^2` times the
    /// normalised curve's.
    pub k2: f64,
    /// `sigma` (degree 4).
    pub sigma: [f64; 5],
    /// `g = vec(A* A')` by component, degree 2 each.
    pub g: [[f64; 3]; 3],
    /// `R = g_y^2 + g_z^2` (degree 4).
    pub r: [f64; 5],
    /// `N = (r' x r'') . r'''` (degree 6; see the module notes).
    pub n: [f64; 7],
    /// The hodograph by component (degree 4 each).
    pub h: [[f64; 5]; 3],
    /// Whether the speed has no zero on [0, 1] ([`Shape::is_regular`]).
    regular: bool,
    /// The curve as given (its maxima over two halves, [`super::ends`]).
    pub curve: SpatialPH,
    /// Whether an end's speed is below [`super::ends::SKEW_RATIO`] of the
    /// largest (the power forms lose digits next to it: the maxima are then
    /// taken over two halves, each in the power form at its outer end).
    pub skewed: bool,
}

impl Shape {
    pub fn new(c: &SpatialPH) -> Shape {
        Shape::with_skew_check(c, true)
    }

    /// [`Shape::new`]; `check_skew = false` for the halves of
    /// [`super::ends`] (already centred at their slow end).
    pub(super) fn with_skew_check(c: &SpatialPH, check_skew: bool) -> Shape {
        let k = pow2_normaliser(&c.a);
        let norm = SpatialPH { p0: [0.0; 3], a: c.a.map(|q| q.scale(k)) };
        let [b0, b1, b2] = norm.power_generator();
        let g0 = (b0.conj() * b1).vector();
        let g1 = (b0.conj() * b2).vector();
        let g2 = (b1.conj() * b2).vector();
        let g = [0, 1, 2].map(|i| [g0[i], 2.0 * g1[i], g2[i]]);
        let (ry, rz): ([f64; 5], [f64; 5]) = (mul_into(&g[1], &g[1]), mul_into(&g[2], &g[2]));
        let r = std::array::from_fn(|k| ry[k] + rz[k]);
        let hv = norm.hodograph();
        let h = [0, 1, 2].map(|i| [hv[0][i], hv[1][i], hv[2][i], hv[3][i], hv[4][i]]);
        let d2: [[f64; 4]; 3] = h.map(|x| derivative(&x));
        let d3: [[f64; 3]; 3] = d2.map(|x| derivative(&x));
        let mut n = [0.0f64; 7];
        for (i, j, l) in [(1, 2, 0), (2, 0, 1), (0, 1, 2)] {
            // (r' x r'')_l = r'_i r''_j - r'_j r''_i (degree 7), times r'''_l.
            let (a, b): ([f64; 8], [f64; 8]) = (mul_into(&h[i], &d2[j]), mul_into(&h[j], &d2[i]));
            let x: [f64; 8] = std::array::from_fn(|k| a[k] - b[k]);
            let y: [f64; 10] = mul_into(&x, &d3[l]);
            // Degrees 7 to 9 cancel in the sum (rounding noise): dropped.
            for k in 0..7 {
                n[k] += y[k];
            }
        }
        let sigma = norm.speed_poly();
        let regular = regular_speed(&norm, &sigma);
        let skewed = check_skew && super::ends::is_skewed(&norm);
        Shape { norm, k2: k * k, sigma, g, r, n, h, regular, curve: *c, skewed }
    }

    /// `|g_perp(t)|` of the normalised curve.
    fn g_perp(&self, t: f64) -> f64 {
        let (y, z) = (eval(&self.g[1], t), eval(&self.g[2], t));
        let n2 = y * y + z * z;
        // The normalised curve's values are O(1): the plain root unless
        // the squares under- or overflow.
        if n2 > 1e-280 && n2 < 1e280 {
            n2.sqrt()
        } else {
            y.hypot(z)
        }
    }

    /// Curvature (1/m, >= 0); `+inf` where the speed vanishes.
    pub fn curvature(&self, t: f64) -> f64 {
        let s = self.norm.speed(t);
        if !(s > 0.0) {
            return f64::INFINITY;
        }
        let k = 2.0 * self.g_perp(t) / (s * s) * self.k2;
        if k.is_finite() {
            k
        } else {
            f64::INFINITY
        }
    }

    /// Torsion (1/m, signed); 0 where the curve is straight to round-off
    /// (`r' x r'' = 0`: the torsion is undefined there and no twist is
    /// reported), `+-inf` where the speed vanishes.
    pub fn torsion(&self, t: f64) -> f64 {
        let (mut d1, mut d2, mut d3) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        for i in 0..3 {
            let h = &self.h[i];
            d1[i] = eval(h, t);
            d2[i] = (((4.0 * h[4]) * t + 3.0 * h[3]) * t + 2.0 * h[2]) * t + h[1];
            d3[i] = ((12.0 * h[4]) * t + 6.0 * h[3]) * t + 2.0 * h[2];
        }
        // |r' x r''| = 2 sigma |g_perp|, g from the generator's products:
        // 0 on a straight stretch up to subnormal rounding (normalised
        // units, generator ~ 1), where the cross product of the power-form
        // derivatives is rounding noise.
        if self.g_perp(t) <= STRAIGHT_G_PERP {
            return 0.0;
        }
        let c = cross3(d1, d2);
        let cc = dot3(c, c);
        let num = dot3(c, d3);
        if cc == 0.0 {
            return 0.0;
        }
        let tau = num / cc * self.k2;
        if tau.is_finite() {
            tau
        } else {
            tau.signum() * f64::INFINITY
        }
    }

    /// Least speed over [0, 1] relative to `max |A_k|^2` (normalised).
    pub fn speed_ratio(&self) -> f64 {
        let scale = self.norm.a.iter().fold(0.0f64, |m, q| m.max(q.norm_sqr()));
        least_quartic(&self.sigma, |t| self.norm.speed(t)).0 / scale
    }

    /// True when the speed has no zero on [0, 1].
    pub fn is_regular(&self) -> bool {
        self.regular
    }

    /// The parameter of least speed on [0, 1] (`sigma = |A(t)|^2`).
    fn least_speed(&self) -> f64 {
        least_quartic(&self.sigma, |t| self.norm.speed(t)).1
    }

    /// Exact max |kappa| (1/m) and a parameter where it is attained.
    pub fn max_curvature(&self) -> (f64, f64) {
        if self.skewed {
            return super::ends::two_sided(&self.curve, |s| s.max_curvature_direct());
        }
        self.max_curvature_direct()
    }

    fn max_curvature_direct(&self) -> (f64, f64) {
        if !self.is_regular() {
            return (f64::INFINITY, self.least_speed());
        }
        // kappa^2 = 4 k^4 R / sigma^4: kappa' has the sign of
        // m = R' sigma - 4 R sigma' (degree 7); its maxima are where m falls.
        let (dr, ds): ([f64; 4], [f64; 4]) = (derivative(&self.r), derivative(&self.sigma));
        let (a, b): ([f64; 8], [f64; 8]) = (mul_into(&dr, &self.sigma), mul_into(&self.r, &ds));
        let m: [f64; 8] = std::array::from_fn(|k| a[k] - 4.0 * b[k]);
        let mut best = (self.curvature(0.0), 0.0);
        let end = self.curvature(1.0);
        if end > best.0 {
            best = (end, 1.0);
        }
        let mut accept = |t: f64, _: i8| Some(self.curvature(t));
        max_by_critical_points(&m, |dir, _, _| dir <= 0, &mut accept, &mut best);
        best
    }

    /// Exact max |tau| (1/m) and a parameter where it is attained; `+inf`
    /// when the curve has a point of zero curvature (or of zero speed)
    /// where it twists.
    pub fn max_torsion(&self) -> (f64, f64) {
        if self.skewed {
            return super::ends::two_sided(&self.curve, |s| s.max_torsion_direct());
        }
        self.max_torsion_direct()
    }

    fn max_torsion_direct(&self) -> (f64, f64) {
        let nscale = self.n.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let sscale = self.sigma.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if nscale <= 1e-13 * sscale.powi(3).max(f64::MIN_POSITIVE) {
            return (0.0, 0.0); // planar to round-off
        }
        if !self.is_regular() {
            return (f64::INFINITY, self.least_speed());
        }
        // A zero of R (an inflection) with N != 0 there: unbounded.
        let rscale = self.r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        // R's Bernstein coefficients bound it from below: the roots of R'
        // are needed only when one of them is not clearly positive.
        let r = &self.r;
        let rb = [
            r[0],
            r[0] + r[1] / 4.0,
            r[0] + r[1] / 2.0 + r[2] / 6.0,
            r[0] + 0.75 * r[1] + 0.5 * r[2] + r[3] / 4.0,
            r.iter().sum::<f64>(),
        ];
        if rb.iter().any(|&v| !(v > 1e-20 * rscale)) {
            let rmin = least_quartic(r, |t| self.g_perp(t).powi(2));
            if rmin.0 <= 1e-24 * rscale {
                return (f64::INFINITY, rmin.1);
            }
        }
        // tau = k^2 N / (4 sigma^2 R): tau' has the sign of
        // m = N' sigma R - N (2 sigma' R + sigma R') (degree 13); the maxima
        // of |tau| are where m falls with N > 0 or rises with N < 0.
        let (dn, ds, dr): ([f64; 6], [f64; 4], [f64; 4]) =
            (derivative(&self.n), derivative(&self.sigma), derivative(r));
        let sr: [f64; 9] = mul_into(&self.sigma, r);
        let lhs: [f64; 14] = mul_into(&dn, &sr);
        let (x, y): ([f64; 8], [f64; 8]) = (mul_into(&ds, r), mul_into(&self.sigma, &dr));
        let inner: [f64; 8] = std::array::from_fn(|k| 2.0 * x[k] + y[k]);
        let rhs: [f64; 14] = mul_into(&self.n, &inner);
        let m: [f64; 14] = std::array::from_fn(|k| lhs[k] - rhs[k]);
        let mut best = (self.torsion(0.0).abs(), 0.0);
        let end = self.torsion(1.0).abs();
        if end > best.0 {
            best = (end, 1.0);
        }
        let mut accept = |t: f64, dir: i8| {
            let sign = eval(&self.n, t);
            if dir == 0 || (dir < 0 && sign > 0.0) || (dir > 0 && sign < 0.0) {
                Some(self.torsion(t).abs())
            } else {
                None
            }
        };
        // Where N has one sign on the whole of [0, 1] (all its Bernstein
        // coefficients of one sign), a sign change is refined only when it
        // can be a maximum of |tau| (the test `accept` makes at the root).
        // Its values at a bracket's ends would not do: N can change sign
        // twice inside (a sharp peak at an inflection was missed that way).
        let nb = super::crit::bernstein(&self.n);
        let sign = if nb.iter().all(|&v| v > 0.0) {
            1
        } else if nb.iter().all(|&v| v < 0.0) {
            -1
        } else {
            0
        };
        let wanted = |dir: i8, _: f64, _: f64| sign == 0 || (dir < 0) == (sign > 0);
        max_by_critical_points(&m, wanted, &mut accept, &mut best);
        best
    }

    /// Bending energy `integral kappa^2 ds` (1/m) with the quadrature's
    /// error bound; `+inf` for a singular curve that bends.
    pub fn bending_energy_with_error(&self, rel_tol: f64) -> (f64, f64) {
        if !self.is_regular() {
            let straight = self.r.iter().all(|v| *v == 0.0);
            return if straight { (0.0, 0.0) } else { (f64::INFINITY, 0.0) };
        }
        let f = |t: f64| {
            let s = self.norm.speed(t);
            let g = self.g_perp(t);
            4.0 * g * g / (s * s * s)
        };
        let q = quadrature::integrate(f, 0.0, 1.0, rel_tol, 0.0, 4096);
        (q.value * self.k2, q.error_bound * self.k2)
    }

    /// Climb (flight-path) angle `asin(z' / sigma)` (rad, up positive),
    /// computed as `atan2(z', |(x', y')|)` from `r'(t) = A(t) i A*(t)` with
    /// the generator in Bernstein form: every digit next to vertical flight
    /// (where `asin` of a ratio next to 1 keeps half of them) and next to a
    /// stationary point (where the power-form hodograph is rounding noise);
    /// at a stationary point the limit direction.
    pub fn climb_angle(&self, t: f64) -> f64 {
        let mut d = self.norm.a_at(t).sandwich(0);
        if d == [0.0; 3] || !d.iter().all(|v| v.is_finite()) {
            d = self.norm.tangent(t);
        }
        d[2].atan2(d[0].hypot(d[1]))
    }

    /// Exact max |gamma| (rad) and a parameter where it is attained.
    pub fn max_climb_angle(&self) -> (f64, f64) {
        if self.skewed {
            return super::ends::two_sided(&self.curve, |s| s.max_climb_angle_direct());
        }
        self.max_climb_angle_direct()
    }

    fn max_climb_angle_direct(&self) -> (f64, f64) {
        let z1 = self.h[2].to_vec();
        let m = padd(&pmul(&pder(&z1), &self.sigma), &pscale(&pmul(&z1, &pder(&self.sigma)), -1.0));
        let mut best = best_of(&m, |t| self.climb_angle(t).abs());
        if !self.is_regular() {
            // At a stationary point the direction is the limit: included.
            let t = self.least_speed();
            let g = self.climb_angle(t).abs();
            if g > best.0 {
                best = (g, t);
            }
        }
        best
    }

    /// The exact check `z'^2 - sin^2(gamma_max) sigma^2 <= 0` on [0, 1]:
    /// the polynomial's maximum over `max sigma_k^2` (<= 0 when the bound
    /// holds) and where it is attained.
    pub fn climb_excess(&self, gamma_max: f64) -> (f64, f64) {
        let z1 = self.h[2].to_vec();
        let s2 = gamma_max.sin().powi(2);
        let f = padd(&pmul(&z1, &z1), &pscale(&pmul(&self.sigma, &self.sigma), -s2));
        let scale = self.sigma.iter().fold(0.0f64, |m, v| m.max(v.abs())).powi(2);
        let (v, t) = best_of(&pder(&f), |t| eval(&f, t));
        (v / scale, t)
    }
}

/// Whether `sigma > SINGULAR_SPEED_RATIO max |A_k|^2` on [0, 1]: at once
/// when every Bernstein coefficient of sigma (a lower bound of it) is
/// clearly above the threshold, from the roots of sigma' otherwise.
fn regular_speed(norm: &SpatialPH, sigma: &[f64; 5]) -> bool {
    let scale = norm.a.iter().fold(0.0f64, |m, q| m.max(q.norm_sqr()));
    let lo = norm.speed_bernstein().iter().fold(f64::INFINITY, |m, &v| m.min(v));
    if lo > 1e-12 * scale {
        return true;
    }
    // sigma from the generator, |A(t)|^2: exactly 0 where A vanishes (the
    // power form at t = 1 is a rounded sum of five terms).
    least_quartic(sigma, |t| norm.speed(t)).0 / scale > SINGULAR_SPEED_RATIO
}

/// The least value on [0, 1] of the quartic `p` (power form), evaluated by
/// `f` (a more accurate form of the same polynomial), and where: at an end
/// or where `p'` rises through zero (no allocation).
fn least_quartic(p: &[f64; 5], f: impl Fn(f64) -> f64) -> (f64, f64) {
    let (v0, v1) = (f(0.0), f(1.0));
    let mut neg = if v1 < v0 { (-v1, 1.0) } else { (-v0, 0.0) };
    let d: [f64; 4] = derivative(p);
    let mut accept = |t: f64, _: i8| Some(-f(t));
    max_by_critical_points(&d, |dir, _, _| dir >= 0, &mut accept, &mut neg);
    (-neg.0, neg.1)
}

/// The largest `f` over the ends and the roots of `m` in [0, 1].
fn best_of(m: &[f64], f: impl Fn(f64) -> f64) -> (f64, f64) {
    let mut best = (f(0.0), 0.0);
    for t in roots_unit(m).into_iter().chain([1.0]) {
        let v = f(t);
        if v > best.0 {
            best = (v, t);
        }
    }
    best
}

#[cfg(test)]
#[path = "metrics_tests.rs"]
mod tests;
