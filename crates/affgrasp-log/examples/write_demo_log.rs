//! Writes a small but complete grasp-run log: a generated mug's surface points with per-task score
//! fields, its 50³ voxel grid, the approach direction and cone D, the class, planner progress, a
//! hand's link frames and a few steps of the object settling. The scores, planner values and hand
//! poses are illustrative stand-ins for the later pipeline stages, not outputs of them.
//!
//! Usage: `cargo run -p affgrasp-log --example write_demo_log -- OUT.mcap`

use affgrasp_core::{ObjectClass, OrientationBin, Task};
use affgrasp_geometry::sample_surface;
use affgrasp_log::*;
use affgrasp_voxel::{voxelize, GRID};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

const STEP_NS: u64 = 100_000_000;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args().nth(1).ok_or("usage: write_demo_log OUT.mcap")?;
    let object = affgrasp_synth::generate(ObjectClass::Mug, 7)?;
    let samples = sample_surface(&object.mesh, 2000, 7)?;
    let points = samples.cloud.points();
    let affordances = object.face_affordances();
    // Fake per-task scores: 1 on points whose face carries that task's affordance, else 0.
    let scores: Vec<(String, Vec<f64>)> = Task::ALL
        .iter()
        .map(|task| {
            let s = samples.faces.iter().map(|&f| f64::from(u8::from(affordances[f as usize] == task.affordance()))).collect();
            (format!("score_{}", task.name()), s)
        })
        .collect();
    let fields: Vec<(&str, &[f64])> = scores.iter().map(|(n, s)| (n.as_str(), s.as_slice())).collect();

    let mut log = McapLogger::create(&out)?;
    log.log_point_cloud("/object/points", 0, "object", points, &fields)?;

    let vox = voxelize(&samples.cloud)?;
    let layout = VoxelGridLayout {
        corner: Isometry3::translation(vox.transform.origin.x, vox.transform.origin.y, vox.transform.origin.z),
        cell_size: Vector3::repeat(vox.transform.voxel_size),
        dims: [GRID; 3],
    };
    let mut occupancy = vec![0.0; layout.cell_count()];
    for v in vox.grid.occupied() {
        occupancy[layout.index(v)] = 1.0;
    }
    log.log_voxel_grid("/object/voxels", 0, "object", &layout, &[("occupancy", &occupancy)])?;

    log.log_classification(
        "/detect/classification",
        STEP_NS,
        &Classification {
            class: ObjectClass::Mug,
            class_scores: ObjectClass::ALL.iter().map(|c| if *c == ObjectClass::Mug { 0.91 } else { 0.01 }).collect(),
            orientation: OrientationBin::new(0)?,
        },
    )?;

    let top = Point3::new(0.0, 0.0, 0.15);
    let down = Vector3::new(0.0, 0.0, -0.1);
    let approach = SceneEntity {
        id: "approach".into(),
        frame_id: "object".into(),
        arrows: vec![Arrow {
            tail: top,
            direction: down,
            shaft_diameter: 0.004,
            head_length: 0.02,
            head_diameter: 0.01,
            color: Color::rgb(1.0, 0.5, 0.0),
        }],
        lines: vec![Polyline::cone(top, down, 0.35, 0.08, 16, 0.001, Color { r: 1.0, g: 0.5, b: 0.0, a: 0.5 })?],
        labels: vec![Label {
            position: top + Vector3::new(0.0, 0.0, 0.02),
            text: "approach a, cone D".into(),
            font_size: 0.01,
            color: Color::rgb(1.0, 1.0, 1.0),
        }],
        ..SceneEntity::default()
    };
    log.log_scene("/constraints/approach", STEP_NS, &[approach])?;

    for i in 0..5u64 {
        let best = 0.02 * (1.0 - 0.5f64.powi(i as i32 + 1));
        log.log_planner_progress(
            "/planner/progress",
            2 * STEP_NS + i * STEP_NS,
            &PlannerProgress { iteration: i, best_objective: best, best_quality: best * 0.8, evaluations: 50 * (i + 1) },
        )?;
    }

    let palm = Isometry3::from_parts(Translation3::new(0.0, 0.0, 0.12), UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0));
    let finger = |y: f64| Isometry3::translation(0.0, y, 0.05);
    let hand = [
        FrameTransform { parent: "world".into(), child: "object".into(), pose: Isometry3::identity() },
        FrameTransform { parent: "object".into(), child: "sdh_palm".into(), pose: palm },
        FrameTransform { parent: "sdh_palm".into(), child: "sdh_finger_1".into(), pose: finger(0.033) },
        FrameTransform { parent: "sdh_palm".into(), child: "sdh_finger_2".into(), pose: finger(-0.033) },
    ];
    log.log_frame_transforms("/tf", 7 * STEP_NS, &hand)?;

    // Settling: the object drops 5 mm onto the table while tilting slightly.
    for step in 0..5u64 {
        let f = step as f64 / 4.0;
        let pose = Isometry3::from_parts(
            Translation3::new(0.0, 0.0, 0.005 * (1.0 - f)),
            UnitQuaternion::from_euler_angles(0.02 * (1.0 - f), 0.0, 0.0),
        );
        let t = 8 * STEP_NS + step * STEP_NS;
        log.log_frame_transforms("/tf", t, &[FrameTransform { parent: "world".into(), child: "object".into(), pose }])?;
        let body = SceneEntity {
            id: "settling_body".into(),
            frame_id: "object".into(),
            cuboids: vec![Cuboid {
                pose: Isometry3::identity(),
                size: Vector3::new(0.08, 0.08, 0.1),
                color: Color { r: 0.3, g: 0.6, b: 1.0, a: 0.3 },
            }],
            ..SceneEntity::default()
        };
        log.log_scene("/sim/settling", t, &[body])?;
    }
    log.save()?;
    Ok(())
}
