#![doc = include_str!("../README.md")]

mod edge;
mod error;
mod line;
mod motion;
mod params;
mod rrt;
mod shortcut;
mod timing;

pub use edge::{edge_samples, LEVER_ARM_M};
pub use error::MotionError;
pub use motion::{plan_motion, ArmMotion, MotionFailure, MotionOutcome, MotionRequest, PathPhase};
pub use params::MotionParams;
pub use timing::{Trajectory, TrajectoryPoint};
