//! The planner benchmark: generated objects of every (class, task) pair with ψ defined, several
//! instances and random z-rotations each, planned with the TRUE class, orientation and
//! ground-truth affordances (face labels → A_t per point), so the planner is measured alone.
//! Also the paper's Fig. 19 as numbers: the same scenes without any constraint, without the
//! approach constraint, without the contact constraint, and with both.

use crate::progress::checkpoint;
use crate::report::{create_dir, write_file};
use crate::scenes::{scene, Scene};
use crate::stats::{fixed, quantile, rate};
use crate::{EvalError, Progress, Report, TaskVerdict};
use affgrasp_constraints::{afforded_tasks, ApproachConstraint};
use affgrasp_core::{ObjectClass, OrientationBin, Task};
use affgrasp_pipeline::sorted_json;
use affgrasp_planner::{plan, ArmCheck, PlanOutcome, PlanStats, PlannerError, PlannerParams, PlannerRobot};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::path::Path;

/// What the benchmark runs.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerBenchConfig {
    /// Generated instances per (class, task) pair (synth seeds `seed`, `seed + 1`, ...).
    pub instances: usize,
    /// Random orientation bins per instance.
    pub rotations: usize,
    /// Dense-cloud points per object.
    pub points: usize,
    /// θ of the approach cone (degrees).
    pub tolerance_deg: f64,
    /// Seed of the instances' rotations and of the planner.
    pub seed: u64,
    /// Also run the three ablations of Fig. 19.
    pub ablations: bool,
    /// Only these classes (all ten when empty).
    pub classes: Vec<ObjectClass>,
    /// The planner's parameters (their `seed` is replaced by [`Self::seed`]).
    pub params: PlannerParams,
}

impl Default for PlannerBenchConfig {
    fn default() -> Self {
        PlannerBenchConfig {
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
    /// Every setting, the planner's own first.
    pub const ALL: [Constraints; 4] = [Constraints::Both, Constraints::None, Constraints::NoApproach, Constraints::NoContact];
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
    /// The true class.
    pub class: &'static str,
    /// The task.
    pub task: &'static str,
    /// The generator's seed of the instance.
    pub instance_seed: u64,
    /// The true orientation bin.
    pub orientation_bin: usize,
    /// Which constraints the planner was given.
    pub constraints: Constraints,
    /// Where the planner checked the arm (the ablation of issue #16: `at_end` is the design
    /// before it, the arm checked only on the grasp returned).
    pub arm_check: ArmCheck,
    /// How far D was tilted down because the arm could not execute the nominal a (degrees).
    pub approach_tilt_deg: f64,
    /// [`PlanOutcome::reason`].
    pub outcome: &'static str,
    /// The run hit the planner's wall-clock safety cap, so its result depends on the machine.
    pub wall_clock_capped: bool,
    /// A grasp whose contacts all lie in the true O_t, with ∠(a, e) ≤ θ (of the true cone, tilted
    /// as the run tilted it), ε > 0, collision-free.
    pub success: bool,
    /// The grasp touches the part to avoid, or approaches outside the true D ([`TaskVerdict`]).
    pub violates_task: Option<bool>,
    /// [`TaskVerdict::contacts_violate`].
    pub contacts_violate: Option<bool>,
    /// [`TaskVerdict::approach_violates`].
    pub approach_violates: Option<bool>,
    /// The grasp's Ferrari–Canny ε.
    pub epsilon: Option<f64>,
    /// Its fingertip IK residual (metres).
    pub residual: Option<f64>,
    /// [`TaskVerdict::approach_angle_deg`].
    pub approach_angle_deg: Option<f64>,
    /// Whether the KR5 reaches it without contact, the object resting on the table.
    pub arm_reachable: Option<bool>,
    /// The planner's wall-clock time (seconds).
    pub time_s: f64,
    /// Where the planner's effort went.
    pub stats: PlanStats,
}

/// One constraint setting summarised (one entry per ablation of Fig. 19).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AblationSummary {
    /// The setting.
    pub constraints: Constraints,
    /// Runs planned.
    pub runs: usize,
    /// Runs that returned a grasp.
    pub grasps: usize,
    /// Fraction of the grasps that violate the task (contacts on the part to avoid, or approach
    /// outside D); `None` without grasps.
    pub task_violation_rate: Option<f64>,
    /// Fraction of the grasps with a contact on the part to avoid.
    pub contact_violation_rate: Option<f64>,
    /// Fraction of the grasps approaching outside the true D.
    pub approach_violation_rate: Option<f64>,
    /// Mean ε of the grasps.
    pub mean_epsilon: Option<f64>,
    /// Median ε of the grasps.
    pub median_epsilon: Option<f64>,
    /// Median planning time of the runs (seconds).
    pub median_s: Option<f64>,
}

/// The main runs again with [`ArmCheck::AtEnd`]: the search ignores the arm.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ArmAblation {
    /// Runs planned.
    pub runs: usize,
    /// Fraction that succeeded (a valid grasp, the arm not asked).
    pub success_rate: Option<f64>,
    /// Fraction of the successful grasps the arm reaches without contact.
    pub arm_reachable_rate: Option<f64>,
    /// Fraction of the runs with a successful grasp the arm reaches: what a robot executes.
    pub executable_rate: Option<f64>,
    /// Median planning time (seconds).
    pub median_s: Option<f64>,
}

/// The benchmark's answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlannerBenchReport {
    /// Runs with both constraints (the planner as specified).
    pub runs: usize,
    /// Fraction of them that succeeded (`None` without runs).
    pub success_rate: Option<f64>,
    /// Median planning time (seconds).
    pub median_s: Option<f64>,
    /// 95th percentile of the planning time (seconds).
    pub p95_s: Option<f64>,
    /// Fraction of successful grasps the KR5 reaches without contact (1 by construction with the
    /// arm in the search).
    pub arm_reachable_rate: Option<f64>,
    /// Runs whose D was tilted down because the nominal a was not executable.
    pub tilted_runs: usize,
    /// The same scenes with the arm checked only at the end (the design before issue #16).
    pub arm_at_end: ArmAblation,
    /// Runs of every constraint setting that hit the planner's wall-clock safety cap (their
    /// result depends on the machine).
    pub wall_clock_capped: usize,
    /// Seconds inside ε, summed over the main runs.
    pub epsilon_s: f64,
    /// Seconds inside the fingertip IK.
    pub ik_s: f64,
    /// Seconds in validation.
    pub validation_s: f64,
    /// Seconds in the arm check.
    pub arm_s: f64,
    /// The rayon threads the restarts ran on.
    pub threads: usize,
    /// One summary per constraint setting (Fig. 19).
    pub ablations: Vec<AblationSummary>,
    /// Every run.
    pub details: Vec<BenchRun>,
}

fn run(
    scene: &Scene,
    (constraints, arm_check): (Constraints, ArmCheck),
    config: &PlannerBenchConfig,
    robot: &PlannerRobot,
) -> Result<BenchRun, EvalError> {
    let truth = scene
        .problem
        .approach()
        .copied()
        .ok_or(PlannerError::InvalidInput { name: "scene", reason: "benchmark scenes carry their true approach constraint".into() })?;
    let allowed = if constraints.contact() { scene.problem.allowed().to_vec() } else { vec![true; scene.affords.len()] };
    let problem = scene.problem.with_constraints(allowed, constraints.approach().then_some(truth))?;
    let params = PlannerParams { seed: config.seed, arm_check, ..config.params.clone() };
    let report = plan(&problem, &params, robot)?;
    let mut result = BenchRun {
        class: scene.class.name(),
        task: scene.task.name(),
        instance_seed: scene.instance_seed,
        orientation_bin: scene.bin.index(),
        constraints,
        arm_check,
        approach_tilt_deg: report.approach_tilt_deg,
        outcome: report.outcome.reason(),
        wall_clock_capped: matches!(report.outcome, PlanOutcome::WallClockCap { .. }),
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
        let on_part = g.contacts.iter().map(|&i| scene.affords[i]);
        let truth = crate::task_respected::as_planned(&truth, report.approach_tilt_deg)?;
        let verdict = TaskVerdict::judge(scene.class, scene.task, on_part, &g.approach.into_inner(), &truth)?;
        result.contacts_violate = Some(verdict.contacts_violate);
        result.approach_violates = Some(verdict.approach_violates);
        result.violates_task = Some(!verdict.respected());
        result.epsilon = Some(g.epsilon);
        result.residual = Some(g.residual);
        result.approach_angle_deg = Some(verdict.approach_angle_deg);
        result.arm_reachable = Some(g.arm.reachable());
        result.success = verdict.respected() && g.epsilon > 0.0;
    }
    Ok(result)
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
        task_violation_rate: rate(count(&|r| r.violates_task == Some(true)), grasps.len()),
        contact_violation_rate: rate(count(&|r| r.contacts_violate == Some(true)), grasps.len()),
        approach_violation_rate: rate(count(&|r| r.approach_violates == Some(true)), grasps.len()),
        mean_epsilon: (!eps.is_empty()).then(|| eps.iter().sum::<f64>() / eps.len() as f64),
        median_epsilon: quantile(&eps, 0.5),
        median_s: quantile(&times, 0.5),
    }
}

/// Runs the benchmark. Scenes are planned one after another (each plan uses the rayon pool for
/// its restarts), so the timings are per-query latencies; `progress` hears of every scene.
pub fn run_planner_benchmark(
    config: &PlannerBenchConfig,
    robot: &PlannerRobot,
    progress: &dyn Progress,
) -> Result<PlannerBenchReport, EvalError> {
    if config.instances == 0 || config.rotations == 0 || config.points < 3 {
        return Err(EvalError::Settings(format!(
            "need at least one instance and rotation and 3 points, got {}, {}, {}",
            config.instances, config.rotations, config.points
        )));
    }
    let classes = if config.classes.is_empty() { ObjectClass::ALL.to_vec() } else { config.classes.clone() };
    let settings: &[Constraints] = if config.ablations { &Constraints::ALL } else { &Constraints::ALL[..1] };
    let pairs: usize = classes.iter().map(|&c| afforded_tasks(c).len()).sum();
    progress.phase("planner", pairs * config.instances * config.rotations);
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
                        checkpoint(progress)?;
                        details.push(run(&scene, (constraints, ArmCheck::InSearch), config, robot)?);
                    }
                    details.push(run(&scene, (Constraints::Both, ArmCheck::AtEnd), config, robot)?);
                    progress.advance(1);
                }
            }
        }
    }
    let in_search = |r: &&BenchRun| r.arm_check == ArmCheck::InSearch;
    let main: Vec<&BenchRun> = details.iter().filter(|r| r.constraints == Constraints::Both).filter(in_search).collect();
    let at_end: Vec<&BenchRun> = details.iter().filter(|r| r.arm_check == ArmCheck::AtEnd).collect();
    let times: Vec<f64> = main.iter().map(|r| r.time_s).collect();
    let successes = main.iter().filter(|r| r.success).count();
    let reachable = main.iter().filter(|r| r.success && r.arm_reachable == Some(true)).count();
    let sum = |f: &dyn Fn(&PlanStats) -> f64| main.iter().map(|r| f(&r.stats)).sum::<f64>();
    let ablations = settings
        .iter()
        .map(|&c| summarise(c, &details.iter().filter(in_search).filter(|r| r.constraints == c).collect::<Vec<_>>()))
        .collect();
    Ok(PlannerBenchReport {
        runs: main.len(),
        success_rate: rate(successes, main.len()),
        median_s: quantile(&times, 0.5),
        p95_s: quantile(&times, 0.95),
        arm_reachable_rate: rate(reachable, successes),
        tilted_runs: main.iter().filter(|r| r.approach_tilt_deg > 0.0).count(),
        arm_at_end: arm_ablation(&at_end),
        wall_clock_capped: details.iter().filter(|r| r.wall_clock_capped).count(),
        epsilon_s: sum(&|s| s.search.epsilon_s),
        ik_s: sum(&|s| s.search.ik_s),
        validation_s: sum(&|s| s.validation_s),
        arm_s: sum(&|s| s.arm_s),
        threads: rayon::current_num_threads(),
        ablations,
        details,
    })
}

fn arm_ablation(runs: &[&BenchRun]) -> ArmAblation {
    let successes = runs.iter().filter(|r| r.success).count();
    let executable = runs.iter().filter(|r| r.success && r.arm_reachable == Some(true)).count();
    let times: Vec<f64> = runs.iter().map(|r| r.time_s).collect();
    ArmAblation {
        runs: runs.len(),
        success_rate: rate(successes, runs.len()),
        arm_reachable_rate: rate(executable, successes),
        executable_rate: rate(executable, runs.len()),
        median_s: quantile(&times, 0.5),
    }
}

impl PlannerBenchReport {
    /// The whole report (every run included) as pretty JSON, keys sorted (`report.json`).
    pub fn to_json(&self) -> String {
        sorted_json(self, true)
    }
}

impl Report for PlannerBenchReport {
    /// The whole report (every run included) as one line of JSON, keys sorted
    /// (`bench-planner --json`).
    fn summary_json(&self) -> String {
        sorted_json(self, false)
    }

    /// `report.json` and `report.md`.
    fn write(&self, dir: &Path) -> Result<(), EvalError> {
        create_dir(dir)?;
        write_file(dir, "report.json", self.to_json())?;
        write_file(dir, "report.md", self.to_markdown())
    }

    /// The headline and the Fig. 19 table (one row per constraint setting).
    fn to_markdown(&self) -> String {
        let percent = |r: Option<f64>| fixed(r.map(|x| 100.0 * x), 1);
        let mut md = format!(
            "{} runs with both constraints: {} % found a valid grasp; median {} s, p95 {} s; the arm reaches {} % of them ({} threads; {} runs of all settings hit the wall-clock safety cap).\n\n",
            self.runs,
            percent(self.success_rate),
            fixed(self.median_s, 3),
            fixed(self.p95_s, 3),
            percent(self.arm_reachable_rate),
            self.threads,
            self.wall_clock_capped,
        );
        let e = &self.arm_at_end;
        md += &format!(
            "The arm in the search vs the arm checked only at the end (the design before issue #16), same scenes: {} % vs {} % of the runs give a valid grasp the arm reaches ({} % of the at-end grasps are reachable; median {} s vs {} s). {} runs tilted D down by θ because the nominal approach was not executable.\n\n",
            percent(rate(main_executable(self), self.runs)),
            percent(e.executable_rate),
            percent(e.arm_reachable_rate),
            fixed(self.median_s, 3),
            fixed(e.median_s, 3),
            self.tilted_runs,
        );
        md += "| constraints | grasps found | violate the task | contacts on the part to avoid | approach outside D | mean ε | median s |\n|---|---|---|---|---|---|---|\n";
        for a in &self.ablations {
            md += &format!(
                "| {} | {}/{} | {} % | {} % | {} % | {} | {} |\n",
                a.constraints.label(),
                a.grasps,
                a.runs,
                percent(a.task_violation_rate),
                percent(a.contact_violation_rate),
                percent(a.approach_violation_rate),
                fixed(a.mean_epsilon, 3),
                fixed(a.median_s, 3),
            );
        }
        md
    }
}

/// Main runs with a successful grasp the arm reaches.
fn main_executable(r: &PlannerBenchReport) -> usize {
    r.details
        .iter()
        .filter(|d| d.constraints == Constraints::Both && d.arm_check == ArmCheck::InSearch && d.success && d.arm_reachable == Some(true))
        .count()
}

impl Constraints {
    /// The setting as the report's table names it.
    pub fn label(self) -> &'static str {
        match self {
            Constraints::Both => "both (the planner)",
            Constraints::None => "none",
            Constraints::NoApproach => "no approach constraint",
            Constraints::NoContact => "no contact constraint",
        }
    }
}
