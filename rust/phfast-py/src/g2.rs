//! `g2_chains`: curvature-continuous joins at candidate waypoints, many
//! chains in one call without the GIL.

use crate::convert;
use crate::errors::{guarded, invalid_input};
use crate::limits;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use phfast_core::g2;
use phfast_core::Pose;
use pyo3::prelude::*;

/// Tunes each chain ``start -> W_i -> goal`` for equal curvature on both
/// sides of its waypoint. ``waypoints``: ``(M, 3)`` poses ``(x, y,
/// heading)`` (m, m, rad); ``magnitudes``: ``(M, 4)`` tangent magnitudes
/// ``(k0, k_w-, k_w+, k1)`` (m per unit parameter). One magnitude at the
/// join is tuned (by at most a factor 16), or failing that the waypoint's
/// heading (by at most 60 degrees), so that the curvature of ``from_poses``
/// on both sides agrees to 1e-12 of the curvature scale. Returns
/// ``(headings (M,), magnitudes (M, 4), ok (M,))``; rows with ``ok`` False
/// have no G2 join within those limits and keep their input values.
/// ``start_curvature`` (1/m, optional): the curvature each chain must also
/// have at ``start`` (where it joins a path before it); the start magnitude
/// is tuned for it.
#[pyfunction]
#[pyo3(signature = (start, goal, waypoints, magnitudes, start_curvature = None))]
pub fn g2_chains<'py>(
    py: Python<'py>,
    start: &Bound<'py, PyAny>,
    goal: &Bound<'py, PyAny>,
    waypoints: &Bound<'py, PyAny>,
    magnitudes: &Bound<'py, PyAny>,
    start_curvature: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<bool>>)> {
    let a = convert::pose(start, "start")?;
    let b = convert::pose(goal, "goal")?;
    let kappa_a = convert::opt_real(start_curvature, "start_curvature")?;
    let rows = convert::rows::<3>(waypoints, "waypoints")?;
    let ks = convert::rows::<4>(magnitudes, "magnitudes")?;
    if ks.len() != rows.len() {
        return Err(invalid_input(format!("{} waypoints but {} rows of magnitudes", rows.len(), ks.len())));
    }
    for (i, k) in ks.iter().enumerate() {
        if let Some(j) = k.iter().position(|&x| !(x > 0.0)) {
            return Err(invalid_input(format!("magnitudes[{i}, {j}] must be > 0, got {}", k[j])));
        }
    }
    let ws = rows
        .iter()
        .enumerate()
        .map(|(i, &[x, y, h])| Pose::new(x, y, h).map_err(|e| invalid_input(format!("waypoints[{i}]: {e}"))))
        .collect::<PyResult<Vec<_>>>()?;
    let m = ws.len();
    let mut headings = limits::with_capacity::<f64>("waypoints", m)?;
    let mut flat = limits::with_capacity::<f64>("magnitudes", 4 * m)?;
    let mut ok = limits::with_capacity::<bool>("waypoints", m)?;
    let out = py.detach(|| guarded(|| g2::g2_chains(&a, &ws, &b, &ks, kappa_a)))?;
    for (i, r) in out.into_iter().enumerate() {
        let (h, k, good) = match r {
            Some((h, k)) => (h, k, true),
            None => (ws[i].heading, ks[i], false),
        };
        headings.push(h);
        flat.extend_from_slice(&k);
        ok.push(good);
    }
    Ok((PyArray1::from_vec(py, headings), PyArray1::from_vec(py, flat).reshape([m, 4])?, PyArray1::from_vec(py, ok)))
}

/// The tangent magnitudes ``(k0, k1)`` (m) of the quintic ``start ->
/// goal`` that starts with signed curvature ``target`` (1/m): its start
/// magnitude tuned (the end one held), or, when no start magnitude reaches
/// it (its sign is the geometry's, and a straight start, 0, is reached by
/// none), its end magnitude solved for in closed form; each within a factor
/// 16 of the given one, the curve the one ``PHQuintic.from_poses`` returns.
/// None when neither exists.
#[pyfunction]
pub fn hold_start_curvature(
    py: Python<'_>,
    start: &Bound<'_, PyAny>,
    goal: &Bound<'_, PyAny>,
    k0: &Bound<'_, PyAny>,
    k1: &Bound<'_, PyAny>,
    target: &Bound<'_, PyAny>,
) -> PyResult<Option<(f64, f64)>> {
    let a = convert::pose(start, "start")?;
    let b = convert::pose(goal, "goal")?;
    let (m0, m1) = (convert::real(k0, "k0")?, convert::real(k1, "k1")?);
    for (name, k) in [("k0", m0), ("k1", m1)] {
        if !(k > 0.0) || !k.is_finite() {
            return Err(invalid_input(format!("{name} must be a finite magnitude > 0 (m), got {k}")));
        }
    }
    let kappa = convert::real(target, "target")?;
    if !kappa.is_finite() {
        return Err(invalid_input(format!("target must be a finite curvature (1/m), got {kappa}")));
    }
    if (a.position() - b.position()).norm() == 0.0 {
        return Err(invalid_input("goal must differ from start in position".to_string()));
    }
    py.detach(|| guarded(|| g2::hold_start_curvature(&a, &b, m0, m1, kappa)))
}
