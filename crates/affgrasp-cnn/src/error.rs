use std::path::PathBuf;

/// Everything that can go wrong when describing, loading or running a network.
///
/// Every variant that concerns one tensor names it, so a bad weight file can be fixed without a
/// debugger.
#[derive(Debug, thiserror::Error)]
pub enum CnnError {
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },

    /// The model file's extension names no format this crate reads.
    #[error("{path}: unknown model file type (expected a .json model card or an .onnx model)")]
    UnknownModelFile { path: PathBuf },

    /// The architecture is inconsistent (a layer's output would be empty, a head has no labels, ...).
    #[error("invalid architecture: {0}")]
    InvalidArchitecture(String),

    /// The JSON model card does not parse or is self-contradictory.
    #[error("invalid model card: {0}")]
    InvalidCard(String),

    /// The weights file's sha256 is not the one the card records.
    #[error("weights file {file}: sha256 is {found}, the model card expects {expected}")]
    Sha256Mismatch { file: String, expected: String, found: String },

    /// The safetensors container is malformed or truncated.
    #[error("malformed safetensors file: {0}")]
    Safetensors(String),

    /// A tensor the architecture needs is not in the weights.
    #[error("tensor `{tensor}` is missing from the weights")]
    MissingTensor { tensor: String },

    /// The weights hold a tensor the architecture has no use for (so the card and file disagree).
    #[error("tensor `{tensor}` is in the weights but not part of the described architecture")]
    UnexpectedTensor { tensor: String },

    /// A tensor has another shape than the architecture requires.
    #[error("tensor `{tensor}` has shape {found:?}, the architecture requires {expected:?}")]
    ShapeMismatch { tensor: String, expected: Vec<usize>, found: Vec<usize> },

    /// A tensor is stored with an element type this crate does not read (only 32-bit floats are read).
    #[error("tensor `{tensor}` has element type {dtype}, only float32 weights are supported")]
    UnsupportedDtype { tensor: String, dtype: String },

    /// A weight is NaN or infinite.
    #[error("tensor `{tensor}` holds a non-finite value ({value}) at flat index {index}")]
    NonFiniteWeight { tensor: String, index: usize, value: f32 },

    /// The ONNX file is not valid protobuf, or is truncated.
    #[error("malformed ONNX protobuf: {0}")]
    OnnxWire(String),

    /// The ONNX graph is valid but is not a network of the supported shape.
    #[error("unsupported ONNX graph: {0}")]
    UnsupportedGraph(String),

    /// An input grid has the wrong number of voxels.
    #[error("input grid {index} has {found} voxels, the model expects {expected} ({side}³)")]
    GridSize { index: usize, expected: usize, found: usize, side: usize },

    /// An input grid holds a value other than 0 or 1.
    #[error("input grid {index} holds value {value} at voxel {voxel}; grids must be binary (0 or 1)")]
    NonBinaryVoxel { index: usize, voxel: usize, value: u8 },
}
