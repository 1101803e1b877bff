//! Every kind of bad input is a clear error, never a panic.
mod common;

use affgrasp_geometry::io::{load_mesh, load_point_cloud};
use affgrasp_geometry::{GeometryError, Point, PointCloud, TriMesh};
use tempfile::TempDir;

fn write(dir: &TempDir, name: &str, contents: &[u8]) -> std::path::PathBuf {
    let path = dir.path().join(name);
    std::fs::write(&path, contents).unwrap();
    path
}

#[test]
fn missing_file_names_the_path() {
    let err = load_mesh("/nonexistent/thing.obj").unwrap_err();
    assert!(matches!(err, GeometryError::Io { .. }));
    assert!(err.to_string().contains("/nonexistent/thing.obj"));
}

#[test]
fn unknown_extension_is_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(&dir, "mesh.dae", b"<xml/>");
    let err = load_mesh(&path).unwrap_err();
    assert!(matches!(err, GeometryError::UnsupportedExtension { .. }), "{err}");
    assert!(err.to_string().contains("dae"));
    assert!(load_point_cloud(write(&dir, "c.txt", b"1 2 3")).is_err());
}

#[test]
fn malformed_obj_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(&dir, "bad.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    assert!(load_mesh(&path).is_err());
    let garbage = write(&dir, "garbage.obj", b"this is not an obj\x00\xff\xfe");
    assert!(load_mesh(&garbage).is_err());
    let empty = write(&dir, "empty.obj", b"");
    assert!(load_mesh(&empty).is_err());
}

#[test]
fn truncated_stl_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    // Binary STL: 80-byte header, a count of 2 triangles, but only one present.
    let mut bytes = vec![0u8; 80];
    bytes.extend_from_slice(&2u32.to_le_bytes());
    bytes.extend_from_slice(&[0u8; 50]);
    let path = write(&dir, "trunc.stl", &bytes);
    assert!(load_mesh(&path).is_err());
}

#[test]
fn truncated_ply_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let text = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n";
    let path = write(&dir, "trunc.ply", text);
    let err = load_mesh(&path).unwrap_err();
    assert!(matches!(err, GeometryError::Malformed { format: "PLY", .. }), "{err}");
}

#[test]
fn ply_face_index_out_of_range_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let text = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n";
    let err = load_mesh(write(&dir, "range.ply", text)).unwrap_err();
    assert!(matches!(err.cause(), GeometryError::FaceIndex { vertex: 7, .. }), "{err}");
    assert!(err.to_string().starts_with(&format!("{}: face 0", dir.path().join("range.ply").display())), "names the file: {err}");
}

#[test]
fn nan_and_infinite_coordinates_are_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let err = load_point_cloud(write(&dir, "nan.xyz", b"0 0 0\nnan 1 2\n")).unwrap_err();
    assert!(matches!(err.cause(), GeometryError::NonFinite { index: 1, .. }), "{err}");
    assert!(err.to_string().contains("nan.xyz: non-finite"), "names the file: {err}");
    let err = load_point_cloud(write(&dir, "inf.xyz", b"0 0 0\n1 inf 2\n")).unwrap_err();
    assert!(matches!(err.cause(), GeometryError::NonFinite { .. }), "{err}");
    let err = TriMesh::new(vec![Point::new(f64::NAN, 0., 0.); 3], vec![[0, 1, 2]]).unwrap_err();
    assert!(matches!(err, GeometryError::NonFinite { .. }));
}

#[test]
fn empty_and_single_point_clouds_cannot_describe_an_object() {
    let dir = tempfile::tempdir().unwrap();
    let empty = load_point_cloud(write(&dir, "empty.xyz", b"# nothing\n")).unwrap();
    assert!(matches!(empty.validate_object(), Err(GeometryError::TooSmall { count: 0, .. })));
    let single = PointCloud::new(vec![Point::new(1., 2., 3.)]).unwrap();
    assert!(matches!(single.validate_object(), Err(GeometryError::TooSmall { count: 1, .. })));
}

#[test]
fn zero_extent_object_is_degenerate() {
    let same = PointCloud::new(vec![Point::new(0.1, 0.2, 0.3); 10]).unwrap();
    assert!(matches!(same.validate_object(), Err(GeometryError::Degenerate { .. })));
}

#[test]
fn npy_with_wrong_shape_or_truncation_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("wrong.npy");
    affgrasp_geometry::io::write_npy(&path, &affgrasp_geometry::io::NpyArray::from_f32(vec![2, 2], &[0.; 4])).unwrap();
    assert!(matches!(load_point_cloud(&path).unwrap_err().cause(), GeometryError::Shape { .. }));
    let good = dir.path().join("good.npy");
    affgrasp_geometry::io::write_npy(&good, &affgrasp_geometry::io::NpyArray::from_f32(vec![2, 3], &[0.; 6])).unwrap();
    let mut bytes = std::fs::read(&good).unwrap();
    bytes.truncate(bytes.len() - 5);
    let trunc = dir.path().join("trunc.npy");
    std::fs::write(&trunc, bytes).unwrap();
    let err = load_point_cloud(&trunc).unwrap_err();
    assert!(err.to_string().contains("truncated"), "{err}");
}

#[test]
fn xyz_with_ragged_rows_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let err = load_point_cloud(write(&dir, "ragged.xyz", b"0 0 0\n1 2\n")).unwrap_err();
    assert!(err.to_string().contains("line 2"), "{err}");
}

/// Regression: the PLY header error printed the grammar's debug dump (`ExpectedSet { … }`).
#[test]
fn ply_header_error_is_one_sentence_without_the_parsers_debug_dump() {
    let dir = tempfile::tempdir().unwrap();
    let text = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty flot y\nend_header\n";
    let err = load_point_cloud(write(&dir, "typo.ply", text)).unwrap_err().to_string();
    assert!(!err.contains('\n') && !err.contains("ExpectedSet") && !err.contains('{'), "{err}");
    assert!(err.contains("typo.ply") && err.contains("line 5") && err.contains("property flot y") && err.contains("float"), "{err}");
    let err = load_point_cloud(write(&dir, "magic.ply", b"plx\n")).unwrap_err().to_string();
    assert!(!err.contains('\n') && !err.contains("ExpectedSet") && err.contains("magic number"), "{err}");
}

/// Regression (fuzz target `obj` and `ply`, fuzz/regressions/*/weld_key_overflow.*): a finite
/// vertex far beyond the weld tolerance's grid (1e300 m) overflowed the neighbour-cell key.
#[test]
fn regression_welding_a_vertex_far_beyond_the_weld_grid_does_not_overflow() {
    let far = Point::new(1e300, -1e300, 0.0);
    let mesh = TriMesh::new(vec![Point::new(0., 0., 0.), Point::new(1., 0., 0.), far], vec![[0, 1, 2]]).unwrap();
    let welded = mesh.welded(affgrasp_geometry::io::WELD_TOLERANCE).unwrap();
    assert_eq!(welded.vertices().len(), 3);
    for file in ["obj/weld_key_overflow.obj", "ply/weld_key_overflow.ply"] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/regressions").join(file);
        let _ = load_mesh(&path);
    }
}
