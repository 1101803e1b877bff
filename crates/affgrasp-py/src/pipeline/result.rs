//! `GraspResult` and `SettleResult`: everything one `Pipeline.plan` / `Pipeline.grasp` call
//! produced, as frozen Python objects. Every scalar they share with the grasp report
//! (`affgrasp_pipeline::GraspReport`, the document of `affgrasp grasp --json`) is read from it;
//! the arrays are built fresh by each getter.

use super::detection::{Classification, Detection, ScoresOf};
use crate::convert::points_to;
use affgrasp_geometry::Point;
use affgrasp_pipeline::{CollisionSource, GraspReport, GraspRun, SettleSummary};
use affgrasp_planner::Grasp;
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;

/// One grasp query's result.
#[pyclass(module = "affgrasp", frozen)]
pub struct GraspResult {
    run: Arc<GraspRun>,
    /// The report of the run: the single source of the scalars below and of `to_json`.
    report: GraspReport,
    /// The observed cloud O (the planner's points are a subsample).
    points: Arc<Vec<Point>>,
    collision_source: CollisionSource,
}

impl GraspResult {
    pub(crate) fn new(run: GraspRun, report: GraspReport, points: Vec<Point>, collision_source: CollisionSource) -> Self {
        GraspResult { run: Arc::new(run), report, points: Arc::new(points), collision_source }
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
        self.report.found
    }

    /// `"found"`, or why no grasp came out.
    #[getter]
    fn reason(&self) -> String {
        self.report.reason.clone()
    }

    /// The task asked (one of `TASKS`).
    #[getter]
    fn task(&self) -> &'static str {
        self.report.task.name()
    }

    /// The CO-CNN's class (one of `CLASSES`).
    #[getter]
    fn class_name(&self) -> &'static str {
        self.report.class.name()
    }

    /// The CO-CNN's z-orientation bin (0..36, 10° each).
    #[getter]
    fn orientation_bin(&self) -> usize {
        self.report.orientation_bin
    }

    /// The whole classification, probabilities included.
    #[getter]
    fn classification(&self) -> Classification {
        Classification::new(self.run.classification.clone())
    }

    /// The per-point affordance scores of the observed cloud for this task (threshold:
    /// `affordance_threshold`).
    #[getter]
    fn detection(&self) -> Detection {
        Detection::new(self.report.task, self.report.affordance_threshold, Arc::clone(&self.points), ScoresOf::Run(Arc::clone(&self.run)))
    }

    /// The affordance threshold ε of A_t (not to be confused with the grasp quality `epsilon`).
    #[getter]
    fn affordance_threshold(&self) -> f32 {
        self.report.affordance_threshold
    }

    /// The object's mass in kg as the grasp was checked against it and the physics check
    /// simulates it (density over the convex decomposition's volume, or the `mass` given); None
    /// when the class does not afford the task.
    #[getter]
    fn mass_kg(&self) -> Option<f64> {
        self.report.load.as_ref().map(|l| l.mass_kg)
    }

    /// The object's centre of mass (x, y, z metres, object frame), None as for `mass_kg`.
    #[getter]
    fn center_of_mass(&self) -> Option<(f64, f64, f64)> {
        self.report.load.as_ref().map(|l| (l.center_of_mass_m[0], l.center_of_mass_m[1], l.center_of_mass_m[2]))
    }

    /// The largest fraction of the SDH's finger torque limits that holding the object's weight
    /// takes while the arm lifts and carries it (at most 1: the planner's hold check); None without
    /// a grasp.
    #[getter]
    fn drive_load(&self) -> Option<f64> {
        self.report.grasp.as_ref().and_then(|g| g.drive_load)
    }

    /// The grasp's Ferrari–Canny ε (> 0: force closure), None without a grasp.
    #[getter]
    fn epsilon(&self) -> Option<f64> {
        self.report.epsilon
    }

    /// (3, 3) float64 contact positions in metres (finger 1, finger 2, thumb), None without a grasp.
    #[getter]
    fn contacts<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.grasp().map(|g| points_to(py, &g.targets.map(|t| t.position)))
    }

    /// (3, 3) float64 outward unit surface normals at the contacts, None without a grasp.
    #[getter]
    fn contact_normals<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.grasp().map(|g| crate::convert::vectors_to(py, &g.targets.map(|t| t.normal.into_inner())))
    }

    /// (3,) int64 rows of `planner_points` that the fingertips touch, None without a grasp.
    #[getter]
    fn contact_indices<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<i64>>> {
        self.grasp().map(|g| g.contacts.map(|i| i as i64).to_vec().into_pyarray(py))
    }

    /// (7,) float64 hand joint angles in radians, in `JOINT_NAMES` order, None without a grasp.
    #[getter]
    fn joints<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.grasp().map(|g| g.joints.to_array().to_vec().into_pyarray(py))
    }

    /// (4, 4) float64 homogeneous palm pose in the object frame (metres), None without a grasp.
    #[getter]
    fn palm_pose<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.grasp().map(|g| {
            let m = g.palm_pose.to_homogeneous();
            Array2::from_shape_fn((4, 4), |(i, j)| m[(i, j)]).into_pyarray(py)
        })
    }

    /// (3,) float64 unit approach direction e of the grasp (the palm normal), None without a grasp.
    #[getter]
    fn approach<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.grasp().map(|g| vec3(py, &g.approach.into_inner()))
    }

    /// ∠(a, e) in degrees between D's axis and the grasp's approach, None without a grasp.
    #[getter]
    fn approach_error_deg(&self) -> Option<f64> {
        self.report.approach_error_deg
    }

    /// (3,) float64 unit axis a of D, None when the class does not afford the task.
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
        self.report.contacts_in_allowed_region
    }

    /// Whether the KR5 reaches the grasp along a planned collision-free motion, None without a
    /// grasp.
    #[getter]
    fn arm_reachable(&self) -> Option<bool> {
        self.report.arm_reachable
    }

    /// (6,) float64 KR5 joints A1…A6 at the grasp in radians, None without a reached grasp.
    #[getter]
    fn arm_joints<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.report.arm.joints.map(|q| q.to_vec().into_pyarray(py))
    }

    /// The closed-form IK branch at the grasp (e.g. `front/elbow-up/wrist-positive`), None
    /// without a reached grasp.
    #[getter]
    fn ik_branch(&self) -> Option<String> {
        self.report.arm.ik_branch.clone()
    }

    /// Why the arm does not reach the grasp found, or, when it reaches none of the grasps found,
    /// the deepest contact at the one it came nearest; None otherwise.
    #[getter]
    fn arm_reason(&self) -> Option<String> {
        self.report.arm.reason.clone()
    }

    /// (N, 7) float64 the arm's timed path home → pre-grasp → grasp → lifted: each row
    /// `t` (s) then A1…A6 (rad); (0, 7) without a motion.
    #[getter]
    fn arm_path<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let path = &self.report.arm.path;
        let flat: Vec<f64> = path.iter().flat_map(|p| std::iter::once(p.t).chain(p.joints)).collect();
        Array2::from_shape_vec((path.len(), 7), flat).expect("seven values per waypoint").into_pyarray(py)
    }

    /// The part of the motion each row of `arm_path` ends: `transit`, `approach` or `lift`.
    #[getter]
    fn arm_path_phases(&self) -> Vec<String> {
        self.report.arm.path.iter().map(|p| p.phase.name().to_string()).collect()
    }

    /// Duration of the arm's timed path (s), None without a motion.
    #[getter]
    fn arm_duration_s(&self) -> Option<f64> {
        self.report.arm.duration_s
    }

    /// Joint-space length of the arm's path (rad), None without a motion.
    #[getter]
    fn arm_path_length_rad(&self) -> Option<f64> {
        self.report.arm.path_length_rad
    }

    /// Seconds spent planning the arm's motion (wall clock), None without a motion.
    #[getter]
    fn arm_planning_s(&self) -> Option<f64> {
        self.report.arm.planning_s
    }

    /// Where the object rests on the table: (x m, y m, yaw degrees).
    #[getter]
    fn object_pose(&self) -> (f64, f64, f64) {
        let p = &self.report.arm.object_pose;
        (p.x_m, p.y_m, p.yaw_deg)
    }

    /// How far D was tilted down from the nominal approach because the arm could not execute
    /// it with the object on the table (degrees; 0: not tilted).
    #[getter]
    fn approach_tilt_deg(&self) -> f64 {
        self.report.approach_tilt_deg
    }

    /// The fingertip IK residual R in metres, None without a grasp.
    #[getter]
    fn ik_residual_m(&self) -> Option<f64> {
        self.report.grasp.as_ref().map(|g| g.ik_residual_m)
    }

    /// (M, 3) float64 the planner's contact candidates: an even subsample of the observed cloud.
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
    /// without physics), log (0 without a log) and total (the whole call); the report's
    /// `timings_s` less `load`.
    #[getter]
    fn timings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let t = &self.report.timings_s;
        let d = PyDict::new(py);
        for (k, v) in [
            ("observe", t.observe),
            ("voxelize", t.voxelize),
            ("detect", t.detect),
            ("classify", t.classify),
            ("constraints", t.constraints),
            ("plan", t.plan),
            ("motion", t.motion),
            ("settle", t.settle),
            ("log", t.log),
            ("total", t.total),
        ] {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// The physics check (`Pipeline.grasp` with a grasp found), else None.
    #[getter]
    fn settle(&self) -> Option<SettleResult> {
        let summary = self.report.settle.as_ref()?;
        let forces = self.run.settle.as_ref().map_or([0.0; 3], |s| s.finger_forces_n);
        Some(SettleResult { summary: summary.clone(), finger_forces_n: forces })
    }

    /// The grasp report as one line of JSON: the document `affgrasp grasp --json` prints
    /// (docs/grasp-json.md), keys sorted.
    fn to_json(&self) -> String {
        self.report.to_json()
    }

    /// The grasp report (`to_json`) as a dict.
    fn report<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::json::json_to_py(py, &self.report.to_json())
    }

    fn __repr__(&self) -> String {
        let r = &self.report;
        let quality = r.epsilon.map_or("None".to_string(), |e| format!("{e:.4}"));
        let held = r.settle.as_ref().map_or("None", |s| if s.success { "True" } else { "False" });
        format!(
            "GraspResult(task={:?}, class_name={:?}, found={}, reason={:?}, epsilon={quality}, held={held})",
            r.task.name(),
            r.class.name(),
            if r.found { "True" } else { "False" },
            r.reason
        )
    }
}

/// The rapier settling check of a planned grasp: the report's `settle` section, and the
/// fingers' forces.
#[pyclass(module = "affgrasp", frozen)]
pub struct SettleResult {
    summary: SettleSummary,
    finger_forces_n: [f64; 3],
}

#[pymethods]
impl SettleResult {
    /// The whole protocol held: the lift, and every phase before and after it.
    #[getter]
    fn success(&self) -> bool {
        self.summary.success
    }

    /// The lift off the table held: the object rose ≥ 8 cm and stayed within 2 cm / 15° of its
    /// place in the hand; None for a check without the table.
    #[getter]
    fn lifted(&self) -> Option<bool> {
        self.summary.lift.map(|l| l.success)
    }

    /// How far the object's centre of mass rose in the lift (m), None without the table.
    #[getter]
    fn raised_m(&self) -> Option<f64> {
        self.summary.lift.map(|l| l.raised_m)
    }

    /// The largest drift of the object's centre of mass in the palm frame after closing (m).
    #[getter]
    fn drift_m(&self) -> f64 {
        self.summary.drift_m
    }

    /// The largest rotation of the object relative to the palm after closing (degrees).
    #[getter]
    fn rotation_deg(&self) -> f64 {
        self.summary.rotation_deg
    }

    /// Fingers pushing on the object at the end of closing (0..3).
    #[getter]
    fn fingers_in_contact(&self) -> usize {
        self.summary.fingers_in_contact
    }

    /// (3,) float64 contact force of each finger at the end of closing (N).
    #[getter]
    fn finger_forces_n<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.finger_forces_n.to_vec().into_pyarray(py)
    }

    /// The simulated object's mass (kg).
    #[getter]
    fn object_mass_kg(&self) -> f64 {
        self.summary.object_mass_kg
    }

    /// One dict per phase (`table settle`, `approach`, `close`, `lift`, the six gravity
    /// directions, `shake`): name, drift_m,
    /// rotation_deg, max_drift_m, max_rotation_deg, held.
    #[getter]
    fn phases<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.summary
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
        let s = &self.summary;
        format!(
            "SettleResult(success={}, drift_m={:.4}, rotation_deg={:.1}, fingers_in_contact={})",
            if s.success { "True" } else { "False" },
            s.drift_m,
            s.rotation_deg,
            s.fingers_in_contact
        )
    }
}
