use thiserror::Error;

/// Any failure of a command, shown to the user as one line.
#[derive(Debug, Error)]
pub enum CliError {
    #[error(transparent)]
    Geometry(#[from] affgrasp::geometry::GeometryError),
    #[error(transparent)]
    Voxel(#[from] affgrasp::voxel::VoxelError),
    #[error(transparent)]
    Synth(#[from] affgrasp::synth::SynthError),
    #[error(transparent)]
    Dataset(#[from] affgrasp::dataset::DatasetError),
    #[error(transparent)]
    Vocabulary(#[from] affgrasp::core::VocabularyError),
    #[error(transparent)]
    Eval(#[from] affgrasp::eval::EvalError),
    #[error(transparent)]
    Detect(#[from] affgrasp::detect::DetectError),
    /// The planner's robot models could not be loaded.
    #[error(transparent)]
    Planner(#[from] affgrasp::planner::PlannerError),
    #[error(transparent)]
    Pipeline(#[from] affgrasp::pipeline::PipelineError),
    #[error(transparent)]
    Batch(#[from] affgrasp::batch::BatchError),
    /// The pipeline ran but found no grasp (exit code 3); the reason.
    #[error("no grasp: {0}")]
    NoGrasp(String),
    /// A model file that cannot be loaded.
    #[error("cannot load model {0}")]
    Model(String),
    /// Stdout could not be written (closed by a pipe into `head`, a full disk).
    #[error("cannot write to stdout: {0}")]
    Stdout(std::io::Error),
    /// An output file or folder could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The file or folder.
        path: std::path::PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The arguments make no sense together (exit code 2).
    #[error("{0}")]
    Usage(String),
}

impl CliError {
    /// 2 for usage errors (a partial view of a cloud file among them), 3 for a run that found no grasp, 1 for everything else.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Usage(_) | CliError::Pipeline(affgrasp::pipeline::PipelineError::PartialViewOfCloud { .. }) => 2,
            CliError::NoGrasp(_) => 3,
            _ => 1,
        }
    }

    /// The one line shown on stderr: `error: …`, or `no grasp: …` (not an error of the tool).
    pub fn message(&self) -> String {
        match self {
            CliError::NoGrasp(_) => self.to_string(),
            _ => format!("error: {self}"),
        }
    }
}
