//! Exact rational offsets of PH quintics (`RationalOffset`).
//!
//! Invariants, when `RationalOffset::new(curve, d)` accepts finite input:
//! - weights finite and > 0, control points finite;
//! - `offset.point(t)` = `curve.point(t) + d * curve.normal(t)` within
//!   1e-6 of the scale (curve size + |d|), for probed `t`;
//! - the offsets at `d` and `-d` are symmetric about the curve; `d = 0` is the curve.
#![no_main]

#[macro_use]
mod common;

use arbitrary::Arbitrary;
use common::{curve_scale, finite, CurveSpec, F, P};
use libfuzzer_sys::fuzz_target;
use phfast_core::offset::RationalOffset;

#[derive(Arbitrary, Debug)]
struct Input {
    curve: CurveSpec,
    d: F,
    probes: [P; 3],
}

fuzz_target!(|input: Input| {
    let Some((curve, _)) = input.curve.build() else { return };
    let d = input.d.0;
    let Ok(off) = RationalOffset::new(&curve, d) else { return };
    check!(d.is_finite(), "offset accepted d = {d}");
    if !input.curve.finite() {
        return;
    }
    let ctx = || format!("offset({d:?}) of {curve:?}");
    check!(off.distance == d, "{}: distance {}", ctx(), off.distance);
    check!(off.weights.iter().all(|w| w.is_finite() && *w > 0.0), "{}: weights {:?}", ctx(), off.weights);
    check!(off.points.iter().all(|p| finite(*p)), "{}: points {:?}", ctx(), off.points);
    let scale = curve_scale(&curve) + d.abs();
    let tol = 1e-6 * scale + 1e-300;
    let neg = RationalOffset::new(&curve, -d);
    let zero = RationalOffset::new(&curve, 0.0);
    for t in input.probes.iter().map(|p| p.0).chain([0.0, 0.5, 1.0]) {
        let p = off.point(t);
        check!(finite(p), "{}: point({t}) = {p}", ctx());
        let expect = curve.point(t) + curve.normal(t) * d;
        check!((p - expect).norm() <= tol, "{}: point({t}) = {p}, expected {expect} (error {:e})", ctx(), (p - expect).norm());
        if let Ok(n) = &neg {
            let mid = (p + n.point(t)) * 0.5;
            check!((mid - curve.point(t)).norm() <= tol, "{}: offsets +-d not symmetric at t={t}: midpoint {mid}", ctx());
        }
        if let Ok(z) = &zero {
            let q = z.point(t);
            check!((q - curve.point(t)).norm() <= tol, "{}: offset(0).point({t}) = {q}", ctx());
        }
    }
});
