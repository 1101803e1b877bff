//! The KR5 IK on realistic grasp poses above a table in front of the robot (table top z = 0,
//! objects at x ∈ [0.35, 0.65]): top-down and side approaches must all converge.

use affgrasp_robot::{ArmIkOptions, ArmIkOutcome, Kr5Arm, Sdh};
use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// Palm at `position` with its z (the approach e) along `approach`, rolled by `roll` about it.
fn palm_target(position: Vector3<f64>, approach: Vector3<f64>, roll: f64) -> Isometry3<f64> {
    let align = Rotation3::rotation_between(&Vector3::z(), &approach)
        .unwrap_or_else(|| Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
    let rotation = UnitQuaternion::from_rotation_matrix(&align) * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), roll);
    Isometry3::from_parts(Translation3::from(position), rotation)
}

fn assert_reached(arm: &Kr5Arm, target: &Isometry3<f64>, what: &str) {
    match arm.solve_ik(target, &ArmIkOptions::default()).unwrap() {
        ArmIkOutcome::Reached { joints, .. } => {
            let palm = arm.palm_pose(&joints).expect("IK joints within limits");
            assert!((palm.translation.vector - target.translation.vector).norm() < 1e-4, "{what}");
            // Regression: the IK read a palm turned 180° from the target as zero orientation
            // error (rotation-matrix axis at π), so top-down targets "converged" upside down.
            assert!(palm.rotation.angle_to(&target.rotation) < 1e-3, "{what}");
        }
        ArmIkOutcome::Unreachable { position_error, orientation_error, .. } => {
            panic!("{what}: unreachable (position error {position_error} m, orientation error {orientation_error} rad)")
        }
    }
}

#[test]
fn ik_reaches_top_down_grasps_above_the_table() {
    let arm = Kr5Arm::new().unwrap();
    for x in [0.35, 0.5, 0.65] {
        for y in [-0.2, 0.0, 0.2] {
            for roll in [0.0, 1.0, 2.0, -1.5] {
                // Palm 0.25 m above the table: fingertips near the top of a small object.
                let target = palm_target(Vector3::new(x, y, 0.25), -Vector3::z(), roll);
                assert!((Sdh::approach_axis(&target).into_inner() + Vector3::z()).norm() < 1e-9);
                assert_reached(&arm, &target, &format!("top-down at ({x}, {y}), roll {roll}"));
            }
        }
    }
}

#[test]
fn ik_reaches_side_grasps_from_the_robot_side() {
    let arm = Kr5Arm::new().unwrap();
    // Objects at the region's far edge: nearer ones are out of reach (next test).
    for x in [0.65] {
        for y in [-0.2, 0.0, 0.2] {
            for roll in [0.0, std::f64::consts::FRAC_PI_2] {
                // Approaching along +x (away from the robot), palm 0.2 m before the object's
                // axis and 0.15 m above the table.
                let target = palm_target(Vector3::new(x - 0.2, y, 0.15), Vector3::x(), roll);
                assert_reached(&arm, &target, &format!("side at ({x}, {y}), roll {roll}"));
            }
        }
    }
}

#[test]
fn side_grasps_toward_the_robot_near_its_base_are_beyond_the_joint_limits() {
    // These were once put down to the damped least squares not converging with the wrist centre
    // near A2. The closed form enumerates every configuration: each breaks a limit (A1 ±170°
    // for the wrist centre behind A1, A5 ±120° or A2/A3 for the others).
    let arm = Kr5Arm::new().unwrap();
    for x in [0.35, 0.5] {
        let target = palm_target(Vector3::new(x - 0.2, 0.0, 0.15), Vector3::x(), 0.0);
        assert!(arm.ik_solutions(&target, &ArmIkOptions::default()).unwrap().is_empty(), "x = {x}");
        assert!(arm.solve_ik(&target, &ArmIkOptions::default()).unwrap().joints().is_none(), "x = {x}");
    }
}

#[test]
fn ik_solutions_are_distinct_within_limits_and_reach_the_target() {
    let arm = Kr5Arm::new().unwrap();
    let limits = arm.arm_limits();
    let target = palm_target(Vector3::new(0.5, 0.1, 0.25), -Vector3::z(), 0.7);
    let solutions: Vec<[f64; 6]> = arm.ik_solutions(&target, &ArmIkOptions::default()).unwrap().iter().map(|s| s.joints).collect();
    // A top-down grasp in front of the robot: elbow up and down, wrist flipped or not, and with
    // A1 turned away (reaching over the back) if the limits allow it.
    assert!((4..=8).contains(&solutions.len()), "{} solutions", solutions.len());
    for (k, q) in solutions.iter().enumerate() {
        for i in 0..6 {
            assert!(q[i] >= limits[i].0 && q[i] <= limits[i].1, "solution {k}, A{}", i + 1);
        }
        let palm = arm.palm_pose(q).unwrap();
        assert!((palm.translation.vector - target.translation.vector).norm() < 1e-5);
        assert!(palm.rotation.angle_to(&target.rotation) < 1e-4);
        for other in &solutions[..k] {
            assert!(q.iter().zip(other).any(|(a, b)| (a - b).abs() > 1e-3), "solution {k} repeats one");
        }
    }
    assert!(arm.ik_solutions(&Isometry3::translation(2.0, 0.0, 0.5), &ArmIkOptions::default()).unwrap().is_empty());
}
