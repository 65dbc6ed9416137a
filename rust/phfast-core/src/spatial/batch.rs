//! Batches of spatial PH quintics between pose pairs: the curves and their
//! exact length, max |kappa| and max |tau| in one pass; rayon above
//! [`crate::batch::PARALLEL_THRESHOLD`], every row computed independently
//! (bitwise the same whatever the thread count).

use super::curve::SpatialPH;
use super::hermite3::{from_poses3, Angles, Pose3};
use super::metrics::Shape;
use crate::batch::map_indexed_with;
use crate::error::{PhError, PhResult};

/// One row's results.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialRow {
    pub curve: SpatialPH,
    /// The free angles used (rad).
    pub angles: (f64, f64),
    /// Exact arc length (m).
    pub length: f64,
    /// Exact max |kappa| (1/m).
    pub max_curvature: f64,
    /// Exact max |tau| (1/m).
    pub max_torsion: f64,
}

fn pose(r: &[f64; 5], what: &str, i: usize) -> PhResult<Pose3> {
    Pose3::new(r[0], r[1], r[2], r[3], r[4])
        .map_err(|PhError::InvalidInput(m)| PhError::InvalidInput(format!("{what}[{i}]: {m}")))
}

/// One row: the curve between `starts[i]` and `goals[i]` (rows x, y, z,
/// heading, pitch in m and rad) and its metrics.
pub fn spatial_row(
    s: &[f64; 5],
    g: &[f64; 5],
    k0: Option<f64>,
    k1: Option<f64>,
    rule: Angles,
    i: usize,
) -> PhResult<SpatialRow> {
    let (a, b) = (pose(s, "starts", i)?, pose(g, "goals", i)?);
    let (curve, angles) = from_poses3(&a, &b, k0, k1, rule)
        .map_err(|PhError::InvalidInput(m)| PhError::InvalidInput(format!("row {i}: {m}")))?;
    Ok(row_of(curve, angles))
}

/// The row of a curve built with the free `angles` (rad): its exact
/// metrics, the same bits as [`spatial_row`] gives for it (unpickling a
/// batch recomputes its rows with this).
pub fn row_of(curve: SpatialPH, angles: (f64, f64)) -> SpatialRow {
    let shape = Shape::new(&curve);
    SpatialRow {
        curve,
        angles,
        length: curve.length(),
        max_curvature: shape.max_curvature().0,
        max_torsion: shape.max_torsion().0,
    }
}

/// All rows (`starts.len() == goals.len()` required); the first failing
/// row's error.
pub fn spatial_poses_batch(
    starts: &[[f64; 5]],
    goals: &[[f64; 5]],
    k0: Option<f64>,
    k1: Option<f64>,
    rule: Angles,
) -> PhResult<Vec<SpatialRow>> {
    if starts.len() != goals.len() {
        return Err(PhError::InvalidInput(format!(
            "starts and goals must have the same number of rows, got {} and {}",
            starts.len(),
            goals.len()
        )));
    }
    spatial_poses_batch_rows(starts, goals, k0, k1, rule, 0..starts.len())
}

/// The rows `range` of [`spatial_poses_batch`] (errors name the absolute
/// row), for callers that work in chunks.
pub fn spatial_poses_batch_rows(
    starts: &[[f64; 5]],
    goals: &[[f64; 5]],
    k0: Option<f64>,
    k1: Option<f64>,
    rule: Angles,
    range: std::ops::Range<usize>,
) -> PhResult<Vec<SpatialRow>> {
    // Each row is heavy (an angle search): parallel from 64 rows on.
    let threshold = if matches!(rule, Angles::Energy) { 64 } else { crate::batch::PARALLEL_THRESHOLD };
    let base = range.start;
    let rows = map_indexed_with(range.len(), threshold, 8, |j| {
        let i = base + j;
        spatial_row(&starts[i], &goals[i], k0, k1, rule, i)
    });
    rows.into_iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batch_rows_equal_single_calls_bitwise_on_any_thread_count() {
        let mut starts = Vec::new();
        let mut goals = Vec::new();
        for i in 0..80 {
            let f = i as f64;
            starts.push([f, 0.5 * f, 0.1 * f, 0.03 * f, 0.2 * (f * 0.7).sin()]);
            goals.push([f + 20.0, f - 3.0, 5.0 - 0.05 * f, 1.0 + 0.02 * f, -0.3 * (f * 0.3).cos()]);
        }
        let par = spatial_poses_batch(&starts, &goals, None, None, Angles::Energy).unwrap();
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let seq = one.install(|| spatial_poses_batch(&starts, &goals, None, None, Angles::Energy).unwrap());
        assert_eq!(par, seq);
        for i in [0, 41, 79] {
            let r = spatial_row(&starts[i], &goals[i], None, None, Angles::Energy, i).unwrap();
            assert_eq!(r, par[i]);
        }
        // The default rule, above the parallel threshold.
        let (mut s2, mut g2) = (Vec::new(), Vec::new());
        for i in 0..(2 * crate::batch::PARALLEL_THRESHOLD + 7) {
            let f = i as f64;
            s2.push([f.sin() * 30.0, 0.3 * f, 0.05 * f, 0.37 * f, 0.8 * (f * 0.7).sin()]);
            g2.push([20.0 + f.cos(), f - 3.0, (0.1 * f).sin() * 9.0, 1.0 + 0.13 * f, -0.6 * (f * 0.3).cos()]);
        }
        let par = spatial_poses_batch(&s2, &g2, None, None, Angles::Cubic).unwrap();
        let seq = one.install(|| spatial_poses_batch(&s2, &g2, None, None, Angles::Cubic).unwrap());
        assert_eq!(par, seq);
        let bad = spatial_poses_batch(&starts[..2], &goals[..1], None, None, Angles::Equal);
        assert!(bad.is_err());
        let mut g2 = goals.clone();
        g2[3][4] = 2.0;
        let e = spatial_poses_batch(&starts, &g2, None, None, Angles::Equal).unwrap_err();
        assert!(format!("{e}").contains("goals[3]") && format!("{e}").contains("pitch"), "{e}");
    }
}
