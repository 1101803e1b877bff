//! A grasp query on a file as the command-line tool and the benchmarks run it: observe, plan,
//! settle, log, report.

use crate::{log_run, GraspReport, GraspRequest, GraspRun, Observation, Pipeline, PipelineError};
use affgrasp_log::McapLogger;
use std::path::Path;
use std::time::Instant;

impl Pipeline {
    /// Reads `request.input` ([`Observation::from_file`]), runs [`Pipeline::grasp`] with
    /// `request.seed`, writes the MCAP log if `request.log` names one, and returns the run with
    /// its report (`timings_s.total` covers observation to log, not loading the networks). The log's
    /// folder is created if it is missing.
    pub fn grasp_file(&self, request: &GraspRequest<'_>) -> Result<(GraspRun, GraspReport), PipelineError> {
        let started = Instant::now();
        let input = request
            .input
            .ok_or(PipelineError::InvalidInput { name: "request", reason: "grasp_file needs the path of a mesh or cloud file".into() })?;
        let observation = Observation::from_file(input, request.view, self.config().shell_voxel)?;
        let observe_s = started.elapsed().as_secs_f64();
        let run = self.grasp(&observation, request.task, request.seed)?;
        let clock = Instant::now();
        if let Some(path) = request.log {
            create_parent(path)?;
            let mut log = McapLogger::create(path)?;
            log_run(&mut log, &observation, &run, &self.robot().sdh)?;
            log.finish()?;
        }
        let log_s = clock.elapsed().as_secs_f64();
        let report = GraspReport::new(request, &run, observe_s, log_s, started.elapsed().as_secs_f64());
        Ok((run, report))
    }
}

/// Creates the folder `path` will be written in, if it has one that is missing.
fn create_parent(path: &Path) -> Result<(), PipelineError> {
    match path.parent().filter(|p| !p.as_os_str().is_empty()) {
        Some(dir) => std::fs::create_dir_all(dir).map_err(|e| PipelineError::File { path: dir.to_path_buf(), reason: e.to_string() }),
        None => Ok(()),
    }
}
