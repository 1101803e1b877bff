//! The paper's whole evaluation as one call: thresholds chosen on training objects, affordance
//! F1 and windows on the held-out test split, class and orientation (Figs. 12, 16–18), the real
//! meshes — typed as [`EvalReport`], written as JSON, Markdown, PNG plots and the pipeline's
//! threshold file.

use crate::affordance::{AffordanceReport, ClassReader, RocPoint, TaskPoint};
use crate::calibration::{compare, fit_temperature, CalibrationReport};
use crate::classification::{report, ClassificationReport};
use crate::evaluation_parts::{merge_parts, run_evaluation_part, EvalPart, EvalPartResult, EvalPhase};
use crate::metrics::{ClassScores, Confusion};
use crate::plots::{write_report_plots, ReportPlots};
use crate::real_meshes::{evaluate_real_meshes, RealMeshResult, RealMeshThresholds};
use crate::report::{create_dir, write_file};
use crate::{EvalError, Progress, Report};
use affgrasp_cnn::CnnModel;
use affgrasp_core::Task;
use affgrasp_dataset::SampleParams;
use affgrasp_dataset::CALIBRATION_FIRST_INSTANCE;
use affgrasp_detect::ClassCalibration;
use affgrasp_pipeline::sorted_json;
use affgrasp_pipeline::{ClassCalibrationFile, PipelineConfig, TaskThresholds, ThresholdFile, CLASS_CALIBRATION_FILE, THRESHOLD_FILE};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Version of [`EvalSummary`] (bumped on any change of its keys or their meaning).
pub const EVAL_REPORT_VERSION: u32 = 3;

/// What to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub struct EvalConfig {
    /// Instances per class generated for classification (their 30 % test split is used).
    pub objects_per_class: u64,
    /// Instances per class generated for affordance detection (slower: every sliding window).
    pub affordance_objects_per_class: u64,
    /// Real meshes with a `manifest.json` (skipped when it has none).
    pub meshes: PathBuf,
}

impl EvalConfig {
    /// Instances per class of the calibration split, each seen fully and partially: a fifth of
    /// [`Self::objects_per_class`], at least 1 (200 for the published report: 4000 readings).
    pub fn calibration_objects_per_class(&self) -> u64 {
        (self.objects_per_class / 5).max(1)
    }
}

impl Default for EvalConfig {
    /// The sizes the published report uses.
    fn default() -> Self {
        EvalConfig { objects_per_class: 1000, affordance_objects_per_class: 100, meshes: PathBuf::from("../shared/meshes") }
    }
}

/// The four networks of a weights folder that the evaluation reads, and the class calibration
/// shipped beside them.
#[derive(Debug, Clone)]
pub struct EvalModels {
    /// `aff_cnn.json`.
    pub aff: CnnModel,
    /// `co_cnn_full.json`: the CO-CNN trained on full views.
    pub co_full: CnnModel,
    /// `co_cnn_partial.json`: fine-tuned on partial views.
    pub co_partial: CnnModel,
    /// `co_cnn.json`: the one shipped for the pipeline.
    pub co: CnnModel,
    /// `class_calibration.json` (identity when the folder has none, as after training): the
    /// temperature of `co`'s class probabilities that correct the window votes, as the pipeline
    /// reads them. The evaluation fits a new one and writes it to its report folder.
    pub class_calibration: ClassCalibration,
}

impl EvalModels {
    /// The shipped CO-CNN and its calibration, which read each object's class for the affordance
    /// scores.
    pub fn class_reader(&self) -> ClassReader<'_> {
        ClassReader { co: &self.co, calibration: self.class_calibration }
    }
}

impl EvalModels {
    /// Loads the four model cards of `dir` and its class calibration, naming the file that fails.
    pub fn load(dir: &Path) -> Result<Self, EvalError> {
        let load = |name: &str| {
            let path = dir.join(name);
            CnnModel::load(&path).map_err(|source| EvalError::Model { path, source })
        };
        let calibration_path = dir.join(CLASS_CALIBRATION_FILE);
        let class_calibration = if calibration_path.exists() {
            ClassCalibrationFile::read(&calibration_path)?.calibration()?
        } else {
            ClassCalibration::IDENTITY
        };
        Ok(EvalModels {
            aff: load("aff_cnn.json")?,
            co_full: load("co_cnn_full.json")?,
            co_partial: load("co_cnn_partial.json")?,
            co: load("co_cnn.json")?,
            class_calibration,
        })
    }
}

/// The headline numbers (`affgrasp eval --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EvalSummary {
    /// [`EVAL_REPORT_VERSION`].
    pub version: u32,
    /// Each task's ε, the one of its largest per-voxel F1 on training objects (what ships).
    pub thresholds: BTreeMap<String, f64>,
    /// Affordance F1, mean over tasks, full views. The mean, not the pool: pooling voxels lets
    /// the many voxels of containers (pour) hide a failure on the small parts of tools.
    pub affordance_f1_full: f64,
    /// The same on partial views.
    pub affordance_f1_partial: f64,
    /// One ε for every task by the macro-averaged Youden's J on training objects.
    pub single_threshold: f64,
    /// Mean-over-tasks F1 at [`Self::single_threshold`], full views.
    pub affordance_f1_full_single_threshold: f64,
    /// The same on partial views.
    pub affordance_f1_partial_single_threshold: f64,
    /// Each task's ε by its own Youden's J on training objects.
    pub youden_thresholds: BTreeMap<String, f64>,
    /// Mean-over-tasks F1 at [`Self::youden_thresholds`], full views.
    pub affordance_f1_full_youden_thresholds: f64,
    /// The same on partial views.
    pub affordance_f1_partial_youden_thresholds: f64,
    /// The paper's scores (every window votes as the AFF-CNN reads it, the object's class
    /// unused): each task's ε chosen on training objects as for the shipped scores.
    pub thresholds_without_class: BTreeMap<String, f64>,
    /// Mean-over-tasks F1 of the paper's scores at [`Self::thresholds_without_class`], full views.
    pub affordance_f1_full_without_class: f64,
    /// The same on partial views.
    pub affordance_f1_partial_without_class: f64,
    /// F1 pooled over all voxels, full views.
    pub affordance_f1_pooled_full: f64,
    /// The same on partial views.
    pub affordance_f1_pooled_partial: f64,
    /// The AFF-CNN's accuracy on single windows against their majority label, full views.
    pub window_accuracy_full: f64,
    /// The same on partial views.
    pub window_accuracy_partial: f64,
    /// The F1 a perfect window classifier would reach, full views.
    pub affordance_f1_ceiling_full: f64,
    /// The same on partial views.
    pub affordance_f1_ceiling_partial: f64,
    /// The real meshes.
    pub real_meshes: Vec<RealMeshResult>,
    /// Class accuracy, trained and tested on full views (the pipeline's four-pose reading).
    pub class_accuracy_full: f64,
    /// Class accuracy, trained and tested on partial views.
    pub class_accuracy_partial: f64,
    /// Class accuracy, trained on full, tested on partial views.
    pub class_accuracy_full_on_partial: f64,
    /// Orientation accuracy, full / full.
    pub orientation_accuracy_full: f64,
    /// Orientation accuracy, partial / partial.
    pub orientation_accuracy_partial: f64,
    /// Orientation accuracy, full / partial.
    pub orientation_accuracy_full_on_partial: f64,
    /// [`Self::class_accuracy_full`] with one forward pass (the paper's inference).
    pub class_accuracy_full_single_pass: f64,
    /// [`Self::class_accuracy_partial`], one pass.
    pub class_accuracy_partial_single_pass: f64,
    /// [`Self::class_accuracy_full_on_partial`], one pass.
    pub class_accuracy_full_on_partial_single_pass: f64,
    /// [`Self::orientation_accuracy_full`], one pass.
    pub orientation_accuracy_full_single_pass: f64,
    /// [`Self::orientation_accuracy_partial`], one pass.
    pub orientation_accuracy_partial_single_pass: f64,
    /// [`Self::orientation_accuracy_full_on_partial`], one pass.
    pub orientation_accuracy_full_on_partial_single_pass: f64,
    /// The shipped CO-CNN's class temperature T, fitted on the calibration split
    /// ([`CLASS_CALIBRATION_FILE`]).
    pub class_temperature: f64,
    /// The shipped CO-CNN's expected calibration error on full views of the test split, as read.
    pub class_ece_full_raw: f64,
    /// The same after temperature scaling.
    pub class_ece_full_calibrated: f64,
    /// The shipped CO-CNN's expected calibration error on partial views of the test split, as read.
    pub class_ece_partial_raw: f64,
    /// The same after temperature scaling.
    pub class_ece_partial_calibrated: f64,
}

/// Affordance detection in full (`report.json`'s `affordance`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AffordanceSection {
    /// Test split, full views, at the shipped thresholds.
    pub full: AffordanceReport,
    /// Test split, partial views.
    pub partial: AffordanceReport,
    /// The training objects' ROC macro-averaged over tasks (where the single ε was chosen).
    pub threshold_selection_roc_train: Vec<RocPoint>,
    /// The training objects' curves per task (where each task's ε was chosen).
    pub per_task_curves_train: BTreeMap<String, Vec<TaskPoint>>,
}

/// The sliding windows of one view.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WindowSection {
    /// The AFF-CNN's winner against each window's true label, scored.
    pub scores: ClassScores,
    /// Its confusion matrix.
    pub confusion: Confusion,
    /// A perfect window classifier's affordance results.
    pub ceiling: AffordanceReport,
}

/// Windows of both views.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WindowsSection {
    /// Full views.
    pub full: WindowSection,
    /// Partial views.
    pub partial: WindowSection,
}

/// One row of Figs. 17–18: a CO-CNN trained on `train` views, tested on `test` views.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClassificationRow {
    /// `"full"` or `"partial"`.
    pub train: &'static str,
    /// `"full"` or `"partial"`.
    pub test: &'static str,
    /// The scores.
    pub report: ClassificationReport,
}

/// How the evaluation was sized.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EvalSettings {
    /// [`EvalConfig::objects_per_class`].
    pub objects_per_class: u64,
    /// [`EvalConfig::affordance_objects_per_class`].
    pub affordance_objects_per_class: u64,
    /// Surface samples per object.
    pub surface_points: usize,
    /// [`EvalConfig::calibration_objects_per_class`].
    pub calibration_objects_per_class: u64,
}

/// Everything the evaluation measured (`report.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EvalReport {
    /// The headline numbers.
    pub summary: EvalSummary,
    /// Affordance detection.
    pub affordance: AffordanceSection,
    /// The sliding windows.
    pub windows: WindowsSection,
    /// Class and orientation as the pipeline reads them (four quarter turns).
    pub classification: Vec<ClassificationRow>,
    /// The same with one forward pass.
    pub classification_single_pass: Vec<ClassificationRow>,
    /// The shipped CO-CNN's class calibration.
    pub class_calibration: CalibrationReport,
    /// How it was sized.
    pub settings: EvalSettings,
    /// The single ε, unrounded (for the plots).
    #[serde(skip)]
    single_epsilon: f32,
    /// The shipped thresholds in [`Task::ALL`] order (for the plots and the threshold file).
    #[serde(skip)]
    task_epsilons: [f32; 5],
}

/// The three rows of Figs. 17–18 in the order (full, full), (full, partial), (partial, partial).
const ROWS: [(&str, &str); 3] = [("full", "full"), ("full", "partial"), ("partial", "partial")];

/// Runs the evaluation. Thresholds are chosen on training objects, never on the test split: each
/// task's ε by its own F1 (what the pipeline ships); beside it, one ε for every task by the
/// macro-averaged Youden's J, and each task's by its own Youden's J.
pub fn run_evaluation(models: &EvalModels, config: &EvalConfig, progress: &dyn Progress) -> Result<EvalReport, EvalError> {
    let mut parts = Vec::new();
    for phase in EvalPhase::ALL {
        let objects = phase.specs(config).len();
        progress.phase(phase.name(), objects);
        if objects > 0 {
            let part = EvalPart { phase, first: 0, end: objects };
            parts.push((part, run_evaluation_part(models, config, &part, progress)?));
        }
    }
    assemble_evaluation(models, config, &parts, progress)
}

/// The report from every part's result ([`crate::evaluation_parts`] lists them; in any order): the
/// thresholds chosen on the training counts, the test counts and predictions scored, and the real
/// meshes evaluated here (a `real meshes` phase of `progress`).
pub fn assemble_evaluation(
    models: &EvalModels,
    config: &EvalConfig,
    parts: &[(EvalPart, EvalPartResult)],
    progress: &dyn Progress,
) -> Result<EvalReport, EvalError> {
    let params = SampleParams::default();
    let n_aff = config.affordance_objects_per_class;
    let merged = merge_parts(config, parts)?;
    let train = merged.thresholds.affordances;
    let single_epsilon = train.youden_threshold();
    let thresholds = train.f1_thresholds_per_task(single_epsilon);
    let youden_per_task = train.youden_thresholds_per_task(single_epsilon);
    let train_report = train.report(&thresholds)?;
    let train_without_class = merged.thresholds.affordances_without_class;
    let thresholds_without_class = train_without_class.f1_thresholds_per_task(train_without_class.youden_threshold());
    let detect_full = merged.full;
    let detect_partial = merged.partial;
    let aff_full = detect_full.affordances.report(&thresholds)?;
    let aff_partial = detect_partial.affordances.report(&thresholds)?;
    let window = |d: &crate::affordance::DetectionCounts| -> Result<WindowSection, EvalError> {
        Ok(WindowSection { scores: d.windows.scores(), confusion: d.windows.clone(), ceiling: d.ceiling.report(&thresholds)? })
    };
    let windows = WindowsSection { full: window(&detect_full)?, partial: window(&detect_partial)? };

    let mut rows = Vec::new();
    let mut single_pass = Vec::new();
    for ((train_view, test_view), p) in ROWS.into_iter().zip(&merged.classes) {
        rows.push(ClassificationRow { train: train_view, test: test_view, report: report(&p.quarter_turns) });
        single_pass.push(ClassificationRow { train: train_view, test: test_view, report: report(&p.single_pass) });
    }
    let real = if config.meshes.join("manifest.json").exists() {
        let thresholds = RealMeshThresholds { with_class: thresholds, without_class: thresholds_without_class };
        evaluate_real_meshes(&config.meshes, &models.aff, &models.class_reader(), &thresholds, progress)?
    } else {
        Vec::new()
    };
    let uncertain_below = f64::from(PipelineConfig::default().uncertain_class_below);
    let temperature = fit_temperature(&merged.calibration.quarter_turns);
    let class_calibration = CalibrationReport {
        temperature: temperature.temperature(),
        calibration_split: compare(&merged.calibration.quarter_turns, temperature, uncertain_below),
        test_full: compare(&merged.shipped_full.quarter_turns, temperature, uncertain_below),
        test_partial: compare(&merged.shipped_partial.quarter_turns, temperature, uncertain_below),
        uncertain_below,
    };
    let accuracy = |r: &[ClassificationRow], row: usize| (r[row].report.class.accuracy, r[row].report.orientation.accuracy);
    let summary = EvalSummary {
        version: EVAL_REPORT_VERSION,
        thresholds: task_map(&thresholds),
        affordance_f1_full: aff_full.mean_task_f1,
        affordance_f1_partial: aff_partial.mean_task_f1,
        single_threshold: tenths(single_epsilon),
        affordance_f1_full_single_threshold: detect_full.affordances.mean_task_f1_at(&[single_epsilon; 5])?,
        affordance_f1_partial_single_threshold: detect_partial.affordances.mean_task_f1_at(&[single_epsilon; 5])?,
        youden_thresholds: task_map(&youden_per_task),
        affordance_f1_full_youden_thresholds: detect_full.affordances.mean_task_f1_at(&youden_per_task)?,
        affordance_f1_partial_youden_thresholds: detect_partial.affordances.mean_task_f1_at(&youden_per_task)?,
        thresholds_without_class: task_map(&thresholds_without_class),
        affordance_f1_full_without_class: detect_full.affordances_without_class.mean_task_f1_at(&thresholds_without_class)?,
        affordance_f1_partial_without_class: detect_partial.affordances_without_class.mean_task_f1_at(&thresholds_without_class)?,
        affordance_f1_pooled_full: aff_full.overall_f1,
        affordance_f1_pooled_partial: aff_partial.overall_f1,
        window_accuracy_full: windows.full.scores.accuracy,
        window_accuracy_partial: windows.partial.scores.accuracy,
        affordance_f1_ceiling_full: windows.full.ceiling.mean_task_f1,
        affordance_f1_ceiling_partial: windows.partial.ceiling.mean_task_f1,
        real_meshes: real,
        class_accuracy_full: accuracy(&rows, 0).0,
        class_accuracy_partial: accuracy(&rows, 2).0,
        class_accuracy_full_on_partial: accuracy(&rows, 1).0,
        orientation_accuracy_full: accuracy(&rows, 0).1,
        orientation_accuracy_partial: accuracy(&rows, 2).1,
        orientation_accuracy_full_on_partial: accuracy(&rows, 1).1,
        class_accuracy_full_single_pass: accuracy(&single_pass, 0).0,
        class_accuracy_partial_single_pass: accuracy(&single_pass, 2).0,
        class_accuracy_full_on_partial_single_pass: accuracy(&single_pass, 1).0,
        orientation_accuracy_full_single_pass: accuracy(&single_pass, 0).1,
        orientation_accuracy_partial_single_pass: accuracy(&single_pass, 2).1,
        orientation_accuracy_full_on_partial_single_pass: accuracy(&single_pass, 1).1,
        class_temperature: class_calibration.temperature,
        class_ece_full_raw: class_calibration.test_full.raw.ece,
        class_ece_full_calibrated: class_calibration.test_full.calibrated.ece,
        class_ece_partial_raw: class_calibration.test_partial.raw.ece,
        class_ece_partial_calibrated: class_calibration.test_partial.calibrated.ece,
    };
    Ok(EvalReport {
        summary,
        affordance: AffordanceSection {
            full: aff_full,
            partial: aff_partial,
            threshold_selection_roc_train: train_report.roc,
            per_task_curves_train: train_report.per_task_curves,
        },
        windows,
        classification: rows,
        classification_single_pass: single_pass,
        class_calibration,
        settings: EvalSettings {
            objects_per_class: config.objects_per_class,
            affordance_objects_per_class: n_aff,
            surface_points: params.surface_points,
            calibration_objects_per_class: config.calibration_objects_per_class(),
        },
        single_epsilon,
        task_epsilons: thresholds,
    })
}

impl EvalReport {
    /// The whole report as pretty JSON, keys in sorted order (`report.json`).
    pub fn to_json(&self) -> String {
        sorted_json(self, true)
    }

    /// The thresholds to ship next to the weights ([`THRESHOLD_FILE`]); `command` is how the
    /// evaluation was run, recorded so a reader can regenerate them.
    pub fn threshold_file(&self, command: String) -> Result<ThresholdFile, EvalError> {
        let epsilon = TaskThresholds::new(self.task_epsilons)?;
        Ok(ThresholdFile {
            epsilon,
            chosen_by: "per task, the ε ∈ {0, 0.1, …, 1} of that task's largest per-voxel F1 on the training split (affgrasp eval)".into(),
            command,
        })
    }
}

impl EvalReport {
    /// The class temperature to ship next to the weights ([`CLASS_CALIBRATION_FILE`]); `command`
    /// is how the evaluation was run.
    pub fn class_calibration_file(&self, command: String) -> ClassCalibrationFile {
        ClassCalibrationFile {
            temperature: self.class_calibration.temperature,
            chosen_by: format!(
                "the T minimising the shipped CO-CNN's negative log-likelihood on the calibration split ({} instances per class \
                 from {CALIBRATION_FIRST_INSTANCE} on, never trained or tested on, each seen fully and partially; affgrasp eval)",
                self.settings.calibration_objects_per_class
            ),
            command,
        }
    }
}

impl Report for EvalReport {
    fn summary_json(&self) -> String {
        sorted_json(&self.summary, false)
    }

    fn to_markdown(&self) -> String {
        crate::evaluation_markdown::markdown(self)
    }

    /// `report.json`, `report.md` with its PNG plots, [`THRESHOLD_FILE`] and
    /// [`CLASS_CALIBRATION_FILE`] (copy them into the weights folder to ship them; docs/training.md).
    fn write(&self, dir: &Path) -> Result<(), EvalError> {
        create_dir(dir)?;
        let write = |name: &str, text: String| write_file(dir, name, text);
        write("report.json", self.to_json())?;
        let command = format!(
            "cargo run --release -- eval --objects-per-class {} --affordance-objects-per-class {}",
            self.settings.objects_per_class, self.settings.affordance_objects_per_class
        );
        let threshold = serde_json::to_string_pretty(&self.threshold_file(command.clone())?).expect("plain data serialises");
        write(THRESHOLD_FILE, threshold + "\n")?;
        let calibration = serde_json::to_string_pretty(&self.class_calibration_file(command)).expect("plain data serialises");
        write(CLASS_CALIBRATION_FILE, calibration + "\n")?;
        let plots = write_report_plots(
            dir,
            &ReportPlots {
                affordance_full: &self.affordance.full,
                affordance_partial: &self.affordance.partial,
                threshold_roc_train: &self.affordance.threshold_selection_roc_train,
                single_epsilon: self.single_epsilon,
                per_task_curves_train: &self.affordance.per_task_curves_train,
                thresholds: &self.task_epsilons,
                classification: &self.classification,
                calibration: &self.class_calibration,
                real_meshes: &self.summary.real_meshes,
            },
        )?;
        write("report.md", self.to_markdown() + &crate::evaluation_markdown::plots_markdown(&plots))
    }
}

/// A threshold of the ROC grid to one decimal (f32 0.2 would print as 0.20000000298…).
fn tenths(epsilon: f32) -> f64 {
    (f64::from(epsilon) * 10.0).round() / 10.0
}

/// Thresholds in [`Task::ALL`] order keyed by task name.
fn task_map(thresholds: &[f32; 5]) -> BTreeMap<String, f64> {
    Task::ALL.iter().map(|t| (t.name().to_string(), tenths(thresholds[t.index()]))).collect()
}
