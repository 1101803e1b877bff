//! Mesh and point-cloud files: OBJ, STL (ASCII and binary), PLY (ASCII and both binary byte
//! orders, with and without labels and faces), XYZ, NPY.

use affgrasp_geometry::io::{parse_mesh, parse_npy, parse_ply, parse_point_cloud, FileFormat};
use affgrasp_geometry::{PointCloud, TriMesh};
use std::path::Path;

const ORIGIN: &str = "fuzz-input";

pub(crate) fn obj(data: &[u8]) {
    mesh_and_cloud(data, FileFormat::Obj);
}

pub(crate) fn stl(data: &[u8]) {
    mesh_and_cloud(data, FileFormat::Stl);
}

pub(crate) fn ply(data: &[u8]) {
    if let Ok(ply) = parse_ply(data, Path::new(ORIGIN)) {
        let n = ply.points.len();
        assert!(ply.normals.as_ref().is_none_or(|v| v.len() == n), "one normal per vertex");
        assert!(ply.labels.as_ref().is_none_or(|v| v.len() == n), "one label per vertex");
    }
    mesh_and_cloud(data, FileFormat::Ply);
}

pub(crate) fn xyz(data: &[u8]) {
    if let Ok(cloud) = parse_point_cloud(data, FileFormat::Xyz, Path::new(ORIGIN)) {
        check_cloud(&cloud);
    }
}

pub(crate) fn npy(data: &[u8]) {
    if let Ok(array) = parse_npy(data, Path::new(ORIGIN)) {
        let elements: usize = array.shape.iter().product();
        assert_eq!(array.data.len() % elements.max(1), 0, "the data fills whole elements");
    }
    if let Ok(cloud) = parse_point_cloud(data, FileFormat::Npy, Path::new(ORIGIN)) {
        check_cloud(&cloud);
    }
}

fn mesh_and_cloud(data: &[u8], format: FileFormat) {
    if let Ok(mesh) = parse_mesh(data, format, Path::new(ORIGIN)) {
        check_mesh(&mesh);
    }
    if let Ok(cloud) = parse_point_cloud(data, format, Path::new(ORIGIN)) {
        check_cloud(&cloud);
    }
}

/// What [`TriMesh`] promises: finite vertices, at least one face, every index in range.
fn check_mesh(mesh: &TriMesh) {
    let n = mesh.vertices().len();
    assert!(!mesh.faces().is_empty(), "a mesh has a face");
    assert!(mesh.vertices().iter().all(|p| p.coords.iter().all(|c| c.is_finite())), "finite vertices");
    assert!(mesh.faces().iter().flatten().all(|&i| (i as usize) < n), "face indices in range");
}

/// What [`PointCloud`] promises: finite points, and a normal per point where there are normals.
fn check_cloud(cloud: &PointCloud) {
    assert!(cloud.points().iter().all(|p| p.coords.iter().all(|c| c.is_finite())), "finite points");
    assert!(cloud.normals().is_none_or(|n| n.len() == cloud.points().len()), "one normal per point");
}
