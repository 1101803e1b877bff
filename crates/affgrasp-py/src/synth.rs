//! `synth`: a procedural object as numpy arrays.

use crate::convert::{points_to, F64Array2, I64Array1, I64Array2};
use crate::errors::{OrPyErr, SynthesisError};
use crate::geometry::faces_to;
use affgrasp_core::ObjectClass;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(synth, m)?)?;
    Ok(())
}

/// Vertices, faces, face affordance ids, face part indices and part names.
type SynthArrays<'py> = (F64Array2<'py>, I64Array2<'py>, Bound<'py, PyArray1<u8>>, I64Array1<'py>, Vec<&'static str>);

/// Generates instance `seed` of `class_name` in its nominal frame. Returns
/// `(vertices N×3, faces M×3, face_labels M uint8 affordance ids, face_parts M, part_names)`.
#[pyfunction]
fn synth<'py>(py: Python<'py>, class_name: &str, seed: u64) -> PyResult<SynthArrays<'py>> {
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
