//! Checking a straight joint-space edge: samples close enough that no point of the robot moves
//! more than a set distance between two of them.

use crate::MotionError;
use affgrasp_robot::{ArmPhase, ArmScene, HandJoints};

/// Upper bounds (metres) of the distance from each axis A1 … A6 to any point of the links it
/// moves (arm, SDH, fingers at any flexion), from the URDF's geometry: turning axis i by δ moves
/// no point further than `LEVER_ARM_M[i] · δ`, so a joint step Δq moves no point further than
/// Σ |Δq_i| · LEVER_ARM_M[i]. Pinned by the test `lever_arms_bound_every_link_corner`.
pub const LEVER_ARM_M: [f64; 6] = [1.25, 1.2, 0.95, 0.6, 0.55, 0.45];

/// How many equal steps split the edge a → b so that no robot point moves more than `step_m`
/// in one of them (at least 1).
pub fn edge_samples(a: &[f64; 6], b: &[f64; 6], step_m: f64) -> usize {
    let sweep: f64 = (0..6).map(|i| (b[i] - a[i]).abs() * LEVER_ARM_M[i]).sum();
    ((sweep / step_m).ceil() as usize).max(1)
}

/// Joints a fraction `s` of the way from `a` to `b`.
pub(crate) fn lerp(a: &[f64; 6], b: &[f64; 6], s: f64) -> [f64; 6] {
    std::array::from_fn(|i| a[i] + (b[i] - a[i]) * s)
}

/// Counts the configuration checks an edge search makes (the budget counts work).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct CheckCount(pub usize);

/// Whether every sample of the edge a → b, `a` excluded and `b` included, is clear in `phase`
/// with `margin`. Samples are visited coarse to fine (bisection order), so a blocked edge is
/// usually found blocked after few checks.
pub(crate) fn edge_free(
    scene: &ArmScene,
    hand: &HandJoints,
    phase: ArmPhase,
    margin: f64,
    step_m: f64,
    (a, b): (&[f64; 6], &[f64; 6]),
    count: &mut CheckCount,
) -> Result<bool, MotionError> {
    let n = edge_samples(a, b, step_m);
    for k in bisection_order(n) {
        count.0 += 1;
        if scene.contact(&lerp(a, b, k as f64 / n as f64), hand, phase, margin)?.is_some() {
            return Ok(false);
        }
    }
    Ok(true)
}

/// 1 ..= n, the end first, then midpoints of ever finer halvings.
fn bisection_order(n: usize) -> Vec<usize> {
    let mut order = vec![n];
    let mut seen = vec![false; n + 1];
    seen[0] = true;
    seen[n] = true;
    let mut step = n;
    while step > 1 {
        let half = step.div_ceil(2);
        let mut k = half;
        while k < n {
            if !seen[k] {
                seen[k] = true;
                order.push(k);
            }
            k += half;
        }
        step = half;
    }
    order.extend((1..n).filter(|&k| !seen[k]));
    order
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bisection_order_visits_every_sample_once() {
        for n in 1..40 {
            let mut order = bisection_order(n);
            assert_eq!(order[0], n);
            order.sort_unstable();
            assert_eq!(order, (1..=n).collect::<Vec<_>>(), "n = {n}");
        }
    }

    #[test]
    fn edge_samples_bound_the_sweep() {
        let a = [0.0; 6];
        let b = [0.1, 0.0, 0.0, 0.0, 0.0, 0.0];
        assert_eq!(edge_samples(&a, &b, 0.004), (0.1f64 * LEVER_ARM_M[0] / 0.004).ceil() as usize);
        assert_eq!(edge_samples(&a, &a, 0.004), 1);
    }
}
