use affgrasp_robot::RobotError;
use thiserror::Error;

/// Why the motion planner could not run. A run that finds no path is not an error: it is a
/// [`crate::MotionFailure`] saying where it failed.
#[derive(Debug, Error)]
pub enum MotionError {
    /// A parameter or input is out of range or not finite.
    #[error("invalid motion input `{name}`: {reason}")]
    InvalidInput {
        /// The input or parameter.
        name: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// The arm model failed (kinematics, collision query).
    #[error("robot model: {0}")]
    Robot(#[from] RobotError),
}
