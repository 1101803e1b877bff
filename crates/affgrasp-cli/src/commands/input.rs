//! How the commands that read one object (voxelize, detect, classify) see it.

use super::CliError;
use affgrasp::geometry::{PointCloud, DENSE_SURFACE_POINTS};
use affgrasp::pipeline::{Observation, View};
use std::path::PathBuf;

/// The object a command reads, and how it is seen.
#[derive(Debug, Clone, clap::Args)]
pub struct ObjectArgs {
    /// Mesh (.obj .stl .ply) or point cloud (.ply .xyz .npy), metres, z up.
    pub input: PathBuf,
    #[command(flatten)]
    pub view: ViewOptions,
}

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
    #[arg(long = "points", default_value_t = DENSE_SURFACE_POINTS)]
    pub surface_points: usize,
    /// Seed of the surface sampling.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

impl ViewOptions {
    /// The pipeline's view.
    pub fn view(&self) -> View {
        if self.partial {
            View::Partial { view_seed: self.view_seed }
        } else {
            View::Full { points: self.surface_points, seed: self.seed }
        }
    }
}

impl ObjectArgs {
    /// The observed cloud O of the file ([`Observation::cloud_from_file`]).
    pub fn points(&self) -> Result<PointCloud, CliError> {
        Ok(Observation::cloud_from_file(&self.input, self.view.view())?)
    }
}
