//! The arm's part of a grasp run's log (see the table in `log.rs`): the frame `world` (the KR5's
//! base frame) with the object placed in it, the workcell (table and the KR5 + SDH at home), and
//! the KR5 + SDH moving along its planned trajectory, with the palm's path.

use crate::log::{link_entities, FRAME};
use crate::{GraspRun, PipelineError};
use affgrasp_log::{Color, Cuboid, FrameTransform, LineKind, McapLogger, Polyline, SceneEntity};
use affgrasp_motion::{ArmMotion, PathPhase};
use affgrasp_planner::Grasp;
use affgrasp_robot::{HandJoints, KinematicModel, Kr5Arm, Sdh, Workcell};
use nalgebra::{Isometry3, Point3};
use std::io::{Seek, Write};

/// The world frame: the KR5's base frame, in which the workcell is described.
pub(crate) const WORLD: &str = "world";
/// Frames of the KR5 + SDH model's links are `arm/<link>`.
const ARM_PREFIX: &str = "arm/";
/// Rate at which the trajectory is sampled (Hz).
const ARM_HZ: f64 = 30.0;
/// The link whose origin is the palm.
const PALM_LINK: &str = "sdh_palm";

/// The robot the arm's part of the log draws, and how far the hand is opened on the way in.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LogRobot<'a> {
    /// The hand (opens the planned grasp for the way in).
    pub sdh: &'a Sdh,
    /// The KR5 with the SDH on its flange.
    pub arm: &'a Kr5Arm,
    /// The table and the home configuration.
    pub workcell: &'a Workcell,
    /// How far every flexion joint is opened on the way in ([`Sdh::opened`]).
    pub open_rad: f64,
}

/// The arm's motion and the planned grasp's hand joints, when the run has both.
pub(crate) fn motion_of(run: &GraspRun) -> Option<(&ArmMotion, &Grasp)> {
    Some((run.arm_motion()?, run.grasp()?))
}

/// Seconds as nanoseconds (negative and NaN as 0, saturating).
pub(crate) fn to_ns(t_s: f64) -> u64 {
    (t_s.max(0.0) * 1e9).round() as u64
}

/// At stamp 0: `/tf` with `world` → `object` and `world` → `arm/<link>` at the home configuration
/// (the hand opened from the grasp, or at zero without one), and `/workcell/table` with the table
/// in `world` and the links' collision boxes frame-locked to `arm/<link>`.
pub(crate) fn log_workcell<W: Write + Seek>(log: &mut McapLogger<W>, run: &GraspRun, robot: &LogRobot<'_>) -> Result<(), PipelineError> {
    let hand = run.grasp().map_or(HandJoints::default(), |g| robot.sdh.opened(&g.joints, robot.open_rad, g.arm.opening));
    let poses = robot.arm.link_poses(&robot.workcell.home_joints_rad, &hand)?;
    let mut transforms = vec![FrameTransform { parent: WORLD.into(), child: FRAME.into(), pose: run.object_pose }];
    transforms.extend(arm_transforms(robot.arm.model(), &poses));
    log.log_frame_transforms("/tf", 0, &transforms)?;

    let (centre, half) = robot.workcell.table_box();
    let table = SceneEntity {
        id: "table".into(),
        frame_id: WORLD.into(),
        cuboids: vec![Cuboid { pose: centre, size: 2.0 * half, color: Color { r: 0.55, g: 0.4, b: 0.25, a: 0.9 } }],
        ..SceneEntity::default()
    };
    let mut entities = vec![table];
    entities.extend(link_entities(robot.arm.model(), ARM_PREFIX, Color { r: 1.0, g: 0.45, b: 0.0, a: 0.8 }));
    log.log_scene("/workcell/table", 0, &entities)?;
    Ok(())
}

/// The motion from `start_ns` on: `/tf` with `world` → `arm/<link>` every 1/[`ARM_HZ`] s of the
/// trajectory and at its end (the hand opened from the grasp's joints, as the grasp's
/// [`affgrasp_planner::ArmReach::opening`] says, before the grasp waypoint, closed from it on),
/// and at `start_ns` `/arm/path` with the palm's path as a line in `world`.
pub(crate) fn log_arm_motion<W: Write + Seek>(
    log: &mut McapLogger<W>,
    robot: &LogRobot<'_>,
    (motion, grasp): (&ArmMotion, &Grasp),
    start_ns: u64,
) -> Result<(), PipelineError> {
    let trajectory = &motion.trajectory;
    let duration = trajectory.duration();
    if !duration.is_finite() || duration < 0.0 {
        return Err(PipelineError::InvalidInput {
            name: "motion",
            reason: format!("the trajectory's duration ({duration} s) must be finite and not negative"),
        });
    }
    let model = robot.arm.model();
    let palm = model
        .links()
        .iter()
        .position(|l| l.name == PALM_LINK)
        .ok_or_else(|| PipelineError::InvalidInput { name: "arm model", reason: format!("it has no link {PALM_LINK}") })?;
    let closed = &grasp.joints;
    let open = robot.sdh.opened(closed, robot.open_rad, grasp.arm.opening);
    let t_grasp = grasp_time(motion);
    let frames = (duration * ARM_HZ).ceil() as usize;
    let mut path = Vec::with_capacity(frames + 1);
    for k in 0..=frames {
        let t = (k as f64 / ARM_HZ).min(duration);
        let hand = if t < t_grasp { &open } else { closed };
        let poses = robot.arm.link_poses(&trajectory.sample(t), hand)?;
        if let Some(p) = poses.get(palm) {
            path.push(Point3::from(p.translation.vector));
        }
        log.log_frame_transforms("/tf", start_ns.saturating_add(to_ns(t)), &arm_transforms(model, &poses))?;
    }
    let line = Polyline { kind: LineKind::Strip, points: path, thickness: 0.004, color: Color::rgb(0.2, 0.8, 1.0) };
    let entity = SceneEntity { id: "palm_path".into(), frame_id: WORLD.into(), lines: vec![line], ..SceneEntity::default() };
    log.log_scene("/arm/path", start_ns, &[entity])?;
    Ok(())
}

/// When the hand closes: at the grasp waypoint, the last `Approach` one (else the one before the
/// first `Lift`; never without either).
fn grasp_time(motion: &ArmMotion) -> f64 {
    let phases = &motion.phases;
    let grasp = phases
        .iter()
        .rposition(|p| *p == PathPhase::Approach)
        .or_else(|| phases.iter().position(|p| *p == PathPhase::Lift).map(|i| i.saturating_sub(1)));
    grasp.and_then(|i| motion.trajectory.points().get(i)).map_or(f64::INFINITY, |p| p.t)
}

/// `world` → `arm/<link>` for every link of `model`.
fn arm_transforms(model: &KinematicModel, poses: &[Isometry3<f64>]) -> Vec<FrameTransform> {
    model
        .links()
        .iter()
        .zip(poses)
        .map(|(l, p)| FrameTransform { parent: WORLD.into(), child: format!("{ARM_PREFIX}{}", l.name), pose: *p })
        .collect()
}
