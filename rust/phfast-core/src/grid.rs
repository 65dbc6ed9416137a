//! Staged scores of one pose pair over a grid of tangent magnitudes, on all
//! four Hermite branches at once: the inner loop of a single-quintic planner
//! that tunes `(k0, k1)` and the branch under curvature, length and
//! clearance constraints.
//!
//! Each score is the one of the single-curve operation (`length`,
//! `max_curvature`, [`batch::min_clearance_of`]), bit for bit; the stages
//! only decide which are computed. Rows are independent (no reductions), so
//! results do not depend on the number of threads.

use crate::batch::{self, map_indexed_with};

/// Rows from which the grid scores run in parallel.
pub const GRID_PARALLEL_THRESHOLD: usize = 256;
use crate::error::{invalid, PhResult};
use crate::geometry::{Aabb, Shape};
use crate::hermite::{self, Pose};
use crate::quintic::PlanarPH;

/// Scores of `4 N` curves, branch-major: entry `b * n + i` is branch `b`
/// (`Select::Branch(b)`, `hermite_all`'s order) at magnitudes `(k0[i], k1[i])`.
#[derive(Debug, Clone, PartialEq)]
pub struct GridScores {
    /// Number of magnitude pairs `N`.
    pub n: usize,
    /// Exact arc length (m), always computed.
    pub length: Vec<f64>,
    /// Max |kappa| (1/m): exact, or a lower bound above `kappa_cap` (the end
    /// curvature), or `+inf` where the length exceeds `length_cap`.
    pub max_curvature: Vec<f64>,
    /// Min clearance over the shapes (m), as [`batch::min_clearance`] with
    /// `cutoff`; `+inf` where not computed or without shapes.
    pub clearance: Vec<f64>,
}

/// The caps and cutoff of [`pose_pair_grid_scores`], validated.
#[derive(Debug, Clone, Copy)]
struct Caps {
    kappa: f64,
    length: f64,
    cutoff: Option<f64>,
}

/// For one pose pair and `N` magnitude pairs `(k0[i], k1[i])` (m), on each
/// of the four Hermite branches, staged scores with early exits:
/// - length: always exact;
/// - max |kappa|: exact when `length <= length_cap`, else `+inf` (not
///   computed). Before the root solve, the closed-form end curvature
///   `max(|kappa(0)|, |kappa(1)|)` ([`PlanarPH::end_curvature`]) is
///   computed; if it exceeds `kappa_cap`, that value (a lower bound of max
///   |kappa|, `> kappa_cap`) is reported instead of the exact one;
/// - clearance (min over `shapes`, the same code path as
///   [`batch::min_clearance`] with `cutoff`): computed only where
///   `max |kappa| <= kappa_cap` (and `length <= length_cap`), else `+inf`;
///   without shapes `+inf`.
///
/// `kappa_cap` and `length_cap` may be `+inf` (no bound); they and `cutoff`
/// must be `>= 0` and not NaN. `k0` and `k1` must have the same length and
/// hold finite positive values; the first bad row is reported by index.
/// With `branches` (one per row, 0..3), only that branch of each row is
/// scored and the other three are `+inf` throughout (a local search that
/// holds the branch).
#[allow(clippy::too_many_arguments)]
pub fn pose_pair_grid_scores(
    start: &Pose,
    goal: &Pose,
    k0: &[f64],
    k1: &[f64],
    shapes: &[Shape],
    kappa_cap: f64,
    length_cap: f64,
    cutoff: Option<f64>,
    branches: Option<&[usize]>,
) -> PhResult<GridScores> {
    pose_pair_grid_scores_capped(start, goal, k0, k1, shapes, kappa_cap, length_cap, cutoff, branches, None)
}

/// [`pose_pair_grid_scores`] with a length cap per row as well: row `i`'s
/// curves are capped at `min(length_cap, row_length_caps[i])` (each `>= 0`
/// or `+inf`, not NaN). A local search for the shortest curve passes its
/// best length so far: a longer candidate cannot replace it, and skips
/// the curvature and clearance stages.
#[allow(clippy::too_many_arguments)]
pub fn pose_pair_grid_scores_capped(
    start: &Pose,
    goal: &Pose,
    k0: &[f64],
    k1: &[f64],
    shapes: &[Shape],
    kappa_cap: f64,
    length_cap: f64,
    cutoff: Option<f64>,
    branches: Option<&[usize]>,
    row_length_caps: Option<&[f64]>,
) -> PhResult<GridScores> {
    let n = k0.len();
    if k1.len() != n {
        return invalid(format!("k0 has {n} values but k1 has {}", k1.len()));
    }
    if let Some(rc) = row_length_caps {
        if rc.len() != n {
            return invalid(format!("row_length_caps has {} values but k0 has {n}", rc.len()));
        }
        if let Some((i, c)) = rc.iter().enumerate().find(|(_, c)| c.is_nan() || **c < 0.0) {
            return invalid(format!("row {i}: row_length_caps must be >= 0 (or +inf), got {c}"));
        }
    }
    if let Some(bs) = branches {
        if bs.len() != n {
            return invalid(format!("branches has {} values but k0 has {n}", bs.len()));
        }
        if let Some((i, b)) = bs.iter().enumerate().find(|(_, b)| **b > 3) {
            return invalid(format!("row {i}: branches must be 0, 1, 2 or 3, got {b}"));
        }
    }
    for (name, v) in [("kappa_cap", Some(kappa_cap)), ("length_cap", Some(length_cap)), ("cutoff", cutoff)] {
        match v {
            Some(x) if x.is_nan() || x < 0.0 => return invalid(format!("{name} must be >= 0 (or +inf), got {x}")),
            _ => {}
        }
    }
    let caps = Caps { kappa: kappa_cap, length: length_cap, cutoff };
    let boxes = batch::shape_boxes(shapes);
    // A row is four curves, often with root solves: parallel from far fewer
    // rows than the light batches.
    let rows = batch::collect_first_error(map_indexed_with(n, GRID_PARALLEL_THRESHOLD, 32, |i| {
        let curves = hermite::from_poses_all(start, goal, Some(k0[i]), Some(k1[i]))?;
        let caps = row_length_caps.map_or(caps, |rc| Caps { length: caps.length.min(rc[i]), ..caps });
        let mut row = [[f64::INFINITY; 3]; 4];
        for (b, c) in curves.iter().enumerate() {
            if branches.is_none_or(|bs| bs[i] == b) {
                row[b] = curve_scores(c, shapes, &boxes, caps);
            }
        }
        Ok(row)
    }))?;
    let mut out =
        GridScores { n, length: vec![0.0; 4 * n], max_curvature: vec![0.0; 4 * n], clearance: vec![0.0; 4 * n] };
    for (i, row) in rows.iter().enumerate() {
        for (b, [len, kappa, clear]) in row.iter().enumerate() {
            out.length[b * n + i] = *len;
            out.max_curvature[b * n + i] = *kappa;
            out.clearance[b * n + i] = *clear;
        }
    }
    Ok(out)
}

/// `[length, max |kappa|, clearance]` of one curve, staged as documented on
/// [`pose_pair_grid_scores`]. The negated tests skip a stage on NaN too.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
fn curve_scores(c: &PlanarPH, shapes: &[Shape], boxes: &[Aabb], caps: Caps) -> [f64; 3] {
    let inf = f64::INFINITY;
    let length = c.length();
    if !(length <= caps.length) {
        return [length, inf, inf];
    }
    let end = c.end_curvature();
    if end > caps.kappa {
        return [length, end, inf];
    }
    let kappa = c.max_curvature().0;
    if !(kappa <= caps.kappa) {
        return [length, kappa, inf];
    }
    let clear = batch::min_clearance_of(c, shapes, boxes, caps.cutoff).map_or(inf, |(_, cl)| cl.distance);
    [length, kappa, clear]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::batch::min_clearance;
    use crate::hermite::{from_poses, Select};
    use crate::C;

    fn log_grid(chord: f64, g: usize) -> (Vec<f64>, Vec<f64>) {
        let (lo, hi) = (0.05f64.ln(), 12.0f64.ln());
        let ks: Vec<f64> = (0..g).map(|i| chord * (lo + (hi - lo) * i as f64 / (g - 1) as f64).exp()).collect();
        let k0 = ks.iter().flat_map(|&a| std::iter::repeat_n(a, g)).collect();
        let k1 = (0..g).flat_map(|_| ks.iter().copied()).collect();
        (k0, k1)
    }

    fn scene() -> Vec<Shape> {
        vec![
            Shape::rectangle(C::new(15.5, 23.0), 8.0, 3.0, 0.0).unwrap(),
            Shape::circle(C::new(10.0, 30.0), 2.5).unwrap(),
            Shape::polygon(vec![C::new(20.0, 10.0), C::new(24.0, 12.0), C::new(21.0, 16.0)]).unwrap(),
        ]
    }

    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    /// Checks every entry against the single-curve operations; returns the
    /// counts of (length skipped, end-curvature bound, exact over the cap,
    /// clearance computed).
    #[allow(clippy::too_many_arguments, clippy::neg_cmp_op_on_partial_ord)]
    fn check_against_single(
        s: &Pose,
        g: &Pose,
        k0: &[f64],
        k1: &[f64],
        shapes: &[Shape],
        kc: f64,
        lc: f64,
        cut: Option<f64>,
    ) -> [usize; 4] {
        let r = pose_pair_grid_scores(s, g, k0, k1, shapes, kc, lc, cut, None).unwrap();
        let n = k0.len();
        assert_eq!((r.n, r.length.len(), r.max_curvature.len(), r.clearance.len()), (n, 4 * n, 4 * n, 4 * n));
        let mut counts = [0; 4];
        for b in 0..4 {
            for i in 0..n {
                let c = from_poses(s, g, Some(k0[i]), Some(k1[i]), Select::Branch(b as u8)).unwrap();
                let j = b * n + i;
                let (len, kappa, clear) = (r.length[j], r.max_curvature[j], r.clearance[j]);
                assert_eq!(len.to_bits(), c.length().to_bits());
                let exact = c.max_curvature().0;
                if !(len <= lc) {
                    assert_eq!((kappa, clear), (f64::INFINITY, f64::INFINITY));
                    counts[0] += 1;
                    continue;
                }
                if c.end_curvature() > kc {
                    assert_eq!(kappa.to_bits(), c.end_curvature().to_bits());
                    assert!(kappa > kc && kappa <= exact, "{kappa} {exact}");
                    assert_eq!(clear, f64::INFINITY);
                    counts[1] += 1;
                    continue;
                }
                assert_eq!(kappa.to_bits(), exact.to_bits());
                if !(kappa <= kc) {
                    assert_eq!(clear, f64::INFINITY);
                    counts[2] += 1;
                    continue;
                }
                let single = min_clearance(&[c], shapes, cut)[0].map_or(f64::INFINITY, |(_, x)| x.distance);
                assert_eq!(clear.to_bits(), single.to_bits());
                counts[3] += 1;
            }
        }
        counts
    }

    #[test]
    fn scores_equal_the_single_curve_operations() {
        let s = Pose::new(14.0, 6.0, 60f64.to_radians()).unwrap();
        let g = Pose::new(17.0, 40.0, 60f64.to_radians()).unwrap();
        let chord = (g.position() - s.position()).norm();
        let (k0, k1) = log_grid(chord, 20);
        let shapes = scene();
        let mut total = [0; 4];
        for (kc, lc, cut) in [(0.25, 3.0 * chord, Some(2.0)), (0.25, 3.0 * chord, None), (1.0, 1.5 * chord, Some(0.0))]
        {
            let c = check_against_single(&s, &g, &k0, &k1, &shapes, kc, lc, cut);
            for k in 0..4 {
                total[k] += c[k];
            }
        }
        assert!(total.iter().all(|&c| c > 0), "every stage is exercised: {total:?}");
        // No caps: everything is computed and exact.
        let c = check_against_single(&s, &g, &k0, &k1, &shapes, f64::INFINITY, f64::INFINITY, Some(1.0));
        assert_eq!(c, [0, 0, 0, 4 * k0.len()]);
        // Other pose pairs, including a U-turn and a turn-around.
        for (s, g) in [
            ((0.0, 0.0, 0.0), (30.0, 5.0, 1.0)),
            ((0.0, 0.0, 0.0), (0.0, 8.0, 3.1)),
            ((5.0, 5.0, 2.0), (20.0, 20.0, -2.5)),
        ] {
            let s = Pose::new(s.0, s.1, s.2).unwrap();
            let g = Pose::new(g.0, g.1, g.2).unwrap();
            let chord = (g.position() - s.position()).norm();
            let (k0, k1) = log_grid(chord, 9);
            check_against_single(&s, &g, &k0, &k1, &shapes, 0.3, 4.0 * chord, Some(1.5));
        }
    }

    #[test]
    fn without_shapes_clearance_is_infinite() {
        let s = Pose::new(0.0, 0.0, 0.3).unwrap();
        let g = Pose::new(10.0, 2.0, -0.4).unwrap();
        let (k0, k1) = log_grid(10.0, 6);
        let r = pose_pair_grid_scores(&s, &g, &k0, &k1, &[], f64::INFINITY, f64::INFINITY, None, None).unwrap();
        assert!(r.clearance.iter().all(|&c| c == f64::INFINITY));
        assert!(r.max_curvature.iter().all(|k| k.is_finite()));
        let e = pose_pair_grid_scores(&s, &g, &[], &[], &[], 1.0, 1.0, None, None).unwrap();
        assert_eq!((e.n, e.length.len()), (0, 0));
    }

    #[test]
    fn end_curvature_is_the_closed_form() {
        let s = Pose::new(1.0, 2.0, 0.7).unwrap();
        let g = Pose::new(9.0, -3.0, 2.2).unwrap();
        for k in [0.5, 3.0, 20.0] {
            for c in hermite::from_poses_all(&s, &g, Some(k), Some(1.7 * k)).unwrap() {
                let [w0, w1, w2] = c.w;
                let a = 4.0 * (w0.conj() * w1).im.abs() / w0.norm_sqr().powi(2);
                let b = 4.0 * (w1.conj() * w2).im.abs() / w2.norm_sqr().powi(2);
                let e = c.end_curvature();
                assert!((e - a.max(b)).abs() <= 1e-12 * e, "{e} {a} {b}");
                assert!((c.curvature(0.0).abs() - a).abs() <= 1e-12 * a.max(1e-300));
                assert!(e <= c.max_curvature().0);
            }
        }
        // Extreme sizes: the power-of-two scaling keeps |w|^4 in range.
        for scale in [2f64.powi(-300), 2f64.powi(300)] {
            let s2 = Pose::new(s.x * scale, s.y * scale, s.heading).unwrap();
            let g2 = Pose::new(g.x * scale, g.y * scale, g.heading).unwrap();
            let a = pose_pair_grid_scores(&s, &g, &[3.0], &[5.0], &[], 0.0, f64::INFINITY, None, None).unwrap();
            let b =
                pose_pair_grid_scores(&s2, &g2, &[3.0 * scale], &[5.0 * scale], &[], 0.0, f64::INFINITY, None, None)
                    .unwrap();
            for j in 0..4 {
                let (ka, kb) = (a.max_curvature[j], b.max_curvature[j] * scale);
                assert!(kb.is_finite() && (ka - kb).abs() <= 1e-12 * ka, "{ka} {kb}");
            }
        }
    }

    #[test]
    fn bad_input_is_rejected_with_its_row() {
        let s = Pose::new(0.0, 0.0, 0.0).unwrap();
        let g = Pose::new(10.0, 0.0, 0.0).unwrap();
        let inf = f64::INFINITY;
        let run = |k0: &[f64], k1: &[f64], kc: f64, lc: f64, cut: Option<f64>| {
            format!("{}", pose_pair_grid_scores(&s, &g, k0, k1, &[], kc, lc, cut, None).unwrap_err())
        };
        assert!(run(&[1.0, 2.0], &[1.0], inf, inf, None).contains("k1 has 1"));
        let e = run(&[1.0, 2.0, f64::NAN, 0.0], &[1.0; 4], inf, inf, None);
        assert!(e.starts_with("row 2:") && e.contains("k0"), "{e}");
        let e = run(&[1.0, 2.0], &[1.0, -1.0], inf, inf, None);
        assert!(e.starts_with("row 1:") && e.contains("k1"), "{e}");
        assert!(run(&[1.0], &[1.0], f64::NAN, inf, None).contains("kappa_cap"));
        assert!(run(&[1.0], &[1.0], 1.0, -1.0, None).contains("length_cap"));
        assert!(run(&[1.0], &[1.0], 1.0, 1.0, Some(-0.5)).contains("cutoff"));
        let e = format!("{}", pose_pair_grid_scores(&s, &s, &[1.0], &[1.0], &[], inf, inf, None, None).unwrap_err());
        assert!(e.starts_with("row 0:"), "{e}");
    }

    #[test]
    fn one_branch_per_row_scores_only_that_branch() {
        let s = Pose::new(14.0, 6.0, 1.0).unwrap();
        let g = Pose::new(17.0, 40.0, 1.0).unwrap();
        let (k0, k1) = log_grid(34.0, 6);
        let shapes = scene();
        let all = pose_pair_grid_scores(&s, &g, &k0, &k1, &shapes, 0.4, 120.0, Some(2.0), None).unwrap();
        let bs: Vec<usize> = (0..k0.len()).map(|i| i % 4).collect();
        let one = pose_pair_grid_scores(&s, &g, &k0, &k1, &shapes, 0.4, 120.0, Some(2.0), Some(&bs)).unwrap();
        let n = k0.len();
        for i in 0..n {
            for b in 0..4 {
                let j = b * n + i;
                if b == bs[i] {
                    assert_eq!(one.length[j].to_bits(), all.length[j].to_bits());
                    assert_eq!(one.max_curvature[j].to_bits(), all.max_curvature[j].to_bits());
                    assert_eq!(one.clearance[j].to_bits(), all.clearance[j].to_bits());
                } else {
                    assert!(one.length[j].is_infinite() && one.clearance[j].is_infinite());
                }
            }
        }
        let bad = vec![4usize; n];
        let e =
            format!("{}", pose_pair_grid_scores(&s, &g, &k0, &k1, &shapes, 0.4, 120.0, None, Some(&bad)).unwrap_err());
        assert!(e.contains("branches"), "{e}");
    }

    #[test]
    fn row_length_caps_cap_each_row_as_the_scalar_cap_would() {
        let s = Pose::new(14.0, 6.0, 1.0).unwrap();
        let g = Pose::new(17.0, 40.0, 1.0).unwrap();
        let (k0, k1) = log_grid(34.0, 7);
        let shapes = scene();
        let n = k0.len();
        let caps: Vec<f64> = (0..n).map(|i| [40.0, 60.0, f64::INFINITY, 0.0, 35.0][i % 5]).collect();
        let capped =
            pose_pair_grid_scores_capped(&s, &g, &k0, &k1, &shapes, 0.4, 120.0, Some(2.0), None, Some(&caps)).unwrap();
        let mut binding = 0;
        for i in 0..n {
            // Row i alone, with its cap as the scalar cap: the same bits.
            let one = pose_pair_grid_scores(
                &s,
                &g,
                &k0[i..=i],
                &k1[i..=i],
                &shapes,
                0.4,
                caps[i].min(120.0),
                Some(2.0),
                None,
            )
            .unwrap();
            for b in 0..4 {
                let j = b * n + i;
                assert_eq!(capped.length[j].to_bits(), one.length[b].to_bits());
                assert_eq!(capped.max_curvature[j].to_bits(), one.max_curvature[b].to_bits());
                assert_eq!(capped.clearance[j].to_bits(), one.clearance[b].to_bits());
                binding += usize::from(capped.length[j] > caps[i]);
            }
        }
        assert!(binding > 0 && binding < 4 * n, "{binding}");
        let err = |caps: &[f64]| {
            format!(
                "{}",
                pose_pair_grid_scores_capped(&s, &g, &k0, &k1, &[], 1.0, 1.0, None, None, Some(caps)).unwrap_err()
            )
        };
        assert!(err(&caps[1..]).contains("row_length_caps has"));
        let mut bad = caps.clone();
        bad[3] = f64::NAN;
        assert!(err(&bad).starts_with("row 3:"));
        bad[3] = -1.0;
        assert!(err(&bad).starts_with("row 3:"));
    }

    #[test]
    fn thread_count_independent() {
        let s = Pose::new(14.0, 6.0, 1.0).unwrap();
        let g = Pose::new(17.0, 40.0, 1.0).unwrap();
        let n = 2 * batch::PARALLEL_THRESHOLD + 77;
        let k0: Vec<f64> = (0..n).map(|i| 2.0 + (i % 97) as f64 * 0.7).collect();
        let k1: Vec<f64> = (0..n).map(|i| 1.0 + (i % 89) as f64 * 0.9).collect();
        let shapes = scene();
        let run = || pose_pair_grid_scores(&s, &g, &k0, &k1, &shapes, 0.4, 120.0, Some(2.0), None).unwrap();
        let many = run();
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(run);
        assert_eq!(bits(&many.length), bits(&one.length));
        assert_eq!(bits(&many.max_curvature), bits(&one.max_curvature));
        assert_eq!(bits(&many.clearance), bits(&one.clearance));
        for i in (0..n).step_by(1013) {
            let r =
                pose_pair_grid_scores(&s, &g, &k0[i..=i], &k1[i..=i], &shapes, 0.4, 120.0, Some(2.0), None).unwrap();
            for b in 0..4 {
                assert_eq!(r.clearance[b].to_bits(), many.clearance[b * n + i].to_bits());
            }
        }
    }
}
