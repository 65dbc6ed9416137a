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
//!   `z'^2 - sin^2(gamma_max) sigma^2 <= 0` from the roots of its derivative
//!   (`metrics_climb.rs`).
//!
//! Every polynomial is built for the generator scaled by a power of two
//! `k ~ 1 / max |A_k|` (exact), curvature and torsion scale back by `k^2`.
//! The polynomials are in power form about `t = 0`; pointwise values come
//! from the generator in Bernstein form, and a maximum that the power forms
//! cannot resolve is taken over two halves ([`super::ends`]).

use super::crit::max_by_critical_points;
use super::curve::SpatialPH;
use super::quat::{add3, cross3, dot3, norm3, scale3, sub3, vec_i, Quat, V3};
use crate::quadrature;

/// Relative tolerance of the bending-energy quadrature.
pub const ENERGY_REL_TOL: f64 = 1e-13;

/// `|g_perp|` (normalised curve) at or below which the curve is straight
/// to round-off there: torsion 0.
pub const STRAIGHT_G_PERP: f64 = 1e-200;

/// A maximum whose value could move by more than this (relative) within
/// its critical point's parameter uncertainty ([`max_by_critical_points`])
/// is taken again over the two halves of [`super::ends`], each in a power
/// form centred at its end.
pub const ROOT_VALUE_RTOL: f64 = 1e-11;

/// Relative volume of three control-polygon legs below which they are
/// coplanar ([`is_planar`]).
pub const PLANAR_RTOL: f64 = 1e-13;

/// A curve counts as singular (a stationary point: unbounded curvature)
/// when `min sigma < SINGULAR_SPEED_RATIO * max |A_k|^2` on [0, 1].
pub const SINGULAR_SPEED_RATIO: f64 = 1e-18;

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

    /// `|g_perp(t)|` of the normalised curve, `g = vec(A* A')` from `A(t)`
    /// and `A'(t)` in Bernstein form: next to a slow end the power form's
    /// terms cancel (the spatial fuzz target's find: a curvature at t = 1
    /// 1.2e-9 above the maximum taken over the halves).
    fn g_perp(&self, t: f64) -> f64 {
        let [a0, a1, a2] = self.norm.a;
        let s = 1.0 - t;
        let a = a0.scale(s * s) + a1.scale(2.0 * s * t) + a2.scale(t * t);
        let da = (a1 - a0).scale(2.0 * s) + (a2 - a1).scale(2.0 * t);
        let g = (a.conj() * da).vector();
        let (y, z) = (g[1], g[2]);
        let n2 = y * y + z * z;
        // The normalised curve's values are O(1): the plain root unless
        // the squares under- or overflow.
        if n2 > 1e-280 && n2 < 1e280 {
            n2.sqrt()
        } else {
            y.hypot(z)
        }
    }

    /// `|g_perp(t)|` from the power form of `g` (the generator's products
    /// `b_i* b_j`, exact cancellations kept: exactly 0 on a straight line).
    fn g_perp_power(&self, t: f64) -> f64 {
        eval(&self.g[1], t).hypot(eval(&self.g[2], t))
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
        // The derivatives from A, A', A'' in Bernstein form (accurate next to
        // a slow end, where the power-form hodograph's terms cancel):
        // r' = A i A*, r'' = 2 vec(A' i A*), r''' = 2 vec(A'' i A*) + 2 A' i A'*.
        let [a0, a1, a2] = self.norm.a;
        let s = 1.0 - t;
        let a = a0.scale(s * s) + a1.scale(2.0 * s * t) + a2.scale(t * t);
        let da = (a1 - a0).scale(2.0 * s) + (a2 - a1).scale(2.0 * t);
        let dda = (a0 - a1.scale(2.0) + a2).scale(2.0);
        let d1 = vec_i(a, a);
        let d2 = scale3(vec_i(da, a), 2.0);
        let d3 = add3(scale3(vec_i(dda, a), 2.0), scale3(vec_i(da, da), 2.0));
        // |r' x r''| = 2 sigma |g_perp|, g from the generator's products in
        // power form: 0 on a straight stretch up to subnormal rounding (normalised
        // units, generator ~ 1), where the cross product of the power-form
        // derivatives is rounding noise.
        if self.g_perp_power(t) <= STRAIGHT_G_PERP {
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
        let (best, dt) = if self.skewed { ((0.0, 0.0), f64::INFINITY) } else { self.max_curvature_direct() };
        if dt > ROOT_VALUE_RTOL {
            return super::ends::two_sided(&self.curve, |s| s.max_curvature_direct().0);
        }
        best
    }

    /// The maximum and how well it is known ([`max_by_critical_points`]).
    fn max_curvature_direct(&self) -> ((f64, f64), f64) {
        if !self.is_regular() {
            return ((f64::INFINITY, self.least_speed()), 0.0);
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
        let dt = max_by_critical_points(&m, |dir, _, _| dir <= 0, &mut accept, &mut best);
        (best, dt)
    }

    /// Exact max |tau| (1/m) and a parameter where it is attained; `+inf`
    /// when the curve has a point of zero curvature (or of zero speed)
    /// where it twists.
    pub fn max_torsion(&self) -> (f64, f64) {
        let (best, dt) = if self.skewed { ((0.0, 0.0), f64::INFINITY) } else { self.max_torsion_direct() };
        if dt > ROOT_VALUE_RTOL {
            return super::ends::two_sided(&self.curve, |s| s.max_torsion_direct().0);
        }
        best
    }

    /// The maximum and how well it is known ([`max_by_critical_points`]).
    fn max_torsion_direct(&self) -> ((f64, f64), f64) {
        if is_planar(&self.norm) {
            return ((0.0, 0.0), 0.0); // planar to round-off
        }
        if !self.is_regular() {
            return ((f64::INFINITY, self.least_speed()), 0.0);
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
                return ((f64::INFINITY, rmin.1), 0.0);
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
        let dt = max_by_critical_points(&m, wanted, &mut accept, &mut best);
        (best, dt)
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
}

/// Whether the curve is planar to round-off: every triple of its control
/// polygon's legs spans a volume below [`PLANAR_RTOL`] of the product of
/// their lengths (scale-free per triple: a global scale missed the twist
/// at a slow end, where the torsion numerator is small in absolute terms
/// but the torsion is not; a spatial fuzz find).
fn is_planar(c: &SpatialPH) -> bool {
    let p = c.control_points();
    let legs: [V3; 5] = std::array::from_fn(|k| sub3(p[k + 1], p[k]));
    let norms = legs.map(norm3);
    for i in 0..5 {
        for j in i + 1..5 {
            for k in j + 1..5 {
                let scale = norms[i] * norms[j] * norms[k];
                if scale > 0.0 && dot3(cross3(legs[i], legs[j]), legs[k]).abs() > PLANAR_RTOL * scale {
                    return false;
                }
            }
        }
    }
    true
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

#[path = "metrics_climb.rs"]
mod climb;

#[cfg(test)]
#[path = "metrics_tests.rs"]
mod tests;
