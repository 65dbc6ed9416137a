//! Real vectors read straight from Python tuples, lists and float64 arrays.
//!
//! Through numpy an `(x, y, heading)` tuple costs about 1.6 us (`asarray`,
//! dtype checks, `astype`); read here it costs tens of nanoseconds. Only
//! what the general path (`convert::array`) would read to the same bits is
//! taken: an exact `tuple` or `list` whose items are exact `float`,
//! `numpy.float64` or exact `int` within 64 bits, or a float64 ndarray of
//! the right shape. For anything else (subclasses, which may override item
//! access; bools; strings; other numbers; wrong lengths) these return
//! `None` and the caller takes the general path, which reads or refuses it
//! with the usual errors. No Python code runs while reading.

use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyFloat, PyInt, PyList, PyTuple, PyType};

/// `numpy.float64`, looked up once.
fn np_float64(py: Python<'_>) -> Option<&'static Py<PyType>> {
    static F64: PyOnceLock<Py<PyType>> = PyOnceLock::new();
    F64.get_or_try_init(py, || Ok::<_, PyErr>(py.import("numpy")?.getattr("float64")?.cast_into::<PyType>()?.unbind()))
        .ok()
}

/// One item as numpy would convert it into a float64 array, if it is an
/// exact float, a `numpy.float64` or an exact int within `i64` (whose
/// conversion to f64 rounds to nearest, as numpy's int64 cast does).
#[inline]
fn item(obj: &Bound<'_, PyAny>) -> Option<f64> {
    if obj.is_exact_instance_of::<PyFloat>() {
        // SAFETY of the cast: checked just above.
        return Some(unsafe { obj.cast_unchecked::<PyFloat>() }.value());
    }
    if obj.is_exact_instance_of::<PyInt>() {
        return obj.extract::<i64>().ok().map(|v| v as f64);
    }
    let f64_type = np_float64(obj.py())?;
    if obj.get_type().is(f64_type.bind(obj.py())) {
        return obj.cast::<PyFloat>().ok().map(|f| f.value());
    }
    None
}

/// `K` reals from an exact tuple or list of length `K`.
#[inline]
fn from_tuple_or_list<const K: usize>(obj: &Bound<'_, PyAny>) -> Option<[f64; K]> {
    let mut out = [0.0; K];
    if let Ok(t) = obj.cast_exact::<PyTuple>() {
        if t.len() != K {
            return None;
        }
        for (k, v) in out.iter_mut().enumerate() {
            let it = t.get_borrowed_item(k).ok()?;
            *v = item(&it)?;
        }
        return Some(out);
    }
    if let Ok(l) = obj.cast_exact::<PyList>() {
        if l.len() != K {
            return None;
        }
        for (k, v) in out.iter_mut().enumerate() {
            *v = item(&l.get_item(k).ok()?)?;
        }
        return Some(out);
    }
    None
}

/// `K` reals from an exact tuple or list of length `K`, or a float64 array
/// of shape `(K,)` (any strides), e.g. a pose or a point.
pub fn small<const K: usize>(obj: &Bound<'_, PyAny>) -> Option<[f64; K]> {
    if let Some(v) = from_tuple_or_list::<K>(obj) {
        return Some(v);
    }
    let a = obj.cast::<PyArray1<f64>>().ok()?;
    if a.len() != K {
        return None;
    }
    let mut out = [0.0; K];
    for (k, v) in out.iter_mut().enumerate() {
        *v = a.get_owned([k])?;
    }
    Some(out)
}

/// `(N, K)` reals from a non-empty exact list or tuple of exact tuples or
/// lists of `K` items each, e.g. `[(x, y, h), ...]`. Non-finite values are
/// returned as read (the caller checks them).
pub fn rows<const K: usize>(obj: &Bound<'_, PyAny>) -> Option<Vec<[f64; K]>> {
    let mut out = Vec::new();
    if let Ok(t) = obj.cast_exact::<PyTuple>() {
        out.try_reserve_exact(t.len()).ok()?;
        for r in t.iter() {
            out.push(from_tuple_or_list::<K>(&r)?);
        }
    } else if let Ok(l) = obj.cast_exact::<PyList>() {
        out.try_reserve_exact(l.len()).ok()?;
        // By index: a list's length is read afresh at each step.
        for i in 0..l.len() {
            out.push(from_tuple_or_list::<K>(&l.get_item(i).ok()?)?);
        }
    } else {
        return None;
    }
    (!out.is_empty()).then_some(out)
}
