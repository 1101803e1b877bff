//! The main job on bundled defaults: `affgrasp grasp` on every bundled example object (made by
//! `affgrasp synth`) for the first task its class affords, with the bundled weights, writing one
//! MCAP log per object for Foxglove and a summary table.

use super::grasp::{grasp_file, Query};
use super::{print_json, CliError};
use affgrasp_constraints::afforded_tasks;
use affgrasp_core::ObjectClass;
use affgrasp_pipeline::Pipeline;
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
    std::fs::create_dir_all(&a.out).map_err(|source| affgrasp_geometry::GeometryError::Io { path: a.out.clone(), source })?;
    let mut rows = Vec::new();
    if !a.json {
        println!(
            "{:<12} {:<8} {:<12} {:>4} {:>6} {:>8} {:>6} {:>7} {:>5} {:>8} {:>6}",
            "object", "task", "class found", "bin", "grasp", "ε", "in O_t", "appr °", "arm", "settled", "time s"
        );
    }
    for (class, path) in bundled_examples()? {
        // The task is the user's to choose: here, the first one the object's class affords.
        let task = afforded_tasks(class)[0];
        let log = a.out.join(format!("{}.mcap", class.name()));
        let (_, doc) = grasp_file(&pipeline, &Query { input: &path, task, partial: None, seed: a.seed, log: Some(&log) })?;
        if !a.json {
            let f = |v: &serde_json::Value, d: usize| v.as_f64().map_or("–".into(), |x| format!("{x:.d$}"));
            let b = |v: &serde_json::Value| v.as_bool().map_or("–", |x| if x { "yes" } else { "no" });
            println!(
                "{:<12} {:<8} {:<12} {:>4} {:>6} {:>8} {:>6} {:>7} {:>5} {:>8} {:>6}",
                class.name(),
                task.name(),
                doc["class"].as_str().unwrap_or("?"),
                doc["orientation_bin"],
                b(&doc["found"]),
                f(&doc["epsilon"], 4),
                b(&doc["contacts_in_allowed_region"]),
                f(&doc["approach_error_deg"], 1),
                b(&doc["arm_reachable"]),
                b(&doc["settle"]["success"]),
                f(&doc["timings_s"]["total"], 2)
            );
        }
        rows.push(doc);
    }
    let found = rows.iter().filter(|d| d["found"] == true).count();
    let held = rows.iter().filter(|d| d["settle"]["success"] == true).count();
    if a.json {
        print_json(&serde_json::json!({"version": 1, "objects": rows.len(), "grasped": found, "held": held, "results": rows}));
    } else {
        println!("{found}/{} grasped, {held} held in settling; logs in {} (open them in Foxglove)", rows.len(), a.out.display());
    }
    Ok(())
}
