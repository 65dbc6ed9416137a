//! Hermite construction (poses + magnitudes, raw Hermite data, raw (p0, w))
//! and the exact metrics of the result.
//!
//! Invariants, for every curve a constructor accepts from finite input:
//! - it interpolates: end point = goal within 1e-6 of the positions' scale,
//!   end tangents = the requested directions;
//! - no NaN anywhere; length, energy, curvature, rotation >= 0; the length
//!   finite, at least the chord and equal to `arc_length(1)`;
//! - `max_curvature` is at least the end curvature and every sampled |kappa|;
//! - `param_at_length` inverts `arc_length`; `sub_curve` and `reversed`
//!   trace the same points.
//!
//! Errors are fine; panics and violated invariants are crashes.
#![no_main]

#[macro_use]
mod common;

use arbitrary::Arbitrary;
use common::{curve_scale, finite, CurveSpec, Goal, P};
use libfuzzer_sys::fuzz_target;
use phfast_core::path::Path;
use phfast_core::{PlanarPH, C};

#[derive(Arbitrary, Debug)]
struct Input {
    curve: CurveSpec,
    /// Parameters probed on the curve; (probes[0], probes[1]) also bound a sub-curve.
    probes: [P; 4],
}

fuzz_target!(|input: Input| {
    if !input.curve.finite() {
        // Non-finite input must be refused, never panic.
        let _ = input.curve.build();
        return;
    }
    let Some((curve, goal)) = input.curve.build() else { return };
    let ts: Vec<f64> = input.probes.iter().map(|p| p.0).collect();
    if let Some(g) = goal {
        check_goal(&curve, &g);
    }
    check_curve(&curve, &ts, "curve");
    let (a, b) = (ts[0].min(ts[1]), ts[0].max(ts[1]));
    if a < b {
        check_sub_curve(&curve, a, b);
    }
    check_reversed(&curve);
});

fn check_goal(curve: &PlanarPH, g: &Goal) {
    let scale = g.p0.norm().max(g.p5.norm()).max((g.p5 - g.p0).norm());
    let end = curve.end_point();
    check!(finite(end), "end point {end} of {curve:?}");
    check!(
        (end - g.p5).norm() <= 1e-6 * scale,
        "end point {end} is not the goal {} (error {:e}, scale {scale:e}); curve {curve:?}",
        g.p5,
        (end - g.p5).norm()
    );
    check!(curve.p0 == g.p0, "start point {} is not {}", curve.p0, g.p0);
    let (u0, u1) = (curve.tangent(0.0), curve.tangent(1.0));
    check!((u0 - g.t0).norm() <= 1e-6, "start tangent {u0} != {}; curve {curve:?}", g.t0);
    check!((u1 - g.t1).norm() <= 1e-6, "end tangent {u1} != {}; curve {curve:?}", g.t1);
}

fn check_curve(curve: &PlanarPH, ts: &[f64], what: &str) {
    let cp = curve.control_points();
    check!(cp.iter().all(|p| finite(*p)), "{what}: control points {cp:?} of {curve:?}");
    let scale = curve_scale(curve);
    let len = curve.length();
    check!(len.is_finite() && len >= 0.0, "{what}: length {len} of {curve:?}");
    let chord = (cp[5] - cp[0]).norm();
    let round = 1e-12 * scale + 1e-300;
    check!(chord <= len * (1.0 + 1e-9) + round, "{what}: chord {chord:e} > length {len:e} of {curve:?}");
    let l1 = curve.arc_length(1.0);
    check!((l1 - len).abs() <= 1e-9 * len + 1e-300, "{what}: arc_length(1) {l1:e} != length {len:e} of {curve:?}");

    let reg = curve.regularity();
    check!((0.0..=1.0 + 1e-12).contains(&reg), "{what}: regularity {reg} of {curve:?}");
    let (turn, rot) = curve.turning();
    check!(!turn.is_nan() && rot >= 0.0, "{what}: turning ({turn}, {rot}) of {curve:?}");
    check!(
        turn.abs() <= std::f64::consts::TAU * rot * (1.0 + 1e-9) + 1e-9,
        "{what}: |signed turning| {turn} > 2 pi * rotation index {rot} of {curve:?}"
    );
    let (energy, err) = curve.bending_energy_with_error();
    check!(energy >= 0.0 && err >= 0.0, "{what}: bending energy {energy} (error {err}) of {curve:?}");

    let (kmax, tmax) = curve.max_curvature();
    check!(kmax >= 0.0, "{what}: max curvature {kmax} of {curve:?}");
    check!((0.0..=1.0).contains(&tmax), "{what}: max curvature parameter {tmax} of {curve:?}");
    let kend = curve.end_curvature();
    check!(!kend.is_nan() && kend >= 0.0, "{what}: end curvature {kend} of {curve:?}");
    if kmax.is_finite() {
        check!(kend <= kmax * (1.0 + 1e-9) + 1e-300, "{what}: end curvature {kend:e} > max {kmax:e} of {curve:?}");
    }

    for &t in ts {
        let p = curve.point(t);
        check!(finite(p), "{what}: point({t}) = {p} of {curve:?}");
        let u = curve.tangent(t);
        check!(finite(u) && (u.norm() - 1.0).abs() < 1e-9, "{what}: tangent({t}) = {u} of {curve:?}");
        let sp = curve.speed(t);
        check!(sp.is_finite() && sp >= 0.0, "{what}: speed({t}) = {sp} of {curve:?}");
        let k = curve.curvature(t);
        check!(!k.is_nan(), "{what}: curvature({t}) NaN of {curve:?}");
        // Accuracy is promised where the parametric speed varies by less than
        // 1e6 over the curve (regularity = sqrt of that ratio > 1e-3).
        if kmax.is_finite() && curve.regularity() > 1e-3 {
            // Absolute slack: 1e-12 of the curvature scale 1 / length.
            check!(
                k.abs() <= kmax * (1.0 + 1e-6) + 1e-12 / len.max(1e-300),
                "{what}: |curvature({t})| {:e} > max_curvature {kmax:e} of {curve:?}",
                k.abs()
            );
        }
        let s = curve.arc_length(t);
        check!(s >= -round && s <= len * (1.0 + 1e-9) + 1e-300, "{what}: arc_length({t}) = {s:e}, length {len:e} of {curve:?}");
        let target = t * len;
        let u = curve.param_at_length(target);
        check!((0.0..=1.0).contains(&u), "{what}: param_at_length({target:e}) = {u} of {curve:?}");
        let back = curve.arc_length(u);
        check!(
            (back - target).abs() <= 1e-8 * len + 1e-300,
            "{what}: arc_length(param_at_length({target:e})) = {back:e} of {curve:?}"
        );
        let d2 = curve.derivative(t, 2);
        check!(finite(d2), "{what}: derivative({t}, 2) = {d2} of {curve:?}");
    }
    let many = curve.params_at_lengths(&[0.0, 0.25 * len, 0.5 * len, len]);
    check!(many.iter().all(|u| (0.0..=1.0).contains(u)), "{what}: params_at_lengths {many:?} of {curve:?}");
}

fn check_sub_curve(curve: &PlanarPH, a: f64, b: f64) {
    let sub = curve.sub_curve(a, b);
    // The validated way to a piece: a one-segment path cut by arc length.
    let len = curve.length();
    if let Ok(path) = Path::new(vec![*curve]) {
        let (s0, s1) = (curve.arc_length(a), curve.arc_length(b));
        if let Ok(piece) = path.sub_path(s0, s1) {
            let what = format!("Path::sub_path({s0:?}, {s1:?}) of {curve:?}");
            check!(
                (piece.length() - (s1 - s0)).abs() <= 1e-8 * len + 1e-300,
                "{what}: length {:e}, expected {:e}",
                piece.length(),
                s1 - s0
            );
            for seg in piece.segments() {
                check_curve(seg, &[0.0, 0.5, 1.0], &what);
            }
        }
    }
    // sub_curve itself does not validate: a piece too small to represent
    // (PlanarPH::check_representable) is the caller's to refuse.
    if sub.check_representable("sub").is_err() {
        return;
    }
    let what = format!("sub_curve({a:?}, {b:?}) of {curve:?}");
    let scale = curve_scale(curve);
    let tol = 1e-9 * scale + 1e-300;
    let (pa, pb) = (curve.point(a), curve.point(b));
    check!((sub.p0 - pa).norm() <= tol, "{what}: starts at {} not {pa}", sub.p0);
    check!((sub.end_point() - pb).norm() <= 1e-8 * scale + 1e-300, "{what}: ends at {} not {pb}", sub.end_point());
    let expect = curve.arc_length(b) - curve.arc_length(a);
    let len = sub.length();
    check!(
        (len - expect).abs() <= 1e-8 * curve.length() + 1e-300,
        "{what}: length {len:e}, expected {expect:e}"
    );
    check_curve(&sub, &[0.0, 0.5, 1.0], &what);
}

fn check_reversed(curve: &PlanarPH) {
    let r = curve.reversed();
    let scale = curve_scale(curve);
    check!((r.p0 - curve.end_point()).norm() <= 1e-12 * scale, "reversed {r:?} of {curve:?}: start");
    check!(
        (r.end_point() - curve.p0).norm() <= 1e-9 * scale + 1e-300,
        "reversed {r:?} of {curve:?}: ends at {} not {}",
        r.end_point(),
        curve.p0
    );
    let (l, lr) = (curve.length(), r.length());
    check!((l - lr).abs() <= 1e-12 * l, "reversed length {lr:e} != {l:e} of {curve:?}");
    let mid: C = r.point(0.5) - curve.point(0.5);
    check!(mid.norm() <= 1e-9 * scale + 1e-300, "reversed midpoint differs by {mid} of {curve:?}");
}
