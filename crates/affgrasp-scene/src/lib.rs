#![doc = include_str!("../README.md")]

mod depth_io;
mod error;
mod footprint;
mod plane;
mod render;
mod segment;

pub use depth_io::{parse_depth_png, read_depth_png, write_depth_png, CameraInfo, CameraPose};
pub use error::SceneError;
pub use plane::{find_table, PlaneParams, TablePlane};
pub use render::{render_table_scene, segmentation_iou, CameraView, RenderedScene, TableTop};
pub use segment::{objects_on_table, pick_object, Cluster, Pick, SegmentParams};

use affgrasp_geometry::Point;

/// How a scene is split into table and objects.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SceneParams {
    /// The table's search.
    pub plane: PlaneParams,
    /// The objects' cut.
    pub segment: SegmentParams,
}

/// A scene split into its table and the objects on it, one of them picked.
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentedScene {
    /// The table.
    pub plane: TablePlane,
    /// Every object on it, largest first.
    pub clusters: Vec<Cluster>,
    /// The index of the picked one in [`Self::clusters`].
    pub picked: usize,
}

impl SegmentedScene {
    /// The picked object.
    pub fn object(&self) -> &Cluster {
        &self.clusters[self.picked]
    }

    /// The table's height under the picked object's centroid (metres, world frame).
    pub fn table_z_m(&self) -> f64 {
        let c = self.object().centroid;
        self.plane.z_at(c.x, c.y)
    }
}

/// Finds the table of `points` (world frame, z up), the objects on it, and the one `pick` names.
/// Deterministic in `seed`.
pub fn segment_scene(points: &[Point], params: &SceneParams, pick: Pick, seed: u64) -> Result<SegmentedScene, SceneError> {
    if let Some(index) = points.iter().position(|p| !p.coords.iter().all(|c| c.is_finite())) {
        return Err(affgrasp_geometry::GeometryError::NonFinite { what: "scene points", index }.into());
    }
    let plane = find_table(points, &params.plane, seed)?;
    let clusters = objects_on_table(points, &plane, &params.segment)?;
    let chosen = pick_object(&clusters, pick);
    let picked = clusters.iter().position(|c| std::ptr::eq(c, chosen)).unwrap_or(0);
    Ok(SegmentedScene { plane, clusters, picked })
}
