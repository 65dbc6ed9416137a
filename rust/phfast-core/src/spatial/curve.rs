//! The spatial PH quintic `(p0, A0, A1, A2)`: `r'(t) = A(t) i A*(t)` with the
//! quaternion quadratic `A(t) = A0 (1-t)^2 + 2 A1 (1-t) t + A2 t^2`; its
//! control points, points, derivatives, parametric speed `sigma = |A|^2`
//! (a quartic) and its exact arc length.

use super::quat::{add3, scale3, vec_i, Quat, V3};
use crate::error::{invalid, PhResult};
use crate::poly;

/// A spatial Pythagorean-hodograph quintic (lengths in m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialPH {
    /// Start point `r(0)` (m).
    pub p0: V3,
    /// Bernstein coefficients of the quaternion generator `A(t)`.
    pub a: [Quat; 3],
}

impl SpatialPH {
    /// Builds a curve, refusing non-finite data, an identically zero
    /// generator and control points that overflow.
    pub fn new(p0: V3, a: [Quat; 3]) -> PhResult<Self> {
        for (k, v) in p0.iter().enumerate() {
            if !v.is_finite() {
                return invalid(format!("p0[{k}] must be finite, got {v}"));
            }
            if v.abs() > crate::hermite::MAX_COORD {
                return invalid(format!(
                    "p0[{k}] = {v:e} is beyond the supported magnitude {:e}",
                    crate::hermite::MAX_COORD
                ));
            }
        }
        for (k, q) in a.iter().enumerate() {
            if !q.is_finite() {
                return invalid(format!("A{k} must be finite, got {q:?}"));
            }
        }
        if a.iter().all(|q| q.norm_sqr() == 0.0) {
            return invalid("A must not be identically zero (the curve would be a point)");
        }
        let c = SpatialPH { p0, a };
        if c.control_points().iter().flatten().any(|v| !v.is_finite()) {
            return invalid("A: the curve's control points overflow float64");
        }
        Ok(c)
    }

    /// Power-form coefficients of `A(t) = b0 + b1 t + b2 t^2`.
    pub fn power_generator(&self) -> [Quat; 3] {
        let [a0, a1, a2] = self.a;
        [a0, (a1 - a0).scale(2.0), a0 - a1.scale(2.0) + a2]
    }

    /// Power-form coefficients `h[k]` of the hodograph `r'(t) = sum h[k] t^k`.
    pub fn hodograph(&self) -> [V3; 5] {
        let [b0, b1, b2] = self.power_generator();
        [
            vec_i(b0, b0),
            scale3(vec_i(b0, b1), 2.0),
            add3(vec_i(b1, b1), scale3(vec_i(b0, b2), 2.0)),
            scale3(vec_i(b1, b2), 2.0),
            vec_i(b2, b2),
        ]
    }

    /// The six Bezier control points (m).
    pub fn control_points(&self) -> [V3; 6] {
        let [a0, a1, a2] = self.a;
        let steps = [
            scale3(vec_i(a0, a0), 0.2),
            scale3(vec_i(a0, a1), 0.2),
            scale3(add3(scale3(vec_i(a1, a1), 2.0), vec_i(a0, a2)), 1.0 / 15.0),
            scale3(vec_i(a1, a2), 0.2),
            scale3(vec_i(a2, a2), 0.2),
        ];
        let mut p = [self.p0; 6];
        for k in 0..5 {
            p[k + 1] = add3(p[k], steps[k]);
        }
        p
    }

    /// End point `r(1)` (m).
    pub fn end_point(&self) -> V3 {
        self.control_points()[5]
    }

    /// Generator value `A(t)`.
    pub fn a_at(&self, t: f64) -> Quat {
        let s = 1.0 - t;
        self.a[0].scale(s * s) + self.a[1].scale(2.0 * s * t) + self.a[2].scale(t * t)
    }

    /// Point `r(t)` (m) by de Casteljau on the control points.
    pub fn point(&self, t: f64) -> V3 {
        let mut q = self.control_points();
        for r in (1..6).rev() {
            for i in 0..r {
                for c in 0..3 {
                    q[i][c] += (q[i + 1][c] - q[i][c]) * t;
                }
            }
        }
        q[0]
    }

    /// Derivative of order `k` at `t` (order 0 is the point; above 5 zero).
    pub fn derivative(&self, t: f64, order: usize) -> V3 {
        match order {
            0 => self.point(t),
            1 => self.a_at(t).sandwich(0),
            k if k > 5 => [0.0; 3],
            k => {
                let h = self.hodograph();
                // d^(k-1)/dt^(k-1) of sum h_j t^j
                let m = k - 1;
                let mut acc = [0.0; 3];
                for j in (m..5).rev() {
                    let mut f = 1.0;
                    for q in (j - m + 1)..=j {
                        f *= q as f64;
                    }
                    for c in 0..3 {
                        acc[c] = acc[c] * t + h[j][c] * f;
                    }
                }
                acc
            }
        }
    }

    /// Power-form coefficients of the parametric speed `sigma = |A|^2`
    /// (m per unit t), lowest first.
    pub fn speed_poly(&self) -> [f64; 5] {
        let [b0, b1, b2] = self.power_generator();
        [b0.norm_sqr(), 2.0 * b0.dot(b1), b1.norm_sqr() + 2.0 * b0.dot(b2), 2.0 * b1.dot(b2), b2.norm_sqr()]
    }

    /// Parametric speed `sigma(t) = |A(t)|^2 = |r'(t)|` (m per unit t).
    pub fn speed(&self, t: f64) -> f64 {
        self.a_at(t).norm_sqr()
    }

    /// Bernstein coefficients of `sigma` (degree 4).
    pub fn speed_bernstein(&self) -> [f64; 5] {
        let [a0, a1, a2] = self.a;
        [a0.norm_sqr(), a0.dot(a1), (2.0 * a1.norm_sqr() + a0.dot(a2)) / 3.0, a1.dot(a2), a2.norm_sqr()]
    }

    /// Exact total arc length (m): the mean of sigma's Bernstein coefficients.
    pub fn length(&self) -> f64 {
        self.speed_bernstein().iter().sum::<f64>() / 5.0
    }

    /// Arc length from 0 to `t` (m), exact (`t` clamped to [0, 1]).
    pub fn arc_length(&self, t: f64) -> f64 {
        let t = t.clamp(0.0, 1.0);
        let d = self.speed_poly();
        poly::eval(&[0.0, d[0], d[1] / 2.0, d[2] / 3.0, d[3] / 4.0, d[4] / 5.0], t)
    }

    /// The parameter where the arc length is `s` (m, clamped to [0, length]):
    /// safeguarded Newton in a bisection bracket on the quintic `s(t)`.
    pub fn param_at_length(&self, s: f64) -> f64 {
        let total = self.length();
        if !(s > 0.0) {
            return 0.0;
        }
        if s >= total {
            return 1.0;
        }
        let d = self.speed_poly();
        let c = [0.0, d[0], d[1] / 2.0, d[2] / 3.0, d[3] / 4.0, d[4] / 5.0];
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        let mut t = s / total;
        for _ in 0..200 {
            let f = poly::eval(&c, t) - s;
            if f == 0.0 {
                return t;
            }
            if f > 0.0 {
                hi = t;
            } else {
                lo = t;
            }
            let sp = poly::eval(&d, t);
            let newton = if sp > 0.0 { t - f / sp } else { f64::NAN };
            let next = if newton >= lo && newton <= hi { newton } else { 0.5 * (lo + hi) };
            if (next - t).abs() <= 4.0 * f64::EPSILON || hi - lo <= 4.0 * f64::EPSILON {
                return next;
            }
            t = next;
        }
        t
    }

    /// Unit tangent `r' / |r'|` at `t`; where the speed vanishes, the limit
    /// along the next non-zero derivative. Where the generator is exactly 0
    /// (an end with `A0 = 0` or `A2 = 0`), `A(u) ~ A^(m) (u - t)^m / m!`
    /// gives `r'(u) ~ A^(m) i A^(m)* (u - t)^(2m)`: the limit from either
    /// side is the direction of `A^(m) i A^(m)*` (the power-form hodograph's
    /// derivatives there are rounding noise of the cancelling terms).
    pub fn tangent(&self, t: f64) -> V3 {
        if self.a_at(t).norm_sqr() == 0.0 {
            let s = 1.0 - t;
            let [a0, a1, a2] = self.a;
            for q in [(a1 - a0).scale(2.0 * s) + (a2 - a1).scale(2.0 * t), (a0 - a1.scale(2.0) + a2).scale(2.0)] {
                let n = q.norm_sqr();
                if n > 0.0 && n.is_finite() {
                    let u = q.scale(1.0 / n.sqrt());
                    return u.sandwich(0);
                }
            }
        }
        for order in 1..=3 {
            let d = self.derivative(t, order);
            let n = super::quat::norm3(d);
            if n > 0.0 && n.is_finite() {
                return scale3(d, 1.0 / n);
            }
        }
        [1.0, 0.0, 0.0]
    }

    /// The piece `r(t0 + (t1 - t0) u)`, `u` in [0, 1], as a curve of its own:
    /// the generator's blossom values `A(t0), A(t0, t1), A(t1)` times
    /// `sqrt(t1 - t0)` (`0 <= t0 < t1 <= 1`).
    pub fn sub_curve(&self, t0: f64, t1: f64) -> SpatialPH {
        let [a0, a1, a2] = self.a;
        let blossom = |s: f64, t: f64| {
            a0.scale((1.0 - s) * (1.0 - t)) + a1.scale((1.0 - s) * t + s * (1.0 - t)) + a2.scale(s * t)
        };
        let h = (t1 - t0).sqrt();
        SpatialPH {
            p0: self.point(t0),
            a: [blossom(t0, t0).scale(h), blossom(t0, t1).scale(h), blossom(t1, t1).scale(h)],
        }
    }

    /// The same curve traversed backwards, `r(1 - t)`: `A(1-t) k` reversed
    /// (`k i k* = -i`).
    pub fn reversed(&self) -> SpatialPH {
        let k = Quat::new(0.0, 0.0, 0.0, 1.0);
        SpatialPH { p0: self.end_point(), a: [self.a[2] * k, self.a[1] * k, self.a[0] * k] }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature;

    pub(crate) fn sample() -> SpatialPH {
        SpatialPH::new(
            [0.3, -0.2, 1.0],
            [Quat::new(1.0, 0.5, -0.3, 0.2), Quat::new(0.2, 1.3, 0.4, -0.6), Quat::new(-0.7, 0.9, 0.1, 0.8)],
        )
        .unwrap()
    }

    #[test]
    fn hodograph_is_the_derivative_of_the_bezier_form() {
        let c = sample();
        let p = c.control_points();
        for i in 0..=10 {
            let t = i as f64 / 10.0;
            // Bezier derivative: 5 sum (p_{k+1} - p_k) B^4_k
            let mut d = [0.0; 3];
            for k in 0..5 {
                let b = crate::poly::PASCAL[4][k] * t.powi(k as i32) * (1.0 - t).powi(4 - k as i32);
                for j in 0..3 {
                    d[j] += 5.0 * (p[k + 1][j] - p[k][j]) * b;
                }
            }
            let h = c.derivative(t, 1);
            let h2 = c.hodograph();
            for j in 0..3 {
                assert!((d[j] - h[j]).abs() < 1e-13);
                let pw: f64 = (0..5).map(|k| h2[k][j] * t.powi(k as i32)).sum();
                assert!((pw - h[j]).abs() < 1e-13);
            }
            let n = super::super::quat::norm3(h);
            assert!((n - c.speed(t)).abs() < 1e-13);
        }
    }

    #[test]
    fn length_and_inverse() {
        let c = sample();
        let q = quadrature::integrate(|t| super::super::quat::norm3(c.derivative(t, 1)), 0.0, 1.0, 1e-15, 0.0, 200);
        assert!((q.value - c.length()).abs() < 1e-13 * c.length());
        assert!((c.arc_length(1.0) - c.length()).abs() < 1e-13 * c.length());
        for i in 0..=20 {
            let t = i as f64 / 20.0;
            assert!((c.param_at_length(c.arc_length(t)) - t).abs() < 1e-12);
        }
    }

    #[test]
    fn reversed_traces_the_same_points() {
        let c = sample();
        let r = c.reversed();
        for i in 0..=10 {
            let t = i as f64 / 10.0;
            let (a, b) = (c.point(t), r.point(1.0 - t));
            for j in 0..3 {
                assert!((a[j] - b[j]).abs() < 1e-13);
            }
        }
    }
}
