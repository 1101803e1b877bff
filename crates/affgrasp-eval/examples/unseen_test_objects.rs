//! The three ways of choosing the affordance thresholds, checked on test objects that no
//! evaluation had scored when one of them was picked to ship.
//!
//! `affgrasp eval` scores instances `0..100` of each class's test split, and the per-task F1
//! criterion was chosen after its F1 and the per-task Youden's J had both been read there. This
//! chooses all three threshold sets exactly as `affgrasp eval` does (on the training split's
//! instances `0..100`) and scores them on the test split's instances `100..200`, full and partial
//! views, which no per-voxel affordance evaluation had scored (the training script's window
//! accuracies and `python/train/quarter_turn_windows.py` read windows of them, never thresholds):
//!
//! `cargo run --release -p affgrasp-eval --example unseen_test_objects [-- WEIGHTS_DIR]`

use affgrasp_dataset::{dataset_specs, DatasetPlan, SampleParams, SampleSpec, Split};
use affgrasp_eval::affordance::{count_affordances, AffordanceCounts};
use affgrasp_eval::{EvalModels, NoProgress};
use std::path::PathBuf;

/// `affgrasp eval`'s default `--affordance-objects-per-class`.
const SCORED: u64 = 100;

fn specs(split: Split, partial: bool, from: u64, to: u64) -> Vec<SampleSpec> {
    let all = dataset_specs(&DatasetPlan { objects_per_class: to, split, partial, epoch: 0 });
    all.into_iter().filter(|s| s.instance >= from).collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).map_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/weights"), PathBuf::from);
    let models = EvalModels::load(&dir)?;
    let (aff, classes) = (&models.aff, models.class_reader());
    let params = SampleParams::default();
    let train = count_affordances(aff, &classes, &specs(Split::Train, false, 0, SCORED), &params, &NoProgress)?.affordances;
    let single = train.youden_threshold();
    let choices = [
        ("each task's F1 (shipped)", train.f1_thresholds_per_task(single)),
        ("each task's Youden's J", train.youden_thresholds_per_task(single)),
        ("one ε, macro Youden's J", [single; 5]),
    ];
    let views: Vec<(&str, AffordanceCounts)> = [("full", false), ("partial", true)]
        .into_iter()
        .map(|(name, partial)| {
            Ok((
                name,
                count_affordances(aff, &classes, &specs(Split::Test, partial, SCORED, 2 * SCORED), &params, &NoProgress)?.affordances,
            ))
        })
        .collect::<Result<_, affgrasp_eval::EvalError>>()?;
    println!("test instances {SCORED}..{} of each class: {} full, {} partial objects", 2 * SCORED, views[0].1.objects, views[1].1.objects);
    println!("| thresholds chosen by | cut, poke, pound, pour, support | F1 full | F1 partial |\n|---|---|---|---|");
    for (name, thresholds) in &choices {
        let eps: Vec<String> = thresholds.iter().map(|e| format!("{e:.1}")).collect();
        println!(
            "| {name} | {} | {:.3} | {:.3} |",
            eps.join(", "),
            views[0].1.mean_task_f1_at(thresholds)?,
            views[1].1.mean_task_f1_at(thresholds)?
        );
    }
    Ok(())
}
