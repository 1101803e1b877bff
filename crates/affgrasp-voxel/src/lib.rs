#![doc = include_str!("../README.md")]

mod crop;
mod error;
mod grid;
mod labels;
mod transform;
mod voxelize;
mod windows;

pub use crop::{part_crop, CropAugmentation};
pub use error::VoxelError;
pub use grid::VoxelGrid;
pub use labels::voxel_labels;
pub use transform::GridTransform;
pub use voxelize::{voxelize, voxelize_with, Voxelization};
pub use windows::{sliding_windows, window_starts, Window, MIN_OVERLAP, WINDOW_SIZES};

/// Voxels per grid side (the networks' input is `GRID³`).
pub const GRID: usize = 50;
