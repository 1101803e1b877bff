//! Arm reachability: the KR5 IK for the palm pose with the object on the table in front of the
//! robot, and the arm's clearance from the table. Checked and reported, not required.

use crate::{PlannerError, PlannerParams, PlannerRobot};
use affgrasp_robot::{ArmIkOptions, ArmIkOutcome, HandJoints};
use nalgebra::Isometry3;
use serde::Serialize;

/// Links standing on the table by construction (the base and the turret turning on it).
const TABLE_MOUNTED_LINKS: [&str; 2] = ["kr5_base_link", "kr5_link_1"];

/// The arm's answer for one grasp.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ArmReach {
    /// Whether the arm IK put the palm at the grasp pose and no arm or hand link goes below the
    /// table (beyond the collision tolerance).
    pub reachable: bool,
    /// A1 … A6 of the solution (or of the closest configuration found).
    pub joints: [f64; 6],
    /// Palm position and orientation error of that configuration (m, rad).
    pub position_error: f64,
    pub orientation_error: f64,
    /// Smallest distance of the arm and hand links (except the base and A1 turret) to the table
    /// plane, for a reached pose (metres); `None` when not reached.
    pub table_clearance: Option<f64>,
}

/// The object's nominal frame is placed at the workcell's default spot, on the table, unturned
/// (the observed frame already carries the object's rotation).
pub(crate) fn check_reach(
    robot: &PlannerRobot,
    params: &PlannerParams,
    table_z: f64,
    palm_pose: &Isometry3<f64>,
    hand: &HandJoints,
) -> Result<ArmReach, PlannerError> {
    let (x, y) = robot.workcell.default_object_xy();
    let object_pose = robot.workcell.object_pose(x, y, 0.0, table_z)?;
    let target = object_pose * palm_pose;
    let options = ArmIkOptions { restarts: params.arm_ik_restarts, seed: params.seed, ..ArmIkOptions::default() };
    let outcome = robot.arm.solve_ik(&target, &options)?;
    Ok(match outcome {
        ArmIkOutcome::Reached { joints, position_error, orientation_error } => {
            let poses = robot.arm.link_poses(&joints, hand)?;
            let clearance = robot
                .arm_collision
                .table_distance(&poses, robot.workcell.table_top_z, &TABLE_MOUNTED_LINKS)?
                .map_or(f64::INFINITY, |p| p.distance);
            ArmReach {
                reachable: clearance >= -params.collision_tolerance,
                joints,
                position_error,
                orientation_error,
                table_clearance: Some(clearance),
            }
        }
        ArmIkOutcome::Unreachable { closest, position_error, orientation_error } => {
            ArmReach { reachable: false, joints: closest, position_error, orientation_error, table_clearance: None }
        }
    })
}
