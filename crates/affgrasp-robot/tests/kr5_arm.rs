//! KR5 forward kinematics against the reference anchors, and FK → IK round trips.

use affgrasp_robot::{ArmIkOptions, ArmIkOutcome, HandJoints, Kr5Arm, Sdh};
use nalgebra::{Isometry3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[test]
fn flange_at_zero_is_at_the_reference_point_facing_x() {
    let arm = Kr5Arm::new().unwrap();
    let flange = arm.flange_pose(&[0.0; 6]).unwrap();
    assert!((flange.translation.vector - Vector3::new(0.56, 0.0, 0.79)).norm() < 1e-12);
    assert!((flange.rotation * Vector3::z() - Vector3::x()).norm() < 1e-9, "flange faces +x");
    let palm = arm.palm_pose(&[0.0; 6]).unwrap();
    assert!((palm.translation.vector - Vector3::new(0.64, 0.0, 0.79)).norm() < 1e-9, "SDH 0.08 m beyond the flange");
    assert!((Sdh::approach_axis(&palm).into_inner() - Vector3::x()).norm() < 1e-9);
}

#[test]
fn joint_anchors_at_zero_match_the_reference_table() {
    let arm = Kr5Arm::new().unwrap();
    let poses = arm.link_poses(&[0.0; 6], &HandJoints::default()).unwrap();
    let anchors =
        [(0.0, 0.0, 0.0), (0.075, 0.0, 0.335), (0.075, 0.0, 0.700), (0.293, 0.0, 0.790), (0.480, 0.0, 0.790), (0.560, 0.0, 0.790)];
    for (i, a) in anchors.iter().enumerate() {
        let link = arm.model().link_index(&format!("kr5_link_{}", i + 1)).unwrap();
        assert!((poses[link].translation.vector - Vector3::new(a.0, a.1, a.2)).norm() < 1e-12, "A{}", i + 1);
    }
}

#[test]
fn a1_turns_clockwise_seen_from_above() {
    // Axis (0, 0, −1): a positive A1 swings the arm from +x toward −y.
    let arm = Kr5Arm::new().unwrap();
    let flange = arm.flange_pose(&[std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0, 0.0, 0.0]).unwrap();
    assert!((flange.translation.vector - Vector3::new(0.0, -0.56, 0.79)).norm() < 1e-9);
}

#[test]
fn ik_round_trips_random_reachable_configurations() {
    let arm = Kr5Arm::new().unwrap();
    let limits = arm.arm_limits();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let options = ArmIkOptions::default();
    let mut failures = 0;
    const TRIALS: usize = 60;
    for _ in 0..TRIALS {
        let q: [f64; 6] = std::array::from_fn(|i| rng.random_range(limits[i].0..limits[i].1));
        let target = arm.palm_pose(&q).unwrap();
        match arm.solve_ik(&target, &options).unwrap() {
            ArmIkOutcome::Reached { joints, .. } => {
                let reached = arm.palm_pose(&joints).expect("IK joints within limits");
                assert!((reached.translation.vector - target.translation.vector).norm() < 1e-4);
                assert!(reached.rotation.angle_to(&target.rotation) < 1e-3);
            }
            ArmIkOutcome::Unreachable { position_error, orientation_error, .. } => {
                println!("unreached: {position_error:.2e} m, {orientation_error:.2e} rad for q = {q:?}");
                failures += 1;
            }
        }
    }
    assert_eq!(failures, 0);
}

#[test]
fn a_target_two_metres_away_is_unreachable() {
    let arm = Kr5Arm::new().unwrap();
    let target = Isometry3::translation(2.0, 0.0, 0.5);
    let outcome = arm.solve_ik(&target, &ArmIkOptions { restarts: 4, ..Default::default() }).unwrap();
    match outcome {
        ArmIkOutcome::Unreachable { position_error, .. } => assert!(position_error > 0.5),
        ArmIkOutcome::Reached { .. } => panic!("2 m is beyond the KR5's reach"),
    }
}

#[test]
fn ik_is_deterministic() {
    let arm = Kr5Arm::new().unwrap();
    let target = arm.palm_pose(&[0.3, -0.4, 0.5, 0.2, -0.8, 1.0]).unwrap();
    let a = arm.solve_ik(&target, &ArmIkOptions::default()).unwrap();
    let b = arm.solve_ik(&target, &ArmIkOptions::default()).unwrap();
    assert_eq!(a, b);
}

/// The bundled URDF carries KUKA's specified axis speeds (375, 300, 375, 410, 410, 660 °/s),
/// which the motion's timing reads.
#[test]
fn speed_limits_are_the_kr5_specification() {
    let arm = Kr5Arm::new().unwrap();
    let spec = [375.0_f64, 300.0, 375.0, 410.0, 410.0, 660.0];
    for (got, deg) in arm.speed_limits().iter().zip(spec) {
        assert!((got - deg.to_radians()).abs() < 1e-5, "{got} vs {deg}°/s");
    }
}
