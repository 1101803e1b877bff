//! `affgrasp bench-planner`: the planner alone on generated objects of every defined (class, task)
//! pair with the true class, orientation and affordances, plus the paper's Fig. 19 ablations
//! ([`affgrasp::eval::run_planner_benchmark`]).

use super::progress::Bar;
use super::CliError;
use affgrasp::eval::{run_planner_benchmark, PlannerBenchConfig, Report};
use affgrasp::planner::PlannerRobot;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Generated instances per (class, task) pair.
    #[arg(long, default_value_t = 2)]
    instances: usize,
    /// Random z-rotations per instance.
    #[arg(long, default_value_t = 2)]
    rotations: usize,
    /// Seed of instances, rotations and the planner.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Skip the three ablations (no constraint, no approach, no contact constraint).
    #[arg(long)]
    no_ablations: bool,
    /// Print the whole report as one JSON object (with every run).
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<(), CliError> {
    let config = PlannerBenchConfig {
        instances: a.instances,
        rotations: a.rotations,
        seed: a.seed,
        ablations: !a.no_ablations,
        ..Default::default()
    };
    let bar = Bar::new("bench-planner", 0, a.json);
    let report = run_planner_benchmark(&config, &PlannerRobot::new()?, &bar)?;
    bar.finish();
    if a.json {
        say!("{}", report.summary_json());
    } else {
        say_raw!("{}", report.to_markdown());
    }
    Ok(())
}
