//! Grasp quality timings: the Ferrari–Canny ε hot path, the clarabel branches, the grip force.
//!
//! `cargo bench -p affgrasp-quality --bench quality`

use affgrasp_quality::{
    epsilon_if_force_closure, ferrari_canny, is_force_closure, min_grip_force, Contact, GripForceParams, QualityParams, WrenchSpace,
};
use criterion::{criterion_main, Criterion};
use nalgebra::{Point3, Vector3};
use std::hint::black_box;

/// Three contacts on the unit sphere's equator, 120° apart: the reference test vector.
fn equator_grasp() -> Vec<Contact> {
    [0.0f64, 120.0, 240.0]
        .iter()
        .map(|deg| {
            let (s, c) = deg.to_radians().sin_cos();
            Contact::new(Point3::new(c, s, 0.0), Vector3::new(c, s, 0.0))
        })
        .collect()
}

/// Contacts on an ellipsoid with semi-axes 4, 6 and 10 cm toward `directions`: force-closure
/// grasps without symmetry, the planner's usual case.
fn ellipsoid_grasp(directions: &[[f64; 3]]) -> Vec<Contact> {
    let axes = Vector3::new(0.04, 0.06, 0.1);
    directions
        .iter()
        .map(|d| {
            let d = Vector3::from(*d).normalize();
            Contact::new(Point3::from(axes.component_mul(&d)), d.component_div(&axes).normalize())
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let sphere = equator_grasp();
    let unit = QualityParams::new(Point3::origin(), 1.0);
    c.bench_function("ferrari_canny 3 contacts 8 edges (sphere, symmetric)", |b| {
        b.iter(|| ferrari_canny(black_box(&sphere), black_box(&unit)).unwrap())
    });
    c.bench_function("epsilon_if_force_closure 3 contacts 8 edges (sphere)", |b| {
        b.iter(|| epsilon_if_force_closure(black_box(&sphere), black_box(&unit)).unwrap())
    });
    let ell = QualityParams::new(Point3::origin(), 10.0);
    let three = ellipsoid_grasp(&[[0.1, -0.3, -2.0], [1.4, -0.3, 0.6], [-0.7, 0.0, 0.7]]);
    c.bench_function("ferrari_canny 3 contacts 8 edges (ellipsoid)", |b| {
        b.iter(|| ferrari_canny(black_box(&three), black_box(&ell)).unwrap())
    });
    let four = ellipsoid_grasp(&[[1.0, 0.2, 0.3], [-0.8, 0.5, -0.2], [0.1, -1.0, 0.4], [-0.2, 0.1, -1.0]]);
    c.bench_function("ferrari_canny 4 contacts 8 edges (ellipsoid)", |b| {
        b.iter(|| ferrari_canny(black_box(&four), black_box(&ell)).unwrap())
    });
    // Three contacts on the upper half: every force pushes down, so not force closure and ε
    // comes from the clarabel minimum-norm program on Wolfe's support.
    let top = ellipsoid_grasp(&[[0.3, 0.0, 1.0], [-0.3, 0.3, 1.0], [0.0, -0.3, 1.0]]);
    c.bench_function("ferrari_canny 3 contacts 8 edges (ellipsoid, not closure)", |b| {
        b.iter(|| ferrari_canny(black_box(&top), black_box(&ell)).unwrap())
    });
    let open = &sphere[..2];
    c.bench_function("ferrari_canny 2 contacts (not closure, clarabel distance)", |b| {
        b.iter(|| ferrari_canny(black_box(open), black_box(&unit)).unwrap())
    });
    c.bench_function("is_force_closure 3 contacts (clarabel LP)", |b| {
        b.iter(|| is_force_closure(black_box(&sphere), black_box(&unit)).unwrap())
    });
    let linf = QualityParams { space: WrenchSpace::LInf, ..unit };
    c.bench_function("ferrari_canny L-infinity 3 contacts 8 edges", |b| {
        b.iter(|| ferrari_canny(black_box(&sphere), black_box(&linf)).unwrap())
    });
    let grip = GripForceParams::new(0.3, Point3::origin());
    c.bench_function("min_grip_force 3 contacts (clarabel SOCP)", |b| {
        b.iter(|| min_grip_force(black_box(&sphere), black_box(&grip)).unwrap())
    });
}

// `criterion_group!` defines an undocumented `pub fn`; in a private module it is no public item.
mod group {
    criterion::criterion_group!(benches, super::bench);
}
criterion_main!(group::benches);
