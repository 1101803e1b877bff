//! The table protocol (`settle_on_table`): the object rests on the table and stays there when the
//! hand misses it; a top-down pinch of a small box lifts it; the run repeats bit for bit; bad
//! table inputs are typed errors; an object prepared once ([`SimObject`]) simulates as a fresh one;
//! a run given up by a raised stop flag reports nothing, one left to run is unchanged.

use affgrasp_core::Cancel;
use affgrasp_geometry::TriMesh;
use affgrasp_robot::{HandJoints, Opening, Sdh};
use affgrasp_sim::{settle, settle_on_table, SettleParams, SettleReport, SimError, SimObject, TableGrasp};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};

/// A 3 × 10 × 6 cm box at the origin (90 g at the default density).
fn small_box() -> TriMesh {
    TriMesh::cuboid([0.015, 0.05, 0.03]).unwrap()
}

/// A top-down pinch of [`small_box`]: the palm's approach axis (palm z) points down, fingers 1
/// and 2 on the box's +x face and the thumb on its −x face at mid-height, the fingers nearly
/// straight (proximal −0.0116 rad, distal vertical) so the pads meet the 3 cm box.
fn pinch() -> (Isometry3<f64>, HandJoints) {
    let down = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    let palm = Isometry3::from_parts(Translation3::new(0.0095, 0.0, 0.2315), down);
    (palm, HandJoints { swivel: 0.0, flexion: [[-0.0116, 0.0116]; 3] })
}

/// The table under `mesh` and a pre-grasp 10 cm above `palm` (back along the approach axis).
fn table_for(mesh: &TriMesh, palm: &Isometry3<f64>) -> TableGrasp {
    TableGrasp { table_z: mesh.aabb().0.z, pregrasp_palm_pose: Translation3::new(0.0, 0.0, 0.1) * palm, opening: Opening::Full }
}

fn run(palm: &Isometry3<f64>, joints: &HandJoints, table: &TableGrasp) -> Result<SettleReport, SimError> {
    let sdh = Sdh::new().unwrap();
    settle_on_table(&sdh, &small_box(), palm, joints, table, &SettleParams::default())
}

fn names(report: &SettleReport) -> Vec<&'static str> {
    report.phases.iter().map(|p| p.name).collect()
}

const TABLE_PHASES: [&str; 11] = [
    "table settle",
    "approach",
    "close",
    "lift",
    "gravity +x",
    "gravity -x",
    "gravity +y",
    "gravity -y",
    "gravity +z",
    "gravity -z",
    "shake",
];

#[test]
fn a_top_down_pinch_lifts_the_box_off_the_table_and_holds_it() {
    let (palm, joints) = pinch();
    let table = table_for(&small_box(), &palm);
    let report = run(&palm, &joints, &table).unwrap();
    assert_eq!(names(&report), TABLE_PHASES);
    let lift = report.lift.unwrap();
    assert!(lift.success, "{report:#?}");
    assert!(lift.raised_m >= 0.08 && lift.raised_m < 0.11, "raised {} m", lift.raised_m);
    assert!(lift.max_drift_m <= 0.02 && lift.max_rotation_deg <= 15.0, "{lift:?}");
    assert!(report.success, "{report:#?}");
    assert!(report.phases.iter().all(|p| p.held));
    assert_eq!(report.fingers_in_contact, 3, "{:?}", report.finger_forces_n);
    // The box rests on the table before the hand arrives: it hardly moves in either phase.
    assert!(report.phases[0].max_drift_m < 2e-3 && report.phases[1].max_drift_m < 2e-3, "{:?}", &report.phases[..2]);
    assert_eq!(report.palm_table_penetration_m, Some(0.0));
    let params = SettleParams::default();
    assert_eq!(report.steps, (params.table_total_s() / params.timestep_s).round() as usize);
    assert!((report.frames.last().unwrap().t_s - params.table_total_s()).abs() < 1e-9);
    // The frames follow the palm: at the start it waits at the pre-grasp pose.
    let palm_index = Sdh::new().unwrap().model().root();
    let start = report.frames[0].links[palm_index].pose;
    assert!((start.translation.vector - table.pregrasp_palm_pose.translation.vector).norm() < 1e-6);
}

#[test]
fn a_hand_that_misses_the_box_leaves_it_resting_on_the_table() {
    let (palm, joints) = pinch();
    // The same pinch 30 cm to the side: the fingers close on air, the lift raises nothing.
    let aside = Translation3::new(0.3, 0.0, 0.0) * palm;
    let mesh = small_box();
    let report = run(&aside, &joints, &table_for(&mesh, &aside)).unwrap();
    assert_eq!(names(&report), TABLE_PHASES);
    assert!(!report.success);
    assert_eq!(report.fingers_in_contact, 0);
    let lift = report.lift.unwrap();
    assert!(!lift.success);
    assert!(lift.raised_m.abs() < 1e-3, "raised {} m", lift.raised_m);
    assert!(report.phases[0].held && report.phases[1].held, "{:?}", &report.phases[..2]);
    assert!(!report.phases[2].held, "closing on nothing is not a grasp");
    // Through the lift the box stayed where it was placed, on the table top (its centre half its
    // height above it). The sideways gravity phases afterwards slide the unheld box off the table.
    let p = SettleParams::default();
    let lift_end = p.table_settle_s + p.approach_s + p.close_s + p.squeeze_s + p.settle_s + p.lift_s + p.lift_hold_s;
    let rest = report.frames.iter().rev().find(|f| f.t_s <= lift_end + 1e-9).unwrap();
    assert!(lift_end - rest.t_s < p.frame_interval_s);
    assert!(rest.object.translation.vector.norm() < 2e-3, "box moved to {:?}", rest.object.translation.vector);
    assert!(rest.object.rotation.angle() < 0.01, "box turned {} rad", rest.object.rotation.angle());
    assert!(report.phases[4..].iter().any(|p| !p.held));
}

#[test]
fn fingertips_that_reach_below_the_table_top_catch_on_it_and_do_not_close() {
    let (palm, joints) = pinch();
    // 3 cm lower: the straight fingers would end 1.4 cm inside the table; its top stops them
    // splayed outside the box. Without a table the same grasp closes and holds.
    let low = Translation3::new(0.0, 0.0, -0.03) * palm;
    let report = run(&low, &joints, &table_for(&small_box(), &low)).unwrap();
    assert_eq!(report.fingers_in_contact, 0, "{:?}", report.finger_forces_n);
    assert!(!report.phases[2].held && !report.success);
    assert_eq!(report.palm_table_penetration_m, Some(0.0), "the palm itself stays above the table");
    let free = settle(&Sdh::new().unwrap(), &small_box(), &low, &joints, &SettleParams::default()).unwrap();
    assert!(free.success && free.fingers_in_contact == 3, "{free:#?}");
}

#[test]
fn a_palm_driven_into_the_table_is_reported_not_stopped() {
    let (palm, joints) = pinch();
    // Beside the box and 30 cm lower: the palm's underside (palm z 0 at world z −0.0685, its
    // 7.7 cm box above) ends 11 cm below the table top; the kinematic palm goes through it.
    let sunk = Translation3::new(0.3, 0.0, -0.3) * palm;
    let report = run(&sunk, &joints, &table_for(&small_box(), &sunk)).unwrap();
    let depth = report.palm_table_penetration_m.unwrap();
    assert!((0.1..0.2).contains(&depth), "palm {depth} m below the table top");
    assert!(!report.success);
}

#[test]
fn the_same_inputs_give_identical_reports() {
    let (palm, joints) = pinch();
    let table = table_for(&small_box(), &palm);
    let first = run(&palm, &joints, &table).unwrap();
    let second = run(&palm, &joints, &table).unwrap();
    assert_eq!(first, second);
    assert_eq!(format!("{first:?}"), format!("{second:?}"), "bit for bit, frames included");
}

#[test]
fn the_old_protocol_reports_no_lift_and_keeps_its_phases() {
    let (palm, joints) = pinch();
    let params = SettleParams::default();
    let report = settle(&Sdh::new().unwrap(), &small_box(), &palm, &joints, &params).unwrap();
    assert_eq!(report.lift, None);
    assert_eq!(report.palm_table_penetration_m, None);
    assert_eq!(names(&report), TABLE_PHASES[2..].iter().filter(|&&n| n != "lift").copied().collect::<Vec<_>>());
    assert_eq!(report.steps, (params.total_s() / params.timestep_s).round() as usize);
    assert!(report.success, "the pinch holds without a table too: {report:#?}");
}

#[test]
fn bad_table_inputs_are_typed_errors() {
    let (palm, joints) = pinch();
    let good = table_for(&small_box(), &palm);
    let err = run(&palm, &joints, &TableGrasp { table_z: f64::NAN, ..good }).unwrap_err();
    assert!(matches!(err, SimError::NonFinite { what: "table height", .. }), "{err}");
    let nan_translation = Isometry3::from_parts(Translation3::new(0.0, f64::INFINITY, 0.3), palm.rotation);
    let err = run(&palm, &joints, &TableGrasp { pregrasp_palm_pose: nan_translation, ..good }).unwrap_err();
    assert!(matches!(err, SimError::NonFinite { what: "pre-grasp palm pose", .. }), "{err}");
    let nan_rotation = Isometry3::from_parts(palm.translation, UnitQuaternion::new_unchecked(Quaternion::new(f64::NAN, 0.0, 0.0, 0.0)));
    let err = run(&palm, &joints, &TableGrasp { pregrasp_palm_pose: nan_rotation, ..good }).unwrap_err();
    assert!(matches!(err, SimError::NonFinite { what: "pre-grasp palm pose", .. }), "{err}");
    // A table top through the middle of the box, or far below it.
    for table_z in [0.0, -0.2] {
        let err = run(&palm, &joints, &TableGrasp { table_z, ..good }).unwrap_err();
        assert!(matches!(err, SimError::InvalidTable { .. }), "{err}");
        assert!(err.to_string().contains("lowest vertex"), "{err}");
    }
    // The protocol's own parameters are checked by name.
    let sdh = Sdh::new().unwrap();
    let base = SettleParams::default();
    let cases = [
        ("lift_s", SettleParams { lift_s: 0.0, ..base }),
        ("approach_s", SettleParams { approach_s: f64::NAN, ..base }),
        ("lift_min_rise_m", SettleParams { lift_min_rise_m: 0.2, ..base }),
        ("lift_max_rotation_deg", SettleParams { lift_max_rotation_deg: 200.0, ..base }),
        ("timestep_s", SettleParams { lift_hold_s: 1.0e4, ..base }),
    ];
    for (name, params) in cases {
        match settle_on_table(&sdh, &small_box(), &palm, &joints, &good, &params) {
            Err(SimError::InvalidParam { name: got, .. }) => assert_eq!(got, name),
            other => panic!("{name}: expected InvalidParam, got {other:?}"),
        }
    }
}

#[test]
fn stopping_at_the_first_failure_keeps_the_verdict_and_ends_at_the_failed_phase() {
    let (palm, joints) = pinch();
    // The miss of the test above fails at `close`; stopped there, the run reports the phases up
    // to it exactly as the full run does, and takes fewer steps.
    let aside = Translation3::new(0.3, 0.0, 0.0) * palm;
    let table = table_for(&small_box(), &aside);
    let full = run(&aside, &joints, &table).unwrap();
    let params = SettleParams { stop_at_first_failure: true, ..SettleParams::default() };
    let stopped = settle_on_table(&Sdh::new().unwrap(), &small_box(), &aside, &joints, &table, &params).unwrap();
    assert!(!stopped.success && !full.success);
    assert_eq!(names(&stopped), TABLE_PHASES[..3]);
    assert_eq!(stopped.phases, full.phases[..3]);
    assert!(stopped.steps < full.steps / 2, "{} of {} steps", stopped.steps, full.steps);
    // A grasp that holds runs every phase either way.
    let table = table_for(&small_box(), &palm);
    let held = settle_on_table(&Sdh::new().unwrap(), &small_box(), &palm, &joints, &table, &params).unwrap();
    assert_eq!(held, run(&palm, &joints, &table).unwrap());
}

#[test]
fn an_object_prepared_once_simulates_every_grasp_as_a_fresh_one_does() {
    let sdh = Sdh::new().unwrap();
    let params = SettleParams::default();
    let object = SimObject::new(&small_box(), &params).unwrap();
    let (palm, joints) = pinch();
    let aside = Translation3::new(0.3, 0.0, 0.0) * palm;
    // Two grasps in turn on the same object, a heavier copy of it, and the protocol without a table.
    for palm in [palm, aside, palm] {
        let table = table_for(&small_box(), &palm);
        assert_eq!(object.settle_on_table(&sdh, &palm, &joints, &table, &params).unwrap(), run(&palm, &joints, &table).unwrap());
    }
    let heavy = SettleParams { density: 3.0 * params.density, ..params };
    let table = table_for(&small_box(), &palm);
    assert_eq!(
        object.settle_on_table(&sdh, &palm, &joints, &table, &heavy).unwrap(),
        settle_on_table(&sdh, &small_box(), &palm, &joints, &table, &heavy).unwrap()
    );
    // rapier's mass is f32: three times the density is three times the mass to its precision.
    let (heavy_kg, kg) = (object.mass(&heavy).mass_kg, object.mass(&params).mass_kg);
    assert!((heavy_kg / kg - 3.0).abs() < 1.0e-6, "{heavy_kg} vs {kg} kg");
    assert_eq!(object.settle(&sdh, &palm, &joints, &params).unwrap(), settle(&sdh, &small_box(), &palm, &joints, &params).unwrap());
}

#[test]
fn simulating_with_another_decomposition_than_the_object_was_prepared_with_is_an_error() {
    let sdh = Sdh::new().unwrap();
    let params = SettleParams::default();
    let object = SimObject::new(&small_box(), &params).unwrap();
    let (palm, joints) = pinch();
    let table = table_for(&small_box(), &palm);
    let cases = [
        ("decomposition_resolution", SettleParams { decomposition_resolution: 2 * params.decomposition_resolution, ..params }),
        ("max_convex_parts", SettleParams { max_convex_parts: params.max_convex_parts + 1, ..params }),
    ];
    for (name, other) in cases {
        match object.settle_on_table(&sdh, &palm, &joints, &table, &other) {
            Err(SimError::InvalidParam { name: got, reason }) => {
                assert_eq!(got, name);
                assert!(reason.contains("prepare"), "{reason}");
            }
            other => panic!("{name}: expected InvalidParam, got {other:?}"),
        }
        assert!(matches!(object.settle(&sdh, &palm, &joints, &other), Err(SimError::InvalidParam { name: got, .. }) if got == name));
    }
}

#[test]
fn a_run_stopped_by_its_flag_reports_nothing_and_one_left_to_run_is_the_same_bit_for_bit() {
    let sdh = Sdh::new().unwrap();
    let params = SettleParams::default();
    let object = SimObject::new(&small_box(), &params).unwrap();
    let (palm, joints) = pinch();
    let table = table_for(&small_box(), &palm);
    let stop = Cancel::new();
    let left_to_run = object.settle_on_table_unless(&sdh, &palm, &joints, &table, &params, &stop).unwrap();
    let report = object.settle_on_table(&sdh, &palm, &joints, &table, &params).unwrap();
    assert!(report.success, "{report:#?}");
    assert_eq!(format!("{:?}", left_to_run), format!("{:?}", Some(report)), "bit for bit, frames included");
    stop.cancel();
    assert_eq!(object.settle_on_table_unless(&sdh, &palm, &joints, &table, &params, &stop).unwrap(), None);
    // Bad inputs are still errors, stopped or not.
    let bad = TableGrasp { table_z: f64::NAN, ..table };
    assert!(matches!(object.settle_on_table_unless(&sdh, &palm, &joints, &bad, &params, &stop), Err(SimError::NonFinite { .. })));
}
