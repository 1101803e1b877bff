//! An object seen in a table-top scene: the scene split into its table and the objects on it
//! (`affgrasp-scene`), the picked object brought into its own frame on the table it stands on.

use crate::completion::{complete, Completion};
use crate::observation::Observation;
use crate::{voxel_shell, PipelineError};
use affgrasp_core::ObjectClass;
use affgrasp_geometry::io::load_point_cloud;
use affgrasp_geometry::{Point, PointCloud, Vector};
use affgrasp_robot::ObjectPlacement;
use affgrasp_scene::{read_depth_png, segment_scene, CameraInfo, CameraPose, Pick, SceneParams, SegmentedScene};
use serde::Serialize;
use std::path::Path;

/// A scene on disk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SceneFile<'a> {
    /// A point cloud (.ply .xyz .npy) with the table in it, world frame; `camera` names the
    /// camera's pose file (its position turns the normals), if known.
    Cloud {
        /// The cloud.
        path: &'a Path,
        /// `camera_pose.json`.
        camera: Option<&'a Path>,
    },
    /// A 16-bit depth PNG with its intrinsics and camera pose ([`affgrasp_scene`]'s formats).
    Depth {
        /// The image.
        image: &'a Path,
        /// `intrinsics.json`.
        intrinsics: &'a Path,
        /// `camera_pose.json`.
        camera: &'a Path,
    },
}

impl SceneFile<'_> {
    /// The scene's points (world frame) and the camera's position, if known.
    pub fn read(&self) -> Result<(Vec<Point>, Option<Point>), PipelineError> {
        match *self {
            SceneFile::Cloud { path, camera } => {
                let cloud = load_point_cloud(path)?;
                let camera = camera.map(CameraPose::load).transpose()?.map(|c| Point::from(c.position_m));
                Ok((cloud.points().to_vec(), camera))
            }
            SceneFile::Depth { image, intrinsics, camera } => {
                let info = CameraInfo::load(intrinsics)?;
                let pose = CameraPose::load(camera)?;
                let depth = read_depth_png(image, &info)?;
                let (points, _) = depth.to_cloud(&info.intrinsics(), &pose.isometry());
                Ok((points, Some(Point::from(pose.position_m))))
            }
        }
    }
}

/// What the scene held, as the grasp document reports it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneReport {
    /// Points in the scene.
    pub points: usize,
    /// The table top's height under the object (metres, world frame): the workcell's table for
    /// this grasp.
    pub table_z_m: f64,
    /// The table's tilt from level (degrees).
    pub table_tilt_deg: f64,
    /// Points on the table.
    pub table_points: usize,
    /// RMS distance of those points from the plane (millimetres): the sensor's noise there.
    pub table_rms_mm: f64,
    /// Objects found on the table.
    pub objects: usize,
    /// Points of the object picked.
    pub object_points: usize,
    /// Its centroid (metres, world frame).
    pub object_centroid_m: [f64; 3],
    /// How its hidden side was completed ([`Observation::completed`]; `None`: not completed).
    pub completion: Option<Completion>,
}

/// The scene a camera saw, kept for the log: every point (world frame) and its role.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneCloud {
    /// The scene's points (world frame).
    pub points: Vec<Point>,
    /// Per point: [`Self::OTHER`], [`Self::TABLE`] or [`Self::OBJECT`].
    pub roles: Vec<u8>,
    /// The table plane found: n·p = offset, n up.
    pub plane_normal: Vector,
    /// Its offset (metres).
    pub plane_offset: f64,
}

impl SceneCloud {
    /// Neither table nor the object picked (another object, or a stray point).
    pub const OTHER: u8 = 0;
    /// On the table plane.
    pub const TABLE: u8 = 1;
    /// The object picked.
    pub const OBJECT: u8 = 2;

    fn new(points: &[Point], scene: &SegmentedScene) -> Self {
        let mut roles = vec![Self::OTHER; points.len()];
        for &i in &scene.plane.inliers {
            roles[i] = Self::TABLE;
        }
        for &i in &scene.object().indices {
            roles[i] = Self::OBJECT;
        }
        SceneCloud { points: points.to_vec(), roles, plane_normal: scene.plane.normal, plane_offset: scene.plane.offset }
    }
}

impl SceneReport {
    fn new(scene: &SegmentedScene, points: usize) -> Self {
        SceneReport {
            points,
            table_z_m: scene.table_z_m(),
            table_tilt_deg: scene.plane.tilt_deg(),
            table_points: scene.plane.inliers.len(),
            table_rms_mm: scene.plane.rms_m * 1e3,
            objects: scene.clusters.len(),
            object_points: scene.object().indices.len(),
            object_centroid_m: scene.object().centroid.coords.into(),
            completion: None,
        }
    }
}

impl Observation {
    /// The observation with its hidden side completed by the symmetry of `class`
    /// ([`crate::completion`]): the cloud, its collision surface and — where that was the
    /// collision surface too — the physical one; the cloud as seen is kept for the CO-CNN
    /// ([`Self::seen_cloud`]). Unchanged when no symmetry can be found.
    pub fn completed(&self, class: ObjectClass, shell_voxel: f64) -> Result<Self, PipelineError> {
        let normals = self
            .cloud
            .normals()
            .ok_or(PipelineError::InvalidInput { name: "observation", reason: "the cloud has no normals to complete".into() })?;
        let Some(c) = complete(self.cloud.points(), normals, class) else { return Ok(self.clone()) };
        let cloud = PointCloud::with_normals(c.points, c.normals)?;
        let shell = voxel_shell(cloud.points(), shell_voxel)?;
        let source_indices = c.source.iter().map(|&i| self.source_indices.as_ref().map_or(i, |s| s[i])).collect();
        let physical_mesh = if self.physical_mesh == self.collision_mesh { shell.clone() } else { self.physical_mesh.clone() };
        let scene = self.scene.clone().map(|s| SceneReport { completion: Some(c.completion), ..s });
        Ok(Observation {
            cloud,
            collision_mesh: shell,
            physical_mesh,
            source_indices: Some(source_indices),
            scene,
            seen_cloud: Some(self.cloud.clone()),
            ..self.clone()
        })
    }

    /// The object `pick` names in a scene cloud (world frame, z up; `camera`: where the sensor
    /// was, to turn the normals towards it), seen as a bare cloud ([`Self::of_cloud`]: outliers
    /// removed, noise smoothed). Its frame has the table top at z = 0 under its centroid, which
    /// rests at world (x, y) unturned; the table top's height replaces the workcell's.
    /// `seed` drives the table's RANSAC. Also returns the segmentation (indices into `points`).
    pub fn of_scene(
        points: &[Point],
        camera: Option<&Point>,
        pick: Pick,
        shell_voxel: f64,
        seed: u64,
    ) -> Result<(Self, SegmentedScene), PipelineError> {
        let scene = segment_scene(points, &SceneParams::default(), pick, seed)?;
        let c = scene.object().centroid;
        let table_z = scene.table_z_m();
        let to_object = Vector::new(-c.x, -c.y, -table_z);
        let object: Vec<Point> = scene.object().indices.iter().map(|&i| points[i] + to_object).collect();
        let viewpoint = camera.map(|p| p + to_object);
        let observation = Observation::of_bare_cloud(PointCloud::new(object)?, viewpoint.as_ref(), shell_voxel)?;
        let observation = Observation {
            table_top_z_m: Some(table_z),
            scene: Some(SceneReport::new(&scene, points.len())),
            scene_cloud: Some(SceneCloud::new(points, &scene)),
            camera: viewpoint,
            ..observation
        }
        .resting_at(ObjectPlacement::new(c.x, c.y, 0.0));
        Ok((observation, scene))
    }
}
