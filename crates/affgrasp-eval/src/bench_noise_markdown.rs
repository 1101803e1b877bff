//! `report.md` of the noise benchmark: the rates per source and level, where the runs stopped,
//! and the curves.

use crate::bench_noise::{NoiseBenchReport, NoiseRates, NoiseSource};
use crate::failure_stage::FailureStage;
use crate::stats::fixed;

fn percent(v: Option<f64>) -> String {
    fixed(v.map(|x| 100.0 * x), 0) + " %"
}

fn source(s: NoiseSource) -> &'static str {
    match s {
        NoiseSource::Real => "real meshes",
        NoiseSource::Generated => "generated",
    }
}

fn row(r: &NoiseRates) -> String {
    format!(
        "| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
        source(r.source),
        r.level.sigma_mm,
        r.level.outlier_percent,
        r.runs,
        percent(r.class_correct),
        percent(r.orientation_within_10_deg),
        fixed(r.affordance_f1, 3),
        percent(r.found),
        percent(r.held_with_task),
    )
}

/// Where the runs of one level stopped, summed over the classes.
fn stages(r: &NoiseRates) -> String {
    let mut line = format!("| {} | {} | {} |", source(r.source), r.level.sigma_mm, r.level.outlier_percent);
    for stage in FailureStage::ALL {
        let n: usize = r.failures.values().map(|row| row.get(&stage).copied().unwrap_or(0)).sum();
        line += &format!(" {n} |");
    }
    line + "\n"
}

/// The report; `plots` are the curves' PNG files written next to it.
pub(crate) fn markdown(report: &NoiseBenchReport, plots: &[String]) -> String {
    let mut md = String::from("# Noise benchmark\n\n");
    md += &format!("`{}`\n\n", report.command);
    md += "Each object as a bare cloud without normals, Gaussian noise of σ on every coordinate and a share of outliers; \
           the physics check holds the object's true mesh. Judged from ground truth.\n\n";
    md += "| objects | σ mm | outliers % | runs | class right | orientation within 10° | affordance F1 | grasp found | held, task respected |\n";
    md += "|---|---|---|---|---|---|---|---|---|\n";
    for r in &report.summary.rates {
        md += &row(r);
    }
    md += "\n## Where the runs stopped\n\n| objects | σ mm | outliers % |";
    for stage in FailureStage::ALL {
        md += &format!(" {} |", stage.name());
    }
    md += "\n|---|---|---|";
    md += &"---|".repeat(FailureStage::ALL.len());
    md += "\n";
    for r in &report.summary.rates {
        md += &stages(r);
    }
    if !report.errors.is_empty() {
        md += "\n## Runs the pipeline returned an error on\n\nCounted as failures in every rate of their level (stage `error`).\n\n| object | task | seed | σ mm | outliers % | error |\n|---|---|---|---|---|---|\n";
        for e in &report.errors {
            md += &format!(
                "| {} | {} | {} | {} | {} | {} |\n",
                e.object,
                e.task,
                e.seed,
                e.level.sigma_mm,
                e.level.outlier_percent,
                e.error.replace('|', "\\|")
            );
        }
    }
    if !plots.is_empty() {
        md += "\n## Curves\n\n";
        for p in plots {
            md += &format!("![{p}]({p})\n\n");
        }
    }
    md
}
