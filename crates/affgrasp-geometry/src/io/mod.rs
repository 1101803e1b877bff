//! Reading and writing meshes and point clouds. Units are metres throughout.
//!
//! | extension | as a mesh | as a point cloud |
//! |---|---|---|
//! | `.obj` | yes (mesh-loader) | its vertices |
//! | `.stl` | yes (mesh-loader) | its vertices |
//! | `.ply` | yes, when it has faces (ply-rs-bw) | its vertices |
//! | `.xyz` | – | `x y z` per line (extra columns are normals `nx ny nz` when there are six) |
//! | `.npy` | – | an N×3 float32 or float64 array |

mod npy;
mod obj;
mod obj_stl;
mod ply;
mod xyz;

pub use npy::{read_npy, read_npy_points, write_npy, NpyArray, NpyDtype};
pub use obj::write_obj;
pub use ply::{read_ply, write_ply, PlyData};

use crate::{GeometryError, PointCloud, TriMesh};
use std::path::{Path, PathBuf};

/// Distance below which loaders merge duplicate vertices (metres).
pub const WELD_TOLERANCE: f64 = 1e-9;

/// Loads a triangle mesh from an OBJ, STL or PLY file, welding duplicate vertices.
pub fn load_mesh(path: impl AsRef<Path>) -> Result<TriMesh, GeometryError> {
    let path = path.as_ref();
    let mesh = match extension(path)?.as_str() {
        "obj" => obj_stl::load(path, obj_stl::Format::Obj)?,
        "stl" => obj_stl::load(path, obj_stl::Format::Stl)?,
        "ply" => {
            let data = read_ply(path)?;
            match data.faces {
                Some(faces) if !faces.is_empty() => TriMesh::new(data.points, faces)?,
                _ => {
                    return Err(GeometryError::Malformed {
                        path: path.to_path_buf(),
                        format: "PLY",
                        reason: "the file has no faces; load it as a point cloud instead".into(),
                    })
                }
            }
        }
        other => return Err(unsupported(path, other)),
    };
    mesh.welded(WELD_TOLERANCE).map_err(|_| malformed(path, "mesh", "every triangle is degenerate (zero area)"))
}

/// Loads a point cloud from PLY, XYZ or `.npy`, or the vertices of an OBJ/STL mesh.
pub fn load_point_cloud(path: impl AsRef<Path>) -> Result<PointCloud, GeometryError> {
    let path = path.as_ref();
    match extension(path)?.as_str() {
        "ply" => {
            let data = read_ply(path)?;
            match data.normals {
                Some(n) => PointCloud::with_normals(data.points, n),
                None => PointCloud::new(data.points),
            }
        }
        "xyz" => xyz::load(path),
        "npy" => PointCloud::new(read_npy_points(path)?),
        "obj" | "stl" => PointCloud::new(load_mesh(path)?.vertices().to_vec()),
        other => Err(unsupported(path, other)),
    }
}

/// True when the file's extension names a mesh format with faces (OBJ, STL, or PLY with faces).
pub fn is_mesh_file(path: impl AsRef<Path>) -> Result<bool, GeometryError> {
    let path = path.as_ref();
    Ok(match extension(path)?.as_str() {
        "obj" | "stl" => true,
        "ply" => read_ply(path)?.faces.is_some_and(|f| !f.is_empty()),
        _ => false,
    })
}

fn extension(path: &Path) -> Result<String, GeometryError> {
    if !path.exists() {
        return Err(GeometryError::Io {
            path: path.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
        });
    }
    Ok(path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase())
}

fn unsupported(path: &Path, ext: &str) -> GeometryError {
    GeometryError::UnsupportedExtension { path: path.to_path_buf(), extension: ext.to_string() }
}

pub(crate) fn read_file(path: &Path) -> Result<Vec<u8>, GeometryError> {
    std::fs::read(path).map_err(|source| GeometryError::Io { path: path.to_path_buf(), source })
}

pub(crate) fn malformed(path: &Path, format: &'static str, reason: impl Into<String>) -> GeometryError {
    GeometryError::Malformed { path: PathBuf::from(path), format, reason: reason.into() }
}
