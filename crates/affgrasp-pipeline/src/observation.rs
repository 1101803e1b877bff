//! What the pipeline sees of an object: the observed cloud O (with normals), and the surfaces
//! the planner and the physics check use.

use crate::cloud_cleaning::clean_cloud;
use crate::normals::normals_within;
use crate::{estimate_normals, voxel_shell, CloudCleaning, PipelineError, SceneCloud, SceneReport};
use affgrasp_geometry::io::{is_mesh_file, load_mesh, load_point_cloud};
use affgrasp_geometry::{
    partial_view, sample_surface, viewpoint_on_sphere, CameraParams, Point, PointCloud, TriMesh, DENSE_SURFACE_POINTS,
};
use affgrasp_robot::{BoxObstacle, ObjectPlacement};
use std::path::Path;

/// How a mesh is observed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum View {
    /// `points` area-weighted samples of the whole surface (seeded).
    Full {
        /// Surface samples.
        points: usize,
        /// Seed of the sampling.
        seed: u64,
    },
    /// A virtual depth camera at viewpoint `viewpoint_on_sphere(view_seed)` (default camera).
    Partial {
        /// Seed of the viewpoint on the sphere (and of the camera's noise).
        view_seed: u64,
    },
}

impl View {
    /// The whole surface with [`DENSE_SURFACE_POINTS`] samples drawn with `seed`, as the
    /// networks were trained.
    pub fn full(seed: u64) -> Self {
        View::Full { points: DENSE_SURFACE_POINTS, seed }
    }

    /// `Some(view_seed)` for a partial view.
    pub fn view_seed(self) -> Option<u64> {
        match self {
            View::Partial { view_seed } => Some(view_seed),
            View::Full { .. } => None,
        }
    }
}

impl Default for View {
    /// [`View::full`] with seed 0.
    fn default() -> Self {
        View::full(0)
    }
}

/// Where the surface the planner checks collisions against comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CollisionSource {
    /// The mesh itself (a full view of a known mesh).
    Mesh,
    /// The [`voxel_shell`] of the observed points (a partial view, or a bare cloud).
    VoxelShell,
}

/// The observed object, in its frame (metres, z up, resting on the table plane at its lowest
/// point).
#[derive(Debug, Clone)]
pub struct Observation {
    /// O: the observed points with outward unit normals (detection, classification, contacts).
    pub cloud: PointCloud,
    /// The surface the planner keeps the hand out of.
    pub collision_mesh: TriMesh,
    /// Where [`Self::collision_mesh`] came from.
    pub collision_source: CollisionSource,
    /// The object the physics check holds: the true mesh when one was given (the world is
    /// what it is, whatever the camera saw), else the collision surface.
    pub physical_mesh: TriMesh,
    /// The camera position of a partial view.
    pub camera: Option<Point>,
    /// Where the object rests on the workcell's table (`None`: the workcell's default).
    pub placement: Option<ObjectPlacement>,
    /// Boxes on the table the arm must go around (world frame).
    pub obstacles: Vec<BoxObstacle>,
    /// What cleaning did to a bare cloud ([`Self::of_cloud`]; `None` for a mesh or a cloud that
    /// came with normals).
    pub cleaning: Option<CloudCleaning>,
    /// For each point of [`Self::cloud`], its index in the cloud given (`None`: the same
    /// points, in order).
    pub source_indices: Option<Vec<usize>>,
    /// The world height of the table top found in the object's scene ([`Self::of_scene`]): it
    /// replaces the workcell's, and the object frame's z = 0 is that table top (`None`: the
    /// workcell's table, the object resting on its lowest point).
    pub table_top_z_m: Option<f64>,
    /// The scene the object was cut from ([`Self::of_scene`]).
    pub scene: Option<SceneReport>,
    /// That scene's points and their roles, for the log.
    pub scene_cloud: Option<SceneCloud>,
    /// The cloud as the camera saw it, when [`Self::cloud`] was completed
    /// ([`Self::completed`]): the CO-CNN reads the class and orientation there, as it was trained
    /// on single views; detection and the planner use the completed cloud.
    pub seen_cloud: Option<PointCloud>,
}

impl Observation {
    /// Height of the table plane in the object frame: z = 0 for a scene's object (its table
    /// found), else the collision surface's lowest point (the object rests on it).
    pub fn table_z(&self) -> f64 {
        let lowest = self.collision_mesh.aabb().0.z;
        match self.table_top_z_m {
            Some(_) => lowest.min(0.0),
            None => lowest,
        }
    }

    /// The same observation resting at `placement` on the table (checked when planning).
    pub fn resting_at(self, placement: ObjectPlacement) -> Self {
        Observation { placement: Some(placement), ..self }
    }

    /// The same observation with box obstacles on the table (world frame).
    pub fn with_obstacles(self, obstacles: Vec<BoxObstacle>) -> Self {
        Observation { obstacles, ..self }
    }

    /// The one way from a file to an observation: a mesh file (OBJ, STL, PLY with faces) is
    /// observed as `view` says ([`Self::of_mesh`]); a cloud file (PLY without faces, XYZ, NPY)
    /// is used as it is ([`Self::of_cloud`]; the sampling of a full view does not apply, and a
    /// partial view is [`PipelineError::PartialViewOfCloud`]).
    pub fn from_file(path: &Path, view: View, shell_voxel: f64) -> Result<Self, PipelineError> {
        match ObjectFile::read(path, view)? {
            ObjectFile::Mesh(mesh) => Self::of_mesh(&mesh, view, shell_voxel),
            ObjectFile::Cloud(cloud) => Self::of_cloud(cloud, shell_voxel),
        }
    }

    /// Only the observed cloud O of a file, as [`Self::from_file`] would see it, without what the
    /// planner needs on top (normals estimated for a cloud, the voxel shell): what detection,
    /// classification and voxelization read.
    pub fn cloud_from_file(path: &Path, view: View) -> Result<PointCloud, PipelineError> {
        match ObjectFile::read(path, view)? {
            ObjectFile::Mesh(mesh) => match view {
                View::Full { points, seed } => Ok(sample_surface(&mesh, points, seed)?.cloud),
                View::Partial { view_seed } => Ok(seen_by_camera(&mesh, view_seed)?.cloud),
            },
            ObjectFile::Cloud(cloud) => Self::cloud_as_observed(cloud),
        }
    }

    /// The observed cloud O of a given cloud, as [`Self::of_cloud`] sees it, without the normals
    /// and the voxel shell: a bare cloud cleaned ([`CloudCleaning`]), a cloud with normals as it
    /// is. What detection and classification read, so that they see what a grasp sees.
    pub fn cloud_as_observed(cloud: PointCloud) -> Result<PointCloud, PipelineError> {
        cloud.validate_object()?;
        if cloud.normals().is_some() {
            return Ok(cloud);
        }
        let cleaned = PointCloud::new(clean_cloud(cloud.points()).points)?;
        cleaned.validate_object()?;
        Ok(cleaned)
    }

    /// Observes `mesh` as `view` says. A full view plans against the mesh; a partial view plans
    /// against the voxel shell of what the camera saw (nothing hidden is used), and the physics
    /// check still holds the real mesh.
    pub fn of_mesh(mesh: &TriMesh, view: View, shell_voxel: f64) -> Result<Self, PipelineError> {
        match view {
            View::Full { points, seed } => {
                let samples = sample_surface(mesh, points, seed)?;
                Ok(Observation {
                    cloud: samples.cloud,
                    collision_mesh: mesh.clone(),
                    collision_source: CollisionSource::Mesh,
                    physical_mesh: mesh.clone(),
                    camera: None,
                    placement: None,
                    obstacles: Vec::new(),
                    cleaning: None,
                    source_indices: None,
                    table_top_z_m: None,
                    scene: None,
                    scene_cloud: None,
                    seen_cloud: None,
                })
            }
            View::Partial { view_seed } => {
                let seen = seen_by_camera(mesh, view_seed)?;
                let cloud = with_normals(seen.cloud, Some(&seen.camera))?;
                Ok(Observation {
                    collision_mesh: voxel_shell(cloud.points(), shell_voxel)?,
                    cloud,
                    collision_source: CollisionSource::VoxelShell,
                    physical_mesh: mesh.clone(),
                    camera: Some(seen.camera),
                    placement: None,
                    obstacles: Vec::new(),
                    cleaning: None,
                    source_indices: None,
                    table_top_z_m: None,
                    scene: None,
                    scene_cloud: None,
                    seen_cloud: None,
                })
            }
        }
    }

    /// Observes a cloud; the planner and the physics check both use its voxel shell. A bare
    /// cloud (no normals: a depth camera's) is cleaned first — outliers removed, the sensor's
    /// noise smoothed when there is noise ([`CloudCleaning`]) — and its normals estimated; a
    /// cloud that came with normals is used as it is.
    pub fn of_cloud(cloud: PointCloud, shell_voxel: f64) -> Result<Self, PipelineError> {
        Self::of_bare_cloud(cloud, None, shell_voxel)
    }

    /// [`Self::of_cloud`], the estimated normals turned towards `viewpoint` when it is known.
    pub(crate) fn of_bare_cloud(cloud: PointCloud, viewpoint: Option<&Point>, shell_voxel: f64) -> Result<Self, PipelineError> {
        cloud.validate_object()?;
        let (cloud, cleaning, source_indices) = if cloud.normals().is_none() {
            let cleaned = clean_cloud(cloud.points());
            PointCloud::new(cleaned.points.clone())?.validate_object()?;
            let normals = normals_within(&cleaned.points, viewpoint, cleaned.normal_radius.unwrap_or(0.0))?;
            (PointCloud::with_normals(cleaned.points, normals)?, Some(cleaned.report), Some(cleaned.kept))
        } else {
            (cloud, None, None)
        };
        let shell = voxel_shell(cloud.points(), shell_voxel)?;
        Ok(Observation {
            cloud,
            physical_mesh: shell.clone(),
            collision_mesh: shell,
            collision_source: CollisionSource::VoxelShell,
            camera: None,
            placement: None,
            obstacles: Vec::new(),
            cleaning,
            source_indices,
            table_top_z_m: None,
            scene: None,
            scene_cloud: None,
            seen_cloud: None,
        })
    }
}

/// What a file holds: a mesh (OBJ, STL, PLY with faces) or a cloud.
enum ObjectFile {
    Mesh(TriMesh),
    Cloud(PointCloud),
}

impl ObjectFile {
    /// Reads `path` to be seen as `view` (a partial view of a cloud file is an error).
    fn read(path: &Path, view: View) -> Result<Self, PipelineError> {
        if is_mesh_file(path)? {
            Ok(ObjectFile::Mesh(load_mesh(path)?))
        } else if matches!(view, View::Partial { .. }) {
            Err(PipelineError::PartialViewOfCloud { path: path.to_path_buf() })
        } else {
            Ok(ObjectFile::Cloud(load_point_cloud(path)?))
        }
    }
}

/// The virtual depth camera's view of `mesh` from `viewpoint_on_sphere(view_seed)`, checked.
fn seen_by_camera(mesh: &TriMesh, view_seed: u64) -> Result<affgrasp_geometry::PartialView, PipelineError> {
    let seen = partial_view(mesh, &viewpoint_on_sphere(view_seed), &CameraParams::default(), view_seed)?;
    seen.cloud.validate_object()?;
    Ok(seen)
}

/// The cloud, with normals estimated when it has none.
fn with_normals(cloud: PointCloud, viewpoint: Option<&Point>) -> Result<PointCloud, PipelineError> {
    if cloud.normals().is_some() {
        return Ok(cloud);
    }
    let normals = estimate_normals(cloud.points(), viewpoint)?;
    Ok(PointCloud::with_normals(cloud.points().to_vec(), normals)?)
}
