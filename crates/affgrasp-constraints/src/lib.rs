#![doc = include_str!("../README.md")]

mod approach;
mod contact_set;
mod error;
mod preference;

pub use approach::{nominal_approach, ApproachConstraint};
pub use contact_set::{allowed_points, contact_set, ContactSet, ContactSetLimits};
pub use error::ConstraintError;
pub use preference::{afforded_tasks, psi, Preference};
