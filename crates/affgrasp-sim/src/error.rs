//! The one error type of the crate.

use affgrasp_robot::RobotError;
use thiserror::Error;

/// Why a settling run could not be set up. A grasp that is simulated and drops the object is not
/// an error: it is a [`crate::SettleReport`] with `success == false`.
#[derive(Debug, Error)]
pub enum SimError {
    /// A [`crate::SettleParams`] field is non-finite, non-positive or out of its range.
    #[error("invalid settle parameter `{name}`: {reason}")]
    InvalidParam {
        /// The field's name.
        name: &'static str,
        /// Why its value was rejected.
        reason: String,
    },
    /// The palm pose, a joint value or a [`crate::TableGrasp`] field is NaN or infinite.
    #[error("non-finite {what}: {detail}")]
    NonFinite {
        /// Which input (`"palm pose"`, `"hand joint"`, `"table height"` or `"pre-grasp palm pose"`).
        what: &'static str,
        /// The offending value, and for a joint which entry it is.
        detail: String,
    },
    /// The [`crate::TableGrasp`]'s table top does not meet the object: it cuts into it or lies
    /// too far below it.
    #[error("invalid table: {reason}")]
    InvalidTable {
        /// Where the table top is and where the object is.
        reason: String,
    },
    /// The object mesh has no volume to simulate (flat, a line, a point, or tiny).
    #[error("degenerate object mesh: {reason}")]
    DegenerateMesh {
        /// What is degenerate about it.
        reason: String,
    },
    /// The convex decomposition of the mesh failed or produced nothing usable.
    #[error("convex decomposition of the object failed: {reason}")]
    Decomposition {
        /// Why the decomposition is unusable.
        reason: String,
    },
    /// The hand model lacks a link or joint the simulation needs.
    #[error("the hand model has no {what} `{name}`")]
    MissingModelPart {
        /// `"link"` or `"joint"`.
        what: &'static str,
        /// The URDF name that was looked for.
        name: String,
    },
    /// The hand model has a structure the simulation cannot build (a prismatic joint, a moving
    /// link without mass or collision shape, ...).
    #[error("unsupported hand model: {reason}")]
    UnsupportedModel {
        /// What the simulation cannot build.
        reason: String,
    },
    /// The hand model rejected the joints (a value outside its limits).
    #[error("hand kinematics: {0}")]
    Robot(#[from] RobotError),
}
