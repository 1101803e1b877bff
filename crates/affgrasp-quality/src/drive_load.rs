//! How hard the hand's drives must work to hold a load: the least fraction of their torque
//! limits with which contact forces in exact friction cones balance the load's wrench.

use crate::conic::{solve, Triplets};
use crate::grip_force::load_frames;
use crate::{Contact, GripForceParams, QualityError};
use clarabel::solver::SupportedConeT::{NonnegativeConeT, SecondOrderConeT, ZeroConeT};
use nalgebra::Vector3;

/// One drive that the force at one contact loads: the force `f` on the object at contact
/// `contact` needs the torque `lever · f` from the drive, which gives at most `max_torque`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveLoad {
    /// Index into the contacts.
    pub contact: usize,
    /// `axis × (contact point − joint)`, in the contacts' frame (metres).
    pub lever: Vector3<f64>,
    /// The drive's largest torque (N·m), > 0.
    pub max_torque: f64,
}

/// The least `s` such that contact forces f_i in their exact friction cones
/// ‖f_t,i‖ ≤ μ f_n,i hold the load (Σ f_i + m·g = 0, Σ (p_i − c) × f_i = 0) with every drive
/// within `s` times its limit, |lever_d · f_contact(d)| ≤ s · max_torque_d. A second-order-cone
/// program solved with clarabel. `s ≤ 1` means the hand can hold the load; `1 / s` is its
/// margin (how many times the load it could hold in this direction).
///
/// `Ok(None)` when no such forces exist at any `s`: the contacts cannot balance this load.
pub fn min_drive_load(contacts: &[Contact], drives: &[DriveLoad], params: &GripForceParams) -> Result<Option<f64>, QualityError> {
    let (frames, arm_scale) = load_frames(contacts, params)?;
    for (index, drive) in drives.iter().enumerate() {
        let finite = drive.lever.iter().all(|v| v.is_finite());
        if drive.contact >= contacts.len() || !finite || !(drive.max_torque.is_finite() && drive.max_torque > 0.0) {
            return Err(QualityError::InvalidDrive { index, contacts: contacts.len() });
        }
    }
    let m = contacts.len();

    // x = [s, (f_n, f_t1, f_t2) per contact]; minimise s.
    let cols = 1 + 3 * m;
    let rows = 6 + 2 * drives.len() + 3 * m;
    let mut q = vec![0.0; cols];
    q[0] = 1.0;
    let mut a = Triplets::new(rows, cols);
    let mut b = vec![0.0; rows];
    let load = params.gravity * params.mass;
    for r in 0..3 {
        b[r] = -load[r];
    }
    for (i, (contact, frame)) in contacts.iter().zip(&frames).enumerate() {
        // Torque rows divided by the largest lever arm, commensurate with the force rows.
        let arm = (contact.position - params.center) / arm_scale;
        for (d, axis) in frame.iter().enumerate() {
            let torque = arm.cross(axis);
            for r in 0..3 {
                a.push(r, 1 + 3 * i + d, axis[r]);
                a.push(3 + r, 1 + 3 * i + d, torque[r]);
            }
        }
        // (μ f_n, f_t1, f_t2) in the second-order cone.
        let row = 6 + 2 * drives.len() + 3 * i;
        a.push(row, 1 + 3 * i, -params.friction);
        a.push(row + 1, 1 + 3 * i + 1, -1.0);
        a.push(row + 2, 1 + 3 * i + 2, -1.0);
    }
    // s·τ_max ∓ lever·f ≥ 0, each row scaled by 1/τ_max.
    for (k, drive) in drives.iter().enumerate() {
        let frame = &frames[drive.contact];
        for (sign, row) in [(1.0, 6 + 2 * k), (-1.0, 7 + 2 * k)] {
            a.push(row, 0, -1.0);
            for (d, axis) in frame.iter().enumerate() {
                a.push(row, 1 + 3 * drive.contact + d, sign * drive.lever.dot(axis) / drive.max_torque);
            }
        }
    }
    let cones = [vec![ZeroConeT(6), NonnegativeConeT(2 * drives.len())], (0..m).map(|_| SecondOrderConeT(3)).collect()].concat();
    let Some(x) = solve("least drive load", &q, a, &b, &cones)? else {
        return Ok(None);
    };
    Ok(Some(x[0].max(0.0)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Point3, Unit};

    fn contact(p: [f64; 3], outward: [f64; 3]) -> Contact {
        Contact { position: Point3::from(p), outward_normal: Unit::new_normalize(Vector3::from(outward)).into_inner() }
    }

    /// Two fingers squeeze a 1 kg box from ±x with μ = 0.5 against gravity −z: each contact must
    /// carry 4.9 N up, so each presses at least 9.8 N. A drive whose lever is the x axis (a
    /// torque of 1 N·m per newton pressed) with a 19.6 N·m limit is then half loaded.
    #[test]
    fn a_two_finger_squeeze_loads_its_drives_by_the_pressing_force() {
        let contacts = [contact([0.05, 0.0, 0.0], [1.0, 0.0, 0.0]), contact([-0.05, 0.0, 0.0], [-1.0, 0.0, 0.0])];
        let params = GripForceParams::new(1.0, Point3::origin());
        let drives = [
            DriveLoad { contact: 0, lever: Vector3::x(), max_torque: 19.6133 },
            DriveLoad { contact: 1, lever: Vector3::x(), max_torque: 19.6133 },
        ];
        let s = min_drive_load(&contacts, &drives, &params).unwrap().unwrap();
        assert!((s - 0.5).abs() < 1e-5, "{s}");
    }

    /// One contact pressing along x cannot hold gravity along −z (its friction force needs a
    /// normal force nothing balances): `None`.
    #[test]
    fn no_balance_is_none() {
        let contacts = [contact([0.05, 0.0, 0.0], [1.0, 0.0, 0.0])];
        let params = GripForceParams::new(1.0, Point3::origin());
        let drives = [DriveLoad { contact: 0, lever: Vector3::x(), max_torque: 1.0 }];
        assert_eq!(min_drive_load(&contacts, &drives, &params).unwrap(), None);
    }

    #[test]
    fn a_drive_on_a_missing_contact_is_an_error() {
        let contacts = [contact([0.05, 0.0, 0.0], [1.0, 0.0, 0.0])];
        let params = GripForceParams::new(1.0, Point3::origin());
        let drives = [DriveLoad { contact: 3, lever: Vector3::x(), max_torque: 1.0 }];
        assert!(matches!(min_drive_load(&contacts, &drives, &params), Err(QualityError::InvalidDrive { index: 0, .. })));
        let drives = [DriveLoad { contact: 0, lever: Vector3::x(), max_torque: 0.0 }];
        assert!(matches!(min_drive_load(&contacts, &drives, &params), Err(QualityError::InvalidDrive { index: 0, .. })));
    }
}
