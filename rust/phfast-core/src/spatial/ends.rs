//! Maxima of curves whose speed is far from uniform. The metrics'
//! polynomials are in power form about `t = 0`; next to an end where the
//! speed is small they are differences of much larger terms, and a
//! critical point there (a sharp curvature or torsion peak, where the
//! curve is slow) can be lost in the rounding (the spatial fuzz target's
//! find: a peak at `t = 0.99994` missed forwards, found on the reversed
//! curve). Such a curve is taken in two halves, `[0, 1/2]` and the
//! reversed `[1/2, 1]`, each with its power form at its outer end.

use super::curve::SpatialPH;
use super::metrics::Shape;

/// An end whose speed is below this fraction of the largest Bernstein
/// coefficient of the speed makes a curve skewed.
pub const SKEW_RATIO: f64 = 1e-2;

/// Whether an end of `c` is slow (see the module notes).
pub fn is_skewed(c: &SpatialPH) -> bool {
    let b = c.speed_bernstein();
    let hi = b.iter().fold(0.0f64, |m, &v| m.max(v));
    b[0].min(b[4]) < SKEW_RATIO * hi
}

/// The larger of `f` over the two halves (value, `t` on the whole curve).
pub fn two_sided(c: &SpatialPH, f: impl Fn(&Shape) -> (f64, f64)) -> (f64, f64) {
    let first = Shape::with_skew_check(&c.sub_curve(0.0, 0.5), false);
    let second = Shape::with_skew_check(&c.sub_curve(0.5, 1.0).reversed(), false);
    let (a, ta) = f(&first);
    let (b, tb) = f(&second);
    // Ties (a value attained on both sides of 1/2) keep the first half.
    if b > a || a.is_nan() {
        (b, 1.0 - 0.5 * tb)
    } else {
        (a, 0.5 * ta)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::Quat;

    #[test]
    fn halves_are_the_same_curve() {
        let c = SpatialPH::new(
            [0.3, -0.2, 1.0],
            [Quat::new(1.0, 0.5, -0.3, 0.2), Quat::new(0.2, 1.3, 0.4, -0.6), Quat::new(-0.007, 0.009, 0.001, 0.008)],
        )
        .unwrap();
        let (h1, h2) = (c.sub_curve(0.0, 0.5), c.sub_curve(0.5, 1.0).reversed());
        for i in 0..=10 {
            let u = i as f64 / 10.0;
            let (p, q) = (c.point(0.5 * u), h1.point(u));
            let (r, s) = (c.point(1.0 - 0.5 * u), h2.point(u));
            for k in 0..3 {
                assert!((p[k] - q[k]).abs() < 1e-14 && (r[k] - s[k]).abs() < 1e-14, "{u}");
            }
        }
        assert!((h1.length() + h2.length() - c.length()).abs() < 1e-14 * c.length());
        assert!(is_skewed(&c));
    }
}
