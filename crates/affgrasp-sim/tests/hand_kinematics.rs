//! The simulated hand follows the URDF: at t = 0 every link sits where the model puts it with the
//! fingers open, and after an unobstructed close every link sits at the planned configuration
//! plus the squeeze (so axes, signs, origins and finger 2's mimic swivel are right).

use affgrasp_geometry::TriMesh;
use affgrasp_robot::{Finger, HandJoints, Sdh};
use affgrasp_sim::{settle, SettleParams};
use nalgebra::{Isometry3, Vector3};

/// A 4 cm cube at the origin.
fn cube() -> TriMesh {
    TriMesh::cuboid([0.02; 3]).unwrap()
}

/// The largest translation (m) and rotation (rad) between paired poses; both lists must pair up.
fn max_error(a: &[Isometry3<f64>], b: &[Isometry3<f64>]) -> (f64, f64) {
    assert!(!a.is_empty() && a.len() == b.len(), "{} poses against {}", a.len(), b.len());
    a.iter().zip(b).fold((0.0, 0.0), |(t, r), (x, y)| {
        (t.max((x.translation.vector - y.translation.vector).norm()), r.max(x.rotation.angle_to(&y.rotation)))
    })
}

#[test]
fn links_start_open_and_close_onto_the_planned_configuration() {
    let sdh = Sdh::new().unwrap();
    // Far from the cube, so nothing stops the fingers.
    let palm = Isometry3::new(Vector3::new(1.0, 0.5, 0.3), Vector3::new(0.3, -0.2, 0.4));
    let joints = HandJoints { swivel: 0.6, flexion: [[0.2, 0.5], [-0.3, 0.7], [0.4, 0.1]] };
    let params = SettleParams { frame_interval_s: SettleParams::default().timestep_s, ..SettleParams::default() };
    let report = settle(&sdh, &cube(), &palm, &joints, &params).unwrap();
    let poses = |k: usize| report.frames[k].links.iter().map(|l| l.pose).collect::<Vec<_>>();
    let names: Vec<_> = report.frames[0].links.iter().map(|l| l.name.as_str()).collect();
    let model_names: Vec<_> = sdh.model().links().iter().map(|l| l.name.as_str()).collect();
    assert_eq!(names, model_names);

    let mut open = joints;
    for finger in Finger::ALL {
        let limits = sdh.flexion_limits(finger);
        open.flexion[finger.index()] = [limits[0].lower, limits[1].lower];
    }
    let (t, r) = max_error(&poses(0), &sdh.link_poses(&palm, &open).unwrap());
    assert!(t < 1e-5 && r < 1e-5, "open: {t} m, {r} rad");

    let mut squeezed = joints;
    for f in &mut squeezed.flexion {
        for v in f.iter_mut() {
            *v += params.squeeze_rad;
        }
    }
    let close_steps = ((params.close_s + params.squeeze_s + params.settle_s) / params.timestep_s).round() as usize;
    let (t, r) = max_error(&poses(close_steps), &sdh.link_poses(&palm, &squeezed).unwrap());
    assert!(t < 1e-3 && r < 0.01, "closed: {t} m, {r} rad");
    assert_eq!(report.fingers_in_contact, 0);
    // The palm never leaves T before the shake.
    let palm_index = sdh.model().root();
    let (t, r) = max_error(&[report.frames[close_steps].links[palm_index].pose], &[palm]);
    assert!(t < 1e-5 && r < 1e-5, "palm moved: {t} m, {r} rad");
}
