//! Seeded random grasps on simple shapes, shared by the integration tests.
// Each test file uses only some of these helpers.
#![allow(dead_code)]

use affgrasp_quality::{Contact, QualityParams};
use nalgebra::{Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A contact on an axis-aligned ellipsoid with semi-axes `axes`, toward `direction`.
pub fn ellipsoid_contact(axes: Vector3<f64>, direction: Vector3<f64>) -> Contact {
    let d = direction.normalize();
    let p = axes.component_mul(&d);
    let n = d.component_div(&axes).normalize();
    Contact::new(Point3::from(p), n)
}

/// `count` grasps of 3–4 contacts on random ellipsoids, μ ∈ [0.3, 1], centre near the middle,
/// torque scale 1 over the largest semi-axis.
pub fn random_grasps(seed: u64, count: usize) -> Vec<(Vec<Contact>, QualityParams)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let axes = Vector3::from_fn(|_, _| rng.random_range(0.02..0.15));
            let m = rng.random_range(3..=4);
            let contacts = (0..m)
                .map(|_| {
                    let d = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
                    ellipsoid_contact(axes, d)
                })
                .collect();
            let center = Point3::from(Vector3::from_fn(|_, _| rng.random_range(-0.1..0.1)).component_mul(&axes));
            let mut params = QualityParams::new(center, 1.0 / axes.max());
            params.friction = rng.random_range(0.3..1.0);
            (contacts, params)
        })
        .collect()
}
