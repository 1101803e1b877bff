//! The evaluation as `report.md` (and `affgrasp eval`'s output): [`crate::Report::to_markdown`] of
//! [`EvalReport`].

use crate::affordance::AffordanceReport;
use crate::calibration::{CalibrationReport, ECE_BINS};
use crate::evaluation::{EvalReport, WindowSection};
use crate::plots::PlotFile;
use affgrasp_core::Task;
use std::collections::BTreeMap;

/// Three decimals, or a dash for a value that is not there.
fn f3(v: Option<f64>) -> String {
    v.map_or("–".to_string(), |x| format!("{x:.3}"))
}

/// One decimal (thresholds), or a dash.
fn f1d(v: Option<f64>) -> String {
    v.map_or("–".to_string(), |x| format!("{x:.1}"))
}

/// "cut 0.5, poke 0.2, …" in task order.
fn epsilons(map: &BTreeMap<String, f64>) -> String {
    let parts: Vec<String> = Task::ALL.iter().map(|t| format!("{} {}", t.name(), f1d(map.get(t.name()).copied()))).collect();
    parts.join(", ")
}

/// A task's F1 in an affordance report, if that task occurred.
fn task_f1(report: &AffordanceReport, task: Task) -> Option<f64> {
    report.per_task.get(task.name()).map(|s| s.f1)
}

/// The report as Markdown: headline table (paper vs ours), other threshold choices, per-task F1,
/// what limits it (windows), classification rows and the real meshes.
pub(crate) fn markdown(report: &EvalReport) -> String {
    let s = &report.summary;
    let mut md = String::from("# affgrasp evaluation\n\n");
    md += &format!(
            "Held-out test split of generated objects. Each task has its own affordance threshold ε, the one of its largest per-voxel F1 on training objects ({}). Affordance F1 is the mean over the five tasks (pooled over all voxels in brackets).\n\n",
            epsilons(&s.thresholds)
        );
    md += "Class and orientation: \"ours\" is the pipeline's reading, the CO-CNN's distributions averaged over the grid and its three quarter turns about z; \"one pass\" is a single forward pass, the paper's inference.\n\n";
    md += "| metric | paper | ours | ours, one pass |\n|---|---|---|---|\n";
    md += &format!("| affordance F1, full | 0.846 | {} ({}) | |\n", f3(Some(s.affordance_f1_full)), f3(Some(s.affordance_f1_pooled_full)));
    md += &format!(
        "| affordance F1, partial | 0.779 | {} ({}) | |\n",
        f3(Some(s.affordance_f1_partial)),
        f3(Some(s.affordance_f1_pooled_partial))
    );
    for (label, paper, ours, one_pass) in [
        ("class accuracy, full/full", "0.850", s.class_accuracy_full, s.class_accuracy_full_single_pass),
        ("class accuracy, full/partial", "0.620", s.class_accuracy_full_on_partial, s.class_accuracy_full_on_partial_single_pass),
        ("class accuracy, partial/partial", "0.780", s.class_accuracy_partial, s.class_accuracy_partial_single_pass),
        ("orientation accuracy, full/full", "0.900", s.orientation_accuracy_full, s.orientation_accuracy_full_single_pass),
        (
            "orientation accuracy, full/partial",
            "0.770",
            s.orientation_accuracy_full_on_partial,
            s.orientation_accuracy_full_on_partial_single_pass,
        ),
        ("orientation accuracy, partial/partial", "0.830", s.orientation_accuracy_partial, s.orientation_accuracy_partial_single_pass),
    ] {
        md += &format!("| {label} | {paper} | {} | {} |\n", f3(Some(ours)), f3(Some(one_pass)));
    }
    md += "\n";
    md += &format!(
            "Other thresholds, chosen on the same training objects: one ε = {} for every task (the largest Youden's J of the ROC macro-averaged over tasks) gives a mean-over-tasks F1 of {} full and {} partial; each task's ε by its own Youden's J ({}) gives {} full and {} partial.\n\n",
            f1d(Some(s.single_threshold)),
            f3(Some(s.affordance_f1_full_single_threshold)),
            f3(Some(s.affordance_f1_partial_single_threshold)),
            epsilons(&s.youden_thresholds),
            f3(Some(s.affordance_f1_full_youden_thresholds)),
            f3(Some(s.affordance_f1_partial_youden_thresholds)),
        );
    md += &format!(
            "The affordance scores are the pipeline's: every window's distribution corrected by the class the CO-CNN reads (Bayes' prior shift by each class's window label shares), mixed by the calibrated class probabilities. The paper's scores, every window voting as the AFF-CNN reads it, with their own thresholds chosen the same way ({}), give a mean-over-tasks F1 of {} full and {} partial.\n\n",
            epsilons(&s.thresholds_without_class),
            f3(Some(s.affordance_f1_full_without_class)),
            f3(Some(s.affordance_f1_partial_without_class)),
        );
    md += "## Affordance F1 per task\n\n| task | ε | full | partial |\n|---|---|---|---|\n";
    for t in Task::ALL {
        md += &format!(
            "| {} | {} | {} | {} |\n",
            t.name(),
            f1d(s.thresholds.get(t.name()).copied()),
            f3(task_f1(&report.affordance.full, t)),
            f3(task_f1(&report.affordance.partial, t))
        );
    }
    md += "\n## Sliding windows: what limits the affordance F1\n\n";
    md += "Every non-empty window of the test objects, its true label the majority affordance of its occupied voxels (\"none\" for parts that afford nothing; the AFF-CNN's training target). The ceiling is the F1 of Eq. 3–4 when every window votes its true label with probability 1: what a perfect window classifier would reach at the same thresholds.\n\n";
    md +=
        "| view | windows | window accuracy | window recall, mean over labels | affordance F1 | F1 ceiling |\n|---|---|---|---|---|---|\n";
    let windows: [(&str, &WindowSection, &AffordanceReport); 2] =
        [("full", &report.windows.full, &report.affordance.full), ("partial", &report.windows.partial, &report.affordance.partial)];
    for (view, w, aff) in windows {
        md += &format!(
            "| {view} | {} | {} | {} | {} | {} |\n",
            w.scores.samples,
            f3(Some(w.scores.accuracy)),
            f3(Some(w.scores.macro_recall)),
            f3(Some(aff.mean_task_f1)),
            f3(Some(w.ceiling.mean_task_f1)),
        );
    }
    md += "\n## Classification and orientation (the pipeline's reading; weighted averages)\n\n| train | test | class P | class R | class F1 | class acc | ort P | ort R | ort F1 | ort acc | ort error mean ° |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    for row in &report.classification {
        let (c, o) = (&row.report.class, &row.report.orientation);
        md += &format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            row.train,
            row.test,
            f3(Some(c.precision)),
            f3(Some(c.recall)),
            f3(Some(c.f1)),
            f3(Some(c.accuracy)),
            f3(Some(o.precision)),
            f3(Some(o.recall)),
            f3(Some(o.f1)),
            f3(Some(o.accuracy)),
            f3(Some(row.report.orientation_error_deg_mean)),
        );
    }
    md += &calibration_markdown(&report.class_calibration);
    md += "\n## Real meshes (never trained on)\n\n| mesh | class | predicted | orientation error ° | affordance F1 | without the class |\n|---|---|---|---|---|---|\n";
    for m in &s.real_meshes {
        md += &format!(
            "| {} | {} | {} | {} | {} | {} |\n",
            m.file,
            m.class,
            m.predicted_class,
            f3(m.orientation_error_deg),
            f3(Some(m.affordance_f1)),
            f3(Some(m.affordance_f1_without_class))
        );
    }
    md
}

/// The shipped CO-CNN's class calibration: T, and each set's scores before and after it.
fn calibration_markdown(c: &CalibrationReport) -> String {
    let mut md = format!(
        "\n## Class calibration (the shipped CO-CNN)\n\nTemperature T = {:.3}, fitted on the calibration split (instances never trained or tested on). \
         ECE: expected calibration error over {ECE_BINS} confidence bins. A class read below p = {:.2} (calibrated) is reported as uncertain.\n\n\
         | set | samples | accuracy | mean p, raw | mean p, calibrated | ECE raw | ECE calibrated | uncertain | accuracy when sure | accuracy when uncertain |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
        c.temperature, c.uncertain_below
    );
    for (name, set) in
        [("calibration split", &c.calibration_split), ("test, full views", &c.test_full), ("test, partial views", &c.test_partial)]
    {
        md += &format!(
            "| {name} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            set.raw.samples,
            f3(Some(set.raw.accuracy)),
            f3(Some(set.raw.mean_confidence)),
            f3(Some(set.calibrated.mean_confidence)),
            f3(Some(set.raw.ece)),
            f3(Some(set.calibrated.ece)),
            f3(Some(set.calibrated.uncertain_share)),
            f3(set.calibrated.accuracy_when_sure),
            f3(set.calibrated.accuracy_when_uncertain),
        );
    }
    md
}

/// The report's plots section: each PNG (written next to `report.md`) under its caption.
pub(crate) fn plots_markdown(plots: &[PlotFile]) -> String {
    let mut md = String::from("\n## Plots\n\n");
    for p in plots {
        md += &format!("### {}\n\n![{}]({})\n\n", p.caption, p.caption, p.file);
    }
    md
}
