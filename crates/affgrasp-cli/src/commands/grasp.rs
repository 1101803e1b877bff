//! `affgrasp grasp`: the whole pipeline on one mesh or cloud file — class and orientation, O_t
//! and D, the planned grasp, its physics check, the time of every stage — and optionally an
//! MCAP log for Foxglove. Exit codes: 0 grasp found, 1 error, 2 usage, 3 no grasp.

use super::CliError;
use affgrasp::core::Task;
use affgrasp::pipeline::{GraspReport, GraspRequest, Pipeline, SceneFile, View};
use affgrasp::robot::ObjectPlacement;
use affgrasp::scene::Pick;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Mesh (.obj .stl .ply) or point cloud (.ply .xyz .npy), metres, z up, resting on the table;
    /// with --scene a scene cloud (world frame, the table in it); with --intrinsics a 16-bit depth
    /// PNG.
    input: PathBuf,
    /// The input is a scene: the table is found and the object --pick names cut out of it and
    /// grasped where it stands (see docs/sensor.md).
    #[arg(long, conflicts_with_all = ["partial", "object_pose"])]
    scene: bool,
    /// The input is a 16-bit depth PNG with these intrinsics (JSON; needs --camera-pose).
    #[arg(long, value_name = "JSON", requires = "camera_pose", conflicts_with_all = ["scene", "partial", "object_pose"])]
    intrinsics: Option<PathBuf>,
    /// The camera's pose in the world (robot base) frame (JSON), for a depth image or a scene cloud.
    #[arg(long, value_name = "JSON")]
    camera_pose: Option<PathBuf>,
    /// Which object of a scene to grasp: nearest (to the robot; the default), largest, or x,y,z
    /// (world, metres).
    #[arg(long, value_parser = parse_pick, allow_hyphen_values = true)]
    pick: Option<Pick>,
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
    /// Where the object rests on the table: x,y in metres (world = robot base frame) and the
    /// turn about z in degrees, e.g. `0.55,0.1,30`; default: the workcell's spot (0.55, 0, 0°).
    #[arg(long, value_name = "X,Y,YAW", value_parser = parse_object_pose, allow_hyphen_values = true)]
    object_pose: Option<ObjectPlacement>,
    /// The object's mass in kg (default: its density over its volume); the grasp must hold it
    /// with the SDH's finger torques, and the physics check simulates it.
    #[arg(long, value_name = "KG", conflicts_with = "density", allow_negative_numbers = true)]
    mass: Option<f64>,
    /// The object's density in kg/m³ over the volume of its convex decomposition (default 1000,
    /// see docs/sim.md).
    #[arg(long, value_name = "KG_PER_M3", allow_negative_numbers = true)]
    density: Option<f64>,
    /// Print one JSON document (see docs/grasp-json.md).
    #[arg(long)]
    json: bool,
}

fn parse_pick(text: &str) -> Result<Pick, String> {
    text.parse::<Pick>().map_err(|e| e.to_string())
}

/// `x,y,yaw` → a placement (range checks come later, from the workcell).
pub(crate) fn parse_object_pose(text: &str) -> Result<ObjectPlacement, String> {
    let values: Vec<f64> =
        text.split(',').map(|v| v.trim().parse::<f64>().map_err(|_| format!("`{v}` is not a number"))).collect::<Result<_, _>>()?;
    match values[..] {
        [x, y, yaw] => Ok(ObjectPlacement::new(x, y, yaw)),
        _ => Err(format!("expected three numbers x,y,yaw (metres, metres, degrees), got {}", values.len())),
    }
}

pub fn run(a: Args) -> Result<(), CliError> {
    let started = Instant::now();
    let mut pipeline = match &a.weights {
        Some(dir) => Pipeline::load(dir)?,
        None => Pipeline::bundled()?,
    };
    if a.mass.is_some() || a.density.is_some() {
        let mut config = pipeline.config().clone();
        config.settle.mass_kg = a.mass;
        config.settle.density = a.density.unwrap_or(config.settle.density);
        pipeline.set_config(config)?;
    }
    let load_s = started.elapsed().as_secs_f64();
    let view = if a.partial { View::Partial { view_seed: a.view_seed } } else { View::full(a.seed) };
    let request = GraspRequest { input: Some(&a.input), task: a.task, view, seed: a.seed, log: a.log.as_deref(), placement: a.object_pose };
    let scene = match (&a.intrinsics, a.scene) {
        (Some(intrinsics), _) => {
            let camera = a.camera_pose.as_deref().expect("clap requires --camera-pose with --intrinsics");
            Some(SceneFile::Depth { image: &a.input, intrinsics, camera })
        }
        (None, true) => Some(SceneFile::Cloud { path: &a.input, camera: a.camera_pose.as_deref() }),
        (None, false) if a.camera_pose.is_some() || a.pick.is_some() => {
            let flag = if a.camera_pose.is_some() { "--camera-pose" } else { "--pick" };
            return Err(CliError::Usage(format!("{flag} belongs to a scene: give --scene or --intrinsics too")));
        }
        (None, false) => None,
    };
    let (_, mut report) = match scene {
        Some(scene) => pipeline.grasp_scene_file(&request, &scene, a.pick.unwrap_or(Pick::Nearest))?,
        None => pipeline.grasp_file(&request)?,
    };
    report.timings_s.load = load_s;
    report.timings_s.total = started.elapsed().as_secs_f64();
    if a.json {
        say!("{}", report.to_json());
    } else {
        print_summary(&report)?;
    }
    if report.found {
        Ok(())
    } else {
        Err(CliError::NoGrasp(report.reason))
    }
}

/// A few lines for a person: class, O_t, the grasp and its physics check, the timings.
fn print_summary(r: &GraspReport) -> Result<(), CliError> {
    let f = |v: Option<f64>, digits: usize| v.map_or("–".to_string(), |x| format!("{x:.digits$}"));
    say!("class {} (p = {:.2}), orientation bin {} ({:.1}°)", r.class, r.class_probability, r.orientation_bin, r.orientation_deg);
    if r.class_uncertain {
        say!(
            "warning: the class is uncertain (p = {:.2}); runner-up {} (p = {:.2}): the grasp was planned for {}",
            r.class_probability,
            r.runner_up_class,
            r.runner_up_probability,
            r.class
        );
    }
    if let [read, opposite] = r.orientation_candidates.as_slice() {
        if opposite.probability >= 0.2 {
            say!(
                "orientation: {:.0}° (p = {:.2}) or turned end for end, {:.0}° (p = {:.2})",
                read.deg,
                read.probability,
                opposite.deg,
                opposite.probability
            );
        }
    }
    say!("O_t: {} of {} planner points allowed ({} afford {})", r.allowed_points, r.planner_points, r.afforded_points, r.task);
    if let Some(load) = &r.load {
        say!("object: {:.3} kg ({:.0} kg/m³ over {:.0} cm³)", load.mass_kg, load.density_kg_m3, load.volume_m3 * 1e6);
    }
    match &r.settle {
        Some(s) if r.found => {
            let yes_no = |b: Option<bool>| b.map_or("–", |x| if x { "true" } else { "false" });
            say!(
                "grasp: ε = {}, approach error {}°, contacts in O_t: {}, finger torque to hold the weight: {} % of the limits",
                f(r.epsilon, 4),
                f(r.approach_error_deg, 1),
                yes_no(r.contacts_in_allowed_region),
                f(r.grasp.as_ref().and_then(|g| g.drive_load).map(|s| s * 100.0), 0)
            );
            let arm = &r.arm;
            match (&arm.ik_branch, arm.duration_s) {
                (Some(branch), Some(duration)) => say!(
                    "arm: reached ({branch}), path {} rad, {duration:.2} s of motion, planned in {} s",
                    f(arm.path_length_rad, 2),
                    f(arm.planning_s, 3)
                ),
                _ => say!("arm: not reached: {}", arm.reason.as_deref().unwrap_or("no motion")),
            }
            let lifted = s.lift.is_some_and(|l| l.success);
            let verdict = if s.success { "held" } else { "dropped" };
            say!(
                "physics: lift {} ({} cm), protocol {verdict} (drift {:.1} mm, rotation {:.1}°)",
                if lifted { "held" } else { "failed" },
                f(s.lift.map(|l| l.raised_m * 100.0), 1),
                s.drift_m * 1e3,
                s.rotation_deg
            );
        }
        _ => say!("no grasp: {}", r.reason),
    }
    let parts: Vec<String> = r.timings_s.stages().iter().map(|(name, s)| format!("{name} {s:.3}")).collect();
    say!("time: {:.2} s ({})", r.timings_s.total, parts.join(", "));
    Ok(())
}
