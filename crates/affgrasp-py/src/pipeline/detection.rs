//! `Detection` (per-point affordance scores, Algorithm 1 lines 1–11) and `Classification` (the
//! CO-CNN's class and z-orientation, lines 12–13) as frozen Python objects.

use crate::convert::points_to;
use affgrasp_core::Task;
use affgrasp_geometry::Point;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

/// Affordance scores of every observed point.
#[pyclass(module = "affgrasp", frozen)]
pub struct Detection {
    task: Task,
    threshold: f32,
    points: Vec<Point>,
    /// `score(GET-VOXEL(p), ·)` per point, in `Task::ALL` order.
    scores: Vec<[f32; 5]>,
}

impl Detection {
    pub(crate) fn new(task: Task, threshold: f32, points: Vec<Point>, scores: Vec<[f32; 5]>) -> Self {
        Detection { task, threshold, points, scores }
    }
}

#[pymethods]
impl Detection {
    /// The task `afforded` is about.
    #[getter]
    fn task(&self) -> &'static str {
        self.task.name()
    }

    /// ε: a point affords the task when its score exceeds it.
    #[getter]
    fn threshold(&self) -> f32 {
        self.threshold
    }

    /// The observed points (N, 3): the given cloud, or a mesh's surface samples or partial view.
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points_to(py, &self.points)
    }

    /// (N, 5) float32 scores of each point's voxel, columns in `TASKS` order.
    #[getter]
    fn scores<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        let flat: Vec<f32> = self.scores.iter().flatten().copied().collect();
        Array2::from_shape_vec((self.scores.len(), Task::ALL.len()), flat).expect("N×5 shape").into_pyarray(py)
    }

    /// (N,) bool: A_t(p) = score(p, task) > threshold.
    #[getter]
    fn afforded<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        let t = self.task.index();
        self.scores.iter().map(|s| s[t] > self.threshold).collect::<Vec<bool>>().into_pyarray(py)
    }

    fn __len__(&self) -> usize {
        self.points.len()
    }

    fn __repr__(&self) -> String {
        let t = self.task.index();
        let n = self.scores.iter().filter(|s| s[t] > self.threshold).count();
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

    /// The most probable of the 36 z-orientation bins (bin k covers k·10°).
    #[getter]
    fn orientation_bin(&self) -> usize {
        self.inner.orientation.index()
    }

    /// The bin's angle about z, in degrees.
    #[getter]
    fn orientation_deg(&self) -> f64 {
        self.inner.orientation.index() as f64 * affgrasp_core::OrientationBin::DEGREES_PER_BIN
    }

    /// (36,) float32 orientation-bin probabilities.
    #[getter]
    fn orientation_probabilities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        self.inner.orientation_probabilities.clone().into_pyarray(py)
    }

    fn __repr__(&self) -> String {
        let p = self.inner.class_probabilities.get(self.inner.class.index()).copied().unwrap_or(f32::NAN);
        format!("Classification(class_name={:?}, p={p:.3}, orientation_bin={})", self.inner.class.name(), self.inner.orientation.index())
    }
}
