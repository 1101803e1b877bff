//! `affgrasp eval`: the paper's evaluation with the bundled weights, on the held-out test split
//! of generated objects and on the real meshes. Writes `report.json`, `report.md` and the PNG
//! plots the Markdown shows (ROC, per-task F1, class and orientation confusion).

use super::models::{default_weights_dir, load};
use super::{print_json, CliError};
use affgrasp::dataset::{dataset_specs, DatasetPlan, SampleParams, Split};
use affgrasp::eval::affordance::count_affordances;
use affgrasp::eval::classification::{predict, report, ClassificationReport};
use affgrasp::eval::plots::{write_report_plots, PlotFile, ReportPlots};
use affgrasp::eval::real_meshes::evaluate_real_meshes;
use affgrasp::pipeline::{TaskThresholds, ThresholdFile, THRESHOLD_FILE};
use serde_json::json;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Folder with aff_cnn.json, co_cnn_full.json (trained on full views), co_cnn_partial.json
    /// (fine-tuned on partial views) and co_cnn.json (the one shipped for the pipeline).
    #[arg(long)]
    weights: Option<PathBuf>,
    /// Instances per class generated for classification (their 30 % test split is used).
    #[arg(long, default_value_t = 1000)]
    objects_per_class: u64,
    /// Instances per class generated for affordance detection (slower: every sliding window).
    #[arg(long, default_value_t = 100)]
    affordance_objects_per_class: u64,
    /// Real meshes with a manifest.json.
    #[arg(long, default_value = "../shared/meshes")]
    meshes: PathBuf,
    /// Where the report goes.
    #[arg(long, default_value = "out/eval")]
    out: PathBuf,
    /// Print the summary as one JSON object.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<(), CliError> {
    let dir = a.weights.clone().unwrap_or_else(default_weights_dir);
    let aff = load(&dir, "aff_cnn.json")?;
    let co_full = load(&dir, "co_cnn_full.json")?;
    let co_partial = load(&dir, "co_cnn_partial.json")?;
    let co = load(&dir, "co_cnn.json")?;
    let params = SampleParams::default();
    let specs = |n, split, partial| dataset_specs(&DatasetPlan { objects_per_class: n, split, partial, epoch: 0 });

    // Thresholds are chosen on training objects, never on the test split: each task's ε by its
    // own F1 (what the pipeline ships); beside it, one ε for every task by the macro-averaged
    // Youden's J, and each task's by its own Youden's J.
    let train = count_affordances(&aff, &specs(a.affordance_objects_per_class, Split::Train, false), &params)?.affordances;
    let single_epsilon = train.youden_threshold();
    let thresholds = train.f1_thresholds_per_task(single_epsilon);
    let youden_per_task = train.youden_thresholds_per_task(single_epsilon);
    let train_report = train.report(&thresholds)?;
    let detect_full = count_affordances(&aff, &specs(a.affordance_objects_per_class, Split::Test, false), &params)?;
    let detect_partial = count_affordances(&aff, &specs(a.affordance_objects_per_class, Split::Test, true), &params)?;
    let aff_full = detect_full.affordances.report(&thresholds)?;
    let aff_partial = detect_partial.affordances.report(&thresholds)?;
    // What limits the F1: the AFF-CNN on single windows, and a perfect window classifier's F1.
    let ceiling_full = detect_full.ceiling.report(&thresholds)?;
    let ceiling_partial = detect_partial.ceiling.report(&thresholds)?;
    let windows_full = detect_full.windows.scores();
    let windows_partial = detect_partial.windows.scores();

    let test_full = specs(a.objects_per_class, Split::Test, false);
    let test_partial = specs(a.objects_per_class, Split::Test, true);
    let predictions = [
        ("full", "full", predict(&co_full, &test_full, &params)?),
        ("full", "partial", predict(&co_full, &test_partial, &params)?),
        ("partial", "partial", predict(&co_partial, &test_partial, &params)?),
    ];
    // The pipeline's reading (four quarter turns), and the paper's single forward pass beside it.
    let rows: Vec<(&str, &str, ClassificationReport)> =
        predictions.iter().map(|(tr, te, p)| (*tr, *te, report(&p.quarter_turns))).collect();
    let single_pass: Vec<(&str, &str, ClassificationReport)> =
        predictions.iter().map(|(tr, te, p)| (*tr, *te, report(&p.single_pass))).collect();
    let real = if a.meshes.join("manifest.json").exists() { evaluate_real_meshes(&a.meshes, &aff, &co, &thresholds)? } else { Vec::new() };

    let mut summary = json!({
        "version": 1,
        "thresholds": task_map(&thresholds),
        // The headline is the mean over tasks: pooling voxels lets the many voxels of containers
        // (pour) hide a failure on the small parts of tools.
        "affordance_f1_full": aff_full.mean_task_f1,
        "affordance_f1_partial": aff_partial.mean_task_f1,
        "single_threshold": tenths(single_epsilon),
        "affordance_f1_full_single_threshold": detect_full.affordances.mean_task_f1_at(&[single_epsilon; 5])?,
        "affordance_f1_partial_single_threshold": detect_partial.affordances.mean_task_f1_at(&[single_epsilon; 5])?,
        "youden_thresholds": task_map(&youden_per_task),
        "affordance_f1_full_youden_thresholds": detect_full.affordances.mean_task_f1_at(&youden_per_task)?,
        "affordance_f1_partial_youden_thresholds": detect_partial.affordances.mean_task_f1_at(&youden_per_task)?,
        "affordance_f1_pooled_full": aff_full.overall_f1,
        "affordance_f1_pooled_partial": aff_partial.overall_f1,
        "window_accuracy_full": windows_full.accuracy,
        "window_accuracy_partial": windows_partial.accuracy,
        "affordance_f1_ceiling_full": ceiling_full.mean_task_f1,
        "affordance_f1_ceiling_partial": ceiling_partial.mean_task_f1,
        "real_meshes": real,
    });
    // The three rows' accuracies, as the pipeline reads (four quarter turns) and in one pass.
    for (reports, suffix) in [(&rows, ""), (&single_pass, "_single_pass")] {
        for (view, row) in [("full", 0), ("partial", 2), ("full_on_partial", 1)] {
            let r = &reports[row].2;
            summary[format!("class_accuracy_{view}{suffix}")] = json!(r.class.accuracy);
            summary[format!("orientation_accuracy_{view}{suffix}")] = json!(r.orientation.accuracy);
        }
    }
    let full = json!({
        "summary": summary,
        "affordance": {"full": aff_full, "partial": aff_partial, "threshold_selection_roc_train": train_report.roc, "per_task_curves_train": train_report.per_task_curves},
        "windows": {
            "full": {"scores": windows_full, "confusion": detect_full.windows, "ceiling": ceiling_full},
            "partial": {"scores": windows_partial, "confusion": detect_partial.windows, "ceiling": ceiling_partial},
        },
        "classification": rows.iter().map(|(tr, te, r)| json!({"train": tr, "test": te, "report": r})).collect::<Vec<_>>(),
        "classification_single_pass": single_pass.iter().map(|(tr, te, r)| json!({"train": tr, "test": te, "report": r})).collect::<Vec<_>>(),
        "settings": {"objects_per_class": a.objects_per_class, "affordance_objects_per_class": a.affordance_objects_per_class, "surface_points": params.surface_points},
    });
    std::fs::create_dir_all(&a.out).map_err(|source| affgrasp::geometry::GeometryError::Io { path: a.out.clone(), source })?;
    let write = |name: &str, text: String| {
        let path = a.out.join(name);
        std::fs::write(&path, text).map_err(|source| affgrasp::geometry::GeometryError::Io { path, source })
    };
    write("report.json", serde_json::to_string_pretty(&full).expect("serialises"))?;
    // The pipeline's thresholds: copy this file into the weights folder to ship them (docs/training.md).
    let threshold = ThresholdFile {
        epsilon: TaskThresholds::new(thresholds)?,
        chosen_by: "per task, the ε ∈ {0, 0.1, …, 1} of that task's largest per-voxel F1 on the training split (affgrasp eval)".into(),
        command: format!(
            "cargo run --release -p affgrasp -- eval --objects-per-class {} --affordance-objects-per-class {}",
            a.objects_per_class, a.affordance_objects_per_class
        ),
    };
    write(THRESHOLD_FILE, serde_json::to_string_pretty(&threshold).expect("serialises") + "\n")?;
    let plots = write_report_plots(
        &a.out,
        &ReportPlots {
            affordance_full: &aff_full,
            affordance_partial: &aff_partial,
            threshold_roc_train: &train_report.roc,
            single_epsilon,
            per_task_curves_train: &train_report.per_task_curves,
            thresholds: &thresholds,
            classification: &rows,
        },
    )?;
    write("report.md", markdown(&full) + &plots_markdown(&plots))?;
    if a.json {
        print_json(&summary);
    } else {
        println!("{}", markdown(&full));
    }
    Ok(())
}

fn markdown(r: &serde_json::Value) -> String {
    let s = &r["summary"];
    let f = |v: &serde_json::Value| v.as_f64().map_or("–".to_string(), |x| format!("{x:.3}"));
    let f1d = |v: &serde_json::Value| v.as_f64().map_or("–".to_string(), |x| format!("{x:.1}"));
    let mut md = String::from("# affgrasp evaluation\n\n");
    let eps = |key: &str| {
        let e = &s[key];
        format!(
            "cut {}, poke {}, pound {}, pour {}, support {}",
            f1d(&e["cut"]),
            f1d(&e["poke"]),
            f1d(&e["pound"]),
            f1d(&e["pour"]),
            f1d(&e["support"])
        )
    };
    md += &format!(
        "Held-out test split of generated objects. Each task has its own affordance threshold ε, the one of its largest per-voxel F1 on training objects ({}). Affordance F1 is the mean over the five tasks (pooled over all voxels in brackets).\n\n",
        eps("thresholds")
    );
    md += "Class and orientation: \"ours\" is the pipeline's reading, the CO-CNN's distributions averaged over the grid and its three quarter turns about z; \"one pass\" is a single forward pass, the paper's inference.\n\n";
    md += "| metric | paper | ours | ours, one pass |\n|---|---|---|---|\n";
    md += &format!("| affordance F1, full | 0.846 | {} ({}) | |\n", f(&s["affordance_f1_full"]), f(&s["affordance_f1_pooled_full"]));
    md +=
        &format!("| affordance F1, partial | 0.779 | {} ({}) | |\n", f(&s["affordance_f1_partial"]), f(&s["affordance_f1_pooled_partial"]));
    for (label, paper, key) in [
        ("class accuracy, full/full", "0.850", "class_accuracy_full"),
        ("class accuracy, full/partial", "0.620", "class_accuracy_full_on_partial"),
        ("class accuracy, partial/partial", "0.780", "class_accuracy_partial"),
        ("orientation accuracy, full/full", "0.900", "orientation_accuracy_full"),
        ("orientation accuracy, full/partial", "0.770", "orientation_accuracy_full_on_partial"),
        ("orientation accuracy, partial/partial", "0.830", "orientation_accuracy_partial"),
    ] {
        md += &format!("| {label} | {paper} | {} | {} |\n", f(&s[key]), f(&s[&format!("{key}_single_pass")]));
    }
    md += "\n";
    md += &format!(
        "Other thresholds, chosen on the same training objects: one ε = {} for every task (the largest Youden's J of the ROC macro-averaged over tasks) gives a mean-over-tasks F1 of {} full and {} partial; each task's ε by its own Youden's J ({}) gives {} full and {} partial.\n\n",
        f1d(&s["single_threshold"]),
        f(&s["affordance_f1_full_single_threshold"]), f(&s["affordance_f1_partial_single_threshold"]),
        eps("youden_thresholds"),
        f(&s["affordance_f1_full_youden_thresholds"]), f(&s["affordance_f1_partial_youden_thresholds"]),
    );
    md += "## Affordance F1 per task\n\n| task | ε | full | partial |\n|---|---|---|---|\n";
    for t in ["cut", "poke", "pound", "pour", "support"] {
        md += &format!(
            "| {t} | {} | {} | {} |\n",
            f1d(&s["thresholds"][t]),
            f(&r["affordance"]["full"]["per_task"][t]["f1"]),
            f(&r["affordance"]["partial"]["per_task"][t]["f1"])
        );
    }
    md += "\n## Sliding windows: what limits the affordance F1\n\n";
    md += "Every non-empty window of the test objects, its true label the majority affordance of its occupied voxels (\"none\" for parts that afford nothing; the AFF-CNN's training target). The ceiling is the F1 of Eq. 3–4 when every window votes its true label with probability 1: what a perfect window classifier would reach at the same thresholds.\n\n";
    md +=
        "| view | windows | window accuracy | window recall, mean over labels | affordance F1 | F1 ceiling |\n|---|---|---|---|---|---|\n";
    for v in ["full", "partial"] {
        let w = &r["windows"][v];
        md += &format!(
            "| {v} | {} | {} | {} | {} | {} |\n",
            w["scores"]["samples"],
            f(&w["scores"]["accuracy"]),
            f(&w["scores"]["macro_recall"]),
            f(&r["affordance"][v]["mean_task_f1"]),
            f(&w["ceiling"]["mean_task_f1"]),
        );
    }
    md += "\n## Classification and orientation (the pipeline's reading; weighted averages)\n\n| train | test | class P | class R | class F1 | class acc | ort P | ort R | ort F1 | ort acc | ort error mean ° |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    for row in r["classification"].as_array().into_iter().flatten() {
        let c = &row["report"];
        md += &format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            row["train"].as_str().unwrap_or(""),
            row["test"].as_str().unwrap_or(""),
            f(&c["class"]["precision"]),
            f(&c["class"]["recall"]),
            f(&c["class"]["f1"]),
            f(&c["class"]["accuracy"]),
            f(&c["orientation"]["precision"]),
            f(&c["orientation"]["recall"]),
            f(&c["orientation"]["f1"]),
            f(&c["orientation"]["accuracy"]),
            f(&c["orientation_error_deg_mean"]),
        );
    }
    md += "\n## Real meshes (never trained on)\n\n| mesh | class | predicted | orientation error ° | affordance F1 |\n|---|---|---|---|---|\n";
    for m in s["real_meshes"].as_array().into_iter().flatten() {
        md += &format!(
            "| {} | {} | {} | {} | {} |\n",
            m["file"].as_str().unwrap_or(""),
            m["class"].as_str().unwrap_or(""),
            m["predicted_class"].as_str().unwrap_or(""),
            f(&m["orientation_error_deg"]),
            f(&m["affordance_f1"])
        );
    }
    md
}

/// The report's plots section: each PNG (written next to `report.md`) under its caption.
fn plots_markdown(plots: &[PlotFile]) -> String {
    let mut md = String::from("\n## Plots\n\n");
    for p in plots {
        md += &format!("### {}\n\n![{}]({})\n\n", p.caption, p.caption, p.file);
    }
    md
}

/// A threshold of the ROC grid as JSON, to one decimal (f32 0.2 would print as 0.20000000298…).
fn tenths(epsilon: f32) -> serde_json::Value {
    json!((f64::from(epsilon) * 10.0).round() / 10.0)
}

/// Thresholds in [`affgrasp::core::Task::ALL`] order as a JSON object keyed by task name.
fn task_map(thresholds: &[f32; 5]) -> serde_json::Value {
    affgrasp::core::Task::ALL.iter().map(|t| (t.name().to_string(), tenths(thresholds[t.index()]))).collect::<serde_json::Map<_, _>>().into()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_report_names_every_tasks_threshold_and_the_other_choices() {
        let eps = |e: [f64; 5]| json!({"cut": e[0], "poke": e[1], "pound": e[2], "pour": e[3], "support": e[4]});
        let report = json!({
            "summary": {
                "thresholds": eps([0.5, 0.2, 0.5, 0.8, 0.8]),
                "affordance_f1_full": 0.914, "affordance_f1_partial": 0.854,
                "single_threshold": 0.7, "affordance_f1_full_single_threshold": 0.868, "affordance_f1_partial_single_threshold": 0.803,
                "youden_thresholds": eps([0.6, 0.3, 0.6, 0.9, 0.9]),
                "affordance_f1_full_youden_thresholds": 0.908, "affordance_f1_partial_youden_thresholds": 0.827,
            },
            "affordance": {"full": {"per_task": {"poke": {"f1": 0.928}}}, "partial": {"per_task": {}}},
        });
        let md = markdown(&report);
        assert!(md.contains("(cut 0.5, poke 0.2, pound 0.5, pour 0.8, support 0.8)"), "{md}");
        assert!(md.contains("one ε = 0.7 for every task"), "{md}");
        assert!(md.contains("0.868 full and 0.803 partial"), "{md}");
        assert!(md.contains("(cut 0.6, poke 0.3, pound 0.6, pour 0.9, support 0.9) gives 0.908 full and 0.827 partial"), "{md}");
        assert!(md.contains("| poke | 0.2 | 0.928 | – |"), "a missing value is a dash: {md}");
    }
}
