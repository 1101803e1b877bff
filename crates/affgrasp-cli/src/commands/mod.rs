//! Subcommands of the `affgrasp` tool, one file each.

/// `println!` that returns [`CliError::Stdout`] instead of panicking when stdout is closed.
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::commands::write_stdout(format_args!("{}\n", format_args!($($arg)*)))?
    };
}

/// `print!` (no newline) that returns [`CliError::Stdout`] instead of panicking.
macro_rules! say_raw {
    ($($arg:tt)*) => {
        $crate::commands::write_stdout(format_args!($($arg)*))?
    };
}

mod batch;
mod bench_grasp;
mod bench_noise;
mod bench_planner;
mod bench_scene;
mod classify;
mod dataset;
mod demo;
mod detect;
mod error;
mod eval;
mod grasp;
mod input;
mod models;
mod progress;
mod render_scene;
mod synth;
mod voxelize;

pub use error::CliError;

use clap::{Parser, Subcommand};

/// Affordance detection and task-specific grasping (Kokic et al.).
#[derive(Debug, Parser)]
#[command(name = "affgrasp", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Generate a procedural object of a class (PLY with per-vertex affordance labels, or OBJ).
    Synth(synth::Args),
    /// Voxelize a mesh or point cloud into a 50³ grid (.npy).
    Voxelize(voxelize::Args),
    /// Write the training/test dataset as NumPy shards.
    Dataset(dataset::Args),
    /// Per-point affordance scores of every task (AFF-CNN over the sliding windows).
    Detect(detect::Args),
    /// Object class and orientation about z (CO-CNN).
    Classify(classify::Args),
    /// The grasp planner alone on generated objects with true constraints, and the Fig. 19 ablations.
    BenchPlanner(bench_planner::Args),
    /// The pipeline with the physics check on the real meshes and on generated objects, with and without the task constraints.
    BenchGrasp(bench_grasp::Args),
    /// The pipeline on noisy clouds (Gaussian noise and outliers) of the real meshes and generated objects: rates against the noise.
    BenchNoise(bench_noise::Args),
    /// The real meshes on the table seen by the virtual depth camera from three poses: segmentation IoU, class, grasps.
    BenchScene(bench_scene::Args),
    /// The paper's evaluation with the bundled weights (test split and real meshes).
    Eval(eval::Args),
    /// A mesh on the workcell's table seen by the virtual depth camera: depth PNG, intrinsics, camera pose, scene cloud.
    RenderScene(render_scene::Args),
    /// The whole pipeline on a mesh or cloud: class, orientation, grasp, physics check, timings.
    Grasp(grasp::Args),
    /// Grasp a whole object library: objects × tasks × seeds in parallel, rows in JSON Lines and Parquet, resumable.
    Batch(batch::Args),
    /// The main job on bundled defaults: grasp every bundled example object for a task it affords, with logs.
    Demo(demo::Args),
}

/// Runs one parsed command line.
pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Synth(a) => synth::run(a),
        Command::Voxelize(a) => voxelize::run(a),
        Command::Dataset(a) => dataset::run(a),
        Command::Demo(a) => demo::run(a),
        Command::Eval(a) => eval::run(a),
        Command::BenchPlanner(a) => bench_planner::run(a),
        Command::BenchGrasp(a) => bench_grasp::run(a),
        Command::BenchNoise(a) => bench_noise::run(a),
        Command::BenchScene(a) => bench_scene::run(a),
        Command::Detect(a) => detect::run(a),
        Command::Classify(a) => classify::run(a),
        Command::Grasp(a) => grasp::run(a),
        Command::Batch(a) => batch::run(a),
        Command::RenderScene(a) => render_scene::run(a),
    }
}

/// Writes `report`'s files into `out` and prints its summary (`--json`) or its Markdown.
fn finish_report(report: &impl affgrasp::eval::Report, out: &std::path::Path, json: bool) -> Result<(), CliError> {
    report.write(out)?;
    if json {
        say!("{}", report.summary_json());
    } else {
        say!("{}", report.to_markdown());
    }
    Ok(())
}

/// Prints `value` as one line of JSON.
fn print_json(value: &serde_json::Value) -> Result<(), CliError> {
    say!("{}", serde_json::to_string(value).expect("JSON values serialise"));
    Ok(())
}

/// Writes to stdout; a stdout that was closed (a pipe into `head`) is [`CliError::Stdout`], which
/// ends the tool quietly instead of the panic of `println!`.
fn write_stdout(args: std::fmt::Arguments<'_>) -> Result<(), CliError> {
    use std::io::Write;
    std::io::stdout().lock().write_fmt(args).map_err(CliError::Stdout)
}
