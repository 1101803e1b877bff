//! Fingertip IK: round trips from forward kinematics, impossible contacts, determinism.

use affgrasp_robot::collision::SDH_ALLOWED_PAIRS;
use affgrasp_robot::fingertip_ik::targets_from_hand;
use affgrasp_robot::{CollisionModel, ContactTarget, FingertipIkOptions, HandJoints, RobotError, Sdh};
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
    const TRIALS: usize = 1000;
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
    assert!(failures * 1000 <= 5 * TRIALS, "{failures}/{TRIALS} fits above 1e-5 m (at most 0.5 % allowed)");
}

/// Residual R (module documentation of `fingertip_ik`) of the hand at `palm_pose`, `joints`.
fn residual_of(sdh: &Sdh, palm_pose: &Isometry3<f64>, joints: &HandJoints, targets: &[ContactTarget; 3], weight: f64) -> f64 {
    let made = targets_from_hand(sdh, palm_pose, joints);
    let sum: f64 = made
        .iter()
        .zip(targets)
        .map(|(m, t)| {
            (m.position - t.position).norm_squared() + weight * weight * (t.normal.into_inner() - m.normal.into_inner()).norm_squared()
        })
        .sum();
    (sum / 3.0).sqrt()
}

/// Contact sets the first fit (palm frame from the contact triangle, then multi-start
/// Levenberg–Marquardt) ended in a local minimum on, its start 60–180° off the true palm
/// orientation: palm rotation (axis × angle) at (0.5, 0, 0.1) and joints.
#[test]
fn regression_palm_orientation_start_far_off_no_longer_traps_the_fit() {
    let cases: [([f64; 3], [f64; 7]); 3] = [
        (
            [0.36106559169397096, 1.8336160529083987, 1.1105609736357998],
            [
                1.569617831736448,
                -0.08527306649181993,
                0.5355602317766794,
                -0.08538289256633863,
                0.9219560255413322,
                0.3470115242541713,
                -0.20091537528372844,
            ],
        ),
        (
            [-0.64241140746983, -1.145459689005452, -1.6382498540015904],
            [
                1.5000567007041685,
                0.2521505285559628,
                0.017048768570018746,
                0.0745166958973254,
                -0.15031187042827915,
                0.28696510931277924,
                1.1578592195485462,
            ],
        ),
        (
            [-0.5067120986585341, -2.5278268463038205, -1.6073122678546377],
            [
                1.1549556062246726,
                -0.18764221469755432,
                -0.11024963232535617,
                1.0036977910388132,
                -0.1265243632224639,
                0.167085205035921,
                -0.011039326315585185,
            ],
        ),
    ];
    let sdh = Sdh::new().unwrap();
    for (axis_angle, joints) in cases {
        let pose = Isometry3::new(Vector3::new(0.5, 0.0, 0.1), Vector3::from(axis_angle));
        let targets = targets_from_hand(&sdh, &pose, &HandJoints::from_array(joints));
        let fit = sdh.fit_fingertips(&targets, &FingertipIkOptions::default()).unwrap();
        assert!(fit.residual < 1e-9, "residual {:e} for joints {joints:?}", fit.residual);
    }
}

/// At a small swivel the finger planes are nearly parallel to the thumb's, so the planes barely
/// fix the palm axis; a start 13° off it left Levenberg–Marquardt crawling along a valley and
/// stopping at R ≈ 2.7e-5 m after its 40 iterations.
#[test]
fn regression_small_swivel_palm_axis_is_searched_not_crawled_to() {
    let sdh = Sdh::new().unwrap();
    let pose = Isometry3::new(Vector3::new(0.5, 0.0, 0.1), Vector3::new(-2.8805637321502786, 0.5115970691090064, 0.5524673608429518));
    let joints = [
        0.04983429075170082,
        0.18581029598988147,
        0.7280815879255682,
        0.18972066984810848,
        -0.23732402452999596,
        0.01975234620142724,
        -0.05077351127537838,
    ];
    let targets = targets_from_hand(&sdh, &pose, &HandJoints::from_array(joints));
    let fit = sdh.fit_fingertips(&targets, &FingertipIkOptions::default()).unwrap();
    assert!(fit.residual < 1e-7, "residual {:e}", fit.residual);
}

/// Fingers 1 and 2 flexed alike make contacts mirror-symmetric about the thumb plane, where the
/// coplanarity equation has a double root and finger 2's plane is not fixed by the targets.
#[test]
fn mirror_symmetric_contacts_round_trip() {
    let sdh = Sdh::new().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let mut failures = 0;
    const TRIALS: usize = 200;
    for _ in 0..TRIALS {
        let (pose, mut joints) = random_grasp(&mut rng);
        joints.flexion[1] = joints.flexion[0];
        let targets = targets_from_hand(&sdh, &pose, &joints);
        let fit = sdh.fit_fingertips(&targets, &FingertipIkOptions::default()).unwrap();
        if fit.residual > 1e-5 {
            failures += 1;
        }
    }
    println!("mirror-symmetric round trip: {failures}/{TRIALS} above 1e-5 m");
    assert!(failures * 1000 <= 5 * TRIALS, "{failures}/{TRIALS} fits above 1e-5 m");
}

/// Contacts sampled on a real surface are never exactly reachable: perturbed FK contacts. The
/// pose that made them is a feasible point, so the fit should do at least as well.
#[test]
fn perturbed_contacts_fit_at_least_as_well_as_the_pose_that_made_them() {
    let sdh = Sdh::new().unwrap();
    let options = FingertipIkOptions::default();
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let mut worse = 0;
    const TRIALS: usize = 200;
    for _ in 0..TRIALS {
        let (pose, joints) = random_grasp(&mut rng);
        let mut noise =
            |scale: f64| Vector3::new(rng.random_range(-scale..scale), rng.random_range(-scale..scale), rng.random_range(-scale..scale));
        let targets = targets_from_hand(&sdh, &pose, &joints).map(|t| ContactTarget {
            position: t.position + noise(0.003),
            normal: Unit::new_normalize(t.normal.into_inner() + noise(0.08)),
        });
        let fit = sdh.fit_fingertips(&targets, &options).unwrap();
        let maker = residual_of(&sdh, &pose, &joints, &targets, options.normal_weight);
        assert!((residual_of(&sdh, &fit.palm_pose, &fit.joints, &targets, options.normal_weight) - fit.residual).abs() < 1e-12);
        if fit.residual > maker + 1e-9 {
            worse += 1;
        }
    }
    println!("perturbed: {worse}/{TRIALS} fits worse than the pose that made the contacts");
    assert!(worse * 100 <= 2 * TRIALS, "{worse}/{TRIALS} fits worse than the generating pose");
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

/// The planner's default limit on the residual R of a feasible grasp (metres).
const PLANNER_MAX_RESIDUAL: f64 = 0.005;

/// Whether the hand at `joints` keeps its links out of one another.
fn clear_of_itself(sdh: &Sdh, collision: &CollisionModel, joints: &HandJoints) -> bool {
    let poses = sdh.link_poses(&Isometry3::identity(), joints).unwrap();
    collision.self_collision(&poses).unwrap().is_none_or(|p| p.distance >= 0.0)
}

/// The same three contacts are often fitted by several hand shapes; on the knife's and the
/// screwdriver's blades lying on the table the best-fitting one put one finger's distal link
/// through another's (10–26 mm deep, issue #17) while another fitted nearly as well without.
/// Contacts made by a hand clear of itself, moved by up to 4 mm and 0.2 in their normals as a
/// real surface's are, must then be fitted by a hand clear of itself in a good share of cases
/// (the starts the fit refines do not always hold such a shape), and where
/// the plain fit is clear (or none is found), the check must change nothing.
#[test]
fn contacts_made_by_a_hand_clear_of_itself_are_fitted_by_one_when_asked() {
    let sdh = Sdh::new().unwrap();
    let collision = CollisionModel::new(sdh.model(), &SDH_ALLOWED_PAIRS);
    let options = FingertipIkOptions::default();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (mut trials, mut through_itself, mut rescued, mut usable) = (0, 0, 0, 0);
    while trials < 300 {
        let (pose, joints) = random_grasp(&mut rng);
        if !clear_of_itself(&sdh, &collision, &joints) {
            continue;
        }
        trials += 1;
        let targets = targets_from_hand(&sdh, &pose, &joints).map(|t| ContactTarget {
            position: t.position + Vector3::from_fn(|_, _| rng.random_range(-0.004..0.004)),
            normal: Unit::new_normalize(t.normal.into_inner() + Vector3::from_fn(|_, _| rng.random_range(-0.2..0.2))),
        });
        let plain = sdh.fit_fingertips(&targets, &options).unwrap();
        let checked =
            sdh.fit_fingertips_accepting(&targets, &options, &mut |fit| Ok(clear_of_itself(&sdh, &collision, &fit.joints))).unwrap();
        assert_eq!(checked.accepted, clear_of_itself(&sdh, &collision, &checked.fit.joints));
        if clear_of_itself(&sdh, &collision, &plain.joints) {
            assert!(checked.accepted && checked.fit.joints == plain.joints && checked.fit.palm_pose == plain.palm_pose);
            continue;
        }
        through_itself += 1;
        if checked.accepted {
            rescued += 1;
            if checked.fit.residual <= PLANNER_MAX_RESIDUAL {
                usable += 1;
            }
        } else {
            assert!(checked.fit.residual <= plain.residual + 1e-12, "none taken: the best fit of all the starts refined");
        }
    }
    println!("{through_itself}/{trials} best fits through themselves; {rescued} fitted clear instead, {usable} of them within 5 mm");
    assert!(through_itself >= 60, "the case this pins must occur ({through_itself}/{trials})");
    // Measured: 121 of 300 through themselves, 24 fitted clear, 21 of them within 5 mm.
    assert!(6 * rescued >= through_itself, "{rescued} of {through_itself} fitted clear of itself (at least a sixth)");
    assert!(8 * usable >= through_itself, "{usable} of {through_itself} fitted clear within the planner's 5 mm (at least an eighth)");
}
