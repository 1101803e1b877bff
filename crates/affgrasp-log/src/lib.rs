#![doc = include_str!("../README.md")]

mod error;
mod logger;
mod packed;
mod point_cloud;
mod records;
mod scene;
pub mod schemas;
mod time;
mod transforms;
mod voxel_grid;
mod wire;

pub use error::LogError;
pub use logger::McapLogger;
pub use records::{Classification, PlannerProgress};
pub use scene::{Arrow, Cuboid, Label, LineKind, Polyline, SceneEntity};
pub use time::Stamp;
pub use transforms::FrameTransform;
pub use voxel_grid::VoxelGridLayout;
pub use wire::Color;
