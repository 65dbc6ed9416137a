//! The climb (flight-path) angle of a spatial PH quintic: its value, exact
//! maximum and the exact bound check (a child of `metrics`, on [`Shape`]'s
//! polynomials).

use super::super::roots::roots_unit;
use super::{eval, Shape};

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

fn pscale(a: &[f64], s: f64) -> Vec<f64> {
    a.iter().map(|x| x * s).collect()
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

fn pder(a: &[f64]) -> Vec<f64> {
    if a.len() <= 1 {
        return vec![0.0];
    }
    (1..a.len()).map(|k| a[k] * k as f64).collect()
}

impl Shape {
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
            return super::super::ends::two_sided(&self.curve, |s| s.max_climb_angle_direct());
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
