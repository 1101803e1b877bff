//! The grasping benchmark (issue #16's protocol): the whole pipeline — detection, the planner
//! with the arm in the search, the arm's motion, the physics check with the table and the lift —
//! (1) on every real mesh of a manifest folder, for every task its true class affords, with
//! seeds `0..seeds` and a random turn about z of its resting pose each, and (2) on held-out
//! generated objects of every class (the first task the class affords, a random turn each), with
//! the task constraints and without them. In the same run, the ablation: the same runs with the
//! arm checked only at the end (the design before #16). "Task respected" is judged from ground
//! truth ([`TaskVerdict`]: the meshes' per-vertex labels and manifest bins, the generator's part
//! labels), never from the pipeline's detections.

use crate::failure_stage::{failure_table, FailureTable};
use crate::progress::checkpoint;
use crate::real_meshes::{read_manifest, ManifestEntry};
use crate::report::{create_dir, write_file};
use crate::scenes::{labelled_samples, LabelledSamples};
use crate::stats::{quantile, rate, upper_median};
use crate::task_respected::as_planned;
use crate::{EvalError, Progress, Report, TaskVerdict};
use affgrasp_constraints::{afforded_tasks, ApproachConstraint};
use affgrasp_core::{ObjectClass, OrientationBin, Task};
use affgrasp_dataset::{dataset_specs, DatasetPlan, Split};
use affgrasp_geometry::io::read_ply;
use affgrasp_geometry::DENSE_SURFACE_POINTS;
use affgrasp_pipeline::{sorted_json, CollisionSource, GraspReport, GraspRequest, GraspRun, Observation, Pipeline, View};
use affgrasp_planner::ArmCheck;
use affgrasp_robot::ObjectPlacement;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Version of [`GraspBenchSummary`] (bumped on any change of its keys or their meaning).
pub const GRASP_BENCH_REPORT_VERSION: u32 = 4;

/// What the benchmark runs.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspBenchConfig {
    /// Real meshes with a `manifest.json` (skipped when it has none).
    pub meshes: PathBuf,
    /// Seeds per real mesh and task: `0..seeds` (each with its own random turn about z).
    pub seeds: u64,
    /// Held-out generated instances per class (0: none).
    pub instances: usize,
    /// Seed of the generated objects' runs and of every random turn.
    pub seed: u64,
    /// Also run everything with the arm checked only at the end (the ablation).
    pub arm_ablation: bool,
    /// The physics check's friction coefficient (`None`: the pipeline's, 0.5); the planner keeps
    /// scoring with its own μ (a sensitivity run: the world's friction differs from the model's).
    pub friction: Option<f64>,
    /// Scales the object density of the planner's hold check and of the physics check (1: the
    /// pipeline's).
    pub density_scale: f64,
    /// Candidates simulated per run until one holds (`None`: the pipeline's
    /// [`affgrasp_pipeline::PipelineConfig::physics_candidates`]).
    pub physics_candidates: Option<usize>,
}

impl Default for GraspBenchConfig {
    fn default() -> Self {
        GraspBenchConfig {
            meshes: PathBuf::from("../shared/meshes"),
            seeds: 4,
            instances: 5,
            seed: 0,
            arm_ablation: true,
            friction: None,
            density_scale: 1.0,
            physics_candidates: None,
        }
    }
}

/// One run, judged against ground truth.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BenchGrasp {
    /// `affgrasp grasp --json` of the run.
    #[serde(flatten)]
    pub report: GraspReport,
    /// The true class.
    pub true_class: ObjectClass,
    /// Whether the CO-CNN found it.
    pub class_correct: bool,
    /// Where the planner checked the arm (`at_end`: the ablation).
    pub arm_check: ArmCheck,
    /// With a grasp: its contacts and approach respect the task by the true labels and cone
    /// (the cone tilted as the run tilted it, [`as_planned`]).
    pub task_respected: Option<bool>,
}

impl BenchGrasp {
    /// A grasp the arm reaches along a collision-free motion.
    fn reached(&self) -> bool {
        self.report.found && self.report.arm.reachable
    }

    /// Reached, lifted off the table and the task respected: issue #16's headline.
    pub fn lifted_with_task(&self) -> bool {
        self.reached() && self.report.lifted() && self.task_respected == Some(true)
    }

    /// Reached and held through the whole protocol with the task respected.
    pub fn held_with_task(&self) -> bool {
        self.reached() && self.report.held() && self.task_respected == Some(true)
    }
}

/// A real-mesh run the pipeline returned an error on (a file it cannot use, an object outside
/// its size bounds, …): counted as a run without a grasp, at [`crate::FailureStage::Error`], and
/// the benchmark goes on with the next one.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BenchRunError {
    /// The mesh file.
    pub input: PathBuf,
    /// The task.
    pub task: Task,
    /// The seed.
    pub seed: u64,
    /// The manifest's class.
    pub true_class: ObjectClass,
    /// The design run (`at_end`: the ablation).
    pub arm_check: ArmCheck,
    /// The pipeline's error, one line.
    pub error: String,
}

/// One real-mesh run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RealMeshGrasp {
    /// The run.
    #[serde(flatten)]
    pub run: BenchGrasp,
    /// The manifest's orientation bin (`None` for rotationally symmetric classes).
    pub true_orientation_bin: Option<u32>,
    /// The found bin's error (degrees).
    pub orientation_error_deg: Option<f64>,
}

/// Rates over a set of runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ArmRates {
    /// Runs.
    pub runs: usize,
    /// Fraction with a grasp found.
    pub found: Option<f64>,
    /// Fraction of the grasps found that the arm reaches along a collision-free motion.
    pub reached_of_found: Option<f64>,
    /// Fraction of the runs reached, lifted and with the task respected.
    pub lifted_with_task: Option<f64>,
    /// Fraction of the runs reached and held through the whole protocol with the task respected.
    pub held_with_task: Option<f64>,
    /// Fraction of the runs whose D was tilted (the nominal approach not executable).
    pub tilted: Option<f64>,
    /// Median seconds of `grasp`, end to end (the networks loaded once before).
    pub median_total_s: Option<f64>,
    /// Longest.
    pub max_total_s: Option<f64>,
    /// Median seconds planning the arm's motion (of the runs with a motion).
    pub median_motion_s: Option<f64>,
}

impl ArmRates {
    /// The rates of `runs` and of `errors` more runs that ended in a pipeline error (runs without
    /// a grasp; they have no timings).
    pub(crate) fn of<'a>(runs: impl IntoIterator<Item = &'a BenchGrasp>, errors: usize) -> Self {
        let runs: Vec<&BenchGrasp> = runs.into_iter().collect();
        let all = runs.len() + errors;
        let count = |f: &dyn Fn(&BenchGrasp) -> bool| runs.iter().filter(|r| f(r)).count();
        let found = count(&|r| r.report.found);
        let totals: Vec<f64> = runs.iter().map(|r| r.report.timings_s.total).collect();
        let motion: Vec<f64> = runs.iter().filter_map(|r| r.report.arm.planning_s).collect();
        ArmRates {
            runs: all,
            found: rate(found, all),
            reached_of_found: rate(count(&|r| r.reached()), found),
            lifted_with_task: rate(count(&|r| r.lifted_with_task()), all),
            held_with_task: rate(count(&|r| r.held_with_task()), all),
            tilted: rate(count(&|r| r.report.approach_tilt_deg > 0.0), all),
            median_total_s: upper_median(&totals),
            max_total_s: quantile(&totals, 1.0),
            median_motion_s: upper_median(&motion),
        }
    }
}

/// The real meshes in numbers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RealMeshSummary {
    /// Meshes run.
    pub meshes: usize,
    /// Runs with the arm in the search (meshes × afforded tasks × seeds), those that ended in a
    /// pipeline error included.
    pub runs: usize,
    /// Of those runs, how many ended in a pipeline error ([`GraspBenchReport::errors`]).
    pub errors: usize,
    /// Of those runs, the CO-CNN found the true class.
    pub class_correct: usize,
    /// Fraction of the runs reached and held through the whole protocol (`None` without runs).
    pub grasped_and_held_rate: Option<f64>,
    /// The pipeline as shipped: the arm in the search.
    pub arm_in_search: ArmRates,
    /// The ablation: the arm checked only at the end (`None` when not run).
    pub arm_at_end: Option<ArmRates>,
    /// Where the runs with the arm in the search stopped, per true class.
    pub failures: FailureTable,
}

/// The generated objects in numbers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GeneratedSummary {
    /// Objects run.
    pub objects: usize,
    /// With the task constraints and the arm in the search (the pipeline as shipped).
    pub constrained: ArmRates,
    /// Without the task constraints.
    pub unconstrained: ArmRates,
    /// With the task constraints and the arm checked only at the end (`None` when not run).
    pub arm_at_end: Option<ArmRates>,
    /// Where the constrained runs with the arm in the search stopped, per class.
    pub failures: FailureTable,
}

/// The headline numbers (`bench-grasp --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GraspBenchSummary {
    /// [`GRASP_BENCH_REPORT_VERSION`].
    pub version: u32,
    /// The real meshes.
    pub real_meshes: RealMeshSummary,
    /// The generated objects.
    pub generated: GeneratedSummary,
}

/// How the benchmark was run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GraspBenchSettings {
    /// [`GraspBenchConfig::seeds`].
    pub seeds: u64,
    /// [`GraspBenchConfig::instances`].
    pub instances: usize,
    /// [`GraspBenchConfig::seed`].
    pub seed: u64,
    /// The reproducing command.
    pub command: String,
}

/// Everything the benchmark measured (`report.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GraspBenchReport {
    /// The headline numbers.
    pub summary: GraspBenchSummary,
    /// Every real-mesh run.
    pub real_meshes: Vec<RealMeshGrasp>,
    /// Every real-mesh run the pipeline returned an error on.
    pub errors: Vec<BenchRunError>,
    /// Every generated-object run (`constrained` first, then `unconstrained`, then the ablation).
    pub generated: Vec<GeneratedGrasp>,
    /// How it was run.
    pub settings: GraspBenchSettings,
}

/// One generated-object run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GeneratedGrasp {
    /// The run.
    #[serde(flatten)]
    pub run: BenchGrasp,
    /// With the task constraints.
    pub constrained: bool,
    /// The generator's seed.
    pub instance: u64,
}

/// The pipeline as given, its copy with the arm checked only at the end, and its copy without
/// task constraints.
struct Designs {
    shipped: Pipeline,
    at_end: Option<Pipeline>,
    unconstrained: Pipeline,
}

impl Designs {
    fn new(pipeline: &Pipeline, config: &GraspBenchConfig) -> Result<Self, EvalError> {
        let mut shipped = pipeline.config().clone();
        shipped.settle.friction = config.friction.unwrap_or(shipped.settle.friction);
        shipped.settle.density *= config.density_scale;
        shipped.physics_candidates = config.physics_candidates.unwrap_or(shipped.physics_candidates);
        let pipeline = &pipeline.with_config(shipped)?;
        let ablation = config.arm_ablation;
        let mut at_end = pipeline.config().clone();
        at_end.planner.arm_check = ArmCheck::AtEnd;
        let mut unconstrained = pipeline.config().clone();
        unconstrained.constrained = false;
        Ok(Designs {
            shipped: pipeline.clone(),
            at_end: ablation.then(|| pipeline.with_config(at_end)).transpose()?,
            unconstrained: pipeline.with_config(unconstrained)?,
        })
    }

    /// The designs every object is run with: the shipped one, the ablation, and (generated objects) the unconstrained one.
    fn runs(&self, unconstrained: bool) -> Vec<(&Pipeline, ArmCheck, bool)> {
        let mut out = vec![(&self.shipped, ArmCheck::InSearch, true)];
        out.extend(self.at_end.as_ref().map(|p| (p, ArmCheck::AtEnd, true)));
        if unconstrained {
            out.push((&self.unconstrained, ArmCheck::InSearch, false));
        }
        out
    }
}

/// A random turn about z (degrees, `[0, 360)`) for run `k` of `stream`.
pub(crate) fn random_yaw(seed: u64, stream: u64) -> f64 {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    rng.random_range(0.0..360.0)
}

/// Runs the benchmark (see the module documentation).
pub fn run_grasp_benchmark(pipeline: &Pipeline, config: &GraspBenchConfig, progress: &dyn Progress) -> Result<GraspBenchReport, EvalError> {
    let designs = Designs::new(pipeline, config)?;
    let (real, errors) = real_meshes(&designs, config, progress)?;
    let generated = generated(&designs, config, progress)?;
    let shipped = |r: &&RealMeshGrasp| r.run.arm_check == ArmCheck::InSearch;
    let in_search: Vec<&BenchGrasp> = real.iter().filter(shipped).map(|r| &r.run).collect();
    let errors_of = |check: ArmCheck| errors.iter().filter(move |e| e.arm_check == check);
    let in_search_errors = errors_of(ArmCheck::InSearch).count();
    let held = in_search.iter().filter(|r| r.report.held() && r.reached()).count();
    let inputs = real.iter().filter_map(|r| r.run.report.input.as_ref()).chain(errors.iter().map(|e| &e.input));
    let real_summary = RealMeshSummary {
        meshes: inputs.collect::<std::collections::BTreeSet<_>>().len(),
        runs: in_search.len() + in_search_errors,
        errors: in_search_errors,
        class_correct: in_search.iter().filter(|r| r.class_correct).count(),
        grasped_and_held_rate: rate(held, in_search.len() + in_search_errors),
        arm_in_search: ArmRates::of(in_search.iter().copied(), in_search_errors),
        arm_at_end: config
            .arm_ablation
            .then(|| ArmRates::of(real.iter().filter(|r| !shipped(r)).map(|r| &r.run), errors_of(ArmCheck::AtEnd).count())),
        failures: failure_table(in_search.iter().copied(), errors_of(ArmCheck::InSearch).map(|e| e.true_class)),
    };
    let select =
        |constrained: bool, check: ArmCheck| generated.iter().filter(move |g| g.constrained == constrained && g.run.arm_check == check);
    let gen_summary = GeneratedSummary {
        objects: select(true, ArmCheck::InSearch).count(),
        constrained: ArmRates::of(select(true, ArmCheck::InSearch).map(|g| &g.run), 0),
        unconstrained: ArmRates::of(select(false, ArmCheck::InSearch).map(|g| &g.run), 0),
        arm_at_end: config.arm_ablation.then(|| ArmRates::of(select(true, ArmCheck::AtEnd).map(|g| &g.run), 0)),
        failures: failure_table(select(true, ArmCheck::InSearch).map(|g| &g.run), []),
    };
    Ok(GraspBenchReport {
        summary: GraspBenchSummary { version: GRASP_BENCH_REPORT_VERSION, real_meshes: real_summary, generated: gen_summary },
        real_meshes: real,
        errors,
        generated,
        settings: GraspBenchSettings {
            seeds: config.seeds,
            instances: config.instances,
            seed: config.seed,
            command: format!(
                "cargo run --release -- bench-grasp --seeds {} --instances {} --seed {}{}{}{}{}",
                config.seeds,
                config.instances,
                config.seed,
                if config.arm_ablation { "" } else { " --no-arm-ablation" },
                config.friction.map_or(String::new(), |m| format!(" --friction {m}")),
                if config.density_scale == 1.0 { String::new() } else { format!(" --density-scale {}", config.density_scale) },
                config.physics_candidates.map_or(String::new(), |k| format!(" --physics-candidates {k}"))
            ),
        },
    })
}

/// Every (mesh, afforded task, seed) of the manifest with the shipped design and the ablation,
/// and the runs the pipeline returned an error on.
fn real_meshes(
    designs: &Designs,
    config: &GraspBenchConfig,
    progress: &dyn Progress,
) -> Result<(Vec<RealMeshGrasp>, Vec<BenchRunError>), EvalError> {
    if !config.meshes.join("manifest.json").exists() {
        return Ok((Vec::new(), Vec::new()));
    }
    let manifest = read_manifest(&config.meshes)?;
    let runs: usize = manifest.iter().map(|e| e.class.parse::<ObjectClass>().map_or(0, |c| afforded_tasks(c).len())).sum();
    progress.phase("real meshes", runs * config.seeds as usize);
    let (mut rows, mut errors) = (Vec::new(), Vec::new());
    for (m, entry) in manifest.iter().enumerate() {
        let class: ObjectClass = entry.class.parse()?;
        let labelled = LabelledMesh::read(&config.meshes, entry)?;
        let file = config.meshes.join(&entry.file);
        for task in afforded_tasks(class) {
            for seed in 0..config.seeds {
                let stream = (m * Task::ALL.len() + task.index()) as u64 * 1000 + seed;
                let placement = default_spot(&designs.shipped, random_yaw(config.seed, stream));
                for (pipeline, arm_check, _) in designs.runs(false) {
                    checkpoint(progress)?;
                    let request =
                        GraspRequest { input: Some(&file), task, view: View::full(seed), seed, log: None, placement: Some(placement) };
                    let (run, report) = match pipeline.grasp_file(&request) {
                        Ok(done) => done,
                        Err(e) => {
                            let error = e.to_string();
                            errors.push(BenchRunError { input: file.clone(), task, seed, true_class: class, arm_check, error });
                            continue;
                        }
                    };
                    let truth = entry.orientation_bin.map(OrientationBin::new).transpose()?;
                    let cone_bin = truth.unwrap_or(OrientationBin::nearest(0.0));
                    let on_part = |k: usize| run.grasp().is_some_and(|g| labelled.affords(&g.targets[k].position, task));
                    let task_respected = judge(&run, (class, task), on_part, cone_bin, pipeline.config().approach_tolerance_deg)?;
                    let found = OrientationBin::new(report.orientation_bin as u32)?;
                    rows.push(RealMeshGrasp {
                        run: BenchGrasp { class_correct: report.class == class, true_class: class, arm_check, task_respected, report },
                        true_orientation_bin: entry.orientation_bin,
                        orientation_error_deg: truth.and_then(|b| found.error_deg(b, class)),
                    });
                }
                progress.advance(1);
            }
        }
    }
    Ok((rows, errors))
}

/// The workcell's default spot for the object, turned by `yaw_deg`.
pub(crate) fn default_spot(pipeline: &Pipeline, yaw_deg: f64) -> ObjectPlacement {
    let spot = pipeline.robot().workcell.default_object;
    ObjectPlacement::new(spot.x_m, spot.y_m, yaw_deg)
}

/// A real mesh's labelled PLY (the same surface as the mesh the pipeline reads): its vertices
/// and their labels.
pub(crate) struct LabelledMesh {
    pub(crate) vertices: Vec<affgrasp_geometry::Point>,
    pub(crate) labels: Vec<u8>,
}

impl LabelledMesh {
    pub(crate) fn read(dir: &Path, entry: &ManifestEntry) -> Result<Self, EvalError> {
        let path = dir.join(&entry.labels);
        let ply = read_ply(&path)?;
        let labels = ply.labels.ok_or_else(|| EvalError::Manifest { path: path.clone(), reason: "no per-vertex label".into() })?;
        Ok(LabelledMesh { vertices: ply.points, labels })
    }

    /// Whether the surface at `p` (object frame) affords `task`: the label of the nearest vertex.
    /// The pipeline reads the welded OBJ, whose samples carry no vertex labels, so a contact is
    /// labelled by its nearest labelled vertex (the scans' vertices lie a few millimetres apart).
    pub(crate) fn affords(&self, p: &affgrasp_geometry::Point, task: Task) -> bool {
        let nearest = self.vertices.iter().enumerate().min_by(|a, b| (a.1 - p).norm_squared().total_cmp(&(b.1 - p).norm_squared()));
        nearest.is_some_and(|(i, _)| self.labels[i] == task.affordance().id())
    }
}

/// The task verdict of `run`'s grasp (`None` without one): `on_part(k)` says whether contact k
/// lies on a part that truly affords the task; the true cone from the true bin, tilted as the
/// run tilted it.
pub(crate) fn judge(
    run: &GraspRun,
    (class, task): (ObjectClass, Task),
    on_part: impl Fn(usize) -> bool,
    bin: OrientationBin,
    tolerance: f64,
) -> Result<Option<bool>, EvalError> {
    let Some(g) = run.grasp() else { return Ok(None) };
    let cone = as_planned(&ApproachConstraint::new(class, task, bin, tolerance)?, run.approach_tilt_deg)?;
    Ok(Some(TaskVerdict::judge(class, task, (0..3).map(on_part), &g.approach.into_inner(), &cone)?.respected()))
}

/// `instances` held-out generated objects per class, each turned into its orientation bin and
/// resting at a random turn, with every design.
fn generated(designs: &Designs, config: &GraspBenchConfig, progress: &dyn Progress) -> Result<Vec<GeneratedGrasp>, EvalError> {
    let test = dataset_specs(&DatasetPlan { objects_per_class: 1000, split: Split::Test, partial: false, epoch: 0 });
    let specs: Vec<_> = ObjectClass::ALL.iter().flat_map(|&c| test.iter().filter(move |s| s.class == c).take(config.instances)).collect();
    progress.phase("generated", specs.len());
    let mut rows = Vec::new();
    for (k, spec) in specs.iter().enumerate() {
        let (class, task) = (spec.class, afforded_tasks(spec.class)[0]);
        let LabelledSamples { mesh, samples, affords } =
            labelled_samples(class, task, spec.instance, spec.orientation, DENSE_SURFACE_POINTS, config.seed ^ spec.instance)?;
        let placement = default_spot(&designs.shipped, random_yaw(config.seed, 1_000_000 + k as u64));
        let observation = Observation {
            cloud: samples.cloud,
            collision_mesh: mesh.clone(),
            collision_source: CollisionSource::Mesh,
            physical_mesh: mesh,
            camera: None,
            placement: Some(placement),
            obstacles: Vec::new(),
            cleaning: None,
            source_indices: None,
            table_top_z_m: None,
            scene: None,
            scene_cloud: None,
            seen_cloud: None,
        };
        for (pipeline, arm_check, constrained) in designs.runs(true) {
            checkpoint(progress)?;
            let run = pipeline.grasp(&observation, task, config.seed)?;
            let request =
                GraspRequest { input: None, task, view: View::full(config.seed), seed: config.seed, log: None, placement: Some(placement) };
            let report = GraspReport::new(&request, &run, 0.0, 0.0, run.timings.total_s);
            let on_part = |k: usize| run.grasp().is_some_and(|g| affords[run.planner_points[g.contacts[k]]]);
            let task_respected = judge(&run, (class, task), on_part, spec.orientation, pipeline.config().approach_tolerance_deg)?;
            let run = BenchGrasp { class_correct: report.class == class, true_class: class, arm_check, task_respected, report };
            rows.push(GeneratedGrasp { run, constrained, instance: spec.instance });
        }
        progress.advance(1);
    }
    Ok(rows)
}

impl GraspBenchReport {
    /// The whole report as pretty JSON, keys sorted (`report.json`).
    pub fn to_json(&self) -> String {
        sorted_json(self, true)
    }
}

impl Report for GraspBenchReport {
    fn summary_json(&self) -> String {
        sorted_json(&self.summary, false)
    }

    /// `report.json` and `report.md`.
    fn write(&self, dir: &Path) -> Result<(), EvalError> {
        create_dir(dir)?;
        write_file(dir, "report.json", self.to_json())?;
        write_file(dir, "report.md", self.to_markdown())
    }

    fn to_markdown(&self) -> String {
        crate::bench_grasp_markdown::markdown(self)
    }
}
