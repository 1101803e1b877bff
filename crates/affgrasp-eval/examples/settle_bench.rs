//! Measures `settle` on planned grasps: the generated benchmark scenes (every class/task pair
//! with ψ defined, several orientation bins) and, when `../shared/meshes` beside the repository
//! (or the folder in `AFFGRASP_MESHES`) is there, the real scanned meshes planned without task
//! constraints. For the real meshes it also times the setup alone (decomposition and world,
//! measured as a run whose phases last one step each).
//!
//! `cargo run --release -p affgrasp-eval --example settle_bench`
//!
//! A few parameters can be overridden for comparisons: `IT` (solver iterations), `DT` (step),
//! `ARM` (joint armature), `G` (gravity), `SA` (shake amplitude), `V=1` prints every phase.
use affgrasp_constraints::afforded_tasks;
use affgrasp_core::{ObjectClass, OrientationBin};
use affgrasp_eval::scenes::scene;
use affgrasp_geometry::{rotate_about_z, sample_surface, TriMesh};
use affgrasp_planner::{plan, Grasp, GraspProblem, PlannerParams, PlannerRobot};
use affgrasp_sim::{settle, SettleParams, SettleReport};
use std::time::Instant;

fn env(key: &str, default: f64) -> f64 {
    std::env::var(key).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

fn run(label: &str, robot: &PlannerRobot, mesh: &TriMesh, g: &Grasp, params: &SettleParams, times: &mut Vec<f64>) -> SettleReport {
    let t = Instant::now();
    let r = settle(&robot.sdh, mesh, &g.palm_pose, &g.joints, params).expect("settle");
    let s = t.elapsed().as_secs_f64();
    times.push(s);
    println!(
        "{label:<40} success {:<5} drift {:.4} m rot {:5.1}° contacts {} forces {:?} N mass {:.3} kg parts {:2} ε {:.3} pad clearance {:+.4} {:.3} s",
        r.success,
        r.drift_m,
        r.rotation_deg,
        r.fingers_in_contact,
        r.finger_forces_n.map(|f| (f * 10.0).round() / 10.0),
        r.object_mass_kg,
        r.convex_parts,
        g.epsilon,
        g.pad_clearance,
        s
    );
    if env("V", 0.0) > 0.0 {
        for p in &r.phases {
            println!(
                "    {:<11} held {:<5} drift {:.4} (max {:.4}) rot {:5.1} (max {:5.1})",
                p.name, p.held, p.drift_m, p.max_drift_m, p.rotation_deg, p.max_rotation_deg
            );
        }
    }
    r
}

fn summary(what: &str, reports: &[SettleReport], times: &mut [f64]) {
    times.sort_by(f64::total_cmp);
    let ok = reports.iter().filter(|r| r.success).count();
    let median = times.get(times.len() / 2).copied().unwrap_or(0.0);
    let max = times.last().copied().unwrap_or(0.0);
    println!("{what}: {ok}/{} held; settle time median {median:.3} s, max {max:.3} s", reports.len());
}

fn main() {
    let robot = PlannerRobot::new().expect("robot");
    let defaults = SettleParams::default();
    let params = SettleParams {
        solver_iterations: env("IT", defaults.solver_iterations as f64) as usize,
        timestep_s: env("DT", defaults.timestep_s),
        joint_armature: env("ARM", defaults.joint_armature),
        gravity: env("G", defaults.gravity),
        shake_amplitude_m: env("SA", defaults.shake_amplitude_m),
        ..defaults
    };
    let planner = PlannerParams::default();
    let (mut reports, mut times) = (Vec::new(), Vec::new());
    for class in ObjectClass::ALL {
        for task in afforded_tasks(class) {
            for b in [3, 12, 21, 30] {
                let bin = OrientationBin::new(b).expect("bin");
                let s = scene(class, task, 0, bin, 1024, 30.0).expect("scene");
                let mesh = rotate_about_z(&affgrasp_synth::generate(class, 0).expect("synth").mesh, bin.angle_rad());
                let label = format!("{} {} bin {b}", class.name(), task.name());
                match plan(&s.problem, &planner, &robot).expect("plan").outcome.grasp() {
                    Some(g) => reports.push(run(&label, &robot, &mesh, g, &params, &mut times)),
                    None => println!("{label:<40} no grasp planned"),
                }
            }
        }
    }
    summary("generated scenes", &reports, &mut times);

    let dir = std::env::var("AFFGRASP_MESHES").unwrap_or_else(|_| concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/meshes").into());
    let dir = std::path::PathBuf::from(dir);
    let Ok(manifest) = affgrasp_eval::real_meshes::read_manifest(&dir) else { return };
    let files: Vec<_> = manifest.iter().map(|entry| dir.join(&entry.file)).collect();
    let (mut reports, mut times, mut setup) = (Vec::new(), Vec::new(), Vec::new());
    for file in files {
        let mesh = affgrasp_geometry::io::load_mesh(&file).expect("mesh");
        let samples = sample_surface(&mesh, 1024, 0).expect("samples");
        let points = samples.cloud.points().to_vec();
        let normals = samples.cloud.normals().expect("normals").to_vec();
        let allowed = vec![true; points.len()];
        let problem = GraspProblem::new(points, normals, allowed, None, mesh.clone()).expect("problem");
        let label =
            format!("{} ({} faces)", file.file_name().map_or(String::new(), |n| n.to_string_lossy().into_owned()), mesh.faces().len());
        match plan(&problem, &planner, &robot).expect("plan").outcome.grasp() {
            Some(g) => {
                reports.push(run(&label, &robot, &mesh, g, &params, &mut times));
                let dt = params.timestep_s;
                let setup_only = SettleParams { close_s: dt, squeeze_s: dt, settle_s: dt, hold_s: dt, shake_s: dt, ..params };
                let t = Instant::now();
                settle(&robot.sdh, &mesh, &g.palm_pose, &g.joints, &setup_only).expect("setup");
                setup.push(t.elapsed().as_secs_f64());
            }
            None => println!("{label:<40} no grasp planned"),
        }
    }
    summary("real meshes", &reports, &mut times);
    setup.sort_by(f64::total_cmp);
    if let (Some(median), Some(max)) = (setup.get(setup.len() / 2), setup.last()) {
        println!("real meshes: setup (decomposition + world) median {median:.3} s, max {max:.3} s");
    }
}
