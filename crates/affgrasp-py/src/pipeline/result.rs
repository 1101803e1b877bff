//! `GraspResult` and `SettleResult`: everything one `Pipeline.plan` / `Pipeline.grasp` call
//! produced, as frozen Python objects whose getters build fresh numpy arrays.

use super::detection::{Classification, Detection};
use crate::convert::points_to;
use affgrasp_geometry::Point;
use affgrasp_pipeline::{CollisionSource, GraspRun};
use affgrasp_planner::Grasp;
use affgrasp_sim::SettleReport;
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The seven SDH joints in the order of `GraspResult.joints` (`HandJoints::to_array`).
pub(crate) const JOINT_NAMES: [&str; 7] =
    ["swivel", "finger1_proximal", "finger1_distal", "finger2_proximal", "finger2_distal", "thumb_proximal", "thumb_distal"];

/// Seconds spent outside `affgrasp_pipeline` in one call.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct CallTimings {
    /// Reading the file and building the observation (sampling, rendering, normals, shell).
    pub observe_s: f64,
    /// Writing the MCAP log (0 without `log`).
    pub log_s: f64,
    /// The whole call, GIL released.
    pub total_s: f64,
}

/// One grasp query's result.
#[pyclass(module = "affgrasp", frozen)]
pub struct GraspResult {
    run: GraspRun,
    /// The observed cloud O (the planner's points are a subsample).
    points: Vec<Point>,
    collision_source: CollisionSource,
    call: CallTimings,
}

impl GraspResult {
    pub(crate) fn new(run: GraspRun, points: Vec<Point>, collision_source: CollisionSource, call: CallTimings) -> Self {
        GraspResult { run, points, collision_source, call }
    }

    fn grasp(&self) -> Option<&Grasp> {
        self.run.grasp()
    }
}

fn vec3<'py>(py: Python<'py>, v: &nalgebra::Vector3<f64>) -> Bound<'py, PyArray1<f64>> {
    Array1::from(vec![v.x, v.y, v.z]).into_pyarray(py)
}

#[pymethods]
impl GraspResult {
    /// Whether the planner found a grasp.
    #[getter]
    fn found(&self) -> bool {
        self.grasp().is_some()
    }

    /// `"found"`, or why no grasp came out.
    #[getter]
    fn reason(&self) -> String {
        self.run.reason()
    }

    #[getter]
    fn task(&self) -> &'static str {
        self.run.task.name()
    }

    /// The CO-CNN's class (one of `CLASSES`).
    #[getter]
    fn class_name(&self) -> &'static str {
        self.run.classification.class.name()
    }

    /// The CO-CNN's z-orientation bin (0..36, 10° each).
    #[getter]
    fn orientation_bin(&self) -> usize {
        self.run.classification.orientation.index()
    }

    /// The whole classification, probabilities included.
    #[getter]
    fn classification(&self) -> Classification {
        Classification::new(self.run.classification.clone())
    }

    /// The per-point affordance scores of the observed cloud for this task.
    #[getter]
    fn detection(&self) -> Detection {
        Detection::new(self.run.task, self.run.epsilon, self.points.clone(), self.run.detection.point_scores.clone())
    }

    /// The affordance threshold ε of A_t (not to be confused with the grasp quality `epsilon`).
    #[getter]
    fn affordance_threshold(&self) -> f32 {
        self.run.epsilon
    }

    /// The grasp's Ferrari–Canny ε (> 0: force closure), None without a grasp.
    #[getter]
    fn epsilon(&self) -> Option<f64> {
        self.grasp().map(|g| g.epsilon)
    }

    /// (3, 3) contact positions (finger 1, finger 2, thumb), None without a grasp.
    #[getter]
    fn contacts<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.grasp().map(|g| points_to(py, &g.targets.map(|t| t.position)))
    }

    /// (3, 3) outward surface normals at the contacts, None without a grasp.
    #[getter]
    fn contact_normals<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.grasp().map(|g| crate::convert::vectors_to(py, &g.targets.map(|t| t.normal.into_inner())))
    }

    /// (3,) int64 rows of `planner_points` that the fingertips touch, None without a grasp.
    #[getter]
    fn contact_indices<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<i64>>> {
        self.grasp().map(|g| g.contacts.map(|i| i as i64).to_vec().into_pyarray(py))
    }

    /// (7,) hand joint angles in radians, in `JOINT_NAMES` order, None without a grasp.
    #[getter]
    fn joints<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.grasp().map(|g| g.joints.to_array().to_vec().into_pyarray(py))
    }

    /// (4, 4) homogeneous palm pose in the object frame, None without a grasp.
    #[getter]
    fn palm_pose<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.grasp().map(|g| {
            let m = g.palm_pose.to_homogeneous();
            Array2::from_shape_fn((4, 4), |(i, j)| m[(i, j)]).into_pyarray(py)
        })
    }

    /// (3,) the grasp's approach direction e (the palm normal), None without a grasp.
    #[getter]
    fn approach<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.grasp().map(|g| vec3(py, &g.approach.into_inner()))
    }

    /// ∠(a, e) in degrees between D's axis and the grasp's approach, None without a grasp.
    #[getter]
    fn approach_error_deg(&self) -> Option<f64> {
        self.run.approach_error_deg()
    }

    /// (3,) D's axis a, None when the class does not afford the task.
    #[getter]
    fn preferred_approach<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.run.approach.as_ref().map(|d| vec3(py, &d.direction.into_inner()))
    }

    /// θ, D's half-angle in degrees, None when the class does not afford the task.
    #[getter]
    fn approach_tolerance_deg(&self) -> Option<f64> {
        self.run.approach.as_ref().map(|d| d.tolerance_deg)
    }

    /// Whether every contact lies in O_t, None without a grasp.
    #[getter]
    fn contacts_in_allowed_region(&self) -> Option<bool> {
        self.run.contacts_in_allowed_region()
    }

    /// Whether the KR5 arm reaches the palm pose above the table, None without a grasp.
    #[getter]
    fn arm_reachable(&self) -> Option<bool> {
        self.grasp().map(|g| g.arm.reachable)
    }

    /// (6,) KR5 joints A1…A6 in radians (of the closest configuration when unreachable), None
    /// without a grasp.
    #[getter]
    fn arm_joints<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.grasp().map(|g| g.arm.joints.to_vec().into_pyarray(py))
    }

    /// The fingertip IK residual R in metres, None without a grasp.
    #[getter]
    fn ik_residual_m(&self) -> Option<f64> {
        self.grasp().map(|g| g.residual)
    }

    /// (M, 3) the planner's contact candidates: an even subsample of the observed cloud.
    #[getter]
    fn planner_points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let pts: Vec<Point> = self.run.planner_points.iter().filter_map(|&i| self.points.get(i).copied()).collect();
        points_to(py, &pts)
    }

    /// (M,) int64 rows of the observed cloud (`detection.points`) that `planner_points` are.
    #[getter]
    fn planner_indices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        self.run.planner_points.iter().map(|&i| i as i64).collect::<Vec<i64>>().into_pyarray(py)
    }

    /// (M,) bool A_t per planner point.
    #[getter]
    fn affords<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        self.run.affords.clone().into_pyarray(py)
    }

    /// (M,) bool O_t per planner point: where the fingertips may go. Empty (0,) when the
    /// detected class does not afford the task.
    #[getter]
    fn allowed<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        self.run.allowed.clone().into_pyarray(py)
    }

    /// What the planner kept the hand out of: `"mesh"` (a full view of a mesh) or
    /// `"voxel_shell"` (a partial view or a cloud).
    #[getter]
    fn collision_source(&self) -> &'static str {
        match self.collision_source {
            CollisionSource::Mesh => "mesh",
            CollisionSource::VoxelShell => "voxel_shell",
        }
    }

    /// Seconds per stage: observe, voxelize, detect, classify, constraints, plan, settle (0
    /// without physics), log (0 without a log) and total (the whole call).
    #[getter]
    fn timings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let t = &self.run.timings;
        let d = PyDict::new(py);
        for (k, v) in [
            ("observe", self.call.observe_s),
            ("voxelize", t.voxelize_s),
            ("detect", t.detect_s),
            ("classify", t.classify_s),
            ("constraints", t.constraints_s),
            ("plan", t.plan_s),
            ("settle", t.settle_s),
            ("log", self.call.log_s),
            ("total", self.call.total_s),
        ] {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// The physics check (`Pipeline.grasp` with a grasp found), else None.
    #[getter]
    fn settle(&self) -> Option<SettleResult> {
        self.run.settle.as_ref().map(SettleResult::new)
    }

    fn __repr__(&self) -> String {
        let quality = self.epsilon().map_or("None".to_string(), |e| format!("{e:.4}"));
        let held = self.run.settle.as_ref().map_or("None", |s| if s.success { "True" } else { "False" });
        format!(
            "GraspResult(task={:?}, class_name={:?}, found={}, reason={:?}, epsilon={quality}, held={held})",
            self.task(),
            self.class_name(),
            if self.found() { "True" } else { "False" },
            self.reason()
        )
    }
}

/// The rapier settling check of a planned grasp.
#[pyclass(module = "affgrasp", frozen)]
pub struct SettleResult {
    /// The report without its frames (those are for the log).
    report: SettleReport,
}

impl SettleResult {
    fn new(report: &SettleReport) -> Self {
        SettleResult { report: SettleReport { frames: Vec::new(), ..report.clone() } }
    }
}

#[pymethods]
impl SettleResult {
    /// Closing put at least two fingers on the object and every later phase held it.
    #[getter]
    fn success(&self) -> bool {
        self.report.success
    }

    /// The largest drift of the object's centre of mass in the palm frame after closing (m).
    #[getter]
    fn drift_m(&self) -> f64 {
        self.report.drift_m
    }

    /// The largest rotation of the object relative to the palm after closing (degrees).
    #[getter]
    fn rotation_deg(&self) -> f64 {
        self.report.rotation_deg
    }

    /// Fingers pushing on the object at the end of closing.
    #[getter]
    fn fingers_in_contact(&self) -> usize {
        self.report.fingers_in_contact
    }

    /// (3,) contact force of each finger at the end of closing (N).
    #[getter]
    fn finger_forces_n<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.report.finger_forces_n.to_vec().into_pyarray(py)
    }

    /// The simulated object's mass (kg).
    #[getter]
    fn object_mass_kg(&self) -> f64 {
        self.report.object_mass_kg
    }

    /// One dict per phase (`close`, the six gravity directions, `shake`): name, drift_m,
    /// rotation_deg, max_drift_m, max_rotation_deg, held.
    #[getter]
    fn phases<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.report
            .phases
            .iter()
            .map(|p| {
                let d = PyDict::new(py);
                d.set_item("name", p.name)?;
                d.set_item("drift_m", p.drift_m)?;
                d.set_item("rotation_deg", p.rotation_deg)?;
                d.set_item("max_drift_m", p.max_drift_m)?;
                d.set_item("max_rotation_deg", p.max_rotation_deg)?;
                d.set_item("held", p.held)?;
                Ok(d)
            })
            .collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "SettleResult(success={}, drift_m={:.4}, rotation_deg={:.1}, fingers_in_contact={})",
            if self.report.success { "True" } else { "False" },
            self.report.drift_m,
            self.report.rotation_deg,
            self.report.fingers_in_contact
        )
    }
}
