//! The main job on bundled defaults: `affgrasp grasp` on every bundled example object (made by
//! `affgrasp synth`) for the first task its class affords, with the bundled weights, writing one
//! MCAP log per object for Foxglove and a summary table.

use super::progress::Bar;
use super::{write_stdout, CliError};
use affgrasp::constraints::afforded_tasks;
use affgrasp::core::ObjectClass;
use affgrasp::pipeline::{GraspReport, GraspRequest, Pipeline, View};
use serde::Serialize;
use std::path::{Path, PathBuf};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Where the logs and the summary go.
    #[arg(long, default_value = "out/demo")]
    out: PathBuf,
    /// Seed of the sampling and the planner.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    json: bool,
}

/// `demo --json`: every object's grasp report and the counts.
#[derive(Debug, Serialize)]
struct DemoReport {
    version: u32,
    objects: usize,
    grasped: usize,
    reached: usize,
    lifted: usize,
    held: usize,
    results: Vec<GraspReport>,
}

/// The bundled example objects `assets/examples/<class>.ply`, found from the working directory
/// or from this crate's location in the repository.
fn bundled_examples() -> Result<Vec<(ObjectClass, PathBuf)>, CliError> {
    let candidates = [PathBuf::from("assets/examples"), Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/examples")];
    let dir = candidates
        .iter()
        .find(|d| d.is_dir())
        .ok_or_else(|| CliError::Usage("cannot find assets/examples; run from the repository root".into()))?;
    ObjectClass::ALL
        .iter()
        .map(|&c| {
            let path = dir.join(format!("{}.ply", c.name()));
            if path.is_file() {
                Ok((c, path))
            } else {
                Err(CliError::Usage(format!("bundled example {} is missing", path.display())))
            }
        })
        .collect()
}

pub fn run(a: Args) -> Result<(), CliError> {
    let pipeline = Pipeline::bundled()?;
    std::fs::create_dir_all(&a.out).map_err(|source| affgrasp::geometry::GeometryError::Io { path: a.out.clone(), source })?;
    let examples = bundled_examples()?;
    let bar = Bar::new("demo", examples.len(), a.json);
    if !a.json {
        say!(
            "{}",
            row(["object", "task", "class found", "bin", "grasp", "ε", "in O_t", "appr °", "reach", "lift", "held", "time s"]
                .map(String::from))
        );
    }
    let mut results = Vec::new();
    for (class, path) in examples {
        // The task is the user's to choose: here, the first one the object's class affords.
        let task = afforded_tasks(class)[0];
        let log = a.out.join(format!("{}.mcap", class.name()));
        let request = GraspRequest { input: Some(&path), task, view: View::full(a.seed), seed: a.seed, log: Some(&log), placement: None };
        let (_, report) = pipeline.grasp_file(&request)?;
        bar.advance(1);
        if !a.json {
            // Each row as its object is done, above the progress bar.
            bar.suspend(|| write_stdout(format_args!("{}\n", row(cells(class, &report)))))?;
        }
        results.push(report);
    }
    bar.finish();
    let grasped = results.iter().filter(|r| r.found).count();
    let reached = results.iter().filter(|r| r.arm.reachable).count();
    let lifted = results.iter().filter(|r| r.lifted()).count();
    let held = results.iter().filter(|r| r.held()).count();
    if a.json {
        let report = DemoReport { version: 2, objects: results.len(), grasped, reached, lifted, held, results };
        // Keys sorted, the same numbers as `grasp --json`.
        say!("{}", affgrasp::pipeline::sorted_json(&report, false));
        return Ok(());
    }
    say!(
        "{grasped}/{} grasped, {reached} reached by the arm, {lifted} lifted off the table, {held} held through the whole protocol; logs in {} (open them in Foxglove; a ? after the class: read with p < 0.8)",
        results.len(),
        a.out.display()
    );
    Ok(())
}

/// One line of the table, each cell padded to its column.
fn row(cells: [String; 12]) -> String {
    let [object, task, class, bin, grasp, eps, in_ot, appr, reach, lift, held, time] = cells;
    format!("{object:<12} {task:<8} {class:<12} {bin:>4} {grasp:>6} {eps:>8} {in_ot:>6} {appr:>7} {reach:>5} {lift:>5} {held:>5} {time:>6}")
}

/// The table's cells of one object.
fn cells(class: ObjectClass, r: &GraspReport) -> [String; 12] {
    let f = |v: Option<f64>, d: usize| v.map_or("–".into(), |x| format!("{x:.d$}"));
    let b = |v: Option<bool>| v.map_or("–", |x| if x { "yes" } else { "no" }).to_string();
    [
        class.name().to_string(),
        r.task.name().to_string(),
        // `?`: the class is uncertain (below the calibrated threshold; the JSON names the runner-up).
        format!("{}{}", r.class.name(), if r.class_uncertain { "?" } else { "" }),
        r.orientation_bin.to_string(),
        b(Some(r.found)),
        f(r.epsilon, 4),
        b(r.contacts_in_allowed_region),
        f(r.approach_error_deg, 1),
        b(r.arm_reachable),
        b(r.settle.as_ref().map(|_| r.lifted())),
        b(r.settle.as_ref().map(|s| s.success)),
        f(Some(r.timings_s.total), 2),
    ]
}
