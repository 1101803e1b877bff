//! The noise benchmark (issue #19): what sensor noise does to the pipeline. Each object is seen
//! as a bare cloud of [`NOISE_CLOUD_POINTS`] surface samples without normals — the input a depth
//! camera gives — corrupted at every [`NoiseLevel`] (Gaussian noise of σ on each coordinate, and
//! a share of outliers), then run through `affgrasp grasp` as it runs on a cloud file: normals
//! estimated, the planner on the cloud's voxel shell, the arm's motion, and the physics check
//! on the object's true mesh (the world is what it is, whatever the camera saw).
//!
//! Objects: (1) every real mesh of a manifest folder, every task its class affords, seeds
//! `0..seeds`, each at a random turn about z; (2) held-out generated objects, the first task
//! their class affords. Measured per level, from ground truth only (the meshes' per-vertex
//! labels and manifest bins, the generator's part labels): class right, orientation within one
//! bin, affordance F1 of the task on the inlier points, grasp found, and held through the whole
//! physics protocol with the task respected.

use crate::bench_grasp::{default_spot, judge, random_yaw, BenchGrasp, LabelledMesh};
use crate::failure_stage::{failure_table, FailureTable};
use crate::metrics::BinaryCounts;
use crate::plots::{curves_png, Curve, Curves};
use crate::progress::checkpoint;
use crate::real_meshes::read_manifest;
use crate::report::{create_dir, write_file};
use crate::scenes::labelled_samples;
use crate::stats::rate;
use crate::{EvalError, Progress, Report};
use affgrasp_constraints::afforded_tasks;
use affgrasp_core::{ObjectClass, OrientationBin, Task};
use affgrasp_dataset::{dataset_specs, DatasetPlan, Split};
use affgrasp_geometry::io::read_ply;
use affgrasp_geometry::{sample_surface, Point, PointCloud, TriMesh, Vector};
use affgrasp_pipeline::{sorted_json, GraspReport, GraspRequest, Observation, Pipeline, View};
use affgrasp_planner::ArmCheck;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use rayon::prelude::*;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Version of [`NoiseBenchSummary`] (bumped on any change of its keys or their meaning).
pub const NOISE_BENCH_REPORT_VERSION: u32 = 2;

/// Points per cloud: what a depth camera at arm's length sees of a hand-sized object.
pub const NOISE_CLOUD_POINTS: usize = 30_000;

/// How far outliers may lie outside the object's bounding box, as a share of its diagonal.
const OUTLIER_MARGIN: f64 = 0.2;

/// One corruption of a clean cloud.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NoiseLevel {
    /// Standard deviation of the Gaussian noise added to each coordinate (millimetres).
    pub sigma_mm: f64,
    /// Outliers added, as a percentage of the cloud's points.
    pub outlier_percent: f64,
}

impl NoiseLevel {
    /// `points` with N(0, σ²) added to every coordinate, then `outlier_percent` % as many
    /// outliers appended (after the inliers, so index `i < points.len()` is still point `i`):
    /// uniform in the points' bounding box grown by a fifth of its diagonal on every side but
    /// the bottom — nothing below the lowest point, where the table is. Deterministic in `seed`.
    pub fn corrupt(&self, points: &[Point], seed: u64) -> Result<Vec<Point>, EvalError> {
        self.check()?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let noise = Normal::new(0.0, self.sigma_mm / 1000.0).map_err(|e| EvalError::Settings(e.to_string()))?;
        let mut out: Vec<Point> = points.iter().map(|p| p + Vector::from_fn(|_, _| noise.sample(&mut rng))).collect();
        let Some(first) = points.first() else { return Ok(out) };
        let (lo, hi) = points.iter().fold((*first, *first), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
        let margin = OUTLIER_MARGIN * (hi - lo).norm();
        let outliers = (points.len() as f64 * self.outlier_percent / 100.0).round() as usize;
        for _ in 0..outliers {
            out.push(Point::new(
                rng.random_range(lo.x - margin..=hi.x + margin),
                rng.random_range(lo.y - margin..=hi.y + margin),
                rng.random_range(lo.z..=hi.z + margin),
            ));
        }
        Ok(out)
    }

    fn check(&self) -> Result<(), EvalError> {
        if !(self.sigma_mm.is_finite() && (0.0..=50.0).contains(&self.sigma_mm)) {
            return Err(EvalError::Settings(format!("noise σ {} mm is not in 0 … 50 mm", self.sigma_mm)));
        }
        if !(self.outlier_percent.is_finite() && (0.0..=50.0).contains(&self.outlier_percent)) {
            return Err(EvalError::Settings(format!("outlier share {} % is not in 0 … 50 %", self.outlier_percent)));
        }
        Ok(())
    }
}

/// What the benchmark runs: every σ with every outlier share.
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseBenchConfig {
    /// Real meshes with a `manifest.json` (skipped when it has none).
    pub meshes: PathBuf,
    /// Seeds per real mesh and task: `0..seeds`.
    pub seeds: u64,
    /// Held-out generated instances per class (0: none).
    pub instances: usize,
    /// Seed of the generated objects' runs, of every random turn and of the noise.
    pub seed: u64,
    /// Noise σ per coordinate (millimetres).
    pub sigmas_mm: Vec<f64>,
    /// Outlier shares (percent of the points).
    pub outlier_percents: Vec<f64>,
    /// Points per clean cloud.
    pub points: usize,
}

impl Default for NoiseBenchConfig {
    fn default() -> Self {
        NoiseBenchConfig {
            meshes: PathBuf::from("../shared/meshes"),
            seeds: 2,
            instances: 2,
            seed: 0,
            sigmas_mm: vec![0.0, 1.0, 2.0, 4.0],
            outlier_percents: vec![0.0, 2.0, 5.0],
            points: NOISE_CLOUD_POINTS,
        }
    }
}

impl NoiseBenchConfig {
    /// Every (σ, outlier share), σ varying fastest.
    pub fn levels(&self) -> Vec<NoiseLevel> {
        self.outlier_percents
            .iter()
            .flat_map(|&outlier_percent| self.sigmas_mm.iter().map(move |&sigma_mm| NoiseLevel { sigma_mm, outlier_percent }))
            .collect()
    }
}

/// Where a run's object came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NoiseSource {
    /// A real mesh of the manifest.
    Real,
    /// A held-out generated object.
    Generated,
}

/// One run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NoiseRun {
    /// The grasp and its verdict.
    #[serde(flatten)]
    pub run: BenchGrasp,
    /// Where the object came from.
    pub source: NoiseSource,
    /// The real mesh's file, or `"<class> #<instance>"`.
    pub object: String,
    /// The corruption.
    pub level: NoiseLevel,
    /// The found orientation bin's error (degrees; `None` for rotationally symmetric classes).
    pub orientation_error_deg: Option<f64>,
    /// The task's affordance detection on the inlier points against their true labels.
    pub affordance: BinaryCounts,
}

/// A run the pipeline returned an error on (a corrupted cloud it cannot use, …): a run without
/// a class read or a grasp, counted as a failure in every rate of its level, at
/// [`crate::FailureStage::Error`]; the benchmark goes on.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NoiseRunError {
    /// Where the object came from.
    pub source: NoiseSource,
    /// The real mesh's file, or `"<class> #<instance>"`.
    pub object: String,
    /// The true class.
    pub true_class: ObjectClass,
    /// The task.
    pub task: Task,
    /// The seed.
    pub seed: u64,
    /// The corruption.
    pub level: NoiseLevel,
    /// The pipeline's error, one line.
    pub error: String,
}

/// The rates of one source at one level.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NoiseRates {
    /// Where the objects came from.
    pub source: NoiseSource,
    /// The corruption.
    pub level: NoiseLevel,
    /// Runs, those that ended in a pipeline error included.
    pub runs: usize,
    /// Of those, runs the pipeline returned an error on.
    pub errors: usize,
    /// The CO-CNN's class right.
    pub class_correct: Option<f64>,
    /// Of the runs of a class with an orientation, the bin within 10° of the truth.
    pub orientation_within_10_deg: Option<f64>,
    /// The task's affordance F1 over the inliers of every run, pooled.
    pub affordance_f1: Option<f64>,
    /// A grasp found (with simulation in the loop: one that held in physics).
    pub found: Option<f64>,
    /// Reached, held through the whole protocol and the task respected.
    pub held_with_task: Option<f64>,
    /// Where the runs stopped, per true class.
    pub failures: FailureTable,
}

/// The headline numbers (`bench-noise --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NoiseBenchSummary {
    /// [`NOISE_BENCH_REPORT_VERSION`].
    pub version: u32,
    /// Per source, per level (σ varying fastest).
    pub rates: Vec<NoiseRates>,
}

/// Everything the benchmark measured (`report.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NoiseBenchReport {
    /// The headline numbers.
    pub summary: NoiseBenchSummary,
    /// Every run.
    pub runs: Vec<NoiseRun>,
    /// Every run the pipeline returned an error on.
    pub errors: Vec<NoiseRunError>,
    /// The reproducing command.
    pub command: String,
    /// The σ values swept (for the curves).
    #[serde(skip)]
    sigmas_mm: Vec<f64>,
    /// The outlier shares swept.
    #[serde(skip)]
    outlier_percents: Vec<f64>,
}

/// One object to corrupt and grasp.
struct Subject {
    source: NoiseSource,
    object: String,
    class: ObjectClass,
    task: Task,
    seed: u64,
    /// The true orientation (`None`: a rotationally symmetric class).
    bin: Option<OrientationBin>,
    yaw_deg: f64,
    mesh: TriMesh,
    clean: Vec<Point>,
    /// A_t of each clean point by ground truth.
    affords: Vec<bool>,
    /// The real mesh's labelled vertices (task verdict of the contacts).
    labelled: Option<LabelledMesh>,
}

/// Runs the benchmark (see the module documentation).
pub fn run_noise_benchmark(pipeline: &Pipeline, config: &NoiseBenchConfig, progress: &dyn Progress) -> Result<NoiseBenchReport, EvalError> {
    let levels = config.levels();
    if levels.is_empty() {
        return Err(EvalError::Settings("no noise level: give at least one σ and one outlier share".into()));
    }
    for level in &levels {
        level.check()?;
    }
    if config.points < 100 {
        return Err(EvalError::Settings(format!("{} points per cloud, at least 100 are needed", config.points)));
    }
    let mut subjects = real_subjects(config)?;
    subjects.extend(generated_subjects(config)?);
    let jobs: Vec<(&Subject, NoiseLevel, u64)> = levels
        .iter()
        .enumerate()
        .flat_map(|(l, level)| subjects.iter().enumerate().map(move |(s, subject)| (subject, *level, (l * 100_000 + s) as u64)))
        .collect();
    progress.phase("noisy clouds", jobs.len());
    let runs = jobs
        .par_iter()
        .map(|&(subject, level, stream)| {
            checkpoint(progress)?;
            let run = run_one(pipeline, subject, level, config.seed ^ stream.wrapping_mul(0x9E37_79B9_7F4A_7C15));
            progress.advance(1);
            run
        })
        .collect::<Result<Vec<_>, _>>()?;
    let (runs, errors): (Vec<_>, Vec<_>) = runs.into_iter().partition(Result::is_ok);
    let runs: Vec<NoiseRun> = runs.into_iter().flatten().collect();
    let errors: Vec<NoiseRunError> = errors.into_iter().filter_map(Result::err).collect();
    let mut rates = Vec::new();
    for source in [NoiseSource::Real, NoiseSource::Generated] {
        for level in &levels {
            let of: Vec<&NoiseRun> = runs.iter().filter(|r| r.source == source && r.level == *level).collect();
            let failed: Vec<&NoiseRunError> = errors.iter().filter(|e| e.source == source && e.level == *level).collect();
            if !of.is_empty() || !failed.is_empty() {
                rates.push(NoiseRates::of(source, *level, &of, &failed));
            }
        }
    }
    let list = |v: &[f64]| v.iter().map(f64::to_string).collect::<Vec<_>>().join(",");
    Ok(NoiseBenchReport {
        summary: NoiseBenchSummary { version: NOISE_BENCH_REPORT_VERSION, rates },
        runs,
        errors,
        command: format!(
            "cargo run --release -- bench-noise --meshes {} --seeds {} --instances {} --seed {} --sigma-mm {} --outlier-percent {} --points {}",
            config.meshes.display(),
            config.seeds,
            config.instances,
            config.seed,
            list(&config.sigmas_mm),
            list(&config.outlier_percents),
            config.points
        ),
        sigmas_mm: config.sigmas_mm.clone(),
        outlier_percents: config.outlier_percents.clone(),
    })
}

impl NoiseRates {
    /// The rates of `runs` and of the `errors` runs, which count as failures everywhere (no class
    /// read, no orientation, no grasp) but in the affordance F1 (no detection to score).
    fn of(source: NoiseSource, level: NoiseLevel, runs: &[&NoiseRun], errors: &[&NoiseRunError]) -> Self {
        let count = |f: &dyn Fn(&NoiseRun) -> bool| runs.iter().filter(|r| f(r)).count();
        let all = runs.len() + errors.len();
        let oriented =
            count(&|r| r.orientation_error_deg.is_some()) + errors.iter().filter(|e| !e.true_class.is_rotationally_symmetric()).count();
        let pooled = runs.iter().fold(BinaryCounts::default(), |acc, r| acc.merged(r.affordance));
        let labelled_positive = pooled.tp + pooled.fn_ + pooled.fp > 0;
        NoiseRates {
            source,
            level,
            runs: all,
            errors: errors.len(),
            class_correct: rate(count(&|r| r.run.class_correct), all),
            orientation_within_10_deg: rate(count(&|r| r.orientation_error_deg.is_some_and(|e| e <= 10.0)), oriented),
            affordance_f1: labelled_positive.then(|| pooled.f1()),
            found: rate(count(&|r| r.run.report.found), all),
            held_with_task: rate(count(&|r| r.run.held_with_task()), all),
            failures: failure_table(runs.iter().map(|r| &r.run), errors.iter().map(|e| e.true_class)),
        }
    }
}

/// Every (real mesh, afforded task, seed), with its clean samples and their labels.
fn real_subjects(config: &NoiseBenchConfig) -> Result<Vec<Subject>, EvalError> {
    if !config.meshes.join("manifest.json").exists() {
        return Ok(Vec::new());
    }
    let mut out = Vec::new();
    for (m, entry) in read_manifest(&config.meshes)?.iter().enumerate() {
        let class: ObjectClass = entry.class.parse()?;
        let path = config.meshes.join(&entry.labels);
        let bad = |reason: &str| EvalError::Manifest { path: path.clone(), reason: reason.to_string() };
        let ply = read_ply(&path)?;
        let vertex_labels = ply.labels.clone().ok_or_else(|| bad("no per-vertex label"))?;
        let mesh = TriMesh::new(ply.points.clone(), ply.faces.clone().ok_or_else(|| bad("no faces"))?)?;
        let bin = entry.orientation_bin.map(OrientationBin::new).transpose()?;
        for task in afforded_tasks(class) {
            for seed in 0..config.seeds {
                let samples = sample_surface(&mesh, config.points, seed)?;
                let affords = samples
                    .faces
                    .iter()
                    .map(|&f| {
                        let [a, b, c] = mesh.faces()[f as usize].map(|v| vertex_labels[v as usize]);
                        // The face's majority label (the first vertex's when all three differ).
                        (if b == c { b } else { a }) == task.affordance().id()
                    })
                    .collect();
                let stream = (m * Task::ALL.len() + task.index()) as u64 * 1000 + seed;
                out.push(Subject {
                    source: NoiseSource::Real,
                    object: entry.file.clone(),
                    class,
                    task,
                    seed,
                    bin,
                    yaw_deg: random_yaw(config.seed, stream),
                    mesh: mesh.clone(),
                    clean: samples.cloud.points().to_vec(),
                    affords,
                    labelled: Some(LabelledMesh { vertices: ply.points.clone(), labels: vertex_labels.clone() }),
                });
            }
        }
    }
    Ok(out)
}

/// `instances` held-out generated objects per class, turned into their orientation bins.
fn generated_subjects(config: &NoiseBenchConfig) -> Result<Vec<Subject>, EvalError> {
    let test = dataset_specs(&DatasetPlan { objects_per_class: 1000, split: Split::Test, partial: false, epoch: 0 });
    let specs = ObjectClass::ALL.iter().flat_map(|&c| test.iter().filter(move |s| s.class == c).take(config.instances));
    specs
        .enumerate()
        .map(|(k, spec)| {
            let task = afforded_tasks(spec.class)[0];
            let s = labelled_samples(spec.class, task, spec.instance, spec.orientation, config.points, config.seed ^ spec.instance)?;
            Ok(Subject {
                source: NoiseSource::Generated,
                object: format!("{} #{}", spec.class, spec.instance),
                class: spec.class,
                task,
                seed: config.seed,
                bin: (!spec.class.is_rotationally_symmetric()).then_some(spec.orientation),
                yaw_deg: random_yaw(config.seed, 1_000_000 + k as u64),
                mesh: s.mesh,
                clean: s.samples.cloud.points().to_vec(),
                affords: s.affords,
                labelled: None,
            })
        })
        .collect()
}

/// `subject` corrupted at `level` (noise drawn with `noise_seed`), grasped and judged; the
/// pipeline's error on it as an error run.
fn run_one(
    pipeline: &Pipeline,
    subject: &Subject,
    level: NoiseLevel,
    noise_seed: u64,
) -> Result<Result<NoiseRun, NoiseRunError>, EvalError> {
    let seen = level.corrupt(&subject.clean, noise_seed)?;
    let placement = default_spot(pipeline, subject.yaw_deg);
    let attempt = || -> Result<_, affgrasp_pipeline::PipelineError> {
        let observation = Observation {
            physical_mesh: subject.mesh.clone(),
            ..Observation::of_cloud(PointCloud::new(seen)?, pipeline.config().shell_voxel)?
        }
        .resting_at(placement);
        let run = pipeline.grasp(&observation, subject.task, subject.seed)?;
        Ok((observation, run))
    };
    let (observation, run) = match attempt() {
        Ok(done) => done,
        Err(e) => {
            return Ok(Err(NoiseRunError {
                source: subject.source,
                object: subject.object.clone(),
                true_class: subject.class,
                task: subject.task,
                seed: subject.seed,
                level,
                error: e.to_string(),
            }))
        }
    };
    let request = GraspRequest {
        input: None,
        task: subject.task,
        view: View::full(subject.seed),
        seed: subject.seed,
        log: None,
        placement: Some(placement),
    };
    let report = GraspReport::new(&request, &run, 0.0, 0.0, run.timings.total_s);
    // Observed point i came from input point `source(i)`; inputs past the clean ones are outliers.
    let source = |i: usize| observation.source_indices.as_ref().map_or(i, |s| s[i]);
    let contact_on_part = |k: usize| {
        run.grasp().is_some_and(|g| match &subject.labelled {
            Some(mesh) => mesh.affords(&g.targets[k].position, subject.task),
            None => subject.affords.get(source(run.planner_points[g.contacts[k]])).copied().unwrap_or(false),
        })
    };
    let cone_bin = subject.bin.unwrap_or(OrientationBin::nearest(0.0));
    let task_respected = judge(&run, (subject.class, subject.task), contact_on_part, cone_bin, pipeline.config().approach_tolerance_deg)?;
    let threshold = pipeline.config().affordance_thresholds.get(subject.task);
    let mut affordance = BinaryCounts::default();
    for (i, scores) in run.detection.point_scores.iter().enumerate() {
        if let Some(&truth) = subject.affords.get(source(i)) {
            affordance.add(scores[subject.task.index()] > threshold, truth);
        }
    }
    let found_bin = OrientationBin::new(report.orientation_bin as u32)?;
    Ok(Ok(NoiseRun {
        orientation_error_deg: subject.bin.and_then(|b| found_bin.error_deg(b, subject.class)),
        run: BenchGrasp {
            class_correct: report.class == subject.class,
            true_class: subject.class,
            arm_check: ArmCheck::InSearch,
            task_respected,
            report,
        },
        source: subject.source,
        object: subject.object.clone(),
        level,
        affordance,
    }))
}

impl NoiseBenchReport {
    /// The whole report as pretty JSON, keys sorted (`report.json`).
    pub fn to_json(&self) -> String {
        sorted_json(self, true)
    }

    /// One PNG per source and outlier share: every rate against σ.
    fn write_curves(&self, dir: &Path) -> Result<Vec<String>, EvalError> {
        let mut files = Vec::new();
        if self.sigmas_mm.len() < 2 {
            return Ok(files);
        }
        let x_labels: Vec<String> = self.sigmas_mm.iter().map(|s| format!("{s}")).collect();
        for source in [NoiseSource::Real, NoiseSource::Generated] {
            for &outliers in &self.outlier_percents {
                let at = |sigma: f64| {
                    self.summary
                        .rates
                        .iter()
                        .find(|r| r.source == source && r.level == NoiseLevel { sigma_mm: sigma, outlier_percent: outliers })
                };
                if self.sigmas_mm.iter().all(|&s| at(s).is_none()) {
                    continue;
                }
                let series = |f: fn(&NoiseRates) -> Option<f64>| self.sigmas_mm.iter().map(|&s| at(s).and_then(f)).collect::<Vec<_>>();
                let (class, orientation, f1, found, held) = (
                    series(|r| r.class_correct),
                    series(|r| r.orientation_within_10_deg),
                    series(|r| r.affordance_f1),
                    series(|r| r.found),
                    series(|r| r.held_with_task),
                );
                let name = format!("noise_{}_outliers_{outliers}pct.png", source_name(source));
                let title = format!("{}, {outliers} % outliers", source_title(source));
                curves_png(
                    &dir.join(&name),
                    &Curves {
                        title: &title,
                        x_title: "noise sigma per coordinate (mm)",
                        y_title: "rate",
                        x_labels: &x_labels,
                        curves: &[
                            Curve { name: "class right", values: &class },
                            Curve { name: "orientation within 10 deg", values: &orientation },
                            Curve { name: "affordance F1", values: &f1 },
                            Curve { name: "grasp found", values: &found },
                            Curve { name: "held, task respected", values: &held },
                        ],
                    },
                )?;
                files.push(name);
            }
        }
        Ok(files)
    }
}

fn source_name(source: NoiseSource) -> &'static str {
    match source {
        NoiseSource::Real => "real",
        NoiseSource::Generated => "generated",
    }
}

fn source_title(source: NoiseSource) -> &'static str {
    match source {
        NoiseSource::Real => "real meshes",
        NoiseSource::Generated => "generated objects",
    }
}

impl Report for NoiseBenchReport {
    fn summary_json(&self) -> String {
        sorted_json(&self.summary, false)
    }

    fn to_markdown(&self) -> String {
        crate::bench_noise_markdown::markdown(self, &[])
    }

    /// `report.json`, `report.md` with the curves, and the curves' PNGs.
    fn write(&self, dir: &Path) -> Result<(), EvalError> {
        create_dir(dir)?;
        let plots = self.write_curves(dir)?;
        write_file(dir, "report.json", self.to_json())?;
        write_file(dir, "report.md", crate::bench_noise_markdown::markdown(self, &plots))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(n: usize) -> Vec<Point> {
        (0..n).map(|i| Point::new(i as f64 * 1e-3, 0.0, 0.0)).collect()
    }

    #[test]
    fn a_run_that_ended_in_an_error_is_a_failure_in_every_rate_of_its_level() {
        let level = NoiseLevel { sigma_mm: 4.0, outlier_percent: 5.0 };
        let error = |class| NoiseRunError {
            source: NoiseSource::Real,
            object: "pen/marker.obj".into(),
            true_class: class,
            task: Task::Poke,
            seed: 0,
            level,
            error: "the cloud is empty after outlier removal".into(),
        };
        let (pen, can) = (error(ObjectClass::Pen), error(ObjectClass::Can));
        let r = NoiseRates::of(NoiseSource::Real, level, &[], &[&pen, &can]);
        assert_eq!((r.runs, r.errors), (2, 2));
        assert_eq!((r.class_correct, r.found, r.held_with_task), (Some(0.0), Some(0.0), Some(0.0)));
        assert_eq!(r.orientation_within_10_deg, Some(0.0), "the pen's orientation was not read; the can has none");
        assert_eq!(r.affordance_f1, None, "no detection to score");
        assert_eq!(r.failures[&ObjectClass::Pen][&crate::FailureStage::Error], 1);
        assert_eq!(r.failures[&ObjectClass::Can].values().sum::<usize>(), 1);
    }

    #[test]
    fn corruption_keeps_the_inliers_in_place_adds_the_outliers_after_them_and_repeats_with_its_seed() {
        let clean = line(1000);
        let level = NoiseLevel { sigma_mm: 2.0, outlier_percent: 5.0 };
        let seen = level.corrupt(&clean, 7).unwrap();
        assert_eq!(seen.len(), 1050);
        assert_eq!(seen, level.corrupt(&clean, 7).unwrap());
        assert_ne!(seen, level.corrupt(&clean, 8).unwrap());
        let sq: f64 = clean.iter().zip(&seen).map(|(c, s)| (s - c).norm_squared()).sum::<f64>() / (3.0 * 1000.0);
        let sigma_mm = sq.sqrt() * 1000.0;
        assert!((sigma_mm - 2.0).abs() < 0.15, "measured σ {sigma_mm} mm");
        assert!(seen[1000..].iter().all(|p| p.z >= 0.0), "no outlier below the lowest point (the table)");
    }

    #[test]
    fn a_clean_level_returns_the_cloud_unchanged_and_a_bad_level_is_refused() {
        let clean = line(10);
        assert_eq!(NoiseLevel { sigma_mm: 0.0, outlier_percent: 0.0 }.corrupt(&clean, 1).unwrap(), clean);
        for bad in [NoiseLevel { sigma_mm: f64::NAN, outlier_percent: 0.0 }, NoiseLevel { sigma_mm: 1.0, outlier_percent: -1.0 }] {
            assert!(matches!(bad.corrupt(&clean, 1), Err(EvalError::Settings(_))), "{bad:?}");
        }
    }
}
