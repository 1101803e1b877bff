//! The arm in the search (issue #16) on generated scenes resting on the workcell's table.

use affgrasp_core::{ObjectClass, OrientationBin, Task};
use affgrasp_eval::scenes::scene;
use affgrasp_planner::{plan, ArmCheck, ArmMiss, PlanOutcome, PlannerParams, PlannerRobot};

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

/// A screwdriver lying on the table (instance 0, bin 10) for poke: no grasp the arm executes
/// inside the nominal horizontal D nor inside D tilted by θ; D tilted by 2θ gives one, and it
/// approaches inside that cone (the half-angle is never widened). (The scene moved with each
/// change of the search: instance 1 at bin 28 needed 2θ until the search's non-closure scores
/// and closing check of issue #17 found a grasp there at θ, then bin 8 until the fingertip fit
/// that asks for a hand clear of itself did.)
#[test]
fn an_unexecutable_horizontal_approach_is_tilted_down_in_steps_of_theta() {
    let robot = PlannerRobot::new().unwrap();
    let s = scene(ObjectClass::Screwdriver, Task::Poke, 0, OrientationBin::new(10).unwrap(), 1024, 30.0).unwrap();
    let report = plan(&s.problem, &PlannerParams::default(), &robot).unwrap();
    let grasp = report.outcome.grasp().unwrap_or_else(|| panic!("{:?}", report.outcome));
    assert_eq!(report.approach_tilt_deg, 60.0);
    let nominal = *s.problem.approach().unwrap();
    let used = report.approach.unwrap();
    assert_eq!(used, nominal.tilted_down(60.0).unwrap());
    assert_eq!(used.tolerance_deg, nominal.tolerance_deg);
    assert!(used.angle_error_deg(&grasp.approach.into_inner()).unwrap() <= used.tolerance_deg + 1e-9);
    assert!(grasp.arm.reachable());
    let untilted = PlannerParams { approach_tilt_steps: 0, ..PlannerParams::default() };
    assert!(plan(&s.problem, &untilted, &robot).unwrap().outcome.grasp().is_none(), "the nominal D alone gives none");
}

/// When the arm reaches none of the grasps found, the outcome says why at the one it came
/// nearest: that grasp's deepest contact (link, what it meets, how deep). The generated knife
/// (instance 0, bin 16) lying flat has no fingertip grasp the arm executes above the table. (At
/// bin 18, since the fingertip fit asks for a hand clear of itself, the nearest grasp is clear
/// and only its pre-grasp is not, which names no contact.)
#[test]
fn an_unreachable_outcome_names_the_deepest_contact_of_the_nearest_grasp() {
    let robot = PlannerRobot::new().unwrap();
    let params = PlannerParams::default();
    let s = scene(ObjectClass::Knife, Task::Cut, 0, OrientationBin::new(16).unwrap(), 1024, 30.0).unwrap();
    let report = plan(&s.problem, &params, &robot).unwrap();
    let PlanOutcome::ArmUnreachable { nearest: Some(ArmMiss::Contact(contact)), .. } = &report.outcome else {
        panic!("{:?}", report.outcome)
    };
    assert!(contact.distance < -params.collision_tolerance, "{contact:?}");
    assert!(contact.link.starts_with("sdh_") || contact.link.starts_with("kr5_"), "{contact:?}");
    let said = ArmMiss::Contact(contact.clone()).to_string();
    assert!(said.starts_with(&format!("{} meets {}, ", contact.link, contact.with)) && said.ends_with(" mm deep"), "{said}");
    // The same seed gives the same answer.
    assert_eq!(plan(&s.problem, &params, &robot).unwrap().outcome, report.outcome);
}
