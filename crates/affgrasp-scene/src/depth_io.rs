//! Depth images on disk: a 16-bit grayscale PNG (depth units, 0 = no return), the camera's
//! intrinsics and its pose as JSON — what a ROS or librealsense recorder saves.
//!
//! `intrinsics.json`: `{"width": 640, "height": 480, "fx": 580, "fy": 580, "cx": 319.5,
//! "cy": 239.5, "depth_scale_m": 0.001}` (metres per depth unit; 1 mm when absent).
//! `camera_pose.json`: `{"position_m": [x, y, z], "quaternion_xyzw": [x, y, z, w]}`, the optical
//! frame (x right, y down, z forward) in the world (robot base) frame.

use crate::SceneError;
use affgrasp_geometry::io::write_atomically;
use affgrasp_geometry::{DepthImage, Intrinsics};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A depth camera's intrinsics and depth unit, as saved next to its images.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraInfo {
    /// Image width (pixels).
    pub width: usize,
    /// Image height (pixels).
    pub height: usize,
    /// Focal length along x (pixels).
    pub fx: f64,
    /// Focal length along y (pixels).
    pub fy: f64,
    /// Principal point x (pixels).
    pub cx: f64,
    /// Principal point y (pixels).
    pub cy: f64,
    /// Metres per depth unit.
    #[serde(default = "millimetre")]
    pub depth_scale_m: f64,
}

fn millimetre() -> f64 {
    0.001
}

impl CameraInfo {
    /// The intrinsics alone.
    pub fn intrinsics(&self) -> Intrinsics {
        Intrinsics { width: self.width, height: self.height, fx: self.fx, fy: self.fy, cx: self.cx, cy: self.cy }
    }

    /// `intrinsics` with depth in `depth_scale_m` units.
    pub fn new(intrinsics: &Intrinsics, depth_scale_m: f64) -> Self {
        let Intrinsics { width, height, fx, fy, cx, cy } = *intrinsics;
        CameraInfo { width, height, fx, fy, cx, cy, depth_scale_m }
    }

    /// Reads and checks an intrinsics file.
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        Self::from_json(&read_text(path)?, path)
    }

    /// Parses and checks an intrinsics file's text; `path` names it in error messages.
    pub fn from_json(text: &str, path: &Path) -> Result<Self, SceneError> {
        let info: CameraInfo = parse_json(text, path)?;
        info.intrinsics().check()?;
        if !(info.depth_scale_m.is_finite() && info.depth_scale_m > 0.0) {
            return Err(SceneError::Read {
                path: path.to_path_buf(),
                reason: format!("depth_scale_m {} must be positive", info.depth_scale_m),
            });
        }
        Ok(info)
    }
}

/// A camera pose as saved: the optical frame in the world frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraPose {
    /// The camera's position (metres, world frame).
    pub position_m: [f64; 3],
    /// Its orientation (x, y, z, w; normalised when read).
    pub quaternion_xyzw: [f64; 4],
}

impl CameraPose {
    /// The pose as a rigid transform (camera → world).
    pub fn isometry(&self) -> Isometry3<f64> {
        let [x, y, z, w] = self.quaternion_xyzw;
        Isometry3::from_parts(
            Translation3::from(Vector3::from(self.position_m)),
            UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)),
        )
    }

    /// `pose` as saved.
    pub fn new(pose: &Isometry3<f64>) -> Self {
        let q = pose.rotation.quaternion();
        CameraPose { position_m: pose.translation.vector.into(), quaternion_xyzw: [q.i, q.j, q.k, q.w] }
    }

    /// Reads and checks a pose file (finite, a quaternion of non-zero length).
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        Self::from_json(&read_text(path)?, path)
    }

    /// Parses and checks a pose file's text; `path` names it in error messages.
    pub fn from_json(text: &str, path: &Path) -> Result<Self, SceneError> {
        let pose: CameraPose = parse_json(text, path)?;
        let norm = pose.quaternion_xyzw.iter().map(|v| v * v).sum::<f64>().sqrt();
        if !(pose.position_m.iter().chain(&pose.quaternion_xyzw).all(|v| v.is_finite()) && norm > 1e-9) {
            return Err(SceneError::Read {
                path: path.to_path_buf(),
                reason: "the position and quaternion must be finite, the quaternion non-zero".into(),
            });
        }
        Ok(pose)
    }
}

fn read_text(path: &Path) -> Result<String, SceneError> {
    std::fs::read_to_string(path).map_err(|e| SceneError::Read { path: path.to_path_buf(), reason: e.to_string() })
}

fn parse_json<T: for<'de> Deserialize<'de>>(text: &str, path: &Path) -> Result<T, SceneError> {
    serde_json::from_str(text).map_err(|e| SceneError::Read { path: path.to_path_buf(), reason: e.to_string() })
}

/// Reads a 16-bit grayscale depth PNG whose size matches `info`.
pub fn read_depth_png(path: &Path, info: &CameraInfo) -> Result<DepthImage, SceneError> {
    let bytes = std::fs::read(path).map_err(|e| SceneError::Read { path: path.to_path_buf(), reason: e.to_string() })?;
    parse_depth_png(&bytes, info, path)
}

/// Decodes a depth PNG's bytes (see [`read_depth_png`]); `path` names the file in error messages.
pub fn parse_depth_png(bytes: &[u8], info: &CameraInfo, path: &Path) -> Result<DepthImage, SceneError> {
    let bad = |reason: String| SceneError::Read { path: path.to_path_buf(), reason };
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::IDENTITY);
    let mut reader = decoder.read_info().map_err(|e| bad(format!("not a PNG image ({e})")))?;
    let header = reader.info();
    if header.color_type != png::ColorType::Grayscale || header.bit_depth != png::BitDepth::Sixteen {
        return Err(bad(format!("a depth image is 16-bit grayscale, this one is {:?} at {:?} bits", header.color_type, header.bit_depth)));
    }
    let (w, h) = (header.width as usize, header.height as usize);
    if (w, h) != (info.width, info.height) {
        return Err(bad(format!("the image is {w} × {h} pixels, the intrinsics say {} × {}", info.width, info.height)));
    }
    let size = reader.output_buffer_size().ok_or_else(|| bad("the image is too large".into()))?;
    let mut buf = vec![0; size];
    let frame = reader.next_frame(&mut buf).map_err(|e| bad(format!("truncated or corrupt PNG ({e})")))?;
    let depth_m =
        buf[..frame.buffer_size()].chunks_exact(2).map(|b| f64::from(u16::from_be_bytes([b[0], b[1]])) * info.depth_scale_m).collect();
    Ok(DepthImage { width: w, height: h, depth_m })
}

/// Writes `image` as a 16-bit grayscale PNG in `depth_scale_m` units (depths beyond 65535 units
/// are refused; no return stays 0).
pub fn write_depth_png(path: &Path, image: &DepthImage, depth_scale_m: f64) -> Result<(), SceneError> {
    let bad = |reason: String| SceneError::Write { path: path.to_path_buf(), reason };
    let mut data = Vec::with_capacity(image.depth_m.len() * 2);
    for &z in &image.depth_m {
        let units = (z / depth_scale_m).round();
        if !(0.0..=f64::from(u16::MAX)).contains(&units) {
            return Err(bad(format!("depth {z} m does not fit 16 bits of {depth_scale_m} m")));
        }
        data.extend_from_slice(&(units as u16).to_be_bytes());
    }
    let mut png_bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut png_bytes, image.width as u32, image.height as u32);
    encoder.set_color(png::ColorType::Grayscale);
    encoder.set_depth(png::BitDepth::Sixteen);
    let mut writer = encoder.write_header().map_err(|e| bad(e.to_string()))?;
    writer.write_image_data(&data).map_err(|e| bad(e.to_string()))?;
    writer.finish().map_err(|e| bad(e.to_string()))?;
    write_atomically(path, &png_bytes).map_err(|e| bad(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_depth_image_round_trips_through_png_at_millimetres() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("d.png");
        let image = DepthImage { width: 3, height: 2, depth_m: vec![0.0, 0.5, 0.7504, 1.0, 0.0, 2.25] };
        write_depth_png(&path, &image, 0.001).unwrap();
        let info = CameraInfo { width: 3, height: 2, fx: 1.0, fy: 1.0, cx: 1.0, cy: 1.0, depth_scale_m: 0.001 };
        let back = read_depth_png(&path, &info).unwrap();
        let expected = [0.0, 0.5, 0.750, 1.0, 0.0, 2.25];
        assert!(back.depth_m.iter().zip(expected).all(|(a, b)| (a - b).abs() < 1e-9), "{:?}", back.depth_m);
        let wrong = CameraInfo { width: 4, ..info };
        assert!(matches!(read_depth_png(&path, &wrong), Err(SceneError::Read { .. })));
    }

    #[test]
    fn bad_camera_files_are_refused_with_the_file_named() {
        let dir = tempfile::tempdir().unwrap();
        let pose = dir.path().join("pose.json");
        std::fs::write(&pose, r#"{"position_m": [0, 0, 1], "quaternion_xyzw": [0, 0, 0, 0]}"#).unwrap();
        let err = CameraPose::load(&pose).unwrap_err().to_string();
        assert!(err.contains("pose.json") && err.contains("quaternion"), "{err}");
        let info = dir.path().join("info.json");
        std::fs::write(&info, r#"{"width": 0, "height": 480, "fx": 580, "fy": 580, "cx": 1, "cy": 1}"#).unwrap();
        assert!(CameraInfo::load(&info).is_err());
        std::fs::write(&info, r#"{"width": 640, "height": 480, "fx": 580, "fy": 580, "cx": 1, "cy": 1}"#).unwrap();
        assert_eq!(CameraInfo::load(&info).unwrap().depth_scale_m, 0.001);
        let png = dir.path().join("x.png");
        std::fs::write(&png, b"not a png").unwrap();
        assert!(read_depth_png(&png, &CameraInfo::load(&info).unwrap()).unwrap_err().to_string().contains("x.png"));
    }
}
