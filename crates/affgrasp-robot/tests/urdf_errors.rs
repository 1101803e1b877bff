//! Every way a URDF can be broken gives its own typed error.

use affgrasp_robot::{KinematicModel, RobotError};

fn load(body: &str) -> Result<KinematicModel, RobotError> {
    KinematicModel::from_urdf_str(&format!(r#"<robot name="bad">{body}</robot>"#), "test")
}

const REVOLUTE: &str = r#"<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="0" velocity="1"/>"#;

fn joint(name: &str, parent: &str, child: &str) -> String {
    format!(r#"<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>{REVOLUTE}</joint>"#)
}

#[test]
fn missing_link_is_named() {
    let err = load(&format!(r#"<link name="a"/>{}"#, joint("j", "a", "ghost"))).unwrap_err();
    assert!(matches!(err, RobotError::MissingLink { ref link, role: "child", .. } if link == "ghost"), "{err}");
}

#[test]
fn joint_cycle_is_detected() {
    let body = format!(r#"<link name="a"/><link name="b"/>{}{}"#, joint("ab", "a", "b"), joint("ba", "b", "a"));
    assert!(matches!(load(&body).unwrap_err(), RobotError::JointCycle { .. }));
}

#[test]
fn cycle_detached_from_the_root_is_detected() {
    let body = format!(r#"<link name="root"/><link name="a"/><link name="b"/>{}{}"#, joint("ab", "a", "b"), joint("ba", "b", "a"));
    assert!(matches!(load(&body).unwrap_err(), RobotError::JointCycle { .. }));
}

#[test]
fn unknown_mimic_target_is_named() {
    let body = format!(
        r#"<link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/>{REVOLUTE}<mimic joint="nobody"/></joint>"#
    );
    let err = load(&body).unwrap_err();
    assert!(matches!(err, RobotError::BadMimicTarget { ref target, reason: "does not exist", .. } if target == "nobody"), "{err}");
}

#[test]
fn reversed_limits_are_rejected() {
    let body = r#"<link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="1" upper="-1" effort="0" velocity="1"/></joint>"#;
    assert!(matches!(load(body).unwrap_err(), RobotError::BadLimits { lower, upper, .. } if lower == 1.0 && upper == -1.0));
}

#[test]
fn unparsable_text_is_a_parse_error() {
    let err = KinematicModel::from_urdf_str("<robot name='x'><link name=", "broken.urdf").unwrap_err();
    assert!(matches!(err, RobotError::Parse { ref origin, .. } if origin == "broken.urdf"), "{err}");
}

#[test]
fn missing_file_is_an_io_error_with_the_path() {
    let err = KinematicModel::from_urdf_file("/nonexistent/robot.urdf").unwrap_err();
    assert!(matches!(err, RobotError::Io { ref path, .. } if path.ends_with("robot.urdf")), "{err}");
}

#[test]
fn two_parents_are_rejected() {
    let body = format!(r#"<link name="a"/><link name="b"/><link name="c"/>{}{}"#, joint("ac", "a", "c"), joint("bc", "b", "c"));
    assert!(matches!(load(&body).unwrap_err(), RobotError::MultipleParents { .. }));
}

#[test]
fn disconnected_trees_are_rejected() {
    assert!(matches!(load(r#"<link name="a"/><link name="b"/>"#).unwrap_err(), RobotError::MultipleRoots { .. }));
}

#[test]
fn duplicate_link_names_are_rejected() {
    assert!(matches!(load(r#"<link name="a"/><link name="a"/>"#).unwrap_err(), RobotError::DuplicateName { what: "link", .. }));
}

#[test]
fn zero_axis_is_rejected() {
    let body = r#"<link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/><limit lower="-1" upper="1" effort="0" velocity="1"/></joint>"#;
    assert!(matches!(load(body).unwrap_err(), RobotError::BadAxis { .. }));
}

#[test]
fn floating_joints_are_unsupported() {
    let body = r#"<link name="a"/><link name="b"/><joint name="j" type="floating"><parent link="a"/><child link="b"/></joint>"#;
    assert!(matches!(load(body).unwrap_err(), RobotError::UnsupportedJointType { .. }));
}

#[test]
fn mesh_collision_geometry_is_unsupported() {
    let body = r#"<link name="a"><collision><geometry><mesh filename="x.stl"/></geometry></collision></link>"#;
    assert!(matches!(load(body).unwrap_err(), RobotError::UnsupportedGeometry { .. }));
}

#[test]
fn mimic_joint_follows_its_target_with_multiplier_and_offset() {
    let body = format!(
        r#"<link name="a"/><link name="b"/><link name="c"/>{}<joint name="m" type="revolute"><parent link="a"/><child link="c"/>{REVOLUTE}<mimic joint="ab" multiplier="-0.5" offset="0.1"/></joint>"#,
        joint("ab", "a", "b")
    );
    let model = load(&body).unwrap();
    assert_eq!(model.dof_count(), 1);
    let values = model.joint_values(&[0.4]).unwrap();
    assert!((values[model.joint_index("m").unwrap()] - (-0.5 * 0.4 + 0.1)).abs() < 1e-15);
}

#[test]
fn wrong_length_joint_vector_is_rejected() {
    let model = load(&format!(r#"<link name="a"/><link name="b"/>{}"#, joint("j", "a", "b"))).unwrap();
    assert!(matches!(model.link_poses(&[0.0, 0.0]).unwrap_err(), RobotError::DofMismatch { expected: 1, got: 2, .. }));
}
