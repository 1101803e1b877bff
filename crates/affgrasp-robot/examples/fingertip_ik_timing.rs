//! Times the fingertip IK (the planner's reachability R) on contacts produced by forward
//! kinematics of random grasp-like hand configurations:
//!
//!     cargo run --release -p affgrasp-robot --example fingertip_ik_timing
//!
//! Prints µs per call and the residual distribution.

use affgrasp_robot::fingertip_ik::targets_from_hand;
use affgrasp_robot::{FingertipIkOptions, HandJoints, Sdh};
use nalgebra::{Isometry3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI};
use std::time::Instant;

fn main() {
    let sdh = Sdh::new().expect("bundled SDH loads");
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    const CALLS: usize = 2000;
    let targets: Vec<_> = (0..CALLS)
        .map(|_| {
            let mut a = [0.0; 7];
            a[0] = rng.random_range(0.0..FRAC_PI_2);
            for v in &mut a[1..] {
                *v = rng.random_range(-0.3..1.2);
            }
            let axis = Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
            let pose = Isometry3::new(Vector3::new(0.5, 0.0, 0.1), axis.normalize() * rng.random_range(0.0..PI));
            targets_from_hand(&sdh, &pose, &HandJoints::from_array(a))
        })
        .collect();
    let options = FingertipIkOptions::default();
    let start = Instant::now();
    let fits: Vec<_> = targets.iter().map(|t| sdh.fit_fingertips(t, &options).expect("finite targets")).collect();
    let elapsed = start.elapsed();
    let mut residuals: Vec<f64> = fits.iter().map(|f| f.residual).collect();
    residuals.sort_by(f64::total_cmp);
    let converged = residuals.iter().filter(|&&r| r < 1e-5).count();
    println!(
        "fingertip IK: {:.1} µs/call over {CALLS} calls; residual median {:.2e} m, 95th pct {:.2e} m, max {:.2e} m; {converged}/{CALLS} below 1e-5 m",
        elapsed.as_secs_f64() * 1e6 / CALLS as f64,
        residuals[CALLS / 2],
        residuals[CALLS * 95 / 100],
        residuals[CALLS - 1],
    );
}
