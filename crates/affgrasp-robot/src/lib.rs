#![doc = include_str!("../README.md")]

mod best_k;
mod error;
mod load;
pub mod model;
mod opening;
pub mod shapes;

pub use error::RobotError;
pub use model::{Joint, JointKind, JointLimits, KinematicModel, Link, Mimic};
pub use shapes::{LinkShape, Primitive};
pub mod bundled;
pub mod fingertip_ik;
mod pad_footprint;
pub mod sdh;

pub use fingertip_ik::{CheckedFit, ContactTarget, FingertipIkOptions, HandFit};
pub use opening::Opening;
pub use pad_footprint::PadFootprint;
pub use sdh::{Finger, FingertipContact, FlexionLoad, HandJoints, Sdh};
mod arm_scene;
pub mod collision;
pub mod kr5;
mod kr5_closed_form;
pub mod workcell;

pub use arm_scene::{joint_distance, nearest_turns, ArmConfiguration, ArmContact, ArmPhase, ArmScene, BoxObstacle, GraspApproach};
pub use collision::{CollisionModel, ObjectCollider, Proximity};
pub use kr5::{ArmIkOptions, ArmIkOutcome, ArmIkSolution, Kr5Arm};
pub use kr5_closed_form::IkBranch;
pub use workcell::{ObjectPlacement, Table, Workcell, BUNDLED_WORKCELL_JSON};
