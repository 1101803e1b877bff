//! What the pipeline sees of an object: the observed cloud O (with normals), and the surfaces
//! the planner and the physics check use.

use crate::{estimate_normals, voxel_shell, PipelineError};
use affgrasp_geometry::{partial_view, sample_surface, viewpoint_on_sphere, CameraParams, Point, PointCloud, TriMesh};

/// How a mesh is observed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum View {
    /// `points` area-weighted samples of the whole surface (seeded).
    Full { points: usize, seed: u64 },
    /// A virtual depth camera at viewpoint `viewpoint_on_sphere(view_seed)` (default camera).
    Partial { view_seed: u64 },
}

impl Default for View {
    /// The whole surface with 30 000 points, as the networks were trained.
    fn default() -> Self {
        View::Full { points: 30_000, seed: 0 }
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
    pub collision_source: CollisionSource,
    /// The object the physics check holds: the true mesh when one was given (the world is
    /// what it is, whatever the camera saw), else the collision surface.
    pub physical_mesh: TriMesh,
    /// The camera position of a partial view.
    pub camera: Option<Point>,
}

impl Observation {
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
                })
            }
            View::Partial { view_seed } => {
                let seen = partial_view(mesh, &viewpoint_on_sphere(view_seed), &CameraParams::default(), view_seed)?;
                seen.cloud.validate_object()?;
                let cloud = with_normals(seen.cloud, Some(&seen.camera))?;
                Ok(Observation {
                    collision_mesh: voxel_shell(cloud.points(), shell_voxel)?,
                    cloud,
                    collision_source: CollisionSource::VoxelShell,
                    physical_mesh: mesh.clone(),
                    camera: Some(seen.camera),
                })
            }
        }
    }

    /// Observes a bare cloud (normals estimated when it has none); the planner and the physics
    /// check both use its voxel shell.
    pub fn of_cloud(cloud: PointCloud, shell_voxel: f64) -> Result<Self, PipelineError> {
        cloud.validate_object()?;
        let cloud = with_normals(cloud, None)?;
        let shell = voxel_shell(cloud.points(), shell_voxel)?;
        Ok(Observation {
            cloud,
            physical_mesh: shell.clone(),
            collision_mesh: shell,
            collision_source: CollisionSource::VoxelShell,
            camera: None,
        })
    }
}

/// The cloud, with normals estimated when it has none.
fn with_normals(cloud: PointCloud, viewpoint: Option<&Point>) -> Result<PointCloud, PipelineError> {
    if cloud.normals().is_some() {
        return Ok(cloud);
    }
    let normals = estimate_normals(cloud.points(), viewpoint)?;
    Ok(PointCloud::with_normals(cloud.points().to_vec(), normals)?)
}
