use affgrasp_core::{ObjectClass, Task};
use thiserror::Error;

/// Why a task constraint cannot be formed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ConstraintError {
    /// ψ(t, c) is not defined: the class does not afford the task (an empty cell of Fig. 3).
    #[error("a {class} does not afford the task `{task}`: ψ({task}, {class}) is undefined")]
    UndefinedPair { class: ObjectClass, task: Task },
    /// The affordance predicate and the point cloud differ in length.
    #[error("the affordance predicate has {affords} entries but the cloud has {points} points")]
    LengthMismatch { affords: usize, points: usize },
    /// A point of the cloud has a non-finite coordinate.
    #[error("point {index} of the cloud has a non-finite coordinate")]
    NonFinitePoint { index: usize },
    /// No point may be touched for this task.
    #[error("no point of the {class} may be touched for `{task}`: the contact set O_t is empty")]
    EmptyContactSet { class: ObjectClass, task: Task },
    /// Fewer allowed points than a grasp needs.
    #[error("the contact set has {found} points, fewer than the {min} a grasp needs")]
    TooFewContactPoints { found: usize, min: usize },
    /// The allowed points are packed too closely for the fingertips.
    #[error("the contact set spans {extent:.4} m, less than the {min:.4} m the fingertips need")]
    ContactSetTooSmall { extent: f64, min: f64 },
    /// The contact-set limits themselves are unusable.
    #[error("invalid contact-set limits: {0}")]
    InvalidLimits(&'static str),
    /// The cone half-angle θ is not in (0°, 180°].
    #[error("the approach tolerance must be in (0, 180] degrees, got {0}")]
    InvalidTolerance(f64),
    /// A direction to test is zero or not finite.
    #[error("an approach direction must be a finite non-zero vector")]
    InvalidDirection,
}
