//! Descriptions and settings read from files: URDF, the workcell, the affordance-threshold file,
//! the real-mesh manifest, and a depth camera's intrinsics, pose and 16-bit depth PNG.

use affgrasp_core::Task;
use affgrasp_pipeline::ThresholdFile;
use affgrasp_robot::{KinematicModel, Workcell};
use affgrasp_scene::{parse_depth_png, CameraInfo, CameraPose};
use std::path::Path;

const ORIGIN: &str = "fuzz-input";

/// The intrinsics the `depth_png` target decodes against (the seeds are this size).
pub const DEPTH_PNG_INFO: CameraInfo = CameraInfo { width: 16, height: 12, fx: 20.0, fy: 20.0, cx: 7.5, cy: 5.5, depth_scale_m: 0.001 };

fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}

pub(crate) fn urdf(data: &[u8]) {
    let Some(text) = text(data) else { return };
    if let Ok(model) = KinematicModel::from_urdf_str(text, ORIGIN) {
        // A model that loaded has a pose for every link at its limits' value nearest zero.
        let q: Vec<f64> = model.dof_limits().iter().map(|&(lo, hi)| 0f64.max(lo).min(hi)).collect();
        let poses = model.link_poses(&q).expect("a configuration within the limits is valid");
        assert_eq!(poses.len(), model.links().len(), "a pose per link");
    }
}

pub(crate) fn workcell(data: &[u8]) {
    let Some(text) = text(data) else { return };
    if let Ok(cell) = Workcell::from_json_str(text, ORIGIN) {
        assert!(cell.table_top_z().is_finite(), "a finite table height");
    }
}

pub(crate) fn threshold_file(data: &[u8]) {
    let Some(text) = text(data) else { return };
    if let Ok(file) = ThresholdFile::from_json(text, Path::new(ORIGIN)) {
        assert!(Task::ALL.iter().all(|&t| (0.0..1.0).contains(&file.epsilon.get(t))), "every ε in [0, 1)");
    }
}

pub(crate) fn manifest(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let _ = affgrasp_eval::real_meshes::parse_manifest(text, Path::new(ORIGIN));
}

pub(crate) fn camera_info(data: &[u8]) {
    let Some(text) = text(data) else { return };
    if let Ok(info) = CameraInfo::from_json(text, Path::new(ORIGIN)) {
        info.intrinsics().check().expect("loaded intrinsics are valid");
        assert!(info.depth_scale_m > 0.0, "a positive depth unit");
    }
}

pub(crate) fn camera_pose(data: &[u8]) {
    let Some(text) = text(data) else { return };
    if let Ok(pose) = CameraPose::from_json(text, Path::new(ORIGIN)) {
        let iso = pose.isometry();
        assert!(iso.translation.vector.iter().chain(iso.rotation.coords.iter()).all(|v| v.is_finite()), "a finite pose");
    }
}

pub(crate) fn depth_png(data: &[u8]) {
    if let Ok(image) = parse_depth_png(data, &DEPTH_PNG_INFO, Path::new(ORIGIN)) {
        assert_eq!(image.depth_m.len(), DEPTH_PNG_INFO.width * DEPTH_PNG_INFO.height, "a depth per pixel");
        assert!(image.depth_m.iter().all(|z| z.is_finite() && *z >= 0.0), "finite depths ≥ 0");
    }
}
