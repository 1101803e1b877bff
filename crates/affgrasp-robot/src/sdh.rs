//! The Schunk SDH: its 7 independent joints, fingertip contact frames, approach axis, and a fast
//! closed-form finger kinematics read off the URDF (used thousands of times per planning run).

use crate::model::{JointKind, JointLimits, KinematicModel};
use crate::Opening;
use crate::RobotError;
use nalgebra::{Isometry3, Point3, Unit, UnitQuaternion, Vector3};

/// The three fingers, in the order every per-finger array of this crate uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Finger {
    /// Finger 1 (palm +y side), swivels with the knuckle joint.
    One,
    /// Finger 2 (palm −y side), mimics the knuckle in the opposite sense.
    Two,
    /// The thumb (palm −x side), fixed base.
    Thumb,
}

impl Finger {
    /// All fingers in array order.
    pub const ALL: [Finger; 3] = [Finger::One, Finger::Two, Finger::Thumb];

    /// Position in per-finger arrays.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The name used in the URDF (`sdh_<name>_proximal_joint`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Finger::One => "finger_1",
            Finger::Two => "finger_2",
            Finger::Thumb => "thumb",
        }
    }
}

/// The SDH's 7 independent joint values (radians): the swivel (knuckle) angle and, per finger in
/// [`Finger::ALL`] order, `[proximal, distal]` flexion. Positive flexion closes toward the palm centre.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HandJoints {
    /// The knuckle angle: finger 1 turns by it about the palm normal, finger 2 by its opposite
    /// (a mimic joint), the thumb not at all.
    pub swivel: f64,
    /// `[proximal, distal]` flexion of finger 1, finger 2 and the thumb.
    pub flexion: [[f64; 2]; 3],
}

impl HandJoints {
    /// The joints' names in [`Self::to_array`] order (the grasp JSON's `joint_names`; the URDF's joints are `sdh_…_joint`).
    pub const NAMES: [&'static str; 7] =
        ["swivel", "finger1_proximal", "finger1_distal", "finger2_proximal", "finger2_distal", "thumb_proximal", "thumb_distal"];

    /// The values as `[swivel, f1 proximal, f1 distal, f2 proximal, f2 distal, thumb proximal, thumb distal]`.
    pub fn to_array(&self) -> [f64; 7] {
        let f = &self.flexion;
        [self.swivel, f[0][0], f[0][1], f[1][0], f[1][1], f[2][0], f[2][1]]
    }

    /// Inverse of [`Self::to_array`].
    pub fn from_array(a: [f64; 7]) -> Self {
        HandJoints { swivel: a[0], flexion: [[a[1], a[2]], [a[3], a[4]], [a[5], a[6]]] }
    }
}

/// A fingertip contact frame reduced to what grasping needs: the contact point on the pad and the
/// pad's outward unit normal (pointing from the finger into the object it touches).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingertipContact {
    /// The contact point on the pad (metres, the palm frame).
    pub position: Point3<f64>,
    /// The pad's outward unit normal (palm frame).
    pub normal: Unit<Vector3<f64>>,
}

/// The load of one flexion drive: a force `f` (newtons, palm frame) at the finger's contact point
/// needs the torque `lever · f` about the joint (N·m), which the drive gives up to `max_torque`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlexionLoad {
    /// `axis × (contact − joint)`, palm frame (metres).
    pub lever: Vector3<f64>,
    /// The drive's largest torque (N·m, the URDF's `effort`); `None` where the URDF gives none.
    pub max_torque: Option<f64>,
}

/// One finger's geometry, read from the URDF and checked to be planar: the knuckle turns about the
/// palm z axis, both flexion joints turn about the knuckle's y axis, and the pad point lies in the
/// knuckle's xz plane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FingerGeometry {
    /// Knuckle frame in the palm frame at swivel 0.
    pub base: Isometry3<f64>,
    /// Knuckle rotation about its z axis per unit swivel (+1, −1, or 0 for the thumb).
    pub swivel_sign: f64,
    /// Knuckle origin → proximal axis, along knuckle z.
    pub proximal_height: f64,
    /// Proximal axis → distal axis.
    pub proximal_length: f64,
    /// Contact point in the distal frame: x (toward the closing side) and z (along the finger).
    pub pad_x: f64,
    pub pad_z: f64,
    pub limits: [JointLimits; 2],
}

/// Everything the fast kinematics knows about one finger in one configuration, in the palm frame:
/// the contact, the outward pad normal, and each joint's (unit axis, point on axis) for Jacobians.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FingerState {
    pub contact: Point3<f64>,
    pub normal: Vector3<f64>,
    /// Swivel axis already multiplied by the finger's swivel sign (zero for the thumb).
    pub swivel_axis: Vector3<f64>,
    pub knuckle: Point3<f64>,
    pub flexion_axis: Vector3<f64>,
    pub proximal: Point3<f64>,
    pub distal: Point3<f64>,
}

impl FingerGeometry {
    /// The finger's closing direction (knuckle +x) in the palm frame at `swivel`: a unit vector
    /// with zero palm z component, the horizontal direction of the finger's flexion plane.
    pub fn closing_direction(&self, swivel: f64) -> Vector3<f64> {
        let (s, c) = (self.swivel_sign * swivel).sin_cos();
        let x0 = self.base.rotation * Vector3::x();
        Vector3::new(x0.x * c - x0.y * s, x0.x * s + x0.y * c, 0.0)
    }

    /// Closed-form forward kinematics of the finger in the palm frame.
    pub fn state(&self, swivel: f64, proximal: f64, distal: f64) -> FingerState {
        let rotation = self.base.rotation * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), self.swivel_sign * swivel);
        let x = rotation * Vector3::x();
        let y = rotation * Vector3::y();
        let z = rotation * Vector3::z();
        let knuckle = Point3::from(self.base.translation.vector);
        let proximal_point = knuckle + z * self.proximal_height;
        let (s1, c1) = proximal.sin_cos();
        let distal_point = proximal_point + (x * s1 + z * c1) * self.proximal_length;
        let (s, c) = (proximal + distal).sin_cos();
        let along = x * s + z * c;
        let normal = x * c - z * s;
        FingerState {
            contact: distal_point + along * self.pad_z + normal * self.pad_x,
            normal,
            swivel_axis: self.base.rotation * Vector3::z() * self.swivel_sign,
            knuckle,
            flexion_axis: y,
            proximal: proximal_point,
            distal: distal_point,
        }
    }
}

/// Whether the fingers have the SDH's symmetry: the thumb has a fixed base and flexes in the palm
/// xz plane, and finger 2's knuckle, closing direction and swivel sense are finger 1's mirrored
/// in that plane, so at every swivel the two flexion planes are mirror images.
fn mirror_layout(fingers: &[FingerGeometry; 3]) -> bool {
    let [one, two, thumb] = fingers;
    let close = |a: Vector3<f64>, b: Vector3<f64>| (a - b).norm() <= STRUCTURE_TOLERANCE;
    let mirror = |v: Vector3<f64>| Vector3::new(v.x, -v.y, v.z);
    let thumb_direction = thumb.closing_direction(0.0);
    thumb.swivel_sign == 0.0
        && thumb.base.translation.vector.y.abs() <= STRUCTURE_TOLERANCE
        && thumb_direction.y.abs() <= STRUCTURE_TOLERANCE
        && one.swivel_sign != 0.0
        && two.swivel_sign == -one.swivel_sign
        && close(two.base.translation.vector, mirror(one.base.translation.vector))
        && close(two.closing_direction(0.0), mirror(one.closing_direction(0.0)))
}

/// The Schunk SDH, built from a URDF whose root is the palm (normally [`crate::bundled::SDH_URDF`]).
#[derive(Debug, Clone)]
pub struct Sdh {
    model: KinematicModel,
    /// Position in the model's `q` of each [`HandJoints::to_array`] entry.
    q_index: [usize; 7],
    pads: [usize; 3],
    fingers: [FingerGeometry; 3],
    swivel_limits: JointLimits,
}

/// Tolerance for the structural checks on the URDF's axes and offsets.
const STRUCTURE_TOLERANCE: f64 = 1e-9;

impl Sdh {
    /// The bundled SDH.
    pub fn new() -> Result<Self, RobotError> {
        Self::from_model(crate::bundled::sdh_model()?)
    }

    /// Reads the hand's geometry from `model`, which must have the SDH joint names of
    /// `assets/robots/sdh.urdf` (prefix `sdh_`), the palm `sdh_palm` as root, and planar fingers.
    pub fn from_model(model: KinematicModel) -> Result<Self, RobotError> {
        let structure = |reason: String| RobotError::Structure { model: model.name().to_string(), reason };
        let palm = model.link_index("sdh_palm")?;
        if model.root() != palm {
            return Err(structure("the root link must be sdh_palm".into()));
        }
        if model.dof_count() != 7 {
            return Err(structure(format!("expected 7 independent joints, found {}", model.dof_count())));
        }
        let knuckle = model.joint_index("sdh_knuckle_joint")?;
        let knuckle_joint = &model.joints()[knuckle];
        let swivel_limits = knuckle_joint.limits.ok_or_else(|| structure("sdh_knuckle_joint must be revolute with limits".into()))?;
        let mut q_index = [0usize; 7];
        q_index[0] = knuckle_joint.dof.ok_or_else(|| structure("sdh_knuckle_joint must be independent".into()))?;
        let mut pads = [0usize; 3];
        let mut fingers = Vec::with_capacity(3);
        for finger in Finger::ALL {
            let name = finger.name();
            let (base, swivel_sign) = match finger {
                Finger::One => (knuckle_joint, 1.0),
                Finger::Two => {
                    let j = &model.joints()[model.joint_index("sdh_finger_2_swivel_joint")?];
                    let m = j
                        .mimic
                        .filter(|m| m.target == knuckle && m.offset.abs() <= STRUCTURE_TOLERANCE)
                        .ok_or_else(|| structure("sdh_finger_2_swivel_joint must mimic sdh_knuckle_joint with offset 0".into()))?;
                    (j, m.multiplier)
                }
                Finger::Thumb => (&model.joints()[model.joint_index("sdh_thumb_base_joint")?], 0.0),
            };
            if base.parent != palm {
                return Err(structure(format!("{} must hang off the palm", base.name)));
            }
            let axis_sign = match base.kind {
                JointKind::Fixed => 0.0,
                JointKind::Revolute if (base.axis.x.abs() + base.axis.y.abs()) <= STRUCTURE_TOLERANCE => base.axis.z.signum(),
                _ => return Err(structure(format!("{} must be fixed or revolute about its z axis", base.name))),
            };
            if (base.origin.rotation * Vector3::z() - Vector3::z()).norm() > STRUCTURE_TOLERANCE {
                return Err(structure(format!("{} must keep its z axis along the palm's", base.name)));
            }
            let proximal = &model.joints()[model.joint_index(&format!("sdh_{name}_proximal_joint"))?];
            let distal = &model.joints()[model.joint_index(&format!("sdh_{name}_distal_joint"))?];
            let pad_joint = &model.joints()[model.joint_index(&format!("sdh_{name}_pad_joint"))?];
            for (joint, parent) in [(proximal, base.child), (distal, proximal.child)] {
                let t = joint.origin.translation.vector;
                let planar = joint.parent == parent
                    && joint.kind == JointKind::Revolute
                    && (joint.axis.into_inner() - Vector3::y()).norm() <= STRUCTURE_TOLERANCE
                    && joint.origin.rotation.angle() <= STRUCTURE_TOLERANCE
                    && t.x.abs() + t.y.abs() <= STRUCTURE_TOLERANCE;
                if !planar {
                    return Err(structure(format!(
                        "{} must be revolute about y, offset along z from its parent {}",
                        joint.name,
                        model.links()[parent].name
                    )));
                }
            }
            let pad = pad_joint.origin;
            if pad_joint.parent != distal.child
                || pad.translation.vector.y.abs() > STRUCTURE_TOLERANCE
                || (pad.rotation * Vector3::z() - Vector3::x()).norm() > STRUCTURE_TOLERANCE
            {
                return Err(structure(format!(
                    "{} must sit on the distal link's xz plane with its z axis along distal +x",
                    pad_joint.name
                )));
            }
            let i = finger.index();
            q_index[1 + 2 * i] = proximal.dof.ok_or_else(|| structure(format!("{} must be independent", proximal.name)))?;
            q_index[2 + 2 * i] = distal.dof.ok_or_else(|| structure(format!("{} must be independent", distal.name)))?;
            pads[i] = pad_joint.child;
            let flex_limits = |j: &crate::model::Joint| j.limits.ok_or_else(|| structure(format!("{} needs limits", j.name)));
            fingers.push(FingerGeometry {
                base: base.origin,
                swivel_sign: swivel_sign * axis_sign,
                proximal_height: proximal.origin.translation.vector.z,
                proximal_length: distal.origin.translation.vector.z,
                pad_x: pad.translation.vector.x,
                pad_z: pad.translation.vector.z,
                limits: [flex_limits(proximal)?, flex_limits(distal)?],
            });
        }
        let fingers = [fingers[0], fingers[1], fingers[2]];
        if !mirror_layout(&fingers) {
            return Err(structure(
                "the thumb must flex in the palm xz plane with a fixed base, and finger 2 must mirror finger 1 in that plane \
                 (the fingertip IK relies on this symmetry)"
                    .into(),
            ));
        }
        Ok(Sdh { model, q_index, pads, fingers, swivel_limits })
    }

    /// The underlying URDF model (root: the palm).
    pub fn model(&self) -> &KinematicModel {
        &self.model
    }

    /// Limits of the swivel joint.
    pub fn swivel_limits(&self) -> JointLimits {
        self.swivel_limits
    }

    /// Limits of `[proximal, distal]` flexion of `finger`.
    pub fn flexion_limits(&self, finger: Finger) -> [JointLimits; 2] {
        self.fingers[finger.index()].limits
    }

    pub(crate) fn finger_geometry(&self) -> &[FingerGeometry; 3] {
        &self.fingers
    }

    /// The model's independent joint vector for `joints`.
    pub fn model_q(&self, joints: &HandJoints) -> Vec<f64> {
        let mut q = vec![0.0; self.model.dof_count()];
        for (value, &index) in joints.to_array().iter().zip(&self.q_index) {
            q[index] = *value;
        }
        q
    }

    /// The hand opened from `joints` before it closes on an object: every flexion joint that
    /// `opening` opens moved `open_rad` toward open ([`Opening::NARROW_OPEN_RAD`] at most for
    /// [`Opening::Narrow`]), stopping at its open limit; the others and
    /// the swivel unchanged. The motion planner moves the hand in like this and the physics
    /// check closes it from here.
    pub fn opened(&self, joints: &HandJoints, open_rad: f64, opening: Opening) -> HandJoints {
        let mut out = *joints;
        let turn = opening.turn_rad(open_rad);
        for (i, finger) in self.fingers.iter().enumerate() {
            for k in (0..2).filter(|&k| opening.opens(k)) {
                out.flexion[i][k] = (joints.flexion[i][k] - turn).max(finger.limits[k].lower);
            }
        }
        out
    }

    /// `joints` with every value clamped into its limits.
    pub fn clamp(&self, joints: &HandJoints) -> HandJoints {
        let mut out = *joints;
        out.swivel = self.swivel_limits.clamp(joints.swivel);
        for (i, finger) in self.fingers.iter().enumerate() {
            for k in 0..2 {
                out.flexion[i][k] = finger.limits[k].clamp(joints.flexion[i][k]);
            }
        }
        out
    }

    /// Pose of every model link, in the frame `palm_pose` places the palm in; checks limits
    /// (including the mimic swivel of finger 2).
    pub fn link_poses(&self, palm_pose: &Isometry3<f64>, joints: &HandJoints) -> Result<Vec<Isometry3<f64>>, RobotError> {
        let poses = self.model.link_poses(&self.model_q(joints))?;
        Ok(poses.into_iter().map(|p| palm_pose * p).collect())
    }

    /// The three fingertip contact frames (origin on the pad, z = outward pad normal) from the
    /// URDF forward kinematics, in the palm frame; checks limits.
    pub fn contact_frames(&self, joints: &HandJoints) -> Result<[Isometry3<f64>; 3], RobotError> {
        let poses = self.model.link_poses(&self.model_q(joints))?;
        Ok(self.pads.map(|p| poses[p]))
    }

    /// The three fingertip contacts in the palm frame from the closed-form finger kinematics (no
    /// limit checks; agrees with [`Self::contact_frames`]).
    pub fn contacts(&self, joints: &HandJoints) -> [FingertipContact; 3] {
        std::array::from_fn(|i| {
            let s = self.fingers[i].state(joints.swivel, joints.flexion[i][0], joints.flexion[i][1]);
            FingertipContact { position: s.contact, normal: Unit::new_unchecked(s.normal) }
        })
    }

    /// What each flexion drive must give to hold a force at its finger's contact point, in the
    /// palm frame, per finger `[proximal, distal]` (closed-form kinematics, no limit checks).
    /// The swivel is not among them: it turns about the palm axis and is loaded only by the
    /// forces' components across the flexion planes, which the SDH's swivel gear holds.
    pub fn flexion_loads(&self, joints: &HandJoints) -> [[FlexionLoad; 2]; 3] {
        std::array::from_fn(|i| {
            let finger = &self.fingers[i];
            let s = finger.state(joints.swivel, joints.flexion[i][0], joints.flexion[i][1]);
            let load = |origin: Point3<f64>, limits: &JointLimits| FlexionLoad {
                lever: s.flexion_axis.cross(&(s.contact - origin)),
                max_torque: limits.max_effort,
            };
            [load(s.proximal, &finger.limits[0]), load(s.distal, &finger.limits[1])]
        })
    }

    /// The hand's approach axis e: the palm normal (+z of the palm frame) for a palm pose.
    pub fn approach_axis(palm_pose: &Isometry3<f64>) -> Unit<Vector3<f64>> {
        Unit::new_normalize(palm_pose.rotation * Vector3::z())
    }
}
