//! The mass-aware check (issue #17): can the SDH's finger drives hold the object's weight at
//! its true centre of mass while the arm lifts and carries it?
//!
//! Ferrari–Canny ε is unit-free: it neither knows the object's mass nor where its centre of mass
//! lies, nor how strong the fingers are. The hand must hold m·(g − a) for every acceleration a of
//! the lift and the carry, |a| up to [`crate::PlannerParams::hold_acceleration_g`] along any of
//! the world's axes (the object frame's, up to the placement's turn about z): six loads, gravity
//! along −z plus or minus a along x, y and z. For each, [`affgrasp_quality::min_drive_load`]
//! finds the least fraction of the flexion drives' torque limits (the URDF's efforts: the SDH's
//! 2.1 N·m proximal, 1.4 N·m distal) with which contact forces in the friction cones balance it.
//! The grasp's drive load is the largest of the six; the search accepts a grasp whose load is at
//! most 1.

use crate::{GraspProblem, PlannerError, PlannerRobot};
use affgrasp_quality::{min_drive_load, Contact, DriveLoad, GripForceParams};
use affgrasp_robot::{ContactTarget, HandFit};
use nalgebra::{Point3, Vector3};

/// Standard gravity (m/s²).
const GRAVITY: f64 = 9.80665;

/// What the hand must hold: the object's mass and where its centre of mass lies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectLoad {
    /// Mass (kg), > 0.
    pub mass_kg: f64,
    /// Centre of mass (object frame, metres).
    pub center_of_mass: Point3<f64>,
}

impl ObjectLoad {
    /// Checks that the mass is positive and finite and the centre finite.
    pub fn new(mass_kg: f64, center_of_mass: Point3<f64>) -> Result<Self, PlannerError> {
        if !(mass_kg.is_finite() && mass_kg > 0.0) {
            return Err(PlannerError::InvalidInput { name: "mass_kg", reason: format!("must be finite and > 0, got {mass_kg}") });
        }
        if !center_of_mass.iter().all(|v| v.is_finite()) {
            return Err(PlannerError::InvalidInput { name: "center_of_mass", reason: "has a non-finite coordinate".into() });
        }
        Ok(ObjectLoad { mass_kg, center_of_mass })
    }
}

/// The largest fraction of the drives' limits the grasp needs over the six loads of lifting and
/// carrying with accelerations up to `acceleration_g` (in g) (`f64::INFINITY` where the contacts
/// cannot balance one of them); `None` when the problem has no load.
pub(crate) fn drive_load(
    problem: &GraspProblem,
    robot: &PlannerRobot,
    fit: &HandFit,
    targets: &[ContactTarget; 3],
    acceleration_g: f64,
) -> Result<Option<f64>, PlannerError> {
    let Some(load) = problem.load else { return Ok(None) };
    let contacts: Vec<Contact> = targets.iter().map(|t| Contact { position: t.position, outward_normal: t.normal.into_inner() }).collect();
    let rotation = fit.palm_pose.rotation;
    let mut drives = Vec::with_capacity(6);
    for (finger, loads) in robot.sdh.flexion_loads(&fit.joints).iter().enumerate() {
        for l in loads {
            let max_torque = l.max_torque.ok_or(PlannerError::InvalidInput {
                name: "robot",
                reason: "the hand's URDF gives a flexion joint no effort limit, which the mass-aware check needs".into(),
            })?;
            drives.push(DriveLoad { contact: finger, lever: rotation * l.lever, max_torque });
        }
    }
    let mut worst: f64 = 0.0;
    for axis in 0..3 {
        for sign in [-1.0, 1.0] {
            let mut gravity = Vector3::new(0.0, 0.0, -GRAVITY);
            gravity[axis] -= sign * acceleration_g * GRAVITY;
            let params = GripForceParams { friction: problem.quality.friction, mass: load.mass_kg, gravity, center: load.center_of_mass };
            match min_drive_load(&contacts, &drives, &params)? {
                Some(s) => worst = worst.max(s),
                None => return Ok(Some(f64::INFINITY)),
            }
        }
    }
    Ok(Some(worst))
}
