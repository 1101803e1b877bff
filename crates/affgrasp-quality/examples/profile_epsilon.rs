//! Per-branch timing of `ferrari_canny` on random grasps like the Python test's.
//!
//! `cargo run --release -p affgrasp-quality --example profile_epsilon`
use affgrasp_quality::{ferrari_canny, Contact, QualityParams, WrenchSpace};
use nalgebra::{Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

fn grasp(rng: &mut ChaCha8Rng) -> (Vec<Contact>, QualityParams) {
    let dims = Vector3::new(rng.random_range(0.02..0.15), rng.random_range(0.02..0.15), rng.random_range(0.02..0.15));
    let m = rng.random_range(3..5);
    let box_shape = rng.random_bool(0.5);
    let contacts: Vec<Contact> = (0..m)
        .map(|_| {
            if box_shape {
                let axis = rng.random_range(0..3);
                let sign = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
                let mut p =
                    Vector3::new(rng.random_range(-dims.x..dims.x), rng.random_range(-dims.y..dims.y), rng.random_range(-dims.z..dims.z));
                p[axis] = sign * dims[axis];
                let mut n = Vector3::zeros();
                n[axis] = sign;
                Contact::new(Point3::from(p), n)
            } else {
                let d = Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)).normalize();
                Contact::new(Point3::from(dims.component_mul(&d)), d.component_div(&dims).normalize())
            }
        })
        .collect();
    let radius = if box_shape { dims.norm() } else { dims.max() };
    let edges = [4, 6, 8][rng.random_range(0..3)];
    let params = QualityParams {
        friction: rng.random_range(0.2..1.0),
        cone_edges: edges,
        torque_scale: 1.0 / radius,
        center: Point3::from(dims.component_mul(&Vector3::new(
            rng.random_range(-0.2..0.2),
            rng.random_range(-0.2..0.2),
            rng.random_range(-0.2..0.2),
        ))),
        space: WrenchSpace::L1,
    };
    (contacts, params)
}

fn main() {
    let count: usize = std::env::args().nth(1).map_or(2000, |s| s.parse().unwrap());
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let grasps: Vec<_> = (0..count).map(|_| grasp(&mut rng)).collect();
    let (mut t_pos, mut n_pos, mut t_neg, mut n_neg, mut n_zero) = (0.0, 0, 0.0, 0, 0);
    let mut sum = 0.0;
    for (c, p) in &grasps {
        let start = Instant::now();
        let eps = ferrari_canny(c, p).unwrap();
        let dt = start.elapsed().as_secs_f64();
        sum += eps;
        if eps > 0.0 {
            t_pos += dt;
            n_pos += 1;
        } else {
            if eps == 0.0 {
                n_zero += 1;
            }
            t_neg += dt;
            n_neg += 1;
        }
    }
    println!(
        "closure {n_pos}: {:.1} us/grasp; not closure {n_neg} ({n_zero} zero): {:.1} us/grasp; all {:.1} us/grasp; checksum {sum:.12}",
        1e6 * t_pos / n_pos.max(1) as f64,
        1e6 * t_neg / n_neg.max(1) as f64,
        1e6 * (t_pos + t_neg) / count as f64
    );
}
