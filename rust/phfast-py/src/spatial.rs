//! `phfast.Pose3` and `phfast.SpatialPHQuintic`: spatial PH quintics with
//! exact metrics (the core's `spatial` module).

use crate::convert;
use crate::errors::{core, guarded, invalid_input};
use crate::spatial_args::{self as args, block_out, scalar_out};
use numpy::{PyArray1, PyArrayMethods};
use phfast_core::spatial::frames::{frame, FrameKind};
use phfast_core::spatial::{from_poses3, hermite3, Pose3, Shape, SpatialPH};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use std::hash::{Hash, Hasher};
use std::sync::OnceLock;

/// A spatial pose: position ``(x, y, z)`` (m), heading (rad, from +x towards
/// +y, normalised to ``[0, 2*pi)``) and pitch (climb angle, rad, strictly
/// inside ``(-pi/2, pi/2)``).
#[pyclass(name = "Pose3", module = "phfast", frozen)]
#[derive(Clone, Copy)]
pub struct PyPose3(pub Pose3);

#[pymethods]
impl PyPose3 {
    #[new]
    fn new(
        x: &Bound<'_, PyAny>,
        y: &Bound<'_, PyAny>,
        z: &Bound<'_, PyAny>,
        heading: &Bound<'_, PyAny>,
        pitch: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let (x, y, z) = (convert::real(x, "x")?, convert::real(y, "y")?, convert::real(z, "z")?);
        let (h, p) = (convert::real(heading, "heading")?, convert::real(pitch, "pitch")?);
        core(|| Pose3::new(x, y, z, h, p)).map(PyPose3)
    }

    /// Pose from heading and pitch in degrees.
    #[staticmethod]
    fn from_degrees(
        x: &Bound<'_, PyAny>,
        y: &Bound<'_, PyAny>,
        z: &Bound<'_, PyAny>,
        heading_deg: &Bound<'_, PyAny>,
        pitch_deg: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let (x, y, z) = (convert::real(x, "x")?, convert::real(y, "y")?, convert::real(z, "z")?);
        let (h, p) = (convert::real(heading_deg, "heading_deg")?, convert::real(pitch_deg, "pitch_deg")?);
        if !(p.abs() < 90.0) {
            return Err(invalid_input(format!(
                "pitch_deg must be in (-90, 90) (vertical flight has no heading), got {p:?}"
            )));
        }
        core(|| Pose3::new(x, y, z, h.to_radians(), p.to_radians()))
            .map(PyPose3)
            .map_err(|e| invalid_input(format!("pitch_deg / heading_deg: {e}")))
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
    /// z coordinate (m, up).
    #[getter]
    fn z(&self) -> f64 {
        self.0.z
    }
    /// Heading (rad, in [0, 2*pi)).
    #[getter]
    fn heading(&self) -> f64 {
        self.0.heading
    }
    /// Pitch (climb angle, rad, in (-pi/2, pi/2)).
    #[getter]
    fn pitch(&self) -> f64 {
        self.0.pitch
    }
    /// ``(x, y, z)`` (m).
    #[getter]
    fn position(&self) -> (f64, f64, f64) {
        (self.0.x, self.0.y, self.0.z)
    }
    /// Unit direction ``(cos p cos h, cos p sin h, sin p)``.
    #[getter]
    fn direction(&self) -> (f64, f64, f64) {
        let d = self.0.direction();
        (d[0], d[1], d[2])
    }
    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let p = self.0;
        PyTuple::new(py, [p.x, p.y, p.z, p.heading, p.pitch])?.try_iter().map(|i| i.into_any())
    }
    fn __len__(&self) -> usize {
        5
    }
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<PyPose3>().map(|o| o.get().0 == self.0).unwrap_or(false)
    }
    fn __hash__(&self) -> u64 {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        let p = self.0;
        for v in [p.x, p.y, p.z, p.heading, p.pitch] {
            (if v == 0.0 { 0.0f64 } else { v }).to_bits().hash(&mut h);
        }
        h.finish()
    }
    fn __repr__(&self) -> String {
        let p = self.0;
        format!("Pose3(x={:?}, y={:?}, z={:?}, heading={:?}, pitch={:?})", p.x, p.y, p.z, p.heading, p.pitch)
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (f64, f64, f64, f64, f64))> {
        let p = slf.get().0;
        Ok((slf.get_type().into_any(), (p.x, p.y, p.z, p.heading, p.pitch)))
    }
}

/// Indices of the cached metrics (see `PySpatialQuintic::metric`).
const MAX_CURVATURE: usize = 0;
const MAX_TORSION: usize = 1;
const MAX_CLIMB: usize = 2;
const ENERGY: usize = 3;

/// The pose of a curve at parameter `t`: its point and tangent direction.
pub fn pose_at(c: &SpatialPH, t: f64) -> PyPose3 {
    let p = c.point(t);
    let d = c.tangent(t);
    let heading = phfast_core::hermite::normalize_angle(d[1].atan2(d[0]));
    let pitch =
        d[2].clamp(-1.0, 1.0).asin().clamp(-std::f64::consts::FRAC_PI_2 + 1e-12, std::f64::consts::FRAC_PI_2 - 1e-12);
    PyPose3(Pose3 { x: p[0], y: p[1], z: p[2], heading, pitch })
}

/// A spatial Pythagorean-hodograph quintic ``r(t)``, ``t`` in ``[0, 1]``:
/// ``r'(t) = A(t) i A*(t)`` with the quaternion quadratic generator
/// ``A(t)`` (Bernstein coefficients ``a``, rows ``(w, x, y, z)``), start
/// point ``p0``. Lengths in m, curvature and torsion in 1/m, bending energy
/// in 1/m, angles in rad. Metrics are exact (closed form or polynomial
/// roots; the energy by Gauss-Kronrod to 1e-13) and cached. ``curve(s)`` is
/// ``point_at_length(s)``. Pickles exactly; ``==`` compares ``p0`` and
/// ``a`` exactly.
#[pyclass(name = "SpatialPHQuintic", module = "phfast", frozen)]
pub struct PySpatialQuintic {
    pub curve: SpatialPH,
    /// The free angles `(phi0, phi2)` (rad) when built by interpolation.
    pub angles: Option<(f64, f64)>,
    shape: OnceLock<Shape>,
    cache: [OnceLock<f64>; 4],
}

impl PySpatialQuintic {
    pub fn wrap(curve: SpatialPH, angles: Option<(f64, f64)>) -> Self {
        PySpatialQuintic { curve, angles, shape: OnceLock::new(), cache: Default::default() }
    }
    fn shape(&self) -> PyResult<&Shape> {
        if let Some(s) = self.shape.get() {
            return Ok(s);
        }
        let s = guarded(|| Shape::new(&self.curve))?;
        Ok(self.shape.get_or_init(|| s))
    }
    /// Metric `k` of [`METRICS`], computed on first use and cached: each
    /// one alone, so asking for the curvature does not pay for the energy's
    /// quadrature.
    fn metric(&self, k: usize) -> PyResult<f64> {
        if let Some(v) = self.cache[k].get() {
            return Ok(*v);
        }
        let s = self.shape()?;
        let v = guarded(|| match k {
            MAX_CURVATURE => s.max_curvature().0,
            MAX_TORSION => s.max_torsion().0,
            MAX_CLIMB => s.max_climb_angle().0,
            _ => s.bending_energy_with_error(phfast_core::spatial::metrics::ENERGY_REL_TOL).0,
        })?;
        Ok(*self.cache[k].get_or_init(|| v))
    }
    fn map_t<'py>(&self, t: &Bound<'py, PyAny>, f: impl Fn(&Shape, f64) -> f64) -> PyResult<Bound<'py, PyAny>> {
        let (ts, shape) = args::params(t, 1)?;
        let s = self.shape()?;
        let v = guarded(|| ts.iter().map(|&t| f(s, t)).collect())?;
        scalar_out(t.py(), v, shape)
    }
}

#[pymethods]
impl PySpatialQuintic {
    /// The curve of start point ``p0`` (m) and generator coefficients ``a``
    /// (shape (3, 4), rows ``(w, x, y, z)``).
    #[new]
    fn new(p0: &Bound<'_, PyAny>, a: &Bound<'_, PyAny>) -> PyResult<Self> {
        let p0 = args::vec3(p0, "p0")?;
        let a = args::quats(a, "a")?;
        core(|| SpatialPH::new(p0, a)).map(|c| PySpatialQuintic::wrap(c, None))
    }

    /// The curve of ``p0`` and ``a`` (as the constructor, checked the same
    /// way) built with the free ``angles`` ``(phi0, phi2)`` (rad) or None:
    /// what a pickle holds.
    #[staticmethod]
    #[pyo3(signature = (p0, a, angles = None))]
    fn _from_parts(p0: &Bound<'_, PyAny>, a: &Bound<'_, PyAny>, angles: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let angles = match angles {
            Some(x) => args::free_angles(x, "angles")?,
            None => None,
        };
        let p0 = args::vec3(p0, "p0")?;
        let a = args::quats(a, "a")?;
        core(|| SpatialPH::new(p0, a)).map(|c| PySpatialQuintic::wrap(c, angles))
    }

    /// The interpolant from pose ``start`` to pose ``goal`` (``Pose3`` or
    /// ``(x, y, z, heading, pitch)``), with ``|r'(0)| = k0`` and
    /// ``|r'(1)| = k1`` (m per unit t; default: the chord length). ``angles``:
    /// ``"cubic"`` (default, cheap: on planar data the planar
    /// ``PHQuintic.from_poses`` default curve, otherwise the interpolant
    /// closest to a PH cubic, least ``|A0 - 2 A1 + A2|``), ``"energy"``
    /// (least bending energy over the free angles, a search),
    /// ``"equal"`` (phi0 = phi2 in {0, pi}, the one of less energy) or a
    /// tuple ``(phi0, phi2)`` (rad).
    #[staticmethod]
    #[pyo3(signature = (start, goal, k0 = None, k1 = None, angles = None))]
    fn from_poses(
        py: Python<'_>,
        start: &Bound<'_, PyAny>,
        goal: &Bound<'_, PyAny>,
        k0: Option<&Bound<'_, PyAny>>,
        k1: Option<&Bound<'_, PyAny>>,
        angles: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let (s, g) = (args::pose3(start, "start")?, args::pose3(goal, "goal")?);
        let (k0, k1) = (convert::opt_positive(k0, "k0")?, convert::opt_positive(k1, "k1")?);
        let rule = args::angles(angles)?;
        let (c, a) = py.detach(|| core(|| from_poses3(&s, &g, k0, k1, rule)))?;
        Ok(PySpatialQuintic::wrap(c, Some(a)))
    }

    /// The interpolant of ``r(0) = p0``, ``r(1) = p5``, ``r'(0) = d0``,
    /// ``r'(1) = d1`` (m, m per unit t); ``angles`` as in ``from_poses``.
    #[staticmethod]
    #[pyo3(signature = (p0, p5, d0, d1, angles = None))]
    fn hermite(
        py: Python<'_>,
        p0: &Bound<'_, PyAny>,
        p5: &Bound<'_, PyAny>,
        d0: &Bound<'_, PyAny>,
        d1: &Bound<'_, PyAny>,
        angles: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let (p0, p5) = (args::vec3(p0, "p0")?, args::vec3(p5, "p5")?);
        let (d0, d1) = (args::vec3(d0, "d0")?, args::vec3(d1, "d1")?);
        let rule = args::angles(angles)?;
        let (c, a) = py.detach(|| core(|| hermite3(p0, p5, d0, d1, rule)))?;
        Ok(PySpatialQuintic::wrap(c, Some(a)))
    }

    /// Start point (m).
    #[getter]
    fn p0(&self) -> (f64, f64, f64) {
        let p = self.curve.p0;
        (p[0], p[1], p[2])
    }
    /// Generator coefficients, shape (3, 4), rows ``(w, x, y, z)``.
    #[getter]
    fn a<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v: Vec<f64> = self.curve.a.iter().flat_map(|q| [q.w, q.x, q.y, q.z]).collect();
        block_out(py, v, None, &[3, 4])
    }
    /// The free angles ``(phi0, phi2)`` (rad) used, or None for a curve
    /// built from its coefficients.
    #[getter]
    fn angles(&self) -> Option<(f64, f64)> {
        self.angles
    }
    /// Bezier control points, shape (6, 3) (m).
    #[getter]
    fn control_points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        block_out(py, self.curve.control_points().iter().flatten().copied().collect(), None, &[6, 3])
    }
    /// Exact arc length (m).
    #[getter]
    fn length(&self) -> f64 {
        self.curve.length()
    }
    /// Point(s) ``r(t)``: (3,) for a float, ``t.shape + (3,)`` for an array.
    fn point<'py>(&self, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (ts, shape) = args::params(t, 3)?;
        let v = guarded(|| ts.iter().flat_map(|&t| self.curve.point(t)).collect())?;
        block_out(t.py(), v, shape, &[3])
    }
    /// ``n >= 2`` points equally spaced in arc length, shape (n, 3) (m).
    fn sample<'py>(&self, py: Python<'py>, n: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let n = convert::count(n, "n", 2)?;
        crate::limits::check_output("n", &[n, 3], 8)?;
        let total = self.curve.length();
        let c = self.curve;
        let v = py.detach(|| {
            guarded(|| {
                (0..n).flat_map(|i| c.point(c.param_at_length(total * i as f64 / (n - 1) as f64))).collect::<Vec<f64>>()
            })
        })?;
        block_out(py, v, Some(vec![n]), &[3])
    }
    /// Curvature (1/m) at ``t``.
    fn curvature<'py>(&self, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.map_t(t, |s, t| s.curvature(t))
    }
    /// Torsion (1/m, signed) at ``t``.
    fn torsion<'py>(&self, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.map_t(t, |s, t| s.torsion(t))
    }
    /// Climb (flight-path) angle ``asin(z'/|r'|)`` (rad) at ``t``.
    fn climb_angle<'py>(&self, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.map_t(t, |s, t| s.climb_angle(t))
    }
    /// Parametric speed ``|r'(t)|`` (m per unit t).
    fn speed<'py>(&self, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let c = self.curve;
        self.map_t(t, move |_, t| c.speed(t))
    }
    /// Exact max |curvature| (1/m).
    #[getter]
    fn max_curvature(&self) -> PyResult<f64> {
        self.metric(MAX_CURVATURE)
    }
    /// Exact max |torsion| (1/m).
    #[getter]
    fn max_torsion(&self) -> PyResult<f64> {
        self.metric(MAX_TORSION)
    }
    /// Exact max |climb angle| (rad).
    #[getter]
    fn max_climb_angle(&self) -> PyResult<f64> {
        self.metric(MAX_CLIMB)
    }
    /// Bending energy ``integral kappa^2 ds`` (1/m).
    #[getter]
    fn bending_energy(&self) -> PyResult<f64> {
        self.metric(ENERGY)
    }
    /// True when ``|climb angle| <= gamma_max`` (rad) on the whole curve:
    /// the exact polynomial check ``z'^2 - sin^2(gamma_max) |r'|^2 <= 0``.
    fn climb_within(&self, gamma_max: &Bound<'_, PyAny>) -> PyResult<bool> {
        let g = convert::real(gamma_max, "gamma_max")?;
        if !(0.0..=std::f64::consts::FRAC_PI_2).contains(&g) {
            return Err(invalid_input(format!("gamma_max must lie in [0, pi/2], got {g}")));
        }
        let s = self.shape()?;
        Ok(guarded(|| s.climb_excess(g))?.0 <= 0.0)
    }
    /// Frame at ``t``: rows ``(e1, e2, e3)``, shape (3, 3) for a float,
    /// ``t.shape + (3, 3)`` for an array. ``kind``: ``"rmf"``
    /// (rotation-minimising, default) or ``"erf"`` (Euler-Rodrigues).
    #[pyo3(signature = (t, kind = None))]
    fn frame<'py>(&self, t: &Bound<'py, PyAny>, kind: Option<&Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        let kind = match kind.map(|k| convert::choice(k, "kind", &["rmf", "erf"])).transpose()?.as_deref() {
            Some("erf") => FrameKind::Erf,
            _ => FrameKind::Rmf,
        };
        let (ts, shape) = args::params(t, 9)?;
        let c = self.curve;
        let v = guarded(|| ts.iter().flat_map(|&t| frame(&c, t, kind).into_iter().flatten()).collect())?;
        block_out(t.py(), v, shape, &[3, 3])
    }
    /// Arc length from 0 to ``t`` (m), exact.
    fn arc_length<'py>(&self, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let c = self.curve;
        self.map_t(t, move |_, t| c.arc_length(t))
    }
    /// The parameter where the arc length is ``s`` (m, in [0, length]).
    fn param_at_length<'py>(&self, s: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (ss, shape) = args::lengths(s, self.curve.length(), 1)?;
        let v = guarded(|| ss.iter().map(|&s| self.curve.param_at_length(s)).collect())?;
        scalar_out(s.py(), v, shape)
    }
    /// The point at arc length ``s`` (m): (3,) or ``s.shape + (3,)``.
    fn point_at_length<'py>(&self, s: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (ss, shape) = args::lengths(s, self.curve.length(), 3)?;
        let c = self.curve;
        let v = guarded(|| ss.iter().flat_map(|&s| c.point(c.param_at_length(s))).collect())?;
        block_out(s.py(), v, shape, &[3])
    }
    fn __call__<'py>(&self, s: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.point_at_length(s)
    }
    /// The pose at t = 0.
    #[getter]
    fn start(&self) -> PyPose3 {
        pose_at(&self.curve, 0.0)
    }
    /// The pose at t = 1.
    #[getter]
    fn end(&self) -> PyPose3 {
        pose_at(&self.curve, 1.0)
    }
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<PySpatialQuintic>().map(|o| o.get().curve == self.curve).unwrap_or(false)
    }
    fn __repr__(&self) -> String {
        let p = self.curve.p0;
        format!("SpatialPHQuintic(p0=({:?}, {:?}, {:?}), length={:?})", p[0], p[1], p[2], self.curve.length())
    }
    /// Pickles as ``_from_parts(p0, a, angles)``: the start point, the
    /// generator and the free angles, to the bit (metrics recomputed).
    #[allow(clippy::type_complexity)]
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyAny>, Bound<'py, PyAny>, Option<(f64, f64)>))> {
        let py = slf.py();
        let c = slf.get().curve;
        let p0 = PyArray1::from_vec(py, c.p0.to_vec()).into_any();
        let a =
            PyArray1::from_vec(py, c.a.iter().flat_map(|q| [q.w, q.x, q.y, q.z]).collect()).reshape([3, 4])?.into_any();
        Ok((slf.get_type().getattr(pyo3::intern!(py, "_from_parts"))?, (p0, a, slf.get().angles)))
    }
}
