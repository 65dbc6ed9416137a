//! A PH quintic between two poses that starts with a given curvature, its
//! end tangent magnitude solved for in closed form.
//!
//! The start curvature of a quintic between poses keeps the sign its
//! geometry gives it whatever the start magnitude, and a straight start
//! (`kappa = 0`, a vehicle in level flight) is reached by no magnitude at
//! all. Held the other way, the condition is exact: with the generator
//! `w0 = s u`, `w1 = (lambda + i c) u`, `w2 = mu v` (`u`, `v` the square
//! roots of the end directions, `s = sqrt(k0)`), `kappa(0) = 4 Im(conj(w0)
//! w1) / |w0|^4` fixes `c = kappa k0^(3/2) / 4`, and the end-point condition
//! `5 (p5 - p0) = w0^2 + w0 w1 + 2/3 w1^2 + 1/3 w0 w2 + w1 w2 + w2^2` is two
//! real equations in the real unknowns `lambda`, `mu`: the imaginary part
//! (in the frame of `u^2`) is linear in `lambda`, which leaves a quartic in
//! `mu`. Its real roots give the end magnitudes `k1 = mu^2`.

use crate::complex;
use crate::g2_eval::Memo;
use crate::hermite::Pose;
use crate::poly;
use crate::quintic::PlanarPH;
use crate::C;

/// Polynomials in `mu`, lowest degree first.
fn mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

fn add(terms: &[(f64, Vec<f64>)]) -> Vec<f64> {
    let n = terms.iter().map(|(_, p)| p.len()).max().unwrap_or(0);
    let mut out = vec![0.0; n];
    for (f, p) in terms {
        for (o, x) in out.iter_mut().zip(p) {
            *o += f * x;
        }
    }
    out
}

/// The quintics `start -> goal` with start magnitude `k0` (m) and signed
/// start curvature `kappa` (1/m) whose end magnitude lies within a factor
/// `tuning` of `k1` (m), each as `(k1', curve)`, the curve the one
/// `from_poses(start, goal, k0, k1')` selects (checked), nearest `k1` first.
pub fn with_start_curvature(
    start: &Pose,
    goal: &Pose,
    k0: f64,
    k1: f64,
    kappa: f64,
    tuning: f64,
) -> Vec<(f64, PlanarPH)> {
    with_start_curvature_in(&mut Memo::new(), start, goal, k0, k1, kappa, tuning)
}

/// [`with_start_curvature`], its selections remembered in `memo`.
pub(crate) fn with_start_curvature_in(
    memo: &mut Memo,
    start: &Pose,
    goal: &Pose,
    k0: f64,
    k1: f64,
    kappa: f64,
    tuning: f64,
) -> Vec<(f64, PlanarPH)> {
    let (p0, p5) = (start.position(), goal.position());
    let u = complex::sqrt(start.direction());
    let v = complex::sqrt(goal.direction());
    let s = k0.sqrt();
    let c = 0.25 * kappa * k0 * s;
    let u2 = u * u;
    let delta = (p5 - p0) * 5.0 / u2; // |u| = 1
    let z = v / u;
    let z2 = z * z;
    // Imaginary part: lambda D(mu) = N(mu).
    let d = vec![4.0 / 3.0 * c, z.im];
    let n = vec![delta.im - s * c, -(s / 3.0) * z.im - c * z.re, -z2.im];
    // Real part times D^2.
    let m = vec![0.0, 1.0];
    let d2 = mul(&d, &d);
    let quartic = add(&[
        (k0 - 2.0 / 3.0 * c * c - delta.re, d2.clone()),
        (s, mul(&n, &d)),
        (2.0 / 3.0, mul(&n, &n)),
        ((s / 3.0) * z.re - c * z.im, mul(&m, &d2)),
        (z.re, mul(&m, &mul(&n, &d))),
        (z2.re, mul(&mul(&m, &m), &d2)),
    ]);
    let reach = (k1 * tuning).sqrt();
    let mut found: Vec<(f64, PlanarPH)> = Vec::new();
    for &mu in poly::roots_in(&quartic, -reach, reach).as_slice() {
        let k1_new = mu * mu;
        let den = poly::eval(&d, mu);
        if !(k1_new >= k1 / tuning && k1_new <= k1 * tuning) || den == 0.0 {
            continue;
        }
        let lambda = poly::eval(&n, mu) / den;
        let ours = PlanarPH { p0, w: [u * s, C::new(lambda, c) * u, v * mu] };
        if !lambda.is_finite() || (ours.point(1.0) - p5).norm() > 1e-9 * (p5 - p0).norm() {
            continue; // a root of the multiplied-out quartic that is no solution
        }
        // The curve the library builds from these magnitudes must be ours.
        let Some((selected, _)) = memo.selected(start, goal, k0, k1_new) else { continue };
        let close = |q: &PlanarPH| q.w.iter().zip(&ours.w).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
        if close(&selected) <= 1e-7 * (s + reach) {
            found.push((k1_new, selected));
        }
    }
    found.sort_by(|a, b| (a.0 / k1).ln().abs().total_cmp(&(b.0 / k1).ln().abs()));
    found
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hermite::Select;

    fn pose(x: f64, y: f64, h: f64) -> Pose {
        Pose::new(x, y, h).unwrap()
    }

    #[test]
    fn a_straight_start_is_built_where_no_start_magnitude_reaches_it() {
        let (a, w) = (pose(0.0, 0.0, 0.0), pose(15.0, 6.0, 0.4));
        let found = with_start_curvature(&a, &w, 15.0, 16.0, 0.0, 16.0);
        assert!(!found.is_empty());
        for (k1, c) in &found {
            assert!(c.curvature(0.0).abs() <= 1e-12, "{}", c.curvature(0.0));
            assert!((c.point(1.0) - w.position()).norm() <= 1e-12 * 16.2);
            let d1 = c.w[2] * c.w[2];
            assert!((d1.norm() - k1).abs() <= 1e-12 * k1);
            assert!((d1.arg() - 0.4).abs() <= 1e-12);
        }
    }

    #[test]
    fn start_curvatures_of_both_signs_on_the_selected_branch() {
        let a = pose(0.0, 0.0, 0.3);
        let mut reached = 0;
        for w in [pose(10.0, 4.0, -0.2), pose(10.0, -3.0, 0.9), pose(8.0, 6.0, 1.2)] {
            for kappa in [-0.2, -0.05, 0.0, 0.05, 0.2] {
                let found = with_start_curvature(&a, &w, 10.0, 10.0, kappa, 16.0);
                reached += !found.is_empty() as usize;
                for (k1, c) in found {
                    assert!((c.curvature(0.0) - kappa).abs() <= 1e-11, "{kappa}: {}", c.curvature(0.0));
                    let again = crate::hermite::from_poses(&a, &w, Some(10.0), Some(k1), Select::Rotation).unwrap();
                    assert_eq!(again, c);
                }
            }
        }
        assert!(reached >= 5, "{reached} of 15");
    }
}
