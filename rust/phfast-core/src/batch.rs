//! The single-curve operations over slices of curves.
//!
//! Every element is computed independently (no reductions across elements),
//! so results are bit-identical whatever the number of threads. Rayon is used
//! only above [`PARALLEL_THRESHOLD`] elements, where it pays for itself.

pub use crate::clearance_batch::{clearance_matrix, min_clearance, min_clearance_of, shape_boxes};
use crate::error::{PhError, PhResult};
use crate::hermite::{self, Pose, Select};
use crate::quintic::PlanarPH;
use crate::C;
use rayon::prelude::*;

/// Sampling lives in its own module; re-exported here for existing callers.
pub use crate::sampling::{bernstein5, sample_points};
use std::ops::Range;

/// Batches smaller than this run on the calling thread.
pub const PARALLEL_THRESHOLD: usize = 4096;
/// Elements per rayon task (keeps scheduling overhead negligible).
const MIN_CHUNK: usize = 1024;

/// Maps `f` over `0..n`, in parallel above the threshold.
pub fn map_indexed<T: Send>(n: usize, f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    map_indexed_with(n, PARALLEL_THRESHOLD, MIN_CHUNK, f)
}

/// [`map_indexed`] for elements of another weight: parallel from
/// `threshold` elements on, `min_chunk` elements per rayon task.
pub fn map_indexed_with<T: Send>(
    n: usize,
    threshold: usize,
    min_chunk: usize,
    f: impl Fn(usize) -> T + Sync + Send,
) -> Vec<T> {
    if n < threshold {
        (0..n).map(f).collect()
    } else {
        (0..n).into_par_iter().with_min_len(min_chunk.max(1)).map(f).collect()
    }
}

/// Fills `out` in chunks of `stride` elements, one chunk per item.
pub fn fill_chunks<T: Send>(out: &mut [T], stride: usize, f: impl Fn(usize, &mut [T]) + Sync + Send) {
    if stride == 0 {
        return;
    }
    let n = out.len() / stride;
    if n < PARALLEL_THRESHOLD / 4 {
        out.chunks_mut(stride).enumerate().for_each(|(i, c)| f(i, c));
    } else {
        out.par_chunks_mut(stride).with_min_len(64).enumerate().for_each(|(i, c)| f(i, c));
    }
}

/// Collects per-element results; the error of the lowest failing index is
/// reported (deterministically), prefixed with that index.
pub(crate) fn collect_first_error<T>(results: Vec<PhResult<T>>) -> PhResult<Vec<T>> {
    collect_first_error_from(0, results)
}

/// The results, or the first error (unprefixed).
pub fn collect_all<T>(results: Vec<PhResult<T>>) -> PhResult<Vec<T>> {
    results.into_iter().collect()
}

/// [`collect_first_error`] for results that start at row `base`.
fn collect_first_error_from<T>(base: usize, results: Vec<PhResult<T>>) -> PhResult<Vec<T>> {
    let mut out = Vec::with_capacity(results.len());
    for (i, r) in results.into_iter().enumerate() {
        match r {
            Ok(v) => out.push(v),
            Err(PhError::InvalidInput(m)) => return Err(PhError::InvalidInput(format!("row {}: {m}", base + i))),
        }
    }
    Ok(out)
}

/// N Hermite problems; all slices must have the same length.
pub fn hermite_batch(p0: &[C], p5: &[C], d0: &[C], d1: &[C], sel: Select) -> PhResult<Vec<PlanarPH>> {
    let n = p0.len();
    if p5.len() != n || d0.len() != n || d1.len() != n {
        return Err(PhError::InvalidInput(format!(
            "batch lengths differ: p0 {}, p5 {}, d0 {}, d1 {}",
            n,
            p5.len(),
            d0.len(),
            d1.len()
        )));
    }
    hermite_batch_rows(p0, p5, d0, d1, sel, 0..n)
}

/// [`hermite_batch`] for the rows `rows` only (errors name the row in the
/// whole batch): the binding runs a batch in chunks between signal checks.
pub fn hermite_batch_rows(
    p0: &[C],
    p5: &[C],
    d0: &[C],
    d1: &[C],
    sel: Select,
    rows: Range<usize>,
) -> PhResult<Vec<PlanarPH>> {
    let base = rows.start;
    collect_first_error_from(
        base,
        map_indexed(rows.len(), |k| {
            let i = base + k;
            hermite::hermite_select(p0[i], p5[i], d0[i], d1[i], sel)
        }),
    )
}

/// Tangent magnitudes for a batch: none (chord length), one for all, or one per row.
#[derive(Debug, Clone, Copy)]
pub enum Magnitudes<'a> {
    Chord,
    All(f64),
    PerRow(&'a [f64]),
}

impl Magnitudes<'_> {
    pub(crate) fn get(&self, i: usize) -> Option<f64> {
        match self {
            Magnitudes::Chord => None,
            Magnitudes::All(v) => Some(*v),
            Magnitudes::PerRow(v) => Some(v[i]),
        }
    }
    pub fn check_len(&self, name: &str, n: usize) -> PhResult<()> {
        match self {
            Magnitudes::PerRow(v) if v.len() != n => {
                Err(PhError::InvalidInput(format!("{name} has {} values for {n} pose pairs", v.len())))
            }
            _ => Ok(()),
        }
    }
}

/// N pose pairs joined by the good PH quintic.
pub fn poses_batch(
    starts: &[Pose],
    goals: &[Pose],
    k0: Magnitudes,
    k1: Magnitudes,
    sel: Select,
) -> PhResult<Vec<PlanarPH>> {
    let n = starts.len();
    if goals.len() != n {
        return Err(PhError::InvalidInput(format!("{n} start poses but {} goal poses", goals.len())));
    }
    k0.check_len("k0", n)?;
    k1.check_len("k1", n)?;
    poses_batch_rows(starts, goals, k0, k1, sel, 0..n)
}

/// [`poses_batch`] for the rows `rows` only (lengths checked by the caller;
/// errors name the row in the whole batch).
pub fn poses_batch_rows(
    starts: &[Pose],
    goals: &[Pose],
    k0: Magnitudes,
    k1: Magnitudes,
    sel: Select,
    rows: Range<usize>,
) -> PhResult<Vec<PlanarPH>> {
    let base = rows.start;
    collect_first_error_from(
        base,
        map_indexed(rows.len(), |k| {
            let i = base + k;
            hermite::from_poses_named(&starts[i], &goals[i], k0.get(i), k1.get(i), sel, &hermite::POSE_BATCH_NAMES)
        }),
    )
}

pub fn lengths(curves: &[PlanarPH]) -> Vec<f64> {
    map_indexed(curves.len(), |i| curves[i].length())
}

pub fn bending_energies(curves: &[PlanarPH]) -> Vec<f64> {
    map_indexed(curves.len(), |i| curves[i].bending_energy())
}

/// (max |kappa|, parameter where it is reached) per curve.
pub fn max_curvatures(curves: &[PlanarPH]) -> Vec<(f64, f64)> {
    map_indexed(curves.len(), |i| curves[i].max_curvature())
}

/// (max |dkappa/ds|, parameter where it is reached) per curve.
pub fn max_curvature_rates(curves: &[PlanarPH]) -> Vec<(f64, f64)> {
    map_indexed(curves.len(), |i| curves[i].max_curvature_rate())
}

pub fn rotation_indices(curves: &[PlanarPH]) -> Vec<f64> {
    map_indexed(curves.len(), |i| curves[i].rotation_index())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clearance;
    use crate::geometry::Shape;

    #[test]
    fn batch_equals_single_and_is_thread_count_independent() {
        let n = 10_000;
        let starts: Vec<Pose> = (0..n).map(|i| Pose::new(0.0, 0.0, i as f64 * 0.37).unwrap()).collect();
        let goals: Vec<Pose> = (0..n).map(|i| Pose::new(3.0 + (i % 7) as f64, 1.0, i as f64 * 0.11).unwrap()).collect();
        let many = poses_batch(&starts, &goals, Magnitudes::Chord, Magnitudes::Chord, Select::Rotation).unwrap();
        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let one = pool
            .install(|| poses_batch(&starts, &goals, Magnitudes::Chord, Magnitudes::Chord, Select::Rotation).unwrap());
        assert_eq!(many, one);
        let km = max_curvatures(&many);
        let k1 = pool.install(|| max_curvatures(&many));
        assert_eq!(km, k1);
        let rm = max_curvature_rates(&many);
        assert_eq!(rm, pool.install(|| max_curvature_rates(&many)));
        assert_eq!(rm[5], many[5].max_curvature_rate());
        for i in (0..n).step_by(997) {
            let c = hermite::from_poses(&starts[i], &goals[i], None, None, Select::Rotation).unwrap();
            assert_eq!(c, many[i]);
        }
    }

    #[test]
    fn clearance_batches_match_single_queries() {
        let starts: Vec<Pose> = (0..300).map(|i| Pose::new(0.0, i as f64 * 0.1, 0.2).unwrap()).collect();
        let goals: Vec<Pose> = (0..300).map(|i| Pose::new(20.0, i as f64 * 0.05, -0.3).unwrap()).collect();
        let curves = poses_batch(&starts, &goals, Magnitudes::Chord, Magnitudes::Chord, Select::Rotation).unwrap();
        let shapes = vec![
            Shape::circle(C::new(5.0, 30.0), 2.0).unwrap(),
            Shape::rectangle(C::new(10.0, 5.0), 2.0, 3.0, 0.4).unwrap(),
            Shape::circle(C::new(15.0, -5.0), 1.0).unwrap(),
        ];
        let m = clearance_matrix(&curves, &shapes, None);
        let best = min_clearance(&curves, &shapes, None);
        for (i, c) in curves.iter().enumerate() {
            let mut lo = (usize::MAX, f64::INFINITY);
            for (j, s) in shapes.iter().enumerate() {
                let single = clearance::clearance(c, s);
                assert_eq!(m[i * 3 + j], single);
                if single.distance < lo.1 {
                    lo = (j, single.distance);
                }
            }
            let (bj, bc) = best[i].unwrap();
            assert_eq!(bc.distance, lo.1);
            assert_eq!(bj, lo.0);
        }
        let cut = clearance_matrix(&curves, &shapes, Some(1.0));
        for (a, b) in cut.iter().zip(m.iter()) {
            assert!(a.distance == b.distance || (a.distance.is_infinite() && b.distance > 1.0));
        }
    }

    #[test]
    fn first_error_is_reported_with_its_row() {
        let s = [Pose::new(0.0, 0.0, 0.0).unwrap(); 3];
        let g =
            [Pose::new(1.0, 0.0, 0.0).unwrap(), Pose::new(0.0, 0.0, 0.0).unwrap(), Pose::new(0.0, 0.0, 0.0).unwrap()];
        let e = poses_batch(&s, &g, Magnitudes::Chord, Magnitudes::Chord, Select::Rotation).unwrap_err();
        assert!(format!("{e}").starts_with("row 1:"), "{e}");
    }

    #[test]
    fn sampled_points_match_single_evaluation() {
        let c = hermite::hermite_select(
            C::new(0.0, 0.0),
            C::new(4.0, 1.0),
            C::new(2.0, 3.0),
            C::new(1.0, -2.0),
            Select::Rotation,
        )
        .unwrap();
        let ts = [0.0, 0.25, 0.5, 1.0];
        let mut out = vec![0.0; 2 * 2 * ts.len()];
        sample_points(&[c, c], &ts, &mut out);
        for (j, &t) in ts.iter().enumerate() {
            let p = c.point(t);
            assert!((out[2 * j] - p.re).abs() < 1e-13 && (out[2 * j + 1] - p.im).abs() < 1e-13);
            assert_eq!(out[2 * j], out[2 * ts.len() + 2 * j]);
        }
    }
}
