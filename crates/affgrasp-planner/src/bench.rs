//! The planner benchmark: generated objects of every (class, task) pair with ψ defined, several
//! instances and random z-rotations each, planned with the TRUE class, orientation and
//! ground-truth affordances (face labels → A_t per point), so the planner is measured alone.
//! Also the paper's Fig. 19 as numbers: the same scenes without any constraint, without the
//! approach constraint, without the contact constraint, and with both.

use crate::{plan, GraspProblem, PlanOutcome, PlannerError, PlannerParams, PlannerRobot};
use affgrasp_constraints::{afforded_tasks, psi, ApproachConstraint, Preference};
use affgrasp_core::{ObjectClass, OrientationBin, Task};
use affgrasp_geometry::{rotate_about_z, sample_surface};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// What the benchmark runs.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchConfig {
    /// Generated instances per (class, task) pair (synth seeds `seed`, `seed + 1`, ...).
    pub instances: usize,
    /// Random orientation bins per instance.
    pub rotations: usize,
    /// Dense-cloud points per object.
    pub points: usize,
    /// θ of the approach cone (degrees).
    pub tolerance_deg: f64,
    pub seed: u64,
    /// Also run the three ablations of Fig. 19.
    pub ablations: bool,
    /// Only these classes (all ten when empty).
    pub classes: Vec<ObjectClass>,
    pub params: PlannerParams,
}

impl Default for BenchConfig {
    fn default() -> Self {
        BenchConfig {
            instances: 2,
            rotations: 2,
            points: 1024,
            tolerance_deg: ApproachConstraint::DEFAULT_TOLERANCE_DEG,
            seed: 0,
            ablations: true,
            classes: Vec::new(),
            params: PlannerParams::default(),
        }
    }
}

/// Which constraints a run used.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Constraints {
    /// O_t and D (the planner as specified; Fig. 19e).
    Both,
    /// Neither: contacts anywhere, no approach term (Fig. 19b).
    None,
    /// O_t only, β term and cone check off (Fig. 19c).
    NoApproach,
    /// D only, contacts anywhere (Fig. 19d).
    NoContact,
}

impl Constraints {
    const ALL: [Constraints; 4] = [Constraints::Both, Constraints::None, Constraints::NoApproach, Constraints::NoContact];
    fn contact(self) -> bool {
        matches!(self, Constraints::Both | Constraints::NoApproach)
    }
    fn approach(self) -> bool {
        matches!(self, Constraints::Both | Constraints::NoContact)
    }
}

/// One planning run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BenchRun {
    pub class: &'static str,
    pub task: &'static str,
    pub instance_seed: u64,
    pub orientation_bin: usize,
    pub constraints: Constraints,
    /// [`PlanOutcome::reason`].
    pub outcome: &'static str,
    /// A grasp whose contacts all lie in the true O_t, with ∠(a, e) ≤ θ, ε > 0, collision-free.
    pub success: bool,
    /// The grasp touches the part to avoid, or approaches outside the true D.
    pub violates_task: Option<bool>,
    pub contacts_violate: Option<bool>,
    pub approach_violates: Option<bool>,
    pub epsilon: Option<f64>,
    pub residual: Option<f64>,
    /// ∠(a, e) against the true a, degrees.
    pub approach_angle_deg: Option<f64>,
    pub arm_reachable: Option<bool>,
    pub time_s: f64,
    pub stats: crate::PlanStats,
}

/// One constraint setting summarised (one entry per ablation of Fig. 19).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AblationSummary {
    pub constraints: Constraints,
    pub runs: usize,
    pub grasps: usize,
    /// Fraction of the grasps that violate the task (contacts on the part to avoid, or approach
    /// outside D).
    pub task_violation_rate: f64,
    pub contact_violation_rate: f64,
    pub approach_violation_rate: f64,
    pub mean_epsilon: f64,
    pub median_epsilon: f64,
    pub median_s: f64,
}

/// The benchmark's answer (JSON via serde).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BenchReport {
    /// Runs with both constraints (the planner as specified).
    pub runs: usize,
    pub success_rate: f64,
    pub median_s: f64,
    pub p95_s: f64,
    /// Fraction of successful grasps the KR5 reaches without touching the table.
    pub arm_reachable_rate: f64,
    /// Time inside ε, the fingertip IK, validation and the arm check, summed over the main runs.
    pub epsilon_s: f64,
    pub ik_s: f64,
    pub validation_s: f64,
    pub arm_s: f64,
    pub threads: usize,
    pub ablations: Vec<AblationSummary>,
    pub details: Vec<BenchRun>,
}

/// One benchmark scene: a generated object rotated into its observed orientation, its dense
/// cloud, the true A_t per point, and the problem with the true O_t and D.
#[derive(Debug, Clone)]
pub struct Scene {
    pub class: ObjectClass,
    pub task: Task,
    pub instance_seed: u64,
    pub bin: OrientationBin,
    pub problem: GraspProblem,
    /// A_t per cloud point, from the generated object's face labels.
    pub affords: Vec<bool>,
}

/// The scene of `class` instance `instance_seed` (synth seed; also the sampling seed) turned into
/// orientation `bin`, sampled with `points` points, with approach cone half-angle `tolerance_deg`.
pub fn scene(
    class: ObjectClass,
    task: Task,
    instance_seed: u64,
    bin: OrientationBin,
    points: usize,
    tolerance_deg: f64,
) -> Result<Scene, PlannerError> {
    let object = affgrasp_synth::generate(class, instance_seed)?;
    let mesh = rotate_about_z(&object.mesh, bin.angle_rad());
    let samples = sample_surface(&mesh, points, instance_seed)?;
    let labels = object.face_affordances();
    let affords: Vec<bool> = samples.faces.iter().map(|&f| labels[f as usize] == task.affordance()).collect();
    let normals = samples
        .cloud
        .normals()
        .ok_or(PlannerError::InvalidInput { name: "samples", reason: "surface sampling returned no normals".into() })?;
    let allowed = GraspProblem::allowed_from_affordances(task, class, &affords)?;
    let approach = ApproachConstraint::new(class, task, bin, tolerance_deg)?;
    let problem = GraspProblem::new(samples.cloud.points().to_vec(), normals.to_vec(), allowed, Some(approach), mesh)?;
    Ok(Scene { class, task, instance_seed, bin, problem, affords })
}

fn run(scene: &Scene, constraints: Constraints, config: &BenchConfig, robot: &PlannerRobot) -> Result<BenchRun, PlannerError> {
    let truth = scene
        .problem
        .approach()
        .copied()
        .ok_or(PlannerError::InvalidInput { name: "scene", reason: "benchmark scenes carry their true approach constraint".into() })?;
    let allowed = if constraints.contact() { scene.problem.allowed().to_vec() } else { vec![true; scene.affords.len()] };
    let problem = scene.problem.with_constraints(allowed, constraints.approach().then_some(truth))?;
    let report = plan(&problem, &config.params, robot)?;
    let avoid = psi(scene.task, scene.class)? == Preference::Avoid;
    let mut result = BenchRun {
        class: scene.class.name(),
        task: scene.task.name(),
        instance_seed: scene.instance_seed,
        orientation_bin: scene.bin.index(),
        constraints,
        outcome: report.outcome.reason(),
        success: false,
        violates_task: None,
        contacts_violate: None,
        approach_violates: None,
        epsilon: None,
        residual: None,
        approach_angle_deg: None,
        arm_reachable: None,
        time_s: report.stats.total_s,
        stats: report.stats,
    };
    if let PlanOutcome::Found(g) = &report.outcome {
        let contacts_violate = avoid && g.contacts.iter().any(|&i| scene.affords[i]);
        let angle = truth.angle_error_deg(&g.approach.into_inner())?;
        let approach_violates = angle > truth.tolerance_deg;
        result.contacts_violate = Some(contacts_violate);
        result.approach_violates = Some(approach_violates);
        result.violates_task = Some(contacts_violate || approach_violates);
        result.epsilon = Some(g.epsilon);
        result.residual = Some(g.residual);
        result.approach_angle_deg = Some(angle);
        result.arm_reachable = Some(g.arm.reachable);
        result.success = !contacts_violate && !approach_violates && g.epsilon > 0.0;
    }
    Ok(result)
}

/// The `q`-quantile (nearest rank) of `values`; 0 for none.
fn quantile(values: &[f64], q: f64) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let rank = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len());
    v[rank - 1]
}

fn fraction(count: usize, of: usize) -> f64 {
    if of == 0 {
        0.0
    } else {
        count as f64 / of as f64
    }
}

fn summarise(constraints: Constraints, runs: &[&BenchRun]) -> AblationSummary {
    let grasps: Vec<&&BenchRun> = runs.iter().filter(|r| r.epsilon.is_some()).collect();
    let count = |f: &dyn Fn(&BenchRun) -> bool| grasps.iter().filter(|r| f(r)).count();
    let eps: Vec<f64> = grasps.iter().filter_map(|r| r.epsilon).collect();
    let times: Vec<f64> = runs.iter().map(|r| r.time_s).collect();
    AblationSummary {
        constraints,
        runs: runs.len(),
        grasps: grasps.len(),
        task_violation_rate: fraction(count(&|r| r.violates_task == Some(true)), grasps.len()),
        contact_violation_rate: fraction(count(&|r| r.contacts_violate == Some(true)), grasps.len()),
        approach_violation_rate: fraction(count(&|r| r.approach_violates == Some(true)), grasps.len()),
        mean_epsilon: if eps.is_empty() { 0.0 } else { eps.iter().sum::<f64>() / eps.len() as f64 },
        median_epsilon: quantile(&eps, 0.5),
        median_s: quantile(&times, 0.5),
    }
}

/// Runs the benchmark. Scenes are planned one after another (each plan uses the rayon pool for
/// its restarts), so the timings are per-query latencies.
pub fn run_benchmark(config: &BenchConfig, robot: &PlannerRobot) -> Result<BenchReport, PlannerError> {
    if config.instances == 0 || config.rotations == 0 || config.points < 3 {
        return Err(PlannerError::InvalidInput {
            name: "config",
            reason: format!(
                "need at least one instance and rotation and 3 points, got {}, {}, {}",
                config.instances, config.rotations, config.points
            ),
        });
    }
    let classes = if config.classes.is_empty() { ObjectClass::ALL.to_vec() } else { config.classes.clone() };
    let settings: &[Constraints] = if config.ablations { &Constraints::ALL } else { &Constraints::ALL[..1] };
    let mut details = Vec::new();
    for class in classes {
        for task in afforded_tasks(class) {
            let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
            rng.set_stream((class.index() * Task::ALL.len() + task.index()) as u64);
            for i in 0..config.instances {
                let instance_seed = config.seed + i as u64;
                for _ in 0..config.rotations {
                    // The range is the bins' own, so every draw is a valid bin.
                    let bin = OrientationBin::nearest(10.0 * rng.random_range(0..OrientationBin::COUNT) as f64);
                    let scene = scene(class, task, instance_seed, bin, config.points, config.tolerance_deg)?;
                    for &constraints in settings {
                        details.push(run(&scene, constraints, config, robot)?);
                    }
                }
            }
        }
    }
    let main: Vec<&BenchRun> = details.iter().filter(|r| r.constraints == Constraints::Both).collect();
    let times: Vec<f64> = main.iter().map(|r| r.time_s).collect();
    let successes = main.iter().filter(|r| r.success).count();
    let reachable = main.iter().filter(|r| r.success && r.arm_reachable == Some(true)).count();
    let sum = |f: &dyn Fn(&crate::PlanStats) -> f64| main.iter().map(|r| f(&r.stats)).sum::<f64>();
    let ablations = settings.iter().map(|&c| summarise(c, &details.iter().filter(|r| r.constraints == c).collect::<Vec<_>>())).collect();
    Ok(BenchReport {
        runs: main.len(),
        success_rate: fraction(successes, main.len()),
        median_s: quantile(&times, 0.5),
        p95_s: quantile(&times, 0.95),
        arm_reachable_rate: fraction(reachable, successes),
        epsilon_s: sum(&|s| s.search.epsilon_s),
        ik_s: sum(&|s| s.search.ik_s),
        validation_s: sum(&|s| s.validation_s),
        arm_s: sum(&|s| s.arm_s),
        threads: rayon::current_num_threads(),
        ablations,
        details,
    })
}
