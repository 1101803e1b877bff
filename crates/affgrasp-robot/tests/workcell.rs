//! The bundled workcell: its description, object placements, and the arm scene's collision rules.

use affgrasp_geometry::TriMesh;
use affgrasp_robot::{ArmPhase, ArmScene, BoxObstacle, HandJoints, Kr5Arm, ObjectPlacement, Opening, Sdh, Workcell};
use nalgebra::{Isometry3, Vector3};

fn small_box() -> TriMesh {
    TriMesh::cuboid([0.03, 0.03, 0.05]).unwrap()
}

#[test]
fn the_home_configuration_holds_the_hand_above_the_table_pointing_down_and_clear_of_everything() {
    let cell = Workcell::bundled().unwrap();
    let arm = Kr5Arm::new().unwrap();
    let object = small_box();
    let pose = cell.object_pose(&cell.default_object, object.vertices()).unwrap();
    let scene = ArmScene::new(&arm, &cell, &object, pose, &[]).unwrap();
    let home = cell.home_joints_rad;
    assert_eq!(scene.contact(&home, &HandJoints::default(), ArmPhase::Transit, 0.01).unwrap(), None);
    let palm = arm.palm_pose(&home).unwrap();
    let e = palm.rotation * Vector3::z();
    assert!(e.z < -0.99, "palm normal {e:?} should point down");
    assert!(palm.translation.z > 0.3, "palm {:?} should be well above the table", palm.translation);
}

#[test]
fn an_object_rests_on_the_table_top_at_its_lowest_vertex() {
    let cell = Workcell::bundled().unwrap();
    let object = small_box();
    let pose = cell.object_pose(&ObjectPlacement::new(0.5, 0.1, 30.0), object.vertices()).unwrap();
    let lowest = object.vertices().iter().map(|v| (pose * v).z).fold(f64::INFINITY, f64::min);
    assert!((lowest - cell.table_top_z()).abs() < 1e-12);
    assert!((pose.translation.x - 0.5).abs() < 1e-12 && (pose.translation.y - 0.1).abs() < 1e-12);
}

#[test]
fn bad_object_placements_are_refused_with_the_reason() {
    let cell = Workcell::bundled().unwrap();
    let object = small_box();
    let message = |x: f64, y: f64, yaw: f64| cell.object_pose(&ObjectPlacement::new(x, y, yaw), object.vertices()).unwrap_err().to_string();
    assert!(message(f64::NAN, 0.0, 0.0).contains("finite"), "{}", message(f64::NAN, 0.0, 0.0));
    assert!(message(0.5, 0.0, f64::INFINITY).contains("finite"));
    let off = message(2.0, 0.0, 0.0);
    assert!(off.contains("beyond the table") && off.contains("below"), "{off}");
    let base = message(0.05, 0.0, 0.0);
    assert!(base.contains("keep-out"), "{base}");
}

#[test]
fn a_box_obstacle_around_the_hand_is_a_contact_and_the_table_mounted_base_is_not() {
    let cell = Workcell::bundled().unwrap();
    let arm = Kr5Arm::new().unwrap();
    let object = small_box();
    let pose = cell.object_pose(&cell.default_object, object.vertices()).unwrap();
    let home = cell.home_joints_rad;
    let palm = arm.palm_pose(&home).unwrap();
    let obstacle = BoxObstacle {
        pose: Isometry3::translation(palm.translation.x, palm.translation.y, palm.translation.z),
        half_extents: Vector3::repeat(0.05),
    };
    let scene = ArmScene::new(&arm, &cell, &object, pose, &[obstacle]).unwrap();
    let contact = scene.contact(&home, &HandJoints::default(), ArmPhase::Transit, 0.0).unwrap().expect("the box encloses the palm");
    assert_eq!(contact.with, "obstacle 0");
    let bad = BoxObstacle { pose: Isometry3::translation(f64::NAN, 0.0, 0.0), half_extents: Vector3::repeat(0.05) };
    assert!(ArmScene::new(&arm, &cell, &object, pose, &[bad]).unwrap_err().to_string().contains("not finite"));
}

#[test]
fn a_malformed_workcell_file_names_the_problem() {
    let err = Workcell::from_json_str("{\"table\": 3}", "cell.json").unwrap_err().to_string();
    assert!(err.contains("cell.json") && err.contains("workcell"), "{err}");
    let mut text = affgrasp_robot::BUNDLED_WORKCELL_JSON.replace("\"size_xy_m\": [1.6, 1.6]", "\"size_xy_m\": [-1.6, 1.6]");
    assert!(Workcell::from_json_str(&text, "cell.json").unwrap_err().to_string().contains("positive"));
    text = affgrasp_robot::BUNDLED_WORKCELL_JSON.replace("\"top_z_m\": 0.0,", "");
    assert!(Workcell::from_json_str(&text, "cell.json").unwrap_err().to_string().contains("top_z_m"));
}

/// The planner's arm term once counted a grasp reached when the hand was clear at the grasp and
/// the pre-grasp, though the fingers, closing from open, swept lower than either end and struck
/// the table: the motion planner then refused every such grasp, after the search had spent its
/// acceptance attempts on them (the real knife, issue #17).
/// The workcell with a small box at its spot, and the palm pointing down 20 cm beside it, so low
/// that the straight fingers' tip ends (0.246 m beyond the palm) lie 3 mm in the table.
fn palm_low_beside_a_box() -> (Workcell, ArmScene, Isometry3<f64>) {
    let cell = Workcell::bundled().unwrap();
    let arm = Kr5Arm::new().unwrap();
    let object = small_box();
    let pose = cell.object_pose(&cell.default_object, object.vertices()).unwrap();
    let scene = ArmScene::new(&arm, &cell, &object, pose, &[]).unwrap();
    let down = arm.palm_pose(&cell.home_joints_rad).unwrap().rotation;
    let palm = Isometry3::from_parts(nalgebra::Translation3::new(0.55, 0.2, cell.table_top_z() + 0.246 - 0.003), down);
    (cell, scene, palm)
}

#[test]
fn a_grasp_whose_closing_fingers_sweep_through_the_table_is_not_reached_though_both_ends_are_clear() {
    let (cell, scene, palm) = palm_low_beside_a_box();
    // Fingers 1 and 2 tilted 0.35 rad out (open) and in (closed), the thumb out in both: the
    // sweep passes the straight fingers halfway.
    let hand = |fingers: f64| HandJoints { swivel: 0.0, flexion: [[fingers, 0.0], [fingers, 0.0], [-0.35, 0.0]] };
    let (open, closed) = (hand(-0.35), hand(0.35));
    let margin = -0.001;
    let at_grasp = scene.reach(&palm, &closed, ArmPhase::Grasp, margin, &cell.home_joints_rad).unwrap();
    assert!(!at_grasp.is_empty(), "the arm should reach the palm pose with the hand closed");
    for c in &at_grasp {
        assert_eq!(scene.contact(&c.joints, &open, ArmPhase::Approach, margin).unwrap(), None, "the open hand should be clear");
        assert!(
            scene.contact(&c.joints, &hand(0.0), ArmPhase::Grasp, margin).unwrap().is_some(),
            "the straight fingers should be in the table"
        );
        let hit = scene.closing_contact(&c.joints, (&open, &closed), margin).unwrap().expect("the closing sweep should strike the table");
        assert!(hit.with == "table" && hit.link.contains("distal"), "{hit:?}");
    }
    let reached = scene.reach_with_pregrasp(&palm, (&closed, &open), margin, (0.1, &cell.home_joints_rad)).unwrap();
    assert!(reached.is_empty(), "a grasp whose closing strikes the table is not reached: {reached:?}");
}

/// The same grasp as above opened only at the distal joints ([`Opening::Distal`]): the proximal
/// links stay leaning in, so the distal joints stay where they grasp, and the fingertips turn
/// about them without passing as low as the straight fingers: the arm reaches it (issue #17,
/// the real marker's pinch).
#[test]
fn the_same_grasp_opened_at_the_distal_joints_only_closes_clear_of_the_table() {
    let (cell, scene, palm) = palm_low_beside_a_box();
    let sdh = Sdh::new().unwrap();
    let closed = HandJoints { swivel: 0.0, flexion: [[0.35, 0.0], [0.35, 0.0], [-0.35, 0.0]] };
    let margin = -0.001;
    let full = sdh.opened(&closed, std::f64::consts::PI, Opening::Full);
    let distal = sdh.opened(&closed, std::f64::consts::PI, Opening::Distal);
    for f in 0..3 {
        assert_eq!(distal.flexion[f][0], closed.flexion[f][0], "the proximal joints stay");
        assert!(distal.flexion[f][1] < closed.flexion[f][1] - 1.0, "the distal joints open");
        assert!(full.flexion[f][0] < closed.flexion[f][0] - 0.3, "a full opening opens the proximal joints too");
    }
    let retreat = (0.1, &cell.home_joints_rad);
    assert!(
        scene.reach_with_pregrasp(&palm, (&closed, &full), margin, retreat).unwrap().is_empty(),
        "fully opened, the closing strikes the table"
    );
    let reached = scene.reach_with_pregrasp(&palm, (&closed, &distal), margin, retreat).unwrap();
    assert!(!reached.is_empty(), "opened at the distal joints, the hand closes clear of the table");
}

/// [`Opening::Narrow`] turns only the distal joints, by 20°: every pad stands about 2 cm back from
/// where it closes, straight back along its own normal, and the proximal links stay.
#[test]
fn a_narrow_opening_stands_the_pads_just_off_where_they_close() {
    let sdh = Sdh::new().unwrap();
    let closed = HandJoints { swivel: 0.3, flexion: [[0.35, 0.4], [0.35, 0.4], [-0.35, 0.4]] };
    let narrow = sdh.opened(&closed, std::f64::consts::PI, Opening::Narrow);
    let (at, from) = (sdh.contact_frames(&closed).unwrap(), sdh.contact_frames(&narrow).unwrap());
    for f in 0..3 {
        assert_eq!(narrow.flexion[f][0], closed.flexion[f][0], "the proximal joints stay");
        assert!((closed.flexion[f][1] - narrow.flexion[f][1] - Opening::NARROW_OPEN_RAD).abs() < 1e-12);
        let moved = from[f].translation.vector - at[f].translation.vector;
        let back = -moved.dot(&(at[f].rotation * nalgebra::Vector3::z()));
        assert!((0.015..0.03).contains(&back) && back > 0.95 * moved.norm(), "finger {f}: {back} m back of {} m", moved.norm());
    }
    assert_eq!(sdh.opened(&closed, 0.1, Opening::Narrow).flexion[0][1], closed.flexion[0][1] - 0.1, "a smaller open_rad is kept");
}
