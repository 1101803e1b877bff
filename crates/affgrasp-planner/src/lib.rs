#![doc = include_str!("../README.md")]

mod arm;
mod error;
mod hierarchy;
mod hold;
mod objective;
mod params;
mod plan;
mod problem;
mod robot;
mod search;
mod validate;

pub use arm::{ArmCheck, ArmMiss, ArmReach};
pub use error::PlannerError;
pub use hold::ObjectLoad;
pub use objective::SearchStats;
pub use params::PlannerParams;
pub use plan::{plan, plan_with, Acceptance, Grasp, PlanOutcome, PlanProgress, PlanReport, PlanStats};
pub use problem::GraspProblem;
pub use robot::PlannerRobot;
pub use validate::{Rejection, RejectionCounts};
