//! `affgrasp grasp`: the whole pipeline on one mesh or cloud file — class and orientation, O_t
//! and D, the planned grasp, its physics check, the time of every stage — and optionally an
//! MCAP log for Foxglove. Exit codes: 0 grasp found, 1 error, 2 usage, 3 no grasp.

use super::{print_json, CliError};
use affgrasp_core::Task;
use affgrasp_geometry::io::{is_mesh_file, load_mesh, load_point_cloud};
use affgrasp_log::McapLogger;
use affgrasp_pipeline::{log_run, GraspRun, Observation, Pipeline, View};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Version of the `--json` document (bump on any change of its keys or their meaning).
pub const GRASP_JSON_VERSION: u32 = 1;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Mesh (.obj .stl .ply) or point cloud (.ply .xyz .npy), metres, z up, resting on the table.
    input: PathBuf,
    /// The task: cut, poke, pound, pour or support.
    #[arg(long)]
    task: Task,
    /// Observe a partial view from a virtual depth camera instead of the whole surface (meshes only).
    #[arg(long)]
    partial: bool,
    /// Seed of the partial view's viewpoint.
    #[arg(long, default_value_t = 0, requires = "partial")]
    view_seed: u64,
    /// Seed of the surface sampling and of the planner.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Write every stage to this MCAP file (open it in Foxglove).
    #[arg(long)]
    log: Option<PathBuf>,
    /// Weights folder (aff_cnn.json, co_cnn.json, affordance_threshold.json); default: the
    /// weights compiled into the tool (assets/weights at build time).
    #[arg(long)]
    weights: Option<PathBuf>,
    /// Print one JSON document (see docs/grasp-json.md).
    #[arg(long)]
    json: bool,
}

/// One grasp query as the command runs it.
pub struct Query<'a> {
    pub input: &'a Path,
    pub task: Task,
    /// `Some(view_seed)` for a partial view.
    pub partial: Option<u64>,
    pub seed: u64,
    pub log: Option<&'a Path>,
}

pub fn run(a: Args) -> Result<(), CliError> {
    let started = Instant::now();
    let pipeline = match &a.weights {
        Some(dir) => Pipeline::load(dir)?,
        None => Pipeline::bundled()?,
    };
    let load_s = started.elapsed().as_secs_f64();
    let query = Query { input: &a.input, task: a.task, partial: a.partial.then_some(a.view_seed), seed: a.seed, log: a.log.as_deref() };
    let (run, mut doc) = grasp_file(&pipeline, &query)?;
    doc["timings_s"]["load"] = json!(load_s);
    doc["timings_s"]["total"] = json!(started.elapsed().as_secs_f64());
    if a.json {
        print_json(&doc);
    } else {
        print_summary(&doc);
    }
    match run.grasp() {
        Some(_) => Ok(()),
        None => Err(CliError::NoGrasp(run.reason())),
    }
}

/// Observes the file, runs the pipeline with settling, writes the log if asked, and returns the
/// run with its JSON document (`timings_s.total` covers observation to log, not loading).
pub fn grasp_file(pipeline: &Pipeline, q: &Query<'_>) -> Result<(GraspRun, Value), CliError> {
    let started = Instant::now();
    let shell = pipeline.config().shell_voxel;
    let observation = if is_mesh_file(q.input)? {
        let view = match q.partial {
            Some(view_seed) => View::Partial { view_seed },
            None => View::Full { points: 30_000, seed: q.seed },
        };
        Observation::of_mesh(&load_mesh(q.input)?, view, shell)?
    } else if q.partial.is_some() {
        return Err(CliError::Usage(format!("--partial needs a mesh to render; {} is a point cloud", q.input.display())));
    } else {
        Observation::of_cloud(load_point_cloud(q.input)?, shell)?
    };
    let observe_s = started.elapsed().as_secs_f64();

    let run = pipeline.grasp(&observation, q.task, q.seed)?;

    let clock = Instant::now();
    if let Some(path) = q.log {
        let mut log = McapLogger::create(path)?;
        log_run(&mut log, &observation, &run, &pipeline.robot().sdh)?;
        log.finish()?;
    }
    let log_s = clock.elapsed().as_secs_f64();
    let timings = json!({
        "load": 0.0, "observe": observe_s, "voxelize": run.timings.voxelize_s, "detect": run.timings.detect_s,
        "classify": run.timings.classify_s, "constraints": run.timings.constraints_s, "plan": run.timings.plan_s,
        "settle": run.timings.settle_s, "log": log_s, "total": started.elapsed().as_secs_f64(),
    });
    let doc = document(q, &run, timings);
    Ok((run, doc))
}

fn document(q: &Query<'_>, run: &GraspRun, timings: Value) -> Value {
    let c = &run.classification;
    let g = run.grasp();
    let v3 = |v: &nalgebra::Vector3<f64>| json!([v.x, v.y, v.z]);
    let grasp = g.map(|g| {
        let q = g.palm_pose.rotation.quaternion();
        json!({
            "joints_rad": g.joints.to_array(),
            "joint_names": ["swivel", "finger1_proximal", "finger1_distal", "finger2_proximal", "finger2_distal", "thumb_proximal", "thumb_distal"],
            "palm_position_m": v3(&g.palm_pose.translation.vector),
            "palm_quaternion_xyzw": [q.i, q.j, q.k, q.w],
            "approach": v3(&g.approach.into_inner()),
            "contacts": g.targets.iter().zip(g.contacts).map(|(t, i)| json!({"point_index": run.planner_points[i], "position_m": v3(&t.position.coords), "normal": v3(&t.normal.into_inner())})).collect::<Vec<_>>(),
            "ik_residual_m": g.residual,
            "objective": g.objective,
            "arm_joints_rad": g.arm.joints,
        })
    });
    json!({
        "version": GRASP_JSON_VERSION,
        "input": q.input,
        "task": q.task.name(),
        "partial": q.partial.is_some(),
        "view_seed": q.partial,
        "seed": q.seed,
        "found": g.is_some(),
        "reason": run.reason(),
        "class": c.class.name(),
        "class_probability": c.class_probabilities[c.class.index()],
        "orientation_bin": c.orientation.index(),
        "orientation_deg": c.orientation.index() as f64 * 10.0,
        "affordance_threshold": run.epsilon,
        "afforded_points": run.affords.iter().filter(|&&x| x).count(),
        "allowed_points": run.allowed.iter().filter(|&&x| x).count(),
        "planner_points": run.planner_points.len(),
        "epsilon": g.map(|g| g.epsilon),
        "contacts_in_allowed_region": run.contacts_in_allowed_region(),
        "approach_error_deg": run.approach_error_deg(),
        "arm_reachable": g.map(|g| g.arm.reachable),
        "grasp": grasp,
        "settle": run.settle.as_ref().map(|s| json!({
            "success": s.success, "drift_m": s.drift_m, "rotation_deg": s.rotation_deg,
            "fingers_in_contact": s.fingers_in_contact, "object_mass_kg": s.object_mass_kg, "phases": s.phases,
        })),
        "log": q.log,
        "timings_s": timings,
    })
}

pub fn print_summary(d: &Value) {
    let f = |v: &Value, digits: usize| v.as_f64().map_or("–".to_string(), |x| format!("{x:.digits$}"));
    println!(
        "class {} (p = {}), orientation bin {} ({}°)",
        d["class"].as_str().unwrap_or("?"),
        f(&d["class_probability"], 2),
        d["orientation_bin"],
        d["orientation_deg"]
    );
    println!(
        "O_t: {} of {} planner points allowed ({} afford {})",
        d["allowed_points"],
        d["planner_points"],
        d["afforded_points"],
        d["task"].as_str().unwrap_or("?")
    );
    if d["found"].as_bool() == Some(true) {
        println!(
            "grasp: ε = {}, approach error {}°, contacts in O_t: {}, arm reachable: {}",
            f(&d["epsilon"], 4),
            f(&d["approach_error_deg"], 1),
            d["contacts_in_allowed_region"],
            d["arm_reachable"]
        );
        let s = &d["settle"];
        println!(
            "settling: {} (drift {} mm, rotation {}°)",
            if s["success"].as_bool() == Some(true) { "held" } else { "dropped" },
            f(&(s["drift_m"].as_f64().unwrap_or(f64::NAN) * 1e3).into(), 1),
            f(&s["rotation_deg"], 1)
        );
    } else {
        println!("no grasp: {}", d["reason"].as_str().unwrap_or("?"));
    }
    let t = &d["timings_s"];
    let stages = ["load", "observe", "voxelize", "detect", "classify", "constraints", "plan", "settle", "log"];
    let parts: Vec<String> = stages.iter().map(|s| format!("{s} {}", f(&t[*s], 3))).collect();
    println!("time: {} s ({})", f(&t["total"], 2), parts.join(", "));
}
