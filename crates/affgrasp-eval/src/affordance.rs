//! Affordance detection on whole objects (Algorithm 1, lines 1–11): per-voxel F1 per task and
//! overall, and the ROC over the threshold ε (paper Figs. 12 and 16).
//!
//! Each object is scored for every task that one of its parts affords (its ground-truth voxel
//! labels contain the task). Over the object's occupied voxels, a voxel is predicted positive when
//! `score(v, t) > ε` and is actually positive when its majority label is `t`; counts are pooled
//! over objects. Two summaries: the unweighted mean of the per-task F1 values (the headline:
//! every task counts the same, however many voxels its parts have) and the F1 of the counts
//! pooled over all tasks (dominated by the many voxels of containers). The ROC is macro-averaged
//! over the tasks in the same spirit. Each task's ε is chosen on training objects by that task's
//! F1 ([`AffordanceCounts::f1_thresholds_per_task`]); the single ε of the macro ROC's Youden's J
//! ([`AffordanceCounts::youden_threshold`]) is reported beside it.
//!
//! The scores are the pipeline's: each object's window votes corrected by its class as the
//! shipped CO-CNN reads it ([`ClassPrior`]); the paper's scores, every window voting as it
//! reads, are counted beside them ([`DetectionCounts::affordances_without_class`]).

use crate::metrics::{BinaryCounts, Confusion};
use crate::progress::checkpoint;
use crate::windows::{add_windows, true_votes, window_labels};
use crate::{EvalError, Progress};
use affgrasp_cnn::CnnModel;
use affgrasp_core::Task;
use affgrasp_dataset::{make_sample, SampleParams, SampleSpec};
use affgrasp_detect::{
    accumulate_scores, accumulate_scores_given_class, classify, window_probabilities, AffordanceScores, ClassCalibration, ClassPrior,
    Classification,
};
use affgrasp_pipeline::class_prior;
use affgrasp_voxel::VoxelGrid;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The thresholds of the paper's ROC: ε ∈ {0, 0.1, …, 1.0}.
pub const THRESHOLDS: [f32; 11] = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0];

/// The index in [`THRESHOLDS`] of each task's threshold: the counts exist only there.
fn threshold_indices(thresholds: &[f32; 5]) -> Result<[usize; 5], EvalError> {
    let mut k = [0; 5];
    for (k, &epsilon) in k.iter_mut().zip(thresholds) {
        *k = THRESHOLDS.iter().position(|&t| (t - epsilon).abs() < 1e-6).ok_or(EvalError::Threshold(epsilon))?;
    }
    Ok(k)
}

/// Voxel counts per task (in [`Task::ALL`] order) and per threshold of [`THRESHOLDS`], pooled
/// over objects: everything the F1 values and ROC curves of Figs. 12 and 16 are computed from.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct AffordanceCounts {
    counts: [[BinaryCounts; THRESHOLDS.len()]; 5],
    /// How many objects were added ([`Self::add_object`]), including those whose labels afford
    /// none of the tasks and so add no voxel count.
    pub objects: usize,
}

impl AffordanceCounts {
    /// Counts one object's voxels (`labels`: majority affordance id per voxel).
    pub fn add_object(&mut self, scores: &AffordanceScores, grid: &VoxelGrid, labels: &[u8]) {
        self.objects += 1;
        for task in Task::ALL {
            let id = task.affordance().id();
            if !labels.contains(&id) {
                continue;
            }
            for v in grid.occupied() {
                let actual = labels[VoxelGrid::index(v)] == id;
                let s = scores.score(v, task);
                for (k, &eps) in THRESHOLDS.iter().enumerate() {
                    self.counts[task.index()][k].add(s > eps, actual);
                }
            }
        }
    }

    /// Both sets of counts together.
    pub fn merged(mut self, other: &Self) -> Self {
        for t in 0..5 {
            for k in 0..THRESHOLDS.len() {
                self.counts[t][k] = self.counts[t][k].merged(other.counts[t][k]);
            }
        }
        self.objects += other.objects;
        self
    }

    /// The ROC point at threshold index `k`, macro-averaged over the tasks that occur: the mean
    /// of their true-positive rates and of their false-positive rates (so J is the mean of
    /// their Youden's J). Macro, like the headline F1: pooled counts are dominated by the many
    /// voxels of containers, and a threshold chosen on them (0.8 on our data) suits pour and
    /// misses the small tool parts whose window votes are split (a blade's mean cut score is
    /// about 0.4).
    fn macro_roc(&self, k: usize) -> RocPoint {
        let present: Vec<BinaryCounts> = self.counts.iter().map(|t| t[k]).filter(|c| c.tp + c.fn_ > 0).collect();
        let n = present.len().max(1) as f64;
        let tpr = present.iter().map(|c| c.recall()).sum::<f64>() / n;
        let fpr = present.iter().map(|c| c.false_positive_rate()).sum::<f64>() / n;
        RocPoint { threshold: THRESHOLDS[k], tpr, fpr, youden_j: tpr - fpr }
    }

    /// The threshold with the largest Youden's J of the macro-averaged ROC (the points of
    /// [`AffordanceReport::roc`]; the first on ties).
    pub fn youden_threshold(&self) -> f32 {
        let j: Vec<f64> = (0..THRESHOLDS.len()).map(|k| self.macro_roc(k).youden_j).collect();
        let best = (1..j.len()).fold(0, |b, k| if j[k] > j[b] { k } else { b });
        THRESHOLDS[best]
    }

    /// Whether task `t` (index in [`Task::ALL`]) has truly affording voxels in any object.
    fn occurs(&self, t: usize) -> bool {
        let c = self.counts[t][0];
        c.tp + c.fn_ > 0
    }

    /// Per task (in [`Task::ALL`] order), the threshold with the largest F1 of that task alone
    /// (the first on ties); `fallback` for a task no object had. What `affgrasp eval` ships for
    /// the pipeline: the detection is scored by F1, so its thresholds are chosen by F1. Youden's
    /// J (TPR − FPR) weighs the two rates alike whatever share of the object's voxels the part
    /// has; on our training objects it picks, for every task, a threshold 0.1 higher than F1 does.
    pub fn f1_thresholds_per_task(&self, fallback: f32) -> [f32; 5] {
        self.best_per_task(fallback, BinaryCounts::f1)
    }

    /// Per task, the threshold with the largest Youden's J of that task alone (the first on
    /// ties); `fallback` for a task no object had. Reported beside [`Self::f1_thresholds_per_task`].
    pub fn youden_thresholds_per_task(&self, fallback: f32) -> [f32; 5] {
        self.best_per_task(fallback, BinaryCounts::youden_j)
    }

    fn best_per_task(&self, fallback: f32, metric: fn(&BinaryCounts) -> f64) -> [f32; 5] {
        std::array::from_fn(|t| {
            if !self.occurs(t) {
                return fallback;
            }
            let counts = &self.counts[t];
            let best = (1..THRESHOLDS.len()).fold(0, |b, k| if metric(&counts[k]) > metric(&counts[b]) { k } else { b });
            THRESHOLDS[best]
        })
    }

    /// The mean over the tasks that occur of their F1, each at its own threshold (one of
    /// [`THRESHOLDS`] per task, in [`Task::ALL`] order; any other is an error).
    pub fn mean_task_f1_at(&self, thresholds: &[f32; 5]) -> Result<f64, EvalError> {
        let k = threshold_indices(thresholds)?;
        let f1: Vec<f64> = (0..5).filter(|&t| self.occurs(t)).map(|t| self.counts[t][k[t]].f1()).collect();
        Ok(f1.iter().sum::<f64>() / f1.len().max(1) as f64)
    }

    /// The report with each task at its own threshold (one of [`THRESHOLDS`] per task, in
    /// [`Task::ALL`] order; the same for all five gives the report at one ε; any threshold not in
    /// [`THRESHOLDS`] is an error).
    pub fn report(&self, thresholds: &[f32; 5]) -> Result<AffordanceReport, EvalError> {
        let k = threshold_indices(thresholds)?;
        let per_task: BTreeMap<String, TaskScore> = Task::ALL
            .iter()
            .map(|t| {
                let c = self.counts[t.index()][k[t.index()]];
                (t.name().to_string(), TaskScore { f1: c.f1(), precision: c.precision(), recall: c.recall(), voxels: c.tp + c.fn_ })
            })
            .collect();
        let pooled = (0..5).fold(BinaryCounts::default(), |acc, t| acc.merged(self.counts[t][k[t]]));
        let present: Vec<f64> = per_task.values().filter(|s| s.voxels > 0).map(|s| s.f1).collect();
        let roc = (0..THRESHOLDS.len()).map(|k| self.macro_roc(k)).collect();
        let per_task_curves = Task::ALL
            .iter()
            .map(|t| {
                let curve = (0..THRESHOLDS.len())
                    .map(|k| {
                        let c = self.counts[t.index()][k];
                        TaskPoint { threshold: THRESHOLDS[k], f1: c.f1(), tpr: c.recall(), fpr: c.false_positive_rate() }
                    })
                    .collect();
                (t.name().to_string(), curve)
            })
            .collect();
        Ok(AffordanceReport {
            thresholds: Task::ALL.iter().map(|t| (t.name().to_string(), THRESHOLDS[k[t.index()]])).collect(),
            overall_f1: pooled.f1(),
            mean_task_f1: present.iter().sum::<f64>() / present.len().max(1) as f64,
            per_task,
            roc,
            per_task_curves,
            objects: self.objects,
        })
    }
}

/// F1, precision and recall of one task, and how many voxels truly afford it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TaskScore {
    /// Per-voxel F1 at the task's threshold, 2·TP / (2·TP + FP + FN) over the occupied voxels of
    /// the objects that afford the task; 0 when no voxel affords it.
    pub f1: f64,
    /// TP / (TP + FP): the share of voxels scored above ε whose majority label is the task.
    pub precision: f64,
    /// TP / (TP + FN): the share of the task's voxels scored above ε.
    pub recall: f64,
    /// Occupied voxels whose majority label is the task (TP + FN), summed over objects; 0 means
    /// the task does not occur and its F1 is left out of the mean.
    pub voxels: u64,
}

/// One point of the ROC over ε (Fig. 12). In [`AffordanceReport::roc`] the rates are
/// macro-averaged over the tasks that occur; the plots also build one per task from a
/// [`TaskPoint`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RocPoint {
    /// The threshold ε, one of [`THRESHOLDS`]: a voxel is positive when its score exceeds it.
    pub threshold: f32,
    /// True-positive rate (recall, sensitivity) in [0, 1].
    pub tpr: f64,
    /// False-positive rate FP / (FP + TN) in [0, 1].
    pub fpr: f64,
    /// Youden's J = `tpr − fpr`, in [−1, 1]; its largest value picks the single ε.
    pub youden_j: f64,
}

/// One task's F1 and ROC point at one threshold: the curves behind the macro-averaged ROC, from
/// which a threshold per task could be chosen.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TaskPoint {
    /// The threshold ε, one of [`THRESHOLDS`].
    pub threshold: f32,
    /// The task's per-voxel F1 at ε (the criterion of [`AffordanceCounts::f1_thresholds_per_task`]).
    pub f1: f64,
    /// The task's true-positive rate (recall) at ε.
    pub tpr: f64,
    /// The task's false-positive rate at ε.
    pub fpr: f64,
}

/// Affordance detection results, each task at its threshold.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AffordanceReport {
    /// Each task's threshold ε.
    pub thresholds: BTreeMap<String, f32>,
    /// F1 of the counts pooled over all tasks (each at its threshold).
    pub overall_f1: f64,
    /// Mean of the F1 of the tasks that occur.
    pub mean_task_f1: f64,
    /// Each task's scores at its threshold, keyed by task name (`"cut"`, `"poke"`, …): the bars
    /// of Fig. 16. A task with `voxels == 0` did not occur.
    pub per_task: BTreeMap<String, TaskScore>,
    /// The ROC of Fig. 12, one point per threshold of [`THRESHOLDS`] in increasing order, the
    /// rates macro-averaged over the tasks that occur (independent of the chosen thresholds).
    pub roc: Vec<RocPoint>,
    /// Per task, its F1 and ROC point at every threshold of [`THRESHOLDS`].
    pub per_task_curves: BTreeMap<String, Vec<TaskPoint>>,
    /// How many objects were counted ([`AffordanceCounts::objects`]).
    pub objects: usize,
}

/// The shipped CO-CNN and its class calibration: what reads an object's class to correct its
/// window votes ([`ClassPrior`]), as the pipeline does.
#[derive(Debug, Clone, Copy)]
pub struct ClassReader<'a> {
    /// The CO-CNN (`co_cnn.json`).
    pub co: &'a CnnModel,
    /// Its class temperature (`class_calibration.json`).
    pub calibration: ClassCalibration,
}

impl ClassReader<'_> {
    /// The object in `grid` as the pipeline reads it: its class and orientation (four quarter
    /// turns, class probabilities calibrated), and the prior they give, each class allowing the
    /// tasks ψ defines for it.
    pub fn read(&self, grid: &VoxelGrid) -> Result<(Classification, ClassPrior), EvalError> {
        let reading = self.calibration.calibrate(classify(self.co, grid)?);
        let prior = class_prior(&reading)?;
        Ok((reading, prior))
    }
}

/// Everything counted on one set of objects.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DetectionCounts {
    /// Voxel counts of the pipeline's scores: the AFF-CNN's votes corrected by the object's class.
    pub affordances: AffordanceCounts,
    /// Voxel counts of the paper's scores: every window votes as the AFF-CNN reads it.
    pub affordances_without_class: AffordanceCounts,
    /// Voxel counts of a perfect window classifier's scores ([`crate::windows`]).
    pub ceiling: AffordanceCounts,
    /// The AFF-CNN's winner against each window's true label.
    pub windows: Confusion,
}

impl DetectionCounts {
    pub(crate) fn empty() -> Self {
        Self {
            affordances: AffordanceCounts::default(),
            affordances_without_class: AffordanceCounts::default(),
            ceiling: AffordanceCounts::default(),
            windows: Confusion::new(window_labels()),
        }
    }

    pub(crate) fn merged(self, other: &Self) -> Self {
        Self {
            affordances: self.affordances.merged(&other.affordances),
            affordances_without_class: self.affordances_without_class.merged(&other.affordances_without_class),
            ceiling: self.ceiling.merged(&other.ceiling),
            windows: self.windows.merged(&other.windows),
        }
    }
}

/// Runs the AFF-CNN pipeline on every sample and counts (samples in parallel), telling
/// `progress` of each sample done.
pub fn count_affordances(
    model: &CnnModel,
    classes: &ClassReader<'_>,
    specs: &[SampleSpec],
    params: &SampleParams,
    progress: &dyn Progress,
) -> Result<DetectionCounts, EvalError> {
    specs
        .par_iter()
        .map(|spec| {
            checkpoint(progress)?;
            let sample = make_sample(spec, params)?;
            let votes = window_probabilities(model, &sample.grid)?;
            let truth = true_votes(&votes, &sample.grid, &sample.labels)?;
            let (_, prior) = classes.read(&sample.grid)?;
            let mut c = DetectionCounts::empty();
            c.affordances.add_object(&accumulate_scores_given_class(&votes, &prior), &sample.grid, &sample.labels);
            c.affordances_without_class.add_object(&accumulate_scores(&votes), &sample.grid, &sample.labels);
            c.ceiling.add_object(&accumulate_scores(&truth), &sample.grid, &sample.labels);
            add_windows(&mut c.windows, &votes, &truth);
            progress.advance(1);
            Ok(c)
        })
        .try_reduce(DetectionCounts::empty, |a, b| Ok(a.merged(&b)))
}
