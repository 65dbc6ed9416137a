//! The choice of the good interpolant among the four Hermite solutions.
//!
//! Each candidate's power-form data is derived once and shared by its
//! turning, its regularity test and, for the winner, the caller's metrics
//! ([`Selected`]); measures are kept as plain arrays (no large structs
//! moved around) and computed only where the ranking needs them.

use crate::hermite::Select;
use crate::quintic::{Derived, PlanarPH};
use crate::turning::{turning_fast, TURNING_FAST_ERROR};

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()) + 1e-12
}

// Comparisons of values known to within `e` each: `Some(verdict)` when
// every pair of values within `e` of `a` and `b` gives the same verdict,
// `None` when it may depend on where they lie. With `e = 0` they are the
// plain comparisons.

fn le_within(a: f64, b: f64, e: f64) -> Option<bool> {
    if e == 0.0 {
        return Some(a <= b);
    }
    if a + e <= b - e {
        Some(true)
    } else if a - e > b + e {
        Some(false)
    } else {
        None
    }
}

fn close_within(a: f64, b: f64, e: f64) -> Option<bool> {
    if e == 0.0 {
        return Some(close(a, b));
    }
    let (d, m) = ((a - b).abs(), a.abs().max(b.abs()));
    if d + 2.0 * e <= 1e-9 * (m - e) + 1e-12 {
        Some(true)
    } else if d - 2.0 * e > 1e-9 * (m + e) + 1e-12 {
        Some(false)
    } else {
        None
    }
}

/// `a || b` of three-valued verdicts.
fn or3(a: Option<bool>, b: Option<bool>) -> Option<bool> {
    match (a, b) {
        (Some(true), _) | (_, Some(true)) => Some(true),
        (Some(false), Some(false)) => Some(false),
        _ => None,
    }
}

/// `a && b` of three-valued verdicts.
fn and3(a: Option<bool>, b: Option<bool>) -> Option<bool> {
    match (a, b) {
        (Some(false), _) | (_, Some(false)) => Some(false),
        (Some(true), Some(true)) => Some(true),
        _ => None,
    }
}

/// The candidates' measures, the costly ones computed on first need. The
/// turning measures may be approximate, within `turn_error` each (0 when
/// exact).
struct Ranking<'a> {
    cands: &'a [PlanarPH; 4],
    ders: &'a [Derived; 4],
    sel: Select,
    primary: [f64; 4],
    signed_turn: [f64; 4],
    abs_rotation: [f64; 4],
    turn_error: f64,
    regular: [Option<bool>; 4],
    secondary: [Option<f64>; 4],
}

impl Ranking<'_> {
    fn regular(&mut self, i: usize) -> bool {
        let (c, der) = (&self.cands[i], &self.ders[i]);
        *self.regular[i].get_or_insert_with(|| c.is_regular_with(der))
    }
    fn secondary(&mut self, i: usize) -> f64 {
        let (c, rot) = (&self.cands[i], self.abs_rotation[i]);
        let sel = self.sel;
        *self.secondary[i].get_or_insert_with(|| match sel {
            Select::Rotation | Select::Branch(_) => c.bending_energy(),
            Select::Energy => rot,
        })
    }

    /// Sets the turning measures (and the criterion, for `Rotation`).
    fn set_turning(&mut self, i: usize, (signed, abs): (f64, f64)) {
        self.signed_turn[i] = signed;
        self.abs_rotation[i] = abs;
        if !matches!(self.sel, Select::Energy) {
            self.primary[i] = abs;
        }
    }

    /// Whether candidate `i` beats the incumbent `j`; `None` when approximate
    /// measures cannot tell.
    fn better(&mut self, i: usize, j: usize) -> Option<bool> {
        // The criterion's error: the turning's for Rotation, none for Energy.
        let e = if matches!(self.sel, Select::Energy) { 0.0 } else { self.turn_error };
        let (pi, pj) = (self.primary[i], self.primary[j]);
        let not_worse = or3(le_within(pi, pj, e), close_within(pi, pj, e))?;
        // Regularity is checked only where it can change the outcome: when the
        // challenger is not worse on the criterion, or the incumbent is singular.
        if !not_worse {
            return Some(!self.regular(j) && self.regular(i));
        }
        if !close_within(pi, pj, e)? {
            // Strictly better: it wins unless it is singular and the
            // incumbent regular (so a regular challenger needs no test of
            // the incumbent).
            return Some(self.regular(i) || !self.regular(j));
        }
        let (ri, rj) = (self.regular(i), self.regular(j));
        if ri != rj {
            return Some(ri);
        }
        // The secondary measure: the exact energy for Rotation; for Energy
        // the rotation index, exact there (e = 0 is asked of the caller).
        let (si, sj) = (self.secondary(i), self.secondary(j));
        if !close(si, sj) {
            return Some(si < sj);
        }
        let (ti, tj, et) = (self.signed_turn[i], self.signed_turn[j], self.turn_error);
        and3(le_within(ti, tj, et).map(|le| !le), close_within(ti, tj, et).map(|c| !c))
    }

    /// The tournament's winner, or `None` if some comparison was undecided.
    fn winner(&mut self) -> Option<usize> {
        let mut best = 0;
        for i in 1..4 {
            if self.better(i, best)? {
                best = i;
            }
        }
        Some(best)
    }
}

/// The good interpolant chosen by [`select_index`], with what the choice
/// computed of it: its power-form data and its regularity.
#[derive(Debug, Clone, Copy)]
pub struct Selected {
    pub index: usize,
    pub der: Derived,
    pub regular: bool,
}

/// Index of the good interpolant. The order is:
/// 1. regular curves (no zero of `w` on [0, 1]) before singular ones;
/// 2. the criterion (rotation index or energy), smaller first;
/// 3. on a tie (relative 1e-9), the other measure (energy or rotation index);
/// 4. on a further tie (mirror images), the one turning more to the left
///    (larger signed total turning); then the lowest index.
pub fn select_index(cands: &[PlanarPH; 4], sel: Select) -> usize {
    if let Select::Branch(b) = sel {
        return (b as usize).min(3);
    }
    select(cands, sel).index
}

/// [`select_index`] with the chosen curve's [`Selected`] data.
pub fn select(cands: &[PlanarPH; 4], sel: Select) -> Selected {
    if let Select::Branch(b) = sel {
        let index = (b as usize).min(3);
        let der = cands[index].derived();
        return Selected { index, regular: cands[index].is_regular_with(&der), der };
    }
    let ders = [cands[0].derived(), cands[1].derived(), cands[2].derived(), cands[3].derived()];
    let mut r = Ranking {
        cands,
        ders: &ders,
        sel,
        primary: [0.0; 4],
        signed_turn: [0.0; 4],
        abs_rotation: [0.0; 4],
        turn_error: 0.0,
        regular: [None; 4],
        secondary: [None; 4],
    };
    // By rotation index, first with the fast argument: certified decisions
    // give exactly the exact ranking's winner; an undecided one (a near tie
    // at a threshold, rare) is ranked again with the exact turning.
    if matches!(sel, Select::Rotation) {
        let fast: [Option<(f64, f64)>; 4] = std::array::from_fn(|i| turning_fast(&cands[i], &ders[i]));
        if fast.iter().all(Option::is_some) {
            r.turn_error = TURNING_FAST_ERROR;
            for (i, t) in fast.into_iter().enumerate() {
                r.set_turning(i, t.unwrap_or_default());
            }
            if let Some(best) = r.winner() {
                let regular = r.regular(best);
                return Selected { index: best, der: ders[best], regular };
            }
        }
    }
    r.turn_error = 0.0;
    for i in 0..4 {
        if matches!(sel, Select::Energy) {
            r.primary[i] = cands[i].bending_energy();
        }
        r.set_turning(i, cands[i].turning_with(&ders[i]));
    }
    let best = r.winner().unwrap_or(0); // exact comparisons always decide
    let regular = r.regular(best);
    Selected { index: best, der: ders[best], regular }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hermite::{from_poses_all, Pose};

    /// The ranking as first written: every measure computed eagerly, both
    /// regularities compared whenever the challenger is not worse.
    fn reference_index(cands: &[PlanarPH; 4], sel: Select) -> usize {
        let m: Vec<(f64, f64, bool, f64)> = cands
            .iter()
            .map(|c| {
                let (signed, abs) = c.turning();
                let (primary, secondary) = match sel {
                    Select::Energy => (c.bending_energy(), abs),
                    _ => (abs, c.bending_energy()),
                };
                (primary, signed, c.regularity() > crate::quintic::SINGULAR_RATIO, secondary)
            })
            .collect();
        let better = |i: usize, j: usize| {
            let ((pi, ti, ri, si), (pj, tj, rj, sj)) = (m[i], m[j]);
            if !(pi <= pj || close(pi, pj)) {
                return !rj && ri;
            }
            if ri != rj {
                return ri;
            }
            if !close(pi, pj) {
                return true;
            }
            if !close(si, sj) {
                return si < sj;
            }
            ti > tj && !close(ti, tj)
        };
        let mut best = 0;
        for i in 1..4 {
            if better(i, best) {
                best = i;
            }
        }
        best
    }

    #[test]
    fn lazy_ranking_equals_the_eager_reference() {
        let mut s: u64 = 11;
        let mut rnd = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((s >> 11) as f64) / ((1u64 << 53) as f64)
        };
        let tau = std::f64::consts::TAU;
        let mut checked = 0;
        for i in 0..6_000 {
            let a = Pose::new(20.0 * rnd() - 10.0, 20.0 * rnd() - 10.0, tau * rnd()).unwrap();
            // Every fourth pair mirror-symmetric (ties on every measure), the
            // rest random, with magnitudes from 1e-2 to 1e2 chords.
            let b = if i % 4 == 0 {
                Pose::new(a.x + 5.0, a.y, std::f64::consts::PI - a.heading).unwrap()
            } else {
                Pose::new(20.0 * rnd() - 10.0, 20.0 * rnd() - 10.0, tau * rnd()).unwrap()
            };
            let chord = (b.position() - a.position()).norm();
            let k = (i % 3 != 0).then(|| chord * 10f64.powf(4.0 * rnd() - 2.0));
            let Ok(all) = from_poses_all(&a, &b, k, k) else { continue };
            for sel in [Select::Rotation, Select::Energy] {
                let got = select(&all, sel);
                assert_eq!(got.index, reference_index(&all, sel), "{a:?} {b:?} {k:?} {sel:?}");
                assert_eq!(got.regular, all[got.index].regularity() > crate::quintic::SINGULAR_RATIO);
            }
            checked += 1;
        }
        assert!(checked > 5_000);
    }
}
