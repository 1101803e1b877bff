//! `synth`: a procedural object as numpy arrays.

use crate::convert::points_to;
use crate::errors::{OrPyErr, SynthesisError};
use crate::geometry::faces_to;
use affgrasp_core::ObjectClass;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(synth, m)?)?;
    m.add("CLASSES", ObjectClass::ALL.iter().map(|c| c.name()).collect::<Vec<_>>())?;
    m.add("TASKS", affgrasp_core::Task::ALL.iter().map(|t| t.name()).collect::<Vec<_>>())?;
    Ok(())
}

/// Generates instance `seed` of `class_name` in its nominal frame. Returns
/// `(vertices N×3, faces M×3, face_labels M uint8 affordance ids, face_parts M, part_names)`.
#[pyfunction]
#[allow(clippy::type_complexity)]
fn synth<'py>(
    py: Python<'py>,
    class_name: &str,
    seed: u64,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<i64>>, Bound<'py, PyArray1<u8>>, Bound<'py, PyArray1<i64>>, Vec<&'static str>)>
{
    let class: ObjectClass = class_name.parse().py_err()?;
    let object = py.detach(|| affgrasp_synth::generate(class, seed)).map_err(|e| SynthesisError::new_err(e.to_string()))?;
    let labels: Vec<u8> = object.face_affordances().iter().map(|a| a.id()).collect();
    let parts: Vec<i64> = object.face_parts.iter().map(|&p| p as i64).collect();
    Ok((
        points_to(py, object.mesh.vertices()),
        faces_to(py, object.mesh.faces()),
        labels.into_pyarray(py),
        parts.into_pyarray(py),
        object.parts.iter().map(|p| p.name).collect(),
    ))
}
