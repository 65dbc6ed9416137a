//! Shared fuzz inputs of the spatial targets (`spatial`, `clearance3`):
//! spatial PH quintics from two poses, Hermite data or raw `(p0, A)`, and
//! the 3-D obstacles. Floats are `common::F` (dyadic, decades, edge values,
//! raw bits); pitches add values next to +-pi/2.
#![allow(dead_code)]

use crate::common::F;
use arbitrary::{Arbitrary, Result, Unstructured};
use phfast_core::obstacles3::{Curve3, Shape3};
use phfast_core::spatial::{from_poses3, hermite3, Angles, Pose3, Quat, SpatialPH};
use phfast_core::C;
use std::f64::consts::FRAC_PI_2;
use std::fmt;

/// A pitch (rad): any `F`, or within `2^-e` of +-pi/2 (near-vertical flight).
#[derive(Clone, Copy, PartialEq)]
pub struct Pitch(pub f64);

impl<'a> Arbitrary<'a> for Pitch {
    fn arbitrary(u: &mut Unstructured<'a>) -> Result<Self> {
        let tag: u8 = u.arbitrary()?;
        let v = match tag % 4 {
            0 => {
                let e: u8 = u.int_in_range(1..=60)?;
                let s = if tag & 0x10 != 0 { -1.0 } else { 1.0 };
                s * (FRAC_PI_2 - 2f64.powi(-(e as i32)))
            }
            _ => F::arbitrary(u)?.0,
        };
        Ok(Pitch(v))
    }
    fn size_hint(_depth: usize) -> (usize, Option<usize>) {
        (1, Some(10))
    }
}

impl fmt::Debug for Pitch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(&F(self.0), f)
    }
}

/// The free-angle rule, `Fixed` with any angles.
#[derive(Arbitrary, Debug, Clone, Copy)]
pub enum RuleSpec {
    Cubic,
    Energy,
    Equal,
    Fixed(F, F),
}

impl RuleSpec {
    pub fn rule(self) -> Angles {
        match self {
            RuleSpec::Cubic => Angles::Cubic,
            RuleSpec::Energy => Angles::Energy,
            RuleSpec::Equal => Angles::Equal,
            RuleSpec::Fixed(a, b) => Angles::Fixed(a.0, b.0),
        }
    }
    fn finite(self) -> bool {
        match self {
            RuleSpec::Fixed(a, b) => a.0.is_finite() && b.0.is_finite(),
            _ => true,
        }
    }
}

/// How a spatial curve is made.
#[derive(Arbitrary, Debug, Clone)]
pub enum Spec3 {
    /// `from_poses3(start, goal, k0, k1, rule)`; poses `(x, y, z, heading)` and a pitch.
    Poses {
        start: [F; 4],
        start_pitch: Pitch,
        goal: [F; 4],
        goal_pitch: Pitch,
        k0: Option<F>,
        k1: Option<F>,
        rule: RuleSpec,
    },
    /// `hermite3(p0, p5, d0, d1, rule)`.
    Hermite { p0: [F; 3], p5: [F; 3], d0: [F; 3], d1: [F; 3], rule: RuleSpec },
    /// `SpatialPH::new(p0, A)`, rows `(w, x, y, z)`.
    Raw { p0: [F; 3], a: [[F; 4]; 3] },
}

/// The interpolation conditions a curve was built to meet, when it has some.
#[derive(Debug, Clone, Copy)]
pub struct Ends {
    pub p0: [f64; 3],
    pub p5: [f64; 3],
}

fn v3(v: [F; 3]) -> [f64; 3] {
    v.map(|x| x.0)
}

fn all(v: &[F]) -> bool {
    v.iter().all(|x| x.0.is_finite())
}

impl Spec3 {
    /// The curve, the angles used and its ends; None when refused.
    pub fn build(&self) -> Option<(SpatialPH, Option<(f64, f64)>, Option<Ends>)> {
        match self {
            Spec3::Poses { start, start_pitch, goal, goal_pitch, k0, k1, rule } => {
                let a = Pose3::new(start[0].0, start[1].0, start[2].0, start[3].0, start_pitch.0).ok()?;
                let b = Pose3::new(goal[0].0, goal[1].0, goal[2].0, goal[3].0, goal_pitch.0).ok()?;
                let (c, ang) = from_poses3(&a, &b, k0.map(|k| k.0), k1.map(|k| k.0), rule.rule()).ok()?;
                Some((c, Some(ang), Some(Ends { p0: a.position(), p5: b.position() })))
            }
            Spec3::Hermite { p0, p5, d0, d1, rule } => {
                let (c, ang) = hermite3(v3(*p0), v3(*p5), v3(*d0), v3(*d1), rule.rule()).ok()?;
                Some((c, Some(ang), Some(Ends { p0: v3(*p0), p5: v3(*p5) })))
            }
            Spec3::Raw { p0, a } => {
                let q = a.map(|r| Quat::new(r[0].0, r[1].0, r[2].0, r[3].0));
                SpatialPH::new(v3(*p0), q).ok().map(|c| (c, None, None))
            }
        }
    }

    /// True when every float of the spec is finite (NaN out of finite input is a bug).
    pub fn finite(&self) -> bool {
        match self {
            Spec3::Poses { start, start_pitch, goal, goal_pitch, k0, k1, rule } => {
                all(start)
                    && all(goal)
                    && start_pitch.0.is_finite()
                    && goal_pitch.0.is_finite()
                    && k0.is_none_or(|k| k.0.is_finite())
                    && k1.is_none_or(|k| k.0.is_finite())
                    && rule.finite()
            }
            Spec3::Hermite { p0, p5, d0, d1, rule } => all(p0) && all(p5) && all(d0) && all(d1) && rule.finite(),
            Spec3::Raw { p0, a } => all(p0) && a.iter().all(|r| all(r)),
        }
    }
}

/// A 3-D obstacle (possibly rounded) with arbitrary sizes.
#[derive(Arbitrary, Debug, Clone)]
pub enum Shape3Spec {
    Sphere { center: [F; 3], radius: F },
    Cylinder { center: [F; 2], radius: F, z_min: F, z_max: F },
    Prism { vertices: Vec<[F; 2]>, z_min: F, z_max: F },
    Box { center: [F; 3], size: [F; 3], yaw: F },
}

impl Shape3Spec {
    /// The obstacle (its base, then `rounding` when given); None when refused.
    pub fn build(&self, rounding: Option<F>) -> Option<Shape3> {
        let base = match self {
            Shape3Spec::Sphere { center, radius } => Shape3::sphere(v3(*center), radius.0).ok()?,
            Shape3Spec::Cylinder { center, radius, z_min, z_max } => {
                Shape3::cylinder([center[0].0, center[1].0], radius.0, z_min.0, z_max.0).ok()?
            }
            Shape3Spec::Prism { vertices, z_min, z_max } => {
                if vertices.len() > 10 {
                    return None;
                }
                Shape3::prism(vertices.iter().map(|v| C::new(v[0].0, v[1].0)).collect(), z_min.0, z_max.0).ok()?
            }
            Shape3Spec::Box { center, size, yaw } => Shape3::cuboid(v3(*center), v3(*size), yaw.0).ok()?,
        };
        match rounding {
            Some(r) => base.inflated(r.0).ok(),
            None => Some(base),
        }
    }
}

/// How the curve of a clearance query is made: a spatial PH quintic or
/// any six control points.
#[derive(Arbitrary, Debug, Clone)]
pub enum CurveSource {
    Ph(Spec3),
    Points([[F; 3]; 6]),
}

impl CurveSource {
    pub fn build(&self) -> Option<Curve3> {
        match self {
            CurveSource::Ph(s) => s.build().map(|(c, _, _)| c.control_points()),
            CurveSource::Points(p) => Some(p.map(v3)),
        }
    }
    pub fn finite(&self) -> bool {
        match self {
            CurveSource::Ph(s) => s.finite(),
            CurveSource::Points(p) => p.iter().all(|v| all(v)),
        }
    }
}

pub fn norm3(a: [f64; 3]) -> f64 {
    // hypot: no overflow of the squares, no loss of subnormals.
    a[0].hypot(a[1]).hypot(a[2])
}

pub fn sub3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Largest coordinate magnitude of some points.
pub fn magnitude(ps: &[[f64; 3]]) -> f64 {
    ps.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()))
}
