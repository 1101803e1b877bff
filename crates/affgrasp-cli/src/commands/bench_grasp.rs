//! `affgrasp bench-grasp`: the whole pipeline — the arm's motion and the physics check with the
//! table included — on every real mesh (every afforded task, several seeds, random turns) and on
//! held-out generated objects, with and without the task constraints, and the ablation with the
//! arm checked only at the end ([`affgrasp::eval::run_grasp_benchmark`]). Writes `report.json`
//! and `report.md`.

use super::progress::Bar;
use super::{finish_report, CliError};
use affgrasp::eval::{run_grasp_benchmark, GraspBenchConfig};
use affgrasp::pipeline::Pipeline;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Real meshes with a manifest.json (skipped when absent).
    #[arg(long, default_value = "../shared/meshes")]
    meshes: PathBuf,
    /// Seeds per real mesh and task (0..SEEDS), each with its own random turn about z.
    #[arg(long, default_value_t = 4)]
    seeds: u64,
    /// Skip the ablation (every run again with the arm checked only at the end).
    #[arg(long)]
    no_arm_ablation: bool,
    /// Held-out generated instances per class (0: none).
    #[arg(long, default_value_t = 5)]
    instances: usize,
    /// Seed of the generated objects' runs and of every random turn.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Friction coefficient of the physics check (default the pipeline's 0.5); the planner keeps
    /// its own μ, as a robot whose model of the world is off would.
    #[arg(long, value_name = "MU")]
    friction: Option<f64>,
    /// Scale the object density (planner's hold check and physics alike; default 1).
    #[arg(long, default_value_t = 1.0, value_name = "K")]
    density_scale: f64,
    /// Candidates simulated per run until one holds (default the pipeline's, 3; 1: only the grasp
    /// the planner returns).
    #[arg(long, value_name = "K")]
    physics_candidates: Option<usize>,
    /// Weights folder (aff_cnn.json, co_cnn.json, affordance_threshold.json); default: the
    /// weights compiled into the tool.
    #[arg(long)]
    weights: Option<PathBuf>,
    /// Where the report goes.
    #[arg(long, default_value = "out/bench-grasp")]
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
    let config = GraspBenchConfig {
        meshes: a.meshes,
        seeds: a.seeds,
        instances: a.instances,
        seed: a.seed,
        arm_ablation: !a.no_arm_ablation,
        friction: a.friction,
        density_scale: a.density_scale,
        physics_candidates: a.physics_candidates,
    };
    let bar = Bar::new("bench-grasp", 0, a.json);
    let report = run_grasp_benchmark(&pipeline, &config, &bar)?;
    bar.finish();
    finish_report(&report, &a.out, a.json)
}
