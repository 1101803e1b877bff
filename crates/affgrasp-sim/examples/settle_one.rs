//! Plans and settles one generated scene (class name, task name, bin) for debugging.
use affgrasp_core::{ObjectClass, OrientationBin, Task};
use affgrasp_planner::bench::scene;
use affgrasp_planner::{plan, PlannerParams, PlannerRobot};
use affgrasp_sim::{settle, SettleParams};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let class = ObjectClass::ALL.into_iter().find(|c| c.name() == args[1]).unwrap();
    let task = Task::ALL.into_iter().find(|t| t.name() == args[2]).unwrap();
    let bin = OrientationBin::new(args[3].parse().unwrap()).unwrap();
    let robot = PlannerRobot::new().unwrap();
    let s = scene(class, task, 0, bin, 1024, 30.0).unwrap();
    let mesh = affgrasp_geometry::rotate_about_z(&affgrasp_synth::generate(class, 0).unwrap().mesh, bin.angle_rad());
    let g = plan(&s.problem, &PlannerParams::default(), &robot).unwrap().outcome.grasp().cloned().unwrap();
    println!("joints {:?}\npalm {:?}\nobject clearance {:.4} pad {:.4}", g.joints, g.palm_pose, g.object_clearance, g.pad_clearance);
    let (lo, hi) = mesh.aabb();
    println!("aabb {:?} {:?}", lo, hi);
    let r = settle(&robot.sdh, &mesh, &g.palm_pose, &g.joints, &SettleParams::default()).unwrap();
    println!("success {} drift {:.4} rot {:.1}", r.success, r.drift_m, r.rotation_deg);
}
