//! ε from the hull's facets against the clarabel programs.

mod common;

use affgrasp_quality::{
    distance_to_hull, epsilon_if_force_closure, ferrari_canny, is_force_closure, ray_shoot, wrench_hull, Contact, QualityParams, Wrench,
};
use nalgebra::{Point3, Vector3};

/// ε from facets equals the minimum over facet normals of the ray-shooting LP along them.
#[test]
fn epsilon_is_the_smallest_ray_length_over_facet_normals() {
    let mut checked = 0;
    for (contacts, params) in common::random_grasps(21, 40) {
        let eps = ferrari_canny(&contacts, &params).unwrap();
        if eps <= 0.0 {
            continue;
        }
        let hull = wrench_hull(&contacts, &params).unwrap();
        let mut smallest = f64::INFINITY;
        let mut seen: Vec<Wrench> = Vec::new();
        for facet in &hull.facets {
            if seen.iter().any(|n| (n - facet.normal).norm() < 1e-9) {
                continue;
            }
            seen.push(facet.normal);
            let t = ray_shoot(&hull.wrenches, &facet.normal).unwrap();
            assert!(t >= eps - 1e-7, "ray along a facet normal is shorter ({t}) than ε ({eps})");
            smallest = smallest.min(t);
        }
        assert!((smallest - eps).abs() < 1e-7, "min ray length {smallest} vs ε {eps}");
        checked += 1;
        if checked == 5 {
            return;
        }
    }
    panic!("only {checked} force-closure grasps among the random ones");
}

#[test]
fn clarabel_force_closure_agrees_with_the_sign_of_epsilon() {
    let (mut closure, mut open) = (0, 0);
    for (contacts, params) in common::random_grasps(5, 150) {
        let eps = ferrari_canny(&contacts, &params).unwrap();
        if eps.abs() < 1e-5 {
            continue; // too close to the boundary for an LP at 1e-9 to be a fair referee
        }
        assert_eq!(is_force_closure(&contacts, &params).unwrap(), eps > 0.0, "ε = {eps}");
        assert_eq!(epsilon_if_force_closure(&contacts, &params).unwrap().is_some(), eps > 0.0);
        if eps > 0.0 {
            closure += 1;
        } else {
            open += 1;
        }
    }
    assert!(closure > 10 && open > 10, "{closure} closure / {open} open grasps: the sample is one-sided");
}

#[test]
fn negative_epsilon_is_minus_the_distance_to_the_hull() {
    let mut checked = 0;
    for (contacts, params) in common::random_grasps(8, 60) {
        let eps = ferrari_canny(&contacts, &params).unwrap();
        if eps < 0.0 {
            let hull = wrench_hull(&contacts, &params).unwrap();
            let d = distance_to_hull(&hull.wrenches).unwrap();
            assert!((eps + d).abs() < 1e-9, "ε = {eps}, distance {d}");
            // A facet hyperplane separating the origin bounds the distance from below.
            let worst = hull.facets.iter().map(|f| f.offset).fold(f64::INFINITY, f64::min);
            assert!(hull.facets.is_empty() || d >= -worst - 1e-9);
            checked += 1;
        }
    }
    assert!(checked >= 10, "only {checked} of the random grasps are not force closure");
}

/// One contact whose lever arm is zero: its wrenches are the cone edges (n + μ·t, 0), an
/// octagon around (0, 0, 1, 0, 0, 0), so the origin is at distance exactly 1.
#[test]
fn single_contact_at_the_centre_is_one_away() {
    let contact = Contact::new(Point3::origin(), -Vector3::z());
    let eps = ferrari_canny(&[contact], &QualityParams::new(Point3::origin(), 1.0)).unwrap();
    assert!((eps + 1.0).abs() < 1e-8, "ε = {eps}");
}

#[test]
fn ray_shooting_along_a_facet_normal_of_the_cube_grasp_is_epsilon() {
    let mut contacts = Vec::new();
    for axis in 0..3 {
        for sign in [1.0, -1.0] {
            let mut n = Vector3::zeros();
            n[axis] = sign;
            contacts.push(Contact::new(Point3::from(n), n));
        }
    }
    let params = QualityParams::new(Point3::origin(), 1.0);
    let hull = wrench_hull(&contacts, &params).unwrap();
    let nearest = hull.facets.iter().min_by(|a, b| a.offset.total_cmp(&b.offset)).unwrap();
    let t = ray_shoot(&hull.wrenches, &nearest.normal).unwrap();
    assert!((t - 1.0 / 6f64.sqrt()).abs() < 1e-7, "t = {t}");
}
