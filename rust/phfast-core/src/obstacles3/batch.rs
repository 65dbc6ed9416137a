//! Clearance of many curves from many 3-D obstacles: the `(N, K)` matrix.
//!
//! Every pair is computed on its own (no reduction across pairs), so the
//! result is bit-identical whatever the number of threads; rows go to rayon
//! tasks above a work estimate, as the planar `clearance_matrix`.

use super::{clearance3, clearance3_at_least, curve_box, Clearance3, Curve3, Shape3, P3};
use rayon::prelude::*;

/// Estimated cost (ns, one thread) of one certified pair (20-35 us measured
/// on the planner's pieces against a prism: a path of a few pieces stays on
/// the calling thread, where waking the pool would cost more than it saves).
const PAIR_NS: f64 = 30_000.0;
/// Work (ns) above which the rows run in parallel.
const PARALLEL_WORK_NS: f64 = 200_000.0;

fn box_distance(a: &(P3, P3), b: &(P3, P3)) -> f64 {
    let gap = |k: usize| (b.0[k] - a.1[k]).max(a.0[k] - b.1[k]).max(0.0);
    (gap(0).powi(2) + gap(1).powi(2) + gap(2).powi(2)).sqrt()
}

/// Clearance of every curve from every obstacle, row-major `(N, K)`. With
/// `cutoff` (m), a pair whose bounding boxes are farther apart than it is
/// not computed: its distance is `+inf`, its point the curve's start.
pub fn clearance3_matrix(curves: &[Curve3], shapes: &[Shape3], cutoff: Option<f64>) -> Vec<Clearance3> {
    let k = shapes.len();
    let boxes: Vec<(P3, P3)> = shapes.iter().map(|s| s.aabb()).collect();
    let far = Clearance3 { distance: f64::INFINITY, t: 0.0, point: [f64::NAN; 3], intersects: false };
    let mut out = vec![far; curves.len() * k];
    if k == 0 {
        return out;
    }
    let row = |i: usize, row: &mut [Clearance3]| {
        let cb = curve_box(&curves[i]);
        for j in 0..k {
            if cutoff.is_some_and(|c| box_distance(&cb, &boxes[j]) > c) {
                row[j].point = curves[i][0];
                continue;
            }
            row[j] = clearance3(&curves[i], &shapes[j]);
        }
    };
    let per_row = k as f64 * PAIR_NS;
    let threshold = (PARALLEL_WORK_NS / per_row).ceil().max(2.0) as usize;
    if curves.len() < threshold {
        out.chunks_mut(k).enumerate().for_each(|(i, r)| row(i, r));
    } else {
        let chunk = (0.25 * PARALLEL_WORK_NS / per_row).ceil().max(1.0) as usize;
        out.par_chunks_mut(k).with_min_len(chunk).enumerate().for_each(|(i, r)| row(i, r));
    }
    out
}

/// Estimated cost (ns, one thread) of one decision (most end at the boxes
/// or the first bound).
const DECISION_NS: f64 = 5_000.0;

/// For every curve, whether it is clear of every obstacle by `threshold`
/// (m): [`clearance3_at_least`] for each obstacle, stopping at the first
/// that fails. Each curve on its own, so the same on any thread count.
pub fn clearance3_at_least_batch(curves: &[Curve3], shapes: &[Shape3], threshold: f64) -> Vec<bool> {
    let one = |cp: &Curve3| shapes.iter().all(|s| clearance3_at_least(cp, s, threshold));
    let per_curve = shapes.len().max(1) as f64 * DECISION_NS;
    if (curves.len() as f64) * per_curve < PARALLEL_WORK_NS {
        return curves.iter().map(one).collect();
    }
    let chunk = (0.25 * PARALLEL_WORK_NS / per_curve).ceil().max(1.0) as usize;
    curves.par_iter().with_min_len(chunk).map(one).collect()
}
