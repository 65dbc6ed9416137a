//! Exact clearance to a sphere from polynomial roots (local frame, the
//! sphere at the origin): `D(t) = |r(t)|^2` has degree 10, its minimum on
//! [0, 1] is at an end or a root of `D'` (degree 9); the first entry of a
//! crossing is the first root of `D - radius^2` (degree 10), both by the
//! crate's root finder; when the power form's rounding could move the
//! distance by more than the tolerance, the certified branch and bound.

use super::local::{Found, Local};
use super::{curve_point, Curve3};
use crate::poly::{roots_in, PASCAL};

/// Power-form coefficients (lowest first) of each coordinate of the curve.
fn power_form(cp: &Curve3) -> [[f64; 6]; 3] {
    let mut a = [[0.0; 6]; 3];
    for k in 0..6 {
        for i in 0..=k {
            let sign = if (k - i) % 2 == 0 { 1.0 } else { -1.0 };
            let w = PASCAL[5][k] * PASCAL[k][i] * sign;
            for (c, ac) in a.iter_mut().enumerate() {
                ac[k] += w * cp[i][c];
            }
        }
    }
    a
}

/// `|r(t)|^2` in power form (degree 10).
fn squared_norm(cp: &Curve3) -> [f64; 11] {
    let a = power_form(cp);
    let mut d = [0.0; 11];
    for ac in &a {
        for i in 0..6 {
            for j in 0..6 {
                d[i + j] += ac[i] * ac[j];
            }
        }
    }
    d
}

pub(crate) fn sphere_clearance(f: &Local) -> Found {
    let cp = &f.cp;
    let d = squared_norm(cp);
    let mut dd = [0.0; 10];
    for k in 1..11 {
        dd[k - 1] = k as f64 * d[k];
    }
    let at = |t: f64| f.point_distance(&curve_point(cp, t));
    let mut best = (at(0.0), 0.0);
    let mut offer = |t: f64| {
        let v = at(t);
        if v < best.0 {
            best = (v, t);
        }
    };
    offer(1.0);
    for &t in roots_in(&dd, 0.0, 1.0).as_slice() {
        offer(t);
    }
    // Horner's bound on the rounding of D on [0, 1]: where it could move the
    // distance by more than the tolerance (a curve far larger than its gap
    // to the sphere, the power form's terms cancelling), the certified
    // branch and bound answers instead (the clearance3 fuzz target's find).
    let rounding = 4.0 * 11.0 * f64::EPSILON * d.iter().map(|v| v.abs()).sum::<f64>();
    if rounding > 2.0 * best.0 * f.tol {
        return super::search::clearance(f);
    }
    if best.0 > 0.0 {
        return Found { distance: best.0, t: best.1, intersects: false };
    }
    if at(0.0) == 0.0 {
        return Found { distance: 0.0, t: 0.0, intersects: true };
    }
    let super::local::Part::Ball { r } = f.part0() else { unreachable!("a sphere's part is a ball") };
    let mut reach = d;
    let r = r + f.rounding;
    reach[0] -= r * r;
    for &t in roots_in(&reach, 0.0, 1.0).as_slice() {
        if at(t) <= f.tol {
            return Found { distance: 0.0, t, intersects: true };
        }
    }
    super::search::first_entry(f)
}
