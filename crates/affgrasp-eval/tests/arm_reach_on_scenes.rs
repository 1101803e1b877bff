//! The arm in the search (issue #16) on generated scenes resting on the workcell's table.

use affgrasp_core::{ObjectClass, OrientationBin, Task};
use affgrasp_eval::scenes::scene;
use affgrasp_planner::{plan, ArmCheck, PlannerParams, PlannerRobot};

const SCENES: [(ObjectClass, Task, f64); 4] = [
    (ObjectClass::Mug, Task::Pour, 0.0),
    (ObjectClass::Hammer, Task::Pound, 90.0),
    (ObjectClass::Pan, Task::Support, 0.0),
    (ObjectClass::Bottle, Task::Pour, 0.0),
];

/// Every grasp found is one the KR5 reaches without contact, fingertips included: a fingertip
/// planned below the table top stops on it when the hand closes, so the table is solid for
/// the fingertips too (before #16 the distal links were let into it).
#[test]
fn every_grasp_found_is_reached_by_the_arm_with_the_fingertips_above_the_table() {
    let robot = PlannerRobot::new().unwrap();
    let params = PlannerParams::default();
    let mut found = 0;
    for (class, task, deg) in SCENES {
        let s = scene(class, task, 0, OrientationBin::nearest(deg), 1024, 30.0).unwrap();
        let report = plan(&s.problem, &params, &robot).unwrap();
        let Some(grasp) = report.outcome.grasp() else { continue };
        found += 1;
        assert!(grasp.arm.reachable(), "{class}: {:?}", grasp.arm);
        assert!(grasp.table_clearance >= -params.collision_tolerance - 1e-9, "{class}: {}", grasp.table_clearance);
        let home = robot.workcell.home_joints_rad;
        let d = |q: &[f64; 6]| affgrasp_robot::joint_distance(q, &home);
        let configurations = &grasp.arm.configurations;
        assert!(configurations.windows(2).all(|w| d(&w[0].joints) <= d(&w[1].joints)), "nearest home first");
    }
    assert!(found >= 3, "{found} of {} scenes grasped", SCENES.len());
}

/// The ablation: with the arm checked only at the end the search returns grasps regardless,
/// and on these scenes some of them the arm cannot reach.
#[test]
fn with_the_arm_checked_only_at_the_end_some_grasps_are_out_of_the_arms_reach() {
    let robot = PlannerRobot::new().unwrap();
    let params = PlannerParams { arm_check: ArmCheck::AtEnd, ..PlannerParams::default() };
    let mut unreachable = 0;
    for (class, task, deg) in SCENES {
        let s = scene(class, task, 0, OrientationBin::nearest(deg), 1024, 30.0).unwrap();
        let report = plan(&s.problem, &params, &robot).unwrap();
        unreachable += usize::from(report.outcome.grasp().is_some_and(|g| !g.arm.reachable()));
    }
    assert!(unreachable > 0, "the search without the arm found only grasps the arm reaches");
}
