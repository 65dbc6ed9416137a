//! The two shape measures the interpolant selection ranks by, and their
//! cheap certified forms: the total turning and rotation index (exact with
//! atan2, or with the fast argument within a stated bound), and the
//! sufficient regularity test (the origin clear of the generator's control
//! triangles).

use crate::poly;
use crate::quintic::{generator_crosses, Derived, PlanarPH};
use crate::C;
use std::f64::consts::PI;

/// A cheap sufficient condition for [`PlanarPH::is_regular`]: `w(t)` is a
/// convex combination of the generators (Bernstein weights), so `min |w(t)|`
/// over [0, 1] is at least the distance from the origin to their triangle.
/// True when the origin lies outside it (signs of the accurate `crosses`
/// `[c01, c02, c12]` not all alike) by at least `1e-6 max |w_k|`, far above
/// [`crate::quintic::SINGULAR_RATIO`] and round-off; otherwise undecided
/// (false), and the exact test decides.
pub(crate) fn certainly_regular(w: &[C; 3], crosses: &[f64; 3]) -> bool {
    let scale2 = w.iter().fold(0.0f64, |m, z| m.max(z.norm_sqr()));
    if triangle_clear(w, crosses, scale2) {
        return true;
    }
    // A generator that winds around the origin (a loop of the curve) has
    // the origin inside its triangle but not on its arc: the four quarter
    // arcs' own control triangles (by blossoming) then certify it. Their
    // control points carry rounding of about eps max |w_k|, far below the
    // 1e-6 margin.
    let blossom =
        |a: f64, b: f64| w[0] * ((1.0 - a) * (1.0 - b)) + w[1] * ((1.0 - a) * b + a * (1.0 - b)) + w[2] * (a * b);
    (0..4).all(|k| {
        let (a, b) = (0.25 * k as f64, 0.25 * (k + 1) as f64);
        let piece = [blossom(a, a), blossom(a, b), blossom(b, b)];
        triangle_clear(&piece, &generator_crosses(&piece), scale2)
    })
}

/// The triangle of `w` keeps the origin at least `1e-6 sqrt(scale2)` away
/// (outside it): `crosses` are `w`'s [`generator_crosses`].
fn triangle_clear(w: &[C; 3], crosses: &[f64; 3], scale2: f64) -> bool {
    let [c01, c02, c12] = *crosses;
    let c20 = -c02;
    if (c01 >= 0.0 && c12 >= 0.0 && c20 >= 0.0) || (c01 <= 0.0 && c12 <= 0.0 && c20 <= 0.0) {
        return false; // the origin may be inside or on the triangle (or the generators are collinear)
    }
    let seg_dist2 = |a: C, b: C| {
        let d = b - a;
        let dd = d.norm_sqr();
        let s = if dd > 0.0 { (-(a.conj() * d).re / dd).clamp(0.0, 1.0) } else { 0.0 };
        (a + d * s).norm_sqr()
    };
    let dist2 = seg_dist2(w[0], w[1]).min(seg_dist2(w[1], w[2])).min(seg_dist2(w[2], w[0]));
    dist2 >= 1e-12 * scale2
}

pub(crate) fn turning_from(c: &PlanarPH, der: &Derived) -> (f64, f64) {
    let (signed, abs, _) = turning_by(c, der, |z| z.im.atan2(z.re), 0.0);
    (signed, abs)
}

/// Bound on how far [`turning_fast`]'s two values may lie from
/// [`PlanarPH::turning_with`]'s: each of at most three pieces' angles
/// within [`crate::fast_arg::ARG_ERROR`], doubled, plus the sums' rounding.
pub(crate) const TURNING_FAST_ERROR: f64 = 6.0 * crate::fast_arg::ARG_ERROR + 1e-13;

/// [`PlanarPH::turning_with`] with the fast argument: within
/// [`TURNING_FAST_ERROR`] of it, or `None` where a piece's angle is so
/// close to the branch tolerance that the fast one might resolve it
/// differently.
pub(crate) fn turning_fast(c: &PlanarPH, der: &Derived) -> Option<(f64, f64)> {
    let (signed, abs, ambiguous) = turning_by(c, der, crate::fast_arg::arg, crate::fast_arg::ARG_ERROR);
    (!ambiguous).then_some((signed, abs))
}

/// The turning with the argument function `arg` (within `arg_error` of
/// atan2); the flag tells whether some branch decision was within
/// `arg_error` of its threshold (never, for `arg_error = 0`).
#[inline(always)]
fn turning_by(c: &PlanarPH, der: &Derived, arg: impl Fn(C) -> f64, arg_error: f64) -> (f64, f64, bool) {
    // Breakpoints: interior roots of N, where kappa changes sign.
    let mut breaks = [0.0f64; 4];
    let mut nb = 0;
    breaks[nb] = 0.0;
    nb += 1;
    for &t in poly::roots_in(&der.n, 0.0, 1.0).as_slice() {
        if t > 0.0 && t < 1.0 {
            breaks[nb] = t;
            nb += 1;
        }
    }
    breaks[nb] = 1.0;
    nb += 1;
    let mut signed = 0.0;
    let mut absolute = 0.0;
    let mut ambiguous = false;
    let mut wa = c.w_at(breaks[0]); // each piece starts where the last ended
    for k in 0..nb - 1 {
        let (a, b) = (breaks[k], breaks[k + 1]);
        let sign = poly::eval(&der.n, 0.5 * (a + b));
        let wb = c.w_at(b);
        let z = wb * wa.conj();
        wa = wb;
        let mut delta = arg(z); // increment of arg w, mod 2pi
                                // arg w is monotone on the piece with the sign of N, and a parabolic
                                // arc subtends less than 2pi, so the true increment is fixed by sign.
        let tol = 1e-12;
        ambiguous |= arg_error > 0.0 && (delta.abs() - tol).abs() <= arg_error;
        if sign > 0.0 && delta < -tol {
            delta += 2.0 * PI;
        } else if sign < 0.0 && delta > tol {
            delta -= 2.0 * PI;
        }
        signed += 2.0 * delta;
        absolute += 2.0 * delta.abs();
    }
    (signed, absolute / (2.0 * PI), ambiguous)
}
