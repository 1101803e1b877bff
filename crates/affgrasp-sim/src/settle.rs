//! The run: place the hand, close, hold under six gravity directions, shake, measure.

use crate::hand::{build_hand, HandBodies, HAND_GROUP, OBJECT_GROUP};
use crate::object::decompose;
use crate::report::{LinkPose, PhaseResult, SettleReport, SimFrame};
use crate::schedule::{flexion_target, phases, shake_offset, PhaseKind};
use crate::{SettleParams, SimError};
use affgrasp_geometry::parry_bridge::{isometry_from_parry, isometry_to_parry, vector_from_parry, vector_to_parry};
use affgrasp_geometry::TriMesh;
use affgrasp_robot::{HandJoints, Sdh};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;

/// A finger whose contact force on the object exceeds this counts as touching it (N); smaller
/// forces are solver noise of speculative contacts.
const CONTACT_FORCE_N: f64 = 0.01;

/// Simulates the grasp (`palm_pose` = T and `joints` = φ, both in the object frame, as the
/// planner returns them) on the object `mesh` and reports whether it holds.
///
/// The object frame is the world frame; the object starts at rest at the identity pose. The
/// palm is kinematic at T; the fingers start open (swivel at its planned value), close along
/// the planned configuration with gravity off, squeeze, and then gravity acts along ±x, ±y, ±z
/// in turn for `hold_s` each, followed by a shake of the palm with gravity along −z. rapier runs
/// single-threaded, so the same inputs give a bit-identical report.
pub fn settle(
    sdh: &Sdh,
    mesh: &TriMesh,
    palm_pose: &Isometry3<f64>,
    joints: &HandJoints,
    params: &SettleParams,
) -> Result<SettleReport, SimError> {
    params.validate()?;
    check_finite(palm_pose, joints)?;
    let object_shape = decompose(mesh, params)?;
    let dt = params.timestep_s;

    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    world.integration_parameters.dt = dt as f32;
    world.integration_parameters.num_solver_iterations = params.solver_iterations;

    let object = world.insert_body(RigidBodyBuilder::dynamic().can_sleep(false));
    let object_collider = world.insert_collider(
        ColliderBuilder::new(object_shape.shape.clone())
            .density(params.density as f32)
            .friction(params.friction as f32)
            .restitution(0.0)
            .collision_groups(InteractionGroups::new(OBJECT_GROUP, HAND_GROUP, InteractionTestMode::And)),
        Some(object),
    );
    let hand = build_hand(&mut world, sdh, palm_pose, joints, params)?;
    let object_mass_kg = object_shape.volume * params.density;

    let frame_every = ((params.frame_interval_s / dt).round() as usize).max(1);
    let mut frames = vec![frame(&world, &hand, object, 0.0)];
    let mut next_frame = frame_every;
    let mut recorder = Recorder::new(&world, &hand, object);
    let mut results = Vec::new();
    let mut step = 0usize;
    let mut fingers_in_contact = 0;
    let mut finger_forces_n = [0.0; 3];
    let mut shake_start = 0usize;
    for phase in phases(params) {
        let gravity = match phase.kind {
            PhaseKind::Close => Vector3::zeros(),
            PhaseKind::Gravity(direction) => direction * params.gravity,
            PhaseKind::Shake => -Vector3::z() * params.gravity,
        };
        world.gravity = vector_to_parry(&gravity);
        if phase.kind == PhaseKind::Shake {
            shake_start = step;
        }
        recorder.start_phase();
        for _ in 0..phase.steps {
            let t_next = (step + 1) as f64 * dt;
            match phase.kind {
                PhaseKind::Close => drive_fingers(&mut world, &hand, t_next, params),
                PhaseKind::Shake => {
                    let offset = shake_offset((step + 1 - shake_start) as f64 * dt, params);
                    let pose = Translation3::from(offset) * hand.palm_pose;
                    if let Some(palm) = world.bodies.get_mut(hand.palm) {
                        palm.set_next_kinematic_position(isometry_to_parry(&pose));
                    }
                }
                PhaseKind::Gravity(_) => {}
            }
            world.step();
            step += 1;
            recorder.measure(&world, &hand, object);
            if step == next_frame {
                frames.push(frame(&world, &hand, object, step as f64 * dt));
                next_frame += frame_every;
            }
        }
        if phase.kind == PhaseKind::Close {
            finger_forces_n = finger_forces(&world, &hand, object_collider, dt);
            fingers_in_contact = finger_forces_n.iter().filter(|&&f| f > CONTACT_FORCE_N).count();
            let close = recorder.phase_result(phase.name, fingers_in_contact >= 2);
            results.push(close);
            // Drift after closing is measured from here.
            recorder.rebase_to(relative(&world, &hand, object));
        } else {
            let (drift, rotation) = recorder.phase_max();
            let held = drift <= params.max_drift_m && rotation <= params.max_rotation_deg;
            results.push(recorder.phase_result(phase.name, held));
        }
    }
    if step + frame_every != next_frame {
        frames.push(frame(&world, &hand, object, step as f64 * dt));
    }
    let drift_m = results.iter().skip(1).map(|r| r.max_drift_m).fold(0.0, f64::max);
    let rotation_deg = results.iter().skip(1).map(|r| r.max_rotation_deg).fold(0.0, f64::max);
    Ok(SettleReport {
        success: results.iter().all(|r| r.held),
        drift_m,
        rotation_deg,
        phases: results,
        fingers_in_contact,
        finger_forces_n,
        object_mass_kg,
        convex_parts: object_shape.parts,
        steps: step,
        frames,
    })
}

fn check_finite(palm_pose: &Isometry3<f64>, joints: &HandJoints) -> Result<(), SimError> {
    let q = palm_pose.rotation.quaternion();
    let pose_values = palm_pose.translation.vector.iter().chain(q.coords.iter());
    if !pose_values.into_iter().all(|v| v.is_finite()) {
        return Err(SimError::NonFinite { what: "palm pose", detail: format!("{palm_pose:?}") });
    }
    let values = joints.to_array();
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        return Err(SimError::NonFinite {
            what: "hand joint",
            detail: format!(
                "entry {i} of [swivel, f1 proximal, f1 distal, f2 proximal, f2 distal, thumb proximal, thumb distal] is {}",
                values[i]
            ),
        });
    }
    Ok(())
}

/// Sets every flexion motor's target for time `t`.
fn drive_fingers(world: &mut PhysicsWorld, hand: &HandBodies, t: f64, params: &SettleParams) {
    for motor in &hand.motors {
        let target = flexion_target(motor.open, motor.planned, t, params);
        if let Some(joint) = world.impulse_joints.get_mut(motor.joint, false) {
            joint.data.set_motor_position(JointAxis::AngX, target as f32, params.finger_stiffness as f32, params.finger_damping as f32);
        }
    }
}

/// Contact force (N) of each finger's links on the object in the last step.
fn finger_forces(world: &PhysicsWorld, hand: &HandBodies, object: ColliderHandle, dt: f64) -> [f64; 3] {
    std::array::from_fn(|finger| {
        let impulse: f64 = hand.finger_colliders[finger]
            .iter()
            .filter_map(|&c| world.narrow_phase.contact_pair(c, object))
            .map(|pair| f64::from(pair.total_impulse_magnitude()))
            .sum();
        impulse / dt
    })
}

fn body_pose(world: &PhysicsWorld, body: RigidBodyHandle) -> Isometry3<f64> {
    world.bodies.get(body).map_or_else(Isometry3::identity, |rb| isometry_from_parry(rb.position()))
}

fn frame(world: &PhysicsWorld, hand: &HandBodies, object: RigidBodyHandle, t_s: f64) -> SimFrame {
    let links = hand
        .links
        .iter()
        .zip(&hand.link_names)
        .map(|(&(body, link_in_body), name)| LinkPose { name: name.clone(), pose: body_pose(world, body) * link_in_body })
        .collect();
    SimFrame { t_s, object: body_pose(world, object), links }
}

/// The object's centre of mass and orientation in the palm frame.
fn relative(world: &PhysicsWorld, hand: &HandBodies, object: RigidBodyHandle) -> (Point3<f64>, UnitQuaternion<f64>) {
    let palm = body_pose(world, hand.palm);
    let pose = body_pose(world, object);
    let local_com = world.bodies.get(object).map_or_else(Vector3::zeros, |rb| vector_from_parry(rb.local_center_of_mass()));
    let com = pose * Point3::from(local_com);
    (palm.inverse_transform_point(&com), palm.rotation.inverse() * pose.rotation)
}

/// Tracks the drift from a reference pose (start, then end of closing) and its maximum per phase.
struct Recorder {
    reference: (Point3<f64>, UnitQuaternion<f64>),
    current: (f64, f64),
    phase_max: (f64, f64),
}

impl Recorder {
    fn new(world: &PhysicsWorld, hand: &HandBodies, object: RigidBodyHandle) -> Self {
        Recorder { reference: relative(world, hand, object), current: (0.0, 0.0), phase_max: (0.0, 0.0) }
    }

    fn start_phase(&mut self) {
        self.phase_max = self.current;
    }

    fn measure(&mut self, world: &PhysicsWorld, hand: &HandBodies, object: RigidBodyHandle) {
        let (com, rotation) = relative(world, hand, object);
        // A state rapier could not keep finite (it quarantines such bodies) counts as lost.
        let finite = |v: f64| if v.is_finite() { v } else { f64::INFINITY };
        let drift = finite((com - self.reference.0).norm());
        let angle = finite(self.reference.1.angle_to(&rotation).to_degrees());
        self.current = (drift, angle);
        self.phase_max = (self.phase_max.0.max(drift), self.phase_max.1.max(angle));
    }

    fn rebase_to(&mut self, reference: (Point3<f64>, UnitQuaternion<f64>)) {
        self.reference = reference;
        self.current = (0.0, 0.0);
        self.phase_max = (0.0, 0.0);
    }

    fn phase_max(&self) -> (f64, f64) {
        self.phase_max
    }

    fn phase_result(&self, name: &'static str, held: bool) -> PhaseResult {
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
