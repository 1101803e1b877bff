use thiserror::Error;

/// Any failure of a command, shown to the user as one line.
#[derive(Debug, Error)]
pub enum CliError {
    #[error(transparent)]
    Geometry(#[from] affgrasp_geometry::GeometryError),
    #[error(transparent)]
    Voxel(#[from] affgrasp_voxel::VoxelError),
    #[error(transparent)]
    Synth(#[from] affgrasp_synth::SynthError),
    #[error(transparent)]
    Dataset(#[from] affgrasp_dataset::DatasetError),
    #[error(transparent)]
    Vocabulary(#[from] affgrasp_core::VocabularyError),
    #[error(transparent)]
    Eval(#[from] affgrasp_eval::EvalError),
    #[error(transparent)]
    Detect(#[from] affgrasp_detect::DetectError),
    #[error(transparent)]
    Planner(#[from] affgrasp_planner::PlannerError),
    /// A model file that cannot be loaded.
    #[error("cannot load model {0}")]
    Model(String),
    /// The arguments make no sense together (exit code 2).
    #[error("{0}")]
    Usage(String),
}

impl CliError {
    /// 2 for usage errors, 1 for everything else.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Usage(_) => 2,
            _ => 1,
        }
    }
}
