//! Times `settle` against `settle_on_table` on the same top-down pinch of a 3 × 10 × 6 cm box
//! (the grasp of `tests/table.rs`) and prints both outcomes.
//!
//! `cargo run --release -p affgrasp-sim --example table_timing`

use affgrasp_geometry::TriMesh;
use affgrasp_robot::{HandJoints, Opening, Sdh};
use affgrasp_sim::{settle, settle_on_table, SettleParams, TableGrasp};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use std::time::Instant;

fn main() {
    let sdh = Sdh::new().expect("the bundled SDH");
    let mesh = TriMesh::cuboid([0.015, 0.05, 0.03]).expect("a box");
    // Palm z (the approach axis) down, pads at the box's mid-height, fingers nearly straight.
    let down = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    let palm = Isometry3::from_parts(Translation3::new(0.0095, 0.0, 0.2315), down);
    let joints = HandJoints { swivel: 0.0, flexion: [[-0.0116, 0.0116]; 3] };
    let table =
        TableGrasp { table_z: mesh.aabb().0.z, pregrasp_palm_pose: Translation3::new(0.0, 0.0, 0.1) * palm, opening: Opening::Full };
    let params = SettleParams::default();
    let runs = 5;
    for name in ["settle", "settle_on_table"] {
        let mut times = Vec::new();
        let mut last = None;
        for _ in 0..runs {
            let started = Instant::now();
            let report = match name {
                "settle" => settle(&sdh, &mesh, &palm, &joints, &params),
                _ => settle_on_table(&sdh, &mesh, &palm, &joints, &table, &params),
            }
            .expect("valid inputs");
            times.push(started.elapsed().as_secs_f64());
            last = Some(report);
        }
        times.sort_by(f64::total_cmp);
        let report = last.expect("at least one run");
        println!(
            "{name}: {} steps, median {:.3} s, min {:.3} s over {runs} runs; success {}, fingers {}, drift {:.4} m, rotation {:.2}°, lift {:?}, palm below table {:?}",
            report.steps,
            times[runs / 2],
            times[0],
            report.success,
            report.fingers_in_contact,
            report.drift_m,
            report.rotation_deg,
            report.lift,
            report.palm_table_penetration_m
        );
        for p in &report.phases {
            println!(
                "  {:<13} held {:<5} drift {:.4} m (max {:.4}), rotation {:.2}° (max {:.2})",
                p.name, p.held, p.drift_m, p.max_drift_m, p.rotation_deg, p.max_rotation_deg
            );
        }
    }
}
