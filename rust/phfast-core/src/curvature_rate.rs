//! The curvature rate `dkappa/ds` (1/m^2) of a PH quintic and its exact
//! maximum over the curve.
//!
//! With `kappa = 2 N / sigma^2` (see [`crate::quintic`]; `N = Im(conj w w')`,
//! `sigma = |w|^2`), `dkappa/ds = (dkappa/dt) / sigma = 2 M / sigma^4` with
//! `M = N' sigma - 2 N sigma'` (degree <= 5). Its extrema are where
//! `(M / sigma^4)' = 0`, i.e. at the real roots of
//! `P = M' sigma - 4 M sigma'` (degree <= 8, within [`poly::MAX_DEGREE`]):
//! the maximum of `|dkappa/ds|` is the largest value at the ends and at
//! those roots — found exactly, not sampled.
//!
//! A vehicle in a coordinated turn banks by `tan(phi) = V^2 kappa / g`, so
//! at speed `V` its bank-angle (roll) rate is about `(V^3 / g) dkappa/ds`
//! rad/s for small bank angles.

use crate::poly;
use crate::quintic::{generator_crosses, least_speed_param, pow2_normaliser, Derived, PlanarPH};
use crate::turning::certainly_regular;
use crate::C;

/// `dkappa/ds` at many parameters of one curve: the power-of-two
/// normalisation and the generator crosses are computed once.
///
/// Every factor is evaluated pointwise from the Bernstein form of `w` and
/// the FMA-accurate crosses of the generators (as [`crate::quintic::curvature_at`]
/// does): expanded power-form polynomials would cancel near a slow point,
/// and `N` from `w(t)`, `w'(t)` would lose a nearly straight curve's bend.
#[derive(Debug, Clone, Copy)]
pub struct CurvatureRateEval {
    /// `w` scaled by a power of two near `1 / max |w_k|` (exact): no under-
    /// or overflow in `sigma^4`; the curve scales by `k^2`, the rate by `k^-4`.
    wn: [C; 3],
    crosses: [f64; 3],
    k2: f64,
}

/// Pointwise values of the factors of `dkappa/ds` and of `P` at one `t`.
struct Factors {
    sigma: f64,
    m: f64,
    p: f64,
}

impl CurvatureRateEval {
    pub fn new(w: &[C; 3]) -> Self {
        let k = pow2_normaliser(w);
        let wn = [w[0] * k, w[1] * k, w[2] * k];
        CurvatureRateEval { wn, crosses: generator_crosses(&wn), k2: k * k }
    }

    fn factors(&self, t: f64) -> Factors {
        let [w0, w1, w2] = self.wn;
        let [c01, c02, c12] = self.crosses;
        let s = 1.0 - t;
        let w = w0 * (s * s) + w1 * (2.0 * s * t) + w2 * (t * t);
        let dw = ((w1 - w0) * s + (w2 - w1) * t) * 2.0;
        let ddw = (w0 - w1 * 2.0 + w2) * 2.0;
        let sigma = w.norm_sqr();
        let dsigma = 2.0 * (w.conj() * dw).re;
        let ddsigma = 2.0 * (dw.norm_sqr() + (w.conj() * ddw).re);
        // N = 2 [c01 s^2 + c02 s t + c12 t^2] and its derivatives, from the
        // crosses (errors relative to N's own size, however straight).
        let n = 2.0 * (c01 * (s * s) + c02 * (s * t) + c12 * (t * t));
        let dn = 2.0 * ((c02 - 2.0 * c01) * s + (2.0 * c12 - c02) * t);
        let ddn = 4.0 * (c01 - c02 + c12);
        let m = dn * sigma - 2.0 * n * dsigma;
        let dm = ddn * sigma - dn * dsigma - 2.0 * n * ddsigma;
        Factors { sigma, m, p: dm * sigma - 4.0 * m * dsigma }
    }

    /// Signed `dkappa/ds` (1/m^2) at `t`; `+inf` at a stationary point (as
    /// the curvature there), `±inf` where it exceeds f64's range.
    pub fn at(&self, t: f64) -> f64 {
        self.rate_of(&self.factors(t))
    }

    /// [`at`](Self::at) from the factors at `t`.
    fn rate_of(&self, f: &Factors) -> f64 {
        let s2 = f.sigma * f.sigma;
        let s4 = s2 * s2;
        if !(s4 > 0.0) {
            return f64::INFINITY;
        }
        let rate = 2.0 * f.m / s4 * self.k2 * self.k2;
        if rate.is_finite() {
            rate
        } else {
            rate.signum() * f64::INFINITY
        }
    }
}

/// `P = M' sigma - 4 M sigma'` in power form (lowest first) from the power
/// forms of `N` and `sigma`.
fn critical_polynomial(der: &Derived) -> [f64; 9] {
    let (n, d) = (der.n, der.d);
    let dn = [n[1], 2.0 * n[2]];
    let dd = [d[1], 2.0 * d[2], 3.0 * d[3], 4.0 * d[4]];
    let mut m = [0.0f64; 6];
    mul_add_into(&mut m, &dn, &d, 1.0);
    mul_add_into(&mut m, &n, &dd, -2.0);
    let dm = [m[1], 2.0 * m[2], 3.0 * m[3], 4.0 * m[4], 5.0 * m[5]];
    let mut p = [0.0f64; 9];
    mul_add_into(&mut p, &dm, &d, 1.0);
    mul_add_into(&mut p, &m, &dd, -4.0);
    p
}

/// `out += f a b` (polynomial product, power form).
fn mul_add_into(out: &mut [f64], a: &[f64], b: &[f64], f: f64) {
    for (i, &x) in a.iter().enumerate() {
        for (j, &y) in b.iter().enumerate() {
            out[i + j] += f * x * y;
        }
    }
}

impl PlanarPH {
    /// Signed curvature rate `dkappa/ds` (1/m^2) at `t`: positive where the
    /// curvature grows along the curve. `+inf` at a stationary point.
    pub fn curvature_rate(&self, t: f64) -> f64 {
        CurvatureRateEval::new(&self.w).at(t)
    }

    /// Exact maximum of `|dkappa/ds|` over [0, 1] (1/m^2) and a parameter
    /// where it is attained. A singular curve (through a stationary point)
    /// gives `+inf` at its slowest parameter, unless it is straight: 0.
    ///
    /// The roots of `P` come from its power form, which near a slow point
    /// carries errors relative to the largest speed; each is polished by
    /// Newton steps on the pointwise `P` (accurate there), and the larger of
    /// the two values kept — both are values of the curve's own rate, so
    /// the polish can only bring the result closer to the maximum.
    pub fn max_curvature_rate(&self) -> (f64, f64) {
        let eval = CurvatureRateEval::new(&self.w);
        if !(certainly_regular(&eval.wn, &eval.crosses) || self.is_regular()) {
            if self.is_straight() {
                return (0.0, 0.0);
            }
            return (f64::INFINITY, least_speed_param(&self.derived()));
        }
        // P of the normalised curve (same roots): its coefficients, of the
        // order |w|^10, stay in range for every accepted curve size.
        let p = critical_polynomial(&PlanarPH { p0: C::new(0.0, 0.0), w: eval.wn }.derived());
        let dp: [f64; 8] = std::array::from_fn(|k| (k + 1) as f64 * p[k + 1]);
        let mut best = (eval.at(0.0).abs(), 0.0);
        let mut consider = |t: f64, f: &Factors| {
            let v = eval.rate_of(f).abs();
            if v > best.0 {
                best = (v, t);
            }
        };
        consider(1.0, &eval.factors(1.0));
        for &root in poly::roots_in(&p, 0.0, 1.0).as_slice() {
            // The factors at `t` serve both its value and its Newton step.
            let mut t = root;
            let mut f = eval.factors(t);
            consider(t, &f);
            for step in 0..3 {
                if step > 0 {
                    f = eval.factors(t);
                }
                let slope = poly::eval(&dp, t);
                let next = t - f.p / slope;
                if !(slope != 0.0 && (0.0..=1.0).contains(&next)) || next == t {
                    break;
                }
                t = next;
                if step == 2 {
                    f = eval.factors(t);
                }
            }
            consider(t, &f);
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(w: [(f64, f64); 3]) -> PlanarPH {
        PlanarPH::new(C::new(0.3, -0.2), w.map(|(x, y)| C::new(x, y))).unwrap()
    }

    fn samples() -> Vec<PlanarPH> {
        vec![
            curve([(1.0, 0.5), (0.2, 1.3), (-0.7, 0.9)]),
            curve([(2.0, 0.1), (-0.4, 0.8), (1.5, -0.3)]),
            // slow in the middle (min |w| / max |w| about 1e-2)
            curve([(1.0, 0.0), (-0.99, 0.02), (1.0, 0.05)]),
        ]
    }

    /// dkappa/ds by central differences of the curvature in t, over the speed.
    fn fd_rate(c: &PlanarPH, t: f64) -> f64 {
        let h = 1e-5;
        (c.curvature(t + h) - c.curvature(t - h)) / (2.0 * h) / c.speed(t)
    }

    fn dense_max(c: &PlanarPH) -> f64 {
        (0..=100_000).map(|i| c.curvature_rate(i as f64 / 100_000.0).abs()).fold(0.0, f64::max)
    }

    #[test]
    fn rate_matches_finite_differences_of_curvature() {
        for c in samples() {
            let scale = dense_max(&c);
            for i in 1..20 {
                let t = i as f64 / 20.0;
                let (exact, fd) = (c.curvature_rate(t), fd_rate(&c, t));
                assert!((exact - fd).abs() <= 1e-6 * scale, "t = {t}: {exact} vs {fd}");
            }
        }
    }

    #[test]
    fn max_rate_bounds_dense_sampling_and_is_attained() {
        for c in samples() {
            let (vmax, tmax) = c.max_curvature_rate();
            let dense = dense_max(&c);
            assert!(vmax >= dense * (1.0 - 1e-12), "{vmax} < {dense}");
            assert!(vmax <= dense * (1.0 + 1e-6), "{vmax} >> {dense}");
            assert_eq!(c.curvature_rate(tmax).abs(), vmax);
        }
    }

    #[test]
    fn max_rate_near_a_cusp_is_polished() {
        // w = (t - z1)(t - z2) with z1 = 0.4 + 4e-6 i: min |w| / max |w_k|
        // about 4e-6, |dkappa/ds| peaks within 1e-5 of t = 0.4. The power-form
        // roots alone fall 7e-5 short here (6 % on a similar curve).
        let (z1, z2) = (C::new(0.4, 4e-6), C::new(-1.3, 0.7));
        let (a0, a1) = (z1 * z2, -(z1 + z2));
        let c = PlanarPH::new(C::new(0.0, 0.0), [a0, a0 + a1 * 0.5, a0 + a1 + C::new(1.0, 0.0)]).unwrap();
        assert!(c.is_regular());
        let (vmax, tmax) = c.max_curvature_rate();
        let dense = (0..=200_000).map(|i| c.curvature_rate(0.4 + (i as f64 - 1e5) * 1e-9).abs()).fold(0.0, f64::max);
        assert!(vmax >= dense * (1.0 - 1e-9) && vmax <= dense * (1.0 + 1e-6), "{vmax} vs {dense}");
        assert!((tmax - 0.4).abs() < 1e-4);
    }

    #[test]
    fn scaling_and_reversal() {
        // A similarity by lambda scales dkappa/ds by 1/lambda^2 (the
        // normaliser keeps huge and tiny curves in range); reversal keeps it:
        // kappa and s both change sign.
        for c in samples() {
            let (v, _) = c.max_curvature_rate();
            for lambda in [1e-40, 3.0, 1e40] {
                let big = c.transformed(C::new(0.0, lambda), C::new(0.0, 0.0));
                let (vb, _) = big.max_curvature_rate();
                assert!((vb * lambda * lambda - v).abs() <= 1e-12 * v, "lambda = {lambda}: {vb} vs {v}");
            }
            let r = c.reversed();
            assert!((r.max_curvature_rate().0 - v).abs() <= 1e-12 * v);
            for i in 0..=10 {
                let t = i as f64 / 10.0;
                assert!((r.curvature_rate(1.0 - t) - c.curvature_rate(t)).abs() <= 1e-12 * v);
            }
        }
    }

    #[test]
    fn straight_is_zero_and_cusp_is_unbounded() {
        let line = curve([(1.0, 0.0), (2.0, 0.0), (1.5, 0.0)]);
        assert_eq!(line.max_curvature_rate().0, 0.0);
        assert_eq!(line.curvature_rate(0.3), 0.0);
        // w(t) = 1 - 2t: a straight line with a stop at t = 1/2.
        let stop = curve([(1.0, 0.0), (0.0, 0.0), (-1.0, 0.0)]);
        assert_eq!(stop.max_curvature_rate().0, 0.0);
        // w(1/2) = 0 but not straight: a cusp.
        let cusp = curve([(1.0, 0.0), (0.0, -0.25), (-1.0, 0.5)]);
        let (v, t) = cusp.max_curvature_rate();
        assert_eq!(v, f64::INFINITY);
        assert!((t - 0.5).abs() < 0.1, "{t}");
        assert_eq!(cusp.curvature_rate(0.5), f64::INFINITY);
    }

    #[test]
    fn certainly_regular_implies_is_regular() {
        // Deterministic LCG: random generators, near-stops and collinear ones.
        let mut s: u64 = 99;
        let mut rnd = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((s >> 11) as f64) / ((1u64 << 53) as f64) * 2.0 - 1.0
        };
        let (mut certified, mut total) = (0, 0);
        for i in 0..20_000 {
            let mut w: [C; 3] = std::array::from_fn(|_| C::new(rnd(), rnd()));
            if i % 3 == 1 {
                // w(t0) = 0 up to a tiny offset: through (or next to) a stop
                let t0 = 0.5 * (rnd() + 1.0);
                let (s0, off) = (1.0 - t0, C::new(rnd(), rnd()) * 10f64.powf(-12.0 * rnd().abs()));
                w[1] = (off - w[0] * (s0 * s0) - w[2] * (t0 * t0)) / (2.0 * s0 * t0);
            } else if i % 3 == 2 {
                let u = w[0];
                w = [u * rnd(), u * rnd(), u * rnd()];
            }
            let Ok(c) = PlanarPH::new(C::new(0.0, 0.0), w) else { continue };
            let eval = CurvatureRateEval::new(&c.w);
            total += 1;
            if certainly_regular(&eval.wn, &eval.crosses) {
                certified += 1;
                assert!(c.is_regular(), "{:?}", c.w);
            }
        }
        assert!(certified > total / 4 && certified < total, "{certified} of {total}");
    }

    #[test]
    fn critical_polynomial_power_form_matches_pointwise() {
        // The power form of P agrees with the pointwise P (two independent
        // constructions of the same polynomial).
        for c in samples() {
            let eval = CurvatureRateEval::new(&c.w);
            let p = critical_polynomial(&PlanarPH { p0: C::new(0.0, 0.0), w: eval.wn }.derived());
            let scale = p.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for i in 0..=10 {
                let t = i as f64 / 10.0;
                assert!((poly::eval(&p, t) - eval.factors(t).p).abs() <= 1e-12 * scale);
            }
        }
    }
}
