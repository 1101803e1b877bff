//! The one error type of the evaluation and the benchmarks.

use std::path::PathBuf;
use thiserror::Error;

/// Why an evaluation could not run.
#[derive(Debug, Error)]
pub enum EvalError {
    /// The caller stopped the run ([`crate::Progress::cancelled`]; Ctrl-C in Python).
    #[error("the run was cancelled")]
    Cancelled,
    /// A generated sample could not be made (object, view, voxels or labels), or the dataset
    /// plan is unusable.
    #[error(transparent)]
    Dataset(#[from] affgrasp_dataset::DatasetError),
    /// The AFF-CNN or CO-CNN could not be run on a grid (sliding-window scores or
    /// classification).
    #[error(transparent)]
    Detect(#[from] affgrasp_detect::DetectError),
    /// A mesh could not be read (a real mesh's PLY), built, rotated or sampled into a point
    /// cloud (the real meshes and the benchmarks' scenes).
    #[error(transparent)]
    Geometry(#[from] affgrasp_geometry::GeometryError),
    /// A real mesh's points could not be voxelized, or its labels carried to the voxels or to a
    /// sliding window.
    #[error(transparent)]
    Voxel(#[from] affgrasp_voxel::VoxelError),
    /// An unknown class name (e.g. in the mesh manifest), orientation bin or affordance label id.
    #[error(transparent)]
    Vocabulary(#[from] affgrasp_core::VocabularyError),
    /// A network of the weights folder could not be loaded.
    #[error("cannot load model {path}: {source}")]
    Model {
        /// The model card.
        path: PathBuf,
        /// Why.
        source: affgrasp_cnn::CnnError,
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
    Manifest {
        /// The manifest, or the labelled PLY it names when that mesh lacks faces or labels.
        path: PathBuf,
        /// The read, JSON or content error.
        reason: String,
    },
    /// A plot's data cannot be drawn: empty, not finite, out of its axis range, or of sizes
    /// that disagree.
    #[error("cannot plot {plot}: {reason}")]
    PlotData {
        /// Which plot or plot set (`"ROC"`, `"bars"`, `"report plots"`, …).
        plot: String,
        /// What is wrong with the data.
        reason: String,
    },
    /// A plot could not be encoded as PNG.
    #[error("cannot encode {plot} as PNG: {source}")]
    PlotEncode {
        /// The plot: its file path when encoded for writing, otherwise the caller's name for it.
        plot: String,
        /// The encoder's error.
        source: png::EncodingError,
    },
    /// A plot could not be written.
    #[error("cannot write plot {path}: {source}")]
    PlotWrite {
        /// The PNG file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}
