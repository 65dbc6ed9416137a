//! The evaluations behind [`crate::g2`]: one Hermite branch, the root
//! search, and per-chain reuse. The Rotation-selected interpolant of
//! a segment (the four Hermite branches and their ranking, the costly part
//! of a chain) is asked for again and again for the same poses and
//! magnitudes while one chain is tuned; it is a pure function of them, so a
//! small memo keyed by their bits returns the very same values.

use crate::complex;
use crate::hermite::{from_poses_all, select_index, Pose, Select};
use crate::quintic::PlanarPH;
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
