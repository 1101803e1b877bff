//! `affgrasp batch`: grasps for a whole object library — objects × tasks × seeds on every core,
//! one row each in `rows.jsonl` and `rows.parquet`, resumable after a kill, and a summary per
//! class and task ([`affgrasp::batch::run_batch`], docs/scale.md).

use super::grasp::parse_object_pose;
use super::progress::Bar;
use super::CliError;
use affgrasp::batch::{parse_seeds, run_batch, BatchConfig, TaskSelection};
use affgrasp::pipeline::Pipeline;
use affgrasp::robot::ObjectPlacement;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Folders (with a manifest.json: the meshes it lists and their true classes; without: every
    /// .obj .stl .ply .xyz .npy under it), manifest files, globs (quoted: 'scans/**/*.obj') or
    /// object files.
    #[arg(required = true)]
    inputs: Vec<String>,
    /// `afforded` (the tasks the true class affords, or the class the CO-CNN reads when no
    /// manifest names it), `all`, or a list such as `cut,poke`.
    #[arg(long, default_value = "afforded", value_parser = parse_tasks)]
    tasks: TaskSelection,
    /// Seeds per object and task: `0-3`, `0,2,5` or a mix.
    #[arg(long, default_value = "0")]
    seeds: String,
    /// The output folder: rows.jsonl, rows.parquet, summary.json, summary.md (and logs/). A rerun
    /// into the same folder computes only the rows that are missing.
    #[arg(long)]
    out: PathBuf,
    /// Worker threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
    /// Where every object rests on the table: x,y in metres and the turn about z in degrees
    /// (default: the workcell's spot).
    #[arg(long, value_name = "X,Y,YAW", value_parser = parse_object_pose, allow_hyphen_values = true)]
    object_pose: Option<ObjectPlacement>,
    /// Write an MCAP log of every row to OUT/logs/.
    #[arg(long)]
    logs: bool,
    /// Weights folder (aff_cnn.json, co_cnn.json, affordance_threshold.json); default: the
    /// weights compiled into the tool.
    #[arg(long)]
    weights: Option<PathBuf>,
    /// Print the report (summary.json) as one JSON object instead of the table.
    #[arg(long)]
    json: bool,
}

fn parse_tasks(text: &str) -> Result<TaskSelection, String> {
    text.parse().map_err(|e: affgrasp::batch::BatchError| e.to_string())
}

pub fn run(a: Args) -> Result<(), CliError> {
    let pipeline = match &a.weights {
        Some(dir) => Pipeline::load(dir)?,
        None => Pipeline::bundled()?,
    };
    let config = BatchConfig {
        inputs: a.inputs,
        tasks: a.tasks,
        seeds: parse_seeds(&a.seeds).map_err(|e| CliError::Usage(e.to_string()))?,
        out: a.out,
        threads: a.threads,
        placement: a.object_pose,
        logs: a.logs,
    };
    let bar = Bar::new("batch", 0, a.json);
    let report = run_batch(&pipeline, &config, &bar)?;
    bar.finish();
    if a.json {
        say!("{}", report.to_json(false));
    } else {
        say_raw!("{}", report.summary.to_markdown());
        say!(
            "{} rows ({} computed, {} resumed) of {} objects in {:.1} s on {} threads; {}",
            report.rows,
            report.computed,
            report.resumed,
            report.objects,
            report.wall_s,
            report.threads,
            report.files.rows_parquet.display()
        );
    }
    Ok(())
}
