//! Prints the planner benchmark: `cargo run --release -p affgrasp-planner --example bench_planner [-- --json] [-- --quick]`.
//!
//! `--quick`: one instance and one rotation per (class, task) pair, no ablations;
//! `--no-ablations`; `--batches N`, `--iterations N`, `--restarts N` override the planner's
//! `max_batches`, `iterations_per_level`, `restarts_per_batch`.

use affgrasp_planner::bench::{run_benchmark, BenchConfig};
use affgrasp_planner::PlannerRobot;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let json = args.iter().any(|a| a == "--json");
    let mut config = BenchConfig::default();
    let value = |flag: &str| args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1)).map(|v| v.parse::<usize>());
    if let Some(v) = value("--batches") {
        config.params.max_batches = v?;
    }
    if let Some(v) = value("--iterations") {
        config.params.iterations_per_level = v?;
    }
    if let Some(v) = value("--restarts") {
        config.params.restarts_per_batch = v?;
    }
    if args.iter().any(|a| a == "--no-ablations") {
        config.ablations = false;
    }
    if args.iter().any(|a| a == "--quick") {
        config.instances = 1;
        config.rotations = 1;
        config.ablations = false;
    }
    let report = run_benchmark(&config, &PlannerRobot::new()?)?;
    if json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    println!(
        "runs {}  success {:.1} %  median {:.3} s  p95 {:.3} s  arm reachable {:.1} %  ({} threads)",
        report.runs,
        100.0 * report.success_rate,
        report.median_s,
        report.p95_s,
        100.0 * report.arm_reachable_rate,
        report.threads
    );
    println!(
        "time in: ε {:.2} s, fingertip IK {:.2} s, validation {:.2} s, arm {:.2} s",
        report.epsilon_s, report.ik_s, report.validation_s, report.arm_s
    );
    println!(
        "{:<12} {:>5} {:>6} {:>10} {:>9} {:>9} {:>8} {:>8} {:>8}",
        "constraints", "runs", "grasps", "violate %", "contact %", "approach %", "mean ε", "median ε", "median s"
    );
    for a in &report.ablations {
        println!(
            "{:<12} {:>5} {:>6} {:>10.1} {:>9.1} {:>9.1} {:>8.4} {:>8.4} {:>8.3}",
            format!("{:?}", a.constraints),
            a.runs,
            a.grasps,
            100.0 * a.task_violation_rate,
            100.0 * a.contact_violation_rate,
            100.0 * a.approach_violation_rate,
            a.mean_epsilon,
            a.median_epsilon,
            a.median_s
        );
    }
    for r in report.details.iter().filter(|r| !r.success && format!("{:?}", r.constraints) == "Both") {
        println!(
            "failed: {} {} seed {} bin {}: {} {:?}",
            r.class, r.task, r.instance_seed, r.orientation_bin, r.outcome, r.stats.rejections
        );
    }
    Ok(())
}
