use affgrasp_constraints::ConstraintError;
use affgrasp_geometry::GeometryError;
use affgrasp_quality::QualityError;
use affgrasp_robot::RobotError;
use thiserror::Error;

/// Why the planner could not run. A run that completes but finds no grasp is
/// not an error: it is a [`crate::PlanOutcome`] saying why.
#[derive(Debug, Error)]
pub enum PlannerError {
    /// The caller raised [`crate::PlannerParams::cancel`].
    #[error("the planner was cancelled")]
    Cancelled,
    /// An input is malformed (lengths differ, a value is not finite, a parameter is out of range).
    #[error("invalid planner input `{name}`: {reason}")]
    InvalidInput {
        /// The input or parameter.
        name: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// The task constraints could not be formed (undefined class/task pair, bad tolerance).
    #[error("task constraint: {0}")]
    Constraint(#[from] ConstraintError),
    /// The quality measure rejected its input.
    #[error("grasp quality: {0}")]
    Quality(#[from] QualityError),
    /// The hand or arm model failed (loading, kinematics, collision query).
    #[error("robot model: {0}")]
    Robot(#[from] RobotError),
    /// Sampling or transforming the object geometry failed.
    #[error("object geometry: {0}")]
    Geometry(#[from] GeometryError),
}
