//! Physics check of a planned grasp (issue #7): does the grasp hold the object?
//!
//! [`settle`] builds a rapier world with the object as a dynamic body (the hand touches convex
//! pieces cut from its surface; a coarse VHACD convex decomposition of its mesh gives its mass,
//! from [`SettleParams::density`] or [`SettleParams::mass_kg`], the same as [`object_mass`]
//! reports, and rests it on the table) and the Schunk SDH as a
//! kinematic palm at the planned pose T with motorised revolute finger joints along the URDF
//! axes. The fingers start open, close along the planned configuration with gravity off and
//! squeeze with bounded torque; then gravity acts along ±x, ±y, ±z in turn and the palm shakes.
//! The grasp succeeds when the object's centre of mass stays within
//! [`SettleParams::max_drift_m`] of where it was after closing (in the palm frame) and its
//! orientation within [`SettleParams::max_rotation_deg`]. See `docs/sim.md`.
//!
//! [`settle_on_table`] runs the same check as a pick from a table: the object first settles on a
//! static table under gravity, the open hand approaches T from a pre-grasp pose, closes with
//! gravity on, lifts the object by [`SettleParams::lift_height_m`] (reported as a
//! [`LiftResult`]), and then faces the same six gravity directions and shake.
//!
//! Friction is μ = 0.5 everywhere, the μ the quality crate scores ε with.

mod contact_shape;
mod error;
mod hand;
mod object;
mod params;
mod recorder;
mod report;
mod schedule;
mod settle;
mod surface_motion;
mod table;

pub use error::SimError;
pub use object::{object_mass, ObjectMass, SimObject};
pub use params::SettleParams;
pub use report::{LiftResult, LinkPose, PhaseResult, SettleReport, SimFrame};
pub use settle::settle;
pub use table::{settle_on_table, TableGrasp};
