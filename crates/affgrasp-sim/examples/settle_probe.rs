//! Plans grasps on generated benchmark scenes and settles them, printing the reports and times.
use affgrasp_constraints::afforded_tasks;
use affgrasp_core::{ObjectClass, OrientationBin};
use affgrasp_planner::bench::scene;
use affgrasp_planner::{plan, PlannerParams, PlannerRobot};
use affgrasp_sim::{settle, SettleParams};
use std::time::Instant;

fn main() {
    let robot = PlannerRobot::new().unwrap();
    let mut params = SettleParams::default();
    let env = |k: &str, d: f64| std::env::var(k).ok().and_then(|v| v.parse().ok()).unwrap_or(d);
    params.finger_stiffness = env("K", params.finger_stiffness);
    params.finger_damping = env("D", params.finger_damping);
    params.finger_max_torque = env("TMAX", params.finger_max_torque);
    params.squeeze_rad = env("SQ", params.squeeze_rad);
    params.open_rad = env("OPEN", params.open_rad);
    params.timestep_s = env("DT", params.timestep_s);
    params.solver_iterations = env("IT", params.solver_iterations as f64) as usize;
    params.shake_amplitude_m = env("SA", params.shake_amplitude_m);
    params.close_damping = env("CD", params.close_damping);
    params.max_drift_m = env("MD", params.max_drift_m);
    params.max_rotation_deg = env("MR", params.max_rotation_deg);
    params.hold_s = env("HOLD", params.hold_s);
    params.gravity = env("G", params.gravity);
    params.shake_amplitude_m = env("SA", params.shake_amplitude_m);
    let verbose = env("V", 1.0) > 0.0;
    for class in ObjectClass::ALL {
        for task in afforded_tasks(class) {
            let bin = OrientationBin::new(3).unwrap();
            let s = scene(class, task, 0, bin, 1024, 30.0).unwrap();
            let mesh = affgrasp_geometry::rotate_about_z(&affgrasp_synth::generate(class, 0).unwrap().mesh, bin.angle_rad());
            let report = plan(&s.problem, &PlannerParams::default(), &robot).unwrap();
            let Some(g) = report.outcome.grasp() else { println!("{} {}: no grasp", class.name(), task.name()); continue };
            let t = Instant::now();
            let r = settle(&robot.sdh, &mesh, &g.palm_pose, &g.joints, &params).unwrap();
            let el = t.elapsed().as_secs_f64();
            println!("{:>12} {:>8}: success {} drift {:.4} rot {:.1} contacts {} forces {:?} mass {:.3} parts {} eps {:.3} {:.3}s", class.name(), task.name(), r.success, r.drift_m, r.rotation_deg, r.fingers_in_contact, r.finger_forces_n.map(|f| (f * 10.0).round() / 10.0), r.object_mass_kg, r.convex_parts, g.epsilon, el);
            if verbose { for p in &r.phases { println!("      {:>11} held {} drift {:.4} max {:.4} rot {:.1} max {:.1}", p.name, p.held, p.drift_m, p.max_drift_m, p.rotation_deg, p.max_rotation_deg); } }
        }
    }
}
