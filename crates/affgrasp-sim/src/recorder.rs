//! Drift measurement: the object's pose in the world or palm frame against a reference, and its
//! largest deviation per phase.

use crate::hand::HandBodies;
use crate::report::PhaseResult;
use affgrasp_geometry::parry_bridge::{isometry_from_parry, vector_from_parry};
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;

/// The frame the drift is measured in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Frame {
    /// The world = object frame: how far the object moved in the scene.
    World,
    /// The palm frame: how far the object moved in the hand.
    Palm,
}

/// The object's centre of mass and orientation.
pub(crate) type Observation = (Point3<f64>, UnitQuaternion<f64>);

pub(crate) fn body_pose(world: &PhysicsWorld, body: RigidBodyHandle) -> Isometry3<f64> {
    world.bodies.get(body).map_or_else(Isometry3::identity, |rb| isometry_from_parry(rb.position()))
}

/// The object's centre of mass and orientation in `frame`.
pub(crate) fn observe(world: &PhysicsWorld, hand: &HandBodies, object: RigidBodyHandle, frame: Frame) -> Observation {
    let reference = match frame {
        Frame::World => Isometry3::identity(),
        Frame::Palm => body_pose(world, hand.palm),
    };
    let pose = body_pose(world, object);
    let local_com = world.bodies.get(object).map_or_else(Vector3::zeros, |rb| vector_from_parry(rb.local_center_of_mass()));
    let com = pose * Point3::from(local_com);
    (reference.inverse_transform_point(&com), reference.rotation.inverse() * pose.rotation)
}

/// Tracks the drift from a reference pose (taken at the start of a phase or the end of closing)
/// and its maximum per phase.
pub(crate) struct Recorder {
    frame: Frame,
    reference: Observation,
    current: (f64, f64),
    phase_max: (f64, f64),
}

impl Recorder {
    /// A recorder measuring in `frame` from the object's pose now.
    pub(crate) fn new(world: &PhysicsWorld, hand: &HandBodies, object: RigidBodyHandle, frame: Frame) -> Self {
        Recorder { frame, reference: observe(world, hand, object, frame), current: (0.0, 0.0), phase_max: (0.0, 0.0) }
    }

    pub(crate) fn start_phase(&mut self) {
        self.phase_max = self.current;
    }

    pub(crate) fn measure(&mut self, world: &PhysicsWorld, hand: &HandBodies, object: RigidBodyHandle) {
        let (com, rotation) = observe(world, hand, object, self.frame);
        // A state rapier could not keep finite (it quarantines such bodies) counts as lost.
        let finite = |v: f64| if v.is_finite() { v } else { f64::INFINITY };
        let drift = finite((com - self.reference.0).norm());
        let angle = finite(self.reference.1.angle_to(&rotation).to_degrees());
        self.current = (drift, angle);
        self.phase_max = (self.phase_max.0.max(drift), self.phase_max.1.max(angle));
    }

    /// The largest (drift, rotation) since the phase started.
    pub(crate) fn phase_max(&self) -> (f64, f64) {
        self.phase_max
    }

    pub(crate) fn phase_result(&self, name: &'static str, held: bool) -> PhaseResult {
        PhaseResult {
            name,
            drift_m: self.current.0,
            rotation_deg: self.current.1,
            max_drift_m: self.phase_max.0,
            max_rotation_deg: self.phase_max.1,
            held,
        }
    }
}
