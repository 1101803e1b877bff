//! A grasp query on a file as the command-line tool and the benchmarks run it: observe, plan,
//! settle, log, report.

use crate::{log_run, GraspReport, GraspRequest, GraspRun, Observation, Pipeline, PipelineError, SceneFile};
use affgrasp_log::{LogError, McapLogger};
use affgrasp_scene::Pick;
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
        let mut observation = Observation::from_file(input, request.view, self.config().shell_voxel)?;
        observation.placement = request.placement;
        let observe_s = started.elapsed().as_secs_f64();
        let run = self.grasp(&observation, request.task, request.seed)?;
        let clock = Instant::now();
        if let Some(path) = request.log {
            self.write_log(path, &observation, &run)?;
        }
        let log_s = clock.elapsed().as_secs_f64();
        let report = GraspReport::new(request, &run, observe_s, log_s, started.elapsed().as_secs_f64());
        Ok((run, report))
    }
}

impl Pipeline {
    /// [`Self::grasp_file`] on a scene: the table found, the object `pick` names cut out of it
    /// ([`Observation::of_scene`], the table's RANSAC seeded by `request.seed`), its hidden side
    /// completed ([`Self::completed`]), and grasped on the table found. `request.input` is reported as the input; `request.view` and
    /// `request.placement` do not apply (the camera saw where the object is).
    pub fn grasp_scene_file(
        &self,
        request: &GraspRequest<'_>,
        scene: &SceneFile<'_>,
        pick: Pick,
    ) -> Result<(GraspRun, GraspReport), PipelineError> {
        let started = Instant::now();
        let (points, camera) = scene.read()?;
        let (seen, _) = Observation::of_scene(&points, camera.as_ref(), pick, self.config().shell_voxel, request.seed)?;
        let observation = self.completed(&seen)?;
        let observe_s = started.elapsed().as_secs_f64();
        let run = self.grasp(&observation, request.task, request.seed)?;
        let clock = Instant::now();
        if let Some(path) = request.log {
            self.write_log(path, &observation, &run)?;
        }
        let log_s = clock.elapsed().as_secs_f64();
        let request = GraspRequest { placement: Some(run.placement), ..*request };
        let report = GraspReport::new(&request, &run, observe_s, log_s, started.elapsed().as_secs_f64());
        Ok((run, report))
    }

    /// `observation` (one camera's view of an object on the table) with its hidden side completed
    /// by the symmetry of the class the CO-CNN reads in it ([`Observation::completed`]).
    pub fn completed(&self, observation: &Observation) -> Result<Observation, PipelineError> {
        let class = self.classify(&observation.cloud)?.class;
        observation.completed(class, self.config().shell_voxel)
    }

    /// Writes everything `run` holds about `observation` as an MCAP log at `path` ([`log_run`]),
    /// creating the log's folder when it is missing.
    pub fn write_log(&self, path: &Path, observation: &Observation, run: &GraspRun) -> Result<(), PipelineError> {
        if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)
                .map_err(|source| LogError::Io { path: format!("{} (the log's folder)", dir.display()), source })?;
        }
        let mut log = McapLogger::create(path)?;
        log_run(&mut log, observation, run, self.robot(), self.config().settle.open_rad)?;
        log.save()?;
        Ok(())
    }
}
