//! Shared fuzz inputs and invariant checks for the phfast-core targets.
//!
//! Every input type derives or implements `Arbitrary` and prints with
//! `Debug` as (nearly) a Rust expression, so `cargo fuzz fmt TARGET FILE`
//! turns a crash artifact into the body of a named regression test.
#![allow(dead_code)]

use arbitrary::{Arbitrary, Result, Unstructured};
use phfast_core::geometry::Shape;
use phfast_core::{from_poses, hermite_select, PlanarPH, Pose, Select, C};
use std::fmt;

/// A float drawn to hit both realistic and hostile values: small dyadic
/// numbers (so curves and obstacles actually meet), decades from 1e-320 to
/// 1e308, a table of edge values (0, -0, subnormals, 1e154, MAX, inf, NaN)
/// and raw bit patterns.
#[derive(Clone, Copy, PartialEq)]
pub struct F(pub f64);

pub const SPECIAL: [f64; 36] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    2.0,
    5e-324,
    -5e-324,
    2.2250738585072014e-308,
    1e-300,
    1e-200,
    1e-162,
    1e-154,
    1e-100,
    1e-20,
    1e-12,
    1e-9,
    1e9,
    1e12,
    1e20,
    1e50,
    1e100,
    1e154,
    1.5e154,
    1e200,
    1e300,
    1e308,
    f64::MAX,
    -f64::MAX,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::NAN,
    std::f64::consts::PI,
    -std::f64::consts::PI,
    std::f64::consts::TAU,
    std::f64::consts::FRAC_PI_2,
];

impl<'a> Arbitrary<'a> for F {
    fn arbitrary(u: &mut Unstructured<'a>) -> Result<Self> {
        let tag: u8 = u.arbitrary()?;
        let v = match tag % 16 {
            0 => f64::from_bits(u.arbitrary()?),
            1 | 2 => SPECIAL[u.choose_index(SPECIAL.len())?],
            3 => {
                let m: i16 = u.arbitrary()?;
                let e: i16 = u.int_in_range(-320..=308)?;
                m as f64 * 10f64.powi(e as i32)
            }
            4 | 5 => {
                let m: i32 = u.arbitrary()?;
                m as f64 / 4096.0
            }
            _ => {
                // Small, realistic: multiples of 1/16 in [-128, 128).
                let m: i16 = u.arbitrary()?;
                (m >> 4) as f64 / 16.0
            }
        };
        Ok(F(v))
    }
    fn size_hint(_depth: usize) -> (usize, Option<usize>) {
        (1, Some(9))
    }
}

impl fmt::Debug for F {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        if v.is_nan() {
            write!(f, "f64::NAN")
        } else if v == f64::INFINITY {
            write!(f, "f64::INFINITY")
        } else if v == f64::NEG_INFINITY {
            write!(f, "f64::NEG_INFINITY")
        } else {
            write!(f, "{v:?}")
        }
    }
}

/// A curve parameter in [0, 1], biased to the ends and to tiny intervals.
#[derive(Clone, Copy, PartialEq)]
pub struct P(pub f64);

impl<'a> Arbitrary<'a> for P {
    fn arbitrary(u: &mut Unstructured<'a>) -> Result<Self> {
        let tag: u8 = u.arbitrary()?;
        let v = match tag % 8 {
            0 => [0.0, 1.0, 0.5, 5e-324, 1e-300, 1e-16, 1.0 - 1e-16, 1.0 - f64::EPSILON / 2.0][u.choose_index(8)?],
            1 => {
                let e: u16 = u.int_in_range(1..=1074)?;
                2f64.powi(-(e as i32))
            }
            _ => {
                let m: u16 = u.arbitrary()?;
                m as f64 / u16::MAX as f64
            }
        };
        Ok(P(v))
    }
    fn size_hint(_depth: usize) -> (usize, Option<usize>) {
        (1, Some(3))
    }
}

impl fmt::Debug for P {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:?}", self.0)
    }
}

pub fn c(z: [F; 2]) -> C {
    C::new(z[0].0, z[1].0)
}

pub fn sel(b: u8) -> Select {
    match b % 8 {
        0 | 1 => Select::Rotation,
        2 => Select::Energy,
        k @ 3..=6 => Select::Branch(k - 3),
        _ => Select::Branch(b), // out of range: clamped to 3 by the core
    }
}

/// How a curve is made: from two poses, from Hermite data, or raw `(p0, w)`.
#[derive(Arbitrary, Debug, Clone)]
pub enum CurveSpec {
    Poses { start: [F; 3], goal: [F; 3], k0: Option<F>, k1: Option<F>, sel: u8 },
    Hermite { p0: [F; 2], p5: [F; 2], d0: [F; 2], d1: [F; 2], sel: u8 },
    Raw { p0: [F; 2], w: [[F; 2]; 3] },
}

/// The Hermite data a curve must interpolate, when it has some.
#[derive(Debug, Clone, Copy)]
pub struct Goal {
    pub p0: C,
    pub p5: C,
    /// Unit tangent directions at both ends.
    pub t0: C,
    pub t1: C,
}

impl CurveSpec {
    pub fn build(&self) -> Option<(PlanarPH, Option<Goal>)> {
        match self {
            CurveSpec::Poses { start, goal, k0, k1, sel: s } => {
                let a = Pose::new(start[0].0, start[1].0, start[2].0).ok()?;
                let b = Pose::new(goal[0].0, goal[1].0, goal[2].0).ok()?;
                let curve = from_poses(&a, &b, k0.map(|k| k.0), k1.map(|k| k.0), sel(*s)).ok()?;
                Some((curve, Some(Goal { p0: a.position(), p5: b.position(), t0: a.direction(), t1: b.direction() })))
            }
            CurveSpec::Hermite { p0, p5, d0, d1, sel: s } => {
                let (p0, p5, d0, d1) = (c(*p0), c(*p5), c(*d0), c(*d1));
                let curve = hermite_select(p0, p5, d0, d1, sel(*s)).ok()?;
                Some((curve, Some(Goal { p0, p5, t0: d0 / d0.norm(), t1: d1 / d1.norm() })))
            }
            CurveSpec::Raw { p0, w } => {
                let curve = PlanarPH::new(c(*p0), [c(w[0]), c(w[1]), c(w[2])]).ok()?;
                Some((curve, None))
            }
        }
    }

    /// True when every float of the spec is finite (NaN out of finite input is a bug).
    pub fn finite(&self) -> bool {
        let all = |v: &[F]| v.iter().all(|x| x.0.is_finite());
        match self {
            CurveSpec::Poses { start, goal, k0, k1, .. } => {
                all(start) && all(goal) && k0.is_none_or(|k| k.0.is_finite()) && k1.is_none_or(|k| k.0.is_finite())
            }
            CurveSpec::Hermite { p0, p5, d0, d1, .. } => all(p0) && all(p5) && all(d0) && all(d1),
            CurveSpec::Raw { p0, w } => all(p0) && w.iter().all(|z| all(z)),
        }
    }
}

/// An obstacle: circle, rectangle or polygon (up to 10 vertices).
#[derive(Arbitrary, Debug, Clone)]
pub enum ShapeSpec {
    Circle { center: [F; 2], radius: F },
    Rectangle { center: [F; 2], width: F, height: F, angle: F },
    Polygon { vertices: Vec<[F; 2]> },
}

impl ShapeSpec {
    pub fn build(&self) -> Option<Shape> {
        match self {
            ShapeSpec::Circle { center, radius } => Shape::circle(c(*center), radius.0).ok(),
            ShapeSpec::Rectangle { center, width, height, angle } => {
                Shape::rectangle(c(*center), width.0, height.0, angle.0).ok()
            }
            ShapeSpec::Polygon { vertices } => {
                if vertices.len() > 10 {
                    return None;
                }
                Shape::polygon(vertices.iter().map(|v| c(*v)).collect()).ok()
            }
        }
    }
}

/// Scenes with coordinates up to this magnitude have representable
/// distances (no overflow to inf is excusable there).
pub const RANGE: f64 = 1e300;

pub fn finite(z: C) -> bool {
    z.re.is_finite() && z.im.is_finite()
}

/// Largest coordinate magnitude of the curve's control points.
pub fn curve_scale(curve: &PlanarPH) -> f64 {
    curve.control_points().iter().fold(0.0f64, |m, p| m.max(p.re.abs()).max(p.im.abs()))
}

/// Largest coordinate magnitude of a shape (its bounding box).
pub fn shape_scale(shape: &Shape) -> f64 {
    let b = shape.aabb();
    [b.min.re, b.min.im, b.max.re, b.max.im].iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Panics with a readable message (a crash for libFuzzer).
#[macro_export]
macro_rules! check {
    ($cond:expr, $($arg:tt)+) => {
        if !$cond {
            panic!("invariant violated: {}: {}", stringify!($cond), format!($($arg)+));
        }
    };
}
