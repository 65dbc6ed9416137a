//! Points along one curve or path, written in place into numpy arrays.
//!
//! Every output is sized and checked before it is allocated (by numpy, see
//! `limits::FreshArray`), then filled in chunks without the GIL, in parallel
//! (each value independent, so the bits do not depend on the thread count),
//! with Ctrl-C checked between chunks.

use crate::convert::{self, Params};
use crate::errors::guarded;
use crate::limits::{self, FreshArray};
use numpy::{PyArray1, PyArray2, PyUntypedArrayMethods};
use phfast_core::batch::fill_chunks;
use phfast_core::sampling::sample_points;
use phfast_core::{PlanarPH, C};
use pyo3::prelude::*;
use rayon::prelude::*;
use std::slice::from_ref;

/// Points per independent piece of arc-length sampling: each warm-starts
/// its Newton steps from its own first point, so pieces run in parallel and
/// the result does not depend on the thread count.
const ARC_PIECE: usize = 4096;

/// `curve.point(t)` by the batch kernel (`sample_points`, so a float and
/// an array give the same bits): shape `(2,)` for a float, `t.shape + (2,)`
/// for an array.
pub fn curve_points<'py>(py: Python<'py>, curve: &PlanarPH, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let sized = |shape: &[usize]| limits::check_output("t", &[shape, &[2]].concat(), 8).map(drop);
    let params = convert::params_sized(t, "t", sized)?;
    let a = match &params {
        Params::Scalar(v) => {
            let mut z = [0.0; 2];
            guarded(|| sample_points(from_ref(curve), &[*v], &mut z))?;
            return Ok(PyArray1::from_slice(py, &z).into_any());
        }
        Params::Array(a) => a,
    };
    let mut dims = a.shape().to_vec();
    dims.push(2);
    let ts = convert::param_values(&params, "t")?;
    let mut out = FreshArray::new(py, "t", &dims)?;
    limits::fill_rows(py, out.values(), 2, limits::CHUNK_POINTS, |r, part| {
        sample_points(from_ref(curve), &ts[r], part)
    })?;
    Ok(out.into_any())
}

/// `n >= 2` points `(n, 2)` equally spaced in arc length (`arc`) or in
/// parameter, by the batch kernel.
pub fn curve_sample<'py>(
    py: Python<'py>,
    curve: &PlanarPH,
    n: usize,
    arc: bool,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let mut out = FreshArray::new(py, "n", &[n, 2])?;
    let len = curve.length();
    let last = (n - 1) as f64;
    let piece = |lo: usize, part: &mut [f64]| {
        let hi = lo + part.len() / 2;
        let ts: Vec<f64> = if arc {
            let ss: Vec<f64> = (lo..hi).map(|i| len * i as f64 / last).collect();
            curve.params_at_lengths(&ss)
        } else {
            (lo..hi).map(|i| i as f64 / last).collect()
        };
        sample_points(from_ref(curve), &ts, part);
    };
    limits::fill_rows(py, out.values(), 2, limits::CHUNK_ITEMS, |r, part| {
        if arc && part.len() > 2 * ARC_PIECE {
            // Pieces start at multiples of ARC_PIECE (CHUNK_ITEMS is one).
            part.par_chunks_mut(2 * ARC_PIECE).enumerate().for_each(|(k, p)| piece(r.start + k * ARC_PIECE, p));
        } else if arc {
            part.chunks_mut(2 * ARC_PIECE).enumerate().for_each(|(k, p)| piece(r.start + k * ARC_PIECE, p));
        } else {
            piece(r.start, part);
        }
    })?;
    Ok(out.into_any().cast_into::<PyArray2<f64>>()?)
}

/// `f(xs[i])` for every value, as an array of shape `dims + (2,)` (`dims`
/// holds `xs.len()` elements, C order); `what` names the argument.
pub fn map_points<'py>(
    py: Python<'py>,
    what: &str,
    xs: &[f64],
    dims: &[usize],
    f: impl Fn(f64) -> C + Sync,
) -> PyResult<Bound<'py, PyAny>> {
    let mut dims = dims.to_vec();
    dims.push(2);
    let mut out = FreshArray::new(py, what, &dims)?;
    limits::fill_rows(py, out.values(), 2, limits::CHUNK_ITEMS, |r, part| {
        let xs = &xs[r];
        fill_chunks(part, 2, |i, p| {
            let z = f(xs[i]);
            p[0] = z.re;
            p[1] = z.im;
        })
    })?;
    Ok(out.into_any())
}

/// `f(xs[i])` for every value, as an array of shape `dims`.
pub fn map_values<'py>(
    py: Python<'py>,
    what: &str,
    xs: &[f64],
    dims: &[usize],
    f: impl Fn(f64) -> f64 + Sync,
) -> PyResult<Bound<'py, PyAny>> {
    let mut out = FreshArray::new(py, what, dims)?;
    limits::fill_rows(py, out.values(), 1, limits::CHUNK_ITEMS, |r, part| {
        let xs = &xs[r];
        fill_chunks(part, 1, |i, p| p[0] = f(xs[i]))
    })?;
    Ok(out.into_any())
}
