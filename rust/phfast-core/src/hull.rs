//! Convex hulls of a few points and the distance between convex polygons,
//! for the cheap clearance lower bound (a curve lies in the hull of its
//! control points). The six-point hull is built on the stack.

use crate::geometry::{cross, point_segment, segments_intersect};
use crate::C;

/// `+ 0.0` turns -0.0 into +0.0: total_cmp orders -0.0 before +0.0, which
/// would split points of equal x and break the chain's monotone order
/// (a vertical control polygon from p0 = (-0, -0) lost its far end).
fn unsigned_zero(z: &C) -> C {
    C::new(z.re + 0.0, z.im + 0.0)
}

fn by_x_then_y(a: &C, b: &C) -> std::cmp::Ordering {
    a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im))
}

/// Monotone chain over `p` (sorted, deduplicated) into `h` (room for
/// `2 p.len()`); returns the hull's length.
fn chain(p: &[C], h: &mut [C]) -> usize {
    if p.len() < 3 {
        h[..p.len()].copy_from_slice(p);
        return p.len();
    }
    let mut len = 0;
    for pass in 0..2 {
        let start = len;
        for k in 0..p.len() {
            let q = if pass == 0 { p[k] } else { p[p.len() - 1 - k] };
            while len >= start + 2 && cross(h[len - 1] - h[len - 2], q - h[len - 2]) <= 0.0 {
                len -= 1;
            }
            h[len] = q;
            len += 1;
        }
        len -= 1;
    }
    len
}

/// Convex hull (counter-clockwise, monotone chain) of a few points.
pub fn convex_hull(pts: &[C]) -> Vec<C> {
    let mut p: Vec<C> = pts.iter().map(unsigned_zero).collect();
    p.sort_by(by_x_then_y);
    p.dedup();
    let mut h = vec![C::new(0.0, 0.0); 2 * p.len()];
    let n = chain(&p, &mut h);
    h.truncate(n);
    h
}

/// [`convex_hull`] of six points (a curve's control points), on the stack:
/// the same vertices in the same order.
pub fn hull6(pts: &[C; 6]) -> ([C; 12], usize) {
    let mut p = pts.map(|z| unsigned_zero(&z));
    // Stable insertion sort: the order of `sort_by`.
    for i in 1..6 {
        let mut j = i;
        while j > 0 && by_x_then_y(&p[j - 1], &p[j]) == std::cmp::Ordering::Greater {
            p.swap(j - 1, j);
            j -= 1;
        }
    }
    let mut m = 0;
    for i in 0..6 {
        if m == 0 || p[m - 1] != p[i] {
            p[m] = p[i];
            m += 1;
        }
    }
    let mut h = [C::new(0.0, 0.0); 12];
    let n = chain(&p[..m], &mut h);
    (h, n)
}

fn inside_convex(hull: &[C], p: C) -> bool {
    let n = hull.len();
    n >= 3 && (0..n).all(|i| cross(hull[(i + 1) % n] - hull[i], p - hull[i]) >= 0.0)
}

/// Edge `i` of a hull (a point's only edge is itself).
fn edge(h: &[C], i: usize) -> (C, C) {
    if h.len() == 1 {
        (h[0], h[0])
    } else {
        (h[i], h[(i + 1) % h.len()])
    }
}

/// Distance between two convex polygons (0 when they overlap), each given
/// by its hull vertices counter-clockwise (a point or a segment allowed).
pub fn convex_distance(a: &[C], b: &[C]) -> f64 {
    convex_distance_unless(a, b, |_| false).unwrap_or(0.0)
}

/// [`convex_distance`], or `None` as soon as a distance `x` it is the least
/// of (0 for an overlap) satisfies `stop(x)`: with `stop` monotone (true
/// for every value below one where it is true), `None` means
/// `stop(convex_distance(a, b))`.
pub fn convex_distance_unless(a: &[C], b: &[C], stop: impl Fn(f64) -> bool) -> Option<f64> {
    let zero = || if stop(0.0) { None } else { Some(0.0) };
    if a.iter().any(|&p| inside_convex(b, p)) || b.iter().any(|&p| inside_convex(a, p)) {
        return zero();
    }
    let mut best = f64::INFINITY;
    for i in 0..a.len() {
        let (p, q) = edge(a, i);
        for j in 0..b.len() {
            let (r, t) = edge(b, j);
            if segments_intersect(p, q, r, t) {
                return zero();
            }
            best = best
                .min(point_segment(p, r, t).0)
                .min(point_segment(q, r, t).0)
                .min(point_segment(r, p, q).0)
                .min(point_segment(t, p, q).0);
            if stop(best) {
                return None;
            }
        }
    }
    Some(best)
}
