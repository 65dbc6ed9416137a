//! Argument reading and array output shared by the spatial classes: 3-D
//! points, poses, the free-angle rule, scalar-or-array inputs.

use crate::convert;
use crate::errors::{invalid_input, type_error};
use crate::spatial::PyPose3;
use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use phfast_core::spatial::{Angles, Pose3, Quat};
use pyo3::prelude::*;
use pyo3::types::{PyFloat, PyInt, PyString, PyTuple};

/// A 3-vector `(x, y, z)`: a sequence or a `(3,)` array of finite reals.
pub fn vec3(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<[f64; 3]> {
    if obj.is_instance_of::<PyString>() {
        return Err(type_error(format!("{name} must be an (x, y, z) triple, got a str")));
    }
    let a = convert::array(obj, name)?;
    let v = a.as_array();
    if v.shape() != [3] {
        return Err(invalid_input(format!("{name} must be an (x, y, z) triple, got shape {:?}", v.shape())));
    }
    let out = [v[[0]], v[[1]], v[[2]]];
    if let Some(x) = out.iter().find(|x| !x.is_finite()) {
        return Err(invalid_input(format!("{name} must be finite, got {x}")));
    }
    Ok(out)
}

/// A spatial pose: `Pose3` or `(x, y, z, heading, pitch)` (m, rad).
pub fn pose3(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Pose3> {
    if let Ok(p) = obj.cast::<PyPose3>() {
        return Ok(p.get().0);
    }
    if obj.is_instance_of::<PyString>() {
        return Err(type_error(format!("{name} must be a Pose3 or (x, y, z, heading, pitch), got a str")));
    }
    let a = convert::array(obj, name)?;
    let v = a.as_array();
    if v.shape() != [5] {
        return Err(invalid_input(format!(
            "{name} must be a Pose3 or (x, y, z, heading, pitch), got shape {:?}",
            v.shape()
        )));
    }
    Pose3::new(v[[0]], v[[1]], v[[2]], v[[3]], v[[4]]).map_err(|e| invalid_input(format!("{name}: {e}")))
}

/// The free-angle rule: `"cubic"` (default), `"energy"`, `"equal"` or
/// `(phi0, phi2)`.
pub fn angles(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Angles> {
    let Some(obj) = obj else { return Ok(Angles::Cubic) };
    if obj.is_none() {
        return Ok(Angles::Cubic);
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return match s.to_str()? {
            "cubic" => Ok(Angles::Cubic),
            "energy" => Ok(Angles::Energy),
            "equal" => Ok(Angles::Equal),
            other => {
                Err(invalid_input(format!("angles must be 'cubic', 'energy', 'equal' or (phi0, phi2), got {other:?}")))
            }
        };
    }
    if let Ok(t) = obj.cast::<PyTuple>() {
        if t.len() != 2 {
            return Err(invalid_input(format!("angles as (phi0, phi2) needs two values, got {}", t.len())));
        }
        let a = convert::real(&t.get_item(0)?, "angles[0]")?;
        let b = convert::real(&t.get_item(1)?, "angles[1]")?;
        return Ok(Angles::Fixed(a, b));
    }
    Err(type_error("angles must be 'cubic', 'energy', 'equal' or a tuple (phi0, phi2) of radians"))
}

/// The generator coefficients `a` ((3, 4), rows `(w, x, y, z)`), finite;
/// errors name `name`.
pub fn quats(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<[Quat; 3]> {
    let a = convert::array(obj, name)?;
    let v = a.as_array();
    if v.shape() != [3, 4] {
        return Err(invalid_input(format!("{name} must have shape (3, 4) (rows w, x, y, z), got {:?}", v.shape())));
    }
    if let Some(((k, j), x)) = v.indexed_iter().map(|(ix, x)| ((ix[0], ix[1]), *x)).find(|(_, x)| !x.is_finite()) {
        return Err(invalid_input(format!("{name}[{k}, {j}] must be finite, got {x}")));
    }
    Ok([0, 1, 2].map(|k| Quat::new(v[[k, 0]], v[[k, 1]], v[[k, 2]], v[[k, 3]])))
}

/// The free angles `(phi0, phi2)` (rad) of a pickled curve: None or two
/// finite reals; errors name `name`.
pub fn free_angles(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Option<(f64, f64)>> {
    if obj.is_none() {
        return Ok(None);
    }
    let t = obj.cast::<PyTuple>().map_err(|_| type_error(format!("{name} must be None or a tuple (phi0, phi2)")))?;
    if t.len() != 2 {
        return Err(invalid_input(format!("{name} must hold two angles (phi0, phi2), got {}", t.len())));
    }
    let (a, b) = (
        convert::real(&t.get_item(0)?, &format!("{name}[0]"))?,
        convert::real(&t.get_item(1)?, &format!("{name}[1]"))?,
    );
    for (k, v) in [(0, a), (1, b)] {
        if !v.is_finite() {
            return Err(invalid_input(format!("{name}[{k}] must be finite, got {v}")));
        }
    }
    Ok(Some((a, b)))
}

/// A scalar or an array of reals: the values in C order and the shape
/// (`None` for a scalar), each checked by `check` (an error message).
pub fn reals(
    obj: &Bound<'_, PyAny>,
    name: &str,
    per_value: usize,
    check: impl Fn(f64) -> Option<String>,
) -> PyResult<(Vec<f64>, Option<Vec<usize>>)> {
    let (vals, shape) = if obj.cast::<PyFloat>().is_ok() || obj.is_instance_of::<PyInt>() {
        (vec![convert::real(obj, name)?], None)
    } else {
        let a = convert::array(obj, name)?;
        let shape = a.shape().to_vec();
        let mut dims = shape.clone();
        dims.push(per_value);
        crate::limits::check_output(name, &dims, 8)?;
        let v = convert::c_order(&a, name)?.into_owned();
        (v, if shape.is_empty() { None } else { Some(shape) })
    };
    for &v in &vals {
        if !v.is_finite() {
            return Err(invalid_input(format!("{name} must be finite, got {v}")));
        }
        if let Some(m) = check(v) {
            return Err(invalid_input(format!("{name} {m}, got {v}")));
        }
    }
    Ok((vals, shape))
}

/// Parameters `t` in [0, 1].
pub fn params(obj: &Bound<'_, PyAny>, per_value: usize) -> PyResult<(Vec<f64>, Option<Vec<usize>>)> {
    reals(obj, "t", per_value, |t| if (0.0..=1.0).contains(&t) { None } else { Some("must lie in [0, 1]".into()) })
}

/// Arc lengths `s` in [0, length] (to 1e-12 of the scale), clamped.
pub fn lengths(obj: &Bound<'_, PyAny>, total: f64, per_value: usize) -> PyResult<(Vec<f64>, Option<Vec<usize>>)> {
    let slack = 1e-12 * total.max(1.0);
    let (v, shape) = reals(obj, "s", per_value, |s| {
        if s >= -slack && s <= total + slack {
            None
        } else {
            Some(format!("must lie in [0, length = {total}]"))
        }
    })?;
    Ok((v.into_iter().map(|s| s.clamp(0.0, total)).collect(), shape))
}

/// A float for a scalar input, else an array of the input's shape.
pub fn scalar_out<'py>(py: Python<'py>, vals: Vec<f64>, shape: Option<Vec<usize>>) -> PyResult<Bound<'py, PyAny>> {
    match shape {
        None => Ok(PyFloat::new(py, vals[0]).into_any()),
        Some(s) => Ok(PyArray1::from_vec(py, vals).reshape(s)?.into_any()),
    }
}

/// An array of shape `shape + tail` (`tail` alone for a scalar input).
pub fn block_out<'py>(
    py: Python<'py>,
    vals: Vec<f64>,
    shape: Option<Vec<usize>>,
    tail: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    let mut dims = shape.unwrap_or_default();
    dims.extend_from_slice(tail);
    Ok(PyArray1::from_vec(py, vals).reshape(dims)?.into_any())
}
