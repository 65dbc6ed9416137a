//! Clearance over many curves and obstacles: the `(N, K)` matrix and the
//! nearest obstacle per curve.
//!
//! Every curve is computed independently (no reductions across curves), so
//! results are bit-identical whatever the number of threads. The work of a
//! curve grows with the number of obstacles, so the batches go parallel
//! above a work estimate (curves x obstacles), not a curve count. Per
//! curve nothing is allocated except, above [`CANDIDATES`] obstacles near
//! enough to matter, the list of those.

use crate::clearance::{self, Clearance};
use crate::geometry::{Aabb, Shape};
use crate::quintic::PlanarPH;
use crate::C;
use rayon::prelude::*;

/// Estimated cost (ns, one thread) of an exact curve-obstacle clearance and
/// of a bounding-box distance.
const EXACT_NS: f64 = 1500.0;
const BOX_NS: f64 = 5.0;
/// Work (ns) above which a batch is split over rayon tasks of about a
/// quarter of it each (a task costs a few microseconds to schedule).
const PARALLEL_WORK_NS: f64 = 200_000.0;
/// Obstacles that can hold a curve's minimum kept on the stack.
const CANDIDATES: usize = 32;

/// Items from which a batch of `per_item_ns` items runs in parallel, and
/// the items per rayon task.
fn parallel_plan(per_item_ns: f64) -> (usize, usize) {
    let per = per_item_ns.max(1.0);
    ((PARALLEL_WORK_NS / per).ceil().max(2.0) as usize, (0.25 * PARALLEL_WORK_NS / per).ceil().max(1.0) as usize)
}

/// Clearance of every curve from every obstacle, row-major `(N, K)`.
/// With `cutoff`, pairs whose bounding boxes are farther apart than it are
/// not computed exactly: their distance is reported as `+inf`.
pub fn clearance_matrix(curves: &[PlanarPH], shapes: &[Shape], cutoff: Option<f64>) -> Vec<Clearance> {
    let k = shapes.len();
    let boxes = shape_boxes(shapes);
    let far = Clearance { distance: f64::INFINITY, t: 0.0, point: C::new(f64::NAN, f64::NAN), intersects: false };
    let mut out = vec![far; curves.len() * k];
    if k == 0 {
        return out;
    }
    let row = |i: usize, row: &mut [Clearance]| {
        let cb = Aabb::of_points(&curves[i].control_points());
        for j in 0..k {
            if let Some(c) = cutoff {
                if cb.distance(&boxes[j]) > c {
                    row[j].point = curves[i].point(0.0);
                    continue;
                }
            }
            row[j] = clearance::clearance(&curves[i], &shapes[j]);
        }
    };
    let (threshold, chunk) = parallel_plan(k as f64 * EXACT_NS);
    if curves.len() < threshold {
        out.chunks_mut(k).enumerate().for_each(|(i, r)| row(i, r));
    } else {
        out.par_chunks_mut(k).with_min_len(chunk).enumerate().for_each(|(i, r)| row(i, r));
    }
    out
}

/// Per curve, the nearest obstacle and its clearance (`None` without
/// obstacles): [`min_clearance_of`] for each curve.
pub fn min_clearance(curves: &[PlanarPH], shapes: &[Shape], cutoff: Option<f64>) -> Vec<Option<(usize, Clearance)>> {
    let boxes = shape_boxes(shapes);
    let (threshold, chunk) = parallel_plan(2.0 * EXACT_NS + shapes.len() as f64 * BOX_NS);
    crate::batch::map_indexed_with(curves.len(), threshold, chunk, |i| {
        min_clearance_of(&curves[i], shapes, &boxes, cutoff)
    })
}

/// The bounding boxes of `shapes`, as [`min_clearance_of`] takes them.
pub fn shape_boxes(shapes: &[Shape]) -> Vec<Aabb> {
    shapes.iter().map(|s| s.aabb()).collect()
}

/// The nearest obstacle to one curve and its clearance (`None` without
/// obstacles); `boxes[j]` is `shapes[j].aabb()` (see [`shape_boxes`]).
/// Obstacles are visited in order of their bounding-box distance and the
/// search stops once that bound exceeds the best found.
///
/// With `cutoff`, distances above `cutoff` may be reported as lower bounds
/// (box distances, or the distance between the convex hulls of the curve's
/// control points and of the obstacle), which skips the root solves:
/// feasibility tests against a safety distance only need `cutoff = d_safe`.
pub fn min_clearance_of(
    curve: &PlanarPH,
    shapes: &[Shape],
    boxes: &[Aabb],
    cutoff: Option<f64>,
) -> Option<(usize, Clearance)> {
    debug_assert_eq!(shapes.len(), boxes.len());
    let cb = Aabb::of_points(&curve.control_points());
    // The nearest box (least squared distance, then least index).
    let mut nearest: Option<(f64, usize)> = None;
    for (j, b) in boxes.iter().enumerate() {
        let d2 = box_distance2(&cb, b);
        if nearest.is_none_or(|(l, _)| d2 < l) {
            nearest = Some((d2, j));
        }
    }
    let (d2, j0) = nearest?;
    let lb0 = d2.sqrt(); // Aabb::distance, bit for bit
    if let Some(c) = cutoff {
        if lb0 > c {
            let p = curve.point(0.0);
            return Some((j0, Clearance { distance: lb0, t: 0.0, point: p, intersects: false }));
        }
    }
    let exact = |j: usize| match cutoff {
        Some(cut) => clearance::clearance_up_to(curve, &shapes[j], cut),
        None => clearance::clearance(curve, &shapes[j]),
    };
    // Only obstacles whose box is no farther than the nearest box's
    // clearance can hold the minimum: those, in order of (box distance, index).
    let first = exact(j0);
    let bound = first.distance;
    let mut stack = [(0.0f64, 0usize); CANDIDATES];
    let mut heap: Vec<(f64, usize)> = Vec::new();
    let mut len = 0;
    let bound2 = bound * bound * (1.0 + 4.0 * f64::EPSILON);
    for (j, b) in boxes.iter().enumerate() {
        let d2 = box_distance2(&cb, b);
        if d2 > bound2 {
            continue;
        }
        let lb = d2.sqrt();
        if j != j0 && lb <= bound {
            if len < CANDIDATES {
                stack[len] = (lb, j);
                len += 1;
            } else {
                if heap.is_empty() {
                    heap.extend_from_slice(&stack);
                }
                heap.push((lb, j));
            }
        }
    }
    let order: &mut [(f64, usize)] = if heap.is_empty() { &mut stack[..len] } else { &mut heap };
    order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut best = (j0, first);
    for &(lb, j) in order.iter() {
        if lb > best.1.distance || best.1.intersects {
            break;
        }
        let c = exact(j);
        if c.distance < best.1.distance || (c.distance == best.1.distance && j < best.0) {
            best = (j, c);
        }
    }
    Some(best)
}

/// The squared distance between two boxes, whose square root is
/// [`Aabb::distance`] bit for bit (the scan over all obstacles skips the root).
#[inline]
fn box_distance2(a: &Aabb, o: &Aabb) -> f64 {
    // Plain comparisons (finite boxes: no NaN handling needed); the sign
    // of a zero gap does not survive the squaring.
    let gap = |lo: f64, hi: f64| if lo > hi { lo } else { hi };
    let dx = gap(gap(o.min.re - a.max.re, a.min.re - o.max.re), 0.0);
    let dy = gap(gap(o.min.im - a.max.im, a.min.im - o.max.im), 0.0);
    dx * dx + dy * dy
}
