//! The batch in numbers: rows per class and task, how many found, reached, lifted and held,
//! and where the others stopped.

use crate::BatchRow;
use affgrasp_core::Task;
use affgrasp_eval::plots::{bars_png, Bars, MAX_CATEGORIES};
use affgrasp_eval::FailureStage;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// One class and task (or every row, in [`BatchSummary::total`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SummaryGroup {
    /// The true class where a manifest names it, else the class the CO-CNN read (`unknown`
    /// when the pipeline failed before reading one); `all` in the total.
    pub class: String,
    /// The task (`None` in the total).
    pub task: Option<Task>,
    /// Rows.
    pub rows: usize,
    /// Of them, with a grasp found.
    pub found: usize,
    /// Reached by the arm along a collision-free motion.
    pub reached: usize,
    /// Lifted off the table and kept in the hand.
    pub lifted: usize,
    /// Held through the whole protocol.
    pub held: usize,
    /// Rows whose true class the CO-CNN missed (`None` without true classes).
    pub class_wrong: Option<usize>,
    /// Rows the pipeline stopped on with an error.
    pub errors: usize,
    /// Rows per stage they stopped at ([`BatchRow::stage`]).
    pub stages: BTreeMap<String, usize>,
    /// Median seconds per row (upper median).
    pub median_total_s: Option<f64>,
}

impl SummaryGroup {
    fn of<'a>(class: String, task: Option<Task>, rows: impl IntoIterator<Item = &'a BatchRow>) -> Self {
        let rows: Vec<&BatchRow> = rows.into_iter().collect();
        let count = |f: &dyn Fn(&BatchRow) -> bool| rows.iter().filter(|r| f(r)).count();
        let mut stages = BTreeMap::new();
        for row in &rows {
            *stages.entry(row.stage.clone()).or_default() += 1;
        }
        let mut totals: Vec<f64> = rows.iter().map(|r| r.total_s).collect();
        totals.sort_by(f64::total_cmp);
        let judged = rows.iter().any(|r| r.class_correct.is_some());
        SummaryGroup {
            class,
            task,
            rows: rows.len(),
            found: count(&|r| r.found),
            reached: count(&|r| r.reached),
            lifted: count(&|r| r.lifted),
            held: count(&|r| r.held),
            class_wrong: judged.then(|| count(&|r| r.class_correct == Some(false))),
            errors: count(&|r| r.error.is_some()),
            stages,
            median_total_s: totals.get(totals.len() / 2).copied(),
        }
    }
}

/// Rows per class and task, and over all rows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BatchSummary {
    /// One group per (class, task) present, sorted.
    pub groups: Vec<SummaryGroup>,
    /// Every row.
    pub total: SummaryGroup,
}

impl BatchSummary {
    /// The summary of `rows`.
    pub fn of(rows: &[BatchRow]) -> Self {
        let mut groups: BTreeMap<(String, Task), Vec<&BatchRow>> = BTreeMap::new();
        for row in rows {
            let class = row.true_class.or(row.class).map_or("unknown".to_string(), |c| c.to_string());
            groups.entry((class, row.task)).or_default().push(row);
        }
        BatchSummary {
            groups: groups.into_iter().map(|((class, task), rows)| SummaryGroup::of(class, Some(task), rows)).collect(),
            total: SummaryGroup::of("all".into(), None, rows),
        }
    }

    /// `summary.png`: per class and task (the first [`MAX_CATEGORIES`] groups), the fractions of
    /// rows with a grasp found, lifted and held.
    pub fn write_plot(&self, path: &Path) -> Result<(), crate::BatchError> {
        let groups: Vec<&SummaryGroup> = self.groups.iter().take(MAX_CATEGORIES).collect();
        let categories: Vec<String> = groups.iter().map(|g| format!("{}/{}", g.class, g.task.map_or("all", |t| t.name()))).collect();
        let rate = |count: fn(&SummaryGroup) -> usize| -> Vec<Option<f64>> {
            groups.iter().map(|g| (g.rows > 0).then(|| count(g) as f64 / g.rows as f64)).collect()
        };
        let (found, lifted, held) = (rate(|g| g.found), rate(|g| g.lifted), rate(|g| g.held));
        let series = [("found", found.as_slice()), ("lifted", lifted.as_slice()), ("held", held.as_slice())];
        let bars = Bars {
            title: "affgrasp batch: grasps per class and task",
            y_label: "fraction of rows",
            categories: &categories,
            series: &series,
        };
        Ok(bars_png(path, &bars)?)
    }

    /// A Markdown table: one line per class and task, then the total.
    pub fn to_markdown(&self) -> String {
        let stages: Vec<&str> = FailureStage::ALL.iter().map(|s| s.name()).filter(|&s| s != "task" && s != "held").collect();
        let mut out = format!(
            "| class | task | rows | found | reached | lifted | held | class wrong | {} | median s |\n|{}\n",
            stages.iter().map(|s| format!("stopped: {s}")).collect::<Vec<_>>().join(" | "),
            "---|".repeat(9 + stages.len())
        );
        for group in self.groups.iter().chain([&self.total]) {
            let stage_counts: Vec<String> = stages.iter().map(|s| group.stages.get(*s).copied().unwrap_or(0).to_string()).collect();
            out.push_str(&format!(
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                group.class,
                group.task.map_or("all".to_string(), |t| t.to_string()),
                group.rows,
                group.found,
                group.reached,
                group.lifted,
                group.held,
                group.class_wrong.map_or("–".to_string(), |n| n.to_string()),
                stage_counts.join(" | "),
                group.median_total_s.map_or("–".to_string(), |s| format!("{s:.2}")),
            ));
        }
        out
    }
}
