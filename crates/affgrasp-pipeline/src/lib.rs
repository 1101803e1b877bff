#![doc = include_str!("../README.md")]

mod bundled;
mod config;
mod error;
mod log;
mod log_arm;
mod motion;
mod normals;
mod observation;
mod pipeline;
mod query;
mod report;
mod shell;
mod threshold;
mod thresholds;

pub use config::{PipelineConfig, ThresholdFile, THRESHOLD_FILE};
pub use error::PipelineError;
pub use log::{log_run, settle_start_ns};
pub use normals::estimate_normals;
pub use observation::{CollisionSource, Observation, View};
pub use pipeline::{Detection, GraspRun, PhysicsTrial, Pipeline, StageTimings};
pub use report::{
    sorted_json, ArmReport, ContactReport, GraspPose, GraspReport, GraspRequest, LoadReport, PathPointReport, PlacementReport,
    ReportTimings, SettleSummary, GRASP_REPORT_VERSION,
};
pub use shell::voxel_shell;
pub use thresholds::TaskThresholds;
