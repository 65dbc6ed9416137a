//! `phfast.Pose`: a frozen planar pose (metres, radians).

use crate::convert;
use crate::errors::invalid_input;
use phfast_core::Pose;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use std::hash::{Hash, Hasher};

/// A planar pose: position ``(x, y)`` in metres and heading in radians,
/// normalised to ``[0, 2*pi)`` (so ``-pi`` and ``pi`` are the same pose).
#[pyclass(name = "Pose", module = "phfast", frozen)]
#[derive(Clone, Copy)]
pub struct PyPose(pub Pose);

#[pymethods]
impl PyPose {
    #[new]
    fn new(x: &Bound<'_, PyAny>, y: &Bound<'_, PyAny>, heading: &Bound<'_, PyAny>) -> PyResult<Self> {
        let (x, y, h) = (convert::real(x, "x")?, convert::real(y, "y")?, convert::real(heading, "heading")?);
        Pose::new(x, y, h).map(PyPose).map_err(|e| invalid_input(e.to_string()))
    }

    /// Pose from a heading in degrees.
    #[staticmethod]
    fn from_degrees(x: &Bound<'_, PyAny>, y: &Bound<'_, PyAny>, heading_deg: &Bound<'_, PyAny>) -> PyResult<Self> {
        let (x, y, d) = (convert::real(x, "x")?, convert::real(y, "y")?, convert::real(heading_deg, "heading_deg")?);
        Pose::new(x, y, d.to_radians()).map(PyPose).map_err(|e| invalid_input(e.to_string()))
    }

    /// x coordinate (m).
    #[getter]
    fn x(&self) -> f64 {
        self.0.x
    }
    /// y coordinate (m).
    #[getter]
    fn y(&self) -> f64 {
        self.0.y
    }
    /// Heading (radians, in [0, 2*pi)).
    #[getter]
    fn heading(&self) -> f64 {
        self.0.heading
    }
    /// Heading (degrees, in [0, 360)).
    #[getter]
    fn heading_degrees(&self) -> f64 {
        self.0.heading.to_degrees()
    }
    /// ``(x, y)`` (m).
    #[getter]
    fn position(&self) -> (f64, f64) {
        (self.0.x, self.0.y)
    }
    /// Unit vector of the heading.
    #[getter]
    fn direction(&self) -> (f64, f64) {
        let d = self.0.direction();
        (d.re, d.im)
    }

    /// Distance between the positions of two poses (m).
    fn distance_to(&self, other: &Bound<'_, PyAny>) -> PyResult<f64> {
        let o = convert::pose(other, "other")?;
        Ok((o.position() - self.0.position()).norm())
    }

    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        PyTuple::new(py, [self.0.x, self.0.y, self.0.heading])?.try_iter().map(|i| i.into_any())
    }
    fn __len__(&self) -> usize {
        3
    }
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<PyPose>().map(|o| o.get().0 == self.0).unwrap_or(false)
    }
    fn __hash__(&self) -> u64 {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        for v in [self.0.x, self.0.y, self.0.heading] {
            // +0.0 and -0.0 compare equal, so hash them alike.
            (if v == 0.0 { 0.0f64 } else { v }).to_bits().hash(&mut h);
        }
        h.finish()
    }
    fn __repr__(&self) -> String {
        format!("Pose(x={:?}, y={:?}, heading={:?})", self.0.x, self.0.y, self.0.heading)
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (f64, f64, f64))> {
        let p = slf.get().0;
        Ok((slf.get_type().into_any(), (p.x, p.y, p.heading)))
    }
}
