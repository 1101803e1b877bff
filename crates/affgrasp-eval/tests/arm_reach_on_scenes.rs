//! The KR5 reachability check of planned grasps.

use affgrasp_core::{ObjectClass, OrientationBin, Task};
use affgrasp_eval::scenes::scene;
use affgrasp_planner::{plan, PlannerParams, PlannerRobot};

/// Regression: the arm check counted the fingertips' own table contact (a fingertip grasp of a
/// knife lying on the table puts the distal links at the table plane wherever the arm is) as an
/// arm–table collision, so top-down knife grasps the KR5 reaches were reported unreachable.
#[test]
fn arm_check_ignores_the_fingertips_table_contact() {
    let robot = PlannerRobot::new().unwrap();
    let s = scene(ObjectClass::Knife, Task::Cut, 0, OrientationBin::nearest(180.0), 1024, 30.0).unwrap();
    // The search stops on batches, not on the wall clock, so a loaded machine gives the same grasp.
    let params = PlannerParams::default();
    let report = plan(&s.problem, &params, &robot).unwrap();
    let grasp = report.outcome.grasp().unwrap_or_else(|| panic!("a knife/cut grasp: {:?}", report.outcome));
    assert!(grasp.table_clearance < 0.0, "the fingertips reach the table plane: {}", grasp.table_clearance);
    assert!(grasp.approach.z < -0.9, "top-down approach");
    assert!(grasp.arm.reachable, "{:?}", grasp.arm);
    assert!(grasp.arm.table_clearance.is_some_and(|c| c > 0.0), "{:?}", grasp.arm);
}
