//! URDF text → validated [`KinematicModel`] (through urdf-rs), with a typed error for every way a
//! description can be broken.

use crate::model::{Joint, JointKind, JointLimits, KinematicModel, Link, Mimic};
use crate::shapes::{LinkShape, Primitive};
use crate::RobotError;
use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use std::collections::{HashMap, VecDeque};
use std::path::Path;

impl KinematicModel {
    /// Loads and validates a URDF file.
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<Self, RobotError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| RobotError::Io { path: path.to_path_buf(), source })?;
        Self::from_urdf_str(&text, &path.display().to_string())
    }

    /// Parses and validates URDF text; `origin` names it in error messages.
    pub fn from_urdf_str(text: &str, origin: &str) -> Result<Self, RobotError> {
        let robot = urdf_rs::read_from_string(text).map_err(|e| RobotError::Parse { origin: origin.to_string(), reason: e.to_string() })?;
        build(&robot)
    }
}

fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = p.xyz.0;
    let [r, pi, ya] = p.rpy.0;
    Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::from_euler_angles(r, pi, ya))
}

fn build(robot: &urdf_rs::Robot) -> Result<KinematicModel, RobotError> {
    let name = robot.name.clone();
    if robot.links.is_empty() {
        return Err(RobotError::NoLinks { robot: name });
    }
    let mut link_ids: HashMap<&str, usize> = HashMap::new();
    let mut links = Vec::with_capacity(robot.links.len());
    for (i, l) in robot.links.iter().enumerate() {
        if link_ids.insert(l.name.as_str(), i).is_some() {
            return Err(RobotError::DuplicateName { robot: name, what: "link", name: l.name.clone() });
        }
        links.push(build_link(&name, l)?);
    }
    let mut joint_ids: HashMap<&str, usize> = HashMap::new();
    for (i, j) in robot.joints.iter().enumerate() {
        if joint_ids.insert(j.name.as_str(), i).is_some() {
            return Err(RobotError::DuplicateName { robot: name, what: "joint", name: j.name.clone() });
        }
    }
    let mut joints = Vec::with_capacity(robot.joints.len());
    for j in &robot.joints {
        let find = |role: &'static str, link: &str| {
            link_ids.get(link).copied().ok_or_else(|| RobotError::MissingLink {
                robot: name.clone(),
                joint: j.name.clone(),
                role,
                link: link.to_string(),
            })
        };
        let parent = find("parent", &j.parent.link)?;
        let child = find("child", &j.child.link)?;
        joints.push(build_joint(&name, j, parent, child)?);
    }
    resolve_mimics(&name, robot, &joint_ids, &mut joints)?;
    let mut dofs = Vec::new();
    for (i, joint) in joints.iter_mut().enumerate() {
        if joint.kind != JointKind::Fixed && joint.mimic.is_none() {
            joint.dof = Some(dofs.len());
            dofs.push(i);
        }
    }
    for (i, joint) in joints.iter().enumerate() {
        if let Some(previous) = links[joint.child].parent_joint {
            return Err(RobotError::MultipleParents {
                robot: name,
                link: links[joint.child].name.clone(),
                first: joints[previous].name.clone(),
                second: joint.name.clone(),
            });
        }
        links[joint.child].parent_joint = Some(i);
    }
    let roots: Vec<usize> = (0..links.len()).filter(|&l| links[l].parent_joint.is_none()).collect();
    let root = match roots.as_slice() {
        [] => return Err(RobotError::JointCycle { robot: name, link: links[0].name.clone() }),
        [only] => *only,
        _ => return Err(RobotError::MultipleRoots { robot: name, roots: roots.iter().map(|&l| links[l].name.clone()).collect() }),
    };
    let order = parent_first_order(&links, &joints, root);
    if order.len() != joints.len() {
        // Every link but the root has a parent, so a link the root cannot reach sits on a loop.
        let mut reached = vec![false; links.len()];
        reached[root] = true;
        for &j in &order {
            reached[joints[j].child] = true;
        }
        let stuck = reached.iter().position(|r| !r).unwrap_or(root);
        return Err(RobotError::JointCycle { robot: name, link: links[stuck].name.clone() });
    }
    Ok(KinematicModel { name, links, joints, root, order, dofs })
}

fn parent_first_order(links: &[Link], joints: &[Joint], root: usize) -> Vec<usize> {
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
    for (i, j) in joints.iter().enumerate() {
        children[j.parent].push(i);
    }
    let mut order = Vec::with_capacity(joints.len());
    let mut queue = VecDeque::from([root]);
    while let Some(link) = queue.pop_front() {
        for &j in &children[link] {
            order.push(j);
            queue.push_back(joints[j].child);
        }
    }
    order
}

fn build_link(robot: &str, l: &urdf_rs::Link) -> Result<Link, RobotError> {
    let mass = l.inertial.mass.value;
    let com = l.inertial.origin.xyz.0;
    let mut collision = Vec::with_capacity(l.collision.len());
    for c in &l.collision {
        let bad = |reason: String| RobotError::UnsupportedGeometry { robot: robot.to_string(), link: l.name.clone(), reason };
        let positive = |what: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(bad(format!("{what} = {v} must be positive")))
            }
        };
        let primitive = match &c.geometry {
            urdf_rs::Geometry::Box { size } => Primitive::Box {
                half_extents: Vector3::new(
                    positive("box x", size[0])? / 2.0,
                    positive("box y", size[1])? / 2.0,
                    positive("box z", size[2])? / 2.0,
                ),
            },
            urdf_rs::Geometry::Cylinder { radius, length } => Primitive::Cylinder {
                radius: positive("cylinder radius", *radius)?,
                half_length: positive("cylinder length", *length)? / 2.0,
            },
            urdf_rs::Geometry::Capsule { radius, length } => {
                Primitive::Capsule { radius: positive("capsule radius", *radius)?, half_length: positive("capsule length", *length)? / 2.0 }
            }
            urdf_rs::Geometry::Sphere { radius } => Primitive::Sphere { radius: positive("sphere radius", *radius)? },
            urdf_rs::Geometry::Mesh { filename, .. } => {
                return Err(bad(format!("mesh `{filename}` (only box, cylinder, capsule and sphere are modelled)")))
            }
        };
        collision.push(LinkShape { origin: pose(&c.origin), primitive });
    }
    Ok(Link {
        name: l.name.clone(),
        parent_joint: None,
        mass: (mass > 0.0).then_some(mass),
        center_of_mass: Point3::new(com[0], com[1], com[2]),
        collision,
    })
}

fn build_joint(robot: &str, j: &urdf_rs::Joint, parent: usize, child: usize) -> Result<Joint, RobotError> {
    let kind = match j.joint_type {
        urdf_rs::JointType::Fixed => JointKind::Fixed,
        urdf_rs::JointType::Revolute => JointKind::Revolute,
        urdf_rs::JointType::Continuous => JointKind::Continuous,
        urdf_rs::JointType::Prismatic => JointKind::Prismatic,
        ref other => {
            return Err(RobotError::UnsupportedJointType {
                robot: robot.to_string(),
                joint: j.name.clone(),
                kind: format!("{other:?}").to_lowercase(),
            })
        }
    };
    let raw_axis = Vector3::from(j.axis.xyz.0);
    let axis = match Unit::try_new(raw_axis, 1e-12) {
        Some(a) if raw_axis.iter().all(|v| v.is_finite()) => a,
        _ if kind == JointKind::Fixed => Vector3::x_axis(),
        _ => return Err(RobotError::BadAxis { robot: robot.to_string(), joint: j.name.clone(), axis: j.axis.xyz.0 }),
    };
    let limits = match kind {
        JointKind::Revolute | JointKind::Prismatic => {
            let (lower, upper) = (j.limit.lower, j.limit.upper);
            if !(lower.is_finite() && upper.is_finite() && lower <= upper) {
                return Err(RobotError::BadLimits { robot: robot.to_string(), joint: j.name.clone(), lower, upper });
            }
            let positive = |v: f64| (v.is_finite() && v > 0.0).then_some(v);
            Some(JointLimits { lower, upper, max_velocity: positive(j.limit.velocity), max_effort: positive(j.limit.effort) })
        }
        JointKind::Fixed | JointKind::Continuous => None,
    };
    Ok(Joint { name: j.name.clone(), kind, parent, child, origin: pose(&j.origin), axis, limits, mimic: None, dof: None })
}

fn resolve_mimics(
    robot_name: &str,
    robot: &urdf_rs::Robot,
    joint_ids: &HashMap<&str, usize>,
    joints: &mut [Joint],
) -> Result<(), RobotError> {
    for (i, j) in robot.joints.iter().enumerate() {
        let Some(m) = &j.mimic else { continue };
        let bad = |reason: &'static str| RobotError::BadMimicTarget {
            robot: robot_name.to_string(),
            joint: j.name.clone(),
            target: m.joint.clone(),
            reason,
        };
        let target = *joint_ids.get(m.joint.as_str()).ok_or_else(|| bad("does not exist"))?;
        if target == i {
            return Err(bad("is the joint itself"));
        }
        if joints[i].kind == JointKind::Fixed {
            return Err(bad("cannot drive a fixed joint"));
        }
        if joints[target].kind == JointKind::Fixed {
            return Err(bad("is fixed"));
        }
        if robot.joints[target].mimic.is_some() {
            return Err(bad("itself mimics another joint"));
        }
        joints[i].mimic = Some(Mimic { target, multiplier: m.multiplier.unwrap_or(1.0), offset: m.offset.unwrap_or(0.0) });
    }
    Ok(())
}
