//! Spatial PH quintics: `r'(t) = A(t) i A*(t)` with a quaternion quadratic
//! generator `A(t)` (Farouki, al-Kandari & Sakkalis 2002; Farouki's
//! "Pythagorean-Hodograph Curves", ch. 22-25). Units: m, rad, 1/m.
//!
//! - [`quat`]: the quaternion type;
//! - [`curve`]: [`SpatialPH`], control points, points, speed, exact length;
//! - [`hermite3`]: Hermite interpolation, the free angles, poses;
//! - [`cubic_rule`]: the default free-angle rule (cheap, closed form);
//! - [`metrics`]: curvature, torsion, their exact maxima, bending energy,
//!   climb angle;
//! - [`ends`]: maxima of curves with a slow end (two halves);
//! - [`frames`]: Euler-Rodrigues and rotation-minimising frames;
//! - [`batch`]: many pose pairs at once;
//! - [`roots`]: real roots beyond the crate root finder's degree;
//! - [`crit`]: critical points and pruned exact maxima (curvature, torsion).

pub mod batch;
pub mod crit;
pub mod cubic_rule;
pub mod curve;
pub mod ends;
pub mod frames;
pub mod hermite3;
pub mod metrics;
pub mod quat;
pub mod roots;

pub use curve::SpatialPH;
pub use frames::FrameKind;
pub use hermite3::{from_poses3, hermite3, Angles, Pose3};
pub use metrics::Shape;
pub use quat::Quat;
