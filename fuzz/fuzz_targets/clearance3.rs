//! Clearance of a spatial degree-5 curve (a spatial PH quintic, or any six
//! control points) from a sphere, vertical cylinder, prism or yawed box of
//! arbitrary sizes, possibly rounded: `clearance3`, `clearance3_bnb`,
//! `clearance3_lower_bound`, `Shape3::inflated`, `Shape3::distance_to_point`.
//!
//! Invariants, for shapes and curves the constructors accept (`tol` is the
//! documented `scene_tolerance`, 1e-9 x the scene scale):
//! - no panic; `distance` finite and >= 0 (the clamp: 0 when touching or
//!   crossing), `t` in [0, 1], `point` the curve point at `t`;
//!   `intersects` only with distance 0, and then the point is within `tol`;
//! - the clearance is at most the distance from the obstacle to the curve's
//!   points at t = 0, 0.5, 1 (plus `tol`); the reported point is at the
//!   reported distance (a non-crossing);
//! - the lower bound is >= 0 and <= the clearance (+ `tol`); for a sphere
//!   the exact answer and the branch and bound agree within `2 tol`;
//! - inflating by `d` lowers the clearance to `max(0, clearance - d)`;
//! - the distance to a point of a sphere, cylinder or box equals the
//!   closed form computed here (minus the rounding, clamped at 0).
#![no_main]

#[macro_use]
mod common;
mod common3;

use arbitrary::Arbitrary;
use common::F;
use common3::{magnitude, norm3, sub3, CurveSource, Shape3Spec};
use libfuzzer_sys::fuzz_target;
use phfast_core::obstacles3::{
    check_curve, clearance3, clearance3_bnb, clearance3_lower_bound, curve_point, scene_tolerance, Curve3, Shape3,
    Solid,
};


#[derive(Arbitrary, Debug)]
struct Input {
    curve: CurveSource,
    shape: Shape3Spec,
    rounding: Option<F>,
    inflate: F,
    probe: [F; 3],
}

fuzz_target!(|input: Input| {
    let Some(shape) = input.shape.build(input.rounding) else { return };
    check_point(&shape, input.probe.map(|v| v.0));
    if !input.curve.finite() {
        let _ = input.curve.build();
        return;
    }
    let Some(cp) = input.curve.build() else { return };
    if check_curve(&cp).is_err() {
        return;
    }
    let tol = scene_tolerance(&cp, &shape);
    check!(tol.is_finite() && tol >= 0.0, "scene_tolerance {tol} of {cp:?} vs {shape:?}");
    let cl = check_clearance(&cp, &shape, tol, "clearance3");

    let lb = clearance3_lower_bound(&cp, &shape);
    check!(!lb.is_nan() && lb >= 0.0, "lower bound {lb} of {cp:?} vs {shape:?}");
    check!(lb <= cl.distance + tol, "lower bound {lb:e} > clearance {:e} of {cp:?} vs {shape:?}", cl.distance);

    if let Solid::Sphere { .. } = shape.solid {
        let b = clearance3_bnb(&cp, &shape);
        // fuzz_regressions.rs::sphere_clearance_misses_the_minimum_of_a_long_curve.
        check!(
            (cl.distance - b.distance).abs() <= 2.0 * tol,
            "sphere: exact {cl:?} vs branch and bound {b:?}, tol {tol:e}; {cp:?} vs {shape:?}"
        );
    }

    let d = input.inflate.0;
    if let Ok(big) = shape.inflated(d) {
        let tol_big = scene_tolerance(&cp, &big);
        let ci = check_clearance(&cp, &big, tol_big, "inflated clearance3");
        let expect = (cl.distance - d).max(0.0);
        check!(
            (ci.distance - expect).abs() <= tol + tol_big,
            "inflated by {d:e}: clearance {:e}, expected {expect:e} (tol {tol:e}, {tol_big:e}); {cp:?} vs {shape:?}",
            ci.distance
        );
    }
});

fn check_clearance(cp: &Curve3, shape: &Shape3, tol: f64, what: &str) -> phfast_core::obstacles3::Clearance3 {
    let cl = clearance3(cp, shape);
    let ctx = || format!("{what} {cl:?} of {cp:?} vs {shape:?} (tol {tol:e})");
    check!(cl.distance.is_finite() && cl.distance >= 0.0, "distance: {}", ctx());
    check!((0.0..=1.0).contains(&cl.t), "t: {}", ctx());
    check!(cl.point.iter().all(|v| v.is_finite()), "point: {}", ctx());
    check!(!cl.intersects || cl.distance == 0.0, "intersects with a distance: {}", ctx());
    let at_t = curve_point(cp, cl.t);
    let slack = 8.0 * f64::EPSILON * magnitude(cp);
    check!(norm3(sub3(at_t, cl.point)) <= slack, "point != curve point at t: {}", ctx());
    let here = shape.distance_to_point(cl.point);
    check!(!here.is_nan() && here >= 0.0, "distance_to_point(point) = {here}: {}", ctx());
    if cl.intersects {
        // The first entry is within `tol` of the obstacle (fuzz_regressions.rs::
        // first_entry_of_a_flat_box_beyond_the_tolerance).
        check!(here <= tol + slack, "a crossing whose point is {here:e} away: {}", ctx());
    } else {
        check!((here - cl.distance).abs() <= tol + slack, "the reported point is {here:e} away: {}", ctx());
    }
    for t in [0.0, 0.5, 1.0] {
        let p = curve_point(cp, t);
        let dp = shape.distance_to_point(p);
        check!(!dp.is_nan() && dp >= 0.0, "distance_to_point(r({t})) = {dp}: {}", ctx());
        check!(cl.distance <= dp + tol + slack, "clearance above the distance {dp:e} of r({t}) = {p:?}: {}", ctx());
    }
    cl
}

/// `distance_to_point` against closed forms (sphere, cylinder, box), in a
/// frame scaled by a power of two (exact) so squares cannot overflow.
fn check_point(shape: &Shape3, q: [f64; 3]) {
    let d = shape.distance_to_point(q);
    if !q.iter().all(|v| v.is_finite()) || check_curve(&[q; 6]).is_err() {
        return; // any answer, but no panic
    }
    check!(!d.is_nan() && d >= 0.0 && d.is_finite(), "distance_to_point({q:?}) = {d} on {shape:?}");
    let r = shape.rounding;
    let base = match &shape.solid {
        Solid::Sphere { center, radius } => norm3(sub3(q, *center)) - radius,
        Solid::Cylinder { center, radius, z_min, z_max } => {
            let radial = norm3([q[0] - center[0], q[1] - center[1], 0.0]);
            let dr = (radial - radius).max(0.0);
            let dz = (z_min - q[2]).max(q[2] - z_max).max(0.0);
            if dr == 0.0 && dz == 0.0 {
                0.0
            } else {
                norm3([dr, dz, 0.0])
            }
        }
        Solid::Box { center, half, yaw } => {
            let (s, c) = yaw.sin_cos();
            let (x, y) = (q[0] - center[0], q[1] - center[1]);
            let local = [c * x + s * y, -s * x + c * y, q[2] - center[2]];
            let ex = [0, 1, 2].map(|k| (local[k].abs() - half[k]).max(0.0));
            norm3(ex)
        }
        Solid::Prism { .. } => return,
    };
    let expect = (base - r).max(0.0);
    let big = magnitude(&[q]).max(magnitude(&[shape.aabb().0, shape.aabb().1]));
    check!(
        (d - expect).abs() <= 1e-12 * big + 1e-300,
        "distance_to_point({q:?}) = {d:e}, closed form {expect:e} on {shape:?}"
    );
}
