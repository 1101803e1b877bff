//! The SDH as rapier bodies: a kinematic palm (with the knuckles welded on at the planned
//! swivel) and one dynamic body per flexion link, joined by motorised revolute impulse joints
//! along the URDF axes.
//!
//! Impulse joints rather than multibody joints: the palm is a kinematic body that moves during
//! the shake, and an impulse joint hands the palm's velocity to the finger links through the
//! constraint, so the object sees fingers that move with the palm (a multibody's kinematic root
//! is re-posed instead). Light links between a kinematic palm and the object let the iterative
//! solver creep; each flexion link carries the drive's reflected rotor inertia
//! ([`SettleParams::joint_armature`]), which stops that (measurements in `docs/sim.md`).

use crate::{SettleParams, SimError};
use affgrasp_geometry::parry_bridge::isometry_to_parry;
use affgrasp_robot::{Finger, HandJoints, JointKind, Opening, Sdh};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;

/// Collision group of every hand collider; hand links never collide with each other (the URDF
/// boxes of adjacent links overlap at the joints).
pub(crate) const HAND_GROUP: Group = Group::GROUP_1;
/// Collision group of the object.
pub(crate) const OBJECT_GROUP: Group = Group::GROUP_2;
/// Collision group of the table ([`crate::settle_on_table`]): it touches the fingers and the
/// object (the kinematic palm gets no response from a static collider anyway).
pub(crate) const TABLE_GROUP: Group = Group::GROUP_3;

/// One motorised flexion joint: its target moves open → planned → planned + squeeze.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Motor {
    pub joint: ImpulseJointHandle,
    pub open: f64,
    pub planned: f64,
}

/// The hand in the world: bodies, colliders by finger, motors, and where each URDF link sits.
pub(crate) struct HandBodies {
    pub palm: RigidBodyHandle,
    /// The collision shapes on the palm body (the palm and the welded knuckles).
    pub palm_colliders: Vec<ColliderHandle>,
    /// Per model link: its body and the link frame in that body's frame.
    pub links: Vec<(RigidBodyHandle, Isometry3<f64>)>,
    pub link_names: Vec<String>,
    /// Colliders of each finger's proximal and distal links, in [`Finger::ALL`] order.
    pub finger_colliders: [Vec<ColliderHandle>; 3],
    pub motors: Vec<Motor>,
}

/// The names of the flexion joints of `finger`: `[proximal, distal]`.
fn flexion_joint_names(finger: Finger) -> [String; 2] {
    let name = finger.name();
    [format!("sdh_{name}_proximal_joint"), format!("sdh_{name}_distal_joint")]
}

/// Rotation taking rapier's joint axis (local x) onto `axis`.
fn align_x(axis: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::x(), axis)
        .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI))
}

/// Builds the hand with its palm at `palm_pose` (T, or the pre-grasp pose) with the swivel at its
/// planned value and the flexion joints open as `opening` says, into `world`.
pub(crate) fn build_hand(
    world: &mut PhysicsWorld,
    sdh: &Sdh,
    palm_pose: &Isometry3<f64>,
    (joints, opening): (&HandJoints, Opening),
    params: &SettleParams,
) -> Result<HandBodies, SimError> {
    let model = sdh.model();
    // Planned values of every joint (mimic included); this also checks the limits.
    let planned = model.joint_values(&sdh.model_q(joints))?;
    let open = sdh.opened(joints, params.open_rad, opening);
    let mut flexion_joints = Vec::with_capacity(6);
    for finger in Finger::ALL {
        for (k, name) in flexion_joint_names(finger).into_iter().enumerate() {
            let index = model.joint_index(&name).map_err(|_| SimError::MissingModelPart { what: "joint", name: name.clone() })?;
            flexion_joints.push((index, open.flexion[finger.index()][k]));
        }
    }
    let open_poses = sdh.link_poses(&Isometry3::identity(), &open)?;

    let links = model.links();
    let root = model.root();
    // Parent-first order: by depth in the tree (stable, so ties keep URDF order).
    let mut order: Vec<usize> = (0..links.len()).filter(|&l| l != root).collect();
    order.sort_by_key(|&l| model.chain_to(l).len());

    let palm = world.insert_body(RigidBodyBuilder::kinematic_position_based().pose(isometry_to_parry(palm_pose)).can_sleep(false));
    let mut placed: Vec<Option<(RigidBodyHandle, Isometry3<f64>)>> = vec![None; links.len()];
    placed[root] = Some((palm, Isometry3::identity()));
    let mut motors = Vec::new();
    for &link in &order {
        let joint_index = links[link]
            .parent_joint
            .ok_or_else(|| SimError::UnsupportedModel { reason: format!("link `{}` is a second root", links[link].name) })?;
        let joint = &model.joints()[joint_index];
        let (parent_body, parent_in_body) = placed[joint.parent]
            .ok_or_else(|| SimError::UnsupportedModel { reason: format!("joint `{}` is reached before its parent link", joint.name) })?;
        let flexion = flexion_joints.iter().find(|(j, _)| *j == joint_index).map(|&(_, open)| open);
        match (joint.kind, flexion) {
            (JointKind::Fixed, _) => placed[link] = Some((parent_body, parent_in_body * joint.origin)),
            // The swivel and its mimic do not move while the hand grasps: their links are welded
            // to the parent at the planned value (the mimic's value is multiplier · swivel + offset,
            // from the model).
            (JointKind::Revolute | JointKind::Continuous, None) => {
                placed[link] = Some((parent_body, parent_in_body * joint.transform(planned[joint_index])))
            }
            (JointKind::Revolute | JointKind::Continuous, Some(open_value)) => {
                // The drive's torque limit is the URDF's effort (the SDH's data in the bundled model).
                let max_torque = joint.limits.and_then(|l| l.max_effort).ok_or_else(|| SimError::UnsupportedModel {
                    reason: format!("flexion joint `{}` has no effort limit (the motors need the drive's largest torque)", joint.name),
                })?;
                let pose = palm_pose * open_poses[link];
                let align = align_x(&joint.axis);
                // The drive's reflected rotor inertia: a rotational inertia about the joint axis
                // (the body frame is the joint frame), with no mass of its own.
                let armature = MassProperties::with_principal_inertia_frame(
                    Vector::ZERO,
                    0.0,
                    Vector::new(params.joint_armature as f32, 0.0, 0.0),
                    isometry_to_parry(&Isometry3::from_parts(Default::default(), align)).rotation,
                );
                let body = world.insert_body(
                    RigidBodyBuilder::dynamic().pose(isometry_to_parry(&pose)).additional_mass_properties(armature).can_sleep(false),
                );
                placed[link] = Some((body, Isometry3::identity()));
                let frame1 = parent_in_body * joint.origin * align;
                let frame2 = Isometry3::from_parts(Default::default(), align);
                let mut builder = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
                    .local_frame1(isometry_to_parry(&frame1))
                    .local_frame2(isometry_to_parry(&frame2))
                    .contacts_enabled(false)
                    .motor_model(JointAxis::AngX, MotorModel::ForceBased)
                    .motor_position(JointAxis::AngX, open_value as f32, params.finger_stiffness as f32, params.finger_damping as f32)
                    .motor_max_force(JointAxis::AngX, max_torque as f32);
                if let (JointKind::Revolute, Some(l)) = (joint.kind, joint.limits) {
                    builder = builder.limits(JointAxis::AngX, [l.lower as f32, l.upper as f32]);
                }
                let handle = world.insert_impulse_joint(parent_body, body, builder.build());
                motors.push(Motor { joint: handle, open: open_value, planned: planned[joint_index] });
            }
            (JointKind::Prismatic, _) => {
                return Err(SimError::UnsupportedModel {
                    reason: format!("prismatic joint `{}` (the hand is simulated with revolute motors only)", joint.name),
                })
            }
        }
    }
    let placed: Vec<(RigidBodyHandle, Isometry3<f64>)> = placed.into_iter().flatten().collect();
    if placed.len() != links.len() {
        return Err(SimError::UnsupportedModel { reason: "some links are not connected to the palm".into() });
    }

    check_masses(model.links(), &placed, palm)?;
    let link_colliders = attach_colliders(world, model.links(), &placed, params);

    let mut finger_colliders: [Vec<ColliderHandle>; 3] = Default::default();
    for finger in Finger::ALL {
        for part in ["proximal", "distal"] {
            let name = format!("sdh_{}_{part}", finger.name());
            let index = model.link_index(&name).map_err(|_| SimError::MissingModelPart { what: "link", name: name.clone() })?;
            if link_colliders[index].is_empty() {
                return Err(SimError::UnsupportedModel { reason: format!("finger link `{name}` has no collision shape") });
            }
            finger_colliders[finger.index()].extend(&link_colliders[index]);
        }
    }
    let palm_colliders = placed.iter().zip(&link_colliders).filter(|((body, _), _)| *body == palm).flat_map(|(_, c)| c.clone()).collect();
    Ok(HandBodies {
        palm,
        palm_colliders,
        links: placed,
        link_names: links.iter().map(|l| l.name.clone()).collect(),
        finger_colliders,
        motors,
    })
}

/// Every moving body needs a mass: the URDF masses of the links merged into it must add up to
/// more than zero.
fn check_masses(
    links: &[affgrasp_robot::Link],
    placed: &[(RigidBodyHandle, Isometry3<f64>)],
    palm: RigidBodyHandle,
) -> Result<(), SimError> {
    for (link, &(body, _)) in links.iter().zip(placed) {
        if body == palm {
            continue;
        }
        let mass: f64 = placed.iter().zip(links).filter(|((b, _), _)| *b == body).filter_map(|(_, l)| l.mass).sum();
        if mass.is_nan() || mass <= 0.0 {
            return Err(SimError::UnsupportedModel { reason: format!("moving link `{}` has no mass (URDF inertial)", link.name) });
        }
    }
    Ok(())
}

/// The links' collision primitives on their bodies, each carrying its share of the link's URDF
/// mass; a link with a mass but no primitive gets a massive ball that touches nothing.
fn attach_colliders(
    world: &mut PhysicsWorld,
    links: &[affgrasp_robot::Link],
    placed: &[(RigidBodyHandle, Isometry3<f64>)],
    params: &SettleParams,
) -> Vec<Vec<ColliderHandle>> {
    // The table group is only present in `settle_on_table`'s world.
    let groups = InteractionGroups::new(HAND_GROUP, OBJECT_GROUP | TABLE_GROUP, InteractionTestMode::And);
    let mut out = vec![Vec::new(); links.len()];
    for ((link, &(body, link_in_body)), colliders) in links.iter().zip(placed).zip(&mut out) {
        let mass = link.mass.unwrap_or(0.0);
        if link.collision.is_empty() && mass > 0.0 {
            let at = Isometry3::from_parts(Translation3::from(link.center_of_mass.coords), Default::default());
            let ball = ColliderBuilder::ball(0.01)
                .position(isometry_to_parry(&(link_in_body * at)))
                .collision_groups(InteractionGroups::none())
                .solver_groups(InteractionGroups::none())
                .mass(mass as f32);
            world.insert_collider(ball, Some(body));
        }
        for shape in &link.collision {
            let (offset, parry_shape) = shape.to_parry();
            let collider = ColliderBuilder::new(parry_shape)
                .position(isometry_to_parry(&(link_in_body * offset)))
                .friction(params.friction as f32)
                .restitution(0.0)
                .collision_groups(groups)
                .mass((mass / link.collision.len() as f64) as f32);
            colliders.push(world.insert_collider(collider, Some(body)));
        }
    }
    out
}
