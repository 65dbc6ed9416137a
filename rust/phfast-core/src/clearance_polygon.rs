//! Exact clearance between a curve and a polygon (convex or not, possibly
//! rounded): the first crossing of the boundary, else the least distance
//! over the curve's end points, the edges' interior critical points and the
//! vertices' minima. Every feature is first tested against a certified bound
//! (box distance, the control points' side of an edge line, the Bernstein
//! bound of the squared distance to a vertex), so most root solves are
//! skipped; nothing allocates.

use crate::clearance::{contact_from_roots, Clearance};
use crate::clearance_polys::CurvePolys;
use crate::geometry::{cross, Aabb, PolygonShape, Shape};
use crate::quintic::PlanarPH;
use crate::C;

/// Polygons with at most this many edges are measured edge by edge at the
/// interior samples (parry's tree pays off above).
const SMALL_POLYGON: usize = 16;

fn edge_param(p: C, a: C, e: C) -> f64 {
    ((p - a).conj() * e).re / e.norm_sqr()
}

/// First parameter where the curve crosses the polygon boundary, if any.
fn first_crossing(cp: &CurvePolys, poly: &PolygonShape) -> Option<f64> {
    let mut first: Option<f64> = None;
    for (a, b) in poly.edges() {
        let e = b - a;
        if Aabb::of_points(&[a, b]).distance(&cp.aabb) > 0.0 || !may_cross_segment(cp, a, e) {
            continue; // certified: no root of the line's polynomial on the edge
        }
        for &t in cp.line(a, e, 0.0).as_slice() {
            let p = eval_r(cp, t);
            let u = edge_param(p, a, e);
            if (-1e-12..=1.0 + 1e-12).contains(&u) && first.is_none_or(|f| t < f) {
                first = Some(t);
            }
        }
    }
    first
}

fn eval_r(cp: &CurvePolys, t: f64) -> C {
    let mut acc = C::new(0.0, 0.0);
    for k in (0..6).rev() {
        acc = acc * t + cp.r[k];
    }
    acc
}

/// Distance from `p` to the boundary: parry's projection, or edge by edge
/// (squared, one root) for small polygons: an upper-bound sample, so its
/// rounding is free.
fn sample_distance(poly: &PolygonShape, p: C) -> f64 {
    let v = poly.vertices();
    if v.len() > SMALL_POLYGON || !(p.re.abs().max(p.im.abs()) < 1e150) {
        return poly.boundary_distance(p);
    }
    let mut d2 = f64::INFINITY;
    for (a, b) in poly.edges() {
        let e = b - a;
        let l2 = e.norm_sqr();
        let u = if l2 > 0.0 { (((p - a).conj() * e).re / l2).clamp(0.0, 1.0) } else { 0.0 };
        d2 = d2.min((p - (a + e * u)).norm_sqr());
    }
    d2.sqrt()
}

/// True when the projections of all control points onto the edge's
/// direction fall before its start or after its end: no interior point of
/// the edge is then the nearest to any curve point.
fn beside_edge(cp: &CurvePolys, a: C, e: C) -> bool {
    let l2 = e.norm_sqr();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in &cp.cp {
        let u = ((p - a).conj() * e).re / l2;
        lo = lo.min(u);
        hi = hi.max(u);
    }
    hi < -1e-12 || lo > 1.0 + 1e-12
}

pub(crate) fn polygon_clearance(
    curve: &PlanarPH,
    cp: &CurvePolys,
    shape: &Shape,
    poly: &PolygonShape,
    rounding: f64,
) -> Clearance {
    // A contact: reported at the first entry into the (rounded) obstacle.
    let contact = |t_base: f64| {
        let t = if rounding > 0.0 {
            contact_from_roots(curve, cp, shape, 0.0).map(|(t, _)| t).unwrap_or(t_base)
        } else {
            t_base
        };
        Clearance { distance: 0.0, t, point: cp.point(t), intersects: true }
    };
    let start = cp.point(0.0);
    if poly.contains(start) {
        return contact(0.0);
    }
    if let Some(t) = first_crossing(cp, poly) {
        return contact(t);
    }
    // The curve lies outside: minimise the distance to the boundary. The
    // end points are candidates; interior samples give an upper bound that
    // lets most features be skipped.
    let mut best = (f64::INFINITY, 0.0);
    for k in 0..=8 {
        let t = k as f64 / 8.0;
        let p = cp.point(t);
        let d = if k == 0 || k == 8 { poly.boundary_distance(p) } else { sample_distance(poly, p) };
        if d < best.0 {
            best = (d, t);
        }
    }
    // The vertex with the least bound first (it tightens `best` the most),
    // then the others while their bound can beat it (bounds kept for small
    // polygons, recomputed for large ones).
    let verts = poly.vertices();
    let mut bounds = [f64::INFINITY; SMALL_POLYGON];
    let mut first = (f64::INFINITY, usize::MAX);
    for (i, &v) in verts.iter().enumerate() {
        if cp.aabb.distance_to_point(v) < best.0 {
            let lb = cp.point_lower_bound(v);
            if i < SMALL_POLYGON {
                bounds[i] = lb;
            }
            if lb < first.0 {
                first = (lb, i);
            }
        }
    }
    if first.0 < best.0 {
        cp.point_min(verts[first.1], &mut best);
        for (i, &v) in verts.iter().enumerate() {
            let lb = if i < SMALL_POLYGON { bounds[i] } else { 0.0 };
            if i != first.1 && lb < best.0 && cp.aabb.distance_to_point(v) < best.0 {
                cp.point_min(v, &mut best);
            }
        }
    }
    for (a, b) in poly.edges() {
        if Aabb::of_points(&[a, b]).distance(&cp.aabb) >= best.0 {
            continue;
        }
        let e = b - a;
        if cp.line_lower_bound(a, e) >= best.0 || beside_edge(cp, a, e) {
            continue;
        }
        for &t in cp.parallel(e).as_slice() {
            let p = cp.point(t);
            let u = edge_param(p, a, e);
            if u > 0.0 && u < 1.0 {
                let d = cross(e, p - a).abs() / e.norm();
                if d < best.0 {
                    best = (d, t);
                }
            }
        }
    }
    let (d, t) = best;
    if d <= rounding {
        return contact(t);
    }
    Clearance { distance: d - rounding, t, point: cp.point(t), intersects: false }
}

/// De Casteljau halving of a degree-5 Bernstein polynomial.
fn halves5(b: &[f64; 6]) -> ([f64; 6], [f64; 6]) {
    let mut w = *b;
    let mut left = [0.0f64; 6];
    let mut right = [0.0f64; 6];
    for r in 0..6 {
        left[r] = w[0];
        right[5 - r] = w[5 - r];
        for i in 0..5 - r {
            w[i] = 0.5 * (w[i] + w[i + 1]);
        }
    }
    (left, right)
}

/// Halvings at most in [`may_cross_segment`] before it answers "maybe".
const CROSS_DEPTH: u32 = 6;

/// False when the curve certainly does not meet the segment `[a, a + e]`
/// (nor come within rounding of it): on every piece of a few halvings,
/// either the side of the edge's line, `Im(conj(e) (r - a))`, keeps its
/// sign with a margin, or the projection onto the edge,
/// `Re(conj(e) (r - a)) / |e|^2`, stays below about -1e-9 or above 1 + 1e-9.
/// True means "maybe": the caller solves for the crossings.
fn may_cross_segment(cp: &CurvePolys, a: C, e: C) -> bool {
    let l2 = e.norm_sqr();
    let mut side = [0.0f64; 6];
    let mut along = [0.0f64; 6];
    let mut size = 0.0f64;
    for k in 0..6 {
        let d = cp.cp[k] - a;
        let z = e.conj() * d;
        side[k] = z.im;
        along[k] = z.re / l2;
        size = size.max(d.re.abs() + d.im.abs());
    }
    // Well above the rounding of the coefficients and of the root
    // finder's tangency test on the line polynomial.
    let slack = 1e-12 * size * (e.re.abs() + e.im.abs());
    // The projection's margin: beyond the 1e-12 the root check allows, and
    // its rounding for a long curve against a short edge.
    let margin = 1e-9 + 16.0 * f64::EPSILON * size * (e.re.abs() + e.im.abs()) / l2;
    cross_piece(&side, &along, slack, margin, 0)
}

fn cross_piece(side: &[f64; 6], along: &[f64; 6], slack: f64, margin: f64, depth: u32) -> bool {
    let (lo, hi) = side.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(*x), h.max(*x)));
    if lo > slack || hi < -slack {
        return false;
    }
    let (ulo, uhi) = along.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(*x), h.max(*x)));
    if uhi < -margin || ulo > 1.0 + margin {
        return false;
    }
    if depth >= CROSS_DEPTH {
        return true;
    }
    let (sl, sr) = halves5(side);
    let (al, ar) = halves5(along);
    cross_piece(&sl, &al, slack, margin, depth + 1) || cross_piece(&sr, &ar, slack, margin, depth + 1)
}
