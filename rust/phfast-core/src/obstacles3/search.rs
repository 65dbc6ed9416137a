//! The certified branch and bound over curve pieces (local frame).
//!
//! Best first: the piece of least lower bound is halved (de Casteljau) and
//! its midpoint measured, until the least bound is within the tolerance of
//! the least measured distance. A measured point inside the obstacle is a
//! crossing; its first entry is then found depth first, leftmost piece
//! first, skipping every piece certified apart.

use super::local::{Found, Local};
use super::Curve3;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Halvings at most (pieces of 2^-52 of the parameter range).
const MAX_DEPTH: u32 = 52;
/// Pieces examined at most: the search then answers its certified lower
/// bound (never more than the true distance).
const MAX_NODES: usize = 200_000;

/// The two halves of a piece.
pub(crate) fn halves(cp: &Curve3) -> (Curve3, Curve3) {
    let mut l = *cp;
    let mut r = *cp;
    let mut q = *cp;
    l[0] = q[0];
    r[5] = q[5];
    for level in 1..6 {
        for i in 0..6 - level {
            for k in 0..3 {
                q[i][k] = 0.5 * (q[i][k] + q[i + 1][k]);
            }
        }
        l[level] = q[0];
        r[5 - level] = q[5 - level];
    }
    (l, r)
}

struct Node {
    lb: f64,
    t0: f64,
    depth: u32,
    cp: Curve3,
}

impl PartialEq for Node {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Node {}
impl PartialOrd for Node {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Node {
    /// A max-heap on this order pops the least bound, then the earliest piece.
    fn cmp(&self, o: &Self) -> Ordering {
        o.lb.total_cmp(&self.lb).then(o.t0.total_cmp(&self.t0))
    }
}

/// The clearance in the local frame: the least distance over the curve,
/// or a crossing's first entry.
pub(crate) fn clearance(f: &Local) -> Found {
    let cp = &f.cp;
    let d0 = f.point_distance(&cp[0]);
    if d0 == 0.0 {
        return Found { distance: 0.0, t: 0.0, intersects: true };
    }
    let d1 = f.point_distance(&cp[5]);
    let (mut upper, mut best_t) = if d1 < d0 { (d1, 1.0) } else { (d0, 0.0) };
    if upper == 0.0 {
        return first_entry(f);
    }
    let mut heap = BinaryHeap::new();
    heap.push(Node { lb: f.lower_bound(cp, upper - f.tol), t0: 0.0, depth: 0, cp: *cp });
    let mut floor = f64::INFINITY; // least bound of the pieces too small to halve
    let mut nodes = 0;
    while let Some(node) = heap.pop() {
        if node.lb >= upper - f.tol || nodes >= MAX_NODES {
            floor = floor.min(node.lb);
            break;
        }
        nodes += 1;
        let (l, r) = halves(&node.cp);
        let w = 0.5f64.powi(node.depth as i32 + 1);
        let tm = node.t0 + w;
        let dm = f.point_distance(&l[5]);
        if dm < upper {
            upper = dm;
            best_t = tm;
            if dm == 0.0 {
                return first_entry(f);
            }
        }
        if node.depth + 1 >= MAX_DEPTH {
            floor = floor.min(node.lb);
            continue;
        }
        for (piece, t0) in [(l, node.t0), (r, tm)] {
            let lb = f.lower_bound(&piece, upper - f.tol).max(node.lb);
            if lb < upper - f.tol {
                heap.push(Node { lb, t0, depth: node.depth + 1, cp: piece });
            }
        }
    }
    // Certified: the true minimum is in [lower, upper]; upper - lower <= tol
    // unless the node budget or the depth ran out, when the lower bound is
    // the answer (the clearance is never overstated).
    let lower = floor.min(heap.peek().map_or(f64::INFINITY, |n| n.lb));
    if upper - lower > f.tol && lower.is_finite() {
        return Found { distance: lower.max(0.0), t: best_t, intersects: false };
    }
    Found { distance: upper, t: best_t, intersects: false }
}

/// The first entry of a curve known to cross: depth first, left half
/// first; a piece certified apart (bound > 0) is skipped; the first piece
/// met whose start point is inside, or that is within the tolerance of the
/// obstacle and no longer than it, gives the entry parameter.
pub(crate) fn first_entry(f: &Local) -> Found {
    let mut stack = vec![(f.cp, 0.0f64, 0u32)];
    let mut nodes = 0;
    while let Some((cp, t0, depth)) = stack.pop() {
        nodes += 1;
        let d0 = f.point_distance(&cp[0]);
        if d0 == 0.0 {
            return Found { distance: 0.0, t: t0, intersects: true };
        }
        if nodes < MAX_NODES && f.lower_bound(&cp, f64::MIN_POSITIVE) > 0.0 {
            continue;
        }
        // Every point of the piece is within `spread` of its start (the
        // hull): farther than that from the obstacle, the piece is clear;
        // otherwise a piece within the tolerance starts within it too (the
        // clearance3 fuzz target's find: on a box 1.6e-107 m thin the search
        // budget ran out and a piece starting 1.07 x the tolerance away was
        // returned; the test is certified, so it holds past the budget).
        let spread = cp.iter().map(|p| dist(p, &cp[0])).fold(0.0, f64::max);
        if d0 > spread {
            continue;
        }
        // Past the budget only this cheap test prunes, up to a hard cap.
        if spread <= f.tol || depth >= MAX_DEPTH || nodes >= 4 * MAX_NODES {
            return Found { distance: 0.0, t: t0, intersects: true };
        }
        let (l, r) = halves(&cp);
        let tm = t0 + 0.5f64.powi(depth as i32 + 1);
        stack.push((r, tm, depth + 1));
        stack.push((l, t0, depth + 1));
    }
    // Unreachable for a crossing curve (the piece starting at the inside
    // point is met); the end point is inside then.
    Found { distance: 0.0, t: 1.0, intersects: true }
}

/// The answer of [`decide`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Verdict {
    /// Every piece's certified lower bound is `> 0` and `>= threshold`.
    Clear,
    /// A curve point is inside, or closer than `threshold - tol`: the
    /// certified clearance (never more than `tol` above the true minimum)
    /// is below `threshold`.
    Blocked,
    /// The true minimum is within the tolerance of `threshold` (or the
    /// budget ran out): only the exact search can tell.
    Unsure,
}

/// Parameters [`decide`] measures first.
const PROBES: [f64; 3] = [0.5, 0.25, 0.75];

/// Whether the curve's clearance (local units) is `> 0` and `>= threshold`,
/// decided from the same bounds as [`clearance`]: best first, stopping at
/// the first point closer than `threshold - tol` (Blocked), or once every
/// piece left is bounded by `max(threshold, MIN_POSITIVE)` (Clear). Pieces
/// already bounded so are dropped; when the least bound comes within the
/// tolerance of the least measured distance the exact search would stop
/// with a value in that band, so the answer is Unsure.
pub(crate) fn decide(f: &Local, threshold: f64) -> Verdict {
    let need = threshold.max(f64::MIN_POSITIVE);
    let below = threshold - f.tol;
    let blocked = |d: f64| d == 0.0 || d < below;
    let cp = &f.cp;
    let (d0, d1) = (f.point_distance(&cp[0]), f.point_distance(&cp[5]));
    if blocked(d0) || blocked(d1) {
        return Verdict::Blocked;
    }
    let mut upper = d0.min(d1);
    // A few curve points before any bound: a blocked curve (most of the
    // planner's rejects cross or graze the obstacle) is usually caught by
    // one of them, at a fraction of a bound's cost.
    for t in PROBES {
        let d = f.point_distance(&super::curve_point(cp, t));
        if blocked(d) {
            return Verdict::Blocked;
        }
        upper = upper.min(d);
    }
    let lb = f.lower_bound(cp, need);
    if lb >= need {
        return Verdict::Clear;
    }
    let mut heap = BinaryHeap::new();
    heap.push(Node { lb, t0: 0.0, depth: 0, cp: *cp });
    let mut nodes = 0;
    while let Some(node) = heap.pop() {
        if node.lb >= upper - f.tol || nodes >= MAX_NODES || node.depth + 1 >= MAX_DEPTH {
            return Verdict::Unsure;
        }
        nodes += 1;
        let (l, r) = halves(&node.cp);
        let dm = f.point_distance(&l[5]);
        if blocked(dm) {
            return Verdict::Blocked;
        }
        upper = upper.min(dm);
        let tm = node.t0 + 0.5f64.powi(node.depth as i32 + 1);
        for (piece, t0) in [(l, node.t0), (r, tm)] {
            let lb = f.lower_bound(&piece, need).max(node.lb);
            if lb < need {
                heap.push(Node { lb, t0, depth: node.depth + 1, cp: piece });
            }
        }
    }
    Verdict::Clear
}

fn dist(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}
