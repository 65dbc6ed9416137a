//! The default free-angle rule, [`super::Angles::Cubic`]: cheap, with no
//! quadrature and no iterative search.
//!
//! - **Planar data** (`p0` and `p5` at the same height, `d0` and `d1`
//!   horizontal, i.e. pitch 0 at both poses): the planar default interpolant,
//!   `PHQuintic.from_poses`' least absolute rotation index
//!   ([`crate::hermite::Select::Rotation`]), given by its angles in `{0, pi}^2`
//!   (the four planar interpolants).
//! - **Otherwise**: the interpolant closest to a PH cubic, Farouki, Giannelli,
//!   Manni & Sestini 2008's first distance measure: minimise `|A0 - 2 A1 +
//!   A2|^2` (the generator's quadratic power coefficient, zero exactly for a
//!   degree-elevated PH cubic). With `A1 = (alpha - 3 S) / 4`, `S = A0 + A2`,
//!   it is `|5 S - alpha|^2 / 4`. Up to the common factor `e^{i chi}` the
//!   family is `A0 = Q(d0)`, `A2 = Q(d1) e^{i delta}`, `alpha = Q(c) e^{i chi}`
//!   (`delta = phi2 - phi0`, `chi = -phi0`), and `c` depends on `delta`
//!   only. For a given `delta` the best `chi` is closed form: with `w =
//!   Q(c)* S`, `max_chi S . alpha = |(w_0, w_1)| = sqrt((|c| |S|^2 + vec(S i
//!   S*) . c) / 2)` (no section needed), attained at `chi = atan2(w_1,
//!   w_0)`. The measure is evaluated at 16 values of `delta` (a fixed grid,
//!   `pi/8` apart) and one parabolic step from the best of them; the lower
//!   of the two is kept: 17 evaluations of the measure (three quaternion
//!   products and two square roots each), then one section `Q(c)` for `chi`.
//!
//! The rule is a heuristic: its bending energy is compared with the least
//! energy ([`super::Angles::Energy`]) in `tests/test_spatial_cubic.py` (the ratio's
//! distribution on random data is printed and bounded there; measured on
//! 150 pairs: median 1.011, 95th percentile 1.07, largest 1.19 times the
//! least energy, where "equal" gives median 1.49, largest 307).

use super::quat::{add3, dot3, norm3, scale3, sub3, vec_i, Quat, V3};
use crate::hermite::{hermite_select, Select};
use crate::C;
use std::f64::consts::{PI, TAU};

/// Number of grid values of `delta = phi2 - phi0` (rad) the rule evaluates.
pub const GRID: usize = 16;

/// The angles `(phi0, phi2)` (rad, in [0, 2 pi)) of the default rule on
/// checked data; `q` = `(Q(d0), Q(d1))`, the sections.
pub fn cubic_angles(p0: V3, p5: V3, d0: V3, d1: V3, q: (Quat, Quat)) -> (f64, f64) {
    if p0[2] == p5[2] && d0[2] == 0.0 && d1[2] == 0.0 {
        if let Some(a) = planar_angles(p0, p5, d0, d1, q) {
            return a;
        }
    }
    closest_to_cubic(p0, p5, d0, d1, q)
}

/// `c` without the term of the angles: `120 (p5 - p0) - 15 (d0 + d1)`.
fn c_fixed(p0: V3, p5: V3, d0: V3, d1: V3) -> V3 {
    sub3(scale3(sub3(p5, p0), 120.0), scale3(add3(d0, d1), 15.0))
}

/// The planar default interpolant's angles; `None` when the planar
/// construction refuses the data (the general rule then applies).
fn planar_angles(p0: V3, p5: V3, d0: V3, d1: V3, (q0, q2): (Quat, Quat)) -> Option<(f64, f64)> {
    let c = |v: V3| C::new(v[0], v[1]);
    let w = hermite_select(c(p0), c(p5), c(d0), c(d1), Select::Rotation).ok()?.w;
    // w = a + b i in the plane is the quaternion a + b k (A i A* = w^2).
    let q = |z: C| Quat::new(z.re, 0.0, 0.0, z.im);
    let (a0, a1, a2) = (q(w[0]), q(w[1]), q(w[2]));
    let mut phi0 = if a0.dot(q0) >= 0.0 { 0.0 } else { PI };
    let mut phi2 = if a2.dot(q2) >= 0.0 { 0.0 } else { PI };
    // alpha = 3 A0 + 4 A1 + 3 A2 is +-Q(c): the sign of (phi0, phi2) + pi.
    let b0 = q0 * Quat::exp_i(phi0);
    let b2 = q2 * Quat::exp_i(phi2);
    let cc = add3(c_fixed(p0, p5, d0, d1), scale3(vec_i(b0, b2), 10.0));
    let alpha = (a0 + a2).scale(3.0) + a1.scale(4.0);
    if alpha.dot(super::hermite3::section(cc)) < 0.0 {
        phi0 = (phi0 + PI) % TAU;
        phi2 = (phi2 + PI) % TAU;
    }
    Some((phi0, phi2))
}

/// `4 |A0 - 2 A1 + A2|^2` minimised over `chi` for `A2 = q2 e^{i delta}`,
/// as a function of `(cos delta, sin delta)`. Every term but the two norms
/// is affine in `(cos, sin)`: `A2 = cos q2 + sin q2 i`, `vec(u i v*)` is
/// bilinear and `vec(A2 i A2*) = vec(q2 i q2*)`, so `S = q0 + A2`, `|S|^2`,
/// `c` and `vec(S i S*) = vec(q0 i q0*) + vec(q2 i q2*) + 2 vec(q0 i A2*)`
/// are evaluated from their coefficients, built once per pose pair.
struct Measure {
    q0: Quat,
    q2: Quat,
    c0: V3,
    /// `vec(q0 i q2*)` and `vec(q0 i (q2 i)*)`: `vec(q0 i A2*)` = `cos u + sin v`.
    u: V3,
    v: V3,
    /// `|S|^2 = s0 + cos su + sin sv`.
    s0: f64,
    su: f64,
    sv: f64,
    /// `vec(q0 i q0*) + vec(q2 i q2*)`.
    e: V3,
}

impl Measure {
    fn new(q0: Quat, q2: Quat, c0: V3) -> Measure {
        let q2i = q2 * Quat::new(0.0, 1.0, 0.0, 0.0);
        Measure {
            q0,
            q2,
            c0,
            u: vec_i(q0, q2),
            v: vec_i(q0, q2i),
            s0: q0.norm_sqr() + q2.norm_sqr(),
            su: 2.0 * q0.dot(q2),
            sv: 2.0 * q0.dot(q2i),
            e: add3(vec_i(q0, q0), vec_i(q2, q2)),
        }
    }
    /// The measure at `(cos delta, sin delta)`.
    fn value(&self, (cd, sd): (f64, f64)) -> f64 {
        let w = add3(scale3(self.u, cd), scale3(self.v, sd));
        let c = add3(self.c0, scale3(w, 10.0));
        let s2 = self.s0 + cd * self.su + sd * self.sv;
        let vs = add3(self.e, scale3(w, 2.0));
        let nc = norm3(c);
        let proj = (0.5 * (nc * s2 + dot3(vs, c))).max(0.0).sqrt();
        25.0 * s2 + nc - 10.0 * proj
    }
    /// `S` and `c` at `(cos delta, sin delta)`, from the quaternions.
    fn s_and_c(&self, (cd, sd): (f64, f64)) -> (Quat, V3) {
        let a2 = self.q2 * Quat::new(cd, sd, 0.0, 0.0);
        (self.q0 + a2, add3(self.c0, scale3(vec_i(self.q0, a2), 10.0)))
    }
}

/// The general rule (see the module notes).
fn closest_to_cubic(p0: V3, p5: V3, d0: V3, d1: V3, (q0, q2): (Quat, Quat)) -> (f64, f64) {
    let m = Measure::new(q0, q2, c_fixed(p0, p5, d0, d1));
    let h = TAU / GRID as f64;
    let mut vals = [0.0f64; GRID];
    let mut best = 0;
    for k in 0..GRID {
        vals[k] = m.value(GRID_COS_SIN[k]);
        if vals[k] < vals[best] {
            best = k;
        }
    }
    let (fm, f0, fp) = (vals[(best + GRID - 1) % GRID], vals[best], vals[(best + 1) % GRID]);
    let mut delta = h * best as f64;
    let mut cs = GRID_COS_SIN[best];
    let curv = fm - 2.0 * f0 + fp;
    if curv > 0.0 {
        let step = (0.5 * h * (fm - fp) / curv).clamp(-h, h);
        let d = delta + step;
        let (sin, cos) = d.sin_cos();
        if m.value((cos, sin)) < f0 {
            (delta, cs) = (d, (cos, sin));
        }
    }
    let (s, c) = m.s_and_c(cs);
    // chi = atan2(w_1, w_0) with w = Q(c)* S; phi0 = -chi, phi2 = delta - chi.
    let w = super::hermite3::section(c).conj() * s;
    let chi = w.x.atan2(w.w);
    ((-chi).rem_euclid(TAU), (delta - chi).rem_euclid(TAU))
}

/// `cos(j pi / 8)` from correctly rounded constants, exact at the
/// multiples of `pi / 2`.
const fn cos_eighth(j: usize) -> f64 {
    const CS: [f64; 5] = [1.0, 0.923_879_532_511_286_7, std::f64::consts::FRAC_1_SQRT_2, 0.382_683_432_365_089_8, 0.0];
    let j = j % 16;
    match j {
        0..=4 => CS[j],
        5..=8 => -CS[8 - j],
        9..=12 => -CS[j - 8],
        _ => CS[16 - j],
    }
}

/// `(cos, sin)` of `2 pi k / GRID`.
const GRID_COS_SIN: [(f64, f64); GRID] = {
    let mut t = [(0.0, 0.0); GRID];
    let mut k = 0;
    while k < GRID {
        t[k] = (cos_eighth(k), cos_eighth(k + 12));
        k += 1;
    }
    t
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_table_is_cos_and_sin() {
        for (k, (c, s)) in GRID_COS_SIN.iter().enumerate() {
            let x = TAU * k as f64 / GRID as f64;
            assert!((c - x.cos()).abs() < 1e-15 && (s - x.sin()).abs() < 1e-15, "{k}");
        }
    }

    #[test]
    fn the_closed_form_chi_is_the_minimum_over_chi() {
        let (p0, p5, d0, d1) = ([0.0, 0.0, 0.0], [10.0, 4.0, 3.0], [8.0, -3.0, 2.0], [2.0, 9.0, -1.0]);
        let (q0, q2) = (super::super::hermite3::section(d0), super::super::hermite3::section(d1));
        let c0 = c_fixed(p0, p5, d0, d1);
        for delta in [0.0, 0.9, 2.4, 4.0] {
            let cs = (f64::cos(delta), f64::sin(delta));
            let meas = Measure::new(q0, q2, c0);
            let (m, (s, c)) = (meas.value(cs), meas.s_and_c(cs));
            // The affine form against the direct one: |5 S - alpha|^2 minimised over chi.
            let (s2, nc) = (s.norm_sqr(), norm3(c));
            let direct = 25.0 * s2 + nc - 10.0 * (0.5 * (nc * s2 + dot3(vec_i(s, s), c))).max(0.0).sqrt();
            assert!((m - direct).abs() <= 1e-12 * (25.0 * s2 + nc), "{m} vs {direct}");
            let qc = super::super::hermite3::section(c);
            let brute = (0..3600)
                .map(|k| {
                    let alpha = qc * Quat::exp_i(TAU * k as f64 / 3600.0);
                    (s.scale(5.0) - alpha).norm_sqr()
                })
                .fold(f64::INFINITY, f64::min);
            assert!(m <= brute * (1.0 + 1e-12) && m >= brute * (1.0 - 1e-5), "{m} vs {brute}");
        }
    }
}
