use std::path::PathBuf;
use thiserror::Error;

/// Everything that can be wrong with a geometry input.
#[derive(Debug, Error)]
pub enum GeometryError {
    /// The file could not be opened or read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file that could not be read.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The file extension is not one affgrasp reads.
    #[error("unsupported file type `{extension}` for {path} (meshes: .obj .stl .ply; point clouds: .ply .xyz .npy)")]
    UnsupportedExtension {
        /// The file whose type was not recognised.
        path: PathBuf,
        /// Its extension, without the dot (empty when it has none).
        extension: String,
    },
    /// The file is malformed or truncated.
    #[error("malformed {format} file {path}: {reason}")]
    Malformed {
        /// The file that failed to parse.
        path: PathBuf,
        /// The format it was read as (`"PLY"`, `"STL"`, `"XYZ"`, `"NPY"`, `"mesh"`).
        format: &'static str,
        /// What is wrong, for the message.
        reason: String,
    },
    /// A coordinate is NaN or infinite.
    #[error("non-finite coordinate in {what} at index {index}")]
    NonFinite {
        /// Which array holds it (`"mesh vertices"`, `"normals"`, ...).
        what: &'static str,
        /// The index of the offending point or vertex in that array.
        index: usize,
    },
    /// A face refers to a vertex that does not exist.
    #[error("face {face} refers to vertex {vertex}, but the mesh has {vertex_count} vertices")]
    FaceIndex {
        /// Index of the face.
        face: usize,
        /// The vertex index it names.
        vertex: usize,
        /// How many vertices the mesh has (valid indices are `0..vertex_count`).
        vertex_count: usize,
    },
    /// There are too few points or faces to define an object.
    #[error("{what} is empty or too small: {count} {unit} (need at least {min})")]
    TooSmall {
        /// What is too small (`"mesh"`, `"point cloud"`, `"partial view"`, ...).
        what: &'static str,
        /// How many elements it has.
        count: usize,
        /// What is counted (`"faces"`, `"points"`, ...).
        unit: &'static str,
        /// The fewest that is accepted.
        min: usize,
    },
    /// All points coincide (or lie in a plane/line where a volume is needed).
    #[error("degenerate object: its bounding box has zero extent ({extent:?} m)")]
    Degenerate {
        /// The bounding box's side lengths along x, y, z, in metres.
        extent: [f64; 3],
    },
    /// An array has the wrong shape.
    #[error("expected an N×3 array of points, got shape {shape:?}")]
    Shape {
        /// The shape that was found.
        shape: Vec<usize>,
    },
    /// A problem a file's contents have beyond its syntax (a non-finite coordinate, a face index
    /// out of range, an array of the wrong shape): the file, then the problem.
    #[error("{}: {source}", path.display())]
    InFile {
        /// The file.
        path: PathBuf,
        /// What is wrong with what it holds.
        source: Box<GeometryError>,
    },
    /// A parameter is out of its valid range.
    #[error("invalid parameter {name}: {reason}")]
    Parameter {
        /// The parameter's name.
        name: &'static str,
        /// Why its value was rejected.
        reason: String,
    },
}

impl GeometryError {
    /// The problem itself: for [`GeometryError::InFile`] the error it wraps, else `self`.
    pub fn cause(&self) -> &GeometryError {
        match self {
            GeometryError::InFile { source, .. } => source.cause(),
            other => other,
        }
    }

    /// `self`, naming `path` unless it already names a file.
    pub(crate) fn in_file(self, path: &std::path::Path) -> GeometryError {
        match self {
            GeometryError::Io { .. }
            | GeometryError::Malformed { .. }
            | GeometryError::UnsupportedExtension { .. }
            | GeometryError::InFile { .. } => self,
            other => GeometryError::InFile { path: path.to_path_buf(), source: Box::new(other) },
        }
    }
}
