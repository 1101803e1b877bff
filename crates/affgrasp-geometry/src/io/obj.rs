//! Writing Wavefront OBJ (positions and triangles only).

use crate::{GeometryError, TriMesh};
use std::path::Path;

/// Writes `mesh` as an OBJ file (metres, 1-based indices, no normals or materials).
pub fn write_obj(path: impl AsRef<Path>, mesh: &TriMesh) -> Result<(), GeometryError> {
    let path = path.as_ref();
    let mut text = String::with_capacity(mesh.vertices().len() * 40 + mesh.faces().len() * 24);
    text.push_str("# affgrasp mesh, metres\n");
    for v in mesh.vertices() {
        text.push_str(&format!("v {:.7} {:.7} {:.7}\n", v.x, v.y, v.z));
    }
    for f in mesh.faces() {
        text.push_str(&format!("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1));
    }
    let io = |source| GeometryError::Io { path: path.to_path_buf(), source };
    super::write_atomically(path, text.as_bytes()).map_err(io)
}
