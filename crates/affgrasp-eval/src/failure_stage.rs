//! Where a run of the grasping benchmark fell short of a grasp held with the task respected
//! (issue #17's failure taxonomy), and the count of each stage per class.

use crate::bench_grasp::BenchGrasp;
use affgrasp_core::ObjectClass;
use affgrasp_pipeline::GraspReport;
use serde::Serialize;
use std::collections::BTreeMap;

/// The first stage a run failed at, in pipeline order; `Held` for a run that succeeded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureStage {
    /// The CO-CNN read the wrong class (and the run did not succeed anyway).
    Detection,
    /// No contact region or approach to plan in: the detected class does not afford the task, or
    /// O_t is too small.
    Constraint,
    /// The planner found no grasp the hand reaches that passes its checks (force closure, the
    /// hand's fit and collisions, the hold check).
    Search,
    /// Grasps were found, but the arm reaches none of them along a collision-free motion.
    Reach,
    /// In physics: the object moved on the table as the hand came in, or fewer than two fingers
    /// pressed on it after closing. With simulation in the loop a run whose every simulated
    /// candidate failed counts at the stage where the last of them failed.
    Closing,
    /// In physics: the object did not come up 8 cm with the hand, or moved in it.
    Lift,
    /// In physics: lost under one of the six gravity directions or the shake.
    Shake,
    /// Held through the whole protocol, but the contacts or approach break the task (ground truth).
    Task,
    /// Held through the whole protocol with the task respected.
    Held,
    /// The pipeline returned an error on this subject (a file it cannot use, an object outside
    /// its size bounds, …): a run without a grasp, with the error as its reason. Last, not in
    /// pipeline order: it can happen at any stage.
    Error,
}

impl FailureStage {
    /// Every stage, in pipeline order, then [`FailureStage::Error`].
    pub const ALL: [FailureStage; 10] = [
        FailureStage::Detection,
        FailureStage::Constraint,
        FailureStage::Search,
        FailureStage::Reach,
        FailureStage::Closing,
        FailureStage::Lift,
        FailureStage::Shake,
        FailureStage::Task,
        FailureStage::Held,
        FailureStage::Error,
    ];

    /// The stage's name in reports.
    pub fn name(self) -> &'static str {
        match self {
            FailureStage::Detection => "detection",
            FailureStage::Constraint => "constraint",
            FailureStage::Search => "search",
            FailureStage::Reach => "reach",
            FailureStage::Closing => "closing",
            FailureStage::Lift => "lift",
            FailureStage::Shake => "shake",
            FailureStage::Task => "task",
            FailureStage::Held => "held",
            FailureStage::Error => "error",
        }
    }

    /// Where `run` stopped.
    pub fn of(run: &BenchGrasp) -> Self {
        if run.held_with_task() {
            return FailureStage::Held;
        }
        if !run.class_correct {
            return FailureStage::Detection;
        }
        match Self::of_report(&run.report) {
            FailureStage::Held => FailureStage::Task,
            stage => stage,
        }
    }

    /// Where a run stopped, judged from its report alone (no ground truth: neither the class
    /// nor the task is checked, and a grasp held through the whole protocol is `Held`).
    pub fn of_report(report: &GraspReport) -> Self {
        if let (false, Some(last)) = (report.found, report.physics_trials.last()) {
            // Every candidate simulated failed: where the last one did.
            return match last.failed_phase {
                Some("table settle" | "approach" | "close") => FailureStage::Closing,
                Some("lift") => FailureStage::Lift,
                _ => FailureStage::Shake,
            };
        }
        if !report.found {
            let reason = report.reason.as_str();
            return if reason.contains("does not afford") || reason == "no allowed contact region" {
                FailureStage::Constraint
            } else if reason.starts_with("the arm reaches none")
                || reason.starts_with("all candidates rejected; the last")
                || reason.starts_with("no point of the allowed region that a fingertip reaches")
            {
                FailureStage::Reach
            } else {
                FailureStage::Search
            };
        }
        if !report.arm.reachable {
            return FailureStage::Reach;
        }
        let Some(settle) = &report.settle else { return FailureStage::Closing };
        let failed = |name: &str| settle.phases.iter().any(|p| p.name == name && !p.held);
        if failed("table settle") || failed("approach") || failed("close") {
            return FailureStage::Closing;
        }
        if !report.lifted() {
            return FailureStage::Lift;
        }
        if !report.held() {
            return FailureStage::Shake;
        }
        FailureStage::Held
    }
}

/// Runs per class and stage (every stage listed, zeros included).
pub type FailureTable = BTreeMap<ObjectClass, BTreeMap<FailureStage, usize>>;

/// The taxonomy of `runs` by their true class, with each class of `errors` (one per run the
/// pipeline returned an error on) counted at [`FailureStage::Error`].
pub fn failure_table<'a>(runs: impl IntoIterator<Item = &'a BenchGrasp>, errors: impl IntoIterator<Item = ObjectClass>) -> FailureTable {
    let mut table = FailureTable::new();
    let stages = || FailureStage::ALL.iter().map(|&s| (s, 0)).collect();
    for run in runs {
        *table.entry(run.true_class).or_insert_with(stages).entry(FailureStage::of(run)).or_default() += 1;
    }
    for class in errors {
        *table.entry(class).or_insert_with(stages).entry(FailureStage::Error).or_default() += 1;
    }
    table
}
