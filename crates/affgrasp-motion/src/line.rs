//! Straight lines of the palm in Cartesian space (the approach and the lift): IK waypoints along
//! the line, each the solution nearest the one before, with every edge between them checked.

use crate::edge::{edge_free, CheckCount};
use crate::{MotionError, MotionParams};
use affgrasp_robot::{joint_distance, nearest_turns, ArmIkOptions, ArmPhase, ArmScene, HandJoints};
use nalgebra::{Isometry3, Translation3, Vector3};

/// Joint waypoints from `start` (which puts the palm at `from`) as the palm moves by `offset`
/// (world frame) in steps of at most `params.line_step_m`; `Ok(Err(reason))` when the line cannot
/// be followed.
pub(crate) fn follow_line(
    scene: &ArmScene,
    start: [f64; 6],
    from: &Isometry3<f64>,
    offset: Vector3<f64>,
    (hand, phase): (&HandJoints, ArmPhase),
    params: &MotionParams,
    count: &mut CheckCount,
) -> Result<Result<Vec<[f64; 6]>, String>, MotionError> {
    let arm = scene.arm();
    let limits = arm.arm_limits();
    let steps = ((offset.norm() / params.line_step_m).ceil() as usize).max(1);
    let mut path = vec![start];
    for k in 1..=steps {
        let target = Translation3::from(offset * (k as f64 / steps as f64)) * from;
        let previous = path[k - 1];
        let next = arm
            .ik_solutions(&target, &ArmIkOptions::default())?
            .into_iter()
            .map(|s| nearest_turns(&s.joints, &previous, &limits))
            .min_by(|a, b| joint_distance(a, &previous).total_cmp(&joint_distance(b, &previous)));
        let Some(next) = next else {
            return Ok(Err(format!("the arm cannot reach the palm {:.3} m along the line", offset.norm() * k as f64 / steps as f64)));
        };
        let jump = joint_distance(&next, &previous);
        if jump > params.max_line_joint_step {
            return Ok(Err(format!("the arm would have to jump {jump:.2} rad (a singularity or a branch change) to stay on the line")));
        }
        if !edge_free(scene, hand, phase, params.line_margin_m, params.edge_step_m, (&previous, &next), count)? {
            let q = next;
            let contact = scene.contact(&q, hand, phase, params.line_margin_m)?;
            let what = contact.map_or_else(|| "between two waypoints".to_string(), |c| format!("{} meets the {}", c.link, c.with));
            return Ok(Err(format!("collision {:.3} m along the line: {what}", offset.norm() * k as f64 / steps as f64)));
        }
        path.push(next);
    }
    Ok(Ok(path))
}
