//! A grasp planned on a generated mug holds in physics; the same grasp with the hand pulled back
//! from the object does not; the run is bit-for-bit repeatable.

use affgrasp_core::{ObjectClass, OrientationBin, Task};
use affgrasp_eval::scenes::scene;
use affgrasp_geometry::rotate_about_z;
use affgrasp_planner::{plan, ArmCheck, Grasp, PlannerParams, PlannerRobot};
use affgrasp_robot::Sdh;
use affgrasp_sim::{settle, SettleParams};
use nalgebra::Translation3;

/// The planner's mug/pour grasp (orientation bin 3) and the mesh it was planned on.
fn mug_grasp() -> (Sdh, affgrasp_geometry::TriMesh, Grasp) {
    let robot = PlannerRobot::new().unwrap();
    let bin = OrientationBin::new(3).unwrap();
    let s = scene(ObjectClass::Mug, Task::Pour, 0, bin, 1024, 30.0).unwrap();
    // The physics of the grasp in mid air (the protocol without the table), so the planner alone:
    // the arm checked only at the end.
    let params = PlannerParams { arm_check: ArmCheck::AtEnd, ..PlannerParams::default() };
    let report = plan(&s.problem, &params, &robot).unwrap();
    let grasp = report.outcome.grasp().cloned().unwrap_or_else(|| panic!("no grasp: {:?}", report.outcome));
    let mesh = rotate_about_z(&affgrasp_synth::generate(ObjectClass::Mug, 0).unwrap().mesh, bin.angle_rad());
    (robot.sdh, mesh, grasp)
}

#[test]
fn planned_mug_grasp_holds_and_the_same_grasp_away_from_the_mug_drops_it() {
    let (sdh, mesh, grasp) = mug_grasp();
    let params = SettleParams::default();
    let held = settle(&sdh, &mesh, &grasp.palm_pose, &grasp.joints, &params).unwrap();
    let names: Vec<_> = held.phases.iter().map(|p| p.name).collect();
    assert_eq!(names, ["close", "gravity +x", "gravity -x", "gravity +y", "gravity -y", "gravity +z", "gravity -z", "shake"]);
    assert!(held.success, "{held:#?}");
    assert_eq!(held.fingers_in_contact, 3, "{:?}", held.finger_forces_n);
    assert!(held.drift_m < 0.01, "drift {} m", held.drift_m);
    assert!(held.rotation_deg < 10.0, "rotation {}°", held.rotation_deg);
    assert!(held.phases.iter().all(|p| p.held));
    // Mass from 500 kg/m³ over the hulls: a mug of about 0.1–0.2 kg.
    assert!((0.05..0.4).contains(&held.object_mass_kg), "mass {}", held.object_mass_kg);
    assert!(held.convex_parts >= 2, "a mug is not convex: {} parts", held.convex_parts);

    // The same hand pose pulled 0.3 m back along its approach axis: the fingers close on nothing.
    let back = Translation3::from(-grasp.approach.into_inner() * 0.3) * grasp.palm_pose;
    let dropped = settle(&sdh, &mesh, &back, &grasp.joints, &params).unwrap();
    assert!(!dropped.success);
    assert_eq!(dropped.fingers_in_contact, 0);
    assert!(!dropped.phases[0].held, "closing on nothing is not a grasp");
    // Free fall for 0.3 s along +x alone carries the mug 0.44 m away.
    assert!(dropped.drift_m > 0.3, "drift {} m", dropped.drift_m);
    assert!(dropped.phases[1..].iter().all(|p| !p.held));
}

#[test]
fn the_same_inputs_give_the_same_report_twice() {
    let (sdh, mesh, grasp) = mug_grasp();
    let params = SettleParams::default();
    let first = settle(&sdh, &mesh, &grasp.palm_pose, &grasp.joints, &params).unwrap();
    let second = settle(&sdh, &mesh, &grasp.palm_pose, &grasp.joints, &params).unwrap();
    assert_eq!(first, second);
    assert_eq!(first.steps, (params.total_s() / params.timestep_s).round() as usize);
    // Frames every frame_interval_s (rounded to whole steps), plus the first and the last.
    let every = (params.frame_interval_s / params.timestep_s).round() as usize;
    let whole = first.steps / every;
    assert_eq!(first.frames.len(), 1 + whole + usize::from(whole * every != first.steps));
    assert_eq!(first.frames[0].t_s, 0.0);
    assert!((first.frames.last().unwrap().t_s - params.total_s()).abs() < 1e-9);
    assert_eq!(first.frames[0].links.len(), sdh.model().links().len());
    // A different squeeze is a different run: guards the comparison against a report that
    // ignores its inputs.
    let other = SettleParams { squeeze_rad: 0.05, ..params };
    let third = settle(&sdh, &mesh, &grasp.palm_pose, &grasp.joints, &other).unwrap();
    assert_ne!(first.finger_forces_n, third.finger_forces_n);
}
