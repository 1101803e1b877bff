//! The one error type of the crate.

use affgrasp_robot::RobotError;
use thiserror::Error;

/// Why a settling run could not be set up. A grasp that is simulated and drops the object is not
/// an error: it is a [`crate::SettleReport`] with `success == false`.
#[derive(Debug, Error)]
pub enum SimError {
    /// A [`crate::SettleParams`] field is non-finite, non-positive or out of its range.
    #[error("invalid settle parameter `{name}`: {reason}")]
    InvalidParam { name: &'static str, reason: String },
    /// The palm pose or a joint value is NaN or infinite.
    #[error("non-finite {what}: {detail}")]
    NonFinite { what: &'static str, detail: String },
    /// The object mesh has no volume to simulate (flat, a line, a point, or tiny).
    #[error("degenerate object mesh: {reason}")]
    DegenerateMesh { reason: String },
    /// The convex decomposition of the mesh failed or produced nothing usable.
    #[error("convex decomposition of the object failed: {reason}")]
    Decomposition { reason: String },
    /// The hand model lacks a link or joint the simulation needs.
    #[error("the hand model has no {what} `{name}`")]
    MissingModelPart { what: &'static str, name: String },
    /// The hand model has a structure the simulation cannot build (a prismatic joint, a moving
    /// link without mass or collision shape, ...).
    #[error("unsupported hand model: {reason}")]
    UnsupportedModel { reason: String },
    /// The hand model rejected the joints (a value outside its limits).
    #[error("hand kinematics: {0}")]
    Robot(#[from] RobotError),
}
