//! Fingertip IK: round trips from forward kinematics, impossible contacts, determinism.

use affgrasp_robot::fingertip_ik::targets_from_hand;
use affgrasp_robot::{ContactTarget, FingertipIkOptions, HandJoints, RobotError, Sdh};
use nalgebra::{Isometry3, Point3, Unit, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI};

/// A random grasp-like hand configuration: any swivel, flexions that close the hand (a slightly
/// opened or strongly closed finger), and a random palm pose.
fn random_grasp(rng: &mut ChaCha8Rng) -> (Isometry3<f64>, HandJoints) {
    let mut a = [0.0; 7];
    a[0] = rng.random_range(0.0..FRAC_PI_2);
    for v in &mut a[1..] {
        *v = rng.random_range(-0.3..1.2);
    }
    let axis = Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
    let pose = Isometry3::new(
        Vector3::new(rng.random_range(-0.5..0.5), rng.random_range(-0.5..0.5), rng.random_range(-0.5..0.5)),
        axis.normalize() * rng.random_range(0.0..PI),
    );
    (pose, HandJoints::from_array(a))
}

#[test]
fn round_trip_from_forward_kinematics_has_near_zero_residual() {
    let sdh = Sdh::new().unwrap();
    let options = FingertipIkOptions::default();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut worst: f64 = 0.0;
    let mut failures = 0;
    const TRIALS: usize = 300;
    for _ in 0..TRIALS {
        let (pose, joints) = random_grasp(&mut rng);
        let targets = targets_from_hand(&sdh, &pose, &joints);
        let fit = sdh.fit_fingertips(&targets, &options).unwrap();
        worst = worst.max(fit.residual);
        if fit.residual > 1e-5 {
            failures += 1;
        }
        // The reported fit is self-consistent: its own forward kinematics reproduce its residual.
        let again = targets_from_hand(&sdh, &fit.palm_pose, &fit.joints);
        let rms = (again.iter().zip(&targets).map(|(a, t)| (a.position - t.position).norm_squared()).sum::<f64>() / 3.0).sqrt();
        assert!((rms - fit.position_rms).abs() < 1e-9);
        assert!(sdh.contact_frames(&fit.joints).is_ok(), "fitted joints within limits");
    }
    println!("round trip: worst residual {worst:.3e} m, {failures}/{TRIALS} above 1e-5 m");
    // Known gap: the multi-start fit misses about 2% of these (see the crate README).
    assert!(failures * 100 <= 3 * TRIALS, "{failures}/{TRIALS} fits above 1e-5 m");
}

#[test]
fn contacts_a_metre_apart_are_unreachable() {
    let sdh = Sdh::new().unwrap();
    let up = Unit::new_normalize(Vector3::new(0.0, 0.0, 1.0));
    let targets = [
        ContactTarget { position: Point3::new(1.0, 0.0, 0.0), normal: up },
        ContactTarget { position: Point3::new(-0.5, 0.866, 0.0), normal: up },
        ContactTarget { position: Point3::new(-0.5, -0.866, 0.0), normal: up },
    ];
    let fit = sdh.fit_fingertips(&targets, &FingertipIkOptions::default()).unwrap();
    assert!(fit.residual > 0.3, "residual {}", fit.residual);
}

#[test]
fn identical_inputs_give_identical_fits() {
    let sdh = Sdh::new().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let (pose, joints) = random_grasp(&mut rng);
    let targets = targets_from_hand(&sdh, &pose, &joints);
    let a = sdh.fit_fingertips(&targets, &FingertipIkOptions::default()).unwrap();
    let b = sdh.fit_fingertips(&targets, &FingertipIkOptions::default()).unwrap();
    assert_eq!(a, b);
}

#[test]
fn non_finite_targets_are_rejected() {
    let sdh = Sdh::new().unwrap();
    let n = Unit::new_normalize(Vector3::new(1.0, 0.0, 0.0));
    let t = ContactTarget { position: Point3::new(f64::NAN, 0.0, 0.0), normal: n };
    let err = sdh.fit_fingertips(&[t, t, t], &FingertipIkOptions::default()).unwrap_err();
    assert!(matches!(err, RobotError::InvalidInput { name: "targets", .. }));
}
