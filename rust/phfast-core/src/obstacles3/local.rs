//! The obstacle's own frame, point distances in closed form and the
//! certified lower bound of a curve piece's distance.
//!
//! Every query runs in a frame centred on the obstacle (turned by its yaw
//! for a box) and scaled by a power of two (exact) to the scene's size, so
//! parry's absolute tolerances (about 1e-14) act on numbers of order one
//! at every scale.
//!
//! The piece's bound: the curve piece lies in the convex hull `H` of its
//! control points, so for any unit `n`, `min_i n.P_i - h_B(n)` (`h_B` the
//! obstacle's support function, in closed form) is a lower bound of its
//! distance to a convex solid `B`. parry3d's GJK
//! (`parry3d_f64::query::gjk::closest_points`, on support maps of `H` and
//! of `B`) gives the direction `n`; its answer is certified by that bound
//! rather than trusted, because GJK stops at a relative gap of
//! `sqrt(10 eps)`, about 5e-8, above the 1e-9 tolerance. The gap is closed by
//! running GJK again with `H` grown by the bound already certified (the
//! separating direction is unchanged, the remaining distance small): one
//! or two rounds reach the tolerance. The support map of `H` is the six
//! control points themselves (no hull is built, so a flat or straight
//! curve, a level flight, needs no special case).

use super::{Clearance3, Curve3, Shape3, Solid, P3};
use crate::C;
use parry3d_f64::math::{Isometry, Point, Real, Vector};
use parry3d_f64::query::gjk::{self, CSOPoint, GJKResult, VoronoiSimplex};
use parry3d_f64::shape::SupportMap;

/// A convex part of an obstacle in the local frame.
#[derive(Debug, Clone)]
pub(crate) enum Part {
    Ball {
        r: f64,
    },
    /// Vertical axis through the origin, heights `-hh..hh`.
    Cylinder {
        r: f64,
        hh: f64,
    },
    Cuboid {
        half: P3,
    },
    /// A convex polygon (local x, y) extruded over `-hh..hh`.
    Extrusion {
        vertices: Vec<C>,
        hh: f64,
    },
}

/// One obstacle in its local frame, with the curve's control points there.
pub(crate) struct Local<'a> {
    shape: &'a Shape3,
    /// World position of the local origin (m) and the yaw's (cos, sin).
    origin: P3,
    rot: (f64, f64),
    /// Metres per local unit (a power of two).
    pub scale: f64,
    /// Rounding and tolerance, local units.
    pub rounding: f64,
    pub tol: f64,
    /// Convex parts: one, or a prism footprint's hull then its pieces.
    parts: Vec<Part>,
    pub cp: Curve3,
}

fn dot(a: &P3, b: &P3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: &P3) -> f64 {
    dot(a, a).sqrt()
}

/// `norm` where the squares neither under- nor overflow (the frame's
/// scale of scenes below 1e-154 m or above 1e154 m); the same bits otherwise.
fn reach_norm(a: &P3) -> f64 {
    let n = norm(a);
    if n > 1e-150 && n < 1e150 {
        n
    } else {
        a[0].hypot(a[1]).hypot(a[2])
    }
}

impl<'a> Local<'a> {
    pub fn new(shape: &'a Shape3, cp: &Curve3) -> Local<'a> {
        let (lo, hi) = shape.aabb();
        let mid = |k: usize| 0.5 * (lo[k] + hi[k]);
        let (origin, rot) = match &shape.solid {
            Solid::Sphere { center, .. } => (*center, (1.0, 0.0)),
            Solid::Box { center, yaw, .. } => (*center, (yaw.cos(), yaw.sin())),
            _ => ([mid(0), mid(1), mid(2)], (1.0, 0.0)),
        };
        let mut frame = Local { shape, origin, rot, scale: 1.0, rounding: 0.0, tol: 0.0, parts: Vec::new(), cp: *cp };
        // The scale: a power of two at least the largest local coordinate.
        let unscaled: Vec<P3> = cp.iter().map(|p| frame.rotate_in(p)).collect();
        let reach = unscaled
            .iter()
            .map(reach_norm)
            .fold(0.5 * reach_norm(&[hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]]), f64::max);
        let e = if reach > 0.0 && reach.is_finite() { reach.log2().ceil().clamp(-1000.0, 1000.0) } else { 0.0 };
        frame.scale = 2f64.powi(e as i32);
        let inv = 1.0 / frame.scale;
        for (q, p) in frame.cp.iter_mut().zip(&unscaled) {
            *q = p.map(|v| v * inv);
        }
        frame.rounding = shape.rounding * inv;
        frame.tol = super::scene_tolerance(cp, shape) * inv;
        let half_height = |z_min: f64, z_max: f64| 0.5 * (z_max - z_min) * inv;
        frame.parts = match &shape.solid {
            Solid::Sphere { radius, .. } => vec![Part::Ball { r: radius * inv }],
            Solid::Cylinder { radius, z_min, z_max, .. } => {
                vec![Part::Cylinder { r: radius * inv, hh: half_height(*z_min, *z_max) }]
            }
            Solid::Box { half, .. } => vec![Part::Cuboid { half: half.map(|h| h * inv) }],
            Solid::Prism { footprint, z_min, z_max } => {
                let hh = half_height(*z_min, *z_max);
                let to_local =
                    |v: &[C]| v.iter().map(|z| C::new((z.re - origin[0]) * inv, (z.im - origin[1]) * inv)).collect();
                let mut parts = vec![Part::Extrusion { vertices: to_local(footprint.polygon.hull()), hh }];
                if footprint.pieces.len() > 1 || !footprint.polygon.is_convex() {
                    parts.extend(footprint.pieces.iter().map(|p| Part::Extrusion { vertices: to_local(p), hh }));
                }
                parts
            }
        };
        frame
    }

    /// The first convex part (a sphere's ball, a prism's footprint hull).
    pub fn part0(&self) -> &Part {
        &self.parts[0]
    }

    /// World -> local, unscaled (translated and turned).
    fn rotate_in(&self, p: &P3) -> P3 {
        let d = [p[0] - self.origin[0], p[1] - self.origin[1], p[2] - self.origin[2]];
        let (c, s) = self.rot;
        [c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2]]
    }

    /// Distance (m) from a world point to the obstacle.
    pub fn point_distance_m(&self, p: P3) -> f64 {
        let q = self.rotate_in(&p).map(|v| v / self.scale);
        self.point_distance(&q) * self.scale
    }

    /// Distance (local units) from a local point to the obstacle, 0 inside.
    pub fn point_distance(&self, q: &P3) -> f64 {
        let outside = |v: f64, h: f64| (v.abs() - h).max(0.0);
        let base = match (&self.shape.solid, &self.parts[0]) {
            (_, Part::Ball { r }) => (norm(q) - r).max(0.0),
            (_, Part::Cylinder { r, hh }) => {
                let dxy = (q[0].hypot(q[1]) - r).max(0.0);
                dxy.hypot(outside(q[2], *hh))
            }
            (_, Part::Cuboid { half }) => {
                norm(&[outside(q[0], half[0]), outside(q[1], half[1]), outside(q[2], half[2])])
            }
            (Solid::Prism { footprint, .. }, Part::Extrusion { hh, .. }) => {
                let s = self.scale;
                let w = C::new(self.origin[0] + q[0] * s, self.origin[1] + q[1] * s);
                let dxy = footprint.polygon.distance_to_point(w) / s;
                dxy.hypot(outside(q[2], *hh))
            }
            _ => unreachable!("an extrusion is a prism's part"),
        };
        (base - self.rounding).max(0.0)
    }

    /// A certified lower bound (local units) on the distance from the hull
    /// of `cp` (local) to the obstacle. Parts are skipped once the bound
    /// is known to reach `enough` (a prism's hull first, then its pieces).
    pub fn lower_bound(&self, cp: &Curve3, enough: f64) -> f64 {
        // 1-Lipschitz: every hull point is within `spread` of cp[0].
        let spread = cp.iter().map(|p| norm(&[p[0] - cp[0][0], p[1] - cp[0][1], p[2] - cp[0][2]])).fold(0.0, f64::max);
        let by_point = self.point_distance(&cp[0]) - spread * (1.0 + 1e-15);
        if by_point >= enough {
            return by_point;
        }
        let goal = enough + self.rounding;
        let mut base = part_bound(cp, &self.parts[0], self.tol, goal);
        if self.parts.len() > 1 && base < goal {
            // The prism is the union of its pieces: the least piece bound,
            // useful only while it stays above the hull's.
            // A piece whose box is no nearer than the least bound so far
            // (or than `goal`) is not measured: its box distance stands in.
            let (lo, hi) = super::curve_box(cp);
            let mut pieces = f64::INFINITY;
            for p in &self.parts[1..] {
                let gap = part_box_distance(p, &lo, &hi);
                if gap >= pieces.min(goal) {
                    pieces = pieces.min(gap);
                    continue;
                }
                pieces = pieces.min(part_bound(cp, p, self.tol, goal));
                if pieces <= base {
                    break;
                }
            }
            base = base.max(pieces);
        }
        (base - self.rounding).max(by_point).max(0.0)
    }

    /// The local search's answer, in the world (m).
    pub fn to_world(&self, cp: &Curve3, f: Found) -> Clearance3 {
        let distance = if f.intersects { 0.0 } else { f.distance * self.scale };
        Clearance3 { distance, t: f.t, point: super::curve_point(cp, f.t), intersects: f.intersects }
    }
}

/// A local search's answer: distance (local units), parameter, crossing.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Found {
    pub distance: f64,
    pub t: f64,
    pub intersects: bool,
}

/// Distance from the box `[lo, hi]` to an extrusion's bounding box (0 for
/// other parts), rounded down.
fn part_box_distance(part: &Part, lo: &P3, hi: &P3) -> f64 {
    let Part::Extrusion { vertices, hh } = part else { return 0.0 };
    let (mut a, mut b) = ([f64::INFINITY, f64::INFINITY, -hh], [f64::NEG_INFINITY, f64::NEG_INFINITY, *hh]);
    for v in vertices {
        a[0] = a[0].min(v.re);
        a[1] = a[1].min(v.im);
        b[0] = b[0].max(v.re);
        b[1] = b[1].max(v.im);
    }
    let gap = |k: usize| (a[k] - hi[k]).max(lo[k] - b[k]).max(0.0);
    let d = (gap(0).powi(2) + gap(1).powi(2) + gap(2).powi(2)).sqrt();
    d * (1.0 - 4.0 * f64::EPSILON)
}

/// The support point of a part in direction `n` (not necessarily unit).
fn support(part: &Part, n: &P3) -> P3 {
    let sg = |v: f64, h: f64| if v < 0.0 { -h } else { h };
    match part {
        Part::Ball { r } => {
            let l = norm(n);
            if l > 0.0 {
                n.map(|v| v / l * r)
            } else {
                [*r, 0.0, 0.0]
            }
        }
        Part::Cylinder { r, hh } => {
            let l = n[0].hypot(n[1]);
            let (x, y) = if l > 0.0 { (n[0] / l * r, n[1] / l * r) } else { (*r, 0.0) };
            [x, y, sg(n[2], *hh)]
        }
        Part::Cuboid { half } => [sg(n[0], half[0]), sg(n[1], half[1]), sg(n[2], half[2])],
        Part::Extrusion { vertices, hh } => {
            let v = vertices.iter().fold((f64::NEG_INFINITY, vertices[0]), |(m, b), v| {
                let d = n[0] * v.re + n[1] * v.im;
                if d > m {
                    (d, *v)
                } else {
                    (m, b)
                }
            });
            [v.1.re, v.1.im, sg(n[2], *hh)]
        }
    }
}

/// `max_{x in part} n.x` for a unit `n`, rounded up (its error is at most
/// a few ulps of the part's size, added back).
fn support_value(part: &Part, n: &P3) -> f64 {
    let (value, size) = match part {
        Part::Ball { r } => (*r, *r),
        Part::Cylinder { r, hh } => (r * n[0].hypot(n[1]) + hh * n[2].abs(), r + hh),
        Part::Cuboid { half } => {
            (half[0] * n[0].abs() + half[1] * n[1].abs() + half[2] * n[2].abs(), half[0] + half[1] + half[2])
        }
        Part::Extrusion { vertices, hh } => {
            let m = vertices.iter().map(|v| n[0] * v.re + n[1] * v.im).fold(f64::NEG_INFINITY, f64::max);
            let size = vertices.iter().map(|v| v.re.abs().max(v.im.abs())).fold(0.0, f64::max);
            (m + hh * n[2].abs(), size + hh)
        }
    };
    value + 8.0 * f64::EPSILON * size
}

/// The bound `min_i n.P_i - h(n)` for the direction of `n` (rounded down);
/// `-inf` for a zero or non-finite direction.
fn certify(cp: &Curve3, part: &Part, n: &P3) -> f64 {
    let l = norm(n);
    if !(l > 0.0 && l.is_finite()) {
        return f64::NEG_INFINITY;
    }
    let u = n.map(|v| v / l);
    // |u| = 1 within a few ulps: the bound below absorbs it.
    let (low, size) = cp.iter().fold((f64::INFINITY, 0.0f64), |(m, s), p| (m.min(dot(&u, p)), s.max(norm(p))));
    low - support_value(part, &u) - 8.0 * f64::EPSILON * size
}

/// The control points as a support map, grown by a ball of `grow`.
struct Cloud<'a> {
    cp: &'a Curve3,
    grow: f64,
}

impl SupportMap for Cloud<'_> {
    fn local_support_point(&self, dir: &Vector<Real>) -> Point<Real> {
        let d = [dir.x, dir.y, dir.z];
        let best = self.cp.iter().fold(self.cp[0], |b, p| if dot(p, &d) > dot(&b, &d) { *p } else { b });
        let l = norm(&d);
        let g = if l > 0.0 { self.grow / l } else { 0.0 };
        Point::new(best[0] + g * d[0], best[1] + g * d[1], best[2] + g * d[2])
    }
}

struct PartMap<'a>(&'a Part);

impl SupportMap for PartMap<'_> {
    fn local_support_point(&self, dir: &Vector<Real>) -> Point<Real> {
        let s = support(self.0, &[dir.x, dir.y, dir.z]);
        Point::new(s[0], s[1], s[2])
    }
}

/// Rounds of GJK at most per bound (each from the bound certified so far).
const ROUNDS: usize = 4;

/// The certified lower bound of the hull of `cp` to one convex part (may
/// be negative: overlap). Stops once the certified bound is within
/// `tol / 8` of GJK's distance, or reaches `enough`.
fn part_bound(cp: &Curve3, part: &Part, tol: f64, enough: f64) -> f64 {
    let id = Isometry::identity();
    // A ball's separating direction is its centre's: GJK against the point
    // converges in finitely many steps (the bound still uses the ball).
    let centre = Part::Ball { r: 0.0 };
    let shape = PartMap(if matches!(part, Part::Ball { .. }) { &centre } else { part });
    let c = cp.iter().fold([0.0; 3], |a, p| [a[0] + p[0], a[1] + p[1], a[2] + p[2]]);
    let mut dir = if norm(&c) > 0.0 { Vector::new(-c[0], -c[1], -c[2]) } else { Vector::x() };
    let mut best = f64::NEG_INFINITY;
    let mut grow = 0.0;
    let mut simplex = VoronoiSimplex::new();
    for _ in 0..ROUNDS {
        let cloud = Cloud { cp, grow };
        simplex.reset(CSOPoint::from_shapes(&id, &cloud, &shape, &dir));
        match gjk::closest_points(&id, &cloud, &shape, Real::MAX, true, &mut simplex) {
            GJKResult::ClosestPoints(p1, p2, d) => {
                let a = certify(cp, part, &[-d.x, -d.y, -d.z]);
                let b = certify(cp, part, &[p1.x - p2.x, p1.y - p2.y, p1.z - p2.z]);
                best = best.max(a).max(b);
                let gjk_distance = (p1 - p2).norm() + grow;
                if best >= enough || !(gjk_distance - best > 0.125 * tol) || !(best > grow) {
                    break;
                }
                grow = best;
                dir = *d;
            }
            _ => break, // overlap (or no convergence): keep what is certified
        }
    }
    if best == f64::NEG_INFINITY {
        // GJK found an overlap: the hull meets the part.
        return 0.0;
    }
    best
}
