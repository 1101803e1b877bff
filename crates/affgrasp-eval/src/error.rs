use std::path::PathBuf;
use thiserror::Error;

/// Why an evaluation could not run.
#[derive(Debug, Error)]
pub enum EvalError {
    #[error(transparent)]
    Dataset(#[from] affgrasp_dataset::DatasetError),
    #[error(transparent)]
    Detect(#[from] affgrasp_detect::DetectError),
    #[error(transparent)]
    Geometry(#[from] affgrasp_geometry::GeometryError),
    #[error(transparent)]
    Voxel(#[from] affgrasp_voxel::VoxelError),
    #[error(transparent)]
    Vocabulary(#[from] affgrasp_core::VocabularyError),
    /// A network of the weights folder could not be loaded.
    #[error("cannot load model {path}: {reason}")]
    Model {
        /// The model card.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// A report could not be written.
    #[error("cannot write {path}: {source}")]
    Write {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The pipeline failed on a benchmark object (an error, not a grasp that was not found).
    #[error(transparent)]
    Pipeline(#[from] affgrasp_pipeline::PipelineError),
    /// The planner was given an unusable problem or parameters.
    #[error(transparent)]
    Planner(#[from] affgrasp_planner::PlannerError),
    /// ψ or the approach cone could not be built.
    #[error(transparent)]
    Constraints(#[from] affgrasp_constraints::ConstraintError),
    /// A generated object could not be made.
    #[error(transparent)]
    Synth(#[from] affgrasp_synth::SynthError),
    /// A benchmark's settings make no sense (no instances, too few points).
    #[error("invalid benchmark settings: {0}")]
    Settings(String),
    /// An affordance threshold at which nothing was counted.
    #[error("affordance threshold {0} is not one of the ROC's ε ∈ {{0, 0.1, …, 1}}")]
    Threshold(f32),
    /// The real-mesh manifest is missing or malformed.
    #[error("bad mesh manifest {path}: {reason}")]
    Manifest { path: PathBuf, reason: String },
    /// A plot's data cannot be drawn: empty, not finite, out of its axis range, or of sizes
    /// that disagree.
    #[error("cannot plot {plot}: {reason}")]
    PlotData { plot: String, reason: String },
    /// A plot could not be encoded as PNG.
    #[error("cannot encode {plot} as PNG: {source}")]
    PlotEncode { plot: String, source: png::EncodingError },
    /// A plot could not be written.
    #[error("cannot write plot {path}: {source}")]
    PlotWrite { path: PathBuf, source: std::io::Error },
}
