//! The pipeline's parameters, and the affordance thresholds and class calibration that ship with
//! the weights.

use crate::{PipelineError, TaskThresholds};
use affgrasp_constraints::ApproachConstraint;
use affgrasp_detect::ClassCalibration;
use affgrasp_motion::MotionParams;
use affgrasp_planner::PlannerParams;
use affgrasp_sim::SettleParams;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The file next to the weights that holds the affordance thresholds chosen by `affgrasp eval`.
pub const THRESHOLD_FILE: &str = "affordance_threshold.json";

/// [`THRESHOLD_FILE`]: ε per task and how they were chosen (so a reader can regenerate them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThresholdFile {
    /// ε of Algorithm 1, line 10, per task: a point affords t when `score(GET-VOXEL(p), t) > ε_t`.
    pub epsilon: TaskThresholds,
    /// How they were chosen, e.g. "each task's F1 on the training split".
    pub chosen_by: String,
    /// The command that chose it.
    pub command: String,
}

/// The text of a file that ships beside the weights; `path` names it in the error.
fn read_weights_file(path: &Path) -> Result<String, PipelineError> {
    std::fs::read_to_string(path).map_err(|e| PipelineError::File { path: path.to_path_buf(), reason: e.to_string() })
}

impl ThresholdFile {
    /// Reads and checks `path`.
    pub fn read(path: &Path) -> Result<Self, PipelineError> {
        Self::from_json(&read_weights_file(path)?, path)
    }

    /// Parses and checks the file's text; `path` names it in error messages.
    pub fn from_json(text: &str, path: &Path) -> Result<Self, PipelineError> {
        serde_json::from_str(text).map_err(|e| PipelineError::File { path: path.to_path_buf(), reason: e.to_string() })
    }
}

/// The file next to the weights that holds the CO-CNN's class temperature fitted by `affgrasp eval`.
pub const CLASS_CALIBRATION_FILE: &str = "class_calibration.json";

/// [`CLASS_CALIBRATION_FILE`]: the temperature T of the class probabilities
/// ([`ClassCalibration`]), how it was fitted and what it measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClassCalibrationFile {
    /// T: the class log-probabilities are divided by it.
    pub temperature: f64,
    /// How it was fitted, e.g. "the negative log-likelihood on the calibration split".
    pub chosen_by: String,
    /// The command that fitted it.
    pub command: String,
}

impl ClassCalibrationFile {
    /// Reads and checks `path`.
    pub fn read(path: &Path) -> Result<Self, PipelineError> {
        Self::from_json(&read_weights_file(path)?, path)
    }

    /// Parses and checks the file's text; `path` names it in error messages.
    pub fn from_json(text: &str, path: &Path) -> Result<Self, PipelineError> {
        let bad = |reason: String| PipelineError::File { path: path.to_path_buf(), reason };
        let file: Self = serde_json::from_str(text).map_err(|e| bad(e.to_string()))?;
        file.calibration().map_err(|e| bad(e.to_string()))?;
        Ok(file)
    }

    /// The calibration it holds.
    pub fn calibration(&self) -> Result<ClassCalibration, affgrasp_detect::DetectError> {
        ClassCalibration::new(self.temperature)
    }
}

/// Everything that tunes a [`crate::Pipeline`] run.
#[derive(Debug, Clone, PartialEq)]
pub struct PipelineConfig {
    /// ε per task (see [`ThresholdFile`]); [`crate::Pipeline::load`] reads them from the
    /// weights folder.
    pub affordance_thresholds: TaskThresholds,
    /// Temperature scaling of the CO-CNN's class probabilities (see [`ClassCalibrationFile`]);
    /// [`crate::Pipeline::load`] reads it from the weights folder. The class read never changes
    /// with it, only its probability.
    pub class_calibration: ClassCalibration,
    /// A class read with a calibrated probability below this is reported as uncertain, with the
    /// runner-up named ([`crate::GraspReport::class_uncertain`]). 0.8: below it the reading is
    /// wrong more than one time in five, which a robot user should be told before the arm moves.
    pub uncertain_class_below: f32,
    /// Points of the observation handed to the planner (an even subsample of the observed
    /// cloud): the planner's contact candidates. 1024, as in the planner benchmark.
    pub planner_points: usize,
    /// θ, the half-angle of the approach cone D (degrees).
    pub approach_tolerance_deg: f64,
    /// Planner parameters; `seed` is overwritten by each call's seed.
    pub planner: PlannerParams,
    /// Edge of the voxel shell that stands in for the surface when only points are known
    /// (metres; see [`crate::voxel_shell`]).
    pub shell_voxel: f64,
    /// The physics check of [`crate::Pipeline::grasp`]. The default stops each simulation at its
    /// first failed phase ([`SettleParams::stop_at_first_failure`]): a candidate that fails is
    /// turned down and its report is not returned, so the rest of its run would only cost time.
    pub settle: SettleParams,
    /// Simulation in the loop: [`crate::Pipeline::grasp`] simulates the candidates the arm
    /// reaches, in the planner's order, until one holds, at most this many (at least 1), and
    /// returns none when none holds. Each candidate turned down also counts against the
    /// planner's [`PlannerParams::max_acceptance_attempts`].
    pub physics_candidates: usize,
    /// For a part the fingers must avoid (ψ = −1), A_t starts at ε_t or 0.5, whichever is lower
    /// (a point more likely on the part than off it is avoided; see the crate's README). When
    /// A_t there covers so much of the object
    /// that less than this fraction of the planner's points is left to hold, the threshold for
    /// A_t is raised in steps of 0.1 until it is not (or reaches 0.95). ε_t is chosen for
    /// detection quality over all voxels; a low ε that marks a whole pan as "support" would leave
    /// no handle to grasp, while the pan's own handle still scores lower than its body. 0.1.
    pub min_allowed_fraction: f64,
    /// The mirror of [`Self::min_allowed_fraction`]: when A_t at ε covers less than this
    /// fraction of the planner's points, the detector has missed a part that every object of a
    /// ψ = −1 class has (a knife's blade, a screwdriver's tip), and the threshold is lowered in
    /// steps of 0.1 until it does (down to 0.1, and never below the point where less than
    /// `min_allowed_fraction` is left to hold). 0.05: on the generated training objects the
    /// smallest such part, a screwdriver's tip, covers at least 8 % of the surface (pinned by the
    /// test `every_avoided_part_is_larger_than_min_avoided_fraction`).
    pub min_avoided_fraction: f64,
    /// The arm's motion to the grasp (its `seed` is overwritten by each call's seed).
    pub motion: MotionParams,
    /// Plan with O_t and D (the paper's task constraints). `false` runs the same planner with
    /// every point allowed and no approach cone: the baseline of the benchmarks.
    pub constrained: bool,
}

impl Default for PipelineConfig {
    fn default() -> Self {
        PipelineConfig {
            affordance_thresholds: TaskThresholds::uniform(0.5).expect("0.5 lies in [0, 1)"),
            class_calibration: ClassCalibration::IDENTITY,
            uncertain_class_below: 0.8,
            planner_points: 1024,
            approach_tolerance_deg: ApproachConstraint::DEFAULT_TOLERANCE_DEG,
            planner: PlannerParams::default(),
            shell_voxel: 0.004,
            settle: SettleParams { stop_at_first_failure: true, ..SettleParams::default() },
            physics_candidates: 3,
            motion: MotionParams::default(),
            constrained: true,
            min_allowed_fraction: 0.1,
            min_avoided_fraction: 0.05,
        }
    }
}

impl PipelineConfig {
    /// Checks every parameter, the planner's and the physics check's included.
    pub fn validate(&self) -> Result<(), PipelineError> {
        let bad = |name, reason: String| Err(PipelineError::InvalidInput { name, reason });
        if self.planner_points < 3 {
            return bad("planner_points", format!("the three fingertips need at least 3, got {}", self.planner_points));
        }
        if !(0.0..=1.0).contains(&self.uncertain_class_below) {
            return bad("uncertain_class_below", format!("a probability, must lie in [0, 1], got {}", self.uncertain_class_below));
        }
        if !(self.approach_tolerance_deg.is_finite() && self.approach_tolerance_deg > 0.0 && self.approach_tolerance_deg <= 180.0) {
            return bad("approach_tolerance_deg", format!("must lie in (0, 180], got {}", self.approach_tolerance_deg));
        }
        if !(self.shell_voxel.is_finite() && self.shell_voxel > 0.0) {
            return bad("shell_voxel", format!("must be positive, got {}", self.shell_voxel));
        }
        if !(0.0..1.0).contains(&self.min_allowed_fraction) {
            return bad("min_allowed_fraction", format!("must lie in [0, 1), got {}", self.min_allowed_fraction));
        }
        if !(0.0..1.0).contains(&self.min_avoided_fraction) {
            return bad("min_avoided_fraction", format!("must lie in [0, 1), got {}", self.min_avoided_fraction));
        }
        if self.min_allowed_fraction + self.min_avoided_fraction > 1.0 {
            return bad(
                "min_avoided_fraction",
                format!(
                    "with min_allowed_fraction {} it asks for more than every point, got {}",
                    self.min_allowed_fraction, self.min_avoided_fraction
                ),
            );
        }
        if self.physics_candidates == 0 {
            return bad("physics_candidates", "at least the grasp returned is checked in physics: must be ≥ 1, got 0".into());
        }
        self.planner.validate()?;
        self.settle.validate()?;
        self.motion.validate()?;
        Ok(())
    }
}
