//! The KUKA KR5 sixx R850 carrying the SDH: arm forward kinematics to the flange and palm, and
//! arm inverse kinematics for a palm pose: the closed-form configurations of its spherical-wrist
//! structure (`kr5_closed_form`), polished and limit-checked by damped least squares,
//! which also searches from seeded restarts when the closed form has no answer within the limits.

use crate::kr5_closed_form::{within_limits, ClosedFormKr5, IkBranch};
use crate::model::{JointKind, KinematicModel};
use crate::sdh::HandJoints;
use crate::RobotError;
use nalgebra::{Isometry3, Matrix6, SMatrix, UnitQuaternion, Vector3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The arm's six joint names, A1 … A6.
pub const ARM_JOINTS: [&str; 6] = ["kr5_joint_a1", "kr5_joint_a2", "kr5_joint_a3", "kr5_joint_a4", "kr5_joint_a5", "kr5_joint_a6"];
/// The SDH's independent joints in [`HandJoints::to_array`] order.
const HAND_JOINTS: [&str; 7] = [
    "sdh_knuckle_joint",
    "sdh_finger_1_proximal_joint",
    "sdh_finger_1_distal_joint",
    "sdh_finger_2_proximal_joint",
    "sdh_finger_2_distal_joint",
    "sdh_thumb_proximal_joint",
    "sdh_thumb_distal_joint",
];

/// Error norm (m, rad mixed) at which the least-squares damping is halved.
const DAMPING_FADE: f64 = 0.05;

/// Tuning of [`Kr5Arm::solve_ik`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmIkOptions {
    /// Starts tried after the closed-form configurations: the first from the target's
    /// direction, the rest random within the limits (ChaCha8 seeded with `seed`), stopping at
    /// the first that converges.
    pub restarts: usize,
    /// Damped least-squares iterations per start.
    pub max_iterations: usize,
    /// Damping λ of the least-squares step far from the target (metres); fades near it.
    pub damping: f64,
    /// Converged when the palm is within this distance (metres) ...
    pub position_tolerance: f64,
    /// ... and this angle (radians) of the target.
    pub orientation_tolerance: f64,
    /// Seeds the random restarts.
    pub seed: u64,
}

impl Default for ArmIkOptions {
    fn default() -> Self {
        ArmIkOptions { restarts: 32, max_iterations: 200, damping: 0.02, position_tolerance: 1e-5, orientation_tolerance: 1e-4, seed: 0 }
    }
}

/// The result of [`Kr5Arm::solve_ik`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ArmIkOutcome {
    /// Joints (A1 … A6, within limits) putting the palm at the target within tolerance.
    Reached {
        /// A1 … A6 (radians).
        joints: [f64; 6],
        /// Distance of the palm from the target (metres).
        position_error: f64,
        /// Angle between the palm's orientation and the target's (radians).
        orientation_error: f64,
    },
    /// No start converged; the closest configuration found and its errors.
    Unreachable {
        /// A1 … A6 (radians, within limits) of the closest configuration.
        closest: [f64; 6],
        /// Distance of its palm from the target (metres).
        position_error: f64,
        /// Angle between its palm's orientation and the target's (radians).
        orientation_error: f64,
    },
}

impl ArmIkOutcome {
    /// The joints if the target was reached.
    pub fn joints(&self) -> Option<[f64; 6]> {
        match self {
            ArmIkOutcome::Reached { joints, .. } => Some(*joints),
            ArmIkOutcome::Unreachable { .. } => None,
        }
    }
}

/// One arm configuration that reaches a palm pose ([`Kr5Arm::ik_solutions`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmIkSolution {
    /// Which closed-form configuration it is.
    pub branch: IkBranch,
    /// A1 … A6, within limits.
    pub joints: [f64; 6],
    /// Distance of the palm from the target (metres), within the requested tolerance.
    pub position_error: f64,
    /// Angle between the palm's orientation and the target's (radians), within the requested tolerance.
    pub orientation_error: f64,
}

/// One joint on the base → palm chain, for the fast chain kinematics.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ChainStep {
    pub(crate) origin: Isometry3<f64>,
    pub(crate) axis: Vector3<f64>,
    /// Which arm joint drives it (`None`: fixed).
    pub(crate) arm_index: Option<usize>,
}

/// The KR5 + SDH model (normally [`crate::bundled::KR5_SDH_URDF`]).
#[derive(Debug, Clone)]
pub struct Kr5Arm {
    model: KinematicModel,
    arm_q: [usize; 6],
    hand_q: [usize; 7],
    limits: [(f64, f64); 6],
    speeds: [f64; 6],
    palm_chain: Vec<ChainStep>,
    /// `None` when the model is not of the KR5's structure.
    closed_form: Option<ClosedFormKr5>,
    flange: usize,
    palm: usize,
}

impl Kr5Arm {
    /// The bundled KR5 with the SDH on its flange.
    pub fn new() -> Result<Self, RobotError> {
        Self::from_model(crate::bundled::kr5_sdh_model()?)
    }

    /// Reads the arm from a model with the joint names of `assets/robots/kr5_sixx_r850_sdh.urdf`.
    pub fn from_model(model: KinematicModel) -> Result<Self, RobotError> {
        let structure = |reason: String| RobotError::Structure { model: model.name().to_string(), reason };
        let dof_of = |name: &str| {
            let j = &model.joints()[model.joint_index(name)?];
            j.dof.ok_or_else(|| structure(format!("{name} must be an independent joint")))
        };
        let mut arm_q = [0; 6];
        let mut limits = [(0.0, 0.0); 6];
        let mut speeds = [0.0; 6];
        for (i, name) in ARM_JOINTS.iter().enumerate() {
            arm_q[i] = dof_of(name)?;
            let j = &model.joints()[model.joint_index(name)?];
            let l = j.limits.ok_or_else(|| structure(format!("{name} must be revolute with limits")))?;
            limits[i] = (l.lower, l.upper);
            speeds[i] =
                l.max_velocity.ok_or_else(|| structure(format!("{name} needs a velocity limit > 0 (the motion's timing uses it)")))?;
        }
        let mut hand_q = [0; 7];
        for (i, name) in HAND_JOINTS.iter().enumerate() {
            hand_q[i] = dof_of(name)?;
        }
        let palm = model.link_index("sdh_palm")?;
        let flange = model.link_index("kr5_flange")?;
        let mut palm_chain = Vec::new();
        for j in model.chain_to(palm) {
            let joint = &model.joints()[j];
            let arm_index = match joint.kind {
                JointKind::Fixed => None,
                JointKind::Revolute => Some(
                    arm_q
                        .iter()
                        .position(|&q| Some(q) == joint.dof)
                        .ok_or_else(|| structure(format!("{} on the palm chain is not an arm joint", joint.name)))?,
                ),
                _ => return Err(structure(format!("{} on the palm chain must be revolute or fixed", joint.name))),
            };
            palm_chain.push(ChainStep { origin: joint.origin, axis: joint.axis.into_inner(), arm_index });
        }
        let closed_form = ClosedFormKr5::from_chain(&palm_chain);
        Ok(Kr5Arm { model, arm_q, hand_q, limits, speeds, palm_chain, closed_form, flange, palm })
    }

    /// The underlying URDF model.
    pub fn model(&self) -> &KinematicModel {
        &self.model
    }

    /// Limits (radians) of A1 … A6.
    pub fn arm_limits(&self) -> [(f64, f64); 6] {
        self.limits
    }

    /// Largest speed (rad/s) of A1 … A6, the URDF's `velocity` (the KR 5 sixx's specification in
    /// the bundled model).
    pub fn speed_limits(&self) -> [f64; 6] {
        self.speeds
    }

    /// The model's independent joint vector for arm joints and hand joints.
    pub fn model_q(&self, arm: &[f64; 6], hand: &HandJoints) -> Vec<f64> {
        let mut q = vec![0.0; self.model.dof_count()];
        for (i, &index) in self.arm_q.iter().enumerate() {
            q[index] = arm[i];
        }
        for (value, &index) in hand.to_array().iter().zip(&self.hand_q) {
            q[index] = *value;
        }
        q
    }

    /// Pose of every link in the world (= robot base) frame; checks limits.
    pub fn link_poses(&self, arm: &[f64; 6], hand: &HandJoints) -> Result<Vec<Isometry3<f64>>, RobotError> {
        self.model.link_poses(&self.model_q(arm, hand))
    }

    /// The flange frame (z out of the flange) in the world frame; checks limits.
    pub fn flange_pose(&self, arm: &[f64; 6]) -> Result<Isometry3<f64>, RobotError> {
        Ok(self.link_poses(arm, &HandJoints::default())?[self.flange])
    }

    /// The palm frame in the world frame; checks limits.
    pub fn palm_pose(&self, arm: &[f64; 6]) -> Result<Isometry3<f64>, RobotError> {
        Ok(self.link_poses(arm, &HandJoints::default())?[self.palm])
    }

    /// The closed-form solver, if the model has the KR5's structure.
    #[cfg(test)]
    pub(crate) fn closed_form(&self) -> Option<&ClosedFormKr5> {
        self.closed_form.as_ref()
    }

    /// The palm pose without limit checks.
    #[cfg(test)]
    pub(crate) fn palm_pose_unchecked(&self, arm: &[f64; 6]) -> Isometry3<f64> {
        self.palm_kinematics(arm).0
    }

    /// Palm pose and the 6×6 Jacobian (rows: linear, angular; world frame) without limit checks.
    fn palm_kinematics(&self, arm: &[f64; 6]) -> (Isometry3<f64>, SMatrix<f64, 6, 6>) {
        let mut pose = Isometry3::identity();
        let mut axes = [(Vector3::zeros(), Vector3::zeros()); 6];
        for step in &self.palm_chain {
            pose *= step.origin;
            if let Some(i) = step.arm_index {
                axes[i] = (pose.rotation * step.axis, pose.translation.vector);
                pose *= UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_unchecked(step.axis), arm[i]);
            }
        }
        let tip = pose.translation.vector;
        let mut jacobian = SMatrix::<f64, 6, 6>::zeros();
        for (i, (axis, point)) in axes.iter().enumerate() {
            jacobian.fixed_view_mut::<3, 1>(0, i).copy_from(&axis.cross(&(tip - point)));
            jacobian.fixed_view_mut::<3, 1>(3, i).copy_from(axis);
        }
        (pose, jacobian)
    }

    /// Arm joints that put the palm at `target` (world frame), honouring the joint limits: the
    /// first of [`Kr5Arm::ik_solutions`], else the first restart that converges.
    pub fn solve_ik(&self, target: &Isometry3<f64>, options: &ArmIkOptions) -> Result<ArmIkOutcome, RobotError> {
        Self::check_request(target, options)?;
        if let Some(s) = self.closed_form_solutions(target, options).first() {
            return Ok(ArmIkOutcome::Reached {
                joints: s.joints,
                position_error: s.position_error,
                orientation_error: s.orientation_error,
            });
        }
        let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
        let mut best: Option<([f64; 6], f64, f64)> = None;
        for restart in 0..options.restarts {
            let start = if restart == 0 { self.directed_start(target) } else { self.random_start(&mut rng) };
            let (q, position_error, orientation_error) = self.descend(start, target, options);
            if position_error <= options.position_tolerance && orientation_error <= options.orientation_tolerance {
                return Ok(ArmIkOutcome::Reached { joints: q, position_error, orientation_error });
            }
            let score = position_error + 0.1 * orientation_error;
            if best.is_none_or(|b| score < b.1 + 0.1 * b.2) {
                best = Some((q, position_error, orientation_error));
            }
        }
        let (closest, position_error, orientation_error) = best.expect("at least one restart");
        Ok(ArmIkOutcome::Unreachable { closest, position_error, orientation_error })
    }

    /// Every distinct configuration within the joint limits that the closed form gives for
    /// `target` (up to eight: A1 toward or away from the wrist, elbow up or down, wrist flipped
    /// or not, in that fixed order), each polished to the tolerances of `options`. Empty when the
    /// pose is out of reach, every branch violates a limit, or the model has no closed form.
    pub fn ik_solutions(&self, target: &Isometry3<f64>, options: &ArmIkOptions) -> Result<Vec<ArmIkSolution>, RobotError> {
        Self::check_request(target, options)?;
        Ok(self.closed_form_solutions(target, options))
    }

    fn check_request(target: &Isometry3<f64>, options: &ArmIkOptions) -> Result<(), RobotError> {
        let finite = target.translation.vector.iter().chain(target.rotation.coords.iter()).all(|v| v.is_finite());
        if !finite {
            return Err(RobotError::InvalidInput { name: "target", reason: "the palm target pose is not finite".into() });
        }
        if options.restarts == 0 || !(options.damping.is_finite() && options.damping > 0.0) {
            return Err(RobotError::InvalidInput {
                name: "options",
                reason: format!("need at least one restart and a positive damping (got {}, {})", options.restarts, options.damping),
            });
        }
        Ok(())
    }

    fn closed_form_solutions(&self, target: &Isometry3<f64>, options: &ArmIkOptions) -> Vec<ArmIkSolution> {
        let Some(closed) = &self.closed_form else { return Vec::new() };
        let mut out: Vec<ArmIkSolution> = Vec::new();
        for (branch, raw) in closed.solve(target) {
            let wrapped: Option<Vec<f64>> = (0..6).map(|i| within_limits(raw[i], self.limits[i])).collect();
            let Some(wrapped) = wrapped else { continue };
            // The closed form is exact for the model; the descent only removes rounding.
            let (q, position_error, orientation_error) = self.descend(std::array::from_fn(|i| wrapped[i]), target, options);
            let converged = position_error <= options.position_tolerance && orientation_error <= options.orientation_tolerance;
            let new = out.iter().all(|s| s.joints.iter().zip(&q).any(|(a, b)| (a - b).abs() > 1e-6));
            if converged && new {
                out.push(ArmIkSolution { branch, joints: q, position_error, orientation_error });
            }
        }
        out
    }

    /// A1 turned toward the target, the other joints in a bent, non-singular posture.
    fn directed_start(&self, target: &Isometry3<f64>) -> [f64; 6] {
        let p = target.translation.vector;
        // A1 turns about −z, so a target at azimuth θ needs A1 = −θ.
        let a1 = -p.y.atan2(p.x);
        self.clamp([a1, 0.0, 0.0, 0.0, 0.5, 0.0])
    }

    fn random_start(&self, rng: &mut ChaCha8Rng) -> [f64; 6] {
        std::array::from_fn(|i| rng.random_range(self.limits[i].0..=self.limits[i].1))
    }

    fn clamp(&self, q: [f64; 6]) -> [f64; 6] {
        std::array::from_fn(|i| q[i].clamp(self.limits[i].0, self.limits[i].1))
    }

    /// Pose error (linear; angular as a rotation vector) from `pose` to `target`.
    ///
    /// The rotation vector comes from the quaternion (its vector part), taken in the hemisphere
    /// w ≥ 0: a rotation matrix's axis is read from its antisymmetric part, which vanishes at
    /// 180°, so a palm turned half a turn from the target read as zero error.
    fn error(pose: &Isometry3<f64>, target: &Isometry3<f64>) -> Vector6<f64> {
        let linear = target.translation.vector - pose.translation.vector;
        let mut delta = (target.rotation * pose.rotation.inverse()).into_inner();
        if delta.w < 0.0 {
            delta = -delta;
        }
        let angular = UnitQuaternion::new_unchecked(delta).scaled_axis();
        Vector6::new(linear.x, linear.y, linear.z, angular.x, angular.y, angular.z)
    }

    /// Damped least squares from `start`, clamping to limits after every step.
    fn descend(&self, start: [f64; 6], target: &Isometry3<f64>, options: &ArmIkOptions) -> ([f64; 6], f64, f64) {
        let mut q = start;
        let (pose, mut jacobian) = self.palm_kinematics(&q);
        let mut error = Self::error(&pose, target);
        for _ in 0..options.max_iterations {
            let (pe, oe) = (error.fixed_rows::<3>(0).norm(), error.fixed_rows::<3>(3).norm());
            if pe <= options.position_tolerance && oe <= options.orientation_tolerance {
                break;
            }
            // Damping fades as the error shrinks, so convergence near singular postures stays fast.
            let lambda = options.damping * error.norm() / (error.norm() + DAMPING_FADE);
            let jjt = jacobian * jacobian.transpose() + Matrix6::identity() * (lambda * lambda);
            let Some(chol) = jjt.cholesky() else { break };
            let step = jacobian.transpose() * chol.solve(&error);
            let next = self.clamp(std::array::from_fn(|i| q[i] + step[i]));
            let (next_pose, next_jacobian) = self.palm_kinematics(&next);
            let next_error = Self::error(&next_pose, target);
            if next_error.norm() >= error.norm() && (next.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-12)) {
                break;
            }
            q = next;
            jacobian = next_jacobian;
            error = next_error;
        }
        (q, error.fixed_rows::<3>(0).norm(), error.fixed_rows::<3>(3).norm())
    }
}
