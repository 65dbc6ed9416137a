//! Obstacle shapes: circles and simple polygons (convex or not), each
//! possibly inflated by a radius (a Minkowski sum with a disk).
//!
//! A polygon keeps its vertices counter-clockwise, its bounding box, and a
//! parry2d polyline of its boundary for point queries. Inflation is kept as
//! a rounding radius: the distance to the inflated shape is
//! `max(0, distance to the base shape - radius)`, exactly.

use crate::error::{invalid, PhResult};
use crate::C;
use parry2d_f64::math::Point;
use parry2d_f64::query::PointQuery;
use parry2d_f64::shape::Polyline;
use std::sync::Arc;

/// An axis-aligned box `[min, max]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub min: C,
    pub max: C,
}

impl Aabb {
    pub fn of_points(pts: &[C]) -> Aabb {
        let mut min = C::new(f64::INFINITY, f64::INFINITY);
        let mut max = C::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
        for p in pts {
            min.re = min.re.min(p.re);
            min.im = min.im.min(p.im);
            max.re = max.re.max(p.re);
            max.im = max.im.max(p.im);
        }
        Aabb { min, max }
    }
    pub fn inflated(&self, d: f64) -> Aabb {
        Aabb { min: self.min - C::new(d, d), max: self.max + C::new(d, d) }
    }
    /// Euclidean distance between two boxes (0 when they overlap).
    pub fn distance(&self, o: &Aabb) -> f64 {
        let dx = (o.min.re - self.max.re).max(self.min.re - o.max.re).max(0.0);
        let dy = (o.min.im - self.max.im).max(self.min.im - o.max.im).max(0.0);
        (dx * dx + dy * dy).sqrt()
    }
    pub fn distance_to_point(&self, p: C) -> f64 {
        self.distance(&Aabb { min: p, max: p })
    }
}

/// A simple polygon, counter-clockwise.
#[derive(Debug, Clone)]
pub struct PolygonShape {
    vertices: Vec<C>,
    /// Convex hull of the vertices (counter-clockwise), for lower bounds.
    hull: Vec<C>,
    aabb: Aabb,
    boundary: Arc<Polyline>,
}

/// Coordinates of smaller magnitude (m) are read as 0. parry's spatial index
/// bins edge centres by dividing by their spread, which overflows when two
/// centres differ by less than about 4e-308 m: a vertex at 2.2e-308 m
/// beside one at 0 made it index out of bounds (a fuzz find). With every
/// non-zero coordinate at least this large, two centres differ by 0 or by
/// more than 1e-286 m.
pub const TINY_COORD: f64 = 1e-270;

fn flush_tiny(z: C) -> C {
    let flush = |x: f64| if x.abs() < TINY_COORD { 0.0 } else { x };
    C::new(flush(z.re), flush(z.im))
}

impl PolygonShape {
    /// Validates and builds: at least 3 finite vertices, non-zero area, no
    /// self-intersection. Clockwise input is reversed; a repeated closing
    /// vertex is dropped.
    pub fn new(mut vertices: Vec<C>) -> PhResult<PolygonShape> {
        if vertices.len() >= 2 && vertices.first() == vertices.last() {
            vertices.pop();
        }
        if vertices.len() < 3 {
            return invalid(format!("a polygon needs at least 3 vertices, got {}", vertices.len()));
        }
        for (i, v) in vertices.iter().enumerate() {
            if !(v.re.is_finite() && v.im.is_finite()) {
                return invalid(format!("polygon vertex {i} must be finite, got ({}, {})", v.re, v.im));
            }
            crate::hermite::check_magnitude(
                || format!("polygon vertex {i} = ({:e}, {:e})", v.re, v.im),
                v.re.abs().max(v.im.abs()),
            )?;
        }
        for v in vertices.iter_mut() {
            *v = flush_tiny(*v);
        }
        let aabb = Aabb::of_points(&vertices);
        let scale = (aabb.max - aabb.min).norm();
        let n = vertices.len();
        for i in 0..n {
            let (a, b) = (vertices[i], vertices[(i + 1) % n]);
            if (b - a).norm() <= 1e-12 * scale {
                return invalid(format!("polygon has a repeated vertex at index {i}"));
            }
        }
        if let Some((i, j)) = first_crossing(&vertices) {
            return invalid(format!("polygon is self-intersecting: edges {i} and {j} cross"));
        }
        // After the crossing test, so that a bow-tie is reported as such.
        let area = signed_area(&vertices);
        if !(area.abs() > 1e-12 * scale * scale) {
            return invalid(format!("polygon has zero area (area {area})"));
        }
        if area < 0.0 {
            vertices.reverse();
        }
        let pts: Vec<Point<f64>> = vertices.iter().map(|v| Point::new(v.re, v.im)).collect();
        let idx: Vec<[u32; 2]> = (0..n as u32).map(|i| [i, (i + 1) % n as u32]).collect();
        // parry's index build can still panic on degenerate spreads of
        // coordinates: refused with a message, never a panic.
        let boundary = match std::panic::catch_unwind(|| Polyline::new(pts, Some(idx))) {
            Ok(b) => Arc::new(b),
            Err(_) => return invalid("polygon's coordinates are too degenerate to index (parry's BVH build failed)"),
        };
        let hull = crate::hull::convex_hull(&vertices);
        Ok(PolygonShape { vertices, hull, aabb, boundary })
    }

    pub fn vertices(&self) -> &[C] {
        &self.vertices
    }

    /// The same polygon moved by `delta` (a rigid motion keeps it valid, so
    /// it is not validated again).
    pub fn translated(&self, delta: C) -> PolygonShape {
        let vertices: Vec<C> = self.vertices.iter().map(|v| flush_tiny(v + delta)).collect();
        let n = vertices.len();
        let pts: Vec<Point<f64>> = vertices.iter().map(|v| Point::new(v.re, v.im)).collect();
        let idx: Vec<[u32; 2]> = (0..n as u32).map(|i| [i, (i + 1) % n as u32]).collect();
        let aabb = Aabb { min: self.aabb.min + delta, max: self.aabb.max + delta };
        let hull = self.hull.iter().map(|v| v + delta).collect();
        PolygonShape { vertices, hull, aabb, boundary: Arc::new(Polyline::new(pts, Some(idx))) }
    }
    pub fn aabb(&self) -> Aabb {
        self.aabb
    }
    /// Convex hull of the vertices, counter-clockwise.
    pub fn hull(&self) -> &[C] {
        &self.hull
    }
    /// Edges `(a, b)`, counter-clockwise.
    pub fn edges(&self) -> impl Iterator<Item = (C, C)> + '_ {
        let n = self.vertices.len();
        (0..n).map(move |i| (self.vertices[i], self.vertices[(i + 1) % n]))
    }
    pub fn area(&self) -> f64 {
        signed_area(&self.vertices)
    }
    pub fn is_convex(&self) -> bool {
        let n = self.vertices.len();
        (0..n).all(|i| {
            let (a, b, c) = (self.vertices[i], self.vertices[(i + 1) % n], self.vertices[(i + 2) % n]);
            cross(b - a, c - b) >= 0.0
        })
    }

    /// Crossing-number point-in-polygon test (boundary counts as inside up
    /// to round-off; callers treat distance 0 as contact anyway).
    pub fn contains(&self, p: C) -> bool {
        let mut inside = false;
        let n = self.vertices.len();
        let mut j = n - 1;
        for i in 0..n {
            let (a, b) = (self.vertices[i], self.vertices[j]);
            if (a.im > p.im) != (b.im > p.im) {
                let x = a.re + (p.im - a.im) * (b.re - a.re) / (b.im - a.im);
                if p.re < x {
                    inside = !inside;
                }
            }
            j = i;
        }
        inside
    }

    /// Distance from a point to the boundary (parry2d polyline projection);
    /// NaN for a non-finite point (parry's projection panics on NaN).
    pub fn boundary_distance(&self, p: C) -> f64 {
        if !(p.re.is_finite() && p.im.is_finite()) {
            return f64::NAN;
        }
        let big = p.re.abs().max(p.im.abs()).max(self.aabb.min.norm()).max(self.aabb.max.norm());
        let size = (self.aabb.max - self.aabb.min).norm();
        if !(big > HUGE) && size >= TINY {
            return self.boundary.distance_to_local_point(&Point::new(p.re, p.im), false);
        }
        // Squared norms would overflow (parry squares them), or the polygon is
        // below parry's absolute tolerances: edge by edge in a frame scaled
        // by a power of two (exact), scaled back. Far points: the largest
        // coordinate brought under 2^501 (the polygon may shrink to tiny
        // sizes; the distance is then dominated by the point's). Tiny
        // polygons: brought to about unit size.
        let e = if big > HUGE {
            big.log2().ceil().min(1023.0) as i32 - 500
        } else {
            size.log2().floor().max(-1000.0) as i32
        };
        let s = (2.0f64).powi(-e);
        let q = p * s;
        let d = self.edges().map(|(a, b)| point_segment(q, a * s, b * s).0).fold(f64::INFINITY, f64::min);
        d / s
    }

    /// Distance from a point to the solid polygon (0 inside).
    pub fn distance_to_point(&self, p: C) -> f64 {
        if self.contains(p) {
            0.0
        } else {
            self.boundary_distance(p)
        }
    }
}

/// Coordinates above this (2^500) are handled in a scaled frame: their
/// squares would overflow.
const HUGE: f64 = 3.273390607896142e150;
/// Polygons smaller than this (2^-30 m, about 1e-9) are measured edge by
/// edge in a scaled frame: parry's tolerances are absolute.
const TINY: f64 = 9.313225746154785e-10;

/// An obstacle: a base shape and an inflation radius (m, >= 0).
#[derive(Debug, Clone)]
pub enum Shape {
    Circle { center: C, radius: f64 },
    Polygon { polygon: Arc<PolygonShape>, rounding: f64 },
}

impl Shape {
    pub fn circle(center: C, radius: f64) -> PhResult<Shape> {
        if !(center.re.is_finite() && center.im.is_finite()) {
            return invalid(format!("circle centre must be finite, got ({}, {})", center.re, center.im));
        }
        if !(radius.is_finite() && radius > 0.0) {
            return invalid(format!("circle radius must be finite and > 0, got {radius}"));
        }
        crate::hermite::check_magnitude(
            || format!("circle (centre ({:e}, {:e}), radius {radius:e})", center.re, center.im),
            center.re.abs().max(center.im.abs()).max(radius),
        )?;
        Ok(Shape::Circle { center, radius })
    }

    pub fn polygon(vertices: Vec<C>) -> PhResult<Shape> {
        Ok(Shape::Polygon { polygon: Arc::new(PolygonShape::new(vertices)?), rounding: 0.0 })
    }

    /// A rectangle of `width` x `height` (m) centred at `center`, rotated by
    /// `angle` (radians, counter-clockwise).
    pub fn rectangle(center: C, width: f64, height: f64, angle: f64) -> PhResult<Shape> {
        for (name, v) in [("width", width), ("height", height)] {
            if !(v.is_finite() && v > 0.0) {
                return invalid(format!("rectangle {name} must be finite and > 0, got {v}"));
            }
        }
        if !angle.is_finite() {
            return invalid(format!("rectangle angle must be finite, got {angle}"));
        }
        let rot = C::new(angle.cos(), angle.sin());
        let (hw, hh) = (0.5 * width, 0.5 * height);
        let corners = [C::new(-hw, -hh), C::new(hw, -hh), C::new(hw, hh), C::new(-hw, hh)];
        Shape::polygon(corners.iter().map(|c| center + rot * c).collect())
    }

    /// The shape grown by `d >= 0` metres in every direction.
    pub fn inflated(&self, d: f64) -> PhResult<Shape> {
        if !(d.is_finite() && d >= 0.0) {
            return invalid(format!("inflation distance must be finite and >= 0, got {d}"));
        }
        Ok(match self {
            Shape::Circle { center, radius } => Shape::Circle { center: *center, radius: radius + d },
            Shape::Polygon { polygon, rounding } => Shape::Polygon { polygon: polygon.clone(), rounding: rounding + d },
        })
    }

    pub fn aabb(&self) -> Aabb {
        match self {
            Shape::Circle { center, radius } => Aabb { min: *center, max: *center }.inflated(*radius),
            Shape::Polygon { polygon, rounding } => polygon.aabb().inflated(*rounding),
        }
    }

    /// Distance from a point to the (inflated) shape, 0 inside; NaN for a
    /// non-finite point.
    pub fn distance_to_point(&self, p: C) -> f64 {
        if !(p.re.is_finite() && p.im.is_finite()) {
            return f64::NAN;
        }
        match self {
            Shape::Circle { center, radius } => ((p - center).norm() - radius).max(0.0),
            Shape::Polygon { polygon, rounding } => (polygon.distance_to_point(p) - rounding).max(0.0),
        }
    }

    /// Smallest enclosing circle `(centre, radius)` (Welzl's algorithm on the
    /// vertices; for an inflated polygon the radius grows by the rounding).
    pub fn enclosing_circle(&self) -> (C, f64) {
        match self {
            Shape::Circle { center, radius } => (*center, *radius),
            Shape::Polygon { polygon, rounding } => {
                let (c, r) = min_enclosing_circle(polygon.vertices());
                (c, r + rounding)
            }
        }
    }

    /// A scene-size scale for relative tolerances.
    pub fn scale(&self) -> f64 {
        let b = self.aabb();
        (b.max - b.min).norm().max(b.max.norm()).max(b.min.norm()).max(1.0)
    }

    /// The same shape moved by `delta`.
    pub fn translated(&self, delta: C) -> Shape {
        match self {
            Shape::Circle { center, radius } => Shape::Circle { center: center + delta, radius: *radius },
            Shape::Polygon { polygon, rounding } => {
                Shape::Polygon { polygon: Arc::new(polygon.translated(delta)), rounding: *rounding }
            }
        }
    }
}

pub fn cross(a: C, b: C) -> f64 {
    a.re * b.im - a.im * b.re
}

fn signed_area(v: &[C]) -> f64 {
    let n = v.len();
    0.5 * (0..n).map(|i| cross(v[i], v[(i + 1) % n])).sum::<f64>()
}

fn orient(a: C, b: C, c: C) -> f64 {
    cross(b - a, c - a)
}

fn on_segment(a: C, b: C, p: C) -> bool {
    p.re >= a.re.min(b.re) && p.re <= a.re.max(b.re) && p.im >= a.im.min(b.im) && p.im <= a.im.max(b.im)
}

/// Closed-segment intersection test (touching counts).
pub fn segments_intersect(a: C, b: C, c: C, d: C) -> bool {
    let (o1, o2, o3, o4) = (orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b));
    if ((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0)) && ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0)) {
        return true;
    }
    (o1 == 0.0 && on_segment(a, b, c))
        || (o2 == 0.0 && on_segment(a, b, d))
        || (o3 == 0.0 && on_segment(c, d, a))
        || (o4 == 0.0 && on_segment(c, d, b))
}

/// A pair of non-adjacent edges `(i, j)`, `i < j`, that intersect, or None.
/// Edge `i` joins vertices `i` and `i + 1`. A sweep over x: the edges in
/// order of their left ends, each tested only against the edges whose
/// x-ranges overlap it (those still active). O(n log n + n k) for k edges
/// active at a time, which is small for the polygons of a scene; a comb of
/// long edges spanning the same x-range is the O(n^2) worst case.
pub fn first_crossing(vertices: &[C]) -> Option<(usize, usize)> {
    let n = vertices.len();
    let edge = |i: usize| (vertices[i], vertices[(i + 1) % n]);
    let lo = |i: usize| {
        let (a, b) = edge(i);
        a.re.min(b.re)
    };
    let hi = |i: usize| {
        let (a, b) = edge(i);
        a.re.max(b.re)
    };
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&p, &q| lo(p).total_cmp(&lo(q)).then(p.cmp(&q)));
    let adjacent = |i: usize, j: usize| i.abs_diff(j) == 1 || i.abs_diff(j) == n - 1;
    let mut active: Vec<usize> = Vec::new();
    let mut found: Option<(usize, usize)> = None;
    for &e in &order {
        let x = lo(e);
        // Edges ending left of this one's start can meet no later edge.
        active.retain(|&f| hi(f) >= x);
        let (a, b) = edge(e);
        for &f in &active {
            if adjacent(e, f) {
                continue;
            }
            let (c, d) = edge(f);
            if segments_intersect(a, b, c, d) {
                let pair = (e.min(f), e.max(f));
                // The lowest pair, so the message does not depend on the sweep.
                if found.is_none_or(|g| pair < g) {
                    found = Some(pair);
                }
            }
        }
        active.push(e);
    }
    found
}

/// Distance from `p` to the segment `[a, b]` and the segment parameter.
pub fn point_segment(p: C, a: C, b: C) -> (f64, f64) {
    let e = b - a;
    let l2 = e.norm_sqr();
    let u = if l2 > 0.0 { (((p - a).conj() * e).re / l2).clamp(0.0, 1.0) } else { 0.0 };
    ((p - (a + e * u)).norm(), u)
}

fn circle2(a: C, b: C) -> (C, f64) {
    let c = (a + b) * 0.5;
    (c, (a - c).norm())
}

fn circle3(a: C, b: C, c: C) -> Option<(C, f64)> {
    let d = 2.0 * cross(b - a, c - a);
    if d == 0.0 {
        return None;
    }
    let (ba, ca) = (b - a, c - a);
    let (b2, c2) = (ba.norm_sqr(), ca.norm_sqr());
    let ux = (ca.im * b2 - ba.im * c2) / d;
    let uy = (ba.re * c2 - ca.re * b2) / d;
    let center = a + C::new(ux, uy);
    Some((center, (center - a).norm()))
}

/// Minimal enclosing circle of a small point set (iterative Welzl; the
/// input order is fixed, so the result is deterministic).
pub fn min_enclosing_circle(pts: &[C]) -> (C, f64) {
    let inside = |c: &(C, f64), p: C| (p - c.0).norm() <= c.1 * (1.0 + 1e-12) + 1e-300;
    let mut circ = (pts[0], 0.0);
    for i in 1..pts.len() {
        if inside(&circ, pts[i]) {
            continue;
        }
        circ = (pts[i], 0.0);
        for j in 0..i {
            if inside(&circ, pts[j]) {
                continue;
            }
            circ = circle2(pts[i], pts[j]);
            for k in 0..j {
                if !inside(&circ, pts[k]) {
                    circ = circle3(pts[i], pts[j], pts[k]).unwrap_or(circ);
                }
            }
        }
    }
    circ
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Vec<C> {
        vec![C::new(0.0, 0.0), C::new(1.0, 0.0), C::new(1.0, 1.0), C::new(0.0, 1.0)]
    }

    #[test]
    fn polygon_validation() {
        assert!(PolygonShape::new(square()).is_ok());
        assert!(PolygonShape::new(square()[..2].to_vec()).is_err());
        let bowtie = vec![C::new(0.0, 0.0), C::new(1.0, 1.0), C::new(1.0, 0.0), C::new(0.0, 1.0)];
        assert!(PolygonShape::new(bowtie).is_err());
        let flat = vec![C::new(0.0, 0.0), C::new(1.0, 0.0), C::new(2.0, 0.0)];
        assert!(PolygonShape::new(flat).is_err());
        let mut cw = square();
        cw.reverse();
        let p = PolygonShape::new(cw).unwrap();
        assert!(p.area() > 0.0);
    }

    #[test]
    fn a_vertex_at_the_smallest_normal_number_indexes_without_a_panic() {
        // The exploratory fuzz find: edge centres (-55.2, 0) and (-55.2,
        // 1.1e-308) overflowed parry's binning (8 / 1.1e-308 = inf). Without
        // the flush, parry panics inside the build and the polygon is refused.
        let v = vec![
            C::new(-0.0, -0.0),
            C::new(-110.4375, 0.0),
            C::new(-0.0, f64::MIN_POSITIVE),
            C::new(51.875, 18.0625),
            C::new(100.125, -15.875244140625),
        ];
        // Read with that vertex at 0, the sliver is degenerate and refused
        // as such, by phfast's own test (before: by a caught parry panic).
        let e = PolygonShape::new(v).unwrap_err().to_string();
        assert!(e.contains("self-intersecting") && !e.contains("index"), "{e}");
        // A tiny coordinate that does not collapse an edge: read as 0, indexed.
        let s = vec![C::new(0.0, 0.0), C::new(0.5, 1e-300), C::new(1.0, 0.0), C::new(1.0, 1.0), C::new(0.0, 1.0)];
        let p = PolygonShape::new(s).expect("a valid polygon");
        assert_eq!(p.vertices()[1], C::new(0.5, 0.0));
        assert_eq!(p.translated(C::new(0.0, 0.0)).vertices(), p.vertices());
        assert!((p.distance_to_point(C::new(0.5, -2.0)) - 2.0).abs() < 1e-15);
    }

    #[test]
    fn point_queries() {
        let p = PolygonShape::new(square()).unwrap();
        assert!(p.contains(C::new(0.5, 0.5)));
        assert!(!p.contains(C::new(1.5, 0.5)));
        assert!((p.distance_to_point(C::new(2.0, 0.5)) - 1.0).abs() < 1e-15);
        assert!((p.distance_to_point(C::new(2.0, 2.0)) - 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(p.distance_to_point(C::new(0.5, 0.5)), 0.0);
        // A non-convex L shape.
        let l = PolygonShape::new(vec![
            C::new(0.0, 0.0),
            C::new(2.0, 0.0),
            C::new(2.0, 1.0),
            C::new(1.0, 1.0),
            C::new(1.0, 2.0),
            C::new(0.0, 2.0),
        ])
        .unwrap();
        assert!(!l.is_convex());
        assert!(!l.contains(C::new(1.5, 1.5)));
        assert!((l.distance_to_point(C::new(1.5, 1.5)) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn enclosing_circles() {
        let (c, r) = min_enclosing_circle(&square());
        assert!((c - C::new(0.5, 0.5)).norm() < 1e-14);
        assert!((r - 0.5f64.sqrt()).abs() < 1e-14);
        // Brute-force check on random point sets: all inside, and no smaller
        // circle through 2 or 3 of the points contains them all.
        let mut s: u64 = 99;
        let mut rnd = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((s >> 11) as f64) / ((1u64 << 53) as f64)
        };
        for _ in 0..200 {
            let pts: Vec<C> = (0..7).map(|_| C::new(rnd(), rnd())).collect();
            let (c, r) = min_enclosing_circle(&pts);
            assert!(pts.iter().all(|p| (p - c).norm() <= r * (1.0 + 1e-9)));
            let mut best = f64::INFINITY;
            for i in 0..7 {
                for j in i + 1..7 {
                    let cand = circle2(pts[i], pts[j]);
                    if pts.iter().all(|p| (p - cand.0).norm() <= cand.1 * (1.0 + 1e-9)) {
                        best = best.min(cand.1);
                    }
                    for k in j + 1..7 {
                        if let Some(cand) = circle3(pts[i], pts[j], pts[k]) {
                            if pts.iter().all(|p| (p - cand.0).norm() <= cand.1 * (1.0 + 1e-9)) {
                                best = best.min(cand.1);
                            }
                        }
                    }
                }
            }
            assert!((r - best).abs() <= 1e-9 * best, "{r} vs {best}");
        }
    }

    #[test]
    fn inflation_is_a_rounding_radius() {
        let s = Shape::polygon(square()).unwrap().inflated(0.25).unwrap();
        assert!((s.distance_to_point(C::new(2.0, 0.5)) - 0.75).abs() < 1e-15);
        assert!(Shape::circle(C::new(0.0, 0.0), -1.0).is_err());
        assert!(s.inflated(-0.1).is_err());
    }
}
