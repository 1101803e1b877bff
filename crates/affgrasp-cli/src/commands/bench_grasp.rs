//! `affgrasp bench-grasp`: the whole pipeline with the physics check, (1) on every real mesh of
//! `../shared/meshes` for the first task its true class affords, and (2) on held-out generated
//! objects of every class, with the task constraints and without them (the same planner with
//! every point allowed and no approach cone). Writes `report.json` and `report.md`.

use super::grasp::{grasp_file, Query};
use super::{print_json, CliError};
use affgrasp::constraints::{afforded_tasks, psi, ApproachConstraint, Preference};
use affgrasp::core::{ObjectClass, Task};
use affgrasp::dataset::{dataset_specs, DatasetPlan, Split};
use affgrasp::eval::real_meshes::read_manifest;
use affgrasp::geometry::{rotate_about_z, sample_surface, GeometryError};
use affgrasp::pipeline::{CollisionSource, Observation, Pipeline};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Real meshes with a manifest.json (skipped when absent).
    #[arg(long, default_value = "../shared/meshes")]
    meshes: PathBuf,
    /// Held-out generated instances per class (0: none).
    #[arg(long, default_value_t = 5)]
    instances: usize,
    /// Seed of the sampling and the planner.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Where the report goes.
    #[arg(long, default_value = "out/bench-grasp")]
    out: PathBuf,
    /// Print the summary as one JSON object.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<(), CliError> {
    let constrained = Pipeline::bundled()?;
    let mut unconstrained = Pipeline::bundled()?;
    let mut config = unconstrained.config().clone();
    config.constrained = false;
    unconstrained.set_config(config)?;

    let real = real_meshes(&constrained, &a)?;
    let generated = generated(&constrained, &unconstrained, &a)?;
    let summary = json!({
        "version": 1,
        "real_meshes": summarise(&real),
        "generated": generated["summary"].clone(),
    });
    let report =
        json!({"summary": summary, "real_meshes": real, "generated": generated, "settings": {"instances": a.instances, "seed": a.seed}});
    std::fs::create_dir_all(&a.out).map_err(|source| GeometryError::Io { path: a.out.clone(), source })?;
    let write = |name: &str, text: String| {
        let path = a.out.join(name);
        std::fs::write(&path, text).map_err(|source| GeometryError::Io { path, source })
    };
    write("report.json", serde_json::to_string_pretty(&report).expect("serialises"))?;
    let md = markdown(&report);
    write("report.md", md.clone())?;
    if a.json {
        print_json(&summary);
    } else {
        println!("{md}");
    }
    Ok(())
}

fn real_meshes(pipeline: &Pipeline, a: &Args) -> Result<Vec<Value>, CliError> {
    if !a.meshes.join("manifest.json").exists() {
        return Ok(Vec::new());
    }
    let mut rows = Vec::new();
    for entry in &read_manifest(&a.meshes)? {
        let class: ObjectClass = entry.class.parse()?;
        let task = afforded_tasks(class)[0];
        let file = a.meshes.join(&entry.file);
        let (_, mut doc) = grasp_file(pipeline, &Query { input: &file, task, partial: None, seed: a.seed, log: None })?;
        doc["true_class"] = json!(class.name());
        doc["class_correct"] = json!(doc["class"] == class.name());
        doc["true_orientation_bin"] = json!(entry.orientation_bin);
        doc["orientation_error_deg"] = json!(entry.orientation_bin.map(|b| {
            let d = (doc["orientation_bin"].as_u64().unwrap_or(0) as i64 - b as i64).rem_euclid(36);
            10.0 * d.min(36 - d) as f64
        }));
        rows.push(doc);
    }
    Ok(rows)
}

/// `count` of `of` as a rate; none (JSON null, "–" in the report) when there was nothing to count.
fn rate(count: usize, of: usize) -> Option<f64> {
    (of > 0).then(|| count as f64 / of as f64)
}

/// Grasped / held / held with the task respected, as rates over `of` objects.
fn rates(counts: [usize; 3], of: usize) -> Value {
    json!({"grasped": rate(counts[0], of), "held": rate(counts[1], of), "held_and_task_respected": rate(counts[2], of)})
}

fn summarise(rows: &[Value]) -> Value {
    let count = |f: &dyn Fn(&Value) -> bool| rows.iter().filter(|r| f(r)).count();
    let mut totals: Vec<f64> = rows.iter().filter_map(|r| r["timings_s"]["total"].as_f64()).collect();
    totals.sort_by(f64::total_cmp);
    json!({
        "meshes": rows.len(),
        "class_correct": count(&|r| r["class_correct"] == true),
        "grasped": count(&|r| r["found"] == true),
        "grasped_and_held": count(&|r| r["settle"]["success"] == true),
        "grasped_and_held_rate": rate(count(&|r| r["settle"]["success"] == true), rows.len()),
        "median_total_s": totals.get(totals.len() / 2).copied(),
        "max_total_s": totals.last().copied(),
    })
}

/// One generated object through the pipeline: (found, held, task respected by the true labels).
struct Outcome {
    found: bool,
    held: bool,
    task_ok: bool,
}

fn generated(constrained: &Pipeline, unconstrained: &Pipeline, a: &Args) -> Result<Value, CliError> {
    let mut per_class = serde_json::Map::new();
    let mut totals = [[0usize; 3]; 2];
    let mut objects = 0;
    let test = dataset_specs(&DatasetPlan { objects_per_class: 1000, split: Split::Test, partial: false, epoch: 0 });
    for class in ObjectClass::ALL {
        let task = afforded_tasks(class)[0];
        let specs: Vec<_> = test.iter().filter(|s| s.class == class).take(a.instances).collect();
        let mut counts = [[0usize; 3]; 2];
        for spec in &specs {
            for (k, pipeline) in [constrained, unconstrained].into_iter().enumerate() {
                let o = generated_one(pipeline, class, task, spec.instance, spec.orientation, a.seed)?;
                for (slot, flag) in [o.found, o.held, o.held && o.task_ok].into_iter().enumerate() {
                    counts[k][slot] += usize::from(flag);
                    totals[k][slot] += usize::from(flag);
                }
            }
        }
        objects += specs.len();
        let n = specs.len();
        per_class.insert(
            class.name().into(),
            json!({"task": task.name(), "objects": n, "constrained": rates(counts[0], n), "unconstrained": rates(counts[1], n)}),
        );
    }
    Ok(
        json!({"summary": {"objects": objects, "constrained": rates(totals[0], objects), "unconstrained": rates(totals[1], objects)}, "per_class": per_class}),
    )
}

/// A held-out generated instance turned into its orientation bin, observed in full, grasped;
/// the task is judged against the generator's true part labels and the true approach cone.
fn generated_one(
    pipeline: &Pipeline,
    class: ObjectClass,
    task: Task,
    instance: u64,
    bin: affgrasp::core::OrientationBin,
    seed: u64,
) -> Result<Outcome, CliError> {
    let object = affgrasp::synth::generate(class, instance)?;
    let mesh = rotate_about_z(&object.mesh, bin.angle_rad());
    let samples = sample_surface(&mesh, 30_000, seed ^ instance)?;
    let labels = object.face_affordances();
    let truth: Vec<bool> = samples.faces.iter().map(|&f| labels[f as usize] == task.affordance()).collect();
    let observation = Observation {
        cloud: samples.cloud,
        collision_mesh: mesh.clone(),
        collision_source: CollisionSource::Mesh,
        physical_mesh: mesh,
        camera: None,
    };
    let run = pipeline.grasp(&observation, task, seed)?;
    let Some(g) = run.grasp() else { return Ok(Outcome { found: false, held: false, task_ok: false }) };
    let avoid = psi(task, class)? == Preference::Avoid;
    let on_part = g.contacts.iter().any(|&i| truth[run.planner_points[i]]);
    let tolerance = pipeline.config().approach_tolerance_deg;
    let true_cone = ApproachConstraint::new(class, task, bin, tolerance)?;
    let e = g.approach.into_inner();
    let in_cone = if class.is_rotationally_symmetric() {
        // Any turn about z is the same object: the closest turned a differs from e by their
        // difference in elevation.
        let elevation = |v: &nalgebra::Vector3<f64>| v.z.clamp(-1.0, 1.0).asin().to_degrees();
        (elevation(&true_cone.direction.into_inner()) - elevation(&e)).abs() <= tolerance
    } else {
        true_cone.contains(&e)?
    };
    Ok(Outcome { found: true, held: run.settle.as_ref().is_some_and(|s| s.success), task_ok: !(avoid && on_part) && in_cone })
}

fn markdown(r: &Value) -> String {
    let f = |v: &Value, d: usize| v.as_f64().map_or("–".to_string(), |x| format!("{x:.d$}"));
    let b = |v: &Value| v.as_bool().map_or("–", |x| if x { "yes" } else { "no" });
    let mut md = String::from("# affgrasp grasping benchmark\n\n## Real meshes (../shared/meshes)\n\n");
    md += "| mesh | task | class found | bin found (true) | grasp | contacts in O_t | approach error ° | ε | arm | held | drift mm | detect s | plan s | settle s | total s |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for row in r["real_meshes"].as_array().into_iter().flatten() {
        let file = row["input"]
            .as_str()
            .map(|p| Path::new(p).file_name().map_or(p.to_string(), |n| n.to_string_lossy().into_owned()))
            .unwrap_or_default();
        let truth = row["true_orientation_bin"].as_u64().map_or("sym.".to_string(), |b| b.to_string());
        md += &format!(
            "| {file} | {} | {}{} | {} ({truth}) | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            row["task"].as_str().unwrap_or(""),
            row["class"].as_str().unwrap_or(""),
            if row["class_correct"] == true { "" } else { " ✗" },
            row["orientation_bin"],
            b(&row["found"]),
            b(&row["contacts_in_allowed_region"]),
            f(&row["approach_error_deg"], 1),
            f(&row["epsilon"], 4),
            b(&row["arm_reachable"]),
            b(&row["settle"]["success"]),
            f(&(row["settle"]["drift_m"].as_f64().map(|d| d * 1e3)).into(), 1),
            f(&row["timings_s"]["detect"], 2),
            f(&row["timings_s"]["plan"], 2),
            f(&row["timings_s"]["settle"], 2),
            f(&row["timings_s"]["total"], 2),
        );
    }
    let s = &r["summary"]["real_meshes"];
    let percent = s["grasped_and_held_rate"].as_f64().map_or("–".to_string(), |x| format!("{:.0}", 100.0 * x));
    md += &format!(
        "\n{} of {} classified right, {} grasped, {} grasped and held ({percent} %); median {} s, max {} s per object.\n",
        s["class_correct"],
        s["meshes"],
        s["grasped"],
        s["grasped_and_held"],
        f(&s["median_total_s"], 2),
        f(&s["max_total_s"], 2)
    );
    let g = &r["generated"];
    if g["summary"]["objects"] == 0 {
        md += "\n## Generated held-out objects\n\nNone were run (`--instances 0`).\n";
        return md;
    }
    md += "\n## Generated held-out objects: with the task constraints vs without\n\nRates over the objects of each class: grasp found / held in settling / held with the task respected (true part labels, true approach cone).\n\n| class | task | objects | constrained | unconstrained |\n|---|---|---|---|---|\n";
    let side = |v: &Value| format!("{} / {} / {}", f(&v["grasped"], 2), f(&v["held"], 2), f(&v["held_and_task_respected"], 2));
    for (class, row) in g["per_class"].as_object().into_iter().flatten() {
        md += &format!(
            "| {class} | {} | {} | {} | {} |\n",
            row["task"].as_str().unwrap_or(""),
            row["objects"],
            side(&row["constrained"]),
            side(&row["unconstrained"])
        );
    }
    let s = &g["summary"];
    md += &format!("| **all** | | {} | {} | {} |\n", s["objects"], side(&s["constrained"]), side(&s["unconstrained"]));
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regression_a_run_without_generated_objects_reports_no_rates_instead_of_zeros() {
        assert_eq!(rate(3, 4), Some(0.75));
        assert_eq!(rate(0, 0), None);
        let report = json!({
            "real_meshes": [],
            "summary": {"real_meshes": summarise(&[])},
            "generated": {"summary": {"objects": 0, "constrained": rates([0; 3], 0), "unconstrained": rates([0; 3], 0)}, "per_class": {}},
        });
        assert_eq!(report["summary"]["real_meshes"]["grasped_and_held_rate"], Value::Null);
        let md = markdown(&report);
        assert!(md.contains("0 grasped and held (– %)"), "{md}");
        assert!(md.contains("None were run (`--instances 0`)") && !md.contains("0.00 / 0.00"), "{md}");
    }
}
