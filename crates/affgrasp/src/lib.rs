#![doc = include_str!("../README.md")]

pub use affgrasp_core as core;
pub use affgrasp_dataset as dataset;
pub use affgrasp_geometry as geometry;
pub use affgrasp_quality as quality;
pub use affgrasp_robot as robot;
pub use affgrasp_synth as synth;
pub use affgrasp_voxel as voxel;
