//! Reading and writing meshes and point clouds. Units are metres throughout. Files are written
//! whole or not at all ([`AtomicFile`]).
//!
//! | extension | as a mesh | as a point cloud |
//! |---|---|---|
//! | `.obj` | yes (mesh-loader) | its vertices |
//! | `.stl` | yes (mesh-loader) | its vertices |
//! | `.ply` | yes, when it has faces (ply-rs-bw) | its vertices |
//! | `.xyz` | – | `x y z` per line (extra columns are normals `nx ny nz` when there are six) |
//! | `.npy` | – | an N×3 float32 or float64 array |

mod atomic;
mod npy;
mod obj;
mod obj_stl;
mod ply;
mod xyz;

pub use atomic::{write_atomically, AtomicFile, PARTIAL_MARKER};
pub use npy::{parse_npy, read_npy, read_npy_points, write_npy, NpyArray, NpyDtype};
pub use obj::write_obj;
pub use ply::{parse_ply, read_ply, write_ply, PlyData};

use crate::{GeometryError, PointCloud, TriMesh};
use std::path::{Path, PathBuf};

/// Distance below which loaders merge duplicate vertices (metres).
pub const WELD_TOLERANCE: f64 = 1e-9;

/// A file format affgrasp reads, named by the file's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileFormat {
    /// Wavefront OBJ (`.obj`).
    Obj,
    /// STL, ASCII or binary (`.stl`).
    Stl,
    /// PLY, ASCII or binary of either byte order (`.ply`).
    Ply,
    /// Text, a point per line (`.xyz`).
    Xyz,
    /// A NumPy array (`.npy`).
    Npy,
}

impl FileFormat {
    /// The format `path`'s extension names (case-insensitive); the file need not exist.
    pub fn of_path(path: &Path) -> Result<Self, GeometryError> {
        let extension = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
        Ok(match extension.as_str() {
            "obj" => FileFormat::Obj,
            "stl" => FileFormat::Stl,
            "ply" => FileFormat::Ply,
            "xyz" => FileFormat::Xyz,
            "npy" => FileFormat::Npy,
            _ => return Err(GeometryError::UnsupportedExtension { path: path.to_path_buf(), extension }),
        })
    }

    fn extension(self) -> &'static str {
        match self {
            FileFormat::Obj => "obj",
            FileFormat::Stl => "stl",
            FileFormat::Ply => "ply",
            FileFormat::Xyz => "xyz",
            FileFormat::Npy => "npy",
        }
    }
}

/// Loads a triangle mesh from an OBJ, STL or PLY file, welding duplicate vertices.
pub fn load_mesh(path: impl AsRef<Path>) -> Result<TriMesh, GeometryError> {
    let path = path.as_ref();
    let format = existing_format(path)?;
    parse_mesh(&read_file(path)?, format, path)
}

/// Parses a mesh file's bytes (see [`load_mesh`]); `origin` names the file in error messages.
pub fn parse_mesh(bytes: &[u8], format: FileFormat, origin: &Path) -> Result<TriMesh, GeometryError> {
    mesh_of(bytes, format, origin).map_err(|e| e.in_file(origin))
}

fn mesh_of(bytes: &[u8], format: FileFormat, origin: &Path) -> Result<TriMesh, GeometryError> {
    let mesh = match format {
        FileFormat::Obj => obj_stl::parse(bytes, origin, obj_stl::Format::Obj)?,
        FileFormat::Stl => obj_stl::parse(bytes, origin, obj_stl::Format::Stl)?,
        FileFormat::Ply => {
            let data = parse_ply(bytes, origin)?;
            match data.faces {
                Some(faces) if !faces.is_empty() => TriMesh::new(data.points, faces)?,
                _ => return Err(malformed(origin, "PLY", "the file has no faces; load it as a point cloud instead")),
            }
        }
        FileFormat::Xyz | FileFormat::Npy => {
            return Err(GeometryError::UnsupportedExtension { path: origin.to_path_buf(), extension: format.extension().into() })
        }
    };
    mesh.welded(WELD_TOLERANCE).map_err(|_| malformed(origin, "mesh", "every triangle is degenerate (zero area)"))
}

/// Loads a point cloud from PLY, XYZ or `.npy`, or the vertices of an OBJ/STL mesh.
pub fn load_point_cloud(path: impl AsRef<Path>) -> Result<PointCloud, GeometryError> {
    let path = path.as_ref();
    let format = existing_format(path)?;
    parse_point_cloud(&read_file(path)?, format, path)
}

/// Parses a point-cloud file's bytes (see [`load_point_cloud`]); `origin` names the file in
/// error messages.
pub fn parse_point_cloud(bytes: &[u8], format: FileFormat, origin: &Path) -> Result<PointCloud, GeometryError> {
    cloud_of(bytes, format, origin).map_err(|e| e.in_file(origin))
}

fn cloud_of(bytes: &[u8], format: FileFormat, origin: &Path) -> Result<PointCloud, GeometryError> {
    match format {
        FileFormat::Ply => {
            let data = parse_ply(bytes, origin)?;
            match data.normals {
                Some(n) => PointCloud::with_normals(data.points, n),
                None => PointCloud::new(data.points),
            }
        }
        FileFormat::Xyz => xyz::parse(bytes, origin),
        FileFormat::Npy => PointCloud::new(npy::points(parse_npy(bytes, origin)?, origin)?),
        FileFormat::Obj | FileFormat::Stl => PointCloud::new(parse_mesh(bytes, format, origin)?.vertices().to_vec()),
    }
}

/// True when the file's extension names a mesh format with faces (OBJ, STL, or PLY with faces).
pub fn is_mesh_file(path: impl AsRef<Path>) -> Result<bool, GeometryError> {
    let path = path.as_ref();
    if !path.exists() {
        return Err(not_found(path));
    }
    Ok(match FileFormat::of_path(path) {
        Ok(FileFormat::Obj | FileFormat::Stl) => true,
        Ok(FileFormat::Ply) => read_ply(path)?.faces.is_some_and(|f| !f.is_empty()),
        _ => false,
    })
}

/// The format of a file that must exist (a missing file is reported before its extension).
fn existing_format(path: &Path) -> Result<FileFormat, GeometryError> {
    if !path.exists() {
        return Err(not_found(path));
    }
    FileFormat::of_path(path)
}

fn not_found(path: &Path) -> GeometryError {
    GeometryError::Io { path: path.to_path_buf(), source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file") }
}

pub(crate) fn read_file(path: &Path) -> Result<Vec<u8>, GeometryError> {
    std::fs::read(path).map_err(|source| GeometryError::Io { path: path.to_path_buf(), source })
}

pub(crate) fn malformed(path: &Path, format: &'static str, reason: impl Into<String>) -> GeometryError {
    GeometryError::Malformed { path: PathBuf::from(path), format, reason: reason.into() }
}
