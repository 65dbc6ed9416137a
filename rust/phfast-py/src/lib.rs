//! `phfast._core`: the pyo3 layer over `phfast-core`. It only converts and
//! validates Python input, releases the GIL around batch work and maps errors
//! to `phfast.errors`; all numerics live in the core crate.

mod batch;
mod convert;
mod errors;
mod params;
mod pose;
mod quintic;

use pyo3::prelude::*;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<pose::PyPose>()?;
    m.add_class::<quintic::PyQuintic>()?;
    m.add_class::<batch::PyBatch>()?;
    m.add_function(wrap_pyfunction!(batch::hermite_batch, m)?)?;
    m.add_function(wrap_pyfunction!(batch::poses_batch, m)?)?;
    m.add("PARALLEL_THRESHOLD", phfast_core::batch::PARALLEL_THRESHOLD)?;
    Ok(())
}
