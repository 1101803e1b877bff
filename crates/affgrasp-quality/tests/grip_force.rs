//! The exact-cone minimum grip force against closed-form answers.

use affgrasp_quality::{min_grip_force, Contact, GripForceParams};
use nalgebra::{Point3, Vector3};

/// Two fingers squeezing along x hold a 1 kg object against gravity along −z by friction
/// alone: each carries m·g/2 tangentially, so each needs f_n = m·g/(2μ).
#[test]
fn antipodal_pinch_needs_half_the_weight_over_mu() {
    let contacts = [Contact::new(Point3::new(0.03, 0.0, 0.0), Vector3::x()), Contact::new(Point3::new(-0.03, 0.0, 0.0), -Vector3::x())];
    for mu in [0.25, 0.5, 1.0] {
        let p = GripForceParams { friction: mu, ..GripForceParams::new(1.0, Point3::origin()) };
        let g = min_grip_force(&contacts, &p).unwrap().expect("the pinch holds");
        let expected = GripForceParams::STANDARD_GRAVITY / (2.0 * mu);
        assert!((g.max_normal_force - expected).abs() < 1e-6 * expected, "μ {mu}: {}", g.max_normal_force);
        let total: Vector3<f64> = g.contact_forces.iter().sum();
        assert!((total - Vector3::new(0.0, 0.0, GripForceParams::STANDARD_GRAVITY)).norm() < 1e-6);
    }
}

/// A finger pushing up from under the centre of mass carries the weight as a normal force.
#[test]
fn support_from_below_carries_the_weight() {
    let contacts = [Contact::new(Point3::new(0.0, 0.0, -0.05), -Vector3::z())];
    let p = GripForceParams::new(2.0, Point3::origin());
    let g = min_grip_force(&contacts, &p).unwrap().unwrap();
    assert!((g.max_normal_force - 2.0 * GripForceParams::STANDARD_GRAVITY).abs() < 1e-6);
    assert_eq!(g.normal_forces.len(), 1);
}

/// Pushing up from below cannot resist a sideways load: no feasible contact forces.
#[test]
fn sideways_load_on_a_single_support_is_infeasible() {
    let contacts = [Contact::new(Point3::new(0.0, 0.0, -0.05), -Vector3::z())];
    let p = GripForceParams { gravity: Vector3::new(-9.81, 0.0, 0.0), ..GripForceParams::new(1.0, Point3::origin()) };
    assert_eq!(min_grip_force(&contacts, &p).unwrap(), None);
}

/// Point contacts cannot resist torque about the line through them: a pinch whose line passes
/// beside the centre of mass cannot hold the weight.
#[test]
fn pinch_line_beside_the_centre_of_mass_is_infeasible() {
    let contacts = [Contact::new(Point3::new(0.03, 0.05, 0.0), Vector3::x()), Contact::new(Point3::new(-0.03, 0.05, 0.0), -Vector3::x())];
    let p = GripForceParams { friction: 1.0, ..GripForceParams::new(0.5, Point3::origin()) };
    assert_eq!(min_grip_force(&contacts, &p).unwrap(), None);
}

/// Four fingers on a box with the centre of mass off the middle: the forces balance both the
/// weight and its torque, and the fingers nearer the centre of mass press harder.
#[test]
fn off_centre_load_balances_force_and_torque() {
    let contacts = [
        Contact::new(Point3::new(0.03, 0.05, 0.0), Vector3::x()),
        Contact::new(Point3::new(-0.03, 0.05, 0.0), -Vector3::x()),
        Contact::new(Point3::new(0.03, -0.05, 0.0), Vector3::x()),
        Contact::new(Point3::new(-0.03, -0.05, 0.0), -Vector3::x()),
    ];
    let center = Point3::new(0.0, 0.02, 0.0);
    let p = GripForceParams::new(0.5, center);
    let g = min_grip_force(&contacts, &p).unwrap().expect("four fingers hold the box");
    let weight = 0.5 * GripForceParams::STANDARD_GRAVITY;
    let total: Vector3<f64> = g.contact_forces.iter().sum();
    assert!((total - Vector3::new(0.0, 0.0, weight)).norm() < 1e-6, "net force {total}");
    let torque: Vector3<f64> = contacts.iter().zip(&g.contact_forces).map(|(c, f)| (c.position - center).cross(f)).sum();
    assert!(torque.norm() < 1e-6, "residual torque {torque}");
    for (f, c) in g.contact_forces.iter().zip(&contacts) {
        let n = -c.outward_normal;
        let tangential = f - n * f.dot(&n);
        assert!(tangential.norm() <= 0.5 * f.dot(&n) + 1e-6, "force {f} leaves its friction cone");
    }
    assert!(g.max_normal_force >= weight / (4.0 * 0.5) - 1e-6);
}
