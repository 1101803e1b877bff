//! The plots of the `affgrasp eval` report, written next to `report.md` from the results the
//! evaluation already computed.

use super::bars::{bars_png, Bars};
use super::confusion::{confusion_png, ConfusionStyle};
use super::curves::{curves_png, Curve, Curves};
use super::frame::bad;
use super::roc::{roc_png, Roc, RocCurve};
use crate::affordance::{AffordanceReport, RocPoint, TaskPoint};
use crate::calibration::{CalibrationReport, CalibrationScores, ECE_BINS};
use crate::evaluation::ClassificationRow;
use crate::real_meshes::RealMeshResult;
use crate::EvalError;
use affgrasp_core::Task;
use std::collections::BTreeMap;
use std::path::Path;

/// What the report's plots are drawn from.
#[derive(Debug, Clone, Copy)]
pub struct ReportPlots<'a> {
    /// Affordance results on the test objects' full views: their macro ROC (Fig. 12) and their
    /// per-task F1 (Fig. 16).
    pub affordance_full: &'a AffordanceReport,
    /// The same on partial views.
    pub affordance_partial: &'a AffordanceReport,
    /// The training objects' ROC macro-averaged over tasks, and the one ε its Youden's J chose.
    pub threshold_roc_train: &'a [RocPoint],
    /// That single ε, ringed on all three curves of `roc.png`; one of the ROC's thresholds.
    pub single_epsilon: f32,
    /// The training objects' curves per task, and each task's ε chosen on them (in
    /// [`Task::ALL`] order): the thresholds the report's F1 values use.
    pub per_task_curves_train: &'a BTreeMap<String, Vec<TaskPoint>>,
    /// Each task's ε, in [`Task::ALL`] order, ringed on its curve in `roc_per_task.png`.
    pub thresholds: &'a [f32; 5],
    /// The classification rows; their view names (`train`, `test`) go into file names, so they
    /// may hold only ASCII letters, digits, `-` and `_`.
    pub classification: &'a [ClassificationRow],
    /// The shipped CO-CNN's class calibration: its reliability diagram on the test split.
    pub calibration: &'a CalibrationReport,
    /// The real meshes evaluated (no plot when there is none).
    pub real_meshes: &'a [RealMeshResult],
}

/// One written plot: its file name (inside the folder) and a caption for the report.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlotFile {
    /// The PNG's file name, e.g. `"roc.png"`, relative to the folder it was written to.
    pub file: String,
    /// One line for `report.md` saying what the plot shows and which paper figure it mirrors.
    pub caption: String,
}

/// Orientation bins are 10° wide: name every third, i.e. every 30°.
const ORIENTATION_LABEL_EVERY: usize = 3;

fn file_part(name: &str) -> Result<&str, EvalError> {
    if !name.is_empty() && name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_') {
        Ok(name)
    } else {
        Err(bad("report plots", format!("view name {name:?} cannot be part of a file name")))
    }
}

/// Writes `roc.png`, `roc_per_task.png`, `affordance_f1.png`, `confusion_class_<train>_<test>.png` and
/// `confusion_orientation_<train>_<test>.png` for each classification row, `class_reliability.png`
/// and, with real meshes, `real_meshes_f1.png` into `dir` (which must exist), and returns them in
/// that order.
pub fn write_report_plots(dir: &Path, data: &ReportPlots) -> Result<Vec<PlotFile>, EvalError> {
    let mut files = Vec::new();

    let one = |name, points| RocCurve { name, points, chosen: data.single_epsilon };
    let curves = [
        one("test, full views", &data.affordance_full.roc),
        one("test, partial views", &data.affordance_partial.roc),
        one("training, full views (one ε by Youden's J)", data.threshold_roc_train),
    ];
    let ring_label = format!("one ε = {:.1} (max Youden's J)", data.single_epsilon);
    roc_png(
        &dir.join("roc.png"),
        &Roc { title: "ROC over ε, mean over tasks (Fig. 12)", curves: &curves, ring_label: &ring_label, mark_youden: false },
    )?;
    files.push(PlotFile {
        file: "roc.png".into(),
        caption: "ROC over ε macro-averaged over tasks, ringed at the single ε of its largest Youden's J (cf. paper Fig. 12)".into(),
    });

    let mut per_task = Vec::new();
    for task in Task::ALL {
        let curve = data
            .per_task_curves_train
            .get(task.name())
            .ok_or_else(|| bad("report plots", format!("no training curve for task {}", task.name())))?;
        let points: Vec<RocPoint> =
            curve.iter().map(|p| RocPoint { threshold: p.threshold, tpr: p.tpr, fpr: p.fpr, youden_j: p.tpr - p.fpr }).collect();
        per_task.push((task, points));
    }
    let curves: Vec<RocCurve> =
        per_task.iter().map(|(task, points)| RocCurve { name: task.name(), points, chosen: data.thresholds[task.index()] }).collect();
    let roc =
        Roc { title: "ROC over ε per task, training objects", curves: &curves, ring_label: "each task's ε (max F1)", mark_youden: true };
    roc_png(&dir.join("roc_per_task.png"), &roc)?;
    files.push(PlotFile { file: "roc_per_task.png".into(), caption: "ROC over ε of each task on the training objects, ringed at the ε chosen for it (its largest F1), its largest Youden's J marked by a square".into() });

    let tasks: Vec<String> = Task::ALL.iter().map(|t| t.name().to_string()).collect();
    // A task no test object affords has no F1: drawn as "n/a", not as a zero.
    let f1 = |r: &AffordanceReport| -> Vec<Option<f64>> {
        tasks.iter().map(|t| r.per_task.get(t).filter(|s| s.voxels > 0).map(|s| s.f1)).collect()
    };
    let (full, partial) = (f1(data.affordance_full), f1(data.affordance_partial));
    let title = "Affordance F1 per task, each at its ε (Fig. 16)";
    let series: [(&str, &[Option<f64>]); 2] = [("full views", &full), ("partial views", &partial)];
    bars_png(&dir.join("affordance_f1.png"), &Bars { title, y_label: "F1", categories: &tasks, series: &series })?;
    files.push(PlotFile {
        file: "affordance_f1.png".into(),
        caption: "Affordance F1 per task, full against partial views (cf. paper Fig. 16)".into(),
    });

    for row in data.classification {
        let (train, test, r) = (file_part(row.train)?, file_part(row.test)?, &row.report);
        let file = format!("confusion_class_{train}_{test}.png");
        let title = format!("Class confusion, train {train} / test {test} views (Fig. 17)");
        let c = &r.class_confusion;
        confusion_png(&dir.join(&file), &title, &c.labels, &c.counts, ConfusionStyle { numbers: true, label_every: 1 })?;
        files.push(PlotFile { caption: format!("Class confusion, train {train} / test {test} (cf. paper Fig. 17)"), file });

        let file = format!("confusion_orientation_{train}_{test}.png");
        let title = format!("Orientation (°) confusion, train {train} / test {test} (Fig. 18)");
        let o = &r.orientation_confusion;
        confusion_png(
            &dir.join(&file),
            &title,
            &o.labels,
            &o.counts,
            ConfusionStyle { numbers: false, label_every: ORIENTATION_LABEL_EVERY },
        )?;
        files.push(PlotFile { caption: format!("Orientation confusion, train {train} / test {test} (cf. paper Fig. 18)"), file });
    }

    files.push(reliability_plot(dir, data.calibration)?);
    if !data.real_meshes.is_empty() {
        files.push(real_mesh_plot(dir, data.real_meshes)?);
    }
    Ok(files)
}

/// `class_reliability.png`: accuracy per confidence bin of the shipped CO-CNN on partial test
/// views, as read and calibrated, against the diagonal of perfect calibration.
fn reliability_plot(dir: &Path, c: &CalibrationReport) -> Result<PlotFile, EvalError> {
    let centres: Vec<f64> = (0..ECE_BINS).map(|b| (b as f64 + 0.5) / ECE_BINS as f64).collect();
    let labels: Vec<String> = centres.iter().map(|x| format!("{x:.2}")).collect();
    let accuracy = |s: &CalibrationScores| -> Vec<Option<f64>> { s.reliability.iter().map(|b| b.accuracy).collect() };
    let (raw, calibrated) = (accuracy(&c.test_partial.raw), accuracy(&c.test_partial.calibrated));
    let perfect: Vec<Option<f64>> = centres.iter().map(|&x| Some(x)).collect();
    let calibrated_name = format!("calibrated (T = {:.3})", c.temperature);
    let curves = [
        Curve { name: "as read", values: &raw },
        Curve { name: &calibrated_name, values: &calibrated },
        Curve { name: "perfect calibration", values: &perfect },
    ];
    let title = "Class reliability, shipped CO-CNN, partial test views";
    curves_png(
        &dir.join("class_reliability.png"),
        &Curves { title, x_title: "confidence bin (centre)", y_title: "accuracy", x_labels: &labels, curves: &curves },
    )?;
    Ok(PlotFile {
        file: "class_reliability.png".into(),
        caption: "Class reliability: accuracy per confidence bin of the shipped CO-CNN on partial test views, as read and after temperature scaling (a bin without readings is left out)".into(),
    })
}

/// `real_meshes_f1.png`: each real mesh's affordance F1, labelled by its class (a `*` where the
/// CO-CNN read another class).
fn real_mesh_plot(dir: &Path, meshes: &[RealMeshResult]) -> Result<PlotFile, EvalError> {
    let categories: Vec<String> = meshes.iter().map(|m| if m.class_correct { m.class.clone() } else { format!("{}*", m.class) }).collect();
    let f1: Vec<Option<f64>> = meshes.iter().map(|m| Some(m.affordance_f1)).collect();
    let series: [(&str, &[Option<f64>]); 1] = [("affordance F1", &f1)];
    let title = "Real meshes: affordance F1 per mesh (* class read wrong)";
    bars_png(&dir.join("real_meshes_f1.png"), &Bars { title, y_label: "F1", categories: &categories, series: &series })?;
    Ok(PlotFile {
        file: "real_meshes_f1.png".into(),
        caption: "Affordance F1 of each real mesh at the shipped thresholds; a * marks a mesh whose class the CO-CNN read wrong".into(),
    })
}
