//! The grasping benchmark: the whole pipeline with the physics check, (1) on every real mesh of
//! a manifest folder for the first task its true class affords, and (2) on held-out generated
//! objects of every class, with the task constraints and without them (the same planner with
//! every point allowed and no approach cone). "Task respected" is judged by [`TaskVerdict`].

use crate::real_meshes::read_manifest;
use crate::report::{create_dir, write_file};
use crate::scenes::{labelled_samples, LabelledSamples};
use crate::stats::{fixed, quantile, rate, upper_median};
use crate::{EvalError, Progress, Report, TaskVerdict};
use affgrasp_constraints::{afforded_tasks, ApproachConstraint};
use affgrasp_core::{ObjectClass, OrientationBin, Task};
use affgrasp_dataset::{dataset_specs, DatasetPlan, Split};
use affgrasp_geometry::DENSE_SURFACE_POINTS;
use affgrasp_pipeline::sorted_json;
use affgrasp_pipeline::{CollisionSource, GraspReport, GraspRequest, Observation, Pipeline, View};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Version of [`GraspBenchSummary`] (bumped on any change of its keys or their meaning).
pub const GRASP_BENCH_REPORT_VERSION: u32 = 1;

/// What the benchmark runs.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspBenchConfig {
    /// Real meshes with a `manifest.json` (skipped when it has none).
    pub meshes: PathBuf,
    /// Held-out generated instances per class (0: none).
    pub instances: usize,
    /// Seed of the sampling and the planner.
    pub seed: u64,
}

/// One real mesh: the grasp report and how it compares with the mesh's truth.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RealMeshGrasp {
    /// `affgrasp grasp --json` of the mesh.
    #[serde(flatten)]
    pub report: GraspReport,
    /// The manifest's class.
    pub true_class: ObjectClass,
    /// Whether the CO-CNN found it.
    pub class_correct: bool,
    /// The manifest's orientation bin (`None` for rotationally symmetric classes).
    pub true_orientation_bin: Option<u32>,
    /// The found bin's error (degrees).
    pub orientation_error_deg: Option<f64>,
}

/// The real meshes in numbers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RealMeshSummary {
    /// Meshes run.
    pub meshes: usize,
    /// Classified right.
    pub class_correct: usize,
    /// With a grasp.
    pub grasped: usize,
    /// With a grasp the physics check held.
    pub grasped_and_held: usize,
    /// `grasped_and_held / meshes`.
    pub grasped_and_held_rate: Option<f64>,
    /// Median seconds per `grasp`.
    pub median_total_s: Option<f64>,
    /// Longest seconds per `grasp`.
    pub max_total_s: Option<f64>,
}

/// Grasp found / held / held with the task respected, as rates over some objects.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GraspRates {
    /// A grasp found.
    pub grasped: Option<f64>,
    /// Held in the physics check.
    pub held: Option<f64>,
    /// Held, with the task respected by the true labels and cone.
    pub held_and_task_respected: Option<f64>,
}

/// One class of generated objects.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GeneratedClassRow {
    /// The task run (the first the class affords).
    pub task: Task,
    /// Objects run.
    pub objects: usize,
    /// With the task constraints.
    pub constrained: GraspRates,
    /// Without them.
    pub unconstrained: GraspRates,
}

/// All generated objects together.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GeneratedSummary {
    /// Objects run.
    pub objects: usize,
    /// With the task constraints.
    pub constrained: GraspRates,
    /// Without them.
    pub unconstrained: GraspRates,
}

/// The generated objects.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GeneratedSection {
    /// Over all classes.
    pub summary: GeneratedSummary,
    /// Per class name.
    pub per_class: BTreeMap<String, GeneratedClassRow>,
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
    /// [`GraspBenchConfig::instances`].
    pub instances: usize,
    /// [`GraspBenchConfig::seed`].
    pub seed: u64,
}

/// Everything the benchmark measured (`report.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GraspBenchReport {
    /// The headline numbers.
    pub summary: GraspBenchSummary,
    /// Every real mesh.
    pub real_meshes: Vec<RealMeshGrasp>,
    /// The generated objects.
    pub generated: GeneratedSection,
    /// How it was run.
    pub settings: GraspBenchSettings,
}

/// Runs the benchmark with `constrained` (the pipeline as shipped) and its copy without task
/// constraints.
pub fn run_grasp_benchmark(pipeline: &Pipeline, config: &GraspBenchConfig, progress: &dyn Progress) -> Result<GraspBenchReport, EvalError> {
    let mut unconstrained_config = pipeline.config().clone();
    unconstrained_config.constrained = false;
    let unconstrained = pipeline.with_config(unconstrained_config)?;
    let real = real_meshes(pipeline, config, progress)?;
    let generated = generated(pipeline, &unconstrained, config, progress)?;
    Ok(GraspBenchReport {
        summary: GraspBenchSummary {
            version: GRASP_BENCH_REPORT_VERSION,
            real_meshes: summarise(&real),
            generated: generated.summary.clone(),
        },
        real_meshes: real,
        generated,
        settings: GraspBenchSettings { instances: config.instances, seed: config.seed },
    })
}

fn real_meshes(pipeline: &Pipeline, config: &GraspBenchConfig, progress: &dyn Progress) -> Result<Vec<RealMeshGrasp>, EvalError> {
    if !config.meshes.join("manifest.json").exists() {
        return Ok(Vec::new());
    }
    let manifest = read_manifest(&config.meshes)?;
    progress.phase("real meshes", manifest.len());
    let mut rows = Vec::new();
    for entry in &manifest {
        let class: ObjectClass = entry.class.parse()?;
        let task = afforded_tasks(class)[0];
        let file = config.meshes.join(&entry.file);
        let request =
            GraspRequest { input: Some(&file), task, view: View::full(config.seed), seed: config.seed, log: None, placement: None };
        let (_, report) = pipeline.grasp_file(&request)?;
        let truth = entry.orientation_bin.map(OrientationBin::new).transpose()?;
        let found = OrientationBin::new(report.orientation_bin as u32)?;
        rows.push(RealMeshGrasp {
            class_correct: report.class == class,
            true_class: class,
            true_orientation_bin: entry.orientation_bin,
            orientation_error_deg: truth.and_then(|b| found.error_deg(b, class)),
            report,
        });
        progress.advance(1);
    }
    Ok(rows)
}

fn summarise(rows: &[RealMeshGrasp]) -> RealMeshSummary {
    let count = |f: &dyn Fn(&RealMeshGrasp) -> bool| rows.iter().filter(|r| f(r)).count();
    let totals: Vec<f64> = rows.iter().map(|r| r.report.timings_s.total).collect();
    let held = count(&|r| r.report.held());
    RealMeshSummary {
        meshes: rows.len(),
        class_correct: count(&|r| r.class_correct),
        grasped: count(&|r| r.report.found),
        grasped_and_held: held,
        grasped_and_held_rate: rate(held, rows.len()),
        median_total_s: upper_median(&totals),
        max_total_s: quantile(&totals, 1.0),
    }
}

/// Found / held / held with the task respected, counted.
#[derive(Debug, Clone, Copy, Default)]
struct Counts([usize; 3]);

impl Counts {
    fn add(&mut self, o: Outcome) {
        for (slot, flag) in [o.found, o.held, o.held && o.task_respected].into_iter().enumerate() {
            self.0[slot] += usize::from(flag);
        }
    }

    fn rates(self, of: usize) -> GraspRates {
        GraspRates { grasped: rate(self.0[0], of), held: rate(self.0[1], of), held_and_task_respected: rate(self.0[2], of) }
    }
}

/// One generated object through the pipeline.
#[derive(Debug, Clone, Copy)]
struct Outcome {
    found: bool,
    held: bool,
    task_respected: bool,
}

fn generated(
    constrained: &Pipeline,
    unconstrained: &Pipeline,
    config: &GraspBenchConfig,
    progress: &dyn Progress,
) -> Result<GeneratedSection, EvalError> {
    let test = dataset_specs(&DatasetPlan { objects_per_class: 1000, split: Split::Test, partial: false, epoch: 0 });
    let per_class_specs: Vec<(ObjectClass, Vec<_>)> =
        ObjectClass::ALL.iter().map(|&c| (c, test.iter().filter(|s| s.class == c).take(config.instances).collect())).collect();
    progress.phase("generated", per_class_specs.iter().map(|(_, s)| s.len()).sum());
    let mut per_class = BTreeMap::new();
    let mut totals = [Counts::default(); 2];
    let mut objects = 0;
    for (class, specs) in per_class_specs {
        let task = afforded_tasks(class)[0];
        let mut counts = [Counts::default(); 2];
        for spec in &specs {
            for (k, pipeline) in [constrained, unconstrained].into_iter().enumerate() {
                let o = generated_one(pipeline, class, task, spec.instance, spec.orientation, config.seed)?;
                counts[k].add(o);
                totals[k].add(o);
            }
            progress.advance(1);
        }
        objects += specs.len();
        let n = specs.len();
        per_class.insert(
            class.name().to_string(),
            GeneratedClassRow { task, objects: n, constrained: counts[0].rates(n), unconstrained: counts[1].rates(n) },
        );
    }
    let summary = GeneratedSummary { objects, constrained: totals[0].rates(objects), unconstrained: totals[1].rates(objects) };
    Ok(GeneratedSection { summary, per_class })
}

/// A held-out generated instance turned into its orientation bin, observed in full, grasped;
/// the task is judged against the generator's true part labels and the true approach cone.
fn generated_one(
    pipeline: &Pipeline,
    class: ObjectClass,
    task: Task,
    instance: u64,
    bin: OrientationBin,
    seed: u64,
) -> Result<Outcome, EvalError> {
    let LabelledSamples { mesh, samples, affords: truth } =
        labelled_samples(class, task, instance, bin, DENSE_SURFACE_POINTS, seed ^ instance)?;
    let observation = Observation {
        cloud: samples.cloud,
        collision_mesh: mesh.clone(),
        collision_source: CollisionSource::Mesh,
        physical_mesh: mesh,
        camera: None,
        placement: None,
        obstacles: Vec::new(),
    };
    let run = pipeline.grasp(&observation, task, seed)?;
    let Some(g) = run.grasp() else { return Ok(Outcome { found: false, held: false, task_respected: false }) };
    let true_cone = ApproachConstraint::new(class, task, bin, pipeline.config().approach_tolerance_deg)?;
    let on_part = g.contacts.iter().map(|&i| truth[run.planner_points[i]]);
    let verdict = TaskVerdict::judge(class, task, on_part, &g.approach.into_inner(), &true_cone)?;
    Ok(Outcome { found: true, held: run.settle.as_ref().is_some_and(|s| s.success), task_respected: verdict.respected() })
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

    /// The per-mesh table, the real meshes' summary line and the generated objects' table.
    fn to_markdown(&self) -> String {
        let b = |v: Option<bool>| v.map_or("–", |x| if x { "yes" } else { "no" });
        let mut md = String::from("# affgrasp grasping benchmark\n\n## Real meshes (../shared/meshes)\n\n");
        md += "| mesh | task | class found | bin found (true) | grasp | contacts in O_t | approach error ° | ε | arm | held | drift mm | detect s | plan s | settle s | total s |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        for row in &self.real_meshes {
            let r = &row.report;
            let file = r.input.as_deref().and_then(Path::file_name).map_or(String::new(), |n| n.to_string_lossy().into_owned());
            let truth = row.true_orientation_bin.map_or("sym.".to_string(), |b| b.to_string());
            let t = &r.timings_s;
            md += &format!(
                "| {file} | {} | {}{} | {} ({truth}) | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                r.task,
                r.class,
                if row.class_correct { "" } else { " ✗" },
                r.orientation_bin,
                b(Some(r.found)),
                b(r.contacts_in_allowed_region),
                fixed(r.approach_error_deg, 1),
                fixed(r.epsilon, 4),
                b(r.arm_reachable),
                b(r.settle.as_ref().map(|s| s.success)),
                fixed(r.settle.as_ref().map(|s| s.drift_m * 1e3), 1),
                fixed(Some(t.detect), 2),
                fixed(Some(t.plan), 2),
                fixed(Some(t.settle), 2),
                fixed(Some(t.total), 2),
            );
        }
        let s = &self.summary.real_meshes;
        md += &format!(
            "\n{} of {} classified right, {} grasped, {} grasped and held ({} %); median {} s, max {} s per object.\n",
            s.class_correct,
            s.meshes,
            s.grasped,
            s.grasped_and_held,
            fixed(s.grasped_and_held_rate.map(|x| 100.0 * x), 0),
            fixed(s.median_total_s, 2),
            fixed(s.max_total_s, 2)
        );
        let g = &self.generated;
        if g.summary.objects == 0 {
            md += "\n## Generated held-out objects\n\nNone were run (`--instances 0`).\n";
            return md;
        }
        md += "\n## Generated held-out objects: with the task constraints vs without\n\nRates over the objects of each class: grasp found / held in settling / held with the task respected (true part labels, true approach cone).\n\n| class | task | objects | constrained | unconstrained |\n|---|---|---|---|---|\n";
        let side = |v: &GraspRates| format!("{} / {} / {}", fixed(v.grasped, 2), fixed(v.held, 2), fixed(v.held_and_task_respected, 2));
        for (class, row) in &g.per_class {
            md += &format!("| {class} | {} | {} | {} | {} |\n", row.task, row.objects, side(&row.constrained), side(&row.unconstrained));
        }
        md += &format!("| **all** | | {} | {} | {} |\n", g.summary.objects, side(&g.summary.constrained), side(&g.summary.unconstrained));
        md
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regression_a_run_without_generated_objects_reports_no_rates_instead_of_zeros() {
        let empty = GeneratedSummary { objects: 0, constrained: Counts::default().rates(0), unconstrained: Counts::default().rates(0) };
        let report = GraspBenchReport {
            summary: GraspBenchSummary { version: 1, real_meshes: summarise(&[]), generated: empty.clone() },
            real_meshes: Vec::new(),
            generated: GeneratedSection { summary: empty, per_class: BTreeMap::new() },
            settings: GraspBenchSettings { instances: 0, seed: 0 },
        };
        assert_eq!(report.summary.real_meshes.grasped_and_held_rate, None);
        let md = report.to_markdown();
        assert!(md.contains("0 grasped and held (– %)"), "{md}");
        assert!(md.contains("None were run (`--instances 0`)") && !md.contains("0.00 / 0.00"), "{md}");
    }
}
