//! Sizes checked before allocating, and long work that answers Ctrl-C.
//!
//! One rule for every output phfast allocates on a caller's request: at most
//! [`MAX_OUTPUT_BYTES`] per array, checked before the allocation (an
//! oversized request is a `MemoryError` naming the argument), and the
//! allocation itself is fallible (`try_reserve`), so a refused allocation is
//! a `MemoryError` too, never an abort. Batch work runs in chunks without the
//! GIL and checks for signals between chunks, so Ctrl-C interrupts it within
//! one chunk (well under 0.5 s).

use crate::errors::{core, guarded};
use numpy::npyffi::{npy_intp, PY_ARRAY_API};
use numpy::{PyArrayDescrMethods, PyArrayDyn, PyArrayMethods};
use phfast_core::PhError;
use pyo3::exceptions::PyMemoryError;
use pyo3::prelude::*;
use std::ops::Range;

/// The largest single array phfast allocates on request: 8 GiB.
pub const MAX_OUTPUT_BYTES: u128 = 8 << 30;

/// Items per chunk of interruptible batch work (tens of milliseconds).
pub const CHUNK_ITEMS: usize = 1 << 16;

/// Points per chunk of interruptible sampling (about a millisecond).
pub const CHUNK_POINTS: usize = 1 << 20;

/// Outputs of fewer values than this are filled with the GIL held: releasing
/// and re-taking it would cost more than the work.
const DETACH_VALUES: usize = 1 << 13;

/// `MemoryError` unless an array of `dims` elements of `elem_bytes` bytes
/// fits the rule; `what` names the argument that sizes it.
pub fn check_output(what: &str, dims: &[usize], elem_bytes: usize) -> PyResult<usize> {
    let elems: u128 = dims.iter().map(|&d| d as u128).product();
    let bytes = elems * elem_bytes as u128;
    if bytes > MAX_OUTPUT_BYTES {
        return Err(PyMemoryError::new_err(format!(
            "{what}: the result would need {:.3} GiB ({} elements of shape {dims:?}); phfast allocates at most {} GiB per array",
            bytes as f64 / (1u64 << 30) as f64,
            elems,
            MAX_OUTPUT_BYTES >> 30
        )));
    }
    Ok(elems as usize)
}

/// A zeroed `Vec` of `dims` elements, checked by [`check_output`] and
/// allocated fallibly.
pub fn zeros(what: &str, dims: &[usize]) -> PyResult<Vec<f64>> {
    let n = check_output(what, dims, std::mem::size_of::<f64>())?;
    let mut v: Vec<f64> = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| PyMemoryError::new_err(format!("{what}: could not allocate {n} float64 values")))?;
    v.resize(n, 0.0);
    Ok(v)
}

/// An empty `Vec` with room for `n` items, allocated fallibly.
pub fn with_capacity<T>(what: &str, n: usize) -> PyResult<Vec<T>> {
    check_output(what, &[n], std::mem::size_of::<T>().max(1))?;
    let mut v: Vec<T> = Vec::new();
    v.try_reserve_exact(n).map_err(|_| PyMemoryError::new_err(format!("{what}: could not allocate {n} items")))?;
    Ok(v)
}

/// Runs `f` over `0..n` in chunks of `chunk` items, each without the GIL
/// and guarded against panics, checking for Ctrl-C between chunks; the
/// chunks' results are concatenated (every item is independent, so the
/// result does not depend on the chunking).
pub fn interruptible<T: Send>(
    py: Python<'_>,
    what: &str,
    n: usize,
    chunk: usize,
    f: impl Fn(Range<usize>) -> Result<Vec<T>, PhError> + Sync,
) -> PyResult<Vec<T>> {
    let mut out = with_capacity(what, n)?;
    let chunk = chunk.max(1);
    let mut start = 0;
    while start < n {
        let end = n.min(start.saturating_add(chunk));
        let part = py.detach(|| core(|| f(start..end)))?;
        out.extend(part);
        py.check_signals()?;
        start = end;
    }
    Ok(out)
}

/// [`interruptible`] for infallible work.
pub fn interruptible_ok<T: Send>(
    py: Python<'_>,
    what: &str,
    n: usize,
    chunk: usize,
    f: impl Fn(Range<usize>) -> Vec<T> + Sync,
) -> PyResult<Vec<T>> {
    interruptible(py, what, n, chunk, |r| Ok(f(r)))
}

/// Fills `out` (rows of `stride` values, one per item) chunk by chunk
/// without the GIL, checking for Ctrl-C between chunks.
pub fn fill_interruptible(
    py: Python<'_>,
    out: &mut [f64],
    stride: usize,
    chunk: usize,
    f: impl Fn(usize, &mut [f64]) + Sync + Send,
) -> PyResult<()> {
    if stride == 0 {
        return Ok(());
    }
    let rows = chunk.max(1);
    for (k, part) in out.chunks_mut(rows * stride).enumerate() {
        let base = k * rows;
        py.detach(|| {
            core(|| {
                phfast_core::batch::fill_chunks(part, stride, |i, row| f(base + i, row));
                Ok(())
            })
        })?;
        py.check_signals()?;
    }
    Ok(())
}

/// A float64 numpy array just allocated for a result and not yet seen by
/// Python: the only handle to it, so its memory may be filled in place.
///
/// numpy's allocator is used (not a Rust `Vec` handed over afterwards): no
/// copy, no zero-fill pass, and large arrays get numpy's huge-page advice
/// (far fewer page faults on first touch). The values start uninitialised;
/// every caller writes all of them before [`FreshArray::into_any`].
pub struct FreshArray<'py> {
    array: Bound<'py, PyArrayDyn<f64>>,
    len: usize,
}

impl<'py> FreshArray<'py> {
    /// A C-contiguous array of shape `dims`, sized by [`check_output`]
    /// first (`what` names the argument that sizes it); `MemoryError` if
    /// numpy cannot allocate it.
    pub fn new(py: Python<'py>, what: &str, dims: &[usize]) -> PyResult<Self> {
        let len = check_output(what, dims, std::mem::size_of::<f64>())?;
        let mut shape: Vec<npy_intp> = dims.iter().map(|&d| d as npy_intp).collect();
        let descr = numpy::dtype::<f64>(py).into_dtype_ptr();
        // SAFETY: `shape` holds `dims.len()` dimensions, each at most
        // MAX_OUTPUT_BYTES (so representable); PyArray_Empty steals `descr`
        // and returns a new reference or NULL with an exception set.
        let ptr = unsafe { PY_ARRAY_API.PyArray_Empty(py, shape.len() as _, shape.as_mut_ptr(), descr, 0) };
        let any = unsafe { Bound::from_owned_ptr_or_err(py, ptr) }.map_err(|e| {
            if e.is_instance_of::<PyMemoryError>(py) {
                PyMemoryError::new_err(format!("{what}: could not allocate {len} float64 values"))
            } else {
                e
            }
        })?;
        Ok(FreshArray { array: any.cast_into::<PyArrayDyn<f64>>()?, len })
    }

    /// Its values, in C order.
    pub fn values(&mut self) -> &mut [f64] {
        if self.len == 0 {
            return &mut [];
        }
        // SAFETY: the array was made C-contiguous with `len` float64 values
        // by `new` and no other handle to it exists (it has not been returned
        // to Python), so this is the only view of its memory while `self` is
        // borrowed. numpy's memory is plain bytes: every bit pattern is a
        // valid f64.
        unsafe { std::slice::from_raw_parts_mut(self.array.data(), self.len) }
    }

    /// The filled array, for Python.
    pub fn into_any(self) -> Bound<'py, PyAny> {
        self.array.into_any()
    }
}

/// Fills `out`, rows of `stride` values, with `f(rows, part)` for
/// consecutive ranges of at most `chunk` rows: without the GIL and checking
/// for Ctrl-C between chunks when the output is large, panic-guarded
/// always. `f` must write every value of `part` and may run rayon inside.
pub fn fill_rows(
    py: Python<'_>,
    out: &mut [f64],
    stride: usize,
    chunk: usize,
    f: impl Fn(Range<usize>, &mut [f64]) + Sync,
) -> PyResult<()> {
    if stride == 0 || out.is_empty() {
        return Ok(());
    }
    let rows = out.len() / stride;
    if out.len() < DETACH_VALUES {
        return guarded(|| f(0..rows, out));
    }
    let chunk = chunk.max(1);
    for (k, part) in out.chunks_mut(chunk.saturating_mul(stride)).enumerate() {
        let lo = k * chunk;
        let hi = lo + part.len() / stride;
        py.detach(|| guarded(|| f(lo..hi, part)))?;
        py.check_signals()?;
    }
    Ok(())
}
