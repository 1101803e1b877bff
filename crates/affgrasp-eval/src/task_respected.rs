//! The one rule every benchmark uses to judge whether a grasp respects its task, from ground
//! truth (the object's own part labels and its true orientation), never from the pipeline's
//! detections.

use affgrasp_constraints::{psi, ApproachConstraint, ConstraintError, Preference};
use affgrasp_core::{ObjectClass, Task};
use nalgebra::Vector3;

/// How a grasp stands against the true task constraints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskVerdict {
    /// A contact lies on a part that truly affords the task while ψ(t, c) = −1 says to avoid it.
    pub contacts_violate: bool,
    /// The approach e lies outside the true cone D.
    pub approach_violates: bool,
    /// ∠(a, e) against the true a (degrees); for a rotationally symmetric class, where every
    /// turn about z is the same object, the difference in elevation.
    pub approach_angle_deg: f64,
}

impl TaskVerdict {
    /// Judges a grasp of a `class` object for `task`: `on_affording_part` says per contact
    /// whether it lies on a part that truly affords the task, `approach` is the grasp's e, and
    /// `true_cone` the cone D built from the object's true orientation.
    pub fn judge(
        class: ObjectClass,
        task: Task,
        on_affording_part: impl IntoIterator<Item = bool>,
        approach: &Vector3<f64>,
        true_cone: &ApproachConstraint,
    ) -> Result<Self, ConstraintError> {
        let avoid = psi(task, class)? == Preference::Avoid;
        let contacts_violate = avoid && on_affording_part.into_iter().any(|on| on);
        let approach_angle_deg = if class.is_rotationally_symmetric() {
            (elevation_deg(&true_cone.direction.into_inner()) - elevation_deg(approach)).abs()
        } else {
            true_cone.angle_error_deg(approach)?
        };
        Ok(TaskVerdict { contacts_violate, approach_violates: approach_angle_deg > true_cone.tolerance_deg, approach_angle_deg })
    }

    /// Neither violated.
    pub fn respected(&self) -> bool {
        !self.contacts_violate && !self.approach_violates
    }
}

/// The true cone D as the run used it: tilted down by `tilt_deg` when the planner tilted the
/// nominal approach because the arm could not execute it ([`ApproachConstraint::tilted_down`],
/// documented in `docs/constraints.md`), else unchanged. The half-angle θ is never widened.
pub fn as_planned(true_cone: &ApproachConstraint, tilt_deg: f64) -> Result<ApproachConstraint, ConstraintError> {
    if tilt_deg == 0.0 {
        Ok(*true_cone)
    } else {
        true_cone.tilted_down(tilt_deg)
    }
}

/// The elevation of a unit direction above the xy-plane (degrees).
fn elevation_deg(v: &Vector3<f64>) -> f64 {
    v.z.clamp(-1.0, 1.0).asin().to_degrees()
}

#[cfg(test)]
mod tests {
    use super::*;
    use affgrasp_core::OrientationBin;

    #[test]
    fn a_turned_approach_to_a_symmetric_class_is_judged_by_its_elevation() {
        let cone = ApproachConstraint::new(ObjectClass::Can, Task::Pour, OrientationBin::nearest(0.0), 30.0).unwrap();
        let a = cone.direction.into_inner();
        // The same approach turned 90° about z: the same grasp of a can.
        let turned = Vector3::new(-a.y, a.x, a.z);
        let v = TaskVerdict::judge(ObjectClass::Can, Task::Pour, [false; 3], &turned, &cone).unwrap();
        assert!(v.respected() && v.approach_angle_deg < 1e-9, "{v:?}");
        let mug = ApproachConstraint::new(ObjectClass::Mug, Task::Pour, OrientationBin::nearest(0.0), 30.0).unwrap();
        let m = mug.direction.into_inner();
        let v = TaskVerdict::judge(ObjectClass::Mug, Task::Pour, [false; 3], &Vector3::new(-m.y, m.x, m.z), &mug).unwrap();
        assert!(v.approach_violates, "a mug has a handle: a turn is another grasp: {v:?}");
    }

    #[test]
    fn touching_a_part_to_avoid_violates_only_where_psi_says_avoid() {
        let knife = ApproachConstraint::new(ObjectClass::Knife, Task::Cut, OrientationBin::nearest(0.0), 30.0).unwrap();
        let a = knife.direction.into_inner();
        let v = TaskVerdict::judge(ObjectClass::Knife, Task::Cut, [false, true, false], &a, &knife).unwrap();
        assert!(v.contacts_violate && !v.respected());
        let pen = ApproachConstraint::new(ObjectClass::Pen, Task::Poke, OrientationBin::nearest(0.0), 30.0).unwrap();
        let v = TaskVerdict::judge(ObjectClass::Pen, Task::Poke, [true; 3], &pen.direction.into_inner(), &pen).unwrap();
        assert!(v.respected(), "ψ(poke, pen) = 0: the fingers may hold the tip");
    }
}
