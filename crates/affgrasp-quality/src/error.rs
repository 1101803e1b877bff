use thiserror::Error;

/// Everything that can go wrong when rating a grasp.
///
/// Bad input is always reported, never repaired silently; solver trouble names the solver's status.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum QualityError {
    /// No contacts were given.
    #[error("a grasp needs at least one contact, got none")]
    NoContacts,
    /// A contact position or normal has a NaN or infinite coordinate.
    #[error("contact {index}: the {field} has a non-finite coordinate")]
    NonFiniteContact {
        /// The contact's index in the grasp.
        index: usize,
        /// `"position"` or `"outward normal"`.
        field: &'static str,
    },
    /// A contact normal is (numerically) zero, so it has no direction.
    #[error("contact {index}: the outward normal is zero (length {length:e})")]
    ZeroNormal {
        /// The contact's index in the grasp.
        index: usize,
        /// The normal's length.
        length: f64,
    },
    /// A contact normal is not of unit length (tolerance [`crate::NORMAL_LENGTH_TOLERANCE`]).
    #[error("contact {index}: the outward normal has length {length}, expected 1 (normalise it first)")]
    NonUnitNormal {
        /// The contact's index in the grasp.
        index: usize,
        /// The normal's length.
        length: f64,
    },
    /// The friction coefficient is not a positive finite number.
    #[error("friction coefficient must be positive and finite, got {0}")]
    InvalidFriction(f64),
    /// The linearised friction cone needs at least three edges to be a cone.
    #[error("a linearised friction cone needs at least 3 edges, got {0}")]
    TooFewConeEdges(usize),
    /// The torque scale is not a positive finite number.
    #[error("torque scale must be positive and finite, got {0}")]
    InvalidTorqueScale(f64),
    /// The centre of mass has a non-finite coordinate.
    #[error("the centre of mass has a non-finite coordinate")]
    NonFiniteCenter,
    /// Computing a torque scale needs at least one surface point away from the centre.
    #[error("cannot derive a torque scale: {0}")]
    NoTorqueRadius(&'static str),
    /// The L∞ wrench space of this grasp would have too many Minkowski-sum points.
    #[error("the L-infinity wrench space would have {count} Minkowski-sum points, more than the limit of {limit}")]
    TooManyMinkowskiPoints {
        /// Points the sum would have (`usize::MAX` when that overflows).
        count: usize,
        /// The most that is accepted.
        limit: usize,
    },
    /// A wrench or direction given directly has a non-finite coordinate, or the set is empty.
    #[error("invalid wrench input: {0}")]
    InvalidWrenches(&'static str),
    /// A ray-shooting direction is zero or not finite.
    #[error("the ray direction must be a finite non-zero wrench")]
    InvalidDirection,
    /// The object mass is not a positive finite number.
    #[error("object mass must be positive and finite, got {0}")]
    InvalidMass(f64),
    /// A drive names a contact that does not exist, or has a non-finite lever or a torque limit
    /// that is not positive and finite.
    #[error("drive {index}: it must load one of the {contacts} contacts with a finite lever and a torque limit > 0")]
    InvalidDrive {
        /// Index of the drive.
        index: usize,
        /// How many contacts there are.
        contacts: usize,
    },
    /// The gravity vector has a non-finite coordinate.
    #[error("the gravity vector has a non-finite coordinate")]
    NonFiniteGravity,
    /// The 6-D convex hull lost its topology (numerically inconsistent input).
    #[error("wrench convex hull failed: {0}")]
    HullFailed(&'static str),
    /// Clarabel could not be set up for a wrench program.
    #[error("clarabel rejected the {problem} problem: {message}")]
    SolverSetup {
        /// Which wrench program (e.g. `"ray-shooting"`, `"minimum-norm"`).
        problem: &'static str,
        /// Clarabel's error.
        message: String,
    },
    /// Clarabel stopped without a usable answer.
    #[error("clarabel did not solve the {problem} problem (status {status})")]
    SolverFailed {
        /// Which wrench program (e.g. `"ray-shooting"`, `"minimum-norm"`).
        problem: &'static str,
        /// Clarabel's final status (`"PrimalInfeasible"`, `"MaxIterations"`, ...).
        status: String,
    },
}
