//! The evaluations behind [`crate::g2`]: one Hermite branch, the root
//! search, and per-chain reuse. The Rotation-selected interpolant of
//! a segment (the four Hermite branches and their ranking, the costly part
//! of a chain) is asked for again and again for the same poses and
//! magnitudes while one chain is tuned; it is a pure function of them, so a
//! small memo keyed by their bits returns the very same values.

use crate::complex;
use crate::hermite::{from_poses_all, select_index, Pose, Select};
use crate::quintic::{curvature_at, curvature_from, pow2_normaliser, PlanarPH};
use crate::C;

const SLOTS: usize = 8;

type Key = [u64; 8];
type Value = Option<(PlanarPH, usize)>;

/// The last [`SLOTS`] segments selected within one chain.
pub(crate) struct Memo {
    keys: [Key; SLOTS],
    values: [Value; SLOTS],
    len: usize,
    next: usize,
}

impl Memo {
    pub(crate) fn new() -> Self {
        Memo { keys: [[0; 8]; SLOTS], values: [None; SLOTS], len: 0, next: 0 }
    }

    /// `from_poses_all(start, goal, k0, k1)` ranked by rotation index: the
    /// selected quintic and its branch, None when the solve refuses.
    pub(crate) fn selected(&mut self, start: &Pose, goal: &Pose, k0: f64, k1: f64) -> Value {
        let key = [start.x, start.y, start.heading, goal.x, goal.y, goal.heading, k0, k1].map(f64::to_bits);
        if let Some(i) = self.keys[..self.len].iter().position(|k| *k == key) {
            return self.values[i];
        }
        let value = from_poses_all(start, goal, Some(k0), Some(k1)).ok().map(|all| {
            let b = select_index(&all, Select::Rotation);
            (all[b], b)
        });
        let i = self.next;
        self.keys[i] = key;
        self.values[i] = value;
        self.next = (i + 1) % SLOTS;
        self.len = (self.len + 1).min(SLOTS);
        value
    }
}

/// A segment's end positions and unit directions, computed once for the
/// many evaluations of a root search (the same values `Pose::position` and
/// `Pose::direction` give each time).
#[derive(Clone, Copy)]
pub(crate) struct Ends {
    pub p0: C,
    pub p5: C,
    pub u0: C,
    pub u1: C,
}

impl Ends {
    pub(crate) fn new(start: &Pose, goal: &Pose) -> Self {
        Ends { p0: start.position(), p5: goal.position(), u0: start.direction(), u1: goal.direction() }
    }
}

/// The quintic from `start` to `goal` with magnitudes `k0`, `k1` on branch
/// `branch` of `from_poses_all`: the same operations as its Hermite solve
/// (so the same bits) for that branch alone and without its checks, for
/// the root searches; a solution is re-built through `from_poses_all`
/// (`accept` in [`crate::g2`]), which checks it. None when not finite. `e`: the poses'
/// positions and directions.
pub(crate) fn on_branch(e: &Ends, k0: f64, k1: f64, branch: usize) -> Option<PlanarPH> {
    let (p0, p5) = (e.p0, e.p5);
    let (d0, d1) = (e.u0 * k0, e.u1 * k1);
    let w0 = complex::sqrt(d0);
    let s2 = if branch < 2 { 1.0 } else { -1.0 };
    let s1 = if branch % 2 == 0 { 1.0 } else { -1.0 };
    let w2 = complex::sqrt(d1) * s2;
    let q = complex::sqrt((p5 - p0) * 120.0 - (d0 + d1) * 15.0 + w0 * w2 * 10.0);
    let w1 = (w0 + w2) * -0.75 + q * (0.25 * s1);
    let c = PlanarPH { p0, w: [w0, w1, w2] };
    c.w.iter().all(|z| z.re.is_finite() && z.im.is_finite()).then_some(c)
}

/// A root of `f` in `[-span, span]` near 0: the sign change nearest 0 on a
/// growing scan, then Illinois regula falsi (superlinear, never leaving the
/// bracket) until `|f| <= tol`. `f` may be undefined (None) at places.
pub(crate) fn solve_from_zero(f: impl Fn(f64) -> Option<f64>, span: f64, tol: f64) -> Option<f64> {
    let f0 = f(0.0)?;
    if f0.abs() <= tol {
        return Some(0.0);
    }
    const STEPS: [f64; 8] = [0.05, 0.1, 0.2, 0.35, 0.5, 0.7, 0.85, 1.0];
    let mut bracket = None;
    let (mut prev_neg, mut prev_pos) = ((0.0, f0), (0.0, f0));
    'scan: for s in STEPS {
        for (sign, prev) in [(-1.0, &mut prev_neg), (1.0, &mut prev_pos)] {
            let u = sign * s * span;
            if let Some(fu) = f(u) {
                if fu.signum() != prev.1.signum() {
                    bracket = Some((*prev, (u, fu)));
                    break 'scan;
                }
                *prev = (u, fu);
            }
        }
    }
    let ((mut ua, mut fa), (mut ub, mut fb)) = bracket?;
    let mut side = 0;
    for _ in 0..100 {
        let u = (ua * fb - ub * fa) / (fb - fa);
        let u = if u.is_finite() && u > ua.min(ub) && u < ua.max(ub) { u } else { 0.5 * (ua + ub) };
        let fu = f(u)?;
        if fu.abs() <= tol || (ub - ua).abs() <= 1e-15 * ua.abs().max(ub.abs()).max(1.0) {
            return Some(u);
        }
        if fu.signum() == fb.signum() {
            (ub, fb) = (u, fu);
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            (ua, fa) = (u, fu);
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    None
}

/// The signed curvature at `t = 0` (`at_start`) or `t = 1` of the quintic
/// with generator `w`: bitwise `curvature_at(w, t)`, which at an end needs
/// one cross of the three (the others are multiplied by 0 there, which adds
/// a signed zero to a non-zero sum: nothing; an exact zero falls back).
pub(crate) fn end_curvature(w: &[C; 3], at_start: bool) -> f64 {
    let t = if at_start { 0.0 } else { 1.0 };
    if !w.iter().all(|z| z.re.is_finite() && z.im.is_finite()) {
        return curvature_at(w, t);
    }
    let k = pow2_normaliser(w);
    let (a, b) = if at_start { (w[0] * k, w[1] * k) } else { (w[1] * k, w[2] * k) };
    let cross = complex::cross_accurate(a, b);
    if cross == 0.0 {
        return curvature_at(w, t);
    }
    curvature_from(2.0 * cross, if at_start { a } else { b }.norm_sqr(), k * k)
}

/// [`on_branch`] for the root searches over one magnitude: the other end's
/// derivative and square root, and the chord term, computed once.
pub(crate) struct OneEnd {
    p0: C,
    chord120: C,
    u: C,
    fixed_d: C,
    fixed_w: C,
    start_varies: bool,
    s1: f64,
    s2: f64,
}

impl OneEnd {
    /// `start_varies`: the start magnitude is the unknown (`k1` fixed), or
    /// else the end one (`k0` fixed).
    pub(crate) fn new(e: &Ends, k0: f64, k1: f64, branch: usize, start_varies: bool) -> Self {
        let s2 = if branch < 2 { 1.0 } else { -1.0 };
        let s1 = if branch % 2 == 0 { 1.0 } else { -1.0 };
        let (u, fixed_d, fixed_w) = if start_varies {
            let d1 = e.u1 * k1;
            (e.u0, d1, complex::sqrt(d1) * s2)
        } else {
            let d0 = e.u0 * k0;
            (e.u1, d0, complex::sqrt(d0))
        };
        OneEnd { p0: e.p0, chord120: (e.p5 - e.p0) * 120.0, u, fixed_d, fixed_w, start_varies, s1, s2 }
    }

    /// `on_branch` with the varying magnitude `k`.
    #[inline]
    pub(crate) fn at(&self, k: f64) -> Option<PlanarPH> {
        let d = self.u * k;
        let (d0, d1, w0, w2) = if self.start_varies {
            (d, self.fixed_d, complex::sqrt(d), self.fixed_w)
        } else {
            (self.fixed_d, d, self.fixed_w, complex::sqrt(d) * self.s2)
        };
        let q = complex::sqrt(self.chord120 - (d0 + d1) * 15.0 + w0 * w2 * 10.0);
        let w1 = (w0 + w2) * -0.75 + q * (0.25 * self.s1);
        let c = PlanarPH { p0: self.p0, w: [w0, w1, w2] };
        c.w.iter().all(|z| z.re.is_finite() && z.im.is_finite()).then_some(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shortcuts_are_bitwise_the_full_evaluations() {
        let mut x = 0.41f64;
        let mut next = || {
            x = (x * 3.9 * (1.0 - x)).clamp(1e-6, 1.0 - 1e-6);
            x
        };
        for i in 0..400 {
            let s = Pose::new(next() * 20.0 - 10.0, next() * 20.0 - 10.0, next() * 6.3).unwrap();
            let g = Pose::new(next() * 20.0 + 15.0, next() * 20.0 - 10.0, next() * 6.3).unwrap();
            let (k0, k1, k) = (next() * 40.0 + 0.5, next() * 40.0 + 0.5, next() * 40.0 + 0.5);
            let e = Ends::new(&s, &g);
            for b in 0..4 {
                assert_eq!(OneEnd::new(&e, 7.0, k1, b, true).at(k), on_branch(&e, k, k1, b));
                assert_eq!(OneEnd::new(&e, k0, 7.0, b, false).at(k), on_branch(&e, k0, k, b));
                let c = on_branch(&e, k0, k1, b).unwrap();
                // Also generators with exactly parallel or zero parts.
                let mut w = c.w;
                if i % 4 == 1 {
                    w[1] = w[0] * 3.0;
                } else if i % 4 == 2 {
                    w[1] = C::new(0.0, -0.0);
                }
                for (t, start) in [(0.0, true), (1.0, false)] {
                    assert_eq!(end_curvature(&w, start).to_bits(), curvature_at(&w, t).to_bits(), "{w:?} {t}");
                }
            }
        }
    }
}
