//! 3-D obstacles and the certified clearance of a spatial degree-5 curve.
//!
//! A curve is given by its six Bezier control points in 3-D (m), as the
//! spatial PH quintic's `control_points` gives them. Shapes: a sphere, a
//! vertical cylinder, a prism (a simple polygon, convex or not, extruded
//! between a floor and a ceiling) and a box turned by a yaw about the
//! vertical; each possibly grown by a `rounding` radius (a Minkowski sum
//! with a ball: the distance to it is `max(0, distance to the base - rounding)`).
//!
//! The clearance is exact for a sphere (polynomial roots, [`sphere`]) and a
//! certified branch and bound for every shape ([`search`]): the curve piece
//! lies in the convex hull of its control points, whose distance to the
//! shape (parry3d's GJK for the direction, certified by support functions
//! in [`local`]) bounds the piece's distance from below, and curve points
//! bound it from above; the piece of least bound is halved (de Casteljau)
//! until the two agree within `1e-9 x` the scene scale, the planar rule.

mod batch;
mod local;
mod prism;
mod search;
mod sphere;

pub use batch::{clearance3_at_least_batch, clearance3_matrix};

use crate::error::{check_finite, invalid, PhResult};
use crate::geometry::PolygonShape;
use crate::hermite::MAX_COORD;
use crate::C;
use std::sync::Arc;

/// Most vertices of a prism's footprint (its convex pieces are found in
/// O(n^2) and each may be measured by a clearance bound).
pub const MAX_PRISM_VERTICES: usize = 4096;

/// A point or vector in 3-D (m).
pub type P3 = [f64; 3];
/// The control points of a degree-5 Bezier curve in 3-D (m).
pub type Curve3 = [P3; 6];

/// The footprint of a prism: a simple polygon (counter-clockwise) and its
/// convex pieces (the polygon itself when convex, else triangles).
#[derive(Debug, Clone)]
pub struct Footprint {
    pub polygon: PolygonShape,
    pub(crate) pieces: Vec<Vec<C>>,
}

/// The base solid of a 3-D obstacle (m, rad).
#[derive(Debug, Clone)]
pub enum Solid {
    Sphere {
        center: P3,
        radius: f64,
    },
    /// A vertical cylinder: a disk of `radius` around `center` (x, y)
    /// between the heights `z_min < z_max`.
    Cylinder {
        center: [f64; 2],
        radius: f64,
        z_min: f64,
        z_max: f64,
    },
    /// A simple polygon (x, y) extruded between `z_min < z_max`.
    Prism {
        footprint: Arc<Footprint>,
        z_min: f64,
        z_max: f64,
    },
    /// A box of half extents `half` around `center`, turned by `yaw` (rad,
    /// counter-clockwise seen from above) about the vertical.
    Box {
        center: P3,
        half: P3,
        yaw: f64,
    },
}

/// A 3-D obstacle: a solid grown by `rounding` (m, >= 0).
#[derive(Debug, Clone)]
pub struct Shape3 {
    pub solid: Solid,
    pub rounding: f64,
}

/// Minimum distance between a spatial curve and a 3-D obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance3 {
    /// Minimum distance (m); 0 when they touch or cross.
    pub distance: f64,
    /// Curve parameter where it is reached (for a crossing: the first entry).
    pub t: f64,
    /// The curve point there (m).
    pub point: P3,
    pub intersects: bool,
}

fn finite_coord(name: &str, v: f64) -> PhResult<()> {
    check_finite(|| name.to_string(), v)?;
    if v.abs() > MAX_COORD {
        return invalid(format!("{name} = {v:e} is beyond the supported magnitude {MAX_COORD:e}"));
    }
    Ok(())
}

fn positive(name: &str, v: f64) -> PhResult<()> {
    finite_coord(name, v)?;
    if !(v > 0.0) {
        return invalid(format!("{name} must be > 0 (m), got {v}"));
    }
    Ok(())
}

fn heights(z_min: f64, z_max: f64) -> PhResult<()> {
    finite_coord("z_min", z_min)?;
    finite_coord("z_max", z_max)?;
    if !(z_min < z_max) {
        return invalid(format!("z_min must be < z_max, got z_min = {z_min}, z_max = {z_max}"));
    }
    Ok(())
}

impl Shape3 {
    /// A ball of `radius` > 0 (m) around `center`.
    pub fn sphere(center: P3, radius: f64) -> PhResult<Shape3> {
        for (i, v) in center.iter().enumerate() {
            finite_coord(&format!("center[{i}]"), *v)?;
        }
        positive("radius", radius)?;
        Ok(Shape3 { solid: Solid::Sphere { center, radius }, rounding: 0.0 })
    }

    /// A vertical cylinder: `radius` > 0 around `center` (x, y), from
    /// `z_min` to `z_max` (m).
    pub fn cylinder(center: [f64; 2], radius: f64, z_min: f64, z_max: f64) -> PhResult<Shape3> {
        for (i, v) in center.iter().enumerate() {
            finite_coord(&format!("center[{i}]"), *v)?;
        }
        positive("radius", radius)?;
        heights(z_min, z_max)?;
        Ok(Shape3 { solid: Solid::Cylinder { center, radius, z_min, z_max }, rounding: 0.0 })
    }

    /// A simple polygon's `vertices` (x, y; convex or not) extruded from
    /// `z_min` to `z_max` (m).
    pub fn prism(vertices: Vec<C>, z_min: f64, z_max: f64) -> PhResult<Shape3> {
        heights(z_min, z_max)?;
        if vertices.len() > MAX_PRISM_VERTICES {
            return invalid(format!(
                "vertices: a prism has at most {MAX_PRISM_VERTICES} vertices, got {}",
                vertices.len()
            ));
        }
        let polygon =
            PolygonShape::new(vertices).map_err(|e| crate::PhError::InvalidInput(format!("vertices: {e}")))?;
        let pieces = prism::convex_pieces(polygon.vertices());
        let footprint = Arc::new(Footprint { polygon, pieces });
        Ok(Shape3 { solid: Solid::Prism { footprint, z_min, z_max }, rounding: 0.0 })
    }

    /// A box of full sizes `size` (m, each > 0) centred at `center`, turned
    /// by `yaw` (rad) about the vertical.
    pub fn cuboid(center: P3, size: P3, yaw: f64) -> PhResult<Shape3> {
        for (i, v) in center.iter().enumerate() {
            finite_coord(&format!("center[{i}]"), *v)?;
        }
        for (i, v) in size.iter().enumerate() {
            positive(&format!("size[{i}]"), *v)?;
        }
        finite_coord("yaw", yaw)?;
        let half = size.map(|s| 0.5 * s);
        Ok(Shape3 { solid: Solid::Box { center, half, yaw }, rounding: 0.0 })
    }

    /// The obstacle grown by `d >= 0` (m): a sphere's radius grows, the
    /// other solids are rounded by `d` more.
    pub fn inflated(&self, d: f64) -> PhResult<Shape3> {
        finite_coord("d", d)?;
        if !(d >= 0.0) {
            return invalid(format!("d must be >= 0 (m), got {d}"));
        }
        Ok(match &self.solid {
            Solid::Sphere { center, radius } => Shape3::sphere(*center, radius + d)?,
            _ => {
                finite_coord("rounding", self.rounding + d)?;
                Shape3 { solid: self.solid.clone(), rounding: self.rounding + d }
            }
        })
    }

    /// Bounding box `(min, max)` (m), rounding included.
    pub fn aabb(&self) -> (P3, P3) {
        let (lo, hi) = match &self.solid {
            Solid::Sphere { center: c, radius: r } => ([c[0] - r, c[1] - r, c[2] - r], [c[0] + r, c[1] + r, c[2] + r]),
            Solid::Cylinder { center: c, radius: r, z_min, z_max } => {
                ([c[0] - r, c[1] - r, *z_min], [c[0] + r, c[1] + r, *z_max])
            }
            Solid::Prism { footprint, z_min, z_max } => {
                let b = footprint.polygon.aabb();
                ([b.min.re, b.min.im, *z_min], [b.max.re, b.max.im, *z_max])
            }
            Solid::Box { center: c, half: h, yaw } => {
                let (s, co) = yaw.sin_cos();
                let ex = co.abs() * h[0] + s.abs() * h[1];
                let ey = s.abs() * h[0] + co.abs() * h[1];
                ([c[0] - ex, c[1] - ey, c[2] - h[2]], [c[0] + ex, c[1] + ey, c[2] + h[2]])
            }
        };
        let r = self.rounding;
        (lo.map(|v| v - r), hi.map(|v| v + r))
    }

    /// Distance (m) from a point to the obstacle, 0 inside (closed form);
    /// NaN for a non-finite point.
    pub fn distance_to_point(&self, p: P3) -> f64 {
        if !p.iter().all(|v| v.is_finite()) {
            return f64::NAN;
        }
        local::Local::new(self, &[p; 6]).point_distance_m(p)
    }
}

/// Validates a curve's control points: finite, within the supported
/// magnitude; the error names the entry.
pub fn check_curve(cp: &Curve3) -> PhResult<()> {
    for (i, p) in cp.iter().enumerate() {
        for (j, v) in p.iter().enumerate() {
            // The entry's name is written only for a bad value (a batch of
            // planner pieces checks millions of good ones).
            if !(v.abs() <= MAX_COORD) {
                finite_coord(&format!("control_points[{i}][{j}]"), *v)?;
            }
        }
    }
    Ok(())
}

/// Certified clearance of the curve from the obstacle (see the module
/// notes): the distance of the curve point reported, so never below the
/// true minimum, and at most [`scene_tolerance`] above it; for a crossing,
/// distance 0 at the first entry (the first parameter where the curve is
/// within the tolerance of the obstacle, with no point inside before it).
/// Should the search's budget (200 000 pieces) run out, the answer is its
/// certified lower bound instead: the clearance is never overstated.
pub fn clearance3(cp: &Curve3, shape: &Shape3) -> Clearance3 {
    let frame = local::Local::new(shape, cp);
    let found = match &shape.solid {
        Solid::Sphere { .. } => sphere::sphere_clearance(&frame),
        _ => search::clearance(&frame),
    };
    frame.to_world(cp, found)
}

/// Whether [`clearance3`]'s distance is `> 0` and `>= threshold` (m),
/// decided without computing it to the tolerance: the bounding boxes
/// first (control points against the obstacle's box, rounded down), then
/// the branch and bound's decision ([`search::decide`]), which stops as
/// soon as its certified bounds settle the question; when the true minimum
/// lies within the tolerance of `threshold` (the bounds cannot settle it),
/// [`clearance3`] itself decides. So the answer is the one the exact
/// clearance gives, up to an exhausted search budget (when either answers
/// from its lower bound). A NaN or `+inf` threshold is never met; `-inf`
/// is met by every curve that does not touch the obstacle.
pub fn clearance3_at_least(cp: &Curve3, shape: &Shape3, threshold: f64) -> bool {
    if threshold.is_nan() || threshold == f64::INFINITY {
        return false;
    }
    let need = threshold.max(f64::MIN_POSITIVE);
    if box_gap(&curve_box(cp), &shape.aabb()) >= need {
        return true;
    }
    let frame = local::Local::new(shape, cp);
    match search::decide(&frame, threshold / frame.scale) {
        search::Verdict::Clear => true,
        search::Verdict::Blocked => false,
        search::Verdict::Unsure => {
            let c = clearance3(cp, shape);
            c.distance > 0.0 && c.distance >= threshold
        }
    }
}

/// Distance (m) between two boxes `(min, max)`, rounded down: below the
/// distance of anything inside one to anything inside the other.
pub(crate) fn box_gap(a: &(P3, P3), b: &(P3, P3)) -> f64 {
    let gap = |k: usize| (b.0[k] - a.1[k]).max(a.0[k] - b.1[k]).max(0.0);
    let d = (gap(0).powi(2) + gap(1).powi(2) + gap(2).powi(2)).sqrt();
    // The boxes' corners are rounded (a rounding or a yaw added to the
    // coordinates): a few ulps of the largest coordinate, taken off.
    let size = [a.0, a.1, b.0, b.1].iter().flat_map(|p| p.iter()).fold(0.0f64, |m, v| m.max(v.abs()));
    (d * (1.0 - 8.0 * f64::EPSILON) - 16.0 * f64::EPSILON * size).max(0.0)
}

/// [`clearance3`] by the branch and bound for every shape (a sphere too):
/// the independent check of the sphere's exact answer.
pub fn clearance3_bnb(cp: &Curve3, shape: &Shape3) -> Clearance3 {
    let frame = local::Local::new(shape, cp);
    frame.to_world(cp, search::clearance(&frame))
}

/// A cheap lower bound (m) on the clearance: the distance from the convex
/// hull of the control points to the obstacle, certified.
pub fn clearance3_lower_bound(cp: &Curve3, shape: &Shape3) -> f64 {
    let frame = local::Local::new(shape, cp);
    frame.lower_bound(&frame.cp, f64::INFINITY) * frame.scale
}

/// The clearance's tolerance (m): `1e-9 x` the scene scale (the larger of
/// the curve's and the obstacle's box diagonals, at least `1e-4 x` the
/// coordinates' magnitude), the planar rule.
pub fn scene_tolerance(cp: &Curve3, shape: &Shape3) -> f64 {
    let (lo, hi) = shape.aabb();
    let (clo, chi) = curve_box(cp);
    let diag = |a: &P3, b: &P3| ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt();
    let extent = diag(&lo, &hi).max(diag(&clo, &chi));
    let position = [lo, hi, clo, chi].iter().flat_map(|p| p.iter()).fold(0.0f64, |m, v| m.max(v.abs()));
    1e-9 * extent.max(1e-4 * position)
}

/// The bounding box of the control points.
pub fn curve_box(cp: &Curve3) -> (P3, P3) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in cp {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}

/// De Casteljau point of a curve at `t`.
pub fn curve_point(cp: &Curve3, t: f64) -> P3 {
    let mut q = *cp;
    for r in (1..6).rev() {
        for i in 0..r {
            for k in 0..3 {
                q[i][k] += (q[i + 1][k] - q[i][k]) * t;
            }
        }
    }
    q[0]
}

#[cfg(test)]
mod tests;
