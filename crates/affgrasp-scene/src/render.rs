//! A table-top scene through the virtual depth camera: an object (world frame) on a table top,
//! seen from a pose looking at it, as the depth image, its cloud, and which points are the
//! object's (the ground truth of segmentation).

use crate::{CameraInfo, SceneError};
use affgrasp_geometry::{look_at, render_depth, DepthImage, Intrinsics, Point, SensorNoise, TriMesh};
use nalgebra::Isometry3;

/// The table's top face (world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableTop {
    /// Centre of the top face (metres).
    pub center_xy_m: [f64; 2],
    /// Edge lengths along x and y (metres).
    pub size_xy_m: [f64; 2],
    /// Height (metres).
    pub top_z_m: f64,
}

impl TableTop {
    fn mesh(&self) -> Result<TriMesh, SceneError> {
        let ([cx, cy], [sx, sy], z) = (self.center_xy_m, self.size_xy_m, self.top_z_m);
        let (hx, hy) = (sx / 2.0, sy / 2.0);
        let v = vec![
            Point::new(cx - hx, cy - hy, z),
            Point::new(cx + hx, cy - hy, z),
            Point::new(cx + hx, cy + hy, z),
            Point::new(cx - hx, cy + hy, z),
        ];
        Ok(TriMesh::new(v, vec![[0, 1, 2], [0, 2, 3]])?)
    }
}

/// Where the camera looks at the object from: its centroid at `distance_m`, `elevation_deg` above
/// the horizontal, `azimuth_deg` about +z (0: from +x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraView {
    /// Metres from the object's bounding-box centre.
    pub distance_m: f64,
    /// Degrees above the horizontal.
    pub elevation_deg: f64,
    /// Degrees about +z.
    pub azimuth_deg: f64,
}

/// A rendered scene.
#[derive(Debug, Clone)]
pub struct RenderedScene {
    /// The depth image.
    pub image: DepthImage,
    /// Its intrinsics (depth unit 1 mm).
    pub info: CameraInfo,
    /// The camera's pose (camera → world).
    pub pose: Isometry3<f64>,
    /// The cloud of every pixel with a return (world frame).
    pub points: Vec<Point>,
    /// Per point: its pixel's ray hit the object first.
    pub on_object: Vec<bool>,
}

/// Renders `object` (world frame) on `table` seen from `view` with `intrinsics` and `noise`.
/// Deterministic in `seed`.
pub fn render_table_scene(
    object: &TriMesh,
    table: &TableTop,
    view: &CameraView,
    intrinsics: &Intrinsics,
    noise: &SensorNoise,
    seed: u64,
) -> Result<RenderedScene, SceneError> {
    let (lo, hi) = object.aabb();
    let pose = look_at(&nalgebra::center(&lo, &hi), view.distance_m, view.elevation_deg, view.azimuth_deg)?;
    let table_mesh = table.mesh()?;
    let render = render_depth(&[object, &table_mesh], intrinsics, &pose, noise, seed)?;
    let (points, pixels) = render.image.to_cloud(intrinsics, &pose);
    let on_object = pixels.iter().map(|&i| render.hit_surface[i] == Some(0)).collect();
    Ok(RenderedScene { image: render.image, info: CameraInfo::new(intrinsics, 0.001), pose, points, on_object })
}

/// Intersection over union of a segmentation (`picked`: indices of the points) against the truth
/// (`on_object` per point).
pub fn segmentation_iou(picked: &[usize], on_object: &[bool]) -> f64 {
    let mut chosen = vec![false; on_object.len()];
    for &i in picked.iter().filter(|&&i| i < on_object.len()) {
        chosen[i] = true;
    }
    let both = chosen.iter().zip(on_object).filter(|(a, b)| **a && **b).count();
    let either = chosen.iter().zip(on_object).filter(|(a, b)| **a || **b).count();
    if either == 0 {
        1.0
    } else {
        both as f64 / either as f64
    }
}
