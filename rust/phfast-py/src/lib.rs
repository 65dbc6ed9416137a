//! `phfast._core`: the pyo3 layer over `phfast-core`. It only converts and
//! validates Python input, releases the GIL around batch work and maps errors
//! to `phfast.errors`; all numerics live in the core crate.

mod at_length;
mod batch;
mod convert;
mod errors;
mod g2;
mod grid;
mod interop;
mod interpolate;
mod limits;
mod params;
mod path;
mod pose;
mod queries;
mod quintic;
mod results;
mod sampled;
mod seq;
mod shapes;
mod shapes3;
mod spatial;
mod spatial_args;
mod spatial_batch;
mod spline;

use pyo3::prelude::*;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<pose::PyPose>()?;
    m.add_class::<quintic::PyQuintic>()?;
    m.add_class::<batch::PyBatch>()?;
    m.add_function(wrap_pyfunction!(batch::hermite_batch, m)?)?;
    m.add_function(wrap_pyfunction!(batch::poses_batch, m)?)?;
    m.add_class::<shapes::PyShape>()?;
    m.add_class::<path::PyPath>()?;
    m.add_class::<shapes3::PyShape3>()?;
    m.add_class::<shapes3::PyClearance3>()?;
    m.add_function(wrap_pyfunction!(shapes3::clearance3, m)?)?;
    m.add_function(wrap_pyfunction!(shapes3::clearance3_lower_bound, m)?)?;
    m.add_function(wrap_pyfunction!(shapes3::clearance3_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(shapes3::clearance3_at_least, m)?)?;
    m.add_function(wrap_pyfunction!(spline::ph_spline, m)?)?;
    m.add_class::<results::PyClearance>()?;
    m.add_class::<results::PySeparation>()?;
    m.add_class::<results::PyTimedSeparation>()?;
    m.add_class::<results::PyMovingClearance>()?;
    m.add_class::<queries::PyOffset>()?;
    m.add_function(wrap_pyfunction!(queries::clearance_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(queries::min_clearance, m)?)?;
    m.add_function(wrap_pyfunction!(queries::path_distance, m)?)?;
    m.add_function(wrap_pyfunction!(queries::timed_separation, m)?)?;
    m.add_function(wrap_pyfunction!(queries::separation_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(queries::moving_clearance, m)?)?;
    m.add_function(wrap_pyfunction!(grid::pose_pair_grid_scores, m)?)?;
    m.add_function(wrap_pyfunction!(g2::g2_chains, m)?)?;
    m.add_function(wrap_pyfunction!(g2::hold_start_curvature, m)?)?;
    m.add_class::<spatial::PyPose3>()?;
    m.add_class::<spatial::PySpatialQuintic>()?;
    m.add_class::<spatial_batch::PySpatialBatch>()?;
    m.add_class::<spatial_batch::PySpatialPath>()?;
    m.add_function(wrap_pyfunction!(spatial_batch::spatial_poses_batch, m)?)?;
    m.add_function(wrap_pyfunction!(errors::_panic_for_tests, m)?)?;
    m.add_function(wrap_pyfunction!(interpolate::_farouki_shah, m)?)?;
    m.add("PARALLEL_THRESHOLD", phfast_core::batch::PARALLEL_THRESHOLD)?;
    m.add("MAX_OUTPUT_BYTES", limits::MAX_OUTPUT_BYTES as u64)?;
    Ok(())
}
