//! The Ferrari–Canny test vectors of shared/reference/robots-and-quality.md (given there with
//! inward normals; here as the outward normals a mesh gives).

use affgrasp_quality::{ferrari_canny, is_force_closure, Contact, QualityParams, WrenchSpace};
use nalgebra::{Point3, Vector3};

fn equator_grasp(radius: f64) -> Vec<Contact> {
    [0.0f64, 120.0, 240.0]
        .iter()
        .map(|deg| {
            let (s, c) = deg.to_radians().sin_cos();
            Contact::new(Point3::new(radius * c, radius * s, 0.0), Vector3::new(c, s, 0.0))
        })
        .collect()
}

fn params(edges: usize) -> QualityParams {
    QualityParams { cone_edges: edges, ..QualityParams::new(Point3::origin(), 1.0) }
}

#[test]
fn sphere_three_contacts_with_8_4_and_16_edges() {
    for (edges, expected) in [(8, 0.275925), (4, 0.257904), (16, 0.284907)] {
        let eps = ferrari_canny(&equator_grasp(1.0), &params(edges)).unwrap();
        assert!((eps - expected).abs() < 1e-6, "k = {edges}: ε = {eps}, expected {expected}");
    }
}

#[test]
fn cube_six_face_centres() {
    let mut contacts = Vec::new();
    for axis in 0..3 {
        for sign in [1.0, -1.0] {
            let mut n = Vector3::zeros();
            n[axis] = sign;
            contacts.push(Contact::new(Point3::from(n), n));
        }
    }
    let eps = ferrari_canny(&contacts, &params(8)).unwrap();
    assert!((eps - 1.0 / 6f64.sqrt()).abs() < 1e-6, "ε = {eps}");
    assert!(is_force_closure(&contacts, &params(8)).unwrap());
}

#[test]
fn two_antipodal_contacts_are_not_force_closure() {
    let contacts = [Contact::new(Point3::new(1.0, 0.0, 0.0), Vector3::x()), Contact::new(Point3::new(-1.0, 0.0, 0.0), -Vector3::x())];
    assert_eq!(ferrari_canny(&contacts, &params(8)).unwrap(), 0.0);
    assert!(!is_force_closure(&contacts, &params(8)).unwrap());
}

#[test]
fn small_sphere_with_inverse_radius_torque_scale_matches_unit_sphere() {
    let r = 0.05;
    let p = QualityParams { torque_scale: 1.0 / r, ..params(8) };
    let eps = ferrari_canny(&equator_grasp(r), &p).unwrap();
    assert!((eps - 0.275925).abs() < 1e-6, "ε = {eps}");
}

#[test]
fn linf_space_is_at_least_the_l1_space() {
    let l1 = ferrari_canny(&equator_grasp(1.0), &params(8)).unwrap();
    let linf = ferrari_canny(&equator_grasp(1.0), &QualityParams { space: WrenchSpace::LInf, ..params(8) }).unwrap();
    // The L∞ set contains every L1 generator (one contact's edge plus zeros elsewhere).
    assert!(linf >= l1 - 1e-12, "L∞ {linf} < L1 {l1}");
    assert!(linf > l1 * 1.2, "L∞ {linf} should be clearly larger than L1 {l1}");
}

/// A generic grasp (no symmetry) on an ellipsoid with semi-axes 4, 6, 10 cm, torque scale 10:
/// scipy's qhull gives ε = 0.0704655827969647 for the same wrenches.
#[test]
fn generic_ellipsoid_grasp_matches_qhull() {
    let axes = Vector3::new(0.04, 0.06, 0.1);
    let contacts: Vec<Contact> = [[0.1, -0.3, -2.0], [1.4, -0.3, 0.6], [-0.7, 0.0, 0.7]]
        .iter()
        .map(|d| {
            let d = Vector3::from(*d).normalize();
            Contact::new(Point3::from(axes.component_mul(&d)), d.component_div(&axes).normalize())
        })
        .collect();
    let eps = ferrari_canny(&contacts, &QualityParams::new(Point3::origin(), 10.0)).unwrap();
    assert!((eps - 0.0704655827969647).abs() < 1e-9, "ε = {eps}");
}
