//! The fused pose-pair kernel: a pose pair's good PH quintic, its exact
//! length and its exact max |kappa| in one pass.
//!
//! The selection among the four Hermite interpolants already computes each
//! candidate's power-form data and the winner's regularity; the metrics
//! reuse them instead of deriving them again, and the results go straight
//! into the caller's output slices (numpy arrays in the binding). Every
//! value is bitwise what the separate calls give
//! (`from_poses` + `length` + `max_curvature`).

use crate::batch::{Magnitudes, PARALLEL_THRESHOLD};
use crate::error::{PhError, PhResult};
use crate::hermite::{self, InputNames, Pose, Select};
use crate::quintic::PlanarPH;
use rayon::prelude::*;
use std::ops::Range;

/// Rows per parallel task.
pub const CHUNK: usize = 1024;

/// One pose pair's curve and metrics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairMetrics {
    pub curve: PlanarPH,
    /// Arc length (m).
    pub length: f64,
    /// Max |kappa| (1/m) and a parameter where it is reached.
    pub max_curvature: (f64, f64),
}

/// The good PH quintic between two poses with its length and max |kappa|
/// (`k0`, `k1`, `sel` and the messages as [`hermite::from_poses_named`]).
pub fn pair_metrics(
    start: &Pose,
    goal: &Pose,
    k0: Option<f64>,
    k1: Option<f64>,
    sel: Select,
    names: &InputNames,
) -> PhResult<PairMetrics> {
    let all = hermite::from_poses_all_named(start, goal, k0, k1, names)?;
    let chosen = hermite::select(&all, sel);
    let curve = all[chosen.index];
    let max_curvature = curve.max_curvature_with(&chosen.der, chosen.regular);
    Ok(PairMetrics { curve, length: curve.length(), max_curvature })
}

/// Output slices of [`poses_metrics_rows`], one element per row.
pub struct MetricsOut<'a> {
    pub curves: &'a mut [PlanarPH],
    pub lengths: &'a mut [f64],
    pub max_curvatures: &'a mut [f64],
    pub max_curvature_params: &'a mut [f64],
}

/// [`pair_metrics`] for the rows `rows` of a batch, written straight to
/// `out` (slices of `rows.len()`); the error of the lowest failing row is
/// returned, naming its row in the whole batch. Parallel above
/// [`PARALLEL_THRESHOLD`] rows in chunks of [`CHUNK`], each row independent:
/// bitwise the same whatever the thread count.
pub fn poses_metrics_rows(
    starts: &[Pose],
    goals: &[Pose],
    k0: Magnitudes,
    k1: Magnitudes,
    sel: Select,
    rows: Range<usize>,
    out: MetricsOut,
) -> PhResult<()> {
    let n = rows.len();
    let sizes = [out.curves.len(), out.lengths.len(), out.max_curvatures.len(), out.max_curvature_params.len()];
    if sizes.iter().any(|&m| m != n) || rows.end > starts.len().min(goals.len()) {
        return Err(PhError::InvalidInput(format!("output slices {sizes:?} or inputs do not hold the rows {rows:?}")));
    }
    let base = rows.start;
    // Fills one run of rows; the first failing row's offset and message.
    let fill = |lo: usize, curves: &mut [PlanarPH], lengths: &mut [f64], kmax: &mut [f64], kpar: &mut [f64]| {
        for k in 0..curves.len() {
            let i = base + lo + k;
            match pair_metrics(&starts[i], &goals[i], k0.get(i), k1.get(i), sel, &hermite::POSE_BATCH_NAMES) {
                Ok(m) => {
                    curves[k] = m.curve;
                    lengths[k] = m.length;
                    (kmax[k], kpar[k]) = m.max_curvature;
                }
                Err(PhError::InvalidInput(msg)) => return Some((lo + k, msg)),
            }
        }
        None
    };
    let MetricsOut { curves, lengths, max_curvatures, max_curvature_params } = out;
    let failed = if n < PARALLEL_THRESHOLD {
        fill(0, curves, lengths, max_curvatures, max_curvature_params)
    } else {
        curves
            .par_chunks_mut(CHUNK)
            .zip(lengths.par_chunks_mut(CHUNK))
            .zip(max_curvatures.par_chunks_mut(CHUNK))
            .zip(max_curvature_params.par_chunks_mut(CHUNK))
            .enumerate()
            .filter_map(|(c, (((cs, ls), ks), ps))| fill(c * CHUNK, cs, ls, ks, ps))
            .min_by_key(|(row, _)| *row)
    };
    match failed {
        None => Ok(()),
        Some((k, msg)) => Err(PhError::InvalidInput(format!("row {}: {msg}", base + k))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::C;

    fn rng(seed: u64) -> impl FnMut() -> f64 {
        let mut s = seed;
        move || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((s >> 11) as f64) / ((1u64 << 53) as f64)
        }
    }

    /// Random pose pairs with tangent magnitudes from 1e-3 to 1e2 chords:
    /// loops, cusps' neighbours and nearly straight curves among them.
    fn pairs(n: usize, seed: u64) -> (Vec<Pose>, Vec<Pose>, Vec<f64>, Vec<f64>) {
        let mut r = rng(seed);
        let tau = std::f64::consts::TAU;
        let (mut s, mut g, mut m0, mut m1) = (vec![], vec![], vec![], vec![]);
        while s.len() < n {
            let a = Pose::new(200.0 * r() - 100.0, 200.0 * r() - 100.0, 2.0 * tau * r() - tau).unwrap();
            let b = Pose::new(200.0 * r() - 100.0, 200.0 * r() - 100.0, 2.0 * tau * r() - tau).unwrap();
            let chord = (b.position() - a.position()).norm();
            if chord < 1e-3 {
                continue;
            }
            s.push(a);
            g.push(b);
            m0.push(chord * 10f64.powf(5.0 * r() - 3.0));
            m1.push(chord * 10f64.powf(5.0 * r() - 3.0));
        }
        (s, g, m0, m1)
    }

    #[test]
    fn fused_equals_the_separate_calls_bitwise() {
        let (s, g, m0, m1) = pairs(20_000, 3);
        for sel in [Select::Rotation, Select::Branch(2)] {
            for i in 0..s.len() {
                let (k0, k1) = if i % 2 == 0 { (None, None) } else { (Some(m0[i]), Some(m1[i])) };
                let fused = pair_metrics(&s[i], &g[i], k0, k1, sel, &hermite::POSE_NAMES);
                match hermite::from_poses(&s[i], &g[i], k0, k1, sel) {
                    Ok(c) => {
                        let m = fused.unwrap();
                        assert_eq!(m.curve, c);
                        assert_eq!(m.length.to_bits(), c.length().to_bits());
                        let (k, t) = c.max_curvature();
                        assert_eq!(
                            (m.max_curvature.0.to_bits(), m.max_curvature.1.to_bits()),
                            (k.to_bits(), t.to_bits())
                        );
                    }
                    Err(e) => assert_eq!(fused.unwrap_err(), e),
                }
            }
        }
    }

    #[test]
    fn batch_rows_are_thread_count_independent_and_name_the_failing_row() {
        let (s, mut g, m0, _) = pairs(12_000, 5);
        let n = s.len();
        let run = |g: &[Pose]| {
            let zero = PlanarPH { p0: C::new(0.0, 0.0), w: [C::new(1.0, 0.0); 3] };
            let (mut c, mut l, mut k, mut t) = (vec![zero; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            let out =
                MetricsOut { curves: &mut c, lengths: &mut l, max_curvatures: &mut k, max_curvature_params: &mut t };
            poses_metrics_rows(&s, g, Magnitudes::PerRow(&m0), Magnitudes::Chord, Select::Rotation, 0..n, out)
                .map(|_| (c, l, k, t))
        };
        let many = run(&g).unwrap();
        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let one = pool.install(|| run(&g)).unwrap();
        assert_eq!(many, one);
        for i in (0..n).step_by(613) {
            let c = hermite::from_poses(&s[i], &g[i], Some(m0[i]), None, Select::Rotation).unwrap();
            assert_eq!(many.0[i], c);
            assert_eq!(many.2[i], c.max_curvature().0);
        }
        // Two bad rows: the lower one is reported, whatever the chunking.
        for bad in [9_000, 2_500] {
            g[bad] = s[bad];
        }
        let e = run(&g).unwrap_err();
        assert!(format!("{e}").starts_with("row 2500:"), "{e}");
        let e = pool.install(|| run(&g)).unwrap_err();
        assert!(format!("{e}").starts_with("row 2500:"), "{e}");
    }
}
