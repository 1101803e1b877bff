//! The hold check inside the search (issue #17), on a generated mug resting on the table.

use affgrasp_core::{ObjectClass, OrientationBin, Task};
use affgrasp_eval::scenes::scene;
use affgrasp_planner::{plan, ObjectLoad, PlanOutcome, PlannerParams, PlannerRobot};
use nalgebra::{Point3, Vector3};

/// A load the finger drives hold gives a grasp that needs at most their limits, the search having
/// checked the hold of the triples it found otherwise feasible; a load no fingertip grasp holds
/// ends as `WeakHold` with the least fraction any grasp needed (before, the hold was a filter
/// after the search, which said only that every candidate was rejected).
#[test]
fn the_search_finds_a_grasp_the_drives_hold_or_says_how_far_they_fall_short() {
    let robot = PlannerRobot::new().unwrap();
    let s = scene(ObjectClass::Mug, Task::Pour, 0, OrientationBin::nearest(0.0), 1024, 30.0).unwrap();
    let points = s.problem.points();
    let centre = Point3::from(points.iter().map(|p| p.coords).sum::<Vector3<f64>>() / points.len() as f64);
    let params = PlannerParams::default();

    let light = s.problem.clone().with_load(ObjectLoad::new(0.2, centre).unwrap());
    let report = plan(&light, &params, &robot).unwrap();
    let grasp = report.outcome.grasp().unwrap_or_else(|| panic!("{:?}", report.outcome));
    assert!(grasp.drive_load.is_some_and(|l| l > 0.0 && l <= 1.0), "{:?}", grasp.drive_load);
    assert!(report.stats.search.hold_calls > 0);

    let heavy = s.problem.clone().with_load(ObjectLoad::new(50.0, centre).unwrap());
    let report = plan(&heavy, &params, &robot).unwrap();
    match report.outcome {
        PlanOutcome::WeakHold { hold_checks, least_load } => {
            assert!(hold_checks > 0 && least_load > 1.0, "{hold_checks} checks, least load {least_load}");
            assert_eq!(hold_checks, report.stats.search.weak_holds, "every triple checked was too weak");
        }
        other => panic!("50 kg: {other:?}"),
    }
}
