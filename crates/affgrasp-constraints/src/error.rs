use affgrasp_core::{ObjectClass, Task};
use thiserror::Error;

/// Why a task constraint cannot be formed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ConstraintError {
    /// ψ(t, c) is not defined: the class does not afford the task (an empty cell of Fig. 3).
    #[error("a {class} does not afford the task `{task}`: ψ({task}, {class}) is undefined")]
    UndefinedPair {
        /// The object's class.
        class: ObjectClass,
        /// The task it was asked to afford.
        task: Task,
    },
    /// The affordance predicate and the point cloud differ in length.
    #[error("the affordance predicate has {affords} entries but the cloud has {points} points")]
    LengthMismatch {
        /// Entries of the predicate A_t.
        affords: usize,
        /// Points of the cloud.
        points: usize,
    },
    /// A point of the cloud has a non-finite coordinate.
    #[error("point {index} of the cloud has a non-finite coordinate")]
    NonFinitePoint {
        /// The point's index in the cloud.
        index: usize,
    },
    /// No point may be touched for this task.
    #[error("no point of the {class} may be touched for `{task}`: the contact set O_t is empty")]
    EmptyContactSet {
        /// The object's class.
        class: ObjectClass,
        /// The task (ψ = −1 and every point affords it, or the cloud is empty).
        task: Task,
    },
    /// Fewer allowed points than a grasp needs.
    #[error("the contact set has {found} points, fewer than the {min} a grasp needs")]
    TooFewContactPoints {
        /// Points in the contact set.
        found: usize,
        /// The fewest accepted ([`crate::ContactSetLimits::min_points`]).
        min: usize,
    },
    /// The allowed points are packed too closely for the fingertips.
    #[error("the contact set spans {extent:.4} m, less than the {min:.4} m the fingertips need")]
    ContactSetTooSmall {
        /// The longest side of the contact set's bounding box, metres.
        extent: f64,
        /// The smallest accepted ([`crate::ContactSetLimits::min_extent`]), metres.
        min: f64,
    },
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
