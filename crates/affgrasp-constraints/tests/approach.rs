//! Nominal approach directions, their rotation by the orientation bin, and the cone D.

use affgrasp_constraints::{afforded_tasks, nominal_approach, ApproachConstraint, ConstraintError};
use affgrasp_core::{ObjectClass as C, OrientationBin, Task as T};
use nalgebra::Vector3;

fn bin(b: u32) -> OrientationBin {
    OrientationBin::new(b).unwrap()
}

#[test]
fn every_defined_pair_has_a_unit_nominal_direction() {
    for class in C::ALL {
        for task in afforded_tasks(class) {
            let a = nominal_approach(class, task).unwrap();
            assert!((a.norm() - 1.0).abs() < 1e-15, "{class} {task}");
        }
    }
}

/// The paper's Fig. 5 examples, read in our nominal frames.
#[test]
fn paper_examples() {
    assert_eq!(nominal_approach(C::Mug, T::Pour).unwrap().into_inner(), Vector3::x());
    assert_eq!(nominal_approach(C::Screwdriver, T::Poke).unwrap().into_inner(), -Vector3::y());
    assert_eq!(nominal_approach(C::Spoon, T::Support).unwrap().into_inner(), -Vector3::y());
    assert_eq!(nominal_approach(C::Pan, T::Support).unwrap().into_inner(), -Vector3::z());
    assert_eq!(nominal_approach(C::Knife, T::Cut).unwrap().into_inner(), -Vector3::z());
}

#[test]
fn orientation_bin_rotates_about_z() {
    // mug for pour: +x rotated by 90° (bin 9) is +y, by 180° (bin 18) is −x, by 30° (bin 3)
    let a = ApproachConstraint::new(C::Mug, T::Pour, bin(9), 30.0).unwrap();
    assert!((a.direction.into_inner() - Vector3::y()).norm() < 1e-12);
    let a = ApproachConstraint::new(C::Mug, T::Pour, bin(18), 30.0).unwrap();
    assert!((a.direction.into_inner() + Vector3::x()).norm() < 1e-12);
    let a = ApproachConstraint::new(C::Mug, T::Pour, bin(3), 30.0).unwrap();
    let expected = Vector3::new(30f64.to_radians().cos(), 30f64.to_radians().sin(), 0.0);
    assert!((a.direction.into_inner() - expected).norm() < 1e-12);
    // vertical directions do not move
    let a = ApproachConstraint::new(C::Pan, T::Support, bin(27), 30.0).unwrap();
    assert!((a.direction.into_inner() + Vector3::z()).norm() < 1e-12);
    // the screwdriver's −y at bin 9 (90°) becomes +x
    let a = ApproachConstraint::new(C::Screwdriver, T::Poke, bin(9), 30.0).unwrap();
    assert!((a.direction.into_inner() - Vector3::x()).norm() < 1e-12);
}

#[test]
fn membership_of_d() {
    let d = ApproachConstraint::new(C::Hammer, T::Pound, bin(0), 30.0).unwrap();
    assert_eq!(d.angle_error_deg(&-Vector3::z()).unwrap(), 0.0);
    let tilt = |deg: f64| Vector3::new(deg.to_radians().sin(), 0.0, -deg.to_radians().cos());
    assert!((d.angle_error_deg(&tilt(29.0)).unwrap() - 29.0).abs() < 1e-9);
    assert!(d.contains(&tilt(29.9)).unwrap());
    assert!(!d.contains(&tilt(30.1)).unwrap());
    assert!((d.angle_error_deg(&Vector3::z()).unwrap() - 180.0).abs() < 1e-12);
    // length does not matter
    assert!(d.contains(&(tilt(10.0) * 7.0)).unwrap());
    let wide = ApproachConstraint::from_direction(Vector3::x(), 180.0).unwrap();
    assert!(wide.contains(&-Vector3::x()).unwrap());
}

#[test]
fn bad_tolerances_and_directions() {
    for t in [0.0, -5.0, 180.5, f64::NAN] {
        assert!(matches!(ApproachConstraint::new(C::Mug, T::Pour, bin(0), t), Err(ConstraintError::InvalidTolerance(_))));
    }
    let d = ApproachConstraint::new(C::Mug, T::Pour, bin(0), ApproachConstraint::DEFAULT_TOLERANCE_DEG).unwrap();
    assert_eq!(d.contains(&Vector3::zeros()), Err(ConstraintError::InvalidDirection));
    assert_eq!(d.angle_error_deg(&Vector3::new(f64::NAN, 0.0, 0.0)), Err(ConstraintError::InvalidDirection));
    assert_eq!(ApproachConstraint::new(C::Mug, T::Cut, bin(0), 30.0), Err(ConstraintError::UndefinedPair { class: C::Mug, task: T::Cut }));
}
