//! `Pipeline.batch`, `Pipeline.batch_jobs` and `Pipeline.batch_row`: the command-line batch on
//! a loaded pipeline, and its two halves for a distributed runner (`affgrasp.ray`): the job's
//! rows planned once on the driver, each row computed on a worker — the same rows, bit for bit
//! apart from the timings.

use crate::errors::OrPyErr;
use crate::evaluation::StopOn;
use crate::interrupt::interruptible;
use affgrasp_batch::{
    grasp_row, parse_seeds, plan_jobs, resolve_inputs, settings_fingerprint, weights_digest, BatchConfig, BatchJob, RowKey, TaskSelection,
};
use affgrasp_core::{ObjectClass, Task};
use affgrasp_eval::NoProgress;
use affgrasp_robot::ObjectPlacement;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use std::path::PathBuf;

/// `inputs`: one string or path, or a list of them (folders, manifests, globs, files).
pub(super) fn inputs_of(value: &Bound<'_, PyAny>) -> PyResult<Vec<String>> {
    if let Ok(one) = value.extract::<PathBuf>() {
        return Ok(vec![one.display().to_string()]);
    }
    let many: Vec<PathBuf> = value.extract().map_err(|_| PyTypeError::new_err("inputs must be a path or a list of paths"))?;
    Ok(many.iter().map(|p| p.display().to_string()).collect())
}

/// `seeds`: `"0-3"`-style text, one int, or a list of ints (`None`: seed 0).
pub(super) fn seeds_of(value: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<u64>> {
    let Some(value) = value else { return Ok(vec![0]) };
    if let Ok(text) = value.extract::<String>() {
        return parse_seeds(&text).py_err();
    }
    if let Ok(one) = value.extract::<u64>() {
        return Ok(vec![one]);
    }
    value.extract::<Vec<u64>>().map_err(|_| PyTypeError::new_err("seeds must be text such as '0-3', an int or a list of ints"))
}

/// `tasks`: `"afforded"`, `"all"`, `"cut,poke"`, or a list of task names (`None`: afforded).
pub(super) fn tasks_of(value: Option<&Bound<'_, PyAny>>) -> PyResult<TaskSelection> {
    let Some(value) = value else { return Ok(TaskSelection::Afforded) };
    if let Ok(text) = value.extract::<String>() {
        return text.parse().py_err();
    }
    let names: Vec<String> =
        value.extract().map_err(|_| PyTypeError::new_err("tasks must be 'afforded', 'all', 'cut,poke' or a list of task names"))?;
    Ok(TaskSelection::Tasks(names.iter().map(|n| n.parse::<Task>()).collect::<Result<_, _>>().py_err()?))
}

impl super::Pipeline {
    /// `Pipeline.batch`: [`affgrasp_batch::run_batch`]; the report as JSON text.
    pub(super) fn run_batch_json(&self, py: Python<'_>, config: BatchConfig) -> PyResult<String> {
        interruptible(py, |cancel| {
            let pipeline = self.stoppable(self.inner.config().clone(), cancel)?;
            let report = affgrasp_batch::run_batch(&pipeline, &config, &StopOn(cancel)).py_err()?;
            Ok(report.to_json(false))
        })
    }

    /// `Pipeline.batch_jobs`: the job's rows to compute, in order, as JSON text.
    pub(super) fn batch_jobs_json(&self, py: Python<'_>, inputs: Vec<String>, tasks: TaskSelection, seeds: Vec<u64>) -> PyResult<String> {
        let jobs = py.detach(|| {
            let objects = resolve_inputs(&inputs)?;
            plan_jobs(&self.inner, &objects, &tasks, &seeds, &NoProgress)
        });
        let jobs: Vec<serde_json::Value> = jobs
            .py_err()?
            .iter()
            .map(
                |job| serde_json::json!({"input": job.key.input, "task": job.key.task, "seed": job.key.seed, "true_class": job.true_class}),
            )
            .collect();
        Ok(serde_json::Value::Array(jobs).to_string())
    }

    /// `Pipeline.batch_row`: one row as JSON text.
    pub(super) fn batch_row_json(
        &self,
        py: Python<'_>,
        key: RowKey,
        true_class: Option<ObjectClass>,
        placement: Option<ObjectPlacement>,
    ) -> PyResult<String> {
        let job = BatchJob { path: PathBuf::from(&key.input), key, true_class };
        interruptible(py, |cancel| {
            let pipeline = self.stoppable(self.inner.config().clone(), cancel)?;
            let weights = self.weights_digest.get_or_init(|| weights_digest(&self.inner));
            let fingerprint = settings_fingerprint(weights, pipeline.config(), placement, false);
            Ok(grasp_row(&pipeline, &job, placement, None, &fingerprint).py_err()?.to_json_line())
        })
    }
}
