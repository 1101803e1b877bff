//! `affgrasp eval`: the paper's evaluation with the bundled weights, on the held-out test split
//! of generated objects and on the real meshes ([`affgrasp::eval::run_evaluation`]). Writes
//! `report.json`, `report.md`, the PNG plots the Markdown shows, and the threshold file.

use super::models::default_weights_dir;
use super::progress::Bar;
use super::{finish_report, CliError};
use affgrasp::eval::{run_evaluation, EvalConfig, EvalModels};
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
    let models = EvalModels::load(&a.weights.unwrap_or_else(default_weights_dir))?;
    let config = EvalConfig {
        objects_per_class: a.objects_per_class,
        affordance_objects_per_class: a.affordance_objects_per_class,
        meshes: a.meshes,
    };
    let bar = Bar::new("eval", 0, a.json);
    let report = run_evaluation(&models, &config, &bar)?;
    bar.finish();
    finish_report(&report, &a.out, a.json)
}
