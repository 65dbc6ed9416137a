//! First-order Hermite interpolation by PH quintics (Farouki & Neff 1995).
//!
//! Given end points `p0, p5` and end derivatives `d0 = r'(0)`, `d1 = r'(1)`:
//! `w0 = sqrt(d0)`, `w2 = ±sqrt(d1)`,
//! `w1 = -3/4 (w0 + w2) ± 1/4 sqrt(120 (p5 - p0) - 15 (d0 + d1) + 10 w0 w2)`:
//! four interpolants. The "good" one is chosen by a documented, deterministic
//! order (see [`select_index`], in `select.rs`).

use crate::complex;
use crate::error::{check_finite, invalid, PhResult};
use crate::quintic::PlanarPH;
pub use crate::select::{select, select_index, Selected};
use crate::C;
use std::f64::consts::TAU;

/// Largest supported coordinate or derivative component (m): far beyond any
/// flight, small enough that squared magnitudes never overflow f64.
pub const MAX_COORD: f64 = 1e100;

/// Smallest supported chord (m): below it squared magnitudes of the
/// solution leave f64's normal range and accuracy is silently lost.
pub const MIN_CHORD: f64 = 1e-100;

/// Every interpolant ends within this fraction of the scene's scale
/// (max of the chord and the coordinates' magnitudes) of the goal, or is
/// refused.
pub const END_TOLERANCE: f64 = 1e-12;

/// A planar pose: position (m) and heading (radians, normalised to [0, 2pi)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub x: f64,
    pub y: f64,
    pub heading: f64,
}

/// Normalises an angle to [0, 2pi). `-pi` and `pi` both map to `pi`, so the
/// two spellings of a U-turn give the same curve.
pub fn normalize_angle(a: f64) -> f64 {
    // rem_euclid is an fmod call; within one turn of [0, 2pi) it is exactly
    // `a` or `a + 2pi`, computed here directly (same bits).
    let r = if a >= 0.0 && a < TAU {
        a
    } else if a < 0.0 && a > -TAU {
        a + TAU
    } else {
        a.rem_euclid(TAU)
    };
    // rem_euclid keeps the sign of a zero (-2pi -> -0.0) and may round up to TAU.
    if r >= TAU || r == 0.0 {
        0.0
    } else {
        r
    }
}

impl Pose {
    pub fn new(x: f64, y: f64, heading: f64) -> PhResult<Pose> {
        check_finite(|| "x".into(), x)?;
        check_finite(|| "y".into(), y)?;
        check_finite(|| "heading".into(), heading)?;
        Ok(Pose { x, y, heading: normalize_angle(heading) })
    }
    pub fn position(&self) -> C {
        C::new(self.x, self.y)
    }
    /// Unit vector of the heading.
    pub fn direction(&self) -> C {
        let (s, c) = self.heading.sin_cos();
        C::new(c, s)
    }
}

/// Criterion that picks the good interpolant among the four.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Select {
    /// Least absolute rotation index (Farouki & Neff's choice). Default.
    Rotation,
    /// Least bending energy.
    Energy,
    /// A fixed interpolant of `hermite_all`'s order (0..=3): for searches
    /// that must hold the branch while tuning tangent magnitudes.
    Branch(u8),
}

/// What the caller calls the four Hermite inputs, for its error messages.
#[derive(Debug, Clone, Copy)]
pub struct InputNames {
    pub p0: &'static str,
    pub p5: &'static str,
    pub d0: &'static str,
    pub d1: &'static str,
    /// The end derivatives' magnitudes (`|d0|`, or the argument `k0`).
    pub mag0: &'static str,
    pub mag1: &'static str,
}

/// [`hermite_all`]'s own names.
pub const HERMITE_NAMES: InputNames = InputNames { p0: "p0", p5: "p5", d0: "d0", d1: "d1", mag0: "|d0|", mag1: "|d1|" };
/// [`from_poses`]' names: the poses and the tangent magnitudes.
pub const POSE_NAMES: InputNames = InputNames { p0: "start", p5: "goal", d0: "k0", d1: "k1", mag0: "k0", mag1: "k1" };
/// The names of a batch of poses ([`crate::batch::poses_batch_rows`]).
pub const POSE_BATCH_NAMES: InputNames =
    InputNames { p0: "starts", p5: "goals", d0: "k0", d1: "k1", mag0: "k0", mag1: "k1" };

/// The four interpolants, in the order (w2 sign, w1 sign) = (+,+), (+,-), (-,+), (-,-).
pub fn hermite_all(p0: C, p5: C, d0: C, d1: C) -> PhResult<[PlanarPH; 4]> {
    check_position(HERMITE_NAMES.p0, p0)?;
    check_position(HERMITE_NAMES.p5, p5)?;
    check_position(HERMITE_NAMES.d0, d0)?;
    check_position(HERMITE_NAMES.d1, d1)?;
    check_chord(p0, p5, &HERMITE_NAMES)?;
    if d0.norm_sqr() == 0.0 {
        return invalid("end derivative d0 has zero length");
    }
    if d1.norm_sqr() == 0.0 {
        return invalid("end derivative d1 has zero length");
    }
    hermite_all_named(p0, p5, d0, d1, &HERMITE_NAMES)
}

/// A finite point (or vector) within [`MAX_COORD`] in both coordinates.
fn check_position(name: &str, z: C) -> PhResult<()> {
    check_finite(|| format!("{name}.x"), z.re)?;
    check_finite(|| format!("{name}.y"), z.im)?;
    check_magnitude(|| format!("{name} = ({:e}, {:e})", z.re, z.im), z.re.abs().max(z.im.abs()))
}

/// Refuses a magnitude beyond [`MAX_COORD`]; `what` describes the value.
/// The one place the supported-magnitude rule is written.
pub fn check_magnitude(what: impl FnOnce() -> String, magnitude: f64) -> PhResult<()> {
    if magnitude > MAX_COORD {
        return invalid(format!("{} is beyond the supported magnitude {MAX_COORD:e}", what()));
    }
    Ok(())
}

/// `|chord|`: the square root of the squared norm where that cannot
/// under- or overflow (bitwise the same value as hypot's there, up to its
/// last-place rounding), hypot elsewhere (a 1e-300 m chord is not 0).
#[inline]
fn chord_norm(chord: C) -> f64 {
    let n2 = chord.norm_sqr();
    if n2 > 1e-250 && n2 < 1e250 {
        n2.sqrt()
    } else {
        chord.norm()
    }
}

/// Refuses a chord below [`MIN_CHORD`] or too short to tell its ends apart.
fn check_chord(p0: C, p5: C, names: &InputNames) -> PhResult<()> {
    let chord = p5 - p0;
    let length = chord_norm(chord);
    if length < MIN_CHORD && length > 0.0 {
        return invalid(format!(
            "the chord from {} to {} is {length:e} m, below the supported {MIN_CHORD:e} m",
            names.p0, names.p5
        ));
    }
    let scale2 = p0.norm_sqr().max(p5.norm_sqr());
    if chord.norm_sqr() <= 1e-24 * scale2 || chord.norm_sqr() == 0.0 {
        return invalid(format!(
            "end points coincide: {} = ({:e}, {:e}), {} = ({:e}, {:e})",
            names.p0, p0.re, p0.im, names.p5, p5.re, p5.im
        ));
    }
    Ok(())
}

/// [`hermite_all`] on checked inputs (finite, within [`MAX_COORD`], a chord
/// [`check_chord`] accepts, end derivatives of non-zero length), its
/// messages naming `names`.
fn hermite_all_named(p0: C, p5: C, d0: C, d1: C, names: &InputNames) -> PhResult<[PlanarPH; 4]> {
    let chord = p5 - p0;
    let w0 = complex::sqrt(d0);
    let r1 = complex::sqrt(d1);
    let mut out = [PlanarPH { p0, w: [w0, w0, w0] }; 4];
    let mut k = 0;
    for s2 in [1.0, -1.0] {
        let w2 = r1 * s2;
        let q = complex::sqrt(chord * 120.0 - (d0 + d1) * 15.0 + w0 * w2 * 10.0);
        for s1 in [1.0, -1.0] {
            let w1 = (w0 + w2) * -0.75 + q * (0.25 * s1);
            out[k] = PlanarPH { p0, w: [w0, w1, w2] };
            k += 1;
        }
    }
    // The interpolant must end where asked: with end derivatives far larger
    // than the chord, the terms that sum to the chord cancel and rounding
    // moves the end. Refused rather than returned wrong. (Squared norms:
    // hypot is slow; an end that far off is refused either way.)
    let scale = chord_norm(chord).max(p0.re.abs()).max(p0.im.abs()).max(p5.re.abs()).max(p5.im.abs());
    let allowed = END_TOLERANCE * scale;
    // Products the candidates share: w2 = ±r1 flips w0 w2's sign exactly
    // and leaves w2 w2 as it is.
    let (w00, w0r1, r1r1) = (w0 * w0, w0 * r1, r1 * r1);
    let mut ends = [p5; 4];
    for (k, (c, end)) in out.iter().zip(ends.iter_mut()).enumerate() {
        if c.w.iter().any(|z| !z.re.is_finite() || !z.im.is_finite()) {
            return invalid("Hermite data too large: the interpolant overflows f64");
        }
        let w02 = if k < 2 { w0r1 } else { -w0r1 };
        *end = c.representable_end_with([w00, w02, r1r1], format_args!("{}, {}", names.d0, names.d1))?;
    }
    for end in ends {
        let miss2 = (end - p5).norm_sqr();
        if !(miss2 <= allowed * allowed) {
            let miss = (end - p5).norm();
            return invalid(format!(
                "tangent magnitudes too large for the chord ({} = {:e}, {} = {:e}, chord {:e} m): \
                 rounding would move the end by {miss:e} m, more than {END_TOLERANCE:e} x {scale:e} m",
                names.mag0,
                d0.norm(),
                names.mag1,
                d1.norm(),
                chord.norm()
            ));
        }
    }
    Ok(out)
}

/// The good interpolant of the Hermite data.
pub fn hermite_select(p0: C, p5: C, d0: C, d1: C, sel: Select) -> PhResult<PlanarPH> {
    let all = hermite_all(p0, p5, d0, d1)?;
    Ok(all[select_index(&all, sel)])
}

/// The good PH quintic between two poses with end derivative magnitudes
/// `k0, k1` (m per unit parameter; `None` = the chord length).
pub fn from_poses(start: &Pose, goal: &Pose, k0: Option<f64>, k1: Option<f64>, sel: Select) -> PhResult<PlanarPH> {
    from_poses_named(start, goal, k0, k1, sel, &POSE_NAMES)
}

/// [`from_poses`], its messages naming `names` (`p0`, `p5` the poses, `d0`,
/// `d1` the magnitudes).
pub fn from_poses_named(
    start: &Pose,
    goal: &Pose,
    k0: Option<f64>,
    k1: Option<f64>,
    sel: Select,
    names: &InputNames,
) -> PhResult<PlanarPH> {
    let all = from_poses_all_named(start, goal, k0, k1, names)?;
    Ok(all[select_index(&all, sel)])
}

/// The four interpolants between two poses (in `hermite_all`'s order), with
/// end derivative magnitudes `k0, k1` (`None` = the chord length):
/// `from_poses(.., Select::Branch(b))` is element `b`.
pub fn from_poses_all(start: &Pose, goal: &Pose, k0: Option<f64>, k1: Option<f64>) -> PhResult<[PlanarPH; 4]> {
    from_poses_all_named(start, goal, k0, k1, &POSE_NAMES)
}

pub(crate) fn from_poses_all_named(
    start: &Pose,
    goal: &Pose,
    k0: Option<f64>,
    k1: Option<f64>,
    names: &InputNames,
) -> PhResult<[PlanarPH; 4]> {
    let (p0, p5) = (start.position(), goal.position());
    check_position(names.p0, p0)?;
    check_position(names.p5, p5)?;
    check_chord(p0, p5, names)?;
    let chord = (p5 - p0).norm_sqr().sqrt();
    let d0 = end_derivative(names.d0, k0, chord, start.direction())?;
    let d1 = end_derivative(names.d1, k1, chord, goal.direction())?;
    hermite_all_named(p0, p5, d0, d1, names)
}

/// `direction * k` (`k` = `chord` when `None`), checked: finite, positive,
/// within [`MAX_COORD`] and of non-zero length.
fn end_derivative(name: &str, k: Option<f64>, chord: f64, direction: C) -> PhResult<C> {
    let (k, what) = match k {
        None => (chord, "the chord length, its default"),
        Some(v) if v.is_finite() && v > 0.0 => (v, ""),
        Some(v) => return invalid(format!("{name} must be a finite positive tangent magnitude, got {v}")),
    };
    let describe = || {
        if what.is_empty() {
            format!("{name} = {k:e}")
        } else {
            format!("{name} = {k:e} ({what})")
        }
    };
    check_magnitude(describe, k)?;
    let d = direction * k;
    if d.norm_sqr() == 0.0 {
        return invalid(format!("{} is too small: the end derivative's squared length underflows to 0", describe()));
    }
    Ok(d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn published_reference_case() {
        // Farouki & Dong, ACM TOMS 41(4) 2015, Algorithm 952, sample data.
        let c =
            hermite_select(C::new(0.8, 1.4), C::new(4.2, 3.6), C::new(8.0, -3.0), C::new(8.0, -3.0), Select::Rotation)
                .unwrap();
        let cp = c.control_points();
        assert!((cp[2] - C::new(2.837719, 2.514034)).norm() < 1e-6, "{:?}", cp[2]);
        assert!((cp[3] - C::new(2.162281, 2.485966)).norm() < 1e-6, "{:?}", cp[3]);
        assert!((c.length() - 4.824164019).abs() < 1e-9);
        assert!((c.bending_energy() - 2.825698544).abs() < 1e-9);
        let e =
            hermite_select(C::new(0.8, 1.4), C::new(4.2, 3.6), C::new(8.0, -3.0), C::new(8.0, -3.0), Select::Energy)
                .unwrap();
        assert_eq!(e, c);
    }

    #[test]
    fn interpolates_hermite_data() {
        let (p0, p5, d0, d1) = (C::new(1.0, 2.0), C::new(5.0, -1.0), C::new(3.0, 4.0), C::new(-2.0, 1.0));
        for c in hermite_all(p0, p5, d0, d1).unwrap() {
            assert!((c.point(0.0) - p0).norm() < 1e-12);
            assert!((c.point(1.0) - p5).norm() < 1e-12);
            assert!((c.derivative(0.0, 1) - d0).norm() < 1e-12);
            assert!((c.derivative(1.0, 1) - d1).norm() < 1e-12);
        }
    }

    #[test]
    fn collinear_data_give_the_straight_line() {
        let c =
            hermite_select(C::new(0.0, 0.0), C::new(3.0, 0.0), C::new(3.0, 0.0), C::new(3.0, 0.0), Select::Rotation)
                .unwrap();
        assert!(c.is_regular());
        for i in 0..=10 {
            assert!(c.point(i as f64 / 10.0).im.abs() < 1e-14);
        }
        assert!(c.max_curvature().0 < 1e-12);
        assert!((c.length() - 3.0).abs() < 1e-13);
    }

    #[test]
    fn normalize_angle_fast_path_equals_rem_euclid() {
        let mut s: u64 = 3;
        for i in 0..200_000 {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let u = ((s >> 11) as f64) / ((1u64 << 53) as f64) * 2.0 - 1.0;
            let a = match i % 4 {
                0 => u * TAU,
                1 => u * 3.0 * TAU,
                2 => TAU * (1.0 - 1e-16 * u.abs()) * u.signum(),
                _ => u * 1e-300,
            };
            let r = a.rem_euclid(TAU);
            let slow = if r >= TAU || r == 0.0 { 0.0 } else { r };
            assert_eq!(normalize_angle(a).to_bits(), slow.to_bits(), "{a:e}");
        }
        for a in [0.0, -0.0, TAU, -TAU, f64::MIN_POSITIVE, -f64::MIN_POSITIVE, 1e300, -1e300] {
            let r = a.rem_euclid(TAU);
            let slow = if r >= TAU || r == 0.0 { 0.0 } else { r };
            assert_eq!(normalize_angle(a).to_bits(), slow.to_bits(), "{a:e}");
        }
    }

    #[test]
    fn u_turn_spelled_plus_or_minus_pi_is_the_same_curve() {
        let s = Pose::new(0.0, 0.0, 0.0).unwrap();
        let a = Pose::new(0.0, 2.0, std::f64::consts::PI).unwrap();
        let b = Pose::new(0.0, 2.0, -std::f64::consts::PI).unwrap();
        let ca = from_poses(&s, &a, None, None, Select::Rotation).unwrap();
        let cb = from_poses(&s, &b, None, None, Select::Rotation).unwrap();
        assert_eq!(ca, cb);
    }

    #[test]
    fn mirror_ties_go_to_the_left_turn() {
        // Symmetric about the x-axis: both mirror images tie on every measure.
        let s = Pose::new(0.0, 0.0, 0.0).unwrap();
        let g = Pose::new(1.0, 0.0, std::f64::consts::PI).unwrap();
        let c = from_poses(&s, &g, None, None, Select::Rotation).unwrap();
        assert!(c.turning().0 > 0.0);
    }

    #[test]
    fn rejects_bad_input() {
        let z = C::new(0.0, 0.0);
        let one = C::new(1.0, 0.0);
        assert!(hermite_all(z, z, one, one).is_err());
        assert!(hermite_all(z, one, z, one).is_err());
        assert!(hermite_all(z, one, one, z).is_err());
        assert!(hermite_all(C::new(f64::NAN, 0.0), one, one, one).is_err());
        let s = Pose::new(0.0, 0.0, 0.0).unwrap();
        let g = Pose::new(1.0, 0.0, 0.0).unwrap();
        assert!(from_poses(&s, &g, Some(-1.0), None, Select::Rotation).is_err());
        assert!(from_poses(&s, &g, Some(f64::INFINITY), None, Select::Rotation).is_err());
        assert!(Pose::new(0.0, f64::NAN, 0.0).is_err());
    }
}
