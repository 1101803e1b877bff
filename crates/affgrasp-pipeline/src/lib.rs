#![doc = include_str!("../README.md")]

mod bundled;
mod circle_fit;
mod class_prior;
mod cloud_cleaning;
mod completion;
mod config;
mod ellipse_fit;
mod error;
mod levenberg_marquardt;
mod log;
mod log_arm;
mod log_scene;
mod motion;
mod neighbours;
mod normals;
mod observation;
mod pipeline;
mod query;
mod report;
mod scene_observation;
mod shell;
mod threshold;
mod thresholds;

pub use class_prior::class_prior;
pub use cloud_cleaning::{
    CloudCleaning, MAX_CLEANED_POINTS, NOISE_NEIGHBOURS, NOISE_STRIDE, OUTLIER_FACTOR, OUTLIER_NEIGHBOURS, SMOOTH_ABOVE,
    SMOOTH_MAX_NEIGHBOURS, SMOOTH_RADIUS_SIGMAS,
};
pub use completion::{Completion, HALF_TURN_COPIES, REVOLVED_COPIES};
pub use config::{ClassCalibrationFile, PipelineConfig, ThresholdFile, CLASS_CALIBRATION_FILE, THRESHOLD_FILE};
pub use error::PipelineError;
pub use log::{log_run, settle_start_ns};
pub use normals::estimate_normals;
pub use observation::{CollisionSource, Observation, View};
pub use pipeline::{Detection, GraspRun, PhysicsTrial, Pipeline, StageTimings, OBJECT_SIZE_RANGE_M};
pub use report::{
    sorted_json, ArmReport, ContactReport, GraspPose, GraspReport, GraspRequest, LoadReport, OrientationCandidateReport, PathPointReport,
    PlacementReport, ReportTimings, SettleSummary, GRASP_REPORT_VERSION,
};
pub use scene_observation::{SceneCloud, SceneFile, SceneReport};
pub use shell::voxel_shell;
pub use thresholds::TaskThresholds;
