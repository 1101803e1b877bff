use affgrasp_core::{ObjectClass, Task};
use std::path::PathBuf;

/// Everything that can go wrong between an input and a settled grasp. A grasp that the planner
/// cannot find is not an error: it is [`crate::GraspRun::reason`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PipelineError {
    /// A bundled or given file (weights, threshold) is missing or unreadable.
    #[error("{path}: {reason}")]
    File {
        /// The file.
        path: PathBuf,
        /// Why it cannot be used.
        reason: String,
    },
    /// A network of the weights folder cannot be loaded.
    #[error("cannot load model {}: {source}", path.display())]
    Model {
        /// The model card.
        path: PathBuf,
        /// Why (a missing file is [`affgrasp_cnn::CnnError::Io`]).
        source: affgrasp_cnn::CnnError,
    },
    /// The input points, mesh or parameters are unusable.
    #[error("invalid {name}: {reason}")]
    InvalidInput {
        /// What was unusable (`"observation"`, `"config"`, …).
        name: &'static str,
        /// Why, in words.
        reason: String,
    },
    /// The observed points cannot be used: an empty cloud, a non-finite coordinate, too few
    /// points for a normal (an input problem, whichever stage found it).
    #[error("invalid points: {reason}")]
    Points {
        /// Why, in words.
        reason: String,
    },
    /// A partial view was asked of a point-cloud file: only a mesh can be rendered by the
    /// virtual camera.
    #[error("a partial view renders a mesh from a virtual camera, but {} is a point cloud", path.display())]
    PartialViewOfCloud {
        /// The cloud file.
        path: PathBuf,
    },
    /// The object is far outside the sizes the SDH on the KR5 can grasp (see
    /// [`crate::OBJECT_SIZE_RANGE_M`]); most often a file in millimetres read as metres.
    #[error("the object is {extent_m:.4} m across (its bounding box's longest side), outside the {min_m} … {max_m} m the SDH can grasp; affgrasp reads metres — is the file in other units?")]
    ObjectSize {
        /// The longest side of the object's axis-aligned bounding box (metres).
        extent_m: f64,
        /// The smallest accepted longest side.
        min_m: f64,
        /// The largest accepted longest side.
        max_m: f64,
    },
    /// The task was asked of a class that, by ψ (paper Fig. 3), does not afford it.
    #[error("a {class} does not afford {task} (ψ is undefined for this pair)")]
    TaskNotAfforded {
        /// The class.
        class: ObjectClass,
        /// The task it does not afford.
        task: Task,
    },
    /// A mesh or cloud problem (loading, sampling, rendering).
    #[error(transparent)]
    Geometry(#[from] affgrasp_geometry::GeometryError),
    /// Voxelization failed.
    #[error(transparent)]
    Voxel(#[from] affgrasp_voxel::VoxelError),
    /// A network could not be loaded or run.
    #[error(transparent)]
    Cnn(#[from] affgrasp_cnn::CnnError),
    /// Affordance detection or classification failed.
    #[error(transparent)]
    Detect(#[from] affgrasp_detect::DetectError),
    /// ψ or the approach cone could not be built.
    #[error(transparent)]
    Constraints(#[from] affgrasp_constraints::ConstraintError),
    /// The planner was given an unusable problem or parameters.
    #[error(transparent)]
    Planner(#[from] affgrasp_planner::PlannerError),
    /// The arm's motion planner failed (its parameters; a path that does not exist is not an error).
    #[error("motion: {0}")]
    Motion(#[from] affgrasp_motion::MotionError),
    /// The hand or arm model failed.
    #[error(transparent)]
    Robot(#[from] affgrasp_robot::RobotError),
    /// A scene could not be read or split into its table and an object.
    #[error(transparent)]
    Scene(#[from] affgrasp_scene::SceneError),
    /// The MCAP log could not be written.
    #[error(transparent)]
    Log(#[from] affgrasp_log::LogError),
    /// The physics check failed.
    #[error(transparent)]
    Sim(#[from] affgrasp_sim::SimError),
}
