//! A fast argument (atan2) with a stated error bound, for decisions that
//! are certified against that bound (the interpolant selection), never for
//! reported values.
//!
//! `arg(z)` reduces to `atan(u)` with `|u| <= tan(pi/8)` (octant symmetry
//! and `atan t = pi/4 + atan((t-1)/(t+1))`), where an odd polynomial of
//! degree 19 (least-squares fit on Chebyshev nodes against mpmath) is
//! accurate to 7e-16. [`ARG_ERROR`] bounds `|arg(z) - z.im.atan2(z.re)|`
//! with a wide margin (the tests measure the worst case on a few million
//! arguments, exceptional ones included).

use crate::C;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// Bound on `|arg(z) - atan2(z.im, z.re)|` (radians) for finite `z`.
pub const ARG_ERROR: f64 = 1e-14;

/// `tan(pi/8)`: the reduced argument's range.
const TAN_PI_8: f64 = 0.41421356237309503;

/// `atan(u) / u = P(u^2)` on `|u| <= tan(pi/8)`, lowest degree first.
const P: [f64; 10] = [
    1.0000000000000002,
    -0.3333333333323928,
    0.19999999980380107,
    -0.14285712760242789,
    0.11111051467090075,
    -0.09089570294520409,
    0.07673909248024785,
    -0.0650803127011368,
    0.05030875378261354,
    -0.02539305473154673,
];

/// The principal argument of `z` in [-pi, pi], with atan2's signs of zero
/// (`arg(-1 - 0i) = -pi`); `arg(0) = ±0`. Within [`ARG_ERROR`] of atan2.
#[inline]
pub fn arg(z: C) -> f64 {
    let (x, y) = (z.re, z.im);
    let (ax, ay) = (x.abs(), y.abs());
    let (lo, hi) = if ay > ax { (ax, ay) } else { (ay, ax) };
    if hi == 0.0 {
        // atan2(±0, +0) = ±0, atan2(±0, -0) = ±pi
        return if x.is_sign_negative() { PI.copysign(y) } else { 0.0f64.copysign(y) };
    }
    let t = lo / hi; // in [0, 1]
    let (u, base) = if t > TAN_PI_8 { ((t - 1.0) / (t + 1.0), FRAC_PI_4) } else { (t, 0.0) };
    let v = u * u;
    let mut p = P[9];
    for &c in P[..9].iter().rev() {
        p = p * v + c;
    }
    let mut r = base + u * p; // atan(t), in [0, pi/4]
    if ay > ax {
        r = FRAC_PI_2 - r;
    }
    if x < 0.0 {
        r = PI - r;
    }
    r.copysign(y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn within_the_stated_error_of_atan2() {
        let mut s: u64 = 21;
        let mut rnd = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((s >> 11) as f64) / ((1u64 << 53) as f64) * 2.0 - 1.0
        };
        let mut worst: f64 = 0.0;
        for i in 0..3_000_000 {
            // Uniform directions, then directions hugging the axes and the
            // octant boundaries, over 600 orders of magnitude.
            let (mut x, mut y) = (rnd(), rnd());
            match i % 4 {
                1 => y *= 1e-9 * rnd().abs(),
                2 => x = y.abs().copysign(x) * (1.0 + 1e-12 * rnd()),
                3 => x = y * TAN_PI_8 * (1.0 + 1e-9 * rnd()),
                _ => {}
            }
            let scale = 10f64.powi((300.0 * rnd()) as i32);
            let z = C::new(x * scale, y * scale);
            worst = worst.max((arg(z) - z.im.atan2(z.re)).abs());
        }
        assert!(worst <= ARG_ERROR / 10.0, "worst {worst:e}");
        for (x, y) in [(0.0, 0.0), (-0.0, 0.0), (0.0, -0.0), (-0.0, -0.0), (-1.0, 0.0), (-1.0, -0.0), (1.0, -0.0)] {
            let (a, b) = (arg(C::new(x, y)), y.atan2(x));
            assert_eq!(a, b, "{x} {y}");
            assert_eq!(a.is_sign_negative(), b.is_sign_negative(), "{x} {y}");
        }
        for (x, y) in [(3.0, 3.0), (-2.0, 2.0), (0.0, 1.0), (0.0, -5.0), (1e-300, 1e300), (f64::MAX, f64::MAX)] {
            assert!((arg(C::new(x, y)) - y.atan2(x)).abs() <= 1e-15, "{x} {y}");
        }
    }
}
