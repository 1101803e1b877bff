//! Post-optimisation checks of a candidate hand pose: fit residual, approach cone, joint
//! limits, collisions with the object and the table. Whether the finger drives hold the object's
//! weight ([`crate::ObjectLoad`]) the search has checked already: only grasps they hold are
//! feasible there, and the candidate carries its drive load.
//!
//! **Pad contact.** The fingertips must touch the object, and the pads span the distal links'
//! whole inner faces, so the distal links are excluded from the object check (the option the
//! issue allows: exclude the pads' contact region). Their distance is still measured and
//! reported ([`crate::Grasp::pad_clearance`]) and bounded by the much looser
//! [`crate::PlannerParams::max_pad_penetration`]. Every other hand link (palm, knuckles, proximal
//! links) must stay out of the object to within [`crate::PlannerParams::collision_tolerance`].
//! `docs/planner.md` records why the distal links are not checked with a penetration tolerance.
//!
//! **Table.** The hand's clearance from the table plane is measured and reported, not required
//! here: the arm check ([`crate::ArmReach`], in the workcell's scene) decides, and it counts any
//! arm or hand link touching the table or an obstacle, and any arm link touching the object, as
//! unreachable. Before the search the planner has already dropped the contacts where no
//! fingertip pad keeps its distal link above the table ([`affgrasp_robot::PadFootprint`]).

use crate::search::Candidate;
use crate::{GraspProblem, PlannerError, PlannerParams, PlannerRobot};
use affgrasp_robot::ObjectCollider;
use serde::Serialize;
use std::fmt;

/// Why a candidate was rejected.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Rejection {
    /// The fingertip IK residual R exceeds [`PlannerParams::max_residual`].
    Residual,
    /// ∠(a, e) > θ.
    ApproachAngle,
    /// A joint left its limits.
    JointLimits,
    /// A hand link penetrates the object beyond the tolerances.
    HandObjectCollision,
    /// The distal links reach deeper into the object than [`PlannerParams::max_pad_penetration`].
    PadPenetration,
    /// ε below [`PlannerParams::min_epsilon`].
    LowQuality,
    /// No arm configuration reaches the grasp without contact (with the arm in the search).
    ArmUnreachable,
    /// The caller's acceptance check turned it down (the pipeline: no collision-free motion).
    NotAccepted,
}

/// How many candidates each check rejected.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct RejectionCounts {
    /// The fingertip IK residual exceeds [`crate::PlannerParams::max_residual`].
    pub residual: usize,
    /// The approach e lies outside D.
    pub approach_angle: usize,
    /// A hand joint beyond its limits.
    pub joint_limits: usize,
    /// The palm, knuckles or proximal links inside the object.
    pub hand_object_collision: usize,
    /// A pad deeper than [`crate::PlannerParams::max_pad_penetration`] into the object.
    pub pad_penetration: usize,
    /// ε below [`crate::PlannerParams::min_epsilon`].
    pub low_quality: usize,
    /// No arm configuration reaches the grasp without contact.
    pub arm_unreachable: usize,
    /// Turned down by the caller's acceptance check (no collision-free motion).
    pub not_accepted: usize,
}

impl RejectionCounts {
    pub(crate) fn count(&mut self, r: Rejection) {
        match r {
            Rejection::Residual => self.residual += 1,
            Rejection::ApproachAngle => self.approach_angle += 1,
            Rejection::JointLimits => self.joint_limits += 1,
            Rejection::HandObjectCollision => self.hand_object_collision += 1,
            Rejection::PadPenetration => self.pad_penetration += 1,
            Rejection::LowQuality => self.low_quality += 1,
            Rejection::ArmUnreachable => self.arm_unreachable += 1,
            Rejection::NotAccepted => self.not_accepted += 1,
        }
    }

    /// Candidates rejected in all.
    pub fn total(&self) -> usize {
        self.labelled().iter().map(|(n, _)| n).sum()
    }

    /// Every count with what it counts, in declaration order.
    fn labelled(&self) -> [(usize, &'static str); 8] {
        [
            (self.residual, "fingertip IK residual over the limit"),
            (self.approach_angle, "approach outside D"),
            (self.joint_limits, "hand joint past its limits"),
            (self.hand_object_collision, "palm or proximal link in the object"),
            (self.pad_penetration, "pad too deep in the object"),
            (self.low_quality, "ε too low"),
            (self.arm_unreachable, "out of the arm's collision-free reach"),
            (self.not_accepted, "turned down by the motion or physics check"),
        ]
    }
}

/// The non-zero counts, largest first (ties in declaration order), e.g. `pad too deep in the
/// object: 5, palm or proximal link in the object: 2`; `none` when nothing was rejected.
impl fmt::Display for RejectionCounts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut counts = self.labelled();
        counts.sort_by_key(|(n, _)| std::cmp::Reverse(*n));
        let listed: Vec<String> = counts.iter().filter(|(n, _)| *n > 0).map(|(n, what)| format!("{what}: {n}")).collect();
        if listed.is_empty() {
            f.write_str("none")
        } else {
            f.write_str(&listed.join(", "))
        }
    }
}

/// The clearances of an accepted hand pose (metres, negative = penetration).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Clearances {
    pub approach_angle_deg: Option<f64>,
    /// Palm, knuckles and proximal links vs the object.
    pub object: f64,
    /// Distal links vs the object (reported, not checked: the pads touch it).
    pub pads: f64,
    /// All hand links vs the table plane (reported).
    pub table: f64,
    /// The fraction of the drives' limits holding the weight takes (`None`: no load given).
    pub drive_load: Option<f64>,
}

/// Joint-limit slack: the fit clamps into the limits, so only rounding can exceed them.
const LIMIT_TOLERANCE: f64 = 1e-9;

pub(crate) fn validate(
    candidate: &Candidate,
    problem: &GraspProblem,
    params: &PlannerParams,
    robot: &PlannerRobot,
    collider: &ObjectCollider,
) -> Result<Result<Clearances, Rejection>, PlannerError> {
    let fit = &candidate.fit;
    if fit.residual > params.max_residual {
        return Ok(Err(Rejection::Residual));
    }
    if candidate.epsilon < params.min_epsilon {
        return Ok(Err(Rejection::LowQuality));
    }
    let approach_angle_deg = match &problem.approach {
        Some(a) => {
            let angle = a.angle_error_deg(&fit.approach().into_inner())?;
            if angle > a.tolerance_deg {
                return Ok(Err(Rejection::ApproachAngle));
            }
            Some(angle)
        }
        None => None,
    };
    let sdh = &robot.sdh;
    let joints = fit.joints.to_array();
    let mut within = sdh.swivel_limits().contains(joints[0], LIMIT_TOLERANCE);
    for finger in affgrasp_robot::Finger::ALL {
        let limits = sdh.flexion_limits(finger);
        let i = finger.index();
        within &= limits[0].contains(joints[1 + 2 * i], LIMIT_TOLERANCE) && limits[1].contains(joints[2 + 2 * i], LIMIT_TOLERANCE);
    }
    if !within {
        return Ok(Err(Rejection::JointLimits));
    }
    let poses = sdh.link_poses(&fit.palm_pose, &fit.joints)?;
    let hand = &robot.hand_collision;
    let distance = |links: &[&str]| -> Result<f64, PlannerError> {
        Ok(hand.object_distance(&poses, collider, links)?.map_or(f64::INFINITY, |p| p.distance))
    };
    let object = distance(&robot.body_links())?;
    let pads = distance(&robot.distal_links())?;
    if object < -params.collision_tolerance {
        return Ok(Err(Rejection::HandObjectCollision));
    }
    if pads < -params.max_pad_penetration {
        return Ok(Err(Rejection::PadPenetration));
    }
    let table = hand.table_distance(&poses, problem.table_z, &[])?.map_or(f64::INFINITY, |p| p.distance);
    Ok(Ok(Clearances { approach_angle_deg, object, pads, table, drive_load: candidate.drive_load }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejection_counts_read_largest_first_and_skip_the_zeros() {
        let mut counts = RejectionCounts::default();
        assert_eq!(counts.to_string(), "none");
        for r in [Rejection::HandObjectCollision, Rejection::PadPenetration, Rejection::PadPenetration, Rejection::Residual] {
            counts.count(r);
        }
        assert_eq!(
            counts.to_string(),
            "pad too deep in the object: 2, fingertip IK residual over the limit: 1, palm or proximal link in the object: 1"
        );
        assert_eq!(counts.total(), 4);
    }
}
