//! Spatial PH quintics (`from_poses3`, `hermite3` under every free-angle
//! rule, `Fixed` included, and raw `SpatialPH::new`) and their exact metrics
//! (`Shape::new`, length, max curvature, max torsion, max climb angle,
//! `climb_excess`, the ERF and RMF frames).
//!
//! Invariants, for every curve a constructor accepts from finite input:
//! - no panic; no NaN anywhere;
//! - the length finite and at least the chord `|r(1) - r(0)|` (to 1e-12
//!   relative and the rounding of the end points' coordinates); the curve
//!   ends where it was asked to (1e-6 of the positions' scale);
//! - `max_curvature` >= `curvature(t)` and `max_torsion` >= `|torsion(t)|`
//!   (where finite) at t = 0, 0.5, 1 and two fuzzed parameters (1e-9
//!   relative); `+inf` only where documented: a singular curve (zero speed)
//!   or, for the torsion, an inflection where the curve twists;
//! - `max_climb_angle` in [0, pi/2] and >= `|climb_angle(t)|` there;
//!   `climb_excess(g)` agrees with it on well-conditioned curves;
//! - the maxima of the reversed curve are the same (1e-9 relative); the
//!   bending energy is not NaN, and +inf only on a singular curve;
//! - the frames are finite; on regular curves orthonormal with `e1` the
//!   unit tangent.
//!
//! Errors are fine; panics and violated invariants are crashes.
#![no_main]

#[macro_use]
mod common;
mod common3;

use arbitrary::Arbitrary;
use common::P;
use common3::{magnitude, norm3, sub3, Ends, Spec3};
use libfuzzer_sys::fuzz_target;
use phfast_core::spatial::frames::{frame, FrameKind};
use phfast_core::spatial::{Shape, SpatialPH};
use std::f64::consts::FRAC_PI_2;

/// The climb angle is `atan2(z', |(x', y')|)` of `A(t) i A*(t)` (metrics.rs;
/// it was `asin(z' / sigma)`, which lost half the digits next to vertical
/// flight: fuzz_regressions.rs::climb_angle_near_vertical_loses_half_the_digits).
const CLIMB_ABS: f64 = 1e-12;

#[derive(Arbitrary, Debug)]
struct Input {
    curve: Spec3,
    probes: [P; 2],
    /// A climb bound for `climb_excess` (fraction of pi/2).
    gamma: P,
}

fuzz_target!(|input: Input| {
    if !input.curve.finite() {
        // Non-finite input must be refused, never panic.
        let _ = input.curve.build();
        return;
    }
    let Some((curve, angles, ends)) = input.curve.build() else { return };
    if let Some((a, b)) = angles {
        check!(a.is_finite() && b.is_finite(), "angles ({a}, {b}) of {curve:?}");
    }
    let cps = curve.control_points();
    check!(cps.iter().flatten().all(|v| v.is_finite()), "control points of {curve:?}");
    if let Some(e) = ends {
        check_ends(&curve, &e);
    }
    let length = curve.length();
    let chord = norm3(sub3(curve.end_point(), curve.p0));
    let round = 8.0 * f64::EPSILON * magnitude(&[curve.p0, curve.end_point()]);
    check!(length.is_finite() && length >= 0.0, "length {length} of {curve:?}");
    check!(length >= chord * (1.0 - 1e-12) - round, "length {length:e} < chord {chord:e} of {curve:?}");

    let shape = Shape::new(&curve);
    let regular = shape.is_regular();
    // A generator vanishing at an end is singular (the least speed from
    // |A(t)|^2): fuzz_regressions.rs::a_stationary_end_point_is_singular.
    check!(!(regular && stationary_end(&curve)), "a stationary end read as regular: {curve:?}");
    let mut ts = vec![0.0, 0.5, 1.0];
    ts.extend(input.probes.iter().map(|p| p.0));

    let (kmax, tk) = shape.max_curvature();
    check!(!kmax.is_nan() && kmax >= 0.0 && (0.0..=1.0).contains(&tk), "max_curvature ({kmax}, {tk}) of {curve:?}");
    check!(kmax.is_finite() || !regular, "max_curvature inf on a regular curve {curve:?}");
    for &t in &ts {
        let k = shape.curvature(t);
        check!(!k.is_nan() && k >= 0.0, "curvature({t}) = {k} of {curve:?}");
        if k.is_finite() {
            check!(
                k <= kmax * (1.0 + 1e-9),
                "curvature({t}) = {k:e} above max_curvature {kmax:e} (at {tk}) of {curve:?}"
            );
        }
    }

    // A small torsion is the cancellation of a triple product: its error is
    // relative to the curve's bending, 1e-9 of (max kappa + 1 / length).
    let tau_abs = if kmax.is_finite() && length > 0.0 { 1e-9 * (kmax + 1.0 / length) } else { 0.0 };
    let (tmax, tt) = shape.max_torsion();
    check!(!tmax.is_nan() && tmax >= 0.0 && (0.0..=1.0).contains(&tt), "max_torsion ({tmax}, {tt}) of {curve:?}");
    for &t in &ts {
        let tau = shape.torsion(t);
        check!(!tau.is_nan(), "torsion({t}) = NaN of {curve:?}");
        // A planar curve (max_torsion 0) may twist at the rounding level;
        // a straight one reads 0 (fuzz_regressions.rs::torsion_of_a_straight_line_is_zero).
        if tau.is_finite() && tmax != 0.0 {
            check!(
                tau.abs() <= tmax * (1.0 + 1e-9) + tau_abs,
                "|torsion({t})| = {:e} above max_torsion {tmax:e} (at {tt}) of {curve:?}",
                tau.abs()
            );
        }
    }

    let (gmax, tg) = shape.max_climb_angle();
    check!(
        (0.0..=FRAC_PI_2).contains(&gmax) && (0.0..=1.0).contains(&tg),
        "max_climb_angle ({gmax}, {tg}) of {curve:?}"
    );
    for &t in &ts {
        let g = shape.climb_angle(t);
        check!(g.abs() <= FRAC_PI_2, "climb_angle({t}) = {g} of {curve:?}");
        // fuzz_regressions.rs::max_climb_angle_misses_an_interior_maximum.
        check!(
            g.abs() <= gmax * (1.0 + 1e-9) + CLIMB_ABS,
            "|climb_angle({t})| = {g:e} above max {gmax:e} (at {tg}) of {curve:?}"
        );
    }
    let gamma = input.gamma.0 * FRAC_PI_2;
    let (ex, te) = shape.climb_excess(gamma);
    check!(!ex.is_nan() && (0.0..=1.0).contains(&te), "climb_excess({gamma}) = ({ex}, {te}) of {curve:?}");
    // The sign of the excess is the bound's verdict; on curves whose speed
    // varies by less than 1e3 over [0, 1] it is decided to 1e-6 rad.
    if regular && shape.speed_ratio() > 1e-3 {
        if gmax > gamma + 1e-6 {
            check!(ex > 0.0, "climb_excess({gamma}) = {ex:e} but max climb {gmax} of {curve:?}");
        } else if gmax < gamma - 1e-6 {
            check!(ex <= 0.0, "climb_excess({gamma}) = {ex:e} > 0 but max climb {gmax} of {curve:?}");
        }
    }

    // The maxima do not depend on the direction of travel.
    let back = Shape::new(&curve.reversed());
    for (what, a, b, abs) in [
        // Curves with a slow end (generator norms far apart, a stationary
        // end) are taken in two halves (spatial/ends.rs): their maxima
        // agree with the reversed curve's (fuzz_regressions.rs::
        // max_curvature_differs_from_the_reversed_curves and the others).
        ("max_curvature", kmax, back.max_curvature().0, 0.0),
        ("max_torsion", tmax, back.max_torsion().0, tau_abs),
        ("max_climb_angle", gmax, back.max_climb_angle().0, CLIMB_ABS),
    ] {
        check!(
            a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs()) + abs,
            "{what} {a:e}, reversed {b:e} of {curve:?}"
        );
    }
    let (energy, _) = shape.bending_energy_with_error(phfast_core::spatial::metrics::ENERGY_REL_TOL);
    check!(!energy.is_nan() && energy >= 0.0, "bending energy {energy} of {curve:?}");
    check!(energy.is_finite() || !regular, "bending energy inf on a regular curve {curve:?}");

    for &t in &ts {
        for kind in [FrameKind::Erf, FrameKind::Rmf] {
            let f = frame(&curve, t, kind);
            check!(f.iter().flatten().all(|v| v.is_finite()), "frame({t}, {kind:?}) = {f:?} of {curve:?}");
            if regular && curve.speed(t) > 0.0 {
                check_orthonormal(&curve, t, kind, &f);
            }
        }
    }
});

/// True when the speed `|A(t)|^2` is exactly 0 at t = 0 or t = 1.
fn stationary_end(curve: &SpatialPH) -> bool {
    curve.a[0].norm_sqr() == 0.0 || curve.a[2].norm_sqr() == 0.0
}

fn check_ends(curve: &SpatialPH, e: &Ends) {
    let scale = magnitude(&[e.p0, e.p5]).max(norm3(sub3(e.p5, e.p0)));
    let end = curve.end_point();
    let err = norm3(sub3(end, e.p5));
    check!(
        err <= 1e-6 * scale,
        "end point {end:?} is not the goal {:?} (error {err:e}, scale {scale:e}); {curve:?}",
        e.p5
    );
    check!(curve.p0 == e.p0, "start {:?} is not {:?}", curve.p0, e.p0);
}

fn check_orthonormal(curve: &SpatialPH, t: f64, kind: FrameKind, f: &[[f64; 3]; 3]) {
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    for i in 0..3 {
        for j in 0..3 {
            let want = if i == j { 1.0 } else { 0.0 };
            let d = dot(f[i], f[j]);
            check!((d - want).abs() <= 1e-9, "frame({t}, {kind:?}) rows {i}.{j} = {d}: {f:?} of {curve:?}");
        }
    }
    let u = curve.tangent(t);
    let err = norm3(sub3(u, f[0]));
    check!(err <= 1e-9, "frame({t}, {kind:?}) e1 {:?} is not the tangent {u:?} of {curve:?}", f[0]);
}
