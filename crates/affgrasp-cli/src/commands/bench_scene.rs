//! `affgrasp bench-scene`: every real mesh on the workcell's table seen by the virtual depth
//! camera from three poses, segmented from the table and grasped
//! ([`affgrasp::eval::run_scene_benchmark`]). Writes `report.json` and `report.md`.

use super::progress::Bar;
use super::{finish_report, CliError};
use affgrasp::eval::run_scene_benchmark;
use affgrasp::pipeline::Pipeline;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Real meshes with a manifest.json (skipped when absent).
    #[arg(long, default_value = "../shared/meshes")]
    meshes: PathBuf,
    /// Seed of the sensor's noise, the objects' turns, the table's RANSAC and the planner.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Where the report goes.
    #[arg(long, default_value = "out/bench-scene")]
    out: PathBuf,
    /// Print the summary as one JSON object.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<(), CliError> {
    let pipeline = Pipeline::bundled()?;
    let bar = Bar::new("bench-scene", 0, a.json);
    let report = run_scene_benchmark(&pipeline, &a.meshes, a.seed, &bar)?;
    bar.finish();
    finish_report(&report, &a.out, a.json)
}
