//! `ferrari_canny`: the grasp quality ε on numpy contacts.

use crate::convert::{points_from, vectors_from};
use crate::errors::GraspQualityError;
use affgrasp_geometry::Point;
use affgrasp_quality::{Contact, QualityParams, WrenchSpace};
use numpy::PyReadonlyArray2;
use pyo3::prelude::*;

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(ferrari_canny, m)?)?;
    Ok(())
}

/// Ferrari–Canny ε of point contacts with Coulomb friction (L1 wrench space, the cone linearised
/// into `edges` edges). `points` and `normals` are k×3; `normals` are outward surface normals
/// (the contact force pushes along their negation). `center` defaults to the points' mean,
/// `torque_scale` to 1. Returns ε > 0 for force closure, ≤ 0 otherwise.
#[pyfunction]
#[pyo3(signature = (points, normals, *, mu=0.5, edges=8, torque_scale=None, center=None))]
fn ferrari_canny(
    py: Python<'_>,
    points: PyReadonlyArray2<'_, f64>,
    normals: PyReadonlyArray2<'_, f64>,
    mu: f64,
    edges: usize,
    torque_scale: Option<f64>,
    center: Option<[f64; 3]>,
) -> PyResult<f64> {
    let p = points_from(&points, "points")?;
    let n = vectors_from(&normals, "normals")?;
    if p.len() != n.len() {
        return Err(GraspQualityError::new_err(format!("{} points but {} normals", p.len(), n.len())));
    }
    let center = match center {
        Some(c) => Point::from(c),
        None if p.is_empty() => Point::origin(),
        None => Point::from(p.iter().map(|q| q.coords).sum::<nalgebra::Vector3<f64>>() / p.len() as f64),
    };
    let params =
        QualityParams { friction: mu, cone_edges: edges, torque_scale: torque_scale.unwrap_or(1.0), center, space: WrenchSpace::L1 };
    let contacts: Vec<Contact> = p.iter().zip(&n).map(|(q, m)| Contact::new(*q, *m)).collect();
    py.detach(|| affgrasp_quality::ferrari_canny(&contacts, &params)).map_err(|e| GraspQualityError::new_err(e.to_string()))
}
