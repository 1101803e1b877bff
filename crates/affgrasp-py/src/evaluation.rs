//! The evaluation and the benchmarks, as `affgrasp eval`, `bench-planner` and `bench-grasp` run
//! them: each returns its whole report as a dict (the `report.json` of the command) and can write
//! the same files. The GIL is released while they run, and Ctrl-C stops them
//! ([`crate::interrupt`]).

use crate::errors::OrPyErr;
use crate::interrupt::interruptible;
use crate::json::json_to_py;
use affgrasp_core::Cancel;
use affgrasp_eval::{
    run_evaluation, run_grasp_benchmark, run_planner_benchmark, EvalConfig, EvalModels, GraspBenchConfig, PlannerBenchConfig, Progress,
    Report,
};
use affgrasp_pipeline::Pipeline;
use affgrasp_planner::PlannerRobot;
use pyo3::prelude::*;
use std::path::PathBuf;

/// The paper's evaluation with the networks of `weights` (a folder with aff_cnn.json,
/// co_cnn_full.json, co_cnn_partial.json and co_cnn.json) and the real meshes of `meshes` (default
/// `../shared/meshes`); `out` writes report.json, report.md,
/// the plots and the threshold file there. Returns report.json as a dict.
#[pyfunction]
#[pyo3(signature = (weights, *, objects_per_class=1000, affordance_objects_per_class=100, meshes=None, out=None))]
fn evaluate<'py>(
    py: Python<'py>,
    weights: PathBuf,
    objects_per_class: u64,
    affordance_objects_per_class: u64,
    meshes: Option<PathBuf>,
    out: Option<PathBuf>,
) -> PyResult<Bound<'py, PyAny>> {
    let config = EvalConfig { objects_per_class, affordance_objects_per_class, meshes: meshes.unwrap_or_else(default_meshes) };
    let json = interruptible(py, |cancel| {
        let report = run_evaluation(&EvalModels::load(&weights).py_err()?, &config, &StopOn(cancel)).py_err()?;
        out.as_deref().map(|dir| report.write(dir)).transpose().py_err()?;
        Ok(report.to_json())
    })?;
    json_to_py(py, &json)
}

/// The planner alone on generated scenes with their true constraints, and (with `ablations`) the
/// Fig. 19 ablations. Returns the report with every run as a dict.
#[pyfunction]
#[pyo3(signature = (*, instances=2, rotations=2, seed=0, ablations=true))]
fn bench_planner(py: Python<'_>, instances: usize, rotations: usize, seed: u64, ablations: bool) -> PyResult<Bound<'_, PyAny>> {
    let config = PlannerBenchConfig { instances, rotations, seed, ablations, ..Default::default() };
    let json = interruptible(py, |cancel| {
        let robot = PlannerRobot::new().map_err(affgrasp_eval::EvalError::from).py_err()?;
        Ok(run_planner_benchmark(&config, &robot, &StopOn(cancel)).py_err()?.to_json())
    })?;
    json_to_py(py, &json)
}

/// The whole pipeline — the arm's motion and the physics check with the table included — on the
/// real meshes of `meshes` (default `../shared/meshes`; every afforded task, seeds `0..seeds`,
/// random turns) and on `instances` held-out generated objects per class, with and without the
/// task constraints, and with `arm_ablation` every run again with the arm checked only at the
/// end (bundled weights, or those of `weights`). `out` writes report.json and report.md there.
#[pyfunction]
#[pyo3(signature = (*, weights=None, meshes=None, seeds=4, instances=5, seed=0, arm_ablation=true, out=None))]
#[allow(clippy::too_many_arguments)]
fn bench_grasp(
    py: Python<'_>,
    weights: Option<PathBuf>,
    meshes: Option<PathBuf>,
    seeds: u64,
    instances: usize,
    seed: u64,
    arm_ablation: bool,
    out: Option<PathBuf>,
) -> PyResult<Bound<'_, PyAny>> {
    let config =
        GraspBenchConfig { meshes: meshes.unwrap_or_else(default_meshes), seeds, instances, seed, arm_ablation, ..Default::default() };
    let json = interruptible(py, |cancel| {
        let pipeline = match &weights {
            Some(dir) => Pipeline::load(dir),
            None => Pipeline::bundled(),
        }
        .py_err()?;
        let mut stoppable = pipeline.config().clone();
        stoppable.planner.cancel = Some(cancel.clone());
        let pipeline = pipeline.with_config(stoppable).py_err()?;
        let report = run_grasp_benchmark(&pipeline, &config, &StopOn(cancel)).py_err()?;
        out.as_deref().map(|dir| report.write(dir)).transpose().py_err()?;
        Ok(report.to_json())
    })?;
    json_to_py(py, &json)
}

/// Progress that nobody sees, and that stops the run when `cancel` goes up.
pub(crate) struct StopOn<'a>(pub(crate) &'a Cancel);

impl Progress for StopOn<'_> {
    fn phase(&self, _name: &str, _total: usize) {}
    fn advance(&self, _items: usize) {}
    fn cancelled(&self) -> bool {
        self.0.is_cancelled()
    }
}

/// `../shared/meshes`, where the project keeps its real test meshes (relative to the working
/// directory, as the command-line tool's default).
pub(crate) fn default_meshes() -> PathBuf {
    EvalConfig::default().meshes
}

/// A JSON document as Python objects.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(bench_planner, m)?)?;
    m.add_function(wrap_pyfunction!(bench_grasp, m)?)?;
    Ok(())
}
