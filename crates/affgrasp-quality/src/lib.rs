#![doc = include_str!("../README.md")]

mod conic;
mod drive_load;
mod epsilon;
mod error;
mod grip_force;
mod hull;
mod linalg;
mod params;
mod support_program;
mod wolfe;
mod wrench;
mod wrench_programs;

pub use drive_load::{min_drive_load, DriveLoad};
pub use epsilon::{
    epsilon_from_wrenches, epsilon_if_force_closure, ferrari_canny, is_force_closure, wrench_hull, HullFacet, WrenchHull,
    BOUNDARY_TOLERANCE, HULL_TOLERANCE,
};
pub use error::QualityError;
pub use grip_force::{min_grip_force, GripForce, GripForceParams};
pub use params::{torque_scale_for_surface, Contact, QualityParams, WrenchSpace, NORMAL_LENGTH_TOLERANCE};
pub use wrench::{contact_wrenches, tangent_basis, Wrench, MAX_LINF_POINTS};
pub use wrench_programs::{distance_to_hull, ray_shoot, FORCE_CLOSURE_WEIGHT_TOLERANCE};
