//! The pipeline: load once, then observe → detect and classify → constrain → plan → settle.

use crate::motion::{arm_scene, motion_to, table_grasp};
use crate::threshold::{avoid_threshold, AvoidFractions};
use crate::{
    class_prior, ClassCalibrationFile, CloudCleaning, Observation, PipelineConfig, PipelineError, ThresholdFile, CLASS_CALIBRATION_FILE,
    THRESHOLD_FILE,
};
use affgrasp_cnn::CnnModel;
use affgrasp_constraints::{psi, ApproachConstraint, Preference};
use affgrasp_core::{Cancel, Task};
use affgrasp_detect::{accumulate_scores_given_class, classify, window_probabilities, AffordanceScores, Classification};
use affgrasp_geometry::{Point, PointCloud};
use affgrasp_motion::MotionOutcome;
use affgrasp_planner::{
    plan_with, Acceptance, ArmCheck, Grasp, GraspProblem, ObjectLoad, PlanOutcome, PlanReport, PlannerError, PlannerRobot,
};
use affgrasp_robot::{ObjectPlacement, Opening};
use affgrasp_sim::{object_mass, ObjectMass, SettleParams, SettleReport, SimObject, TableGrasp};
use affgrasp_voxel::{voxelize, Voxelization};
use nalgebra::Isometry3;
use rayon::prelude::*;
use serde::Serialize;
use std::path::Path;
use std::time::Instant;

/// The loaded networks, robot and parameters. Load once, query many times; every query is
/// deterministic in its seed (the planner's budget counts work, not seconds).
#[derive(Debug, Clone)]
pub struct Pipeline {
    aff: CnnModel,
    co: CnnModel,
    robot: PlannerRobot,
    config: PipelineConfig,
}

/// Algorithm 1, lines 1–11 on one cloud.
#[derive(Debug, Clone)]
pub struct Detection {
    /// VOXELIZE(O): the grid and the transform GET-VOXEL uses.
    pub voxels: Voxelization,
    /// `score(v, t)` per voxel: Eq. 3–4 with every window's distribution corrected by the
    /// object's class ([`crate::class_prior`]).
    pub scores: AffordanceScores,
    /// `score(GET-VOXEL(p), ·)` per point of the cloud, in task order.
    pub point_scores: Vec<[f32; 5]>,
}

impl Detection {
    /// A_t(p) = score(GET-VOXEL(p), t) > ε, per point of the detected cloud.
    pub fn afforded(&self, task: Task, epsilon: f32) -> Vec<bool> {
        self.point_scores.iter().map(|s| s[task.index()] > epsilon).collect()
    }
}

/// Seconds spent in each stage of [`Pipeline::grasp`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct StageTimings {
    /// VOXELIZE (line 1).
    pub voxelize_s: f64,
    /// The AFF-CNN over the sliding windows and the scores (lines 2–8).
    pub detect_s: f64,
    /// The CO-CNN (lines 12–13).
    pub classify_s: f64,
    /// A_t, O_t and D (lines 9–11, 14–15), and the object's decomposition for its load and,
    /// with the physics check, its preparation for simulation.
    pub constraints_s: f64,
    /// The planner (line 16), the arm's motion planning included.
    pub plan_s: f64,
    /// Of that, planning the arm's motion (every candidate offered).
    pub motion_s: f64,
    /// The physics check; 0 when nothing was settled.
    pub settle_s: f64,
    /// The whole query.
    pub total_s: f64,
}

/// Everything one grasp query produced.
#[derive(Debug, Clone)]
pub struct GraspRun {
    /// The task asked.
    pub task: Task,
    /// The affordance threshold used for A_t: the task's configured ε, or for ψ = −1 higher where an
    /// avoided part would otherwise cover the object and lower where it would be missing (see
    /// [`PipelineConfig::min_allowed_fraction`] and [`PipelineConfig::min_avoided_fraction`]).
    pub epsilon: f32,
    /// Algorithm 1, lines 1–8.
    pub detection: Detection,
    /// The CO-CNN's class and orientation, the class probabilities calibrated.
    pub classification: Classification,
    /// Whether the class's calibrated probability is below
    /// [`PipelineConfig::uncertain_class_below`]: the run planned for a class it is not sure of.
    pub class_uncertain: bool,
    /// Indices into the observed cloud of the points handed to the planner.
    pub planner_points: Vec<usize>,
    /// A_t per planner point.
    pub affords: Vec<bool>,
    /// O_t per planner point (empty when the class does not afford the task; all `true`
    /// without constraints).
    pub allowed: Vec<bool>,
    /// D (`None` when the class does not afford the task, or without constraints); tilted
    /// when [`Self::approach_tilt_deg`] is not 0.
    pub approach: Option<ApproachConstraint>,
    /// How far D was tilted down from the nominal a (degrees, 0 or a multiple of θ; see
    /// [`affgrasp_planner::PlannerParams::approach_tilt_steps`]).
    pub approach_tilt_deg: f64,
    /// Where the object rests on the table.
    pub placement: ObjectPlacement,
    /// The object frame's pose in the world (robot base) frame.
    pub object_pose: Isometry3<f64>,
    /// The arm's motion to the grasp (`None` without a grasp, or when the arm was checked only at
    /// the end and cannot reach it).
    pub motion: Option<MotionOutcome>,
    /// The object's mass properties the planner checked the grasp's hold against, estimated from
    /// the observed surface ([`Observation::collision_mesh`]) as the physics check computes
    /// them (`None` when the class does not afford the task).
    pub load: Option<ObjectMass>,
    /// The planner's report (`None` when the class does not afford the task).
    pub plan: Option<PlanReport>,
    /// The physics check of the grasp ([`Pipeline::grasp`] with a grasp found; else `None`).
    pub settle: Option<SettleReport>,
    /// Every candidate [`Pipeline::grasp`] checked in physics, in the planner's order, the one
    /// returned last ([`PipelineConfig::physics_candidates`]; empty for [`Pipeline::plan`]).
    pub physics_trials: Vec<PhysicsTrial>,
    /// What cleaning did to the input cloud ([`Observation::cleaning`]).
    pub cleaning: Option<CloudCleaning>,
    /// The scene the object was cut from ([`Observation::scene`]).
    pub scene: Option<crate::SceneReport>,
    /// Seconds per stage.
    pub timings: StageTimings,
}

/// One candidate grasp checked in physics (simulation in the loop).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhysicsTrial {
    /// Which grasp it simulated: 0 for the first, counted in the planner's order (a grasp
    /// simulated with several openings has a trial for each, with one number).
    pub candidate: usize,
    /// Its Ferrari–Canny ε.
    pub epsilon: f64,
    /// How the hand opened on the way in (a grasp the arm reaches with several openings is
    /// simulated with each in [`Opening::LADDER`] order until one holds).
    pub hand_opening: Opening,
    /// Held through the whole protocol.
    pub held: bool,
    /// Lifted off the table and kept in the hand.
    pub lifted: bool,
    /// The first phase it did not hold through (`None` when held): `"close"`, `"lift"`,
    /// `"gravity -z"`, `"shake"`, ….
    pub failed_phase: Option<&'static str>,
}

impl PhysicsTrial {
    fn of(candidate: usize, grasp: &Grasp, report: &SettleReport) -> Self {
        PhysicsTrial {
            candidate,
            epsilon: grasp.epsilon,
            hand_opening: grasp.arm.opening,
            held: report.success,
            lifted: report.lift.is_some_and(|l| l.success),
            failed_phase: report.phases.iter().find(|p| !p.held).map(|p| p.name).filter(|_| !report.success),
        }
    }
}

impl GraspRun {
    /// The planned grasp, if one was found.
    pub fn grasp(&self) -> Option<&Grasp> {
        self.plan.as_ref().and_then(|p| p.outcome.grasp())
    }

    /// `found`, or why no grasp came out.
    pub fn reason(&self) -> String {
        match &self.plan {
            None => format!("the detected class {} does not afford {}", self.classification.class, self.task),
            Some(p) => match (&p.outcome, &self.motion) {
                (outcome, _) if outcome.grasp().is_none() && !self.physics_trials.is_empty() => format!(
                    "no grasp held: none of the {} candidates the arm reaches held in the physics check, in {} simulations (the last failed at {})",
                    self.physics_trials.last().map_or(0, |t| t.candidate + 1),
                    self.physics_trials.len(),
                    self.physics_trials.last().and_then(|t| t.failed_phase).unwrap_or("no phase")
                ),
                (PlanOutcome::WeakHold { least_load, .. }, _) => {
                    let mass = self.load.map_or(f64::NAN, |l| l.mass_kg);
                    let least = if least_load.is_finite() {
                        format!("the least any needs is {:.0} % of their torque limits", 100.0 * least_load)
                    } else {
                        "no contact forces within the friction cones balance it".into()
                    };
                    format!("{} ({mass:.2} kg, lifted and carried): {least}", p.outcome.reason())
                }
                (PlanOutcome::AllCandidatesRejected { .. }, Some(MotionOutcome::Failed(f))) => {
                    format!("all candidates rejected; the last: {f}")
                }
                (PlanOutcome::AllCandidatesRejected { rejections }, _) => format!("{} ({rejections})", p.outcome.reason()),
                (outcome, _) => match outcome.arm_miss() {
                    Some(miss) => format!("{}; the nearest: {miss}", outcome.reason()),
                    None => outcome.reason().to_string(),
                },
            },
        }
    }

    /// The arm's planned motion, if there is one.
    pub fn arm_motion(&self) -> Option<&affgrasp_motion::ArmMotion> {
        match &self.motion {
            Some(MotionOutcome::Planned(m)) => Some(m),
            _ => None,
        }
    }

    /// Whether every contact of the grasp lies in O_t.
    pub fn contacts_in_allowed_region(&self) -> Option<bool> {
        self.grasp().map(|g| g.contacts.iter().all(|&i| self.allowed[i]))
    }

    /// ∠(a, e) in degrees between D's axis and the grasp's approach.
    pub fn approach_error_deg(&self) -> Option<f64> {
        let (g, d) = (self.grasp()?, self.approach.as_ref()?);
        d.angle_error_deg(&g.approach.into_inner()).ok()
    }
}

impl Pipeline {
    /// Loads `aff_cnn.json`, `co_cnn.json`, [`THRESHOLD_FILE`] and [`CLASS_CALIBRATION_FILE`] from
    /// `weights_dir`, and the
    /// bundled robot.
    pub fn load(weights_dir: &Path) -> Result<Self, PipelineError> {
        let model = |name: &str| {
            let path = weights_dir.join(name);
            CnnModel::load(&path).map_err(|source| PipelineError::Model { path, source })
        };
        let threshold = ThresholdFile::read(&weights_dir.join(THRESHOLD_FILE))?;
        let calibration = ClassCalibrationFile::read(&weights_dir.join(CLASS_CALIBRATION_FILE))?;
        let config = PipelineConfig {
            affordance_thresholds: threshold.epsilon,
            class_calibration: calibration.calibration()?,
            ..PipelineConfig::default()
        };
        Self::new(model("aff_cnn.json")?, model("co_cnn.json")?, config)
    }

    /// The weights compiled into the library (those of `assets/weights` at build time).
    pub fn bundled() -> Result<Self, PipelineError> {
        let (aff, co, config) = crate::bundled::bundled_parts()?;
        Self::new(aff, co, config)
    }

    /// A pipeline over the given networks (checked when first used) and parameters.
    pub fn new(aff: CnnModel, co: CnnModel, config: PipelineConfig) -> Result<Self, PipelineError> {
        config.validate()?;
        Ok(Pipeline { aff, co, robot: PlannerRobot::new()?, config })
    }

    /// The parameters every query uses.
    pub fn config(&self) -> &PipelineConfig {
        &self.config
    }

    /// The same networks and robot with other parameters (checked).
    pub fn with_config(&self, config: PipelineConfig) -> Result<Self, PipelineError> {
        config.validate()?;
        Ok(Pipeline { config, ..self.clone() })
    }

    /// Replaces the parameters (checked).
    pub fn set_config(&mut self, config: PipelineConfig) -> Result<(), PipelineError> {
        config.validate()?;
        self.config = config;
        Ok(())
    }

    /// The SDH, the KR5 and the workcell.
    pub fn robot(&self) -> &PlannerRobot {
        &self.robot
    }

    /// The AFF-CNN and the CO-CNN (e.g. to fingerprint the weights a result came from).
    pub fn networks(&self) -> (&CnnModel, &CnnModel) {
        (&self.aff, &self.co)
    }

    /// VOXELIZE(O) (Algorithm 1, line 1), with the cloud checked first.
    pub fn voxelize(&self, cloud: &PointCloud) -> Result<Voxelization, PipelineError> {
        cloud.validate_object()?;
        Ok(voxelize(cloud)?)
    }

    /// Affordance scores of every point of `cloud` (Algorithm 1, lines 1–8), the window votes
    /// corrected by the class [`Self::classify`] reads.
    pub fn detect(&self, cloud: &PointCloud) -> Result<Detection, PipelineError> {
        let voxels = self.voxelize(cloud)?;
        let classification = self.classify_grid(&voxels.grid)?;
        self.detect_voxels(cloud.points(), voxels, &classification)
    }

    fn detect_voxels(&self, points: &[Point], voxels: Voxelization, classification: &Classification) -> Result<Detection, PipelineError> {
        let votes = window_probabilities(&self.aff, &voxels.grid)?;
        let scores = accumulate_scores_given_class(&votes, &class_prior(classification)?);
        let point_scores = scores.point_scores(&voxels.transform, points);
        Ok(Detection { voxels, scores, point_scores })
    }

    /// The CO-CNN's class and z-orientation of `cloud` (Algorithm 1, lines 12–13), read in four
    /// quarter turns of the grid ([`affgrasp_detect::classify`]), the class probabilities
    /// calibrated ([`PipelineConfig::class_calibration`]).
    pub fn classify(&self, cloud: &PointCloud) -> Result<Classification, PipelineError> {
        self.classify_grid(&self.voxelize(cloud)?.grid)
    }

    fn classify_grid(&self, grid: &affgrasp_voxel::VoxelGrid) -> Result<Classification, PipelineError> {
        Ok(self.config.class_calibration.calibrate(classify(&self.co, grid)?))
    }

    /// [`Self::plan`] with the physics check in the loop: the hand comes in from the pre-grasp,
    /// closes, lifts the object 10 cm off the table, then holds it under the six gravity
    /// directions and a shake, simulated on the observation's physical mesh. Each candidate the
    /// arm reaches along a planned motion is simulated in the planner's order until one holds,
    /// at most [`PipelineConfig::physics_candidates`] of them, skipping candidates nearly the
    /// pose of one that failed: the first that holds is returned; when none does, no grasp, and
    /// [`GraspRun::physics_trials`] says how each failed (it lists every simulation, numbered by
    /// the candidate it simulated).
    /// An object that does not rest on the table by itself ends the trials at once. With the
    /// arm checked only at the end (the ablation), the returned grasp alone is simulated.
    pub fn grasp(&self, observation: &Observation, task: Task, seed: u64) -> Result<GraspRun, PipelineError> {
        self.run(observation, task, seed, true)
    }

    /// Algorithm 1 end to end on `observation` for `task`: detection, classification, O_t and
    /// D, and the planner (seeded by `seed`). A class that does not afford the task, or a
    /// planner that finds nothing, is a run without a grasp ([`GraspRun::reason`]), not an error.
    pub fn plan(&self, observation: &Observation, task: Task, seed: u64) -> Result<GraspRun, PipelineError> {
        self.run(observation, task, seed, false)
    }

    /// [`Self::plan`], and with `physics` the physics check as [`Self::grasp`] describes.
    fn run(&self, observation: &Observation, task: Task, seed: u64, physics: bool) -> Result<GraspRun, PipelineError> {
        let started = Instant::now();
        let mut timings = StageTimings::default();
        let cloud = &observation.cloud;
        check_object_size(cloud)?;
        let placement = observation.placement.unwrap_or(self.robot.workcell.default_object);
        // A scene's table replaces the workcell's (its top at the height found).
        let scene_robot = observation.table_top_z_m.map(|z| self.robot.with_table_top(z)).transpose()?;
        let robot = scene_robot.as_ref().unwrap_or(&self.robot);
        let (scene, object_pose) =
            arm_scene(robot, &observation.collision_mesh, &placement, &observation.obstacles, observation.table_z())?;
        let clock = Instant::now();
        let voxels = self.voxelize(cloud)?;
        timings.voxelize_s = clock.elapsed().as_secs_f64();

        let clock = Instant::now();
        // A completed view is read where the camera saw it: the CO-CNN was trained on single views.
        let classification = match &observation.seen_cloud {
            Some(seen) => self.classify(seen)?,
            None => self.classify_grid(&voxels.grid)?,
        };
        timings.classify_s = clock.elapsed().as_secs_f64();

        let clock = Instant::now();
        let detection = self.detect_voxels(cloud.points(), voxels, &classification)?;
        timings.detect_s = clock.elapsed().as_secs_f64();

        let clock = Instant::now();
        let planner_points = even_subsample(cloud.len(), self.config.planner_points);
        let class = classification.class;
        let preference = psi(task, class).ok();
        let avoid = preference == Some(Preference::Avoid) && self.config.constrained;
        let task_epsilon = self.config.affordance_thresholds.get(task);
        let epsilon = if avoid {
            let scores: Vec<f32> = planner_points.iter().map(|&i| detection.point_scores[i][task.index()]).collect();
            let fractions = AvoidFractions { allowed: self.config.min_allowed_fraction, avoided: self.config.min_avoided_fraction };
            avoid_threshold(&scores, task_epsilon, fractions)
        } else {
            task_epsilon
        };
        let afforded = detection.afforded(task, epsilon);
        let affords: Vec<bool> = planner_points.iter().map(|&i| afforded[i]).collect();
        let mut run = GraspRun {
            task,
            epsilon,
            detection,
            class_uncertain: classification.class_probabilities[class.index()] < self.config.uncertain_class_below,
            classification,
            planner_points,
            affords,
            allowed: Vec::new(),
            approach: None,
            approach_tilt_deg: 0.0,
            placement,
            object_pose,
            motion: None,
            load: None,
            plan: None,
            settle: None,
            physics_trials: Vec::new(),
            cleaning: observation.cleaning.clone(),
            scene: observation.scene.clone(),
            timings,
        };
        if preference.is_none() && self.config.constrained {
            run.timings.constraints_s = clock.elapsed().as_secs_f64();
            run.timings.total_s = started.elapsed().as_secs_f64();
            return Ok(run);
        }
        let approach = if self.config.constrained {
            run.allowed = GraspProblem::allowed_from_affordances(task, class, &run.affords)?;
            let approach = ApproachConstraint::new(class, task, run.classification.orientation, self.config.approach_tolerance_deg)?;
            run.approach = Some(approach);
            Some(approach)
        } else {
            run.allowed = vec![true; run.planner_points.len()];
            None
        };
        let normals = cloud.normals().ok_or(PipelineError::InvalidInput {
            name: "observation",
            reason: "the observed cloud has no normals (build it with Observation::of_mesh / of_cloud)".into(),
        })?;
        let points: Vec<Point> = run.planner_points.iter().map(|&i| cloud.points()[i]).collect();
        let point_normals = run.planner_points.iter().map(|&i| normals[i]).collect();
        let object = physics.then(|| SimObject::new(&observation.physical_mesh, &self.config.settle)).transpose()?;
        // The load is the collision surface's, what the robot knows of the object; for a full
        // view that is the mesh the physics check holds, already decomposed.
        let load = match &object {
            Some(object) if observation.physical_mesh == observation.collision_mesh => object.mass(&self.config.settle),
            _ => object_mass(&observation.collision_mesh, &self.config.settle)?,
        };
        run.load = Some(load);
        let problem = GraspProblem::new(points, point_normals, run.allowed.clone(), approach, observation.collision_mesh.clone())?
            .with_placement(placement)
            .with_rest_plane(observation.table_z())
            .with_obstacles(observation.obstacles.clone())
            .with_load(ObjectLoad::new(load.mass_kg, load.center_of_mass)?);
        run.timings.constraints_s = clock.elapsed().as_secs_f64();

        let clock = Instant::now();
        let params = affgrasp_planner::PlannerParams { seed, hand_open_rad: self.config.settle.open_rad, ..self.config.planner.clone() };
        let mut physics = object.map(|object| PhysicsInLoop::new(observation, object, &self.config.settle, self.config.physics_candidates));
        let (report, motion) = self.plan_with_motion(&problem, &params, (robot, &scene), physics.as_mut())?;
        run.approach = report.approach;
        run.approach_tilt_deg = report.approach_tilt_deg;
        run.plan = Some(report);
        run.motion = motion;
        run.timings.motion_s = motion_s(&run.plan);
        if let Some(mut physics) = physics {
            // The planner's arm time includes the simulations inside its acceptance check.
            run.timings.motion_s -= physics.seconds;
            // The ablation (arm checked at the end) simulates only the grasp it returns.
            if let (Some(g), None) = (run.grasp(), &physics.last) {
                physics.check(robot, g)?;
            }
            run.timings.settle_s = physics.seconds;
            // Without a grasp (every candidate refused) the trials say why; no report stands alone.
            let found = run.grasp().is_some();
            run.settle = physics.last.filter(|_| found);
            run.physics_trials = physics.trials;
        }
        run.timings.plan_s = clock.elapsed().as_secs_f64() - run.timings.settle_s;
        run.timings.total_s = started.elapsed().as_secs_f64();
        Ok(run)
    }
}

impl Pipeline {
    /// The planner with the arm's motion as its last check (with the arm in the search), and with
    /// `physics` the physics check after it; or followed by the motion (the arm checked at the
    /// end): the plan and the motion of the grasp returned.
    fn plan_with_motion(
        &self,
        problem: &GraspProblem,
        params: &affgrasp_planner::PlannerParams,
        (robot, scene): (&PlannerRobot, &affgrasp_robot::ArmScene),
        mut physics: Option<&mut PhysicsInLoop<'_>>,
    ) -> Result<(PlanReport, Option<MotionOutcome>), PipelineError> {
        let motion_params = (&self.config.motion, self.config.settle.open_rad, params.seed);
        let mut last = None;
        let report = plan_with(problem, params, robot, |offer| {
            // A candidate's motion and physics take a while: a raised stop flag ends the run here too.
            if params.cancel.as_ref().is_some_and(Cancel::is_cancelled) {
                return Err(PipelineError::Planner(PlannerError::Cancelled));
            }
            if params.arm_check == ArmCheck::AtEnd {
                return Ok::<Acceptance, PipelineError>(Acceptance::Take(0));
            }
            judge_offer(offer, physics.as_deref_mut(), &mut last, |grasp| motion_to(robot, scene, grasp, motion_params), robot)
        })?;
        if let (ArmCheck::AtEnd, Some(g)) = (params.arm_check, report.outcome.grasp()) {
            if g.arm.reachable() {
                last = Some(motion_to(robot, scene, g, motion_params)?);
            }
        }
        Ok((report, last))
    }
}

/// The longest side of an object's bounding box that `plan` and `grasp` accept (metres): from a
/// 2 cm object, about the width of two of the SDH's fingertip pads side by side, to 1 m, twice
/// the longest object of the ten classes (a pan with its handle) and beyond the table-top work
/// the KR5 sixx R850 (5 kg payload) does here.
pub const OBJECT_SIZE_RANGE_M: std::ops::RangeInclusive<f64> = 0.02..=1.0;

/// [`PipelineError::ObjectSize`] unless `cloud`'s longest side lies in [`OBJECT_SIZE_RANGE_M`].
fn check_object_size(cloud: &PointCloud) -> Result<(), PipelineError> {
    let Some((lo, hi)) = cloud.aabb() else { return Ok(()) };
    let extent_m = (hi - lo).max();
    if OBJECT_SIZE_RANGE_M.contains(&extent_m) {
        Ok(())
    } else {
        Err(PipelineError::ObjectSize { extent_m, min_m: *OBJECT_SIZE_RANGE_M.start(), max_m: *OBJECT_SIZE_RANGE_M.end() })
    }
}

/// Seconds the planner spent on the arm (its reach checks and the motion planning) in `plan`.
fn motion_s(plan: &Option<PlanReport>) -> f64 {
    plan.as_ref().map_or(0.0, |p| p.stats.arm_s)
}

/// `count` indices spread evenly over `0..len` (all of them when `len ≤ count`).
fn even_subsample(len: usize, count: usize) -> Vec<usize> {
    if len <= count {
        return (0..len).collect();
    }
    (0..count).map(|k| k * len / count).collect()
}

/// The physics check inside the planner's acceptance of candidates ([`Pipeline::grasp`]).
struct PhysicsInLoop<'a> {
    /// The observation's physical mesh prepared for simulation, once for every candidate.
    object: SimObject,
    settle: &'a SettleParams,
    /// At most this many grasps are simulated (each with every opening the arm reaches it with).
    budget: usize,
    /// Palm poses (object frame) of the grasps simulated so far.
    simulated: Vec<Isometry3<f64>>,
    trials: Vec<PhysicsTrial>,
    /// Palm poses (object frame) and hand openings of the candidates that did not hold.
    failed: Vec<(Isometry3<f64>, Opening)>,
    /// The last candidate's report.
    last: Option<SettleReport>,
    seconds: f64,
    /// Where the table top lies (object frame): the physical mesh rests on its lowest point, or
    /// on a scene's table (z = 0) below it.
    table_z: f64,
}

/// A candidate whose palm lies within this distance (metres) …
const SIMILAR_PALM_M: f64 = 0.02;
/// … and turn (degrees) of one that did not hold is not simulated: the planner's next
/// candidates are often the same grasp a contact point away, and would fail the same way.
const SIMILAR_PALM_DEG: f64 = 20.0;

/// The first phase of the physics check: the object alone, settling on the table.
const TABLE_SETTLE: &str = "table settle";

impl<'a> PhysicsInLoop<'a> {
    fn new(observation: &'a Observation, object: SimObject, settle: &'a SettleParams, budget: usize) -> Self {
        let lowest = observation.physical_mesh.aabb().0.z;
        PhysicsInLoop {
            table_z: observation.table_top_z_m.map_or(lowest, |_| lowest.min(0.0)),
            object,
            settle,
            budget,
            simulated: Vec::new(),
            trials: Vec::new(),
            failed: Vec::new(),
            last: None,
            seconds: 0.0,
        }
    }

    /// Whether `grasp` is another grasp than those simulated, with the budget of grasps spent.
    fn is_beyond_budget(&self, grasp: &Grasp) -> bool {
        self.simulated.len() >= self.budget && !self.simulated.contains(&grasp.palm_pose)
    }

    /// Whether `grasp` is nearly the pose of a candidate that did not hold, opened the same way
    /// (it is turned down unsimulated).
    fn is_like_a_failure(&self, grasp: &Grasp) -> bool {
        self.failed.iter().filter(|(_, opening)| *opening == grasp.arm.opening).any(|(f, _)| {
            let apart = (f.translation.vector - grasp.palm_pose.translation.vector).norm();
            let turn = f.rotation.angle_to(&grasp.palm_pose.rotation).to_degrees();
            apart < SIMILAR_PALM_M && turn < SIMILAR_PALM_DEG
        })
    }

    /// Simulates `grasp` and records the result ([`Self::record`]).
    fn check(&mut self, robot: &PlannerRobot, grasp: &Grasp) -> Result<Verdict, PipelineError> {
        let clock = Instant::now();
        let report = self.simulate(robot, grasp)?;
        self.seconds += clock.elapsed().as_secs_f64();
        Ok(self.record(grasp, report))
    }

    /// The physics check of `grasp`, on the table, changing nothing (simulations run side by side).
    fn simulate(&self, robot: &PlannerRobot, grasp: &Grasp) -> Result<SettleReport, PipelineError> {
        Ok(self.object.settle_on_table(&robot.sdh, &grasp.palm_pose, &grasp.joints, &self.table(grasp), self.settle)?)
    }

    /// [`Self::simulate`], given up (`Ok(None)`) once `stop` is raised.
    fn simulate_unless(&self, robot: &PlannerRobot, grasp: &Grasp, stop: &Cancel) -> Result<Option<SettleReport>, PipelineError> {
        let table = self.table(grasp);
        Ok(self.object.settle_on_table_unless(&robot.sdh, &grasp.palm_pose, &grasp.joints, &table, self.settle, stop)?)
    }

    /// The table and the pre-grasp of `grasp`.
    fn table(&self, grasp: &Grasp) -> TableGrasp {
        table_grasp(grasp, self.table_z)
    }

    /// Records `grasp`'s simulation: take it when it held; stop the planner when the budget is
    /// spent (its last grasp tried with its last opening; another grasp offered after it stops
    /// the planner unsimulated, [`Self::is_beyond_budget`]) or the object does not rest on the
    /// table by itself (no grasp changes that); else the next.
    fn record(&mut self, grasp: &Grasp, report: SettleReport) -> Verdict {
        let candidate = match self.simulated.iter().position(|p| *p == grasp.palm_pose) {
            Some(k) => k,
            None => {
                self.simulated.push(grasp.palm_pose);
                self.simulated.len() - 1
            }
        };
        let trial = PhysicsTrial::of(candidate, grasp, &report);
        let verdict = if trial.held {
            Verdict::Take
        } else if trial.failed_phase == Some(TABLE_SETTLE)
            || (self.simulated.len() >= self.budget && Opening::LADDER.last() == Some(&grasp.arm.opening))
        {
            // The last grasp of the budget with its last opening: no other variant follows.
            Verdict::Stop
        } else {
            Verdict::Refuse
        };
        if !trial.held {
            self.failed.push((grasp.palm_pose, grasp.arm.opening));
        }
        self.trials.push(trial);
        self.last = Some(report);
        verdict
    }
}

/// What the physics check says of one grasp.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Verdict {
    /// It held: take it.
    Take,
    /// It did not: try the next.
    Refuse,
    /// It did not, and no other grasp will be simulated.
    Stop,
}

/// The acceptance check of one offer of the planner (a candidate with each opening the arm
/// reaches it with), judged grasp by grasp in order exactly as if they came one at a time: a
/// grasp past the physics budget stops the planner, one like a grasp that did not hold is
/// turned down unsimulated, one without a collision-free `motion` is turned down, and the first
/// that holds (or, without `physics`, the first with a motion) is taken. `last` ends as the
/// motion of the last grasp judged.
///
/// Only the speed differs from one at a time: while a grasp is simulated, the next ones the
/// order may come to have their motions planned and are simulated alongside, as many at once
/// as rayon has threads (rapier runs single-threaded), and given up the moment the grasp
/// before them holds; what the order does not come to is discarded. The verdict, the trials
/// and the report are the same at every thread count.
fn judge_offer(
    offer: &[Grasp],
    mut physics: Option<&mut PhysicsInLoop<'_>>,
    last: &mut Option<MotionOutcome>,
    motion: impl Fn(&Grasp) -> Result<MotionOutcome, PipelineError> + Sync,
    robot: &PlannerRobot,
) -> Result<Acceptance, PipelineError> {
    let mut ahead: Vec<Option<Ahead>> = offer.iter().map(|_| None).collect();
    for (i, grasp) in offer.iter().enumerate() {
        if let Some(p) = physics.as_deref() {
            if p.is_beyond_budget(grasp) {
                return Ok(Acceptance::Stop(i));
            }
            if p.is_like_a_failure(grasp) {
                continue;
            }
        }
        let worked_out = match ahead[i].take() {
            Some(a) => a,
            None => {
                let outcome = motion(grasp)?;
                match (&outcome, physics.as_deref_mut()) {
                    (MotionOutcome::Planned(_), Some(p)) => {
                        // The grasps after this one that the order may come to: later grasps
                        // only add to what was simulated and what failed.
                        let next: Vec<usize> = (i + 1..offer.len())
                            .filter(|&k| !p.is_beyond_budget(&offer[k]) && !p.is_like_a_failure(&offer[k]))
                            .take(rayon::current_num_threads().saturating_sub(1))
                            .collect();
                        let clock = Instant::now();
                        let shared: &PhysicsInLoop<'_> = p;
                        // Raised once this grasp holds (or errs): the order then comes to none after it.
                        let moot = Cancel::new();
                        let (report, others) = rayon::join(
                            || {
                                let report = shared.simulate(robot, grasp);
                                if report.as_ref().map_or(true, |r| r.success) {
                                    moot.cancel();
                                }
                                report
                            },
                            || next.par_iter().map(|&k| Ahead::work_out(&offer[k], &motion, shared, robot, &moot)).collect::<Vec<_>>(),
                        );
                        p.seconds += clock.elapsed().as_secs_f64();
                        for (k, a) in next.into_iter().zip(others) {
                            ahead[k] = a;
                        }
                        Ahead { motion: Ok(outcome), report: Some(report) }
                    }
                    _ => Ahead { motion: Ok(outcome), report: None },
                }
            }
        };
        let outcome = worked_out.motion?;
        let planned = matches!(outcome, MotionOutcome::Planned(_));
        *last = Some(outcome);
        if !planned {
            continue;
        }
        let Some(p) = physics.as_deref_mut() else { return Ok(Acceptance::Take(i)) };
        let report = worked_out.report.expect("a planned grasp is simulated with its motion")?;
        match p.record(grasp, report) {
            Verdict::Take => return Ok(Acceptance::Take(i)),
            Verdict::Stop => return Ok(Acceptance::Stop(i)),
            Verdict::Refuse => {}
        }
    }
    Ok(Acceptance::Refuse)
}

/// A grasp's motion and, when it has one, its simulation, worked out before the order comes to
/// it; errors are kept until then (the order may never come to it).
struct Ahead {
    motion: Result<MotionOutcome, PipelineError>,
    report: Option<Result<SettleReport, PipelineError>>,
}

impl Ahead {
    /// `grasp`'s motion and simulation, or `None` when `moot` was raised first (the order will
    /// not come to it).
    fn work_out(
        grasp: &Grasp,
        motion: &(impl Fn(&Grasp) -> Result<MotionOutcome, PipelineError> + Sync),
        physics: &PhysicsInLoop<'_>,
        robot: &PlannerRobot,
        moot: &Cancel,
    ) -> Option<Self> {
        if moot.is_cancelled() {
            return None;
        }
        let motion = motion(grasp);
        let report = match motion {
            Ok(MotionOutcome::Planned(_)) => Some(physics.simulate_unless(robot, grasp, moot).transpose()?),
            _ => None,
        };
        Some(Ahead { motion, report })
    }
}
