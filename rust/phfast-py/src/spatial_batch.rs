//! `phfast.spatial_poses_batch` / `SpatialQuinticBatch` and
//! `phfast.SpatialPHPath` (G1 chains of spatial quintics).

use crate::convert;
use crate::errors::{core, guarded, invalid_input, type_error};
use crate::spatial::{pose_at, PySpatialQuintic};
use crate::spatial_args::{self as args, block_out, scalar_out};
use numpy::PyArray1;
use phfast_core::batch::{map_indexed_with, PARALLEL_THRESHOLD};
use phfast_core::spatial::batch::{row_of, spatial_poses_batch_rows as core_rows, SpatialRow};
use phfast_core::spatial::Angles;
use phfast_core::spatial::{from_poses3, Quat, Shape, SpatialPH};
use pyo3::prelude::*;
use pyo3::types::PyList;

/// Spatial PH quintics between pose pairs, with their exact length (m),
/// max |curvature| (1/m) and max |torsion| (1/m) as arrays; ``batch[i]``
/// is the i-th curve (bitwise the curve ``SpatialPHQuintic.from_poses``
/// gives for that row).
#[pyclass(name = "SpatialQuinticBatch", module = "phfast", frozen)]
pub struct PySpatialBatch {
    rows: Vec<SpatialRow>,
}

impl PySpatialBatch {
    fn column<'py>(&self, py: Python<'py>, f: impl Fn(&SpatialRow) -> f64) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.rows.iter().map(f).collect())
    }
}

#[pymethods]
impl PySpatialBatch {
    /// Exact arc lengths (m), shape (N,).
    #[getter]
    fn length<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |r| r.length)
    }
    /// Exact max |curvature| (1/m), shape (N,).
    #[getter]
    fn max_curvature<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |r| r.max_curvature)
    }
    /// Exact max |torsion| (1/m), shape (N,).
    #[getter]
    fn max_torsion<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |r| r.max_torsion)
    }
    /// The free angles ``(phi0, phi2)`` (rad) per row, shape (N, 2).
    #[getter]
    fn angles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = self.rows.iter().flat_map(|r| [r.angles.0, r.angles.1]).collect();
        block_out(py, v, Some(vec![self.rows.len()]), &[2])
    }
    /// Control points, shape (N, 6, 3) (m).
    #[getter]
    fn control_points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = self.rows.iter().flat_map(|r| r.curve.control_points().into_iter().flatten()).collect();
        block_out(py, v, Some(vec![self.rows.len()]), &[6, 3])
    }
    fn __len__(&self) -> usize {
        self.rows.len()
    }
    fn __repr__(&self) -> String {
        let lengths: Vec<f64> = self.rows.iter().take(6).map(|r| r.length).collect();
        let more = if self.rows.len() > 6 { ", ..." } else { "" };
        format!("SpatialQuinticBatch(n={}, length={lengths:?}{more})", self.rows.len())
    }
    /// Exact equality of every row (curves, angles and metrics).
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<PySpatialBatch>().map(|o| o.get().rows == self.rows).unwrap_or(false)
    }
    fn __getitem__(&self, i: &Bound<'_, PyAny>) -> PyResult<PySpatialQuintic> {
        let i = convert::index(i, "index", self.rows.len())?;
        let r = &self.rows[i];
        Ok(PySpatialQuintic::wrap(r.curve, Some(r.angles)))
    }

    /// The batch of the curves with start points ``p0`` ``(N, 3)`` (m),
    /// generators ``a`` ``(N, 3, 4)`` (rows ``(w, x, y, z)``) and free
    /// angles ``angles`` ``(N, 2)`` (rad), each row checked as
    /// ``SpatialPHQuintic(p0[i], a[i])``; the metrics are recomputed, to
    /// the bits ``spatial_poses_batch`` gives (what a pickle holds).
    #[staticmethod]
    fn _from_curves(
        py: Python<'_>,
        p0: &Bound<'_, PyAny>,
        a: &Bound<'_, PyAny>,
        angles: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let starts = convert::rows::<3>(p0, "p0")?;
        let angles = convert::rows::<2>(angles, "angles")?;
        let arr = convert::array(a, "a")?;
        let shape = arr.as_array().shape().to_vec();
        if shape.len() != 3 || shape[1..] != [3, 4] {
            return Err(invalid_input(format!("a must have shape (N, 3, 4) (rows w, x, y, z), got {shape:?}")));
        }
        let n = starts.len();
        if shape[0] != n || angles.len() != n {
            return Err(invalid_input(format!(
                "p0, a and angles must have the same number of rows, got {n}, {} and {}",
                shape[0],
                angles.len()
            )));
        }
        let flat = convert::c_order(&arr, "a")?;
        let mut curves = crate::limits::with_capacity::<SpatialPH>("a", n)?;
        for (i, g) in flat.chunks_exact(12).enumerate() {
            if let Some((j, x)) = g.iter().enumerate().find(|(_, x)| !x.is_finite()) {
                return Err(invalid_input(format!("a[{i}, {}, {}] must be finite, got {x}", j / 4, j % 4)));
            }
            let q = [0, 1, 2].map(|k| Quat::new(g[4 * k], g[4 * k + 1], g[4 * k + 2], g[4 * k + 3]));
            let c = SpatialPH::new(starts[i], q).map_err(|phfast_core::PhError::InvalidInput(m)| {
                invalid_input(format!("row {i} (p0[{i}], a[{i}]): {m}"))
            })?;
            curves.push(c);
        }
        let rows = py.detach(|| {
            guarded(|| map_indexed_with(n, PARALLEL_THRESHOLD, 8, |i| row_of(curves[i], (angles[i][0], angles[i][1]))))
        })?;
        Ok(PySpatialBatch { rows })
    }

    /// Pickles as ``_from_curves(p0, a, angles)``: the curves and their
    /// free angles to the bit (the metrics are recomputed, to the same bits).
    #[allow(clippy::type_complexity)]
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>))> {
        let py = slf.py();
        let rows = &slf.get().rows;
        let n = rows.len();
        let p0 = block_out(py, rows.iter().flat_map(|r| r.curve.p0).collect(), Some(vec![n]), &[3])?;
        let a = block_out(
            py,
            rows.iter().flat_map(|r| r.curve.a.iter().flat_map(|q| [q.w, q.x, q.y, q.z]).collect::<Vec<_>>()).collect(),
            Some(vec![n]),
            &[3, 4],
        )?;
        let angles = block_out(py, rows.iter().flat_map(|r| [r.angles.0, r.angles.1]).collect(), Some(vec![n]), &[2])?;
        Ok((slf.get_type().getattr(pyo3::intern!(py, "_from_curves"))?, (p0, a, angles)))
    }
}

/// Curves between ``starts[i]`` and ``goals[i]`` (arrays (N, 5): x, y, z,
/// heading, pitch; m and rad), tangent magnitudes ``k0``, ``k1`` (m per
/// unit t, default the chord) and the free-angle rule ``angles`` (as in
/// ``SpatialPHQuintic.from_poses``). Parallel, without the GIL, in chunks
/// (Ctrl-C between them).
#[pyfunction]
#[pyo3(signature = (starts, goals, k0 = None, k1 = None, angles = None))]
pub fn spatial_poses_batch(
    py: Python<'_>,
    starts: &Bound<'_, PyAny>,
    goals: &Bound<'_, PyAny>,
    k0: Option<&Bound<'_, PyAny>>,
    k1: Option<&Bound<'_, PyAny>>,
    angles: Option<&Bound<'_, PyAny>>,
) -> PyResult<PySpatialBatch> {
    let s = convert::rows::<5>(starts, "starts")?;
    let g = convert::rows::<5>(goals, "goals")?;
    let (k0, k1) = (convert::opt_positive(k0, "k0")?, convert::opt_positive(k1, "k1")?);
    let rule = args::angles(angles)?;
    if s.len() != g.len() {
        return Err(invalid_input(format!(
            "starts and goals must have the same number of rows, got {} and {}",
            s.len(),
            g.len()
        )));
    }
    // Without the GIL in chunks (Ctrl-C between them): an energy search
    // costs about a millisecond per row.
    let chunk = if matches!(rule, Angles::Energy) { 256 } else { crate::limits::CHUNK_ITEMS };
    let rows = crate::limits::interruptible(py, "starts", s.len(), chunk, |r| core_rows(&s, &g, k0, k1, rule, r))?;
    Ok(PySpatialBatch { rows })
}

/// A chain of spatial PH quintics (``segments``, each ending where the
/// next starts), queried by arc length ``s`` (m) along the whole chain.
#[pyclass(name = "SpatialPHPath", module = "phfast", frozen)]
pub struct PySpatialPath {
    segs: Vec<SpatialPH>,
    /// Cumulative lengths: `cum[k]` is where segment k starts (m).
    cum: Vec<f64>,
    maxima: [f64; 2],
}

fn build(segs: Vec<SpatialPH>) -> PyResult<PySpatialPath> {
    if segs.is_empty() {
        return Err(invalid_input("segments must hold at least one curve"));
    }
    for k in 1..segs.len() {
        let (a, b) = (segs[k - 1].end_point(), segs[k].p0);
        let scale = segs[k - 1].length().max(segs[k].length());
        let gap = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
        if !(gap <= 1e-9 * scale) {
            return Err(invalid_input(format!(
                "segments[{k}] does not start where segments[{}] ends (gap {gap:e} m)",
                k - 1
            )));
        }
    }
    let mut cum = vec![0.0];
    for c in &segs {
        cum.push(cum.last().unwrap() + c.length());
    }
    let maxima = guarded(|| {
        segs.iter().fold([0.0f64, 0.0f64], |m, c| {
            let s = Shape::new(c);
            [m[0].max(s.max_curvature().0), m[1].max(s.max_torsion().0)]
        })
    })?;
    Ok(PySpatialPath { segs, cum, maxima })
}

impl PySpatialPath {
    /// Segment and parameter at arc length `s` (clamped to the path).
    fn locate(&self, s: f64) -> (usize, f64) {
        let n = self.segs.len();
        let k = self.cum[1..n].partition_point(|&c| c <= s);
        (k, self.segs[k].param_at_length(s - self.cum[k]))
    }
}

#[pymethods]
impl PySpatialPath {
    /// A path of ``segments`` (``SpatialPHQuintic``), consecutive ones joined.
    #[new]
    fn new(segments: &Bound<'_, PyAny>) -> PyResult<Self> {
        let items: Vec<Bound<'_, PyAny>> = segments
            .try_iter()
            .map_err(|_| type_error("segments must be a sequence of SpatialPHQuintic"))?
            .collect::<PyResult<_>>()?;
        let mut segs = Vec::with_capacity(items.len());
        for (k, it) in items.iter().enumerate() {
            let c = it
                .cast::<PySpatialQuintic>()
                .map_err(|_| type_error(format!("segments[{k}] must be a SpatialPHQuintic")))?;
            segs.push(c.get().curve);
        }
        build(segs)
    }

    /// The G1 chain through ``poses`` (at least two; ``Pose3`` or 5-tuples):
    /// segment k from ``poses[k]`` to ``poses[k+1]``, tangent magnitudes the
    /// chord lengths, free angles by ``angles`` (default ``"energy"``).
    /// Consecutive segments share the pose: position and unit tangent.
    #[staticmethod]
    #[pyo3(signature = (poses, angles = None))]
    fn through_poses(py: Python<'_>, poses: &Bound<'_, PyAny>, angles: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let items: Vec<Bound<'_, PyAny>> =
            poses.try_iter().map_err(|_| type_error("poses must be a sequence of poses"))?.collect::<PyResult<_>>()?;
        if items.len() < 2 {
            return Err(invalid_input(format!("poses must hold at least two poses, got {}", items.len())));
        }
        let ps = items
            .iter()
            .enumerate()
            .map(|(k, p)| args::pose3(p, &format!("poses[{k}]")))
            .collect::<PyResult<Vec<_>>>()?;
        let rule = args::angles(angles)?;
        let segs = py.detach(|| {
            core(|| {
                (0..ps.len() - 1)
                    .map(|k| {
                        from_poses3(&ps[k], &ps[k + 1], None, None, rule).map(|r| r.0).map_err(
                            |phfast_core::PhError::InvalidInput(m)| {
                                phfast_core::PhError::InvalidInput(format!("poses[{k}] -> poses[{}]: {m}", k + 1))
                            },
                        )
                    })
                    .collect::<Result<Vec<_>, _>>()
            })
        })?;
        build(segs)
    }

    /// The segments, as ``SpatialPHQuintic``.
    #[getter]
    fn segments<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let objs: Vec<Py<PySpatialQuintic>> =
            self.segs.iter().map(|c| Py::new(py, PySpatialQuintic::wrap(*c, None))).collect::<PyResult<_>>()?;
        PyList::new(py, objs)
    }
    fn __len__(&self) -> usize {
        self.segs.len()
    }
    fn __repr__(&self) -> String {
        let lengths: Vec<f64> = self.segs.iter().take(6).map(|c| c.length()).collect();
        let more = if self.segs.len() > 6 { ", ..." } else { "" };
        format!("SpatialPHPath(segments={}, lengths={lengths:?}{more})", self.segs.len())
    }
    /// Exact equality of the segments.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<PySpatialPath>().map(|o| o.get().segs == self.segs).unwrap_or(false)
    }
    /// Pickles as its segments (``SpatialPHPath(segments)``: the joins are
    /// checked again, the maxima recomputed to the same bits).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyList>,))> {
        let segs = slf.get().segments(slf.py())?;
        Ok((slf.get_type().into_any(), (segs,)))
    }
    /// Total arc length (m).
    #[getter]
    fn length(&self) -> f64 {
        *self.cum.last().unwrap()
    }
    /// Exact max |curvature| over the segments (1/m).
    #[getter]
    fn max_curvature(&self) -> f64 {
        self.maxima[0]
    }
    /// Exact max |torsion| over the segments (1/m).
    #[getter]
    fn max_torsion(&self) -> f64 {
        self.maxima[1]
    }
    /// The point at arc length ``s`` (m) along the path: (3,) or ``s.shape + (3,)``.
    fn point_at_length<'py>(&self, s: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (ss, shape) = args::lengths(s, self.length(), 3)?;
        let v = guarded(|| {
            ss.iter()
                .flat_map(|&s| {
                    let (k, t) = self.locate(s);
                    self.segs[k].point(t)
                })
                .collect()
        })?;
        block_out(s.py(), v, shape, &[3])
    }
    /// Curvature (1/m) at arc length ``s`` (m).
    fn curvature_at_length<'py>(&self, s: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (ss, shape) = args::lengths(s, self.length(), 1)?;
        let v = guarded(|| {
            ss.iter()
                .map(|&s| {
                    let (k, t) = self.locate(s);
                    Shape::new(&self.segs[k]).curvature(t)
                })
                .collect()
        })?;
        scalar_out(s.py(), v, shape)
    }
    /// The pose at the start of the path.
    #[getter]
    fn start(&self) -> crate::spatial::PyPose3 {
        pose_at(&self.segs[0], 0.0)
    }
    /// The pose at the end of the path.
    #[getter]
    fn end(&self) -> crate::spatial::PyPose3 {
        pose_at(self.segs.last().unwrap(), 1.0)
    }
}
