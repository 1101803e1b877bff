//! `affgrasp bench-planner`: the planner alone on generated objects of every defined (class, task)
//! pair with the true class, orientation and affordances, plus the paper's Fig. 19 ablations.

use super::{print_json, CliError};
use affgrasp_planner::bench::{run_benchmark, BenchConfig};
use affgrasp_planner::PlannerRobot;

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
    let config = BenchConfig { instances: a.instances, rotations: a.rotations, seed: a.seed, ablations: !a.no_ablations, ..BenchConfig::default() };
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
