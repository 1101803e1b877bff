//! The contact set O_t (Eq. 2) and its size checks.

use affgrasp_constraints::{allowed_points, contact_set, ConstraintError, ContactSetLimits};
use affgrasp_core::{ObjectClass as C, Task as T};
use nalgebra::Point3;

/// 21 points along x from −0.1 to 0.1 m; A_t holds for x > 0.
fn line() -> (Vec<Point3<f64>>, Vec<bool>) {
    let points: Vec<Point3<f64>> = (0..21).map(|i| Point3::new(-0.1 + 0.01 * i as f64, 0.0, 0.0)).collect();
    let affords = points.iter().map(|p| p.x > 1e-9).collect();
    (points, affords)
}

#[test]
fn neutral_preference_allows_every_point() {
    let (points, affords) = line();
    let o = contact_set(T::Poke, C::Pen, &affords, &points, &ContactSetLimits::SDH).unwrap();
    assert_eq!(o.indices, (0..21).collect::<Vec<_>>());
    assert!((o.extent - 0.2).abs() < 1e-12);
}

#[test]
fn negative_preference_keeps_only_points_that_do_not_afford() {
    let (points, affords) = line();
    let o = contact_set(T::Poke, C::Screwdriver, &affords, &points, &ContactSetLimits::SDH).unwrap();
    assert_eq!(o.indices, (0..=10).collect::<Vec<_>>());
    assert!((o.extent - 0.1).abs() < 1e-12);
    assert_eq!(allowed_points(T::Pound, C::Hammer, &[true, false, true]).unwrap(), vec![1]);
}

#[test]
fn an_object_that_affords_everywhere_leaves_nothing_to_hold() {
    let (points, _) = line();
    let all = vec![true; points.len()];
    let err = contact_set(T::Cut, C::Knife, &all, &points, &ContactSetLimits::SDH).unwrap_err();
    assert_eq!(err, ConstraintError::EmptyContactSet { class: C::Knife, task: T::Cut });
}

#[test]
fn too_few_points() {
    let (points, mut affords) = line();
    affords.iter_mut().enumerate().for_each(|(i, a)| *a = i >= 2);
    let err = contact_set(T::Cut, C::Knife, &affords, &points, &ContactSetLimits::SDH).unwrap_err();
    assert_eq!(err, ConstraintError::TooFewContactPoints { found: 2, min: 3 });
}

#[test]
fn too_small_a_region() {
    // five allowed points 1 mm apart (4 mm in all), the rest of the line affords the task
    let (points, mut affords) = line();
    let mut all_points: Vec<Point3<f64>> = (0..5).map(|i| Point3::new(-0.1 + 0.001 * i as f64, 0.0, 0.0)).collect();
    all_points.extend_from_slice(&points[5..]);
    affords.iter_mut().enumerate().for_each(|(i, a)| *a = i >= 5);
    let err = contact_set(T::Support, C::Spoon, &affords, &all_points, &ContactSetLimits::SDH).unwrap_err();
    match err {
        ConstraintError::ContactSetTooSmall { extent, min } => {
            assert!((extent - 0.004).abs() < 1e-12);
            assert_eq!(min, 0.01);
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn bad_input_is_an_error() {
    let (mut points, affords) = line();
    let limits = ContactSetLimits::SDH;
    assert_eq!(
        contact_set(T::Poke, C::Pen, &affords[1..], &points, &limits),
        Err(ConstraintError::LengthMismatch { affords: 20, points: 21 })
    );
    assert_eq!(
        contact_set(T::Pour, C::Pen, &affords, &points, &limits),
        Err(ConstraintError::UndefinedPair { class: C::Pen, task: T::Pour })
    );
    let zero = ContactSetLimits { min_points: 0, ..limits };
    assert!(matches!(contact_set(T::Poke, C::Pen, &affords, &points, &zero), Err(ConstraintError::InvalidLimits(_))));
    points[3].y = f64::NAN;
    assert_eq!(contact_set(T::Poke, C::Pen, &affords, &points, &limits), Err(ConstraintError::NonFinitePoint { index: 3 }));
}
