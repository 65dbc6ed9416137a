//! `pose_pair_grid_scores`: one pose pair over a grid of tangent magnitudes
//! on the four Hermite branches, scored in one call without the GIL.

use crate::convert;
use crate::errors::{core, invalid_input};
use crate::queries::cutoff_arg;
use crate::shapes;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use phfast_core::grid;
use pyo3::prelude::*;

/// A 1-D array of magnitudes (values are checked by the core, per row).
fn magnitudes(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    let a = convert::array(obj, name)?;
    let v = a.as_array();
    if v.ndim() != 1 {
        return Err(invalid_input(format!(
            "{name} must be a 1-D (N,) array of tangent magnitudes, got shape {:?}",
            v.shape()
        )));
    }
    Ok(v.iter().copied().collect())
}

/// Branch indices, one per row (0..3; the range is checked by the core).
fn branch_indices(obj: &Bound<'_, PyAny>) -> PyResult<Vec<usize>> {
    let a = convert::array(obj, "branches")?;
    let v = a.as_array();
    if v.ndim() != 1 {
        return Err(invalid_input(format!(
            "branches must be a 1-D (N,) array of branch indices, got shape {:?}",
            v.shape()
        )));
    }
    v.iter()
        .enumerate()
        .map(|(i, &b)| {
            if b.fract() == 0.0 && (0.0..=3.0).contains(&b) {
                Ok(b as usize)
            } else {
                Err(invalid_input(format!("branches[{i}] must be 0, 1, 2 or 3, got {b}")))
            }
        })
        .collect()
}

/// Staged scores of the curves from ``start`` to ``goal`` with tangent
/// magnitudes ``(k0[i], k1[i])`` (m) on each Hermite branch ``b`` = 0..3
/// (``select=b``): ``(length, max_curvature, clearance)``, float64 arrays
/// of shape ``(4, N)`` (m, 1/m, m). Length is always exact; max |kappa| is
/// exact where ``length <= length_cap``, else inf, except that where the
/// end curvature ``max(|kappa(0)|, |kappa(1)|)`` exceeds ``kappa_cap`` it
/// is reported instead (a lower bound, > kappa_cap); clearance (as
/// ``min_clearance(.., cutoff)``) is computed only where ``max |kappa| <=
/// kappa_cap`` and ``length <= length_cap``, else inf (inf without
/// obstacles). Caps: None = no bound. ``branches``: an optional ``(N,)``
/// array of branch indices 0..3: only that branch of each row is scored,
/// the other three rows of that column are inf. ``row_length_caps``: an
/// optional ``(N,)`` array of length caps (m, >= 0 or inf), row ``i``
/// capped at ``min(length_cap, row_length_caps[i])``.
#[pyfunction]
#[pyo3(signature = (
    start, goal, k0, k1, obstacles, kappa_cap = None, length_cap = None, cutoff = None, branches = None,
    row_length_caps = None
))]
#[allow(clippy::too_many_arguments)]
#[allow(clippy::type_complexity)]
pub fn pose_pair_grid_scores<'py>(
    py: Python<'py>,
    start: &Bound<'py, PyAny>,
    goal: &Bound<'py, PyAny>,
    k0: &Bound<'py, PyAny>,
    k1: &Bound<'py, PyAny>,
    obstacles: &Bound<'py, PyAny>,
    kappa_cap: Option<&Bound<'py, PyAny>>,
    length_cap: Option<&Bound<'py, PyAny>>,
    cutoff: Option<&Bound<'py, PyAny>>,
    branches: Option<&Bound<'py, PyAny>>,
    row_length_caps: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>)> {
    let (s, g) = (convert::pose(start, "start")?, convert::pose(goal, "goal")?);
    let (k0, k1) = (magnitudes(k0, "k0")?, magnitudes(k1, "k1")?);
    let ss = shapes::extract_list(obstacles, "obstacles")?;
    let kappa_cap = convert::opt_cap(kappa_cap, "kappa_cap")?;
    let length_cap = convert::opt_cap(length_cap, "length_cap")?;
    let cutoff = cutoff_arg(cutoff)?;
    let branches = match branches {
        None => None,
        Some(b) if b.is_none() => None,
        Some(b) => Some(branch_indices(b)?),
    };
    let row_caps = match row_length_caps {
        None => None,
        Some(c) if c.is_none() => None,
        Some(c) => Some(magnitudes(c, "row_length_caps")?),
    };
    let r = py.detach(|| {
        core(|| {
            let (bs, rc) = (branches.as_deref(), row_caps.as_deref());
            grid::pose_pair_grid_scores_capped(&s, &g, &k0, &k1, &ss, kappa_cap, length_cap, cutoff, bs, rc)
        })
    })?;
    let n = r.n;
    let shaped = |v: Vec<f64>| PyArray1::from_vec(py, v).reshape([4, n]);
    Ok((shaped(r.length)?, shaped(r.max_curvature)?, shaped(r.clearance)?))
}
