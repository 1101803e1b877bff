//! Turning an input file into the point cloud O that the pipeline starts from.

use super::CliError;
use affgrasp::geometry::io::{is_mesh_file, load_mesh, load_point_cloud};
use affgrasp::geometry::{partial_view, sample_surface, viewpoint_on_sphere, CameraParams, PointCloud};
use std::path::Path;

/// How to see the input (shared by every command that reads an object).
#[derive(Debug, Clone, Copy, clap::Args)]
pub struct ViewOptions {
    /// Render a partial view from a virtual depth camera instead of the whole surface (meshes only).
    #[arg(long)]
    pub partial: bool,
    /// Seed of the partial view's viewpoint on the sphere.
    #[arg(long, default_value_t = 0, requires = "partial")]
    pub view_seed: u64,
    /// Points sampled on a mesh surface for a full view.
    #[arg(long = "points", default_value_t = 30_000)]
    pub surface_points: usize,
    /// Seed of the surface sampling.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

/// The dense cloud of a mesh (or its partial view), or the points of a cloud file.
pub fn object_points(path: &Path, view: &ViewOptions) -> Result<PointCloud, CliError> {
    if is_mesh_file(path)? {
        let mesh = load_mesh(path)?;
        if view.partial {
            let v = partial_view(&mesh, &viewpoint_on_sphere(view.view_seed), &CameraParams::default(), view.view_seed)?;
            Ok(v.cloud)
        } else {
            Ok(sample_surface(&mesh, view.surface_points, view.seed)?.cloud)
        }
    } else if view.partial {
        Err(CliError::Usage(format!("--partial needs a mesh to render; {} is a point cloud", path.display())))
    } else {
        let cloud = load_point_cloud(path)?;
        cloud.validate_object()?;
        Ok(cloud)
    }
}
