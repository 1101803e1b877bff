//! Times the fingertip IK (the planner's reachability R) on contacts produced by forward
//! kinematics of random grasp-like hand configurations, and measures its fit on the same contacts
//! perturbed (as contacts sampled on a real object surface are never exactly reachable):
//!
//!     cargo run --release -p affgrasp-robot --example fingertip_ik_timing
//!
//! Prints µs per call and the residual distributions.

use affgrasp_robot::fingertip_ik::targets_from_hand;
use affgrasp_robot::{ContactTarget, FingertipIkOptions, HandJoints, Sdh};
use nalgebra::{Isometry3, Unit, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI};
use std::time::Instant;

const CALLS: usize = 2000;
/// Largest position perturbation per axis (metres) and normal perturbation per component.
const POSITION_NOISE: f64 = 0.003;
const NORMAL_NOISE: f64 = 0.08;

fn main() {
    let sdh = Sdh::new().expect("bundled SDH loads");
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let exact: Vec<[ContactTarget; 3]> = (0..CALLS)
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
    let mut noise =
        |scale: f64| Vector3::new(rng.random_range(-scale..scale), rng.random_range(-scale..scale), rng.random_range(-scale..scale));
    let perturbed: Vec<[ContactTarget; 3]> = exact
        .iter()
        .map(|targets| {
            targets.map(|t| ContactTarget {
                position: t.position + noise(POSITION_NOISE),
                normal: Unit::new_normalize(t.normal.into_inner() + noise(NORMAL_NOISE)),
            })
        })
        .collect();
    let options = FingertipIkOptions::default();
    for (name, set) in [("exact", &exact), ("perturbed", &perturbed)] {
        let start = Instant::now();
        let fits: Vec<_> = set.iter().map(|t| sdh.fit_fingertips(t, &options).expect("finite targets")).collect();
        let elapsed = start.elapsed();
        let iterations = fits.iter().map(|f| f.iterations).sum::<usize>() as f64 / CALLS as f64;
        let mut residuals: Vec<f64> = fits.iter().map(|f| f.residual).collect();
        let mean = residuals.iter().sum::<f64>() / CALLS as f64;
        residuals.sort_by(f64::total_cmp);
        let converged = residuals.iter().filter(|&&r| r < 1e-5).count();
        println!(
            "{name}: {:.1} µs/call over {CALLS} calls; residual mean {mean:.3e} m, median {:.3e} m, 95th pct {:.3e} m, max {:.3e} m; {converged}/{CALLS} below 1e-5 m; {iterations:.1} LM iterations/call",
            elapsed.as_secs_f64() * 1e6 / CALLS as f64,
            residuals[CALLS / 2],
            residuals[CALLS * 95 / 100],
            residuals[CALLS - 1],
        );
    }
}
