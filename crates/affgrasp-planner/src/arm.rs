//! Arm reachability: the KR5 IK for the palm pose with the object on the table in front of the
//! robot, and the arm's clearance from the table. Checked and reported, not required.
//!
//! The object's observed frame is placed on the table unturned (the observed frame already
//! carries the object's rotation); its position is free within the workcell region, so a few
//! placements are tried in a fixed order and the first the arm reaches is reported. At each
//! placement every closed-form arm configuration is tried (elbow up or down, wrist flipped or
//! not, ...): the first clear of the table counts.

use crate::{PlannerError, PlannerParams, PlannerRobot};
use affgrasp_robot::{ArmIkOptions, ArmIkOutcome, ArmIkSolution, HandJoints};
use nalgebra::Isometry3;
use serde::Serialize;

/// Links standing on the table by construction (the base and the turret turning on it).
const TABLE_MOUNTED_LINKS: [&str; 2] = ["kr5_base_link", "kr5_link_1"];

/// Object placements tried: a grid of this many x columns and y rows over the workcell's object
/// region, nearest its centre first (see `Workcell::placements`).
const PLACEMENT_GRID: (usize, usize) = (5, 5);

/// The arm's answer for one grasp.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ArmReach {
    /// Whether the arm IK put the palm at the grasp pose with no arm link, palm, knuckle or
    /// proximal link below the table (beyond the collision tolerance), for some placement.
    pub reachable: bool,
    /// A1 … A6 of the solution (or of the closest configuration found).
    pub joints: [f64; 6],
    /// Palm position error of that configuration (metres).
    pub position_error: f64,
    /// Palm orientation error of that configuration (radians).
    pub orientation_error: f64,
    /// Smallest distance of the arm links (except the base and A1 turret) and the hand's palm,
    /// knuckle and proximal links to the table plane, for a reached pose (metres); `None` when
    /// not reached. The distal links are left out: their table contact belongs to the grasp
    /// itself and is reported as `Grasp::table_clearance` (a fingertip grasp of an object lying
    /// on the table puts the fingertip ends at the table plane wherever the arm is).
    pub table_clearance: Option<f64>,
    /// World (x, y) of the object's frame for this answer: the first reachable placement, or the
    /// workcell's default spot when none is.
    pub object_xy: (f64, f64),
    /// How many placements were tried (1: the default spot was reachable).
    pub placements_tried: usize,
}

/// Tries the workcell placements in order and returns the first reachable one, else the answer
/// at the default spot (the first placement).
pub(crate) fn check_reach(
    robot: &PlannerRobot,
    params: &PlannerParams,
    table_z: f64,
    palm_pose: &Isometry3<f64>,
    hand: &HandJoints,
) -> Result<ArmReach, PlannerError> {
    let placements = robot.workcell.placements(PLACEMENT_GRID.0, PLACEMENT_GRID.1);
    let mut first: Option<ArmReach> = None;
    for (tried, &(x, y)) in placements.iter().enumerate() {
        let mut reach = reach_at(robot, params, (x, y), table_z, palm_pose, hand)?;
        reach.placements_tried = tried + 1;
        if reach.reachable {
            return Ok(reach);
        }
        first.get_or_insert(reach).placements_tried = tried + 1;
    }
    first.ok_or(PlannerError::InvalidInput { name: "workcell", reason: "the workcell offers no object placement".into() })
}

/// The arm's answer with the object's frame at world `(x, y)` on the table; `lowest_z` is the
/// object's lowest point in its own frame.
fn reach_at(
    robot: &PlannerRobot,
    params: &PlannerParams,
    (x, y): (f64, f64),
    lowest_z: f64,
    palm_pose: &Isometry3<f64>,
    hand: &HandJoints,
) -> Result<ArmReach, PlannerError> {
    let object_pose = robot.workcell.object_pose(x, y, 0.0, lowest_z)?;
    let target = object_pose * palm_pose;
    let options = ArmIkOptions { restarts: params.arm_ik_restarts, seed: params.seed, ..ArmIkOptions::default() };
    let mut solutions = robot.arm.ik_solutions(&target, &options)?;
    if solutions.is_empty() {
        // No closed-form configuration within the limits: the restarts get their chance.
        match robot.arm.solve_ik(&target, &options)? {
            ArmIkOutcome::Reached { joints, position_error, orientation_error } => {
                solutions.push(ArmIkSolution { joints, position_error, orientation_error })
            }
            ArmIkOutcome::Unreachable { closest, position_error, orientation_error } => {
                return Ok(ArmReach {
                    reachable: false,
                    joints: closest,
                    position_error,
                    orientation_error,
                    table_clearance: None,
                    object_xy: (x, y),
                    placements_tried: 1,
                })
            }
        }
    }
    let mut skip: Vec<&str> = robot.distal_links();
    skip.extend(TABLE_MOUNTED_LINKS);
    let mut first: Option<ArmReach> = None;
    for s in solutions {
        let poses = robot.arm.link_poses(&s.joints, hand)?;
        let clearance =
            robot.arm_collision.table_distance(&poses, robot.workcell.table_top_z, &skip)?.map_or(f64::INFINITY, |p| p.distance);
        let reach = ArmReach {
            reachable: clearance >= -params.collision_tolerance,
            joints: s.joints,
            position_error: s.position_error,
            orientation_error: s.orientation_error,
            table_clearance: Some(clearance),
            object_xy: (x, y),
            placements_tried: 1,
        };
        if reach.reachable {
            return Ok(reach);
        }
        first.get_or_insert(reach);
    }
    Ok(first.expect("at least one solution"))
}
