//! `Detection` (per-point affordance scores, Algorithm 1 lines 1–11) and `Classification` (the
//! CO-CNN's class and z-orientation, lines 12–13) as frozen Python objects.

use crate::convert::points_to;
use affgrasp_core::{OrientationBin, Task};
use affgrasp_geometry::Point;
use affgrasp_pipeline::GraspRun;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use std::sync::Arc;

/// Where a [`Detection`]'s scores live: a detection of its own (`Pipeline.detect`), or the one
/// inside a grasp run (`GraspResult.detection`, shared, not copied).
#[derive(Clone)]
pub(crate) enum ScoresOf {
    Cloud(Arc<affgrasp_pipeline::Detection>),
    Run(Arc<GraspRun>),
}

impl ScoresOf {
    fn get(&self) -> &affgrasp_pipeline::Detection {
        match self {
            ScoresOf::Cloud(d) => d,
            ScoresOf::Run(run) => &run.detection,
        }
    }
}

/// Affordance scores of every observed point, for one task.
#[pyclass(module = "affgrasp", frozen)]
pub struct Detection {
    task: Task,
    threshold: f32,
    /// The observed cloud O.
    points: Arc<Vec<Point>>,
    scores: ScoresOf,
}

impl Detection {
    pub(crate) fn new(task: Task, threshold: f32, points: Arc<Vec<Point>>, scores: ScoresOf) -> Self {
        Detection { task, threshold, points, scores }
    }

    /// A_t per point: `affgrasp_pipeline::Detection::afforded`.
    fn afforded_points(&self) -> Vec<bool> {
        self.scores.get().afforded(self.task, self.threshold)
    }
}

#[pymethods]
impl Detection {
    /// The task `afforded` is about (one of `TASKS`).
    #[getter]
    fn task(&self) -> &'static str {
        self.task.name()
    }

    /// ε: a point affords the task when its score exceeds it.
    #[getter]
    fn threshold(&self) -> f32 {
        self.threshold
    }

    /// (N, 3) float64 observed points in metres: the given cloud, or a mesh's surface samples or
    /// partial view.
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points_to(py, &self.points)
    }

    /// (N, 5) float32 scores in [0, 1] of each point's voxel, columns in `TASKS` order.
    #[getter]
    fn scores<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        let per_point = &self.scores.get().point_scores;
        let flat: Vec<f32> = per_point.iter().flatten().copied().collect();
        Array2::from_shape_vec((per_point.len(), Task::ALL.len()), flat).expect("N×5 shape").into_pyarray(py)
    }

    /// (N,) bool A_t: `scores[:, TASKS.index(task)] > threshold`.
    #[getter]
    fn afforded<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        self.afforded_points().into_pyarray(py)
    }

    fn __len__(&self) -> usize {
        self.points.len()
    }

    fn __repr__(&self) -> String {
        let n = self.afforded_points().iter().filter(|&&a| a).count();
        format!("Detection(task={:?}, threshold={}, {n} of {} points afforded)", self.task.name(), self.threshold, self.points.len())
    }
}

/// The object's class and z-orientation as the CO-CNN sees them.
#[pyclass(module = "affgrasp", frozen)]
pub struct Classification {
    inner: affgrasp_detect::Classification,
}

impl Classification {
    pub(crate) fn new(inner: affgrasp_detect::Classification) -> Self {
        Classification { inner }
    }
}

#[pymethods]
impl Classification {
    /// The most probable class (one of `CLASSES`).
    #[getter]
    fn class_name(&self) -> &'static str {
        self.inner.class.name()
    }

    /// (10,) float32 class probabilities in `CLASSES` order.
    #[getter]
    fn class_probabilities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        self.inner.class_probabilities.clone().into_pyarray(py)
    }

    /// The most probable of the `ORIENTATION_BIN_COUNT` (36) z-orientation bins; bin k covers k·10°.
    #[getter]
    fn orientation_bin(&self) -> usize {
        self.inner.orientation.index()
    }

    /// The bin's angle about z in degrees (10 per bin), from the class's nominal frame.
    #[getter]
    fn orientation_deg(&self) -> f64 {
        self.inner.orientation.index() as f64 * OrientationBin::DEGREES_PER_BIN
    }

    /// (36,) float32 orientation-bin probabilities.
    #[getter]
    fn orientation_probabilities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        self.inner.orientation_probabilities.clone().into_pyarray(py)
    }

    /// The second most probable class and its probability.
    #[getter]
    fn runner_up(&self) -> (&'static str, f32) {
        let (class, p) = self.inner.runner_up();
        (class.name(), p)
    }

    /// The orientation with its 180° ambiguity explicit: `[(bin, p), (bin, p)]`, the bin read and
    /// the best bin of the opposite half circle, each with its half's probability; `[]` for a
    /// rotationally symmetric class.
    #[getter]
    fn orientation_candidates(&self) -> Vec<(usize, f32)> {
        self.inner.orientation_candidates().into_iter().flatten().map(|o| (o.bin.index(), o.probability)).collect()
    }

    fn __repr__(&self) -> String {
        let p = self.inner.class_probabilities.get(self.inner.class.index()).copied().unwrap_or(f32::NAN);
        format!("Classification(class_name={:?}, p={p:.3}, orientation_bin={})", self.inner.class.name(), self.inner.orientation.index())
    }
}
