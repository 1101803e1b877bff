#![doc = include_str!("../README.md")]

pub use affgrasp_batch as batch;
pub use affgrasp_cnn as cnn;
pub use affgrasp_constraints as constraints;
pub use affgrasp_core as core;
pub use affgrasp_dataset as dataset;
pub use affgrasp_detect as detect;
pub use affgrasp_eval as eval;
pub use affgrasp_geometry as geometry;
pub use affgrasp_log as log;
pub use affgrasp_motion as motion;
pub use affgrasp_pipeline as pipeline;
pub use affgrasp_planner as planner;
pub use affgrasp_quality as quality;
pub use affgrasp_robot as robot;
pub use affgrasp_scene as scene;
pub use affgrasp_sim as sim;
pub use affgrasp_synth as synth;
pub use affgrasp_voxel as voxel;
/// The linear algebra every pose and point of the API is written in.
pub use nalgebra;

/// What a grasping program needs, in one `use affgrasp::prelude::*;`.
pub mod prelude {
    pub use affgrasp_core::{ObjectClass, OrientationBin, Task};
    pub use affgrasp_geometry::io::{load_mesh, load_point_cloud};
    pub use affgrasp_geometry::{PointCloud, TriMesh, DENSE_SURFACE_POINTS};
    pub use affgrasp_pipeline::{GraspReport, GraspRequest, GraspRun, Observation, Pipeline, PipelineConfig, PipelineError, View};
    pub use affgrasp_robot::{ObjectPlacement, Workcell};
}
