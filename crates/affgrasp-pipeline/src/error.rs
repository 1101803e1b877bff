use affgrasp_core::{ObjectClass, Task};
use std::path::PathBuf;

/// Everything that can go wrong between an input and a settled grasp. A grasp that the planner
/// cannot find is not an error: it is [`crate::GraspRun::reason`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PipelineError {
    /// A bundled or given file (weights, threshold) is missing or unreadable.
    #[error("{path}: {reason}")]
    File { path: PathBuf, reason: String },
    /// The input points, mesh or parameters are unusable.
    #[error("invalid {name}: {reason}")]
    InvalidInput { name: &'static str, reason: String },
    /// The task was asked of a class that, by ψ (paper Fig. 3), does not afford it.
    #[error("a {class} does not afford {task} (ψ is undefined for this pair)")]
    TaskNotAfforded { class: ObjectClass, task: Task },
    #[error(transparent)]
    Geometry(#[from] affgrasp_geometry::GeometryError),
    #[error(transparent)]
    Voxel(#[from] affgrasp_voxel::VoxelError),
    #[error(transparent)]
    Cnn(#[from] affgrasp_cnn::CnnError),
    #[error(transparent)]
    Detect(#[from] affgrasp_detect::DetectError),
    #[error(transparent)]
    Constraints(#[from] affgrasp_constraints::ConstraintError),
    #[error(transparent)]
    Planner(#[from] affgrasp_planner::PlannerError),
    #[error(transparent)]
    Robot(#[from] affgrasp_robot::RobotError),
    #[error(transparent)]
    Log(#[from] affgrasp_log::LogError),
    #[error(transparent)]
    Sim(#[from] affgrasp_sim::SimError),
}
