//! OBJ and STL through mesh-loader, which returns one vertex per triangle corner for many files;
//! [`super::load_mesh`] welds them.

use super::malformed;
use crate::{GeometryError, Point, TriMesh};
use std::path::Path;

pub(super) enum Format {
    Obj,
    Stl,
}

pub(super) fn parse(bytes: &[u8], path: &Path, format: Format) -> Result<TriMesh, GeometryError> {
    if matches!(format, Format::Stl) {
        check_binary_stl_length(path, bytes)?;
    }
    let loader = mesh_loader::Loader::default().merge_meshes(true);
    let (name, scene) = match format {
        // Material libraries are irrelevant to geometry: answer every side-file request empty.
        Format::Obj => ("OBJ", loader.load_obj_from_slice_with_reader(bytes, path, |_| Ok(Vec::new()))),
        Format::Stl => ("STL", loader.load_stl_from_slice(bytes, path)),
    };
    let scene = scene.map_err(|e| malformed(path, name, e.to_string()))?;
    let mut vertices = Vec::new();
    let mut faces = Vec::new();
    for mesh in &scene.meshes {
        let base = vertices.len() as u32;
        vertices.extend(mesh.vertices.iter().map(|v| Point::new(v[0] as f64, v[1] as f64, v[2] as f64)));
        faces.extend(mesh.faces.iter().map(|f| [f[0] + base, f[1] + base, f[2] + base]));
    }
    if faces.is_empty() {
        return Err(malformed(path, name, "no triangles found"));
    }
    TriMesh::new(vertices, faces)
}

/// mesh-loader reads what a truncated binary STL holds without complaint; the header's triangle
/// count says how long the file must be (84 + 50 bytes per triangle).
fn check_binary_stl_length(path: &Path, bytes: &[u8]) -> Result<(), GeometryError> {
    let ascii = bytes.trim_ascii_start().starts_with(b"solid") && bytes.windows(8).any(|w| w == b"endsolid");
    if ascii {
        return Ok(());
    }
    if bytes.len() < 84 {
        return Err(malformed(path, "STL", format!("{} bytes is shorter than a binary STL header", bytes.len())));
    }
    let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
    let expected = 84 + 50 * count;
    if bytes.len() < expected {
        return Err(malformed(path, "STL", format!("truncated: {count} triangles need {expected} bytes, file has {}", bytes.len())));
    }
    Ok(())
}
