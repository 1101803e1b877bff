//! One row of a batch: `affgrasp grasp` on the job's object, or the error it stopped with. The
//! command-line batch and the Ray workers of the Python package both compute rows here.

use crate::{BatchError, BatchJob, BatchRow, RowKey};
use affgrasp_pipeline::{GraspRequest, Pipeline, PipelineError, View};
use affgrasp_planner::PlannerError;
use affgrasp_robot::ObjectPlacement;
use std::path::Path;
use std::time::Instant;

/// The row of `job`: the pipeline on its object with the full view and planner seeded by the
/// job's seed, resting at `placement`, its MCAP log written to `log` if given; `fingerprint` is
/// [`crate::fingerprint`] of the same settings. A pipeline error on the object is the row's
/// error; only a cancelled planner is an error of the call ([`BatchError::Cancelled`]).
pub fn grasp_row(
    pipeline: &Pipeline,
    job: &BatchJob,
    placement: Option<ObjectPlacement>,
    log: Option<&Path>,
    fingerprint: &str,
) -> Result<BatchRow, BatchError> {
    let started = Instant::now();
    let key = &job.key;
    let request = GraspRequest { input: Some(&job.path), task: key.task, view: View::full(key.seed), seed: key.seed, log, placement };
    match pipeline.grasp_file(&request) {
        Ok((run, report)) => Ok(BatchRow::from_report(key, job.true_class, &report, &run.classification.class_probabilities, fingerprint)),
        Err(PipelineError::Planner(PlannerError::Cancelled)) => Err(BatchError::Cancelled),
        Err(error) => Ok(BatchRow::from_error(key, job.true_class, &error.to_string(), started.elapsed().as_secs_f64(), fingerprint)),
    }
}

/// `<file stem>-<8 hex digits of the path's hash>-<task>-<seed>.mcap`: readable, and distinct for
/// objects of the same name in different folders.
pub fn log_name(key: &RowKey) -> String {
    let stem = Path::new(&key.input).file_stem().and_then(|s| s.to_str()).unwrap_or("object");
    let stem: String = stem.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '-' }).collect();
    let hash = crate::fingerprint::sha256_hex(key.input.as_bytes());
    format!("{stem}-{}-{}-{}.mcap", &hash[..8], key.task, key.seed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use affgrasp_core::Task;

    #[test]
    fn log_names_differ_for_objects_of_the_same_name_in_different_folders() {
        let key = |input: &str| RowKey { input: input.into(), task: Task::Pour, seed: 2 };
        let (a, b) = (log_name(&key("a/mug.obj")), log_name(&key("b/mug.obj")));
        assert!(a.starts_with("mug-") && a.ends_with("-pour-2.mcap"), "{a}");
        assert_ne!(a, b);
    }
}
