//! The approach-direction constraint: a = R_z(10°·ort)·a_n(c, t) and the cone
//! D = {d ∈ S² | ∠(a, d) ≤ θ}.
//!
//! **Convention.** An approach direction is the unit vector along which the hand *moves* toward
//! the object, which is the hand's approach axis e: the palm normal pointing from the palm
//! toward the fingers. A hand that comes down from above has direction −z. The planner's
//! a·e (Eq. 5) is 1 for a perfectly aligned hand.

use crate::{psi, ConstraintError};
use affgrasp_core::{ObjectClass, OrientationBin, Task};
use nalgebra::{Rotation3, Unit, Vector3};

/// The nominal approach direction a_n(c, t) in the nominal class frame, for every pair with ψ
/// defined ([`ConstraintError::UndefinedPair`] otherwise). See `docs/constraints.md` for the
/// reasoning and a picture of each.
///
/// * Containers (bottle, can, mug, wine glass) for pour: +x, horizontally from the −x side
///   (the paper's "x on a mug"; on the mug this is the side opposite the handle, so the palm
///   meets the body and the handle does not block it).
/// * Hammer for pound, knife for cut and pound, pan for support: −z, down onto the handle
///   (the paper's "−z on a pan"). The palm normal is then perpendicular to both the handle and
///   the working direction (striking face +y, cutting edge −y), as in a power grip.
/// * Pen and screwdriver for poke, screwdriver for pound, spoon for poke and support: −y,
///   horizontally across the long axis (the paper's "−y on a screwdriver" and "−y on a spoon").
pub fn nominal_approach(class: ObjectClass, task: Task) -> Result<Unit<Vector3<f64>>, ConstraintError> {
    psi(task, class)?;
    use ObjectClass as C;
    let v = match class {
        C::Bottle | C::Can | C::Mug | C::WineGlass => Vector3::x(),
        C::Hammer | C::Knife | C::Pan => -Vector3::z(),
        C::Pen | C::Screwdriver | C::Spoon => -Vector3::y(),
    };
    Ok(Unit::new_unchecked(v))
}

/// The set D of valid approach directions: a cone of half-angle θ about a; for a class that is
/// rotationally symmetric about z, the band of directions whose elevation is within θ of a's.
///
/// **Symmetric classes.** A bottle, a can or a wine glass looks the same after any turn about z,
/// so the CO-CNN's orientation bin of one says nothing and every turn of a about z is the same
/// approach: D is then the union of the cones about all those turns, the directions within θ of
/// a's elevation, and a·e of Eq. 5 is its largest value over the turns, cos ∠elev(a, e). This is
/// not a wider θ: it is the cone of the object's own symmetry (the benchmarks' ground-truth
/// verdict has always judged these classes by elevation), and it lets the arm choose the side
/// it comes from (`docs/constraints.md`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ApproachConstraint {
    /// The preferred approach direction a (unit, object frame as observed).
    pub direction: Unit<Vector3<f64>>,
    /// The cone half-angle θ in degrees.
    pub tolerance_deg: f64,
    /// D is the band of elevations (the class is rotationally symmetric about z).
    pub about_z: bool,
}

impl ApproachConstraint {
    /// Default θ: 30°, the hand may deviate from a by at most a third of a right angle.
    pub const DEFAULT_TOLERANCE_DEG: f64 = 30.0;

    /// a = R_z(10°·ort)·a_n(c, t) with half-angle `tolerance_deg` ∈ (0, 180].
    pub fn new(class: ObjectClass, task: Task, orientation: OrientationBin, tolerance_deg: f64) -> Result<Self, ConstraintError> {
        let nominal = nominal_approach(class, task)?;
        let rotation = Rotation3::from_axis_angle(&Vector3::z_axis(), orientation.angle_rad());
        let cone = Self::from_direction(rotation * nominal.into_inner(), tolerance_deg)?;
        Ok(ApproachConstraint { about_z: class.is_rotationally_symmetric(), ..cone })
    }

    /// The cone about an arbitrary direction (normalised here).
    pub fn from_direction(direction: Vector3<f64>, tolerance_deg: f64) -> Result<Self, ConstraintError> {
        if !(tolerance_deg.is_finite() && tolerance_deg > 0.0 && tolerance_deg <= 180.0) {
            return Err(ConstraintError::InvalidTolerance(tolerance_deg));
        }
        Ok(Self { direction: unit(&direction)?, tolerance_deg, about_z: false })
    }

    /// The cone tilted down toward −z by `tilt_deg` (its half-angle unchanged): a horizontal a
    /// becomes a from above and to the side. For an object resting on a table, where a horizontal
    /// approach puts the palm or the wrist into the table top, the tilt θ gives the nearest cone
    /// of the same half-angle whose rim still holds the nominal a (`docs/constraints.md`). A
    /// vertical a has no horizontal part to tilt: an error.
    pub fn tilted_down(&self, tilt_deg: f64) -> Result<Self, ConstraintError> {
        let a = self.direction.into_inner();
        let horizontal = Vector3::new(a.x, a.y, 0.0);
        if horizontal.norm() < 1e-9 || !tilt_deg.is_finite() {
            return Err(ConstraintError::InvalidDirection);
        }
        let axis = Unit::new_normalize(Vector3::z().cross(&horizontal));
        // Turning about z × horizontal by +tilt moves a horizontal direction toward −z.
        let tilted = Self::from_direction(Rotation3::from_axis_angle(&axis, tilt_deg.to_radians()) * a, self.tolerance_deg)?;
        Ok(ApproachConstraint { about_z: self.about_z, ..tilted })
    }

    /// ∠(a, d) in degrees, in [0, 180]; for a band ([`Self::about_z`]) the difference of the
    /// elevations, in [0, 180].
    pub fn angle_error_deg(&self, d: &Vector3<f64>) -> Result<f64, ConstraintError> {
        let d = unit(d)?;
        let a = self.direction.into_inner();
        if self.about_z {
            return Ok((elevation(&a) - elevation(&d)).abs().to_degrees());
        }
        // atan2 of |a × d| and a·d is accurate at every angle, unlike acos near 0 and 180°.
        Ok(a.cross(&d).norm().atan2(a.dot(&d)).to_degrees())
    }

    /// a·e of Eq. 5 for a unit approach `e`: the cosine of [`Self::angle_error_deg`] (for a band,
    /// the largest a·e over the turns of a about z).
    pub fn alignment(&self, e: &Vector3<f64>) -> f64 {
        let a = self.direction.into_inner();
        if self.about_z {
            (elevation(&a) - elevation(e)).cos()
        } else {
            a.dot(e)
        }
    }

    /// Whether d ∈ D, i.e. ∠(a, d) ≤ θ.
    pub fn contains(&self, d: &Vector3<f64>) -> Result<bool, ConstraintError> {
        Ok(self.angle_error_deg(d)? <= self.tolerance_deg)
    }
}

/// The elevation of a unit vector above the xy-plane (radians).
fn elevation(v: &Vector3<f64>) -> f64 {
    v.z.clamp(-1.0, 1.0).asin()
}

fn unit(v: &Vector3<f64>) -> Result<Unit<Vector3<f64>>, ConstraintError> {
    if !v.iter().all(|x| x.is_finite()) {
        return Err(ConstraintError::InvalidDirection);
    }
    Unit::try_new(*v, 1e-12).ok_or(ConstraintError::InvalidDirection)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tilting_turns_a_horizontal_direction_down_and_keeps_the_half_angle() {
        let d = ApproachConstraint::from_direction(-Vector3::y(), 30.0).unwrap();
        let t = d.tilted_down(30.0).unwrap();
        assert!((t.direction.z + 0.5).abs() < 1e-12, "{:?}", t.direction);
        assert!((t.direction.y + 0.75f64.sqrt()).abs() < 1e-12);
        assert_eq!(t.tolerance_deg, 30.0);
        assert!(t.contains(&-Vector3::y()).unwrap(), "the nominal direction stays on the rim");
        let down = ApproachConstraint::from_direction(-Vector3::z(), 30.0).unwrap();
        assert!(down.tilted_down(30.0).is_err());
    }

    #[test]
    fn a_symmetric_class_admits_every_turn_of_a_about_z() {
        let bottle = ApproachConstraint::new(ObjectClass::Bottle, Task::Pour, OrientationBin::new(0).unwrap(), 30.0).unwrap();
        assert!(bottle.about_z);
        let turned = Vector3::new(0.0, -1.0, 0.0);
        assert!(bottle.contains(&turned).unwrap() && (bottle.alignment(&turned) - 1.0).abs() < 1e-12);
        let steep = Vector3::new(0.0, 0.5, -0.75f64.sqrt());
        assert!((bottle.angle_error_deg(&steep).unwrap() - 60.0).abs() < 1e-9, "judged by elevation");
        let mug = ApproachConstraint::new(ObjectClass::Mug, Task::Pour, OrientationBin::new(0).unwrap(), 30.0).unwrap();
        assert!(!mug.about_z && !mug.contains(&turned).unwrap(), "a mug has a handle: a turn is another approach");
        assert!(bottle.tilted_down(30.0).unwrap().about_z);
    }
}
