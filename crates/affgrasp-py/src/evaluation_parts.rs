//! `evaluate` in parts, for a distributed runner (`affgrasp.ray.evaluate`): `evaluation_parts`
//! lists the per-object work, `evaluate_part` measures one part, `assemble_evaluation` puts the
//! results back together into `evaluate`'s report — the same report, whichever way and in
//! whatever order the parts ran.

use crate::errors::{EvaluationError, OrPyErr};
use crate::interrupt::interruptible;
use crate::json::{from_py, json_to_py, to_py};
use affgrasp_eval::{
    assemble_evaluation as assemble, evaluation_parts as parts, run_evaluation_part, EvalConfig, EvalModels, EvalPart, EvalPartResult,
    NoProgress, Report,
};
use pyo3::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(evaluation_parts, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate_part, m)?)?;
    m.add_function(wrap_pyfunction!(assemble_evaluation, m)?)?;
    Ok(())
}

/// One part and what it measured, as they cross Python.
#[derive(Serialize, Deserialize)]
struct PartResult {
    part: EvalPart,
    result: EvalPartResult,
}

fn config(objects_per_class: u64, affordance_objects_per_class: u64, meshes: Option<PathBuf>) -> EvalConfig {
    EvalConfig { objects_per_class, affordance_objects_per_class, meshes: meshes.unwrap_or_else(super::evaluation::default_meshes) }
}

/// The evaluation's per-object work as parts of at most `part_size` objects:
/// `[{"phase", "first", "end"}, ...]`.
#[pyfunction]
#[pyo3(signature = (*, objects_per_class=1000, affordance_objects_per_class=100, part_size=50))]
fn evaluation_parts(
    py: Python<'_>,
    objects_per_class: u64,
    affordance_objects_per_class: u64,
    part_size: usize,
) -> PyResult<Bound<'_, PyAny>> {
    to_py(py, &parts(&config(objects_per_class, affordance_objects_per_class, None), part_size))
}

/// Measures one part with the networks of `weights`: `{"part": …, "result": …}` for
/// `assemble_evaluation`.
#[pyfunction]
#[pyo3(signature = (weights, part, *, objects_per_class=1000, affordance_objects_per_class=100))]
fn evaluate_part<'py>(
    py: Python<'py>,
    weights: PathBuf,
    part: &Bound<'py, PyAny>,
    objects_per_class: u64,
    affordance_objects_per_class: u64,
) -> PyResult<Bound<'py, PyAny>> {
    let part: EvalPart = from_py(py, part, "part", EvaluationError::new_err)?;
    let config = config(objects_per_class, affordance_objects_per_class, None);
    let result = interruptible(py, |cancel| {
        let models = EvalModels::load(&weights).py_err()?;
        run_evaluation_part(&models, &config, &part, &super::evaluation::StopOn(cancel)).py_err()
    })?;
    to_py(py, &PartResult { part, result })
}

/// `evaluate`'s report from every part's result (in any order), the real meshes of `meshes`
/// evaluated here; `out` writes its files. Returns report.json as a dict.
#[pyfunction]
#[pyo3(signature = (weights, results, *, objects_per_class=1000, affordance_objects_per_class=100, meshes=None, out=None))]
fn assemble_evaluation<'py>(
    py: Python<'py>,
    weights: PathBuf,
    results: &Bound<'py, PyAny>,
    objects_per_class: u64,
    affordance_objects_per_class: u64,
    meshes: Option<PathBuf>,
    out: Option<PathBuf>,
) -> PyResult<Bound<'py, PyAny>> {
    let results: Vec<PartResult> = from_py(py, results, "results", EvaluationError::new_err)?;
    let results: Vec<(EvalPart, EvalPartResult)> = results.into_iter().map(|r| (r.part, r.result)).collect();
    let config = config(objects_per_class, affordance_objects_per_class, meshes);
    let json = interruptible(py, |_| {
        let report = assemble(&EvalModels::load(&weights).py_err()?, &config, &results, &NoProgress).py_err()?;
        out.as_deref().map(|dir| report.write(dir)).transpose().py_err()?;
        Ok(report.to_json())
    })?;
    json_to_py(py, &json)
}
