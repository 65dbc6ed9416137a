//! First-order Hermite interpolation by spatial PH quintics (Farouki,
//! al-Kandari & Sakkalis 2002) and the free angles.
//!
//! `A i A* = d` has the circle of solutions `Q(d) e^{i phi}`; phfast's
//! section is `Q(d) = sqrt|d| e^{k psi/2} e^{-j theta/2}` with `psi, theta`
//! the heading and pitch of `d` (its labelling of the circle jumps across
//! vertical `d`, where `psi = atan2(0, 0) = 0` still gives a valid `Q`;
//! poses exclude vertical flight; at `phi = 0` the Euler-Rodrigues frame's `e2` is horizontal:
//! wings level). The ends give `A0 = Q(d0) e^{i phi0}`, `A2 = Q(d1) e^{i phi2}`;
//! the chord condition is `alpha i alpha* = c` with `alpha = 3 A0 + 4 A1 + 3 A2`,
//! `c = 120 (p5 - p0) - 15 (d0 + d1) + 10 vec(A0 i A2*)`, and phfast takes
//! `alpha = Q(c)` (its own free angle fixed at 0, as the common factor
//! `A_k -> A_k e^{i chi}` leaves the curve unchanged). Found and tested:
//! - the family is two-dimensional: the curve depends on `phi0` and `phi2`,
//!   not only on `phi2 - phi0` (energy, torsion change along `phi0 = phi2`);
//! - the arc length depends on `phi2 - phi0` only (`alpha`'s terms cancel);
//! - the other square root `alpha -> -alpha` is `(phi0 + pi, phi2 + pi)`;
//! - planar data (z constant, pitch 0): the four planar interpolants are
//!   `phi0, phi2 in {0, pi}`; [`Angles::Cubic`] (the default) returns the
//!   planar default one, [`Angles::Equal`] always returns one of them;
//!   [`Angles::Energy`] returns the planar least-energy one unless a curve
//!   leaving the plane has strictly less energy, which happens (16 of 40
//!   random planar pose pairs in `tests/test_spatial.py`).

use super::curve::SpatialPH;
use super::metrics::Shape;
use super::quat::{add3, norm3, scale3, sub3, vec_i, Quat, V3};
use crate::error::{invalid, PhResult};
use crate::hermite::{END_TOLERANCE, MAX_COORD, MIN_CHORD};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// A spatial pose: position (m), heading (rad, from +x towards +y,
/// normalised to [0, 2pi)) and pitch (climb angle, rad, in (-pi/2, pi/2)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub heading: f64,
    pub pitch: f64,
}

impl Pose3 {
    /// Validates: finite, pitch strictly inside (-pi/2, pi/2).
    pub fn new(x: f64, y: f64, z: f64, heading: f64, pitch: f64) -> PhResult<Pose3> {
        for (name, v) in [("x", x), ("y", y), ("z", z), ("heading", heading), ("pitch", pitch)] {
            if !v.is_finite() {
                return invalid(format!("{name} must be finite, got {v}"));
            }
        }
        for (name, v) in [("x", x), ("y", y), ("z", z)] {
            if v.abs() > MAX_COORD {
                return invalid(format!("{name} = {v:e} is beyond the supported magnitude {MAX_COORD:e}"));
            }
        }
        if !(pitch.abs() < FRAC_PI_2) || (FRAC_PI_2 - pitch.abs()) < 1e-12 {
            return invalid(format!("pitch must be in (-pi/2, pi/2) (vertical flight has no heading), got {pitch:?}"));
        }
        Ok(Pose3 { x, y, z, heading: crate::hermite::normalize_angle(heading), pitch })
    }
    pub fn position(&self) -> V3 {
        [self.x, self.y, self.z]
    }
    /// Unit direction `(cos p cos h, cos p sin h, sin p)`.
    pub fn direction(&self) -> V3 {
        let (sh, ch) = self.heading.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        [cp * ch, cp * sh, sp]
    }
}

/// How the two free angles are chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Angles {
    /// The default, cheap (no quadrature, no iterative search; see
    /// [`super::cubic_rule`]): on planar data the planar default interpolant
    /// (least absolute rotation index), otherwise the interpolant closest to
    /// a PH cubic (least `|A0 - 2 A1 + A2|`, Farouki, Giannelli, Manni &
    /// Sestini 2008), the angle difference from a fixed 16-point grid and one
    /// parabolic step, the third angle in closed form.
    Cubic,
    /// Least bending energy over the whole family: a 12 x 12
    /// grid on the torus `(phi0, phi2)` (energy to 1e-7), one rough
    /// golden-section pass over each angle from the best grid point, then
    /// safeguarded Newton iterations on finite-difference derivatives
    /// (energy to 1e-12), then each angle snapped to the nearest multiple of
    /// pi if within 1e-3 rad and the energy rises by at most [`SNAP_REL`].
    /// The result is a local minimum found from the best grid cell: not
    /// certified global.
    Energy,
    /// Equal angles `phi0 = phi2 in {0, pi}` (both end frames wings level):
    /// the one of the two (the two square roots) of less bending energy.
    Equal,
    /// Given angles `(phi0, phi2)` (rad).
    Fixed(f64, f64),
}

/// The section `Q(d)` (see the module notes); `Q(0) = 0`. The half angles
/// come from the direction cosines by the half-angle formulas (no
/// trigonometric call), each taken from the well-conditioned branch; a
/// vertical `d` (where `psi` is defined by `atan2`'s signed-zero rules) or
/// squares beyond the normal range go through [`section_trig`], which
/// agrees to a few ulps (tested).
pub fn section(d: V3) -> Quat {
    let r2 = d[0] * d[0] + d[1] * d[1];
    let n2 = r2 + d[2] * d[2];
    if !(r2 > 1e-290 && n2 < 1e290) {
        return section_trig(d);
    }
    let (n, r) = (n2.sqrt(), r2.sqrt());
    // psi = atan2(d_y, d_x) in [-pi, pi]: cos(psi/2) >= 0, sin(psi/2) has the sign of d_y.
    let (c1, s1) = if d[0] >= 0.0 {
        let c = ((r + d[0]) / (2.0 * r)).sqrt();
        (c, d[1] / (2.0 * r * c))
    } else {
        let s = ((r - d[0]) / (2.0 * r)).sqrt().copysign(d[1]);
        (d[1] / (2.0 * r * s), s)
    };
    // theta = atan2(d_z, r) in (-pi/2, pi/2): cos(theta/2) >= 1/sqrt(2).
    let c2 = ((n + r) / (2.0 * n)).sqrt();
    let s2 = d[2] / (2.0 * n * c2);
    Quat::new(c1 * c2, s1 * s2, -c1 * s2, s1 * c2).scale(n.sqrt())
}

/// [`section`] by `atan2` and `sin_cos` of the half angles.
pub fn section_trig(d: V3) -> Quat {
    let n = norm3(d);
    if n == 0.0 {
        return Quat::default();
    }
    let psi = d[1].atan2(d[0]);
    let theta = d[2].atan2(d[0].hypot(d[1]));
    let (s1, c1) = (0.5 * psi).sin_cos();
    let (s2, c2) = (0.5 * theta).sin_cos();
    Quat::new(c1 * c2, s1 * s2, -c1 * s2, s1 * c2).scale(n.sqrt())
}

fn check_vec(name: &str, v: V3) -> PhResult<()> {
    for (k, x) in v.iter().enumerate() {
        if !x.is_finite() {
            return invalid(format!("{name}[{k}] must be finite, got {x}"));
        }
        if x.abs() > MAX_COORD {
            return invalid(format!("{name}[{k}] = {x:e} is beyond the supported magnitude {MAX_COORD:e}"));
        }
    }
    Ok(())
}

/// Names of the four inputs in messages.
struct Names {
    p0: &'static str,
    p5: &'static str,
    d0: &'static str,
    d1: &'static str,
}
const HERMITE: Names = Names { p0: "p0", p5: "p5", d0: "d0", d1: "d1" };
const POSES: Names = Names { p0: "start", p5: "goal", d0: "k0", d1: "k1" };

fn check_chord(p0: V3, p5: V3, n: &Names) -> PhResult<f64> {
    let chord = norm3(sub3(p5, p0));
    let scale = norm3(p0).max(norm3(p5));
    if !(chord >= MIN_CHORD) || chord <= 1e-12 * scale {
        return invalid(format!("end points coincide (chord {chord:e} m): {} = {p0:?}, {} = {p5:?}", n.p0, n.p5));
    }
    Ok(chord)
}

/// The interpolant for given free angles, on checked data.
fn solve(p0: V3, p5: V3, d0: V3, d1: V3, phi0: f64, phi2: f64) -> SpatialPH {
    solve_q(p0, p5, d0, d1, (section(d0), section(d1)), phi0, phi2)
}

/// [`solve`] with the sections `(Q(d0), Q(d1))` given.
fn solve_q(p0: V3, p5: V3, d0: V3, d1: V3, (q0, q2): (Quat, Quat), phi0: f64, phi2: f64) -> SpatialPH {
    let a0 = q0 * Quat::exp_i(phi0);
    let a2 = q2 * Quat::exp_i(phi2);
    let c = add3(sub3(scale3(sub3(p5, p0), 120.0), scale3(add3(d0, d1), 15.0)), scale3(vec_i(a0, a2), 10.0));
    let alpha = section(c);
    let a1 = (alpha - (a0 + a2).scale(3.0)).scale(0.25);
    SpatialPH { p0, a: [a0, a1, a2] }
}

/// Refuses an interpolant whose end misses `p5` beyond the tolerance.
fn check_end(c: &SpatialPH, p0: V3, p5: V3, n: &Names) -> PhResult<()> {
    let cp = c.control_points();
    if cp.iter().flatten().any(|v| !v.is_finite()) {
        return invalid(format!("{}, {}: the interpolant overflows float64", n.d0, n.d1));
    }
    let scale = norm3(sub3(p5, p0)).max(norm3(p0)).max(norm3(p5));
    let miss = norm3(sub3(cp[5], p5));
    if !(miss <= END_TOLERANCE * scale) {
        return invalid(format!(
            "tangent magnitudes ({}, {}) too large for the chord: rounding would move the end by {miss:e} m",
            n.d0, n.d1
        ));
    }
    Ok(())
}

fn energy_of(c: &SpatialPH, rel: f64) -> f64 {
    let e = Shape::new(c).bending_energy_with_error(rel).0;
    if e.is_nan() {
        f64::INFINITY
    } else {
        e
    }
}

/// Golden-section minimum of `f` on `[a, b]` (to `tol` rad).
fn golden(f: &impl Fn(f64) -> f64, mut a: f64, mut b: f64, tol: f64) -> (f64, f64) {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (b - g * (b - a), a + g * (b - a));
    let (mut f1, mut f2) = (f(x1), f(x2));
    while b - a > tol {
        if f1 <= f2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - g * (b - a);
            f1 = f(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + g * (b - a);
            f2 = f(x2);
        }
    }
    if f1 <= f2 {
        (x1, f1)
    } else {
        (x2, f2)
    }
}

/// A local minimum of a smooth `f` on the plane from `x`: Newton steps on
/// central-difference derivatives (step 1e-4 rad), a gradient step where
/// the Hessian is not positive definite, each step halved until `f`
/// decreases; stops when no step of at least 1e-9 rad decreases `f`.
fn newton2(f: &impl Fn([f64; 2]) -> f64, mut x: [f64; 2]) -> ([f64; 2], f64) {
    let mut fx = f(x);
    let h = 1e-4;
    for _ in 0..40 {
        let at = |da: f64, db: f64| f([x[0] + da, x[1] + db]);
        let (fp0, fm0, f0p, f0m) = (at(h, 0.0), at(-h, 0.0), at(0.0, h), at(0.0, -h));
        let g = [(fp0 - fm0) / (2.0 * h), (f0p - f0m) / (2.0 * h)];
        let h00 = (fp0 - 2.0 * fx + fm0) / (h * h);
        let h11 = (f0p - 2.0 * fx + f0m) / (h * h);
        let h01 = (at(h, h) - at(h, -h) - at(-h, h) + at(-h, -h)) / (4.0 * h * h);
        let det = h00 * h11 - h01 * h01;
        let mut step = if h00 > 0.0 && det > 0.0 {
            [-(h11 * g[0] - h01 * g[1]) / det, -(h00 * g[1] - h01 * g[0]) / det]
        } else {
            let n = g[0].hypot(g[1]);
            if !(n > 0.0) {
                break;
            }
            [-0.1 * g[0] / n, -0.1 * g[1] / n]
        };
        let len = step[0].hypot(step[1]);
        if !(len.is_finite()) {
            break;
        }
        if len > 0.5 {
            step = [step[0] * 0.5 / len, step[1] * 0.5 / len];
        }
        let mut lambda = 1.0;
        let mut moved = false;
        while lambda * len >= 1e-9 {
            let y = [x[0] + lambda * step[0], x[1] + lambda * step[1]];
            let fy = f(y);
            if fy < fx {
                (x, fx, moved) = (y, fy, true);
                break;
            }
            lambda *= 0.5;
        }
        if !moved || lambda * len < 1e-9 {
            break;
        }
    }
    (x, fx)
}

/// The free angles `(phi0, phi2)` (rad) a rule picks on checked data.
fn choose(p0: V3, p5: V3, d0: V3, d1: V3, rule: Angles) -> (f64, f64) {
    let e = |a: f64, b: f64, rel: f64| energy_of(&solve(p0, p5, d0, d1, a, b), rel);
    match rule {
        Angles::Fixed(a, b) => (a, b),
        Angles::Cubic => super::cubic_rule::cubic_angles(p0, p5, d0, d1, (section(d0), section(d1))),
        Angles::Equal => {
            if e(PI, PI, 1e-12) < e(0.0, 0.0, 1e-12) {
                (PI, PI)
            } else {
                (0.0, 0.0)
            }
        }
        Angles::Energy => {
            const M: usize = 12;
            let mut best = (f64::INFINITY, 0.0, 0.0);
            for i in 0..M {
                for j in 0..M {
                    let (a, b) = (TAU * i as f64 / M as f64, TAU * j as f64 / M as f64);
                    let v = e(a, b, 1e-7);
                    if v < best.0 {
                        best = (v, a, b);
                    }
                }
            }
            let (_, a0, b0) = best;
            let fine = |a: f64, b: f64| e(a, b, SEARCH_REL_TOL);
            // One rough coordinate round into the basin, then Newton.
            let h = TAU / M as f64;
            let (a1, _) = golden(&|x| fine(x, b0), a0 - h, a0 + h, 1e-3);
            let (b1, _) = golden(&|y| fine(a1, y), b0 - h, b0 + h, 1e-3);
            let ([mut a, mut b], v) = newton2(&|x: [f64; 2]| fine(x[0], x[1]), [a1, b1]);
            // Snap each angle to the nearest multiple of pi when that costs
            // at most SNAP_REL of the energy: the flat minimum cannot place
            // an angle better than about sqrt(SEARCH_REL_TOL), and the
            // symmetric points (the planar interpolants of planar data) are
            // exact critical points.
            let snap = |x: f64| (x / PI).round() * PI;
            let (sa, sb) = (snap(a), snap(b));
            for (ca, cb) in [(sa, sb), (sa, b), (a, sb)] {
                if (ca - a).abs() <= 1e-3 && (cb - b).abs() <= 1e-3 && fine(ca, cb) <= v * (1.0 + SNAP_REL) {
                    (a, b) = (ca, cb);
                    break;
                }
            }
            (a.rem_euclid(TAU), b.rem_euclid(TAU))
        }
    }
}

/// Relative tolerance of the energy while the angles are refined.
const SEARCH_REL_TOL: f64 = 1e-12;
/// The energy an angle snapped to a multiple of pi may cost (relative).
pub const SNAP_REL: f64 = 1e-10;

/// Hermite interpolation: `r(0) = p0`, `r(1) = p5`, `r'(0) = d0`,
/// `r'(1) = d1` (m, m per unit t), the free angles by `rule`. Returns the
/// curve and the angles `(phi0, phi2)` used.
pub fn hermite3(p0: V3, p5: V3, d0: V3, d1: V3, rule: Angles) -> PhResult<(SpatialPH, (f64, f64))> {
    hermite3_named(p0, p5, d0, d1, rule, &HERMITE)
}

fn hermite3_named(p0: V3, p5: V3, d0: V3, d1: V3, rule: Angles, n: &Names) -> PhResult<(SpatialPH, (f64, f64))> {
    check_vec(n.p0, p0)?;
    check_vec(n.p5, p5)?;
    check_vec(n.d0, d0)?;
    check_vec(n.d1, d1)?;
    if let Angles::Fixed(a, b) = rule {
        if !(a.is_finite() && b.is_finite()) {
            return invalid(format!("angles must be finite, got ({a}, {b})"));
        }
    }
    check_chord(p0, p5, n)?;
    if !(norm3(d0) > 0.0) {
        return invalid(format!("end derivative {} has zero length", n.d0));
    }
    if !(norm3(d1) > 0.0) {
        return invalid(format!("end derivative {} has zero length", n.d1));
    }
    let (angles, c) = if let Angles::Cubic = rule {
        // The sections computed once for the rule and the curve.
        let q = (section(d0), section(d1));
        let angles = super::cubic_rule::cubic_angles(p0, p5, d0, d1, q);
        (angles, solve_q(p0, p5, d0, d1, q, angles.0, angles.1))
    } else {
        let angles = choose(p0, p5, d0, d1, rule);
        (angles, solve(p0, p5, d0, d1, angles.0, angles.1))
    };
    check_end(&c, p0, p5, n)?;
    if c.a.iter().all(|q| q.norm_sqr() == 0.0) {
        return invalid("the interpolant degenerates to a point");
    }
    Ok((c, angles))
}

/// The interpolant between two poses with end-derivative magnitudes
/// `k0, k1` (m per unit t; `None` = the chord length).
pub fn from_poses3(
    start: &Pose3,
    goal: &Pose3,
    k0: Option<f64>,
    k1: Option<f64>,
    rule: Angles,
) -> PhResult<(SpatialPH, (f64, f64))> {
    let (p0, p5) = (start.position(), goal.position());
    let chord = check_chord(p0, p5, &POSES)?;
    let mag = |name: &str, k: Option<f64>| -> PhResult<f64> {
        match k {
            None => Ok(chord),
            Some(v) if v.is_finite() && v > 0.0 && v <= MAX_COORD => Ok(v),
            Some(v) => invalid(format!("{name} must be a finite positive tangent magnitude (m), got {v}")),
        }
    };
    let d0 = scale3(start.direction(), mag("k0", k0)?);
    let d1 = scale3(goal.direction(), mag("k1", k1)?);
    hermite3_named(p0, p5, d0, d1, rule, &POSES)
}

#[cfg(test)]
#[path = "hermite3_tests.rs"]
mod tests;
