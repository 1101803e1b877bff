//! A grasp run as an MCAP log for Foxglove: one topic per stage. The object's stages are in the
//! frame `object`; the arm's in the frame `world` (the KR5's base frame), with `object` placed in
//! it, so Foxglove can show everything in `world` (or everything but the arm in `object`).
//!
//! | topic | message | content |
//! |---|---|---|
//! | `/tf` | `foxglove.FrameTransforms` | at 0: `world` → `object` (the object's pose on the table) and `world` → `arm/<link>` for every KR5 + SDH link at home; with the planned hand `object` → every SDH link of the grasp; during the arm's motion `world` → `arm/<link>` every 1/30 s; during settling `object` → `sim/object` and `sim/<link>` |
//! | `/workcell/table` | `foxglove.SceneUpdate` | at 0: the table as a box in `world`; the KR5 + SDH links' collision primitives as boxes, each frame-locked to `arm/<link>` |
//! | `/scene/points` | `foxglove.PointCloud` | a scene's input (`grasp --scene`, a depth image) in `world`, field `role`: 0 other, 1 table, 2 the object picked |
//! | `/scene/table_plane` | `foxglove.SceneUpdate` | the table plane found, over its points' extent |
//! | `/object/points` | `foxglove.PointCloud` | O with fields `score_<task>` and `afforded` (A_t of the asked task) |
//! | `/object/voxels` | `foxglove.VoxelGrid` | VOXELIZE(O), field `occupancy` |
//! | `/detect/classification` | `affgrasp.Classification` | CO-CNN class scores and orientation bin |
//! | `/constraints/allowed` | `foxglove.PointCloud` | the planner's points with field `allowed` (O_t) |
//! | `/constraints/approach` | `foxglove.SceneUpdate` | a and the cone D; the grasp's approach e |
//! | `/planner/progress` | `affgrasp.PlannerProgress` | best O(γ) and its ε per iteration (at most 500 messages) |
//! | `/hand/links` | `foxglove.SceneUpdate` | the links' collision primitives as boxes, each in its link frame |
//! | `/grasp/contacts` | `foxglove.SceneUpdate` | the three contacts and their normals |
//! | `/arm/path` | `foxglove.SceneUpdate` | the palm's path (origin of `sdh_palm`) along the arm's trajectory, a line in `world` |
//! | `/sim/object` | `foxglove.PointCloud` | 2000 of the object's points in the moving frame `sim/object`, per frame |
//! | `/sim/settling` | `foxglove.SceneUpdate` | the simulated hand's links, in the moving frames `sim/<link>` |
//! | `/sim/verdict` | `foxglove.SceneUpdate` | held or dropped, with the drift, at the end |
//!
//! Stages are stamped one after another (0.1 s apart, progress 1 ms per message, the arm's motion
//! in trajectory time from `arm_start_ns()`, settling in simulated time from
//! [`settle_start_ns`]) so Foxglove's timeline plays the run in order. During the motion the hand
//! is open (the planned grasp opened by `open_rad`, as the motion planner moves it) until the
//! grasp waypoint (the last `Approach` one) and closed on the planned joints from there; the
//! object's frame stays where it rests. Without a motion (no grasp, or no path to it) only the
//! stamp-0 `/tf` and `/workcell/table` are written of the arm.

use crate::log_arm::{log_arm_motion, log_workcell, motion_of, to_ns, LogRobot};
use crate::log_scene::log_scene_cloud;
use crate::{GraspRun, Observation, PipelineError};
use affgrasp_core::Task;
use affgrasp_log::{
    Arrow, Classification as ClassMsg, Color, Cuboid, FrameTransform, Label, McapLogger, PlannerProgress, Polyline, SceneEntity,
    VoxelGridLayout,
};
use affgrasp_planner::PlannerRobot;
use affgrasp_robot::{KinematicModel, Primitive, Sdh};
use affgrasp_voxel::GRID;
use nalgebra::{Isometry3, Vector3};
use std::io::{Seek, Write};

const STAGE_NS: u64 = 100_000_000;
const PROGRESS_NS: u64 = 1_000_000;
const MAX_PROGRESS_MESSAGES: usize = 500;
/// The object's frame (the input's).
pub(crate) const FRAME: &str = "object";
/// Points of the object drawn per settling frame.
const SIM_POINTS: usize = 2000;

/// Writes everything `run` holds about `observation` into `log` (the caller finishes it): `robot`
/// is the pipeline's SDH, KR5 and workcell, and `open_rad` how far the hand is opened on the way
/// in (the physics check's [`affgrasp_sim::SettleParams::open_rad`]).
pub fn log_run<W: Write + Seek>(
    log: &mut McapLogger<W>,
    observation: &Observation,
    run: &GraspRun,
    robot: &PlannerRobot,
    open_rad: f64,
) -> Result<(), PipelineError> {
    let robot = LogRobot { sdh: &robot.sdh, arm: &robot.arm, workcell: &robot.workcell, open_rad };
    let robot = &robot;
    let sdh = robot.sdh;
    log_workcell(log, run, robot)?;
    if let Some(scene) = &observation.scene_cloud {
        log_scene_cloud(log, scene)?;
    }
    let points = observation.cloud.points();
    let afforded: Vec<f64> = run.detection.point_scores.iter().map(|s| f64::from(u8::from(s[run.task.index()] > run.epsilon))).collect();
    let scores: Vec<(String, Vec<f64>)> = Task::ALL
        .iter()
        .map(|t| (format!("score_{}", t.name()), run.detection.point_scores.iter().map(|s| f64::from(s[t.index()])).collect()))
        .collect();
    let mut fields: Vec<(&str, &[f64])> = scores.iter().map(|(n, s)| (n.as_str(), s.as_slice())).collect();
    fields.push(("afforded", &afforded));
    log.log_point_cloud("/object/points", 0, FRAME, points, &fields)?;

    let t = &run.detection.voxels.transform;
    let layout = VoxelGridLayout {
        corner: Isometry3::translation(t.origin.x, t.origin.y, t.origin.z),
        cell_size: Vector3::repeat(t.voxel_size),
        dims: [GRID; 3],
    };
    let mut occupancy = vec![0.0; layout.cell_count()];
    for v in run.detection.voxels.grid.occupied() {
        occupancy[layout.index(v)] = 1.0;
    }
    log.log_voxel_grid("/object/voxels", 0, FRAME, &layout, &[("occupancy", &occupancy)])?;

    let c = &run.classification;
    let class_msg = ClassMsg {
        class: c.class,
        class_scores: c.class_probabilities.iter().map(|&p| f64::from(p)).collect(),
        orientation: c.orientation,
    };
    log.log_classification("/detect/classification", STAGE_NS, &class_msg)?;

    let planner_points: Vec<_> = run.planner_points.iter().map(|&i| points[i]).collect();
    if !run.allowed.is_empty() {
        let allowed: Vec<f64> = run.allowed.iter().map(|&a| f64::from(u8::from(a))).collect();
        log.log_point_cloud("/constraints/allowed", 2 * STAGE_NS, FRAME, &planner_points, &[("allowed", &allowed)])?;
    }
    if let Some(d) = &run.approach {
        log.log_scene("/constraints/approach", 2 * STAGE_NS, &[approach_entity(observation, run, d)?])?;
    }
    if let Some(plan) = &run.plan {
        let stride = plan.progress.len().div_ceil(MAX_PROGRESS_MESSAGES).max(1);
        for (k, p) in plan.progress.iter().step_by(stride).enumerate() {
            let msg = PlannerProgress {
                iteration: p.iteration as u64,
                best_objective: p.best_objective,
                best_quality: p.best_epsilon,
                evaluations: p.evaluations as u64,
            };
            log.log_planner_progress("/planner/progress", 3 * STAGE_NS + k as u64 * PROGRESS_NS, &msg)?;
        }
    }
    if let Some(g) = run.grasp() {
        let t_hand = 3 * STAGE_NS + MAX_PROGRESS_MESSAGES as u64 * PROGRESS_NS + STAGE_NS;
        let poses = sdh.link_poses(&g.palm_pose, &g.joints)?;
        log.log_frame_transforms("/tf", t_hand, &link_transforms(sdh, &poses, ""))?;
        log.log_scene("/hand/links", t_hand, &hand_entities(sdh, ""))?;
        log.log_scene("/grasp/contacts", t_hand, &[contacts_entity(g)])?;
    }
    if let Some(motion) = motion_of(run) {
        log_arm_motion(log, robot, motion, arm_start_ns())?;
    }
    if let Some(report) = &run.settle {
        log_settling(log, observation, sdh, report, settle_start_ns(run))?;
    }
    Ok(())
}

/// The settling simulation over simulated time: the hand links and the object as frames under
/// `sim/`, the object's points drawn in `sim/object`, and the verdict as a label.
fn log_settling<W: Write + Seek>(
    log: &mut McapLogger<W>,
    observation: &Observation,
    sdh: &Sdh,
    report: &affgrasp_sim::SettleReport,
    start: u64,
) -> Result<(), PipelineError> {
    let stamp = |t_s: f64| start.saturating_add(to_ns(t_s));
    let all = observation.cloud.points();
    let stride = all.len().div_ceil(SIM_POINTS).max(1);
    let shown: Vec<_> = all.iter().step_by(stride).copied().collect();
    for (k, frame) in report.frames.iter().enumerate() {
        let t = stamp(frame.t_s);
        let mut transforms = vec![FrameTransform { parent: FRAME.into(), child: "sim/object".into(), pose: frame.object }];
        transforms.extend(frame.links.iter().map(|l| FrameTransform {
            parent: FRAME.into(),
            child: format!("sim/{}", l.name),
            pose: l.pose,
        }));
        log.log_frame_transforms("/tf", t, &transforms)?;
        // Re-sent with every frame: a point cloud is drawn where its frame was at its stamp.
        log.log_point_cloud("/sim/object", t, "sim/object", &shown, &[])?;
        if k == 0 {
            log.log_scene("/sim/settling", t, &hand_entities(sdh, "sim/"))?;
        }
    }
    let end = stamp(report.frames.last().map_or(0.0, |f| f.t_s));
    let verdict = SceneEntity {
        id: "verdict".into(),
        frame_id: "sim/object".into(),
        frame_locked: true,
        labels: vec![Label {
            position: nalgebra::Point3::new(0.0, 0.0, 0.0),
            text: format!(
                "{}: drift {:.1} mm, rotation {:.1}°",
                if report.success { "held" } else { "dropped" },
                report.drift_m * 1e3,
                report.rotation_deg
            ),
            font_size: 0.02,
            color: if report.success { Color::rgb(0.2, 1.0, 0.2) } else { Color::rgb(1.0, 0.2, 0.2) },
        }],
        ..SceneEntity::default()
    };
    log.log_scene("/sim/verdict", end, &[verdict])?;
    Ok(())
}

/// The stamp at which the arm's motion starts (after the planner's stages and the planned hand).
pub(crate) fn arm_start_ns() -> u64 {
    3 * STAGE_NS + MAX_PROGRESS_MESSAGES as u64 * PROGRESS_NS + 2 * STAGE_NS
}

/// The stamp from which `run`'s settling simulation is logged: after the arm's motion (its
/// trajectory's duration and a stage's gap) when the run has one, else where the motion would
/// start.
pub fn settle_start_ns(run: &GraspRun) -> u64 {
    match motion_of(run) {
        Some((m, _)) => arm_start_ns().saturating_add(to_ns(m.trajectory.duration())).saturating_add(STAGE_NS),
        None => arm_start_ns(),
    }
}

/// `object` → `<prefix><link>` for every link.
pub(crate) fn link_transforms(sdh: &Sdh, poses: &[Isometry3<f64>], prefix: &str) -> Vec<FrameTransform> {
    sdh.model()
        .links()
        .iter()
        .zip(poses)
        .map(|(l, p)| FrameTransform { parent: FRAME.into(), child: format!("{prefix}{}", l.name), pose: *p })
        .collect()
}

/// Each SDH link's collision primitives as grey boxes in the link's frame `<prefix><link>`.
pub(crate) fn hand_entities(sdh: &Sdh, prefix: &str) -> Vec<SceneEntity> {
    link_entities(sdh.model(), prefix, Color { r: 0.7, g: 0.7, b: 0.75, a: 0.8 })
}

/// Each link's collision primitives of `model` as boxes of `color`, frame-locked to the link's
/// frame `<prefix><link>` (links without collision shapes are left out).
pub(crate) fn link_entities(model: &KinematicModel, prefix: &str, color: Color) -> Vec<SceneEntity> {
    model
        .links()
        .iter()
        .filter(|l| !l.collision.is_empty())
        .map(|l| SceneEntity {
            id: format!("{prefix}{}", l.name),
            frame_id: format!("{prefix}{}", l.name),
            frame_locked: true,
            cuboids: l
                .collision
                .iter()
                .map(|s| {
                    let size = match s.primitive {
                        Primitive::Box { half_extents } => 2.0 * half_extents,
                        Primitive::Cylinder { radius, half_length } => Vector3::new(2.0 * radius, 2.0 * radius, 2.0 * half_length),
                        Primitive::Capsule { radius, half_length } => {
                            Vector3::new(2.0 * radius, 2.0 * radius, 2.0 * (half_length + radius))
                        }
                        Primitive::Sphere { radius } => Vector3::repeat(2.0 * radius),
                    };
                    Cuboid { pose: s.origin, size, color }
                })
                .collect(),
            ..SceneEntity::default()
        })
        .collect()
}

fn approach_entity(
    observation: &Observation,
    run: &GraspRun,
    d: &affgrasp_constraints::ApproachConstraint,
) -> Result<SceneEntity, PipelineError> {
    let (lo, hi) = observation.cloud.aabb().unwrap_or((nalgebra::Point3::origin(), nalgebra::Point3::origin()));
    let centre = nalgebra::center(&lo, &hi);
    let size = (hi - lo).norm().max(0.05);
    let a = d.direction.into_inner();
    // The hand comes from outside along a: the arrow ends at the object's centre.
    let tail = centre - a * size;
    let orange = Color::rgb(1.0, 0.5, 0.0);
    let mut entity = SceneEntity {
        id: "approach".into(),
        frame_id: FRAME.into(),
        arrows: vec![Arrow {
            tail,
            direction: a * size * 0.8,
            shaft_diameter: size * 0.02,
            head_length: size * 0.1,
            head_diameter: size * 0.05,
            color: orange,
        }],
        lines: vec![Polyline::cone(tail, a, d.tolerance_deg.to_radians(), size * 0.6, 24, size * 0.005, Color { a: 0.5, ..orange })?],
        labels: vec![Label {
            position: tail,
            text: format!("a, D (θ = {:.0}°)", d.tolerance_deg),
            font_size: size * 0.05,
            color: Color::rgb(1.0, 1.0, 1.0),
        }],
        ..SceneEntity::default()
    };
    if let Some(g) = run.grasp() {
        let e = g.approach.into_inner();
        let palm = nalgebra::Point3::from(g.palm_pose.translation.vector);
        entity.arrows.push(Arrow {
            tail: palm - e * size * 0.5,
            direction: e * size * 0.5,
            shaft_diameter: size * 0.015,
            head_length: size * 0.08,
            head_diameter: size * 0.04,
            color: Color::rgb(0.2, 0.8, 1.0),
        });
    }
    Ok(entity)
}

fn contacts_entity(g: &affgrasp_planner::Grasp) -> SceneEntity {
    let green = Color::rgb(0.1, 0.9, 0.2);
    SceneEntity {
        id: "contacts".into(),
        frame_id: FRAME.into(),
        arrows: g
            .targets
            .iter()
            .map(|c| Arrow {
                tail: c.position,
                direction: c.normal.into_inner() * 0.03,
                shaft_diameter: 0.002,
                head_length: 0.008,
                head_diameter: 0.005,
                color: green,
            })
            .collect(),
        cuboids: g
            .targets
            .iter()
            .map(|c| Cuboid {
                pose: Isometry3::translation(c.position.x, c.position.y, c.position.z),
                size: Vector3::repeat(0.006),
                color: green,
            })
            .collect(),
        ..SceneEntity::default()
    }
}
