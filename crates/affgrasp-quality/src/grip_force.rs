//! The least grip force that holds the object against gravity, with exact friction cones.

use crate::conic::{solve, Triplets};
use crate::params::{checked_unit_normal, validate_center, validate_friction};
use crate::wrench::tangent_basis;
use crate::{Contact, QualityError};
use clarabel::solver::SupportedConeT::{NonnegativeConeT, SecondOrderConeT, ZeroConeT};
use nalgebra::{Point3, Vector3};

/// The load the grasp must hold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GripForceParams {
    /// Coulomb friction coefficient μ > 0 (the exact cone ‖f_t‖ ≤ μ f_n, not linearised).
    pub friction: f64,
    /// Object mass in kg.
    pub mass: f64,
    /// Gravitational acceleration in m/s², object frame (e.g. (0, 0, −9.81)).
    pub gravity: Vector3<f64>,
    /// The centre of mass, where gravity acts.
    pub center: Point3<f64>,
}

impl GripForceParams {
    /// Standard gravity along −z.
    pub const STANDARD_GRAVITY: f64 = 9.80665;

    /// μ = 0.5, standard gravity along −z.
    pub fn new(mass: f64, center: Point3<f64>) -> Self {
        Self { friction: 0.5, mass, gravity: Vector3::new(0.0, 0.0, -Self::STANDARD_GRAVITY), center }
    }
}

/// The contact forces of the least-grip-force solution.
#[derive(Debug, Clone, PartialEq)]
pub struct GripForce {
    /// The objective: the largest normal force over the contacts, in newtons.
    pub max_normal_force: f64,
    /// Normal force magnitude f_n ≥ 0 at each contact, newtons.
    pub normal_forces: Vec<f64>,
    /// Full contact force on the object at each contact (normal plus tangential), newtons.
    pub contact_forces: Vec<Vector3<f64>>,
}

/// A contact's force frame: [inward normal, t1, t2].
pub(crate) type ForceFrame = [Vector3<f64>; 3];

/// Checks `params` and `contacts` for a load program and returns each contact's force frame
/// [inward normal, t1, t2] and the largest lever arm from the centre of mass, by which torque rows
/// are divided so that they are commensurate with forces.
pub(crate) fn load_frames(contacts: &[Contact], params: &GripForceParams) -> Result<(Vec<ForceFrame>, f64), QualityError> {
    validate_friction(params.friction)?;
    validate_center(&params.center)?;
    if !(params.mass.is_finite() && params.mass > 0.0) {
        return Err(QualityError::InvalidMass(params.mass));
    }
    if !params.gravity.iter().all(|v| v.is_finite()) {
        return Err(QualityError::NonFiniteGravity);
    }
    if contacts.is_empty() {
        return Err(QualityError::NoContacts);
    }
    let arm_scale = contacts.iter().map(|c| (c.position - params.center).norm()).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
    let mut frames = Vec::with_capacity(contacts.len());
    for (index, contact) in contacts.iter().enumerate() {
        let n = -checked_unit_normal(index, contact)?;
        let (t1, t2) = tangent_basis(&n);
        frames.push([n, t1, t2]);
    }
    Ok((frames, arm_scale))
}

/// The minimum grip force: contact forces f_i, each in its exact friction cone
/// ‖f_t,i‖ ≤ μ f_n,i around the inward normal, with Σ f_i + m·g = 0 and
/// Σ (p_i − c) × f_i = 0, minimising the **largest** normal force max_i f_n,i (what every
/// finger must be able to press with). A second-order-cone program solved with clarabel.
///
/// `Ok(None)` when no such forces exist: the grasp cannot hold the object against this load.
pub fn min_grip_force(contacts: &[Contact], params: &GripForceParams) -> Result<Option<GripForce>, QualityError> {
    let (frames, arm_scale) = load_frames(contacts, params)?;
    let m = contacts.len();

    // x = [s, (f_n, f_t1, f_t2) per contact]; minimise s.
    let cols = 1 + 3 * m;
    let rows = 6 + m + 3 * m;
    let mut q = vec![0.0; cols];
    q[0] = 1.0;
    let mut a = Triplets::new(rows, cols);
    let mut b = vec![0.0; rows];
    let load = params.gravity * params.mass;
    for r in 0..3 {
        b[r] = -load[r];
    }
    for (i, (contact, frame)) in contacts.iter().zip(&frames).enumerate() {
        let arm = (contact.position - params.center) / arm_scale;
        for (d, axis) in frame.iter().enumerate() {
            let col = 1 + 3 * i + d;
            let torque = arm.cross(axis);
            for r in 0..3 {
                a.push(r, col, axis[r]);
                a.push(3 + r, col, torque[r]);
            }
        }
        // s − f_n ≥ 0
        a.push(6 + i, 0, -1.0);
        a.push(6 + i, 1 + 3 * i, 1.0);
        // (μ f_n, f_t1, f_t2) in the second-order cone
        let row = 6 + m + 3 * i;
        a.push(row, 1 + 3 * i, -params.friction);
        a.push(row + 1, 1 + 3 * i + 1, -1.0);
        a.push(row + 2, 1 + 3 * i + 2, -1.0);
    }
    let mut cones = vec![ZeroConeT(6), NonnegativeConeT(m)];
    cones.extend((0..m).map(|_| SecondOrderConeT(3)));
    let Some(x) = solve("minimum grip force", &q, a, &b, &cones)? else {
        return Ok(None);
    };
    let normal_forces: Vec<f64> = (0..m).map(|i| x[1 + 3 * i].max(0.0)).collect();
    let contact_forces =
        frames.iter().enumerate().map(|(i, [n, t1, t2])| n * x[1 + 3 * i] + t1 * x[2 + 3 * i] + t2 * x[3 + 3 * i]).collect();
    let max_normal_force = normal_forces.iter().copied().fold(0.0, f64::max);
    Ok(Some(GripForce { max_normal_force, normal_forces, contact_forces }))
}
