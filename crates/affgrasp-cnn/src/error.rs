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
        /// The file that could not be read.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },

    /// The model file's extension names no format this crate reads.
    #[error("{path}: unknown model file type (expected a .json model card or an .onnx model)")]
    UnknownModelFile {
        /// The file that was given.
        path: PathBuf,
    },

    /// The architecture is inconsistent (a layer's output would be empty, a head has no labels, ...).
    #[error("invalid architecture: {0}")]
    InvalidArchitecture(String),

    /// The JSON model card does not parse or is self-contradictory.
    #[error("invalid model card: {0}")]
    InvalidCard(String),

    /// The weights file's sha256 is not the one the card records.
    #[error("weights file {file}: sha256 is {found}, the model card expects {expected}")]
    Sha256Mismatch {
        /// The weights file as the card names it.
        file: String,
        /// The card's lower-case hex sha256.
        expected: String,
        /// The file's lower-case hex sha256.
        found: String,
    },

    /// The safetensors container is malformed or truncated.
    #[error("malformed safetensors file: {0}")]
    Safetensors(String),

    /// A tensor the architecture needs is not in the weights.
    #[error("tensor `{tensor}` is missing from the weights")]
    MissingTensor {
        /// The tensor's name (`conv1.weight`, `<head>.fc1.bias`, ...).
        tensor: String,
    },

    /// The weights hold a tensor the architecture has no use for (so the card and file disagree).
    #[error("tensor `{tensor}` is in the weights but not part of the described architecture")]
    UnexpectedTensor {
        /// The tensor's name in the weights file.
        tensor: String,
    },

    /// A tensor has another shape than the architecture requires.
    #[error("tensor `{tensor}` has shape {found:?}, the architecture requires {expected:?}")]
    ShapeMismatch {
        /// The tensor's name.
        tensor: String,
        /// The shape the architecture requires (PyTorch layout).
        expected: Vec<usize>,
        /// The shape in the weights.
        found: Vec<usize>,
    },

    /// A tensor is stored with an element type this crate does not read (only 32-bit floats are read).
    #[error("tensor `{tensor}` has element type {dtype}, only float32 weights are supported")]
    UnsupportedDtype {
        /// The tensor's name.
        tensor: String,
        /// Its element type as the file names it.
        dtype: String,
    },

    /// A weight is NaN or infinite.
    #[error("tensor `{tensor}` holds a non-finite value ({value}) at flat index {index}")]
    NonFiniteWeight {
        /// The tensor's name.
        tensor: String,
        /// Position of the value in the tensor's row-major data.
        index: usize,
        /// The value (NaN or ±∞).
        value: f32,
    },

    /// The ONNX file is not valid protobuf, or is truncated.
    #[error("malformed ONNX protobuf: {0}")]
    OnnxWire(String),

    /// The ONNX graph is valid but is not a network of the supported shape.
    #[error("unsupported ONNX graph: {0}")]
    UnsupportedGraph(String),

    /// An input grid has the wrong number of voxels.
    #[error("input grid {index} has {found} voxels, the model expects {expected} ({side}³)")]
    GridSize {
        /// Position of the grid in the batch (0 for a single grid).
        index: usize,
        /// Voxels the model reads, `side³`.
        expected: usize,
        /// Voxels the grid has.
        found: usize,
        /// The model's grid side length.
        side: usize,
    },

    /// An input grid holds a value other than 0 or 1.
    #[error("input grid {index} holds value {value} at voxel {voxel}; grids must be binary (0 or 1)")]
    NonBinaryVoxel {
        /// Position of the grid in the batch (0 for a single grid).
        index: usize,
        /// Flat index of the voxel, `(x·n + y)·n + z`.
        voxel: usize,
        /// The value found there.
        value: u8,
    },
}
