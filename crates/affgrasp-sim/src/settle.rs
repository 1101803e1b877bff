//! The run: place the hand, close, hold under six gravity directions, shake, measure; with a
//! table ([`crate::settle_on_table`]) the object first settles on it, the palm approaches, and
//! the hand lifts the object before the holds.

use crate::hand::{build_hand, HandBodies, HAND_GROUP, OBJECT_GROUP, TABLE_GROUP};
use crate::object::SimObject;
use crate::recorder::{body_pose, observe, Frame, Recorder};
use crate::report::{LiftResult, LinkPose, SettleReport, SimFrame};
use crate::schedule::{approach_pose, flexion_target, lift_offset, phases, shake_offset, table_phases, PhaseKind};
use crate::surface_motion::SurfaceMotion;
use crate::table::{insert_table, palm_below_table};
use crate::{SettleParams, SimError, TableGrasp};
use affgrasp_core::Cancel;
use affgrasp_geometry::parry_bridge::{isometry_to_parry, vector_to_parry};
use affgrasp_geometry::TriMesh;
use affgrasp_robot::{HandJoints, Opening, Sdh};
use nalgebra::{Isometry3, Translation3};
use rapier3d::prelude::*;

/// A finger whose contact force on the object exceeds this counts as touching it (N); smaller
/// forces are solver noise of speculative contacts.
const CONTACT_FORCE_N: f64 = 0.01;

/// Simulates the grasp (`palm_pose` = T and `joints` = φ, both in the object frame, as the
/// planner returns them) on the object `mesh` and reports whether it holds: [`SimObject::settle`]
/// on the object prepared from `mesh` (prepare it once to simulate several grasps).
pub fn settle(
    sdh: &Sdh,
    mesh: &TriMesh,
    palm_pose: &Isometry3<f64>,
    joints: &HandJoints,
    params: &SettleParams,
) -> Result<SettleReport, SimError> {
    SimObject::new(mesh, params)?.settle(sdh, palm_pose, joints, params)
}

impl SimObject {
    /// Simulates the grasp (`palm_pose` = T and `joints` = φ, both in the object frame, as the
    /// planner returns them) on this object and reports whether it holds.
    ///
    /// The object frame is the world frame; the object starts at rest at the identity pose. The
    /// palm is kinematic at T; the fingers start open (swivel at its planned value), close along
    /// the planned configuration with gravity off, squeeze, and then gravity acts along ±x, ±y,
    /// ±z in turn for `hold_s` each, followed by a shake of the palm with gravity along −z.
    /// rapier runs single-threaded, so the same inputs give a bit-identical report.
    pub fn settle(
        &self,
        sdh: &Sdh,
        palm_pose: &Isometry3<f64>,
        joints: &HandJoints,
        params: &SettleParams,
    ) -> Result<SettleReport, SimError> {
        params.validate()?;
        self.check_params(params)?;
        check_finite(palm_pose, joints)?;
        Ok(simulate(sdh, self, palm_pose, joints, None, params, None)?.expect("only a raised stop ends a run early"))
    }
}

/// Both protocols: without `table` [`SimObject::settle`]'s, with it
/// [`SimObject::settle_on_table`]'s (inputs already checked); `None` once `stop` is raised.
pub(crate) fn simulate(
    sdh: &Sdh,
    sim_object: &SimObject,
    palm_pose: &Isometry3<f64>,
    joints: &HandJoints,
    table: Option<&TableGrasp>,
    params: &SettleParams,
    stop: Option<&Cancel>,
) -> Result<Option<SettleReport>, SimError> {
    let SimObject { shape: object_shape, contact, aabb, .. } = sim_object;
    let dt = params.timestep_s;

    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    world.integration_parameters.dt = dt as f32;
    world.integration_parameters.num_solver_iterations = params.solver_iterations;

    // The hulls give the object its mass and rest it on the table, as the planner's hold check
    // and the table protocol were measured with; the hand touches the surface's own pieces.
    let mass = object_shape.shape.mass_properties(object_shape.density(params) as f32);
    let object = world.insert_body(RigidBodyBuilder::dynamic().can_sleep(false).additional_mass_properties(mass));
    let object_collider = world.insert_collider(massless_collider(contact.shape.clone(), HAND_GROUP, params), Some(object));
    if table.is_some() {
        world.insert_collider(massless_collider(object_shape.shape.clone(), TABLE_GROUP, params), Some(object));
    }
    // rapier folds the added mass in at the first step; the drift's reference needs it now.
    if let Some(body) = world.bodies.get_mut(object) {
        body.recompute_mass_properties_from_colliders(&world.colliders);
    }
    if let Some(table) = table {
        insert_table(&mut world, aabb, table.table_z, params);
    }
    // With a table the hand waits at the pre-grasp pose; the approach brings it to T.
    let start_pose = table.map_or(*palm_pose, |t| t.pregrasp_palm_pose);
    let opening = table.map_or(Opening::Full, |t| t.opening);
    let hand = build_hand(&mut world, sdh, &start_pose, (joints, opening), params)?;
    let object_mass_kg = object_shape.volume * object_shape.density(params);

    let frame_every = ((params.frame_interval_s / dt).round() as usize).max(1);
    let mut frames = vec![frame(&world, &hand, object, 0.0)];
    let mut next_frame = frame_every;
    let mut recorder = Recorder::new(&world, &hand, object, Frame::Palm);
    let mut surface = SurfaceMotion::new(sdh.contacts(joints).iter().map(|c| palm_pose * c.position).collect());
    let mut penetration = table.map(|t| palm_below_table(&world, &hand, t.table_z));
    let mut results = Vec::new();
    let mut step = 0usize;
    let mut fingers_in_contact = 0;
    let mut finger_forces_n = [0.0; 3];
    // The palm's pose at the start of the current phase, and the object's height at rest.
    let mut base = start_pose;
    let mut rest_height = 0.0;
    let mut lift = None;
    let phase_list = if table.is_some() { table_phases(params) } else { phases(params) };
    for phase in &phase_list {
        world.gravity = vector_to_parry(&phase.gravity);
        match phase.kind {
            // Before closing the drift is the object's motion in the scene (from its start, then
            // from its rest on the table); closing measures it in the palm.
            PhaseKind::TableSettle | PhaseKind::Approach => {
                recorder = Recorder::new(&world, &hand, object, Frame::World);
                surface.restart(&world, object);
            }
            PhaseKind::Close => recorder = Recorder::new(&world, &hand, object, Frame::Palm),
            PhaseKind::Lift | PhaseKind::Hold | PhaseKind::Shake => {}
        }
        recorder.start_phase();
        let in_scene = matches!(phase.kind, PhaseKind::TableSettle | PhaseKind::Approach);
        if phase.kind == PhaseKind::TableSettle {
            set_damping(&mut world, object, params.rest_damping_per_s);
            set_rest(&mut world, object, Some(params));
        }
        if phase.kind == PhaseKind::Close {
            set_rest(&mut world, object, None);
        }
        for k in 0..phase.steps {
            if stop.is_some_and(Cancel::is_cancelled) {
                return Ok(None);
            }
            let t = (k + 1) as f64 * dt;
            match phase.kind {
                PhaseKind::Close => drive_fingers(&mut world, &hand, t, params),
                PhaseKind::Approach => {
                    set_palm(&mut world, &hand, &approach_pose(&start_pose, palm_pose, (k + 1) as f64 / phase.steps as f64))
                }
                PhaseKind::Lift => set_palm(&mut world, &hand, &(lift_offset(t, params) * base)),
                PhaseKind::Shake => set_palm(&mut world, &hand, &(Translation3::from(shake_offset(t, params)) * base)),
                PhaseKind::TableSettle | PhaseKind::Hold => {}
            }
            world.step();
            step += 1;
            recorder.measure(&world, &hand, object);
            if in_scene {
                surface.measure(&world, object);
            }
            if let (Some(depth), Some(t)) = (penetration.as_mut(), table) {
                *depth = f64::max(*depth, palm_below_table(&world, &hand, t.table_z));
            }
            if step == next_frame {
                frames.push(frame(&world, &hand, object, step as f64 * dt));
                next_frame += frame_every;
            }
            if params.stop_at_first_failure && has_failed(phase.kind, recorder.phase_max(), params) {
                break;
            }
        }
        let (drift, rotation) = recorder.phase_max();
        let failed = has_failed(phase.kind, (drift, rotation), params);
        match phase.kind {
            PhaseKind::TableSettle => {
                set_damping(&mut world, object, 0.0);
                rest_height = observe(&world, &hand, object, Frame::World).0.z;
                // Where the object came to rest counts, not how it got there.
                results.push(recorder.phase_result(phase.name, surface.current() <= params.max_drift_m));
            }
            PhaseKind::Approach => {
                base = *palm_pose;
                results.push(recorder.phase_result(phase.name, surface.max() <= params.max_drift_m));
            }
            PhaseKind::Close => {
                finger_forces_n = finger_forces(&world, &hand, object_collider, dt);
                fingers_in_contact = finger_forces_n.iter().filter(|&&f| f > CONTACT_FORCE_N).count();
                results.push(recorder.phase_result(phase.name, fingers_in_contact >= 2));
                // Drift after closing is measured from here.
                recorder = Recorder::new(&world, &hand, object, Frame::Palm);
            }
            PhaseKind::Lift => {
                base = lift_offset(params.lift_s, params) * base;
                let raised_m = observe(&world, &hand, object, Frame::World).0.z - rest_height;
                let success = raised_m >= params.lift_min_rise_m && !failed;
                lift = Some(LiftResult { success, raised_m, max_drift_m: drift, max_rotation_deg: rotation });
                results.push(recorder.phase_result(phase.name, success));
            }
            PhaseKind::Hold | PhaseKind::Shake => results.push(recorder.phase_result(phase.name, !failed)),
        }
        if params.stop_at_first_failure && results.last().is_some_and(|r| !r.held) {
            break;
        }
    }
    if step + frame_every != next_frame {
        frames.push(frame(&world, &hand, object, step as f64 * dt));
    }
    let after_close = results.iter().position(|r| r.name == "close").map_or(0, |i| i + 1);
    let drift_m = results.iter().skip(after_close).map(|r| r.max_drift_m).fold(0.0, f64::max);
    let rotation_deg = results.iter().skip(after_close).map(|r| r.max_rotation_deg).fold(0.0, f64::max);
    Ok(Some(SettleReport {
        success: results.iter().all(|r| r.held),
        drift_m,
        rotation_deg,
        phases: results,
        fingers_in_contact,
        finger_forces_n,
        object_mass_kg,
        convex_parts: object_shape.parts,
        contact_pieces: contact.pieces,
        steps: step,
        lift,
        palm_table_penetration_m: penetration,
        frames,
    }))
}

/// A massless collider of the object (its body carries the hulls' mass) that touches only `with`.
fn massless_collider(shape: SharedShape, with: Group, params: &SettleParams) -> ColliderBuilder {
    ColliderBuilder::new(shape).density(0.0).friction(params.friction as f32).restitution(0.0).collision_groups(InteractionGroups::new(
        OBJECT_GROUP,
        with,
        InteractionTestMode::And,
    ))
}

/// Whether a phase of `kind` whose largest drift and rotation so far are `(drift, rotation)`
/// has failed, whatever follows: a lift, hold or shake fails on its largest values (a lift also
/// fails when it does not rise far enough, which only its end tells). The other phases are judged
/// at their end, on other measures.
fn has_failed(kind: PhaseKind, (drift, rotation): (f64, f64), params: &SettleParams) -> bool {
    match kind {
        PhaseKind::Lift => drift > params.lift_max_drift_m || rotation > params.lift_max_rotation_deg,
        PhaseKind::Hold | PhaseKind::Shake => drift > params.max_drift_m || rotation > params.max_rotation_deg,
        PhaseKind::TableSettle | PhaseKind::Approach | PhaseKind::Close => false,
    }
}

/// Rejects a non-finite pose; `what` names it in the error.
pub(crate) fn check_finite_pose(pose: &Isometry3<f64>, what: &'static str) -> Result<(), SimError> {
    let q = pose.rotation.quaternion();
    let values = pose.translation.vector.iter().chain(q.coords.iter());
    if !values.into_iter().all(|v| v.is_finite()) {
        return Err(SimError::NonFinite { what, detail: format!("{pose:?}") });
    }
    Ok(())
}

pub(crate) fn check_finite(palm_pose: &Isometry3<f64>, joints: &HandJoints) -> Result<(), SimError> {
    check_finite_pose(palm_pose, "palm pose")?;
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

/// Moves the kinematic palm to `pose` over the next step.
fn set_palm(world: &mut PhysicsWorld, hand: &HandBodies, pose: &Isometry3<f64>) {
    if let Some(palm) = world.bodies.get_mut(hand.palm) {
        palm.set_next_kinematic_position(isometry_to_parry(pose));
    }
}

/// Sets every flexion motor's target for time `t` since the start of closing.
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

fn frame(world: &PhysicsWorld, hand: &HandBodies, object: RigidBodyHandle, t_s: f64) -> SimFrame {
    let links = hand
        .links
        .iter()
        .zip(&hand.link_names)
        .map(|(&(body, link_in_body), name)| LinkPose { name: name.clone(), pose: body_pose(world, body) * link_in_body })
        .collect();
    SimFrame { t_s, object: body_pose(world, object), links }
}

/// With `resting` (from the table settle until the hand closes) the object falls asleep once it
/// is still ([`SettleParams::rest_speed_m_s`]), and a touch wakes it; without, it is kept awake
/// and woken.
fn set_rest(world: &mut PhysicsWorld, object: RigidBodyHandle, resting: Option<&SettleParams>) {
    if let Some(body) = world.bodies.get_mut(object) {
        let activation = body.activation_mut();
        match resting {
            Some(params) => {
                activation.normalized_linear_threshold = params.rest_speed_m_s as f32;
                activation.angular_threshold = RigidBodyActivation::default_angular_threshold();
                activation.time_until_sleep = params.rest_time_s as f32;
            }
            None => {
                *activation = RigidBodyActivation::cannot_sleep();
                body.wake_up(true);
            }
        }
    }
}

/// Sets the damping of the object's linear and angular motion (1/s).
fn set_damping(world: &mut PhysicsWorld, object: RigidBodyHandle, damping: f64) {
    if let Some(body) = world.bodies.get_mut(object) {
        body.set_linear_damping(damping as f32);
        body.set_angular_damping(damping as f32);
    }
}
