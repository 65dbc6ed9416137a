//! `phfast._core.Shape3`, the 3-D obstacles behind ``phfast.obstacles3``,
//! and the certified clearance of a spatial degree-5 curve (control points
//! ``(6, 3)``, or ``(N, 6, 3)`` for the matrix) from them.

use crate::convert;
use crate::errors::{core, guarded, invalid_input, type_error, unless_interrupt};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use phfast_core::obstacles3::{self as o3, Clearance3, Curve3, Shape3, Solid};
use phfast_core::C;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// A 3-D obstacle in the core: a sphere, a vertical cylinder, a prism or a
/// yawed box, possibly rounded. Users normally build ``phfast.Sphere``,
/// ``phfast.Cylinder``, ``phfast.Prism`` or ``phfast.Box``, which hold one.
#[pyclass(name = "Shape3", module = "phfast._core", frozen)]
pub struct PyShape3(pub Shape3);

/// A finite 1-D vector of `K` reals, refused naming `name`.
fn vector<const K: usize>(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<[f64; K]> {
    let a = convert::array(obj, name)?;
    let v = a.as_array();
    if v.shape() != [K] {
        return Err(invalid_input(format!("{name} must have shape ({K},), got {:?}", v.shape())));
    }
    let mut out = [0.0; K];
    for (k, x) in v.iter().enumerate() {
        if !x.is_finite() {
            return Err(invalid_input(format!("{name}[{k}] must be finite, got {x}")));
        }
        out[k] = *x;
    }
    Ok(out)
}

/// Control points of `m` curves from an array of shape `dims` (`(6, 3)`
/// with `m = 1`, or `(N, 6, 3)`), finite and within the supported magnitude.
fn curves(obj: &Bound<'_, PyAny>, name: &str, batch: bool) -> PyResult<Vec<Curve3>> {
    let a = convert::array(obj, name)?;
    let shape = a.as_array().shape().to_vec();
    let ok = if batch { shape.len() == 3 && shape[1..] == [6, 3] } else { shape == [6, 3] };
    if !ok {
        let want = if batch { "(N, 6, 3)" } else { "(6, 3)" };
        return Err(invalid_input(format!("{name} must have shape {want}, got {shape:?}")));
    }
    let flat = convert::c_order(&a, name)?;
    let mut out = crate::limits::with_capacity(name, flat.len() / 18)?;
    for (i, c) in flat.chunks_exact(18).enumerate() {
        let cp: Curve3 = std::array::from_fn(|j| [c[3 * j], c[3 * j + 1], c[3 * j + 2]]);
        o3::check_curve(&cp).map_err(|e| {
            let m = e.to_string();
            invalid_input(if batch { format!("{name}[{i}]: {m}") } else { format!("{name}: {m}") })
        })?;
        out.push(cp);
    }
    Ok(out)
}

#[pymethods]
impl PyShape3 {
    /// A ball of ``radius`` (m) around ``center`` (x, y, z).
    #[staticmethod]
    fn sphere(center: &Bound<'_, PyAny>, radius: &Bound<'_, PyAny>) -> PyResult<Self> {
        let c = vector::<3>(center, "center")?;
        let r = convert::real(radius, "radius")?;
        core(|| Shape3::sphere(c, r)).map(PyShape3)
    }

    /// A vertical cylinder: ``radius`` (m) around ``center`` (x, y), from
    /// ``z_min`` to ``z_max`` (m).
    #[staticmethod]
    fn cylinder(
        center: &Bound<'_, PyAny>,
        radius: &Bound<'_, PyAny>,
        z_min: &Bound<'_, PyAny>,
        z_max: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let c = vector::<2>(center, "center")?;
        let (r, lo, hi) =
            (convert::real(radius, "radius")?, convert::real(z_min, "z_min")?, convert::real(z_max, "z_max")?);
        core(|| Shape3::cylinder(c, r, lo, hi)).map(PyShape3)
    }

    /// A simple polygon ``vertices`` ``(n, 2)`` (m, convex or not) extruded
    /// from ``z_min`` to ``z_max`` (m).
    #[staticmethod]
    fn prism(
        py: Python<'_>,
        vertices: &Bound<'_, PyAny>,
        z_min: &Bound<'_, PyAny>,
        z_max: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let v: Vec<C> = convert::rows::<2>(vertices, "vertices")?.into_iter().map(|[x, y]| C::new(x, y)).collect();
        let (lo, hi) = (convert::real(z_min, "z_min")?, convert::real(z_max, "z_max")?);
        py.detach(|| core(|| Shape3::prism(v, lo, hi))).map(PyShape3)
    }

    /// A box of full sizes ``size`` (sx, sy, sz; m) centred at ``center``,
    /// turned by ``yaw`` (rad, counter-clockwise from above) about the vertical.
    #[staticmethod]
    #[pyo3(name = "box", signature = (center, size, yaw = None))]
    fn cuboid(center: &Bound<'_, PyAny>, size: &Bound<'_, PyAny>, yaw: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let c = vector::<3>(center, "center")?;
        let s = vector::<3>(size, "size")?;
        let yaw = match yaw {
            Some(y) => convert::real(y, "yaw")?,
            None => 0.0,
        };
        core(|| Shape3::cuboid(c, s, yaw)).map(PyShape3)
    }

    /// The obstacle grown by ``d >= 0`` metres (a sphere's radius grows,
    /// other solids are rounded).
    fn inflated(&self, d: &Bound<'_, PyAny>) -> PyResult<Self> {
        let d = convert::real(d, "d")?;
        core(|| self.0.inflated(d)).map(PyShape3)
    }

    /// Distance (m) from a point (x, y, z) to the obstacle, 0 inside.
    fn distance_to_point(&self, point: &Bound<'_, PyAny>) -> PyResult<f64> {
        let p = vector::<3>(point, "point")?;
        core(|| {
            o3::check_curve(&[p; 6]).map_err(|_| {
                phfast_core::PhError::InvalidInput(format!("point {p:?} is beyond the supported magnitude"))
            })
        })?;
        guarded(|| self.0.distance_to_point(p))
    }

    /// Bounding box ``(xmin, ymin, zmin, xmax, ymax, zmax)`` (m), rounding included.
    #[getter]
    fn bounds(&self) -> (f64, f64, f64, f64, f64, f64) {
        let (lo, hi) = self.0.aabb();
        (lo[0], lo[1], lo[2], hi[0], hi[1], hi[2])
    }

    /// ``"sphere"``, ``"cylinder"``, ``"prism"`` or ``"box"``.
    #[getter]
    fn kind(&self) -> &'static str {
        match self.0.solid {
            Solid::Sphere { .. } => "sphere",
            Solid::Cylinder { .. } => "cylinder",
            Solid::Prism { .. } => "prism",
            Solid::Box { .. } => "box",
        }
    }

    fn __repr__(&self) -> String {
        let b = self.bounds();
        format!("Shape3(kind={:?}, bounds={b:?}, rounding={:?})", self.kind(), self.0.rounding)
    }

    /// Rounding (inflation) radius (m), 0 for a sphere.
    #[getter]
    fn rounding(&self) -> f64 {
        self.0.rounding
    }

    /// Pickles as the constructor of its kind and its arguments, then
    /// ``inflated(rounding)`` (``_rebuild``): each goes through the checks.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let me = slf.get();
        let kind = me.kind();
        let parts = match &me.0.solid {
            Solid::Sphere { center, radius } => (*center, *radius).into_pyobject(py)?.into_any(),
            Solid::Cylinder { center, radius, z_min, z_max } => {
                (*center, *radius, *z_min, *z_max).into_pyobject(py)?.into_any()
            }
            Solid::Prism { z_min, z_max, .. } => (me.vertices(py)?, *z_min, *z_max).into_pyobject(py)?.into_any(),
            // half = 0.5 size, so 2 half is the size (to the bit above 2^-1021 m; a
            // subnormal size whose half rounded does not load back: a ValueError).
            Solid::Box { center, half, yaw } => (*center, half.map(|h| 2.0 * h), *yaw).into_pyobject(py)?.into_any(),
        };
        let args =
            PyTuple::new(py, [kind.into_pyobject(py)?.into_any(), parts, me.0.rounding.into_pyobject(py)?.into_any()])?;
        Ok((slf.get_type().getattr(pyo3::intern!(py, "_rebuild"))?, args))
    }

    /// The obstacle of ``kind`` (``"sphere"``, ``"cylinder"``, ``"prism"``,
    /// ``"box"``) from the arguments ``parts`` of its constructor, grown by
    /// ``rounding`` (m; unpickling).
    #[staticmethod]
    fn _rebuild(
        py: Python<'_>,
        kind: &Bound<'_, PyAny>,
        parts: &Bound<'_, PyAny>,
        rounding: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let kind = convert::choice(kind, "kind", &["sphere", "cylinder", "prism", "box"])?;
        let parts = parts.cast::<PyTuple>().map_err(|_| type_error("parts must be a tuple"))?;
        let want = match kind.as_str() {
            "sphere" => 2,
            _ => 3 + (kind == "cylinder") as usize,
        };
        if parts.len() != want {
            return Err(invalid_input(format!("parts of a {kind} must hold {want} values, got {}", parts.len())));
        }
        let p = |k: usize| parts.get_item(k);
        let base = match kind.as_str() {
            "sphere" => Self::sphere(&p(0)?, &p(1)?)?,
            "cylinder" => Self::cylinder(&p(0)?, &p(1)?, &p(2)?, &p(3)?)?,
            "prism" => Self::prism(py, &p(0)?, &p(1)?, &p(2)?)?,
            _ => Self::cuboid(&p(0)?, &p(1)?, Some(&p(2)?))?,
        };
        let r = convert::real(rounding, "rounding")?;
        if r == 0.0 {
            return Ok(base);
        }
        if matches!(base.0.solid, Solid::Sphere { .. }) {
            return Err(invalid_input(format!("rounding of a sphere must be 0 (its radius grows), got {r}")));
        }
        base.inflated(rounding)
    }

    /// A prism's footprint vertices ``(n, 2)`` (counter-clockwise), else None.
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        match &self.0.solid {
            Solid::Prism { footprint, .. } => {
                let v = footprint.polygon.vertices();
                let flat: Vec<f64> = v.iter().flat_map(|z| [z.re, z.im]).collect();
                Ok(Some(PyArray1::from_vec(py, flat).reshape([v.len(), 2])?))
            }
            _ => Ok(None),
        }
    }
}

/// Clearance of a spatial curve from a 3-D obstacle: ``distance`` (m, 0
/// when they touch or cross), ``t`` where it is reached (a crossing's first
/// entry), ``point`` (x, y, z) the curve point there.
#[pyclass(name = "Clearance3", module = "phfast", frozen, get_all, eq)]
#[derive(PartialEq)]
pub struct PyClearance3 {
    pub distance: f64,
    pub t: f64,
    pub point: (f64, f64, f64),
    pub intersects: bool,
}

impl From<Clearance3> for PyClearance3 {
    fn from(c: Clearance3) -> Self {
        PyClearance3 {
            distance: c.distance,
            t: c.t,
            point: (c.point[0], c.point[1], c.point[2]),
            intersects: c.intersects,
        }
    }
}

#[pymethods]
impl PyClearance3 {
    /// The record from its fields (unpickling).
    #[staticmethod]
    fn _from_fields(distance: f64, t: f64, point: (f64, f64, f64), intersects: bool) -> Self {
        PyClearance3 { distance, t, point, intersects }
    }

    /// Pickles as its fields.
    #[allow(clippy::type_complexity)]
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (f64, f64, (f64, f64, f64), bool))> {
        let c = slf.get();
        Ok((slf.get_type().getattr("_from_fields")?, (c.distance, c.t, c.point, c.intersects)))
    }

    fn __repr__(&self) -> String {
        let b = if self.intersects { "True" } else { "False" };
        format!("Clearance3(distance={:?}, intersects={b}, t={:?}, point={:?})", self.distance, self.t, self.point)
    }
}

/// A `_core.Shape3`, or an object whose ``_shape`` holds one (phfast's
/// Sphere, Cylinder, Prism, Box); anything else is a TypeError naming `name`.
fn extract(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Shape3> {
    if let Ok(s) = obj.cast::<PyShape3>() {
        return Ok(s.get().0.clone());
    }
    if let Ok(inner) = obj.getattr("_shape") {
        if let Ok(s) = inner.cast::<PyShape3>() {
            return Ok(s.get().0.clone());
        }
    }
    Err(type_error(format!(
        "{name} must be a phfast.Sphere, phfast.Cylinder, phfast.Prism or phfast.Box, got {}",
        obj.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into())
    )))
}

fn extract_list(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<Shape3>> {
    let it = obj
        .try_iter()
        .map_err(|e| unless_interrupt(e, || type_error(format!("{name} must be a sequence of 3-D obstacles"))))?;
    it.enumerate().map(|(i, o)| extract(&o?, &format!("{name}[{i}]"))).collect()
}

/// Certified clearance (m) of the curve with ``control_points`` ``(6, 3)``
/// from ``shape``: the distance of the curve point reported, at most 1e-9 x
/// the scene scale above the true minimum; for a crossing, distance 0 at
/// the first entry.
#[pyfunction]
pub fn clearance3(
    py: Python<'_>,
    control_points: &Bound<'_, PyAny>,
    shape: &Bound<'_, PyAny>,
) -> PyResult<PyClearance3> {
    let cp = curves(control_points, "control_points", false)?[0];
    let s = extract(shape, "shape")?;
    py.detach(|| guarded(|| o3::clearance3(&cp, &s))).map(PyClearance3::from)
}

/// A cheap certified lower bound (m) on :func:`clearance3`: the distance
/// from the control points' convex hull to ``shape``.
#[pyfunction]
pub fn clearance3_lower_bound(control_points: &Bound<'_, PyAny>, shape: &Bound<'_, PyAny>) -> PyResult<f64> {
    let cp = curves(control_points, "control_points", false)?[0];
    let s = extract(shape, "shape")?;
    guarded(|| o3::clearance3_lower_bound(&cp, &s))
}

/// Clearance (m) of every curve (``control_points`` ``(N, 6, 3)``) from
/// every obstacle: an ``(N, K)`` float64 array, each entry
/// :func:`clearance3`'s distance bit for bit. With ``cutoff`` (m), pairs
/// whose bounding boxes are farther apart than it are skipped: ``inf``.
#[pyfunction]
#[pyo3(signature = (control_points, shapes, cutoff = None))]
pub fn clearance3_matrix<'py>(
    py: Python<'py>,
    control_points: &Bound<'py, PyAny>,
    shapes: &Bound<'py, PyAny>,
    cutoff: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let cutoff = crate::queries::cutoff_arg(cutoff)?;
    let cs = curves(control_points, "control_points", true)?;
    let ss = extract_list(shapes, "shapes")?;
    let (n, k) = (cs.len(), ss.len());
    crate::limits::check_output("control_points", &[n, k], 8)?;
    let d: Vec<f64> =
        py.detach(|| guarded(|| o3::clearance3_matrix(&cs, &ss, cutoff).iter().map(|c| c.distance).collect()))?;
    PyArray1::from_vec(py, d).reshape([n, k])
}

/// For every curve (``control_points`` ``(N, 6, 3)``, m), whether its
/// clearance from every shape is ``> 0`` and ``>= threshold`` (m, finite):
/// an ``(N,)`` bool array, the answer :func:`clearance3`'s distance gives
/// (the boxes first, then a branch and bound that stops as soon as its
/// certified bounds settle it; the exact search only within the tolerance
/// of ``threshold``). The GIL is released.
#[pyfunction]
pub fn clearance3_at_least<'py>(
    py: Python<'py>,
    control_points: &Bound<'py, PyAny>,
    shapes: &Bound<'py, PyAny>,
    threshold: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<bool>>> {
    let cs = curves(control_points, "control_points", true)?;
    let ss = extract_list(shapes, "shapes")?;
    let t = convert::real(threshold, "threshold")?;
    let ok = py.detach(|| guarded(|| o3::clearance3_at_least_batch(&cs, &ss, t)))?;
    Ok(PyArray1::from_vec(py, ok))
}
