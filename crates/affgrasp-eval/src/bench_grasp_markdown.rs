//! `report.md` of the grasping benchmark: the headline rates per design, every real-mesh run,
//! and the generated objects' rates per class.

use crate::bench_grasp::{ArmRates, BenchGrasp, GraspBenchReport};
use crate::failure_stage::{FailureStage, FailureTable};
use crate::stats::fixed;
use affgrasp_planner::ArmCheck;
use std::collections::BTreeMap;
use std::path::Path;

const RATES_HEADER: &str = "| design | runs | found | reached of found | lifted, task respected | held (whole protocol), task respected | D tilted | median s | max s | median motion s |\n|---|---|---|---|---|---|---|---|---|---|\n";

fn percent(v: Option<f64>) -> String {
    fixed(v.map(|x| 100.0 * x), 0) + " %"
}

fn rates_row(design: &str, r: &ArmRates) -> String {
    format!(
        "| {design} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
        r.runs,
        percent(r.found),
        percent(r.reached_of_found),
        percent(r.lifted_with_task),
        percent(r.held_with_task),
        percent(r.tilted),
        fixed(r.median_total_s, 2),
        fixed(r.max_total_s, 2),
        fixed(r.median_motion_s, 3),
    )
}

fn yes(v: bool) -> &'static str {
    if v {
        "yes"
    } else {
        "no"
    }
}

/// The failure taxonomy: per class, how many runs stopped at each stage.
fn failure_rows(table: &FailureTable) -> String {
    let mut md = String::from("| class |");
    for stage in FailureStage::ALL {
        md += &format!(" {} |", stage.name());
    }
    md += "\n|---|";
    md += &"---|".repeat(FailureStage::ALL.len());
    md += "\n";
    for (class, row) in table {
        md += &format!("| {} |", class.name());
        for stage in FailureStage::ALL {
            md += &format!(" {} |", row.get(&stage).copied().unwrap_or(0));
        }
        md += "\n";
    }
    md
}

/// One real-mesh run as a table row.
fn run_row(r: &BenchGrasp, yaw_deg: f64) -> String {
    let report = &r.report;
    let file = report.input.as_deref().and_then(Path::file_name).map_or(String::new(), |n| n.to_string_lossy().into_owned());
    let reach = if report.arm.reachable { report.arm.ik_branch.clone().unwrap_or_default() } else { "–".into() };
    format!(
        "| {file} | {} | {} | {yaw_deg:.0} | {}{} | {} | {reach} | {} | {} | {} | {} | {} |\n",
        report.task,
        report.seed,
        report.class,
        if r.class_correct { "" } else { " ✗" },
        yes(report.found),
        report.approach_tilt_deg,
        yes(report.lifted()),
        yes(report.held()),
        r.task_respected.map_or("–", yes),
        fixed(Some(report.timings_s.total), 2),
    )
}

/// The whole `report.md`.
pub(crate) fn markdown(report: &GraspBenchReport) -> String {
    let s = &report.summary;
    let mut md = format!("# affgrasp grasping benchmark\n\n`{}`\n\n", report.settings.command);
    md += "Every run: detection, the planner (the KR5 reaching the grasp, collision-free, with the object resting on the table at a random turn about z), the arm's motion home → pre-grasp → grasp → lift, and the physics check with the table (lift 10 cm, then six gravity directions and a shake). \"Task respected\" is judged from ground truth: the meshes' per-vertex labels and manifest bins, the generator's labels.\n\n";
    let r = &s.real_meshes;
    md += &format!("## Real meshes ({} meshes, every afforded task, seeds 0–{})\n\n", r.meshes, report.settings.seeds.saturating_sub(1));
    if r.runs == 0 {
        md += "None were run (no manifest.json).\n";
    } else {
        md += &format!("The CO-CNN found the true class in {} of {} runs.\n\n", r.class_correct, r.runs);
        md += RATES_HEADER;
        md += &rates_row("arm in the search", &r.arm_in_search);
        if let Some(e) = &r.arm_at_end {
            md += &rates_row("arm checked at the end (before #16)", e);
        }
        md += "\nWhere the runs stopped (arm in the search; the first stage that failed, `held`: held through the whole protocol with the task respected):\n\n";
        md += &failure_rows(&r.failures);
        md += "\n| mesh | task | seed | yaw ° | class found | grasp | IK branch | tilt ° | lifted | held | task respected | total s |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        for row in report.real_meshes.iter().filter(|m| m.run.arm_check == ArmCheck::InSearch) {
            md += &run_row(&row.run, row.run.report.arm.object_pose.yaw_deg);
        }
        if !report.errors.is_empty() {
            md += "\nRuns the pipeline returned an error on (counted as runs without a grasp, stage `error`):\n\n| mesh | task | seed | design | error |\n|---|---|---|---|---|\n";
            for e in &report.errors {
                let file = e.input.file_name().map_or(String::new(), |n| n.to_string_lossy().into_owned());
                let design = if e.arm_check == ArmCheck::InSearch { "arm in the search" } else { "arm at the end" };
                md += &format!("| {file} | {} | {} | {design} | {} |\n", e.task, e.seed, e.error.replace('|', "\\|"));
            }
        }
    }
    let g = &s.generated;
    md += &format!("\n## Generated held-out objects ({} objects, the first task of their class)\n\n", g.objects);
    if g.objects == 0 {
        md += "None were run (`--instances 0`).\n";
        return md;
    }
    md += RATES_HEADER;
    md += &rates_row("constrained, arm in the search", &g.constrained);
    if let Some(e) = &g.arm_at_end {
        md += &rates_row("constrained, arm checked at the end", e);
    }
    md += &rates_row("unconstrained, arm in the search", &g.unconstrained);
    md += "\nWhere the constrained runs stopped (arm in the search):\n\n";
    md += &failure_rows(&g.failures);
    md += "\nPer class (constrained, arm in the search): found / lifted with the task respected.\n\n| class | objects | found | lifted, task respected |\n|---|---|---|---|\n";
    let mut per_class: BTreeMap<&str, Vec<&BenchGrasp>> = BTreeMap::new();
    for row in report.generated.iter().filter(|r| r.constrained && r.run.arm_check == ArmCheck::InSearch) {
        per_class.entry(row.run.true_class.name()).or_default().push(&row.run);
    }
    for (class, runs) in per_class {
        let rates = ArmRates::of(runs.iter().copied(), 0);
        md += &format!("| {class} | {} | {} | {} |\n", rates.runs, percent(rates.found), percent(rates.lifted_with_task));
    }
    md
}
