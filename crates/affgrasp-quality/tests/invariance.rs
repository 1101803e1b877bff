//! Properties ε must have whatever the grasp.

mod common;

use affgrasp_quality::{ferrari_canny, QualityParams};
use nalgebra::Vector3;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Moving the grasp and the centre of mass together changes nothing.
    #[test]
    fn translation_invariant(seed in 0u64..1000, shift in prop::array::uniform3(-1.0f64..1.0)) {
        let (contacts, params) = common::random_grasps(seed, 1).pop().unwrap();
        let shift = Vector3::from(shift);
        let moved: Vec<_> = contacts.iter().map(|c| { let mut c = *c; c.position += shift; c }).collect();
        let a = ferrari_canny(&contacts, &params).unwrap();
        let b = ferrari_canny(&moved, &QualityParams { center: params.center + shift, ..params }).unwrap();
        prop_assert!((a - b).abs() < 1e-9, "{} vs {}", a, b);
    }

    /// Scaling the object by λ with torque scale 1/λ changes nothing.
    #[test]
    fn scale_invariant_with_inverse_torque_scale(seed in 0u64..1000, scale in 0.1f64..10.0) {
        let (contacts, params) = common::random_grasps(seed, 1).pop().unwrap();
        let scaled: Vec<_> = contacts.iter().map(|c| { let mut c = *c; c.position.coords *= scale; c }).collect();
        let p = QualityParams { center: params.center * scale, torque_scale: params.torque_scale / scale, ..params };
        let a = ferrari_canny(&contacts, &params).unwrap();
        let b = ferrari_canny(&scaled, &p).unwrap();
        prop_assert!((a - b).abs() < 1e-8, "{} vs {}", a, b);
    }

    /// The order of the contacts is irrelevant.
    #[test]
    fn contact_order_invariant(seed in 0u64..1000) {
        let (mut contacts, params) = common::random_grasps(seed, 1).pop().unwrap();
        let a = ferrari_canny(&contacts, &params).unwrap();
        contacts.reverse();
        let b = ferrari_canny(&contacts, &params).unwrap();
        prop_assert!((a - b).abs() < 1e-9, "{} vs {}", a, b);
    }

    /// More friction never makes a grasp worse (the cones only widen).
    #[test]
    fn monotone_in_friction(seed in 0u64..1000) {
        let (contacts, params) = common::random_grasps(seed, 1).pop().unwrap();
        let a = ferrari_canny(&contacts, &params).unwrap();
        let b = ferrari_canny(&contacts, &QualityParams { friction: params.friction * 1.5, ..params }).unwrap();
        prop_assert!(b >= a - 1e-9, "{} then {}", a, b);
    }
}

#[test]
fn same_answer_on_every_thread() {
    let grasps = common::random_grasps(77, 20);
    let here: Vec<f64> = grasps.iter().map(|(c, p)| ferrari_canny(c, p).unwrap()).collect();
    let there: Vec<f64> = std::thread::scope(|s| {
        let handles: Vec<_> = grasps.iter().map(|(c, p)| s.spawn(move || ferrari_canny(c, p).unwrap())).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(here, there);
}
