//! `Pipeline`: the whole of Algorithm 1 (`affgrasp_pipeline`) on numpy arrays, meshes and files.
//! Every heavy step (reading, observing, the networks, the planner, physics, the log) runs with
//! the GIL released.

mod batch;
mod detection;
mod input;
mod result;
mod scene;

use crate::errors::OrPyErr;
use crate::interrupt::interruptible;
use affgrasp_core::{Cancel, Task};
use affgrasp_pipeline::{GraspReport, GraspRequest, Observation, TaskThresholds};
use affgrasp_robot::HandJoints;
use affgrasp_robot::ObjectPlacement;
use detection::{Classification, Detection, ScoresOf};
use input::{Object, ViewRequest};
use pyo3::exceptions::{PyFileNotFoundError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use result::{GraspResult, SettleResult};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Pipeline>()?;
    m.add_class::<Detection>()?;
    m.add_class::<Classification>()?;
    m.add_class::<GraspResult>()?;
    m.add_class::<SettleResult>()?;
    m.add("JOINT_NAMES", HandJoints::NAMES.to_vec())?;
    m.add("BATCH_ROW_COLUMNS", affgrasp_batch::row_columns())?;
    Ok(())
}

/// The loaded AFF-CNN and CO-CNN, the SDH/KR5 robot and the pipeline's parameters. Load once,
/// query many times; each query is deterministic in its seeds.
#[pyclass(module = "affgrasp", frozen)]
pub struct Pipeline {
    inner: affgrasp_pipeline::Pipeline,
    /// `affgrasp_batch::weights_digest` of `inner`, taken by the first `batch_row` (megabytes
    /// of weights hashed once, not once per row).
    weights_digest: std::sync::OnceLock<String>,
}

fn task_of(name: &str) -> PyResult<Task> {
    name.parse::<Task>().py_err()
}

/// `affordance_thresholds`: a float for every task, or a dict of every task's ε.
fn thresholds_of(value: &Bound<'_, PyAny>) -> PyResult<TaskThresholds> {
    if let Ok(epsilon) = value.extract::<f32>() {
        return TaskThresholds::uniform(epsilon).py_err();
    }
    let Ok(map) = value.extract::<BTreeMap<String, f32>>() else {
        return Err(PyTypeError::new_err("affordance_thresholds must be a float or a dict from task name to float"));
    };
    TaskThresholds::try_from(map).py_err()
}

/// `Pipeline.plan` or `Pipeline.grasp`.
#[derive(Clone, Copy, PartialEq)]
enum Physics {
    No,
    Settle,
}

#[pymethods]
impl Pipeline {
    /// The bundled weights (compiled into the module), or those of the folder `weights`
    /// (`aff_cnn.json`, `co_cnn.json`, `affordance_threshold.json`). `affordance_thresholds`
    /// replaces the ε per task that ships with the weights: one float for every task, or a dict
    /// from each of the five task names to its ε.
    #[new]
    #[pyo3(signature = (weights=None, *, affordance_thresholds=None))]
    fn new(py: Python<'_>, weights: Option<PathBuf>, affordance_thresholds: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        if let Some(dir) = &weights {
            if !dir.is_dir() {
                return Err(PyFileNotFoundError::new_err(format!("weights folder {} does not exist", dir.display())));
            }
        }
        let thresholds = affordance_thresholds.map(thresholds_of).transpose()?;
        let mut inner = py
            .detach(|| match &weights {
                Some(dir) => affgrasp_pipeline::Pipeline::load(dir),
                None => affgrasp_pipeline::Pipeline::bundled(),
            })
            .py_err()?;
        if let Some(affordance_thresholds) = thresholds {
            let config = affgrasp_pipeline::PipelineConfig { affordance_thresholds, ..inner.config().clone() };
            inner.set_config(config).py_err()?;
        }
        Ok(Pipeline { inner, weights_digest: std::sync::OnceLock::new() })
    }

    /// ε per task: a point affords a task when its score exceeds the task's ε.
    #[getter]
    fn affordance_thresholds(&self) -> BTreeMap<String, f32> {
        self.inner.config().affordance_thresholds.into()
    }

    /// T of the class calibration (`class_calibration.json`): the class log-probabilities are
    /// divided by it.
    #[getter]
    fn class_temperature(&self) -> f64 {
        self.inner.config().class_calibration.temperature()
    }

    /// Below this calibrated class probability a grasp result says the class is uncertain.
    #[getter]
    fn uncertain_class_below(&self) -> f32 {
        self.inner.config().uncertain_class_below
    }

    /// Affordance scores of every observed point for `task`. `mesh_or_points`: an (N, 3)
    /// float64 array (with optional `normals`), a `(vertices, faces)` pair or a mesh/cloud file;
    /// a mesh is observed by `seed`-ed surface samples, or with `partial` from a virtual camera
    /// at `viewpoint_on_sphere(view_seed)`.
    #[pyo3(signature = (mesh_or_points, task, *, normals=None, seed=0, partial=false, view_seed=0))]
    #[allow(clippy::too_many_arguments)]
    fn detect(
        &self,
        py: Python<'_>,
        mesh_or_points: &Bound<'_, PyAny>,
        task: &str,
        normals: Option<&Bound<'_, PyAny>>,
        seed: u64,
        partial: bool,
        view_seed: u64,
    ) -> PyResult<Detection> {
        let task = task_of(task)?;
        let object = Object::from_py(mesh_or_points, normals)?;
        let view = ViewRequest { seed, partial, view_seed };
        let shell = self.inner.config().shell_voxel;
        let (cloud, detection) = py.detach(|| {
            let cloud = object.observed_cloud(view, shell)?;
            let detection = self.inner.detect(&cloud).py_err()?;
            Ok::<_, PyErr>((cloud, detection))
        })?;
        let threshold = self.inner.config().affordance_thresholds.get(task);
        Ok(Detection::new(task, threshold, Arc::new(cloud.points().to_vec()), ScoresOf::Cloud(Arc::new(detection))))
    }

    /// The CO-CNN's class and z-orientation of the object, the mean of four quarter turns of its
    /// grid about z (the object and the options as for `detect`).
    #[pyo3(signature = (mesh_or_points, *, normals=None, seed=0, partial=false, view_seed=0))]
    fn classify(
        &self,
        py: Python<'_>,
        mesh_or_points: &Bound<'_, PyAny>,
        normals: Option<&Bound<'_, PyAny>>,
        seed: u64,
        partial: bool,
        view_seed: u64,
    ) -> PyResult<Classification> {
        let object = Object::from_py(mesh_or_points, normals)?;
        let view = ViewRequest { seed, partial, view_seed };
        let shell = self.inner.config().shell_voxel;
        let classification = py.detach(|| {
            let cloud = object.observed_cloud(view, shell)?;
            self.inner.classify(&cloud).py_err()
        })?;
        Ok(Classification::new(classification))
    }

    /// Algorithm 1 without physics: detection, classification, O_t and D, the fingertip
    /// planner seeded by `seed` (also the surface sampling's seed for a mesh). A class that does
    /// not afford the task, or no grasp found, is a result with `found == False` and a `reason`.
    /// `log` writes the run as an MCAP file (creating its folder). The object and the other
    /// options as for `detect`.
    #[pyo3(signature = (mesh_or_points, task, *, normals=None, seed=0, partial=false, view_seed=0, log=None, object_pose=None, mass=None, density=None))]
    #[allow(clippy::too_many_arguments)]
    fn plan(
        &self,
        py: Python<'_>,
        mesh_or_points: &Bound<'_, PyAny>,
        task: &str,
        normals: Option<&Bound<'_, PyAny>>,
        seed: u64,
        partial: bool,
        view_seed: u64,
        log: Option<PathBuf>,
        object_pose: Option<(f64, f64, f64)>,
        mass: Option<f64>,
        density: Option<f64>,
    ) -> PyResult<GraspResult> {
        let options = RunOptions {
            view: ViewRequest { seed, partial, view_seed },
            log,
            placement: placement(object_pose),
            load: LoadOverride { mass, density },
        };
        self.run(py, mesh_or_points, task, normals, options, Physics::No)
    }

    /// `plan` with the rapier check in the loop (`settle`): the candidates the arm reaches are
    /// simulated until one holds (`Pipeline::grasp`); the same arguments.
    #[pyo3(signature = (mesh_or_points, task, *, normals=None, seed=0, partial=false, view_seed=0, log=None, object_pose=None, mass=None, density=None))]
    #[allow(clippy::too_many_arguments)]
    fn grasp(
        &self,
        py: Python<'_>,
        mesh_or_points: &Bound<'_, PyAny>,
        task: &str,
        normals: Option<&Bound<'_, PyAny>>,
        seed: u64,
        partial: bool,
        view_seed: u64,
        log: Option<PathBuf>,
        object_pose: Option<(f64, f64, f64)>,
        mass: Option<f64>,
        density: Option<f64>,
    ) -> PyResult<GraspResult> {
        let options = RunOptions {
            view: ViewRequest { seed, partial, view_seed },
            log,
            placement: placement(object_pose),
            load: LoadOverride { mass, density },
        };
        self.run(py, mesh_or_points, task, normals, options, Physics::Settle)
    }

    /// `grasp` on a table-top scene: the table found, the object `pick` names cut out of it, its
    /// hidden side completed, and grasped where it stands on the table found
    /// (`Pipeline::grasp_scene_file`'s steps on arrays).
    #[pyo3(signature = (scene, task, *, camera_pose=None, intrinsics=None, pick=None, seed=0, log=None))]
    #[allow(clippy::too_many_arguments)]
    fn grasp_scene(
        &self,
        py: Python<'_>,
        scene: &Bound<'_, PyAny>,
        task: &str,
        camera_pose: Option<scene::PosePair>,
        intrinsics: Option<(f64, f64, f64, f64)>,
        pick: Option<&Bound<'_, PyAny>>,
        seed: u64,
        log: Option<PathBuf>,
    ) -> PyResult<GraspResult> {
        let task = task_of(task)?;
        let pose = camera_pose.map(scene::camera_pose).transpose()?;
        let pick = pick.map(scene::pick_of).transpose()?.unwrap_or(affgrasp_scene::Pick::Nearest);
        let (points, camera) = scene::scene_points(scene, intrinsics, pose)?;
        interruptible(py, |cancel| {
            let inner = &self.stoppable(self.inner.config().clone(), cancel)?;
            let started = Instant::now();
            let (seen, _) = Observation::of_scene(&points, camera.as_ref(), pick, inner.config().shell_voxel, seed).py_err()?;
            let observation = inner.completed(&seen).py_err()?;
            let observe_s = started.elapsed().as_secs_f64();
            let run = inner.grasp(&observation, task, seed).py_err()?;
            let clock = Instant::now();
            if let Some(path) = &log {
                inner.write_log(path, &observation, &run).py_err()?;
            }
            let log_s = if log.is_some() { clock.elapsed().as_secs_f64() } else { 0.0 };
            let request = GraspRequest {
                input: None,
                task,
                view: affgrasp_pipeline::View::full(seed),
                seed,
                log: log.as_deref(),
                placement: Some(run.placement),
            };
            let report = GraspReport::new(&request, &run, observe_s, log_s, started.elapsed().as_secs_f64());
            Ok(GraspResult::new(run, report, observation.cloud.points().to_vec(), observation.collision_source))
        })
    }

    /// `affgrasp batch` on this pipeline into the folder `out`: every (object, task, seed) of `inputs` (a path or a
    /// list: folders, manifests, globs, files) × `tasks` (`"afforded"`, the default, `"all"`,
    /// `"cut,poke"` or a list) × `seeds` (`"0-3"`, an int or a list; default 0) on `threads` workers (default: one per
    /// core), rows in `out/rows.jsonl` and `out/rows.parquet`, resumable; `object_pose=(x, y,
    /// yaw_deg)` for every object; `logs` writes an MCAP log per row. Returns summary.json as a
    /// dict. Ctrl-C stops it; the rows finished are kept.
    #[pyo3(signature = (inputs, out, *, tasks=None, seeds=None, threads=None, object_pose=None, logs=false))]
    #[allow(clippy::too_many_arguments)]
    fn batch<'py>(
        &self,
        py: Python<'py>,
        inputs: &Bound<'py, PyAny>,
        out: PathBuf,
        tasks: Option<&Bound<'py, PyAny>>,
        seeds: Option<&Bound<'py, PyAny>>,
        threads: Option<usize>,
        object_pose: Option<(f64, f64, f64)>,
        logs: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let config = affgrasp_batch::BatchConfig {
            inputs: batch::inputs_of(inputs)?,
            tasks: batch::tasks_of(tasks)?,
            seeds: batch::seeds_of(seeds)?,
            out,
            threads,
            placement: placement(object_pose),
            logs,
        };
        let json = self.run_batch_json(py, config)?;
        crate::json::json_to_py(py, &json)
    }

    /// The rows a batch of `inputs` × `tasks` × `seeds` computes, in order, each as a dict
    /// `{"input", "task", "seed", "true_class"}` for `batch_row` (objects without a manifest
    /// class are classified here when `tasks` is `"afforded"`).
    #[pyo3(signature = (inputs, *, tasks=None, seeds=None))]
    fn batch_jobs<'py>(
        &self,
        py: Python<'py>,
        inputs: &Bound<'py, PyAny>,
        tasks: Option<&Bound<'py, PyAny>>,
        seeds: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let json = self.batch_jobs_json(py, batch::inputs_of(inputs)?, batch::tasks_of(tasks)?, batch::seeds_of(seeds)?)?;
        crate::json::json_to_py(py, &json)
    }

    /// One row of a batch (a dict with the columns of rows.parquet): the grasp of the object in
    /// the file `input` for `task` with `seed`, `true_class` as a manifest gives it, resting at
    /// `object_pose`. Equal to the row `batch` writes for the same key, timings aside.
    #[pyo3(signature = (input, task, *, seed=0, true_class=None, object_pose=None))]
    fn batch_row<'py>(
        &self,
        py: Python<'py>,
        input: PathBuf,
        task: &str,
        seed: u64,
        true_class: Option<&str>,
        object_pose: Option<(f64, f64, f64)>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let key = affgrasp_batch::RowKey { input: input.display().to_string(), task: task_of(task)?, seed };
        let true_class = true_class.map(|c| c.parse::<affgrasp_core::ObjectClass>()).transpose().py_err()?;
        let json = self.batch_row_json(py, key, true_class, placement(object_pose))?;
        crate::json::json_to_py(py, &json)
    }

    fn __repr__(&self) -> String {
        let per_task: Vec<String> = self.affordance_thresholds().iter().map(|(task, e)| format!("'{task}': {e}")).collect();
        format!("Pipeline(affordance_thresholds={{{}}})", per_task.join(", "))
    }
}

/// How `plan` and `grasp` see the object, where it rests, its mass, and where the log goes.
struct RunOptions {
    view: ViewRequest,
    log: Option<PathBuf>,
    placement: Option<ObjectPlacement>,
    load: LoadOverride,
}

/// `mass=` (kg) or `density=` (kg/m³) instead of the pipeline's default density.
struct LoadOverride {
    mass: Option<f64>,
    density: Option<f64>,
}

/// `object_pose=(x, y, yaw_deg)` as a placement on the table.
fn placement(object_pose: Option<(f64, f64, f64)>) -> Option<ObjectPlacement> {
    object_pose.map(|(x, y, yaw)| ObjectPlacement::new(x, y, yaw))
}

impl Pipeline {
    /// The pipeline with `config`, its planner stopped by `cancel` (see [`interruptible`]).
    fn stoppable(&self, mut config: affgrasp_pipeline::PipelineConfig, cancel: &Cancel) -> PyResult<affgrasp_pipeline::Pipeline> {
        config.planner.cancel = Some(cancel.clone());
        self.inner.with_config(config).py_err()
    }

    fn run(
        &self,
        py: Python<'_>,
        mesh_or_points: &Bound<'_, PyAny>,
        task: &str,
        normals: Option<&Bound<'_, PyAny>>,
        options: RunOptions,
        physics: Physics,
    ) -> PyResult<GraspResult> {
        let task = task_of(task)?;
        let object = Object::from_py(mesh_or_points, normals)?;
        let RunOptions { view, log, placement, load } = options;
        let mut config = self.inner.config().clone();
        match load {
            LoadOverride { mass: Some(_), density: Some(_) } => {
                return Err(PyValueError::new_err("give the object's mass or its density, not both"))
            }
            LoadOverride { mass, density } => {
                config.settle.mass_kg = mass;
                config.settle.density = density.unwrap_or(config.settle.density);
            }
        }
        interruptible(py, |cancel| {
            let inner = &self.stoppable(config, cancel)?;
            let started = Instant::now();
            let mut observation = object.observe(view, inner.config().shell_voxel)?;
            observation.placement = placement;
            let observe_s = started.elapsed().as_secs_f64();
            let run = match physics {
                Physics::No => inner.plan(&observation, task, view.seed),
                Physics::Settle => inner.grasp(&observation, task, view.seed),
            }
            .py_err()?;
            let clock = Instant::now();
            if let Some(path) = &log {
                inner.write_log(path, &observation, &run).py_err()?;
            }
            let log_s = if log.is_some() { clock.elapsed().as_secs_f64() } else { 0.0 };
            let request = GraspRequest { input: object.path(), task, view: view.view(), seed: view.seed, log: log.as_deref(), placement };
            let report = GraspReport::new(&request, &run, observe_s, log_s, started.elapsed().as_secs_f64());
            Ok(GraspResult::new(run, report, observation.cloud.points().to_vec(), observation.collision_source))
        })
    }
}
