//! The whole motion to a grasp: home → pre-grasp (RRT-Connect, hand open, shortcut) →
//! grasp (straight in along e) → lift (straight up, hand closed), timed within the axis limits.

use crate::edge::{edge_free, CheckCount};
use crate::line::follow_line;
use crate::rrt::rrt_connect;
use crate::shortcut::shortcut;
use crate::{MotionError, MotionParams, Trajectory};
use affgrasp_robot::{ArmConfiguration, ArmContact, ArmPhase, ArmScene, HandJoints, IkBranch};
use nalgebra::{Isometry3, Vector3};
use serde::Serialize;
use std::time::Instant;

/// What to plan: the scene, where the arm starts, and the grasp it must reach.
#[derive(Debug, Clone)]
pub struct MotionRequest<'a> {
    /// The robot, table, obstacles and object.
    pub scene: &'a ArmScene,
    /// A1 … A6 where the motion starts.
    pub home: [f64; 6],
    /// The palm's pose at the grasp (world frame).
    pub palm: Isometry3<f64>,
    /// How far the pre-grasp lies back from the grasp along −e (metres; the planner's
    /// `pregrasp_retreat_m`, 0.10 by default).
    pub retreat_m: f64,
    /// Arm configurations that put the palm there without contact, in order of preference (the
    /// first whose approach, lift and transit all succeed is used).
    pub grasp_configurations: Vec<ArmConfiguration>,
    /// The hand on the way in.
    pub hand_open: HandJoints,
    /// The hand holding the object (the lift).
    pub hand_closed: HandJoints,
}

/// Which part of the motion a waypoint ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PathPhase {
    /// Home, or a waypoint of the joint-space path to the pre-grasp.
    Transit,
    /// A waypoint of the straight line in to the grasp.
    Approach,
    /// A waypoint of the straight lift.
    Lift,
}

impl PathPhase {
    /// `transit`, `approach` or `lift`, as the grasp document writes it.
    pub fn name(self) -> &'static str {
        match self {
            PathPhase::Transit => "transit",
            PathPhase::Approach => "approach",
            PathPhase::Lift => "lift",
        }
    }
}

/// A planned motion.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmMotion {
    /// The timed waypoints: home … pre-grasp … grasp … lifted.
    pub trajectory: Trajectory,
    /// The phase of each waypoint (the first, home, is `Transit`).
    pub phases: Vec<PathPhase>,
    /// The grasp configuration used and its IK branch.
    pub grasp: ArmConfiguration,
    /// A1 … A6 at the pre-grasp.
    pub pregrasp_joints: [f64; 6],
    /// RRT-Connect samples drawn (0: the straight edge from home was free).
    pub rrt_samples: usize,
    /// Configurations checked for collision, all edges included.
    pub configuration_checks: usize,
    /// Seconds spent planning (wall clock).
    pub planning_s: f64,
}

/// Why no motion came out.
#[derive(Debug, Clone, PartialEq)]
pub enum MotionFailure {
    /// The home configuration itself touches something.
    HomeInCollision(ArmContact),
    /// No grasp configuration was offered.
    NoGraspConfiguration,
    /// No grasp configuration had a free approach line, lift line and transit; the reason of the
    /// last one tried.
    Blocked {
        /// The branch tried last.
        branch: IkBranch,
        /// Where it failed.
        reason: String,
    },
}

impl std::fmt::Display for MotionFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MotionFailure::HomeInCollision(c) => write!(f, "the home configuration is in collision: {} meets the {}", c.link, c.with),
            MotionFailure::NoGraspConfiguration => write!(f, "no arm configuration reaches the grasp"),
            MotionFailure::Blocked { branch, reason } => write!(f, "no collision-free motion ({branch}): {reason}"),
        }
    }
}

/// A motion, or why none.
#[derive(Debug, Clone, PartialEq)]
pub enum MotionOutcome {
    /// The motion.
    Planned(Box<ArmMotion>),
    /// Why none.
    Failed(MotionFailure),
}

/// Whether the hand, closing at the grasp from open to closed, meets the table or an obstacle
/// (the object it closes on does not count): the reason if so.
fn closing_blocked(
    scene: &ArmScene,
    grasp: &ArmConfiguration,
    request: &MotionRequest<'_>,
    params: &MotionParams,
) -> Result<Option<String>, MotionError> {
    let contact = scene.closing_contact(&grasp.joints, (&request.hand_open, &request.hand_closed), params.line_margin_m)?;
    Ok(contact.map(|c| format!("closing the hand: {} meets the {}", c.link, c.with)))
}

/// Plans the motion of `request`. The same request and `params.seed` give the same motion on
/// any machine (every budget counts work).
pub fn plan_motion(request: &MotionRequest<'_>, params: &MotionParams) -> Result<MotionOutcome, MotionError> {
    params.validate()?;
    let started = Instant::now();
    let scene = request.scene;
    let finite = request.home.iter().all(|v| v.is_finite())
        && request.retreat_m.is_finite()
        && request.retreat_m > 0.0
        && request.palm.translation.vector.iter().chain(request.palm.rotation.coords.iter()).all(|v| v.is_finite());
    if !finite {
        return Err(MotionError::InvalidInput {
            name: "request",
            reason: "the home joints and the palm pose must be finite and the retreat positive".into(),
        });
    }
    if let Some(c) = scene.contact(&request.home, &request.hand_open, ArmPhase::Transit, params.transit_margin_m)? {
        return Ok(MotionOutcome::Failed(MotionFailure::HomeInCollision(c)));
    }
    let mut count = CheckCount::default();
    let mut failure = MotionFailure::NoGraspConfiguration;
    let e = request.palm.rotation * Vector3::z();
    let limits = scene.arm().arm_limits();
    for (k, grasp) in request.grasp_configurations.iter().enumerate() {
        let blocked = |reason: String| MotionFailure::Blocked { branch: grasp.branch, reason };
        let approach = follow_line(
            scene,
            grasp.joints,
            &request.palm,
            -e * request.retreat_m,
            (&request.hand_open, ArmPhase::Approach),
            params,
            &mut count,
        )?;
        let mut approach = match approach {
            Ok(path) => path,
            Err(reason) => {
                failure = blocked(format!("approach: {reason}"));
                continue;
            }
        };
        approach.reverse();
        if let Some(reason) = closing_blocked(scene, grasp, request, params)? {
            failure = blocked(reason);
            continue;
        }
        let lift = follow_line(
            scene,
            grasp.joints,
            &request.palm,
            Vector3::z() * params.lift_m,
            (&request.hand_closed, ArmPhase::Carry),
            params,
            &mut count,
        )?;
        let lift = match lift {
            Ok(path) => path,
            Err(reason) => {
                failure = blocked(format!("lift: {reason}"));
                continue;
            }
        };
        let pregrasp = approach[0];
        if let Some(c) = scene.contact(&pregrasp, &request.hand_open, ArmPhase::Transit, params.transit_margin_m)? {
            failure = blocked(format!("the pre-grasp is not clear: {} meets the {}", c.link, c.with));
            continue;
        }
        let home = request.home;
        let transit_free = |count: &mut CheckCount, a: &[f64; 6], b: &[f64; 6]| {
            edge_free(scene, &request.hand_open, ArmPhase::Transit, params.transit_margin_m, params.edge_step_m, (a, b), count)
        };
        let seed = params.seed.wrapping_add(k as u64);
        let rrt = rrt_connect(home, pregrasp, &limits, (params.rrt_step_rad, params.rrt_max_samples, seed), |a, b| {
            transit_free(&mut count, a, b)
        })?;
        let Some(path) = rrt.path else {
            failure = blocked(format!("no transit path from home to the pre-grasp within {} RRT-Connect samples", rrt.samples));
            continue;
        };
        let path = shortcut(path, params.shortcut_attempts, seed, |a, b| transit_free(&mut count, a, b))?;
        let mut waypoints = path.clone();
        let mut phases = vec![PathPhase::Transit; path.len()];
        waypoints.extend(approach.iter().skip(1));
        phases.extend(std::iter::repeat_n(PathPhase::Approach, approach.len() - 1));
        waypoints.extend(lift.iter().skip(1));
        phases.extend(std::iter::repeat_n(PathPhase::Lift, lift.len() - 1));
        let speeds = scene.arm().speed_limits();
        let trajectory = Trajectory::new(&waypoints, &params.velocity_limits(speeds), &params.acceleration_limits(speeds));
        return Ok(MotionOutcome::Planned(Box::new(ArmMotion {
            trajectory,
            phases,
            grasp: *grasp,
            pregrasp_joints: pregrasp,
            rrt_samples: rrt.samples,
            configuration_checks: count.0,
            planning_s: started.elapsed().as_secs_f64(),
        })));
    }
    Ok(MotionOutcome::Failed(failure))
}
