use std::path::PathBuf;
use thiserror::Error;

/// Everything that can be wrong with a geometry input.
#[derive(Debug, Error)]
pub enum GeometryError {
    /// The file could not be opened or read.
    #[error("cannot read {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The file extension is not one affgrasp reads.
    #[error("unsupported file type `{extension}` for {path} (meshes: .obj .stl .ply; point clouds: .ply .xyz .npy)")]
    UnsupportedExtension { path: PathBuf, extension: String },
    /// The file is malformed or truncated.
    #[error("malformed {format} file {path}: {reason}")]
    Malformed { path: PathBuf, format: &'static str, reason: String },
    /// A coordinate is NaN or infinite.
    #[error("non-finite coordinate in {what} at index {index}")]
    NonFinite { what: &'static str, index: usize },
    /// A face refers to a vertex that does not exist.
    #[error("face {face} refers to vertex {vertex}, but the mesh has {vertex_count} vertices")]
    FaceIndex { face: usize, vertex: usize, vertex_count: usize },
    /// There are too few points or faces to define an object.
    #[error("{what} is empty or too small: {count} {unit} (need at least {min})")]
    TooSmall { what: &'static str, count: usize, unit: &'static str, min: usize },
    /// All points coincide (or lie in a plane/line where a volume is needed).
    #[error("degenerate object: its bounding box has zero extent ({extent:?} m)")]
    Degenerate { extent: [f64; 3] },
    /// An array has the wrong shape.
    #[error("expected an N×3 array of points, got shape {shape:?}")]
    Shape { shape: Vec<usize> },
    /// A parameter is out of its valid range.
    #[error("invalid parameter {name}: {reason}")]
    Parameter { name: &'static str, reason: String },
}
