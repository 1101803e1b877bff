//! `affgrasp bench-noise`: the pipeline on bare clouds of the real meshes and of held-out
//! generated objects, corrupted by Gaussian noise and outliers at every level swept
//! ([`affgrasp::eval::run_noise_benchmark`]). Writes `report.json`, `report.md` and the curves.

use super::progress::Bar;
use super::{finish_report, CliError};
use affgrasp::eval::{run_noise_benchmark, NoiseBenchConfig, NOISE_CLOUD_POINTS};
use affgrasp::pipeline::Pipeline;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Real meshes with a manifest.json (skipped when absent).
    #[arg(long, default_value = "../shared/meshes")]
    meshes: PathBuf,
    /// Seeds per real mesh and task (0..SEEDS), each with its own random turn about z.
    #[arg(long, default_value_t = 2)]
    seeds: u64,
    /// Held-out generated instances per class (0: none).
    #[arg(long, default_value_t = 2)]
    instances: usize,
    /// Seed of the generated objects' runs, of every random turn and of the noise.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Noise σ per coordinate, millimetres (comma-separated).
    #[arg(long, value_delimiter = ',', default_values_t = [0.0, 1.0, 2.0, 4.0])]
    sigma_mm: Vec<f64>,
    /// Outliers, percent of the points (comma-separated); every σ is run with every share.
    #[arg(long, value_delimiter = ',', default_values_t = [0.0, 2.0, 5.0])]
    outlier_percent: Vec<f64>,
    /// Points per clean cloud.
    #[arg(long, default_value_t = NOISE_CLOUD_POINTS)]
    points: usize,
    /// Weights folder (aff_cnn.json, co_cnn.json, affordance_threshold.json); default: the
    /// weights compiled into the tool.
    #[arg(long)]
    weights: Option<PathBuf>,
    /// Where the report goes.
    #[arg(long, default_value = "out/bench-noise")]
    out: PathBuf,
    /// Print the summary as one JSON object.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<(), CliError> {
    let pipeline = match &a.weights {
        Some(dir) => Pipeline::load(dir)?,
        None => Pipeline::bundled()?,
    };
    let config = NoiseBenchConfig {
        meshes: a.meshes,
        seeds: a.seeds,
        instances: a.instances,
        seed: a.seed,
        sigmas_mm: a.sigma_mm,
        outlier_percents: a.outlier_percent,
        points: a.points,
    };
    let bar = Bar::new("bench-noise", 0, a.json);
    let report = run_noise_benchmark(&pipeline, &config, &bar)?;
    bar.finish();
    finish_report(&report, &a.out, a.json)
}
