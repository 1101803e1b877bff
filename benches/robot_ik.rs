//! Fingertip IK timings: the planner's reachability R on contacts a hand pose really makes
//! (exact) and on the same contacts perturbed as surface samples are (3 mm, ≈ 5°).
//!
//! `cargo bench -p affgrasp-robot --bench robot_ik`

use affgrasp_robot::fingertip_ik::targets_from_hand;
use affgrasp_robot::{ContactTarget, FingertipIkOptions, HandJoints, Sdh};
use criterion::{criterion_main, Criterion};
use nalgebra::{Isometry3, Unit, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI};
use std::hint::black_box;

/// Contacts of `count` random grasp-like hand configurations, exact and perturbed.
fn contact_sets(sdh: &Sdh, count: usize) -> (Vec<[ContactTarget; 3]>, Vec<[ContactTarget; 3]>) {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut exact = Vec::with_capacity(count);
    let mut perturbed = Vec::with_capacity(count);
    for _ in 0..count {
        let mut a = [0.0; 7];
        a[0] = rng.random_range(0.0..FRAC_PI_2);
        for v in &mut a[1..] {
            *v = rng.random_range(-0.3..1.2);
        }
        let axis = Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let pose = Isometry3::new(Vector3::new(0.5, 0.0, 0.1), axis.normalize() * rng.random_range(0.0..PI));
        let targets = targets_from_hand(sdh, &pose, &HandJoints::from_array(a));
        let mut noise =
            |scale: f64| Vector3::new(rng.random_range(-scale..scale), rng.random_range(-scale..scale), rng.random_range(-scale..scale));
        perturbed.push(targets.map(|t| ContactTarget {
            position: t.position + noise(0.003),
            normal: Unit::new_normalize(t.normal.into_inner() + noise(0.08)),
        }));
        exact.push(targets);
    }
    (exact, perturbed)
}

fn fingertip_ik(c: &mut Criterion) {
    let sdh = Sdh::new().expect("bundled SDH loads");
    let options = FingertipIkOptions::default();
    let (exact, perturbed) = contact_sets(&sdh, 64);
    for (name, sets) in [("fit_fingertips/exact", &exact), ("fit_fingertips/perturbed", &perturbed)] {
        let mut k = 0;
        c.bench_function(name, |b| {
            b.iter(|| {
                k = (k + 1) % sets.len();
                black_box(sdh.fit_fingertips(black_box(&sets[k]), &options).expect("finite targets"))
            })
        });
    }
}

// `criterion_group!` defines an undocumented `pub fn`; in a private module it is no public item.
mod group {
    criterion::criterion_group!(benches, super::fingertip_ik);
}
criterion_main!(group::benches);
