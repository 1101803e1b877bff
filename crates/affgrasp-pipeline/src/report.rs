//! [`GraspReport`]: one grasp query as a typed, versioned document — the single source of
//! `affgrasp grasp --json`, `demo`'s table, the benchmarks' rows and Python's result objects
//! (its fields are documented for users in `docs/grasp-json.md`).

use crate::{GraspRun, View};
use affgrasp_core::{ObjectClass, Task};
use affgrasp_motion::MotionOutcome;
use affgrasp_robot::{HandJoints, Opening};
use affgrasp_sim::{PhaseResult, SettleReport};
use nalgebra::Vector3;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Version of [`GraspReport`]'s JSON (bumped on any change of its keys or their meaning).
pub const GRASP_REPORT_VERSION: u32 = 8;

/// `value` as JSON with its keys in sorted order (through a `serde_json::Value`), one line or
/// pretty: every report affgrasp writes is serialised this way, so documents diff stably and
/// numbers print alike everywhere.
pub fn sorted_json<T: Serialize>(value: &T, pretty: bool) -> String {
    let value = serde_json::to_value(value).expect("reports are plain data");
    if pretty { serde_json::to_string_pretty(&value) } else { serde_json::to_string(&value) }.expect("a JSON value serialises")
}

/// How a query was asked: what [`GraspReport`] records of its input.
#[derive(Debug, Clone, Copy)]
pub struct GraspRequest<'a> {
    /// The file read, if the object came from one.
    pub input: Option<&'a Path>,
    /// The task.
    pub task: Task,
    /// How the object was observed (a full view carries its own sampling seed).
    pub view: View,
    /// The planner's seed. The CLI and Python sample a full view with the same seed
    /// ([`View::full`]`(seed)`), and the report records only this one.
    pub seed: u64,
    /// The MCAP log written, if any.
    pub log: Option<&'a Path>,
    /// Where the object rests on the table (`None`: the workcell's default).
    pub placement: Option<affgrasp_robot::ObjectPlacement>,
}

/// One grasp query, from its input to the physics check. Serialised by [`Self::to_json`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GraspReport {
    /// [`GRASP_REPORT_VERSION`].
    pub version: u32,
    /// The file read (`None` for an object given in memory).
    pub input: Option<PathBuf>,
    /// The task asked.
    pub task: Task,
    /// Whether the object was seen in a partial view.
    pub partial: bool,
    /// The partial view's viewpoint seed.
    pub view_seed: Option<u64>,
    /// Seed of the surface sampling and of the planner.
    pub seed: u64,
    /// Whether a grasp was found.
    pub found: bool,
    /// `found`, or why no grasp came out ([`GraspRun::reason`]).
    pub reason: String,
    /// The CO-CNN's class.
    pub class: ObjectClass,
    /// Its calibrated probability ([`crate::PipelineConfig::class_calibration`]).
    pub class_probability: f32,
    /// The class's probability is below [`crate::PipelineConfig::uncertain_class_below`]: the
    /// grasp was planned for a class the CO-CNN is not sure of (see [`Self::runner_up_class`]).
    pub class_uncertain: bool,
    /// The second most probable class.
    pub runner_up_class: ObjectClass,
    /// Its calibrated probability.
    pub runner_up_probability: f32,
    /// The CO-CNN's orientation bin about z (0..36).
    pub orientation_bin: usize,
    /// The bin's angle (degrees).
    pub orientation_deg: f64,
    /// The orientation with its 180° ambiguity made explicit: the bin read and the best bin of the
    /// opposite half circle, each with its half's probability (empty for a rotationally symmetric
    /// class).
    pub orientation_candidates: Vec<OrientationCandidateReport>,
    /// The affordance threshold ε used for A_t ([`GraspRun::epsilon`]).
    pub affordance_threshold: f32,
    /// Planner points that afford the task (A_t).
    pub afforded_points: usize,
    /// Planner points the fingers may touch (O_t).
    pub allowed_points: usize,
    /// Points handed to the planner.
    pub planner_points: usize,
    /// The grasp's Ferrari–Canny ε.
    pub epsilon: Option<f64>,
    /// Whether every contact lies in O_t.
    pub contacts_in_allowed_region: Option<bool>,
    /// ∠(a, e) in degrees.
    pub approach_error_deg: Option<f64>,
    /// How far D was tilted down from the nominal approach a because the arm could not execute
    /// it with the object resting on the table (degrees; 0: not tilted).
    pub approach_tilt_deg: f64,
    /// Whether the KR5 reaches the grasp along a planned collision-free motion ([`ArmReport::reachable`]).
    pub arm_reachable: Option<bool>,
    /// The arm: where the object rests, and with a grasp its configuration and timed motion.
    pub arm: ArmReport,
    /// The object's mass properties the grasp was checked against (`None` when the class does
    /// not afford the task).
    pub load: Option<LoadReport>,
    /// The grasp itself.
    pub grasp: Option<GraspPose>,
    /// The physics check.
    pub settle: Option<SettleSummary>,
    /// The candidates simulated (simulation in the loop), in order, the returned grasp last.
    pub physics_trials: Vec<crate::PhysicsTrial>,
    /// What cleaning did to a bare input cloud (`None` for a mesh, or a cloud with normals).
    pub cleaning: Option<crate::CloudCleaning>,
    /// The table and the object picked, when the input was a scene.
    pub scene: Option<crate::SceneReport>,
    /// The MCAP log written.
    pub log: Option<PathBuf>,
    /// Seconds per stage.
    pub timings_s: ReportTimings,
}

/// One reading of the z-orientation ([`affgrasp_detect::OrientationCandidate`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OrientationCandidateReport {
    /// The bin (0..36).
    pub bin: usize,
    /// Its angle (degrees).
    pub deg: f64,
    /// The probability of the half circle it stands for.
    pub probability: f32,
}

/// g = (φ, T) with its contacts, in the object frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GraspPose {
    /// φ in [`HandJoints::NAMES`] order (radians).
    pub joints_rad: [f64; 7],
    /// [`HandJoints::NAMES`].
    pub joint_names: [&'static str; 7],
    /// T's translation: the palm's position (metres).
    pub palm_position_m: [f64; 3],
    /// T's rotation as a unit quaternion (x, y, z, w).
    pub palm_quaternion_xyzw: [f64; 4],
    /// e: the palm normal, the direction the hand moves in.
    pub approach: [f64; 3],
    /// γ*: the three contacts in finger order (finger 1, finger 2, thumb).
    pub contacts: Vec<ContactReport>,
    /// R: the fingertip IK residual (metres).
    pub ik_residual_m: f64,
    /// O(γ*) of Eq. 5.
    pub objective: f64,
    /// The largest fraction of the finger drives' torque limits that holding the object's weight
    /// takes while the arm lifts and carries it (at most 1: the planner's hold check).
    pub drive_load: Option<f64>,
}

/// The object's mass properties as the planner and the physics check use them (object frame).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoadReport {
    /// Mass (kg): the density over the convex decomposition's volume, or the user's mass.
    pub mass_kg: f64,
    /// Centre of mass (metres).
    pub center_of_mass_m: [f64; 3],
    /// Inertia about the centre of mass (kg·m², row-major).
    pub inertia_kg_m2: [[f64; 3]; 3],
    /// The density used (kg/m³).
    pub density_kg_m3: f64,
    /// Volume of the convex parts (m³).
    pub volume_m3: f64,
}

/// The KR5's part of a query.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ArmReport {
    /// Where the object rests on the table.
    pub object_pose: PlacementReport,
    /// The arm reaches the grasp collision-free and a collision-free motion home → pre-grasp →
    /// grasp → lift was planned (`false` without a grasp).
    pub reachable: bool,
    /// Why the motion failed, when a grasp was found but no motion to it; without a grasp
    /// because the arm reaches none of those found, why it does not reach the one it came
    /// nearest (its deepest contact: link, what it meets, depth).
    pub reason: Option<String>,
    /// The closed-form IK branch at the grasp, e.g. `front/elbow-up/wrist-positive`.
    pub ik_branch: Option<String>,
    /// How the hand opens on the way in and closes from (with a grasp): `full` (every flexion
    /// joint), `distal` (the fingertips only, the proximal links at their grasp values) or
    /// `narrow` (the fingertips turned out 20°): the first of [`Opening::LADDER`] with which the
    /// opened hand, its closing and the pre-grasp are clear (with physics in the loop, the first
    /// of those with which the grasp held).
    pub hand_opening: Option<Opening>,
    /// A1 … A6 at the grasp (radians).
    pub joints: Option<[f64; 6]>,
    /// The timed waypoints from home to the lifted object.
    pub path: Vec<PathPointReport>,
    /// Summed joint-space length of the path (radians, Euclidean).
    pub path_length_rad: Option<f64>,
    /// Duration of the timed path (s), stops at every waypoint included.
    pub duration_s: Option<f64>,
    /// Seconds spent planning the motion (wall clock, like `timings_s`).
    pub planning_s: Option<f64>,
}

/// An object placement on the table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlacementReport {
    /// World x of the object frame (metres).
    pub x_m: f64,
    /// World y of the object frame (metres).
    pub y_m: f64,
    /// Turn about +z (degrees).
    pub yaw_deg: f64,
}

/// One timed waypoint of the arm's path.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PathPointReport {
    /// Time since the motion began (s).
    pub t: f64,
    /// A1 … A6 (radians).
    pub joints: [f64; 6],
    /// `transit`, `approach` or `lift`: the part of the motion this waypoint ends.
    pub phase: affgrasp_motion::PathPhase,
}

/// One fingertip contact.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContactReport {
    /// Index into the observed cloud.
    pub point_index: usize,
    /// Where the fingertip touches (metres).
    pub position_m: [f64; 3],
    /// The surface's outward normal there.
    pub normal: [f64; 3],
}

/// What the physics check found (the whole [`SettleReport`] less its frames and forces).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SettleSummary {
    /// Held through every phase.
    pub success: bool,
    /// The largest drift of the object in the palm frame after closing (metres).
    pub drift_m: f64,
    /// The largest rotation of the object relative to the palm after closing (degrees).
    pub rotation_deg: f64,
    /// Fingers pushing on the object at the end of closing.
    pub fingers_in_contact: usize,
    /// The simulated object's mass (kg).
    pub object_mass_kg: f64,
    /// Each phase's result, in order.
    pub phases: Vec<PhaseResult>,
    /// The lift off the table: raised ≥ 8 cm and kept in the hand (the protocol's `success`
    /// also needs every later phase).
    pub lift: Option<affgrasp_sim::LiftResult>,
}

/// Seconds per stage of one query (wall clock; the only part of a report that depends on the
/// machine).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct ReportTimings {
    /// Loading the networks (0 when they were loaded before the query).
    pub load: f64,
    /// Reading and observing the input.
    pub observe: f64,
    /// VOXELIZE.
    pub voxelize: f64,
    /// The AFF-CNN over the sliding windows.
    pub detect: f64,
    /// The CO-CNN.
    pub classify: f64,
    /// O_t and D.
    pub constraints: f64,
    /// The planner, the arm's motion planning included.
    pub plan: f64,
    /// Of that, the arm's reach checks and motion planning.
    pub motion: f64,
    /// The physics check.
    pub settle: f64,
    /// Writing the MCAP log.
    pub log: f64,
    /// The whole query.
    pub total: f64,
}

impl GraspReport {
    /// The report of `run`, asked as `request`; `observe_s`, `log_s` and `total_s` are the
    /// caller's clock (the pipeline times the stages in between).
    pub fn new(request: &GraspRequest<'_>, run: &GraspRun, observe_s: f64, log_s: f64, total_s: f64) -> Self {
        let c = &run.classification;
        let (runner_up_class, runner_up_probability) = c.runner_up();
        let g = run.grasp();
        let t = &run.timings;
        GraspReport {
            version: GRASP_REPORT_VERSION,
            input: request.input.map(Path::to_path_buf),
            task: request.task,
            partial: request.view.view_seed().is_some(),
            view_seed: request.view.view_seed(),
            seed: request.seed,
            found: g.is_some(),
            reason: run.reason(),
            class: c.class,
            class_probability: c.class_probabilities[c.class.index()],
            class_uncertain: run.class_uncertain,
            runner_up_class,
            runner_up_probability,
            orientation_bin: c.orientation.index(),
            orientation_deg: c.orientation.index() as f64 * 10.0,
            orientation_candidates: c
                .orientation_candidates()
                .into_iter()
                .flatten()
                .map(|o| OrientationCandidateReport { bin: o.bin.index(), deg: o.bin.index() as f64 * 10.0, probability: o.probability })
                .collect(),
            affordance_threshold: run.epsilon,
            afforded_points: run.affords.iter().filter(|&&x| x).count(),
            allowed_points: run.allowed.iter().filter(|&&x| x).count(),
            planner_points: run.planner_points.len(),
            epsilon: g.map(|g| g.epsilon),
            contacts_in_allowed_region: run.contacts_in_allowed_region(),
            approach_error_deg: run.approach_error_deg(),
            approach_tilt_deg: run.approach_tilt_deg,
            arm_reachable: g.map(|_| run.arm_motion().is_some()),
            arm: ArmReport::of(run),
            load: run.load.as_ref().map(|m| LoadReport {
                mass_kg: m.mass_kg,
                center_of_mass_m: xyz(&m.center_of_mass.coords),
                inertia_kg_m2: m.inertia_kg_m2,
                density_kg_m3: m.density_kg_m3,
                volume_m3: m.volume_m3,
            }),
            grasp: GraspPose::of(run),
            settle: run.settle.as_ref().map(SettleSummary::of),
            physics_trials: run.physics_trials.clone(),
            cleaning: run.cleaning.clone(),
            scene: run.scene.clone(),
            log: request.log.map(Path::to_path_buf),
            timings_s: ReportTimings {
                load: 0.0,
                observe: observe_s,
                voxelize: t.voxelize_s,
                detect: t.detect_s,
                classify: t.classify_s,
                constraints: t.constraints_s,
                plan: t.plan_s,
                motion: t.motion_s,
                settle: t.settle_s,
                log: log_s,
                total: total_s,
            },
        }
    }

    /// Whether the physics check lifted the object off the table and kept it in the hand (`false`
    /// without a grasp).
    pub fn lifted(&self) -> bool {
        self.settle.as_ref().and_then(|s| s.lift).is_some_and(|l| l.success)
    }

    /// Whether the physics check held the object through the whole protocol (`false` without a grasp).
    pub fn held(&self) -> bool {
        self.settle.as_ref().is_some_and(|s| s.success)
    }

    /// One line of JSON, keys in sorted order so that documents diff stably.
    pub fn to_json(&self) -> String {
        sorted_json(self, false)
    }
}

impl ReportTimings {
    /// Every stage but the total, in pipeline order, with its name as the JSON has it.
    pub fn stages(&self) -> [(&'static str, f64); 9] {
        // `motion` is part of `plan`, so it is not a stage of its own here.
        [
            ("load", self.load),
            ("observe", self.observe),
            ("voxelize", self.voxelize),
            ("detect", self.detect),
            ("classify", self.classify),
            ("constraints", self.constraints),
            ("plan", self.plan),
            ("settle", self.settle),
            ("log", self.log),
        ]
    }
}

impl GraspPose {
    fn of(run: &GraspRun) -> Option<Self> {
        let g = run.grasp()?;
        let q = g.palm_pose.rotation.quaternion();
        Some(GraspPose {
            joints_rad: g.joints.to_array(),
            joint_names: HandJoints::NAMES,
            palm_position_m: xyz(&g.palm_pose.translation.vector),
            palm_quaternion_xyzw: [q.i, q.j, q.k, q.w],
            approach: xyz(&g.approach.into_inner()),
            contacts: g
                .targets
                .iter()
                .zip(g.contacts)
                .map(|(t, i)| ContactReport {
                    point_index: run.planner_points[i],
                    position_m: xyz(&t.position.coords),
                    normal: xyz(&t.normal.into_inner()),
                })
                .collect(),
            ik_residual_m: g.residual,
            objective: g.objective,
            drive_load: g.drive_load,
        })
    }
}

impl SettleSummary {
    fn of(s: &SettleReport) -> Self {
        SettleSummary {
            success: s.success,
            drift_m: s.drift_m,
            rotation_deg: s.rotation_deg,
            fingers_in_contact: s.fingers_in_contact,
            object_mass_kg: s.object_mass_kg,
            phases: s.phases.clone(),
            lift: s.lift,
        }
    }
}

impl ArmReport {
    fn of(run: &GraspRun) -> Self {
        let p = &run.placement;
        let mut report = ArmReport {
            object_pose: PlacementReport { x_m: p.x_m, y_m: p.y_m, yaw_deg: p.yaw_deg },
            reachable: false,
            reason: None,
            ik_branch: None,
            hand_opening: None,
            joints: None,
            path: Vec::new(),
            path_length_rad: None,
            duration_s: None,
            planning_s: None,
        };
        let Some(grasp) = run.grasp() else {
            report.reason = run.plan.as_ref().and_then(|p| p.outcome.arm_miss()).map(ToString::to_string);
            return report;
        };
        report.hand_opening = Some(grasp.arm.opening);
        match &run.motion {
            None => report.reason = Some("no arm configuration reaches the grasp without collision".into()),
            Some(MotionOutcome::Failed(f)) => report.reason = Some(f.to_string()),
            Some(MotionOutcome::Planned(m)) => {
                report.reachable = true;
                report.ik_branch = Some(m.grasp.branch.to_string());
                report.joints = Some(m.grasp.joints);
                report.path = m
                    .trajectory
                    .points()
                    .iter()
                    .zip(&m.phases)
                    .map(|(p, phase)| PathPointReport { t: p.t, joints: p.joints, phase: *phase })
                    .collect();
                report.path_length_rad = Some(m.trajectory.length_rad());
                report.duration_s = Some(m.trajectory.duration());
                report.planning_s = Some(m.planning_s);
            }
        }
        report
    }
}

fn xyz(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}
