//! [`BatchRow`]: one (object, task, seed) of a batch as a flat record — the grasp report with
//! its nested parts spread into columns, for JSON Lines and Parquet alike.

use affgrasp_core::{ObjectClass, Task};
use affgrasp_eval::FailureStage;
use affgrasp_pipeline::GraspReport;
use serde::{Deserialize, Serialize};

/// Version of [`BatchRow`]'s columns (bumped on any change of their names or meaning; a rerun
/// does not reuse rows of another version).
pub const BATCH_ROW_VERSION: u32 = 2;

/// What identifies a row: the object file, the task, the seed.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct RowKey {
    /// The object file, as the batch named it.
    pub input: String,
    /// The task.
    pub task: Task,
    /// The seed of the surface sampling and of the planner.
    pub seed: u64,
}

/// One grasp query of a batch. Columns without a value (no grasp, an error before the CO-CNN)
/// are `null`. The full document of one row is `affgrasp grasp INPUT --task TASK --seed SEED
/// --json` (with the batch's `--object-pose`), bit for bit apart from the timings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BatchRow {
    /// The object file, as the batch named it.
    pub input: String,
    /// The task.
    pub task: Task,
    /// The seed of the surface sampling and of the planner.
    pub seed: u64,
    /// The true class, where a manifest names it.
    pub true_class: Option<ObjectClass>,
    /// Whether the CO-CNN found the true class (`null` without a true class or a class read).
    pub class_correct: Option<bool>,
    /// The CO-CNN's class (`null` when the pipeline failed before reading it).
    pub class: Option<ObjectClass>,
    /// Its calibrated probability.
    pub class_probability: Option<f64>,
    /// The probability is below the pipeline's uncertainty threshold
    /// ([`affgrasp_pipeline::GraspReport::class_uncertain`]).
    pub class_uncertain: Option<bool>,
    /// The CO-CNN's calibrated probability of `bottle` (the ten sum to 1).
    pub p_bottle: Option<f64>,
    /// See `p_bottle`.
    pub p_can: Option<f64>,
    /// See `p_bottle`.
    pub p_hammer: Option<f64>,
    /// See `p_bottle`.
    pub p_knife: Option<f64>,
    /// See `p_bottle`.
    pub p_mug: Option<f64>,
    /// See `p_bottle`.
    pub p_pan: Option<f64>,
    /// See `p_bottle`.
    pub p_pen: Option<f64>,
    /// See `p_bottle`.
    pub p_screwdriver: Option<f64>,
    /// See `p_bottle`.
    pub p_spoon: Option<f64>,
    /// See `p_bottle`.
    pub p_wine_glass: Option<f64>,
    /// The CO-CNN's orientation bin about z (0..36).
    pub orientation_bin: Option<u64>,
    /// The bin's angle (degrees).
    pub orientation_deg: Option<f64>,
    /// A grasp was found (the arm reaches it and the physics check holds it).
    pub found: bool,
    /// `found`, or why not: the pipeline's reason, or the error that stopped it on this object.
    pub reason: String,
    /// The error the pipeline stopped with on this object (e.g. a malformed mesh), if any.
    pub error: Option<String>,
    /// Where the run stopped ([`FailureStage::name`]; judged from the report, the class against
    /// the true class where known, the task not judged): `held` for a grasp held through the
    /// whole protocol, `error` for a pipeline error.
    pub stage: String,
    /// Planner points that afford the task (A_t).
    pub afforded_points: Option<u64>,
    /// Planner points the fingers may touch (O_t).
    pub allowed_points: Option<u64>,
    /// The grasp's Ferrari–Canny ε.
    pub epsilon: Option<f64>,
    /// Whether every contact lies in O_t.
    pub contacts_in_allowed_region: Option<bool>,
    /// ∠(a, e) in degrees.
    pub approach_error_deg: Option<f64>,
    /// How far D was tilted down from the nominal approach (degrees).
    pub approach_tilt_deg: Option<f64>,
    /// The KR5 reaches the grasp along a planned collision-free motion.
    pub reached: bool,
    /// The closed-form IK branch at the grasp.
    pub ik_branch: Option<String>,
    /// Duration of the arm's timed motion home → lift (s).
    pub motion_duration_s: Option<f64>,
    /// The physics check lifted the object off the table and kept it in the hand.
    pub lifted: bool,
    /// The physics check held it through the whole protocol.
    pub held: bool,
    /// The object's largest drift in the palm after closing (metres).
    pub drift_m: Option<f64>,
    /// Its largest rotation relative to the palm after closing (degrees).
    pub rotation_deg: Option<f64>,
    /// Candidates simulated until one held (or all failed).
    pub physics_trials: u64,
    /// The object's mass the grasp was checked against (kg).
    pub mass_kg: Option<f64>,
    /// The palm's position in the object frame (metres).
    pub palm_x_m: Option<f64>,
    /// See `palm_x_m`.
    pub palm_y_m: Option<f64>,
    /// See `palm_x_m`.
    pub palm_z_m: Option<f64>,
    /// The palm's rotation in the object frame, a unit quaternion.
    pub palm_qx: Option<f64>,
    /// See `palm_qx`.
    pub palm_qy: Option<f64>,
    /// See `palm_qx`.
    pub palm_qz: Option<f64>,
    /// See `palm_qx`.
    pub palm_qw: Option<f64>,
    /// The SDH's joints (radians), in `HandJoints::NAMES` order.
    pub hand_swivel_rad: Option<f64>,
    /// See `hand_swivel_rad`.
    pub hand_finger1_proximal_rad: Option<f64>,
    /// See `hand_swivel_rad`.
    pub hand_finger1_distal_rad: Option<f64>,
    /// See `hand_swivel_rad`.
    pub hand_finger2_proximal_rad: Option<f64>,
    /// See `hand_swivel_rad`.
    pub hand_finger2_distal_rad: Option<f64>,
    /// See `hand_swivel_rad`.
    pub hand_thumb_proximal_rad: Option<f64>,
    /// See `hand_swivel_rad`.
    pub hand_thumb_distal_rad: Option<f64>,
    /// The KR5's joints A1 … A6 at the grasp (radians).
    pub arm_a1_rad: Option<f64>,
    /// See `arm_a1_rad`.
    pub arm_a2_rad: Option<f64>,
    /// See `arm_a1_rad`.
    pub arm_a3_rad: Option<f64>,
    /// See `arm_a1_rad`.
    pub arm_a4_rad: Option<f64>,
    /// See `arm_a1_rad`.
    pub arm_a5_rad: Option<f64>,
    /// See `arm_a1_rad`.
    pub arm_a6_rad: Option<f64>,
    /// Seconds reading and observing the input (wall clock, like every `*_s` timing).
    pub observe_s: f64,
    /// Seconds of VOXELIZE.
    pub voxelize_s: f64,
    /// Seconds of the AFF-CNN.
    pub detect_s: f64,
    /// Seconds of the CO-CNN.
    pub classify_s: f64,
    /// Seconds of O_t and D.
    pub constraints_s: f64,
    /// Seconds of the planner, the arm's motion planning included.
    pub plan_s: f64,
    /// Of that, the arm's.
    pub motion_s: f64,
    /// Seconds of the physics check.
    pub settle_s: f64,
    /// Seconds writing the MCAP log.
    pub log_s: f64,
    /// Seconds of the whole row.
    pub total_s: f64,
    /// The MCAP log written for this row, if the batch wrote logs.
    pub log: Option<String>,
    /// [`BATCH_ROW_VERSION`].
    pub row_version: u32,
    /// What the row was computed with: the weights, the pipeline's parameters, the placement
    /// ([`crate::fingerprint`]); a rerun with other ones recomputes the row.
    pub fingerprint: String,
    /// sha256 of the row's JSON with this field empty: a rerun reuses only rows that check.
    pub digest: String,
}

impl BatchRow {
    /// The row of `report`, the query of `key`; `class_probabilities`: the CO-CNN's, in
    /// [`ObjectClass::ALL`] order.
    pub fn from_report(
        key: &RowKey,
        true_class: Option<ObjectClass>,
        report: &GraspReport,
        class_probabilities: &[f32],
        fingerprint: &str,
    ) -> Self {
        let class_correct = true_class.map(|t| t == report.class);
        let stage = match (class_correct, FailureStage::of_report(report)) {
            (Some(false), stage) if stage != FailureStage::Held => FailureStage::Detection,
            (_, stage) => stage,
        };
        let grasp = report.grasp.as_ref();
        let palm = |i: usize| grasp.map(|g| g.palm_position_m[i]);
        let quaternion = |i: usize| grasp.map(|g| g.palm_quaternion_xyzw[i]);
        let hand = |i: usize| grasp.map(|g| g.joints_rad[i]);
        let arm = |i: usize| report.arm.joints.map(|q| q[i]);
        let settle = report.settle.as_ref();
        let t = &report.timings_s;
        let p = |class: ObjectClass| class_probabilities.get(class.index()).map(|&p| f64::from(p));
        let mut row = BatchRow {
            class_correct,
            class: Some(report.class),
            class_probability: Some(f64::from(report.class_probability)),
            class_uncertain: Some(report.class_uncertain),
            p_bottle: p(ObjectClass::Bottle),
            p_can: p(ObjectClass::Can),
            p_hammer: p(ObjectClass::Hammer),
            p_knife: p(ObjectClass::Knife),
            p_mug: p(ObjectClass::Mug),
            p_pan: p(ObjectClass::Pan),
            p_pen: p(ObjectClass::Pen),
            p_screwdriver: p(ObjectClass::Screwdriver),
            p_spoon: p(ObjectClass::Spoon),
            p_wine_glass: p(ObjectClass::WineGlass),
            orientation_bin: Some(report.orientation_bin as u64),
            orientation_deg: Some(report.orientation_deg),
            found: report.found,
            reason: report.reason.clone(),
            stage: stage.name().to_string(),
            afforded_points: Some(report.afforded_points as u64),
            allowed_points: Some(report.allowed_points as u64),
            epsilon: report.epsilon,
            contacts_in_allowed_region: report.contacts_in_allowed_region,
            approach_error_deg: report.approach_error_deg,
            approach_tilt_deg: Some(report.approach_tilt_deg),
            reached: report.found && report.arm.reachable,
            ik_branch: report.arm.ik_branch.clone(),
            motion_duration_s: report.arm.duration_s,
            lifted: report.lifted(),
            held: report.held(),
            drift_m: settle.map(|s| s.drift_m),
            rotation_deg: settle.map(|s| s.rotation_deg),
            physics_trials: report.physics_trials.len() as u64,
            mass_kg: report.load.as_ref().map(|l| l.mass_kg),
            palm_x_m: palm(0),
            palm_y_m: palm(1),
            palm_z_m: palm(2),
            palm_qx: quaternion(0),
            palm_qy: quaternion(1),
            palm_qz: quaternion(2),
            palm_qw: quaternion(3),
            hand_swivel_rad: hand(0),
            hand_finger1_proximal_rad: hand(1),
            hand_finger1_distal_rad: hand(2),
            hand_finger2_proximal_rad: hand(3),
            hand_finger2_distal_rad: hand(4),
            hand_thumb_proximal_rad: hand(5),
            hand_thumb_distal_rad: hand(6),
            arm_a1_rad: arm(0),
            arm_a2_rad: arm(1),
            arm_a3_rad: arm(2),
            arm_a4_rad: arm(3),
            arm_a5_rad: arm(4),
            arm_a6_rad: arm(5),
            observe_s: t.observe,
            voxelize_s: t.voxelize,
            detect_s: t.detect,
            classify_s: t.classify,
            constraints_s: t.constraints,
            plan_s: t.plan,
            motion_s: t.motion,
            settle_s: t.settle,
            log_s: t.log,
            total_s: t.total,
            log: report.log.as_ref().map(|p| p.display().to_string()),
            ..BatchRow::empty(key, true_class, fingerprint)
        };
        row.seal();
        row
    }

    /// The row of a query the pipeline stopped on with `error` after `total_s` seconds.
    pub fn from_error(key: &RowKey, true_class: Option<ObjectClass>, error: &str, total_s: f64, fingerprint: &str) -> Self {
        let mut row = BatchRow {
            reason: format!("error: {error}"),
            error: Some(error.to_string()),
            total_s,
            ..BatchRow::empty(key, true_class, fingerprint)
        };
        row.seal();
        row
    }

    fn empty(key: &RowKey, true_class: Option<ObjectClass>, fingerprint: &str) -> Self {
        BatchRow {
            input: key.input.clone(),
            task: key.task,
            seed: key.seed,
            true_class,
            class_correct: None,
            class: None,
            class_probability: None,
            class_uncertain: None,
            p_bottle: None,
            p_can: None,
            p_hammer: None,
            p_knife: None,
            p_mug: None,
            p_pan: None,
            p_pen: None,
            p_screwdriver: None,
            p_spoon: None,
            p_wine_glass: None,
            orientation_bin: None,
            orientation_deg: None,
            found: false,
            reason: String::new(),
            error: None,
            stage: FailureStage::Error.name().into(),
            afforded_points: None,
            allowed_points: None,
            epsilon: None,
            contacts_in_allowed_region: None,
            approach_error_deg: None,
            approach_tilt_deg: None,
            reached: false,
            ik_branch: None,
            motion_duration_s: None,
            lifted: false,
            held: false,
            drift_m: None,
            rotation_deg: None,
            physics_trials: 0,
            mass_kg: None,
            palm_x_m: None,
            palm_y_m: None,
            palm_z_m: None,
            palm_qx: None,
            palm_qy: None,
            palm_qz: None,
            palm_qw: None,
            hand_swivel_rad: None,
            hand_finger1_proximal_rad: None,
            hand_finger1_distal_rad: None,
            hand_finger2_proximal_rad: None,
            hand_finger2_distal_rad: None,
            hand_thumb_proximal_rad: None,
            hand_thumb_distal_rad: None,
            arm_a1_rad: None,
            arm_a2_rad: None,
            arm_a3_rad: None,
            arm_a4_rad: None,
            arm_a5_rad: None,
            arm_a6_rad: None,
            observe_s: 0.0,
            voxelize_s: 0.0,
            detect_s: 0.0,
            classify_s: 0.0,
            constraints_s: 0.0,
            plan_s: 0.0,
            motion_s: 0.0,
            settle_s: 0.0,
            log_s: 0.0,
            total_s: 0.0,
            log: None,
            row_version: BATCH_ROW_VERSION,
            fingerprint: fingerprint.to_string(),
            digest: String::new(),
        }
    }

    /// The row without its wall-clock timings (every `*_s` but `motion_duration_s` set to 0) and
    /// its digest (which covers them): what two runs of the same job agree on.
    pub fn without_timings(&self) -> Self {
        BatchRow {
            observe_s: 0.0,
            voxelize_s: 0.0,
            detect_s: 0.0,
            classify_s: 0.0,
            constraints_s: 0.0,
            plan_s: 0.0,
            motion_s: 0.0,
            settle_s: 0.0,
            log_s: 0.0,
            total_s: 0.0,
            digest: String::new(),
            ..self.clone()
        }
    }

    /// The row's key.
    pub fn key(&self) -> RowKey {
        RowKey { input: self.input.clone(), task: self.task, seed: self.seed }
    }

    /// One line of JSON (no newline).
    pub fn to_json_line(&self) -> String {
        serde_json::to_string(self).expect("rows are plain data")
    }

    /// Whether `digest` is the sha256 of the rest of the row.
    pub fn checks(&self) -> bool {
        self.digest == self.compute_digest()
    }

    fn seal(&mut self) {
        self.digest = self.compute_digest();
    }

    fn compute_digest(&self) -> String {
        let unsealed = BatchRow { digest: String::new(), ..self.clone() };
        crate::fingerprint::sha256_hex(unsealed.to_json_line().as_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key() -> RowKey {
        RowKey { input: "meshes/mug.obj".into(), task: Task::Pour, seed: 3 }
    }

    #[test]
    fn an_error_row_carries_the_error_and_checks_after_a_round_trip() {
        let row = BatchRow::from_error(&key(), Some(ObjectClass::Mug), "mesh has NaN coordinates", 0.25, "f");
        assert_eq!((row.stage.as_str(), row.found, row.error.as_deref()), ("error", false, Some("mesh has NaN coordinates")));
        let back: BatchRow = serde_json::from_str(&row.to_json_line()).unwrap();
        assert_eq!(back, row);
        assert!(back.checks());
        assert_eq!(back.key(), key());
    }

    #[test]
    fn the_probability_columns_are_the_classes_in_order() {
        let row = serde_json::to_value(BatchRow::from_error(&key(), None, "x", 0.0, "f")).unwrap();
        let columns: Vec<String> = row.as_object().unwrap().keys().filter_map(|k| k.strip_prefix("p_").map(String::from)).collect();
        let mut classes: Vec<String> = ObjectClass::ALL.iter().map(|c| c.name().to_string()).collect();
        classes.sort();
        assert_eq!(columns, classes);
    }

    #[test]
    fn a_changed_row_no_longer_checks() {
        let mut row = BatchRow::from_error(&key(), None, "boom", 0.25, "f");
        row.found = true;
        assert!(!row.checks());
    }
}
