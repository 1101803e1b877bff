//! `affgrasp bench-planner`: the planner alone on generated objects of every defined (class, task)
//! pair with the true class, orientation and affordances, plus the paper's Fig. 19 ablations.

use super::{print_json, CliError};
use affgrasp::planner::bench::{run_benchmark, BenchConfig};
use affgrasp::planner::PlannerRobot;
use std::time::Duration;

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
    /// The planner's wall-clock budget per run in seconds (default: the planner's own). A run
    /// that has it all ends by its batch limit, so its result depends on the seed alone, however
    /// busy the machine is.
    #[arg(long)]
    time_budget_s: Option<f64>,
    /// Print the whole report as one JSON object (with every run).
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<(), CliError> {
    let mut config =
        BenchConfig { instances: a.instances, rotations: a.rotations, seed: a.seed, ablations: !a.no_ablations, ..BenchConfig::default() };
    if let Some(seconds) = a.time_budget_s {
        config.params.time_budget = Duration::try_from_secs_f64(seconds)
            .map_err(|_| CliError::Usage(format!("--time-budget-s wants a non-negative number of seconds, not {seconds}")))?;
    }
    let robot = PlannerRobot::new()?;
    let report = run_benchmark(&config, &robot)?;
    if a.json {
        print_json(&serde_json::to_value(&report).expect("the report serialises"));
        return Ok(());
    }
    println!(
        "{} runs: {:.1} % found a valid grasp; median {:.3} s, p95 {:.3} s; arm reaches {:.1} % ({} threads)",
        report.runs,
        100.0 * report.success_rate,
        report.median_s,
        report.p95_s,
        100.0 * report.arm_reachable_rate,
        report.threads
    );
    for ab in &report.ablations {
        println!("{}", serde_json::to_string(ab).expect("serialises"));
    }
    Ok(())
}
