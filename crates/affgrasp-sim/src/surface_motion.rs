//! How far the object's surface under the planned contacts moved in the scene: the farthest any
//! of those object-fixed points went from where it was at a reference pose. Before the hand
//! closes this, not the turn of the object's frame or the drift of its centre of mass, says
//! whether the object is still where the grasp was planned: a marker rolling 15° about its own
//! axis moves the surface under the pads by 2.5 mm, and a bottle nudged 7° off upright by 1 cm at
//! the pads' height, while a knife turning 15° about a point beside its handle moves the handle
//! out from between the fingers.

use crate::recorder::body_pose;
use nalgebra::{Isometry3, Point3};
use rapier3d::prelude::*;

/// The object's surface motion from a reference pose, and its largest value since.
pub(crate) struct SurfaceMotion {
    /// The followed points in the object body's frame (the object frame: the body starts at identity).
    points: Vec<Point3<f64>>,
    reference: Isometry3<f64>,
    current: f64,
    max: f64,
}

impl SurfaceMotion {
    /// Follows the object-fixed points at `points` (object frame, where the object starts).
    pub(crate) fn new(points: Vec<Point3<f64>>) -> Self {
        SurfaceMotion { points, reference: Isometry3::identity(), current: 0.0, max: 0.0 }
    }

    /// Measures from the object's pose now.
    pub(crate) fn restart(&mut self, world: &PhysicsWorld, object: RigidBodyHandle) {
        self.reference = body_pose(world, object);
        self.current = 0.0;
        self.max = 0.0;
    }

    pub(crate) fn measure(&mut self, world: &PhysicsWorld, object: RigidBodyHandle) {
        self.current = self.displacement(&body_pose(world, object));
        self.max = self.max.max(self.current);
    }

    /// The farthest the followed points are from where they were at the reference, with the
    /// object at `pose` (m); a pose rapier could not keep finite (it quarantines such bodies)
    /// counts as lost.
    fn displacement(&self, pose: &Isometry3<f64>) -> f64 {
        let moved = |p: &Point3<f64>| (pose * p - self.reference * p).norm();
        // `f64::max` would drop a NaN; a point that is not finite is lost.
        self.points.iter().map(moved).map(|d| if d.is_finite() { d } else { f64::INFINITY }).fold(0.0, f64::max)
    }

    /// The latest displacement (m).
    pub(crate) fn current(&self) -> f64 {
        self.current
    }

    /// The largest displacement since the last restart (m).
    pub(crate) fn max(&self) -> f64 {
        self.max
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion, Vector3};

    /// Pads on the equator of a marker 19 mm thick lying along x, its axis 9.5 mm above the origin.
    fn pads_on_a_marker() -> SurfaceMotion {
        SurfaceMotion::new(vec![Point3::new(-0.03, 0.0095, 0.0095), Point3::new(0.03, 0.0095, 0.0095), Point3::new(0.0, -0.0095, 0.0095)])
    }

    #[test]
    fn a_roll_about_the_objects_own_axis_moves_the_pads_little() {
        let axis = Translation3::new(0.0, 0.0, 0.0095);
        let roll = axis * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 15f64.to_radians()) * axis.inverse();
        let moved = pads_on_a_marker().displacement(&Isometry3::from(roll));
        // The chord of 15° on a 9.5 mm radius.
        assert!((moved - 2.0 * 0.0095 * (7.5f64).to_radians().sin()).abs() < 1e-9, "{moved}");
    }

    #[test]
    fn the_same_turn_about_a_point_beside_the_object_moves_them_out_of_the_hand() {
        let pivot = Translation3::new(0.1, 0.0, 0.0);
        let turn = pivot * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 15f64.to_radians()) * pivot.inverse();
        assert!(pads_on_a_marker().displacement(&Isometry3::from(turn)) > 0.02);
    }

    #[test]
    fn a_pose_that_is_not_finite_counts_as_lost() {
        let lost = Isometry3::from_parts(Translation3::new(f64::NAN, 0.0, 0.0), UnitQuaternion::identity());
        assert_eq!(pads_on_a_marker().displacement(&lost), f64::INFINITY);
    }
}
