//! Curvature-continuous (G2) joins of PH quintics between poses.
//!
//! A quintic between two poses has one free tangent magnitude at each end
//! (m per unit parameter). Its curvature at an end is closed form
//! (`kappa(0) = 4 Im(conj(w0) w1) / |w0|^4`, `kappa(1) = 4 Im(conj(w1) w2) /
//! |w2|^4`), but depends on both magnitudes through the Hermite solve, so a
//! join's one scalar equation `kappa_left(1) = kappa_right(0)` is solved
//! numerically: one magnitude at the join is tuned (by a factor of at most
//! [`MAX_TUNING`] either way), the interpolant's branch held so that the
//! function is continuous, and the solution kept only when the default
//! selection (least rotation index) picks that same branch, so that the
//! tuned curve is what `from_poses` returns.

use crate::batch::map_indexed_with;
use crate::g2_eval::{end_curvature, on_branch, solve_from_zero, Ends, Memo, OneEnd};
use crate::g2_start::with_start_curvature_in;
use crate::hermite::Pose;
use crate::quintic::PlanarPH;

/// A tuned magnitude stays within this factor of the starting one.
pub const MAX_TUNING: f64 = 16.0;
/// Joins are solved to this curvature difference, relative to the larger
/// of the two curvatures and the inverse chord (the curvature scale).
pub const G2_TOLERANCE: f64 = 1e-12;

/// Which end of a segment (and its magnitude) a tuning acts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum End {
    Start,
    Goal,
}

/// Signed curvature (1/m) of `curve` at `end`.
pub fn end_curvature_signed(curve: &PlanarPH, end: End) -> f64 {
    end_curvature(&curve.w, end == End::Start)
}

/// Tunes the magnitude at `end` of the segment `start -> goal` (magnitudes
/// `k0`, `k1`, m) so that its curvature there equals `target` (1/m).
/// Returns the tuned `(k0, k1)` and the curve, or None when no factor in
/// `[1/MAX_TUNING, MAX_TUNING]` reaches it on the segment's branch (or the
/// default selection would pick another branch there).
pub fn match_curvature(
    start: &Pose,
    goal: &Pose,
    k0: f64,
    k1: f64,
    end: End,
    target: f64,
) -> Option<(f64, f64, PlanarPH)> {
    match_in(&mut Memo::new(), start, goal, k0, k1, end, target)
}

/// [`match_curvature`], its selections remembered in `memo`.
fn match_in(
    memo: &mut Memo,
    start: &Pose,
    goal: &Pose,
    k0: f64,
    k1: f64,
    end: End,
    target: f64,
) -> Option<(f64, f64, PlanarPH)> {
    let (selected, branch) = memo.selected(start, goal, k0, k1)?;
    let one = OneEnd::new(&Ends::new(start, goal), k0, k1, branch, end == End::Start);
    let chord = (goal.position() - start.position()).norm();
    let base = if end == End::Start { k0 } else { k1 };
    let build = |u: f64| {
        if u == 0.0 {
            // base * exp(0) is base: the selected curve, bit for bit.
            return Some((k0, k1, selected));
        }
        let k = base * u.exp();
        let (a, b) = if end == End::Start { (k, k1) } else { (k0, k) };
        one.at(k).map(|c| (a, b, c))
    };
    let residual = |u: f64| build(u).map(|(_, _, c)| end_curvature_signed(&c, end) - target);
    let scale = target.abs().max(1.0 / chord);
    let u = solve_from_zero(residual, MAX_TUNING.ln(), G2_TOLERANCE * scale)?;
    accept(memo, build(u)?, start, goal, branch)
}

/// Keeps a tuned curve only when `from_poses` would return it.
fn accept(
    memo: &mut Memo,
    tuned: (f64, f64, PlanarPH),
    start: &Pose,
    goal: &Pose,
    branch: usize,
) -> Option<(f64, f64, PlanarPH)> {
    (memo.selected(start, goal, tuned.0, tuned.1)?.1 == branch).then_some(tuned)
}

/// G2 at the waypoint of a chain `a -> w -> b` with magnitudes `k` (m) =
/// `[k0, k_w-, k_w+, k1]`, and, when `start_curvature` is given (a joins a
/// path already flown or planned), the curvature at `a` too.
///
/// At `w`, first one magnitude at the join: the right segment's start
/// magnitude tuned to the left's end curvature, or the left's end magnitude
/// to the right's start curvature (the smaller change of the two that
/// succeed). An end's curvature keeps its sign over the magnitudes (its
/// sign is the geometry's), so when the two sides turn opposite ways no
/// magnitude joins them: then the waypoint's heading is tuned (within
/// [`MAX_HEADING_TURN`]), the magnitudes held. At `a`, the left segment's
/// start magnitude is tuned to `start_curvature`, which moves its end
/// curvature: the two are alternated (the right segment's magnitude alone
/// closes the join without disturbing `a`). Returns the waypoint heading and
/// magnitudes of the G2 chain, or None.
pub fn g2_chain(a: &Pose, w: &Pose, b: &Pose, k: [f64; 4], start_curvature: Option<f64>) -> Option<(f64, [f64; 4])> {
    let mut memo = Memo::new();
    let memo = &mut memo;
    let Some(kappa_a) = start_curvature else {
        return join_at_waypoint(memo, a, w, b, k, false);
    };
    let mut heading = w.heading;
    let mut k = k;
    for _ in 0..4 {
        let mut wp = Pose::new(w.x, w.y, heading).ok()?;
        if let Some((k0, _, _)) = match_in(memo, a, &wp, k[0], k[1], End::Start, kappa_a) {
            k[0] = k0;
        } else if let Some(&(k1, _)) = with_start_curvature_in(memo, a, &wp, k[0], k[1], kappa_a, MAX_TUNING).first() {
            // The start turns the other way for every start magnitude (or
            // must fly straight, kappa_a = 0, which none reaches): the
            // waypoint's magnitude is solved for instead.
            k[1] = k1;
        } else {
            // Or else the waypoint's heading moves that sign.
            heading = start_by_heading(memo, a, &wp, k, kappa_a)?;
            wp = Pose::new(w.x, w.y, heading).ok()?;
        }
        let (left, _) = memo.selected(a, &wp, k[0], k[1])?;
        // Closing the join by the right segment keeps `a` as it is.
        if let Some((k2, _, _)) = match_in(memo, &wp, b, k[2], k[3], End::Start, end_curvature_signed(&left, End::Goal))
        {
            k[2] = k2;
            return Some((heading, k));
        }
        // That same tuning is the first the waypoint join tries: skipped.
        let (h, t) = join_at_waypoint(memo, a, &wp, b, k, true)?;
        heading = h;
        k = t;
    }
    None
}

/// The segment `start -> goal` (magnitudes `k0`, `k1`, m) made to start
/// with curvature `kappa` (1/m): by its start magnitude ([`match_curvature`])
/// or, when none reaches it, by its end magnitude (closed form,
/// [`with_start_curvature`]), within [`MAX_TUNING`]. The tuned `(k0, k1)`.
pub fn hold_start_curvature(start: &Pose, goal: &Pose, k0: f64, k1: f64, kappa: f64) -> Option<(f64, f64)> {
    let memo = &mut Memo::new();
    if let Some((t0, t1, _)) = match_in(memo, start, goal, k0, k1, End::Start, kappa) {
        return Some((t0, t1));
    }
    with_start_curvature_in(memo, start, goal, k0, k1, kappa, MAX_TUNING).first().map(|&(t1, _)| (k0, t1))
}

/// The heading of the waypoint `w` (turned by at most [`MAX_HEADING_TURN`])
/// for which the segment `a -> w` (magnitudes `k[0]`, `k[1]`, its branch
/// held) starts with curvature `kappa_a`; None when none does.
fn start_by_heading(memo: &mut Memo, a: &Pose, w: &Pose, k: [f64; 4], kappa_a: f64) -> Option<f64> {
    let (_, branch) = memo.selected(a, w, k[0], k[1])?;
    let at = |turn: f64| Pose::new(w.x, w.y, w.heading + turn).ok();
    let (pa, ua) = (a.position(), a.direction());
    let residual = |turn: f64| {
        let wt = at(turn)?;
        let ends = Ends { p0: pa, p5: wt.position(), u0: ua, u1: wt.direction() };
        let c = on_branch(&ends, k[0], k[1], branch)?;
        Some(end_curvature_signed(&c, End::Start) - kappa_a)
    };
    let chord = (w.position() - a.position()).norm();
    let turn = solve_from_zero(residual, MAX_HEADING_TURN, G2_TOLERANCE * kappa_a.abs().max(1.0 / chord))?;
    let wt = at(turn)?;
    (memo.selected(a, &wt, k[0], k[1]).map(|(_, b)| b) == Some(branch)).then_some(wt.heading)
}

/// [`g2_chain`] without a condition at `a`. `right_failed`: the right
/// segment's tuning to the left's end curvature is known to fail (the
/// caller just tried it with these same values).
fn join_at_waypoint(
    memo: &mut Memo,
    a: &Pose,
    w: &Pose,
    b: &Pose,
    k: [f64; 4],
    right_failed: bool,
) -> Option<(f64, [f64; 4])> {
    let (left, bl) = memo.selected(a, w, k[0], k[1])?;
    let (right, br) = memo.selected(w, b, k[2], k[3])?;
    let by_right = if right_failed {
        None
    } else {
        match_in(memo, w, b, k[2], k[3], End::Start, end_curvature_signed(&left, End::Goal))
            .map(|(k2, _, _)| [k[0], k[1], k2, k[3]])
    };
    let by_left = match_in(memo, a, w, k[0], k[1], End::Goal, end_curvature_signed(&right, End::Start))
        .map(|(_, k1, _)| [k[0], k1, k[2], k[3]]);
    let by_magnitude = match (by_right, by_left) {
        (Some(r), Some(l)) => {
            let change = |t: [f64; 4]| (t[1] / k[1]).ln().abs() + (t[2] / k[2]).ln().abs();
            Some(if change(l) < change(r) { l } else { r })
        }
        (r, l) => r.or(l),
    };
    if let Some(m) = by_magnitude {
        return Some((w.heading, m));
    }
    let at = |turn: f64| Pose::new(w.x, w.y, w.heading + turn).ok();
    let (pa, ua, pb, ub) = (a.position(), a.direction(), b.position(), b.direction());
    let residual = |turn: f64| {
        let wt = at(turn)?;
        let (pw, uw) = (wt.position(), wt.direction());
        let l = on_branch(&Ends { p0: pa, p5: pw, u0: ua, u1: uw }, k[0], k[1], bl)?;
        let r = on_branch(&Ends { p0: pw, p5: pb, u0: uw, u1: ub }, k[2], k[3], br)?;
        Some(end_curvature_signed(&l, End::Goal) - end_curvature_signed(&r, End::Start))
    };
    let chord = (w.position() - a.position()).norm().min((b.position() - w.position()).norm());
    let scale = end_curvature_signed(&left, End::Goal).abs().max(1.0 / chord);
    let turn = solve_from_zero(residual, MAX_HEADING_TURN, G2_TOLERANCE * scale)?;
    let wt = at(turn)?;
    let mut keeps =
        |s: &Pose, g: &Pose, k0: f64, k1: f64, br: usize| memo.selected(s, g, k0, k1).map(|(_, x)| x) == Some(br);
    (keeps(a, &wt, k[0], k[1], bl) && keeps(&wt, b, k[2], k[3], br)).then_some((wt.heading, k))
}

/// The largest change of the waypoint heading [`g2_chain`] makes (rad).
pub const MAX_HEADING_TURN: f64 = std::f64::consts::FRAC_PI_3;

/// [`g2_chain`] for many candidate waypoints `ws` with magnitudes `ks`,
/// in parallel (each row independent: bitwise the same on any thread count;
/// a chain costs tens of microseconds, so parallel from a few rows on).
pub fn g2_chains(
    a: &Pose,
    ws: &[Pose],
    b: &Pose,
    ks: &[[f64; 4]],
    start_curvature: Option<f64>,
) -> Vec<Option<(f64, [f64; 4])>> {
    map_indexed_with(ws.len(), 8, 4, |i| g2_chain(a, &ws[i], b, ks[i], start_curvature))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hermite::{from_poses, from_poses_all, Select};

    fn pose(x: f64, y: f64, h: f64) -> Pose {
        Pose::new(x, y, h).unwrap()
    }

    #[test]
    fn one_branch_is_bitwise_the_full_solve() {
        let mut x = 0.37f64;
        let mut next = || {
            x = (x * 3.9 * (1.0 - x)).clamp(1e-6, 1.0 - 1e-6);
            x
        };
        for _ in 0..200 {
            let s = pose(next() * 20.0 - 10.0, next() * 20.0 - 10.0, next() * 6.3);
            let g = pose(next() * 20.0 + 15.0, next() * 20.0 - 10.0, next() * 6.3);
            let (k0, k1) = (next() * 40.0 + 0.5, next() * 40.0 + 0.5);
            let all = from_poses_all(&s, &g, Some(k0), Some(k1)).unwrap();
            for (b, c) in all.iter().enumerate() {
                assert_eq!(on_branch(&Ends::new(&s, &g), k0, k1, b).unwrap(), *c, "branch {b}");
            }
        }
    }

    #[test]
    fn a_tuned_end_has_the_target_curvature() {
        let (s, g) = (pose(0.0, 0.0, 0.3), pose(10.0, 4.0, -0.2));
        let mut found = 0;
        for target in [-0.3, -0.05, 0.0, 0.02, 0.2] {
            for end in [End::Start, End::Goal] {
                if let Some((k0, k1, c)) = match_curvature(&s, &g, 10.0, 10.0, end, target) {
                    let got = end_curvature_signed(&c, end);
                    assert!((got - target).abs() <= 1e-11 * target.abs().max(0.1), "{end:?} {target}: {got}");
                    let again = from_poses(&s, &g, Some(k0), Some(k1), Select::Rotation).unwrap();
                    assert_eq!(again, c);
                    found += 1;
                }
            }
        }
        // An end's curvature keeps the sign the geometry gives it: here
        // kappa(0) > 0 and kappa(1) < 0, so 4 of the 10 targets are reachable.
        assert!(found >= 4, "only {found} of 10 targets reached");
    }

    #[test]
    fn a_g2_chain_joins_with_equal_curvature() {
        let (a, w, b) = (pose(0.0, 0.0, 0.0), pose(15.0, 6.0, 0.4), pose(30.0, 0.0, -0.5));
        let k = [15.0, 16.0, 16.0, 15.0];
        let (h, t) = g2_chain(&a, &w, &b, k, None).expect("a G2 join");
        let w = pose(w.x, w.y, h);
        let l = from_poses(&a, &w, Some(t[0]), Some(t[1]), Select::Rotation).unwrap();
        let r = from_poses(&w, &b, Some(t[2]), Some(t[3]), Select::Rotation).unwrap();
        let (kl, kr) = (l.curvature(1.0), r.curvature(0.0));
        assert!((kl - kr).abs() <= 1e-11 * kl.abs().max(1.0 / 15.0), "{kl} vs {kr}");
        // Independently: second differences of the points on both sides.
        let h = 1e-4;
        let fd = |c: &PlanarPH, t0: f64, dir: f64| {
            let (p0, p1, p2) = (c.point(t0), c.point(t0 + dir * h), c.point(t0 + 2.0 * dir * h));
            let d1 = (p1 - p0) / (dir * h);
            let d2 = (p2 - p1 * 2.0 + p0) / (h * h);
            (d1.conj() * d2).im / d1.norm().powi(3)
        };
        let (fl, fr) = (fd(&l, 1.0, -1.0), fd(&r, 0.0, 1.0));
        assert!((fl - fr).abs() < 1e-3 * kl.abs().max(0.05), "{fl} vs {fr}");
    }

    #[test]
    fn a_straight_start_is_held() {
        // Flying straight (kappa 0): no start magnitude gives kappa(0) = 0;
        // the magnitude into the waypoint, or its heading, may.
        let a = pose(0.0, 0.0, std::f64::consts::FRAC_PI_2);
        let b = pose(0.0, 180.0, std::f64::consts::FRAC_PI_2);
        let (mut held, mut tried) = (0, 0);
        for (x, y) in [(8.0, 40.0), (-8.0, 40.0), (10.0, 60.0), (6.0, 30.0)] {
            for h in [1.2, 1.4, 1.57, 1.75, 1.95] {
                for m in [0.7, 1.0, 1.5, 2.5] {
                    let w = pose(x, y, h);
                    let c1 = (x * x + y * y).sqrt();
                    let c2 = (x * x + (180.0 - y) * (180.0 - y)).sqrt();
                    let k = [m * c1, m * c1, m * c2, m * c2];
                    tried += 1;
                    let Some((hw, t)) = g2_chain(&a, &w, &b, k, Some(0.0)) else { continue };
                    let w = pose(x, y, hw);
                    let l = from_poses(&a, &w, Some(t[0]), Some(t[1]), Select::Rotation).unwrap();
                    let r = from_poses(&w, &b, Some(t[2]), Some(t[3]), Select::Rotation).unwrap();
                    let scale = l.max_curvature().0.max(r.max_curvature().0).max(1.0 / c1);
                    assert!(l.curvature(0.0).abs() <= 1e-11 * scale, "{}", l.curvature(0.0));
                    assert!((l.curvature(1.0) - r.curvature(0.0)).abs() <= 1e-11 * scale);
                    held += 1;
                }
            }
        }
        // 9 of the 80 (4 without the end-magnitude and heading routes).
        assert!(held >= 6, "{held} of {tried}");
    }

    #[test]
    fn a_start_curvature_is_kept_while_the_waypoint_joins() {
        let (a, w, b) = (pose(0.0, 0.0, 0.0), pose(15.0, 6.0, 0.4), pose(30.0, 0.0, -0.5));
        let mut found = 0;
        for kappa_a in [0.01, 0.05, 0.1] {
            if let Some((h, t)) = g2_chain(&a, &w, &b, [15.0, 16.0, 16.0, 15.0], Some(kappa_a)) {
                let w = pose(w.x, w.y, h);
                let l = from_poses(&a, &w, Some(t[0]), Some(t[1]), Select::Rotation).unwrap();
                let r = from_poses(&w, &b, Some(t[2]), Some(t[3]), Select::Rotation).unwrap();
                assert!((l.curvature(0.0) - kappa_a).abs() <= 1e-11, "{}", l.curvature(0.0));
                assert!(
                    (l.curvature(1.0) - r.curvature(0.0)).abs() <= 1e-11,
                    "{} {}",
                    l.curvature(1.0),
                    r.curvature(0.0)
                );
                found += 1;
            }
        }
        assert!(found >= 2, "{found}");
    }
}
