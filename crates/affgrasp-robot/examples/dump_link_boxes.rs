//! Writes the world-frame corners of every collision primitive's bounding box for a few robot
//! configurations, as JSON on stdout, for `docs/robots/render.py`:
//!
//!     cargo run -p affgrasp-robot --example dump_link_boxes > docs/robots/link_boxes.json

use affgrasp_robot::{HandJoints, Kr5Arm, Sdh};
use nalgebra::Isometry3;

fn boxes(model: &affgrasp_robot::KinematicModel, poses: &[Isometry3<f64>]) -> String {
    let mut items = Vec::new();
    for (link, pose) in model.links().iter().zip(poses) {
        for shape in &link.collision {
            let corners: Vec<String> = shape
                .box_corners()
                .iter()
                .map(|c| {
                    let w = pose * c;
                    format!("[{:.5},{:.5},{:.5}]", w.x, w.y, w.z)
                })
                .collect();
            items.push(format!("{{\"link\":\"{}\",\"corners\":[{}]}}", link.name, corners.join(",")));
        }
    }
    format!("[{}]", items.join(","))
}

fn main() {
    let sdh = Sdh::new().expect("bundled SDH loads");
    let arm = Kr5Arm::new().expect("bundled KR5 loads");
    let mut tripod = HandJoints { swivel: std::f64::consts::FRAC_PI_3, ..Default::default() };
    for f in &mut tripod.flexion {
        *f = [0.5, 0.6];
    }
    let hand_zero = sdh.link_poses(&Isometry3::identity(), &HandJoints::default()).expect("within limits");
    let hand_tripod = sdh.link_poses(&Isometry3::identity(), &tripod).expect("within limits");
    let arm_q = [0.0, 0.3, 0.6, 0.0, 0.7, 0.0];
    let arm_poses = arm.link_poses(&arm_q, &tripod).expect("within limits");
    println!(
        "{{\"hand_zero\":{},\"hand_tripod\":{},\"arm\":{}}}",
        boxes(sdh.model(), &hand_zero),
        boxes(sdh.model(), &hand_tripod),
        boxes(arm.model(), &arm_poses)
    );
}
