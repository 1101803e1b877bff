//! A validated kinematic tree loaded from URDF: links, joints (with limits and mimic couplings)
//! and forward kinematics for every link.

use crate::shapes::LinkShape;
use crate::RobotError;
use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};

/// How a joint moves its child link.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rigid; contributes no joint value.
    Fixed,
    /// Rotation about the axis, within limits.
    Revolute,
    /// Rotation about the axis, unlimited.
    Continuous,
    /// Translation along the axis, within limits.
    Prismatic,
}

/// Position limits of a joint (radians or metres) and its velocity and effort limits if the URDF
/// gives them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// The least position (rad for revolute, m for prismatic joints).
    pub lower: f64,
    /// The greatest position, same unit; never below `lower`.
    pub upper: f64,
    /// Largest speed (rad/s or m/s); `None` where the URDF says 0 or nothing usable.
    pub max_velocity: Option<f64>,
    /// Largest torque or force the drive gives (N·m or N); `None` where the URDF says 0.
    pub max_effort: Option<f64>,
}

impl JointLimits {
    /// Whether `value` lies within the limits, allowing `tolerance` beyond either end.
    pub fn contains(&self, value: f64, tolerance: f64) -> bool {
        value >= self.lower - tolerance && value <= self.upper + tolerance
    }

    /// `value` clamped into the limits.
    pub fn clamp(&self, value: f64) -> f64 {
        value.clamp(self.lower, self.upper)
    }
}

/// A joint whose value is `multiplier · value(target) + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mimic {
    /// Index (into [`KinematicModel::joints`]) of the independent joint this one follows.
    pub target: usize,
    /// Factor on the target's value.
    pub multiplier: f64,
    /// Added after scaling (rad for revolute, m for prismatic joints).
    pub offset: f64,
}

/// One joint of the tree.
#[derive(Debug, Clone)]
pub struct Joint {
    /// The URDF joint name.
    pub name: String,
    /// How the joint moves.
    pub kind: JointKind,
    /// Index of the parent link.
    pub parent: usize,
    /// Index of the child link.
    pub child: usize,
    /// Child frame in the parent frame at joint value 0.
    pub origin: Isometry3<f64>,
    /// Unit axis in the child (= joint) frame.
    pub axis: Unit<Vector3<f64>>,
    /// Limits of revolute and prismatic joints; `None` for fixed and continuous ones.
    pub limits: Option<JointLimits>,
    /// Set when this joint follows another one.
    pub mimic: Option<Mimic>,
    /// Position of this joint's value in the independent joint vector `q` (movable, non-mimic joints).
    pub dof: Option<usize>,
}

impl Joint {
    /// The child frame in the parent frame at joint value `value`.
    pub fn transform(&self, value: f64) -> Isometry3<f64> {
        match self.kind {
            JointKind::Fixed => self.origin,
            JointKind::Revolute | JointKind::Continuous => self.origin * UnitQuaternion::from_axis_angle(&self.axis, value),
            JointKind::Prismatic => self.origin * Translation3::from(self.axis.into_inner() * value),
        }
    }
}

/// One rigid link: its inertial summary and collision shapes (in the link frame).
#[derive(Debug, Clone)]
pub struct Link {
    /// The URDF link name.
    pub name: String,
    /// The joint whose child this link is; `None` for the root.
    pub parent_joint: Option<usize>,
    /// Mass in kg; `None` where the URDF gives no inertial.
    pub mass: Option<f64>,
    /// Centre of mass in the link frame.
    pub center_of_mass: Point3<f64>,
    /// The collision primitives, each placed in the link frame.
    pub collision: Vec<LinkShape>,
}

/// A validated URDF kinematic tree.
///
/// The independent joint vector `q` holds one value per movable, non-mimic joint, in URDF
/// document order ([`KinematicModel::dof_names`]); mimic joints are computed from their targets.
#[derive(Debug, Clone)]
pub struct KinematicModel {
    pub(crate) name: String,
    pub(crate) links: Vec<Link>,
    pub(crate) joints: Vec<Joint>,
    pub(crate) root: usize,
    /// Joint indices ordered parent-first, so one pass computes every link pose.
    pub(crate) order: Vec<usize>,
    /// Joint index of each independent joint value.
    pub(crate) dofs: Vec<usize>,
}

/// Joint values outside the limits by less than this are accepted (URDF text rounding).
pub const LIMIT_TOLERANCE: f64 = 1e-9;

impl KinematicModel {
    /// The robot's name from the URDF.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// All links, indexed as in [`Self::link_poses`].
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// All joints.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Index of the root link (the one with no parent).
    pub fn root(&self) -> usize {
        self.root
    }

    /// Index of the link called `name`.
    pub fn link_index(&self, name: &str) -> Result<usize, RobotError> {
        self.links.iter().position(|l| l.name == name).ok_or_else(|| self.unknown("link", name))
    }

    /// Index of the joint called `name`.
    pub fn joint_index(&self, name: &str) -> Result<usize, RobotError> {
        self.joints.iter().position(|j| j.name == name).ok_or_else(|| self.unknown("joint", name))
    }

    fn unknown(&self, what: &'static str, name: &str) -> RobotError {
        RobotError::UnknownName { model: self.name.clone(), what, name: name.to_string() }
    }

    /// Number of independent joint values.
    pub fn dof_count(&self) -> usize {
        self.dofs.len()
    }

    /// Names of the independent joints, in `q` order.
    pub fn dof_names(&self) -> Vec<&str> {
        self.dofs.iter().map(|&j| self.joints[j].name.as_str()).collect()
    }

    /// Joint index of each entry of `q`.
    pub fn dof_joints(&self) -> &[usize] {
        &self.dofs
    }

    /// Limits of each independent joint (continuous joints: ±∞).
    pub fn dof_limits(&self) -> Vec<(f64, f64)> {
        self.dofs.iter().map(|&j| self.joints[j].limits.map_or((f64::NEG_INFINITY, f64::INFINITY), |l| (l.lower, l.upper))).collect()
    }

    /// The value of every joint (fixed: 0, mimic: from its target) for independent values `q`,
    /// after checking the length of `q` and every joint's limits (mimic joints included).
    pub fn joint_values(&self, q: &[f64]) -> Result<Vec<f64>, RobotError> {
        if q.len() != self.dofs.len() {
            return Err(RobotError::DofMismatch { model: self.name.clone(), expected: self.dofs.len(), got: q.len() });
        }
        let values = self.joint_values_unchecked(q);
        for (joint, &value) in self.joints.iter().zip(&values) {
            let within = match joint.limits {
                Some(l) => l.contains(value, LIMIT_TOLERANCE),
                None => value.is_finite(),
            };
            if !within || !value.is_finite() {
                let (lower, upper) = joint.limits.map_or((f64::NEG_INFINITY, f64::INFINITY), |l| (l.lower, l.upper));
                return Err(RobotError::JointOutOfLimits { joint: joint.name.clone(), value, lower, upper });
            }
        }
        Ok(values)
    }

    /// Joint values without any checks; `q` must have [`Self::dof_count`] entries.
    pub(crate) fn joint_values_unchecked(&self, q: &[f64]) -> Vec<f64> {
        let mut values = vec![0.0; self.joints.len()];
        for (i, joint) in self.joints.iter().enumerate() {
            if let Some(d) = joint.dof {
                values[i] = q[d];
            }
        }
        for (i, joint) in self.joints.iter().enumerate() {
            if let Some(m) = joint.mimic {
                values[i] = m.multiplier * values[m.target] + m.offset;
            }
        }
        values
    }

    /// Pose of every link in the root frame for independent joint values `q`.
    pub fn link_poses(&self, q: &[f64]) -> Result<Vec<Isometry3<f64>>, RobotError> {
        let values = self.joint_values(q)?;
        Ok(self.link_poses_from_joint_values(&values))
    }

    /// Pose of every link for the full per-joint value vector (see [`Self::joint_values`]).
    pub(crate) fn link_poses_from_joint_values(&self, values: &[f64]) -> Vec<Isometry3<f64>> {
        let mut poses = vec![Isometry3::identity(); self.links.len()];
        for &j in &self.order {
            let joint = &self.joints[j];
            poses[joint.child] = poses[joint.parent] * joint.transform(values[j]);
        }
        poses
    }

    /// Pose of one link in the root frame.
    pub fn link_pose(&self, q: &[f64], link: &str) -> Result<Isometry3<f64>, RobotError> {
        let index = self.link_index(link)?;
        Ok(self.link_poses(q)?[index])
    }

    /// The joints from the root down to `link`, root first.
    pub fn chain_to(&self, link: usize) -> Vec<usize> {
        let mut chain = Vec::new();
        let mut current = link;
        while let Some(j) = self.links[current].parent_joint {
            chain.push(j);
            current = self.joints[j].parent;
        }
        chain.reverse();
        chain
    }

    /// Total mass of the links that carry an inertial, in kg.
    pub fn total_mass(&self) -> f64 {
        self.links.iter().filter_map(|l| l.mass).sum()
    }
}
