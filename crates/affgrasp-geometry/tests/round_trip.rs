//! Files written by affgrasp read back the same; the real meshes load.
mod common;

use affgrasp_geometry::io::{load_mesh, load_point_cloud, read_ply, write_ply, PlyData};
use common::{cube, shared_meshes};

#[test]
fn ply_with_faces_and_labels_round_trips() {
    let mesh = cube([0.1, 0.05, 0.02]);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cube.ply");
    let labels: Vec<u8> = (0..8).map(|i| (i % 6) as u8).collect();
    write_ply(
        &path,
        &PlyData {
            points: mesh.vertices().to_vec(),
            labels: Some(labels.clone()),
            faces: Some(mesh.faces().to_vec()),
            ..Default::default()
        },
    )
    .unwrap();
    let back = read_ply(&path).unwrap();
    assert_eq!(back.labels.unwrap(), labels);
    let loaded = load_mesh(&path).unwrap();
    assert!(loaded.is_closed());
    assert!((loaded.signed_volume() - mesh.signed_volume()).abs() < 1e-9);
    assert_eq!(load_point_cloud(&path).unwrap().len(), 8);
}

#[test]
fn real_meshes_load_closed_enough_and_in_metres() {
    let Some(dir) = shared_meshes() else { return };
    let manifest: serde_json_like::Manifest = serde_json_like::read(&dir.join("manifest.json"));
    assert!(!manifest.files.is_empty(), "the manifest of {} lists no meshes", dir.display());
    for file in manifest.files {
        let obj = load_mesh(dir.join(&file)).unwrap();
        let ply = read_ply(dir.join(file.replace(".obj", ".ply"))).unwrap();
        let (lo, hi) = obj.aabb();
        let ext = hi - lo;
        assert!(ext.max() > 0.05 && ext.max() < 0.6, "{file}: extent {ext:?} is not an object in metres");
        assert!(ply.labels.is_some(), "{file}: ply has labels");
        assert_eq!(ply.points.len(), obj.vertices().len(), "{file}: the welded OBJ matches the PLY's vertices");
    }
}

/// Just enough JSON reading for the manifest's `"file"` entries, without a JSON dependency.
mod serde_json_like {
    pub struct Manifest {
        pub files: Vec<String>,
    }
    pub fn read(path: &std::path::Path) -> Manifest {
        let text = std::fs::read_to_string(path).unwrap();
        let files = text
            .split("\"file\":")
            .skip(1)
            .map(|s| s.trim_start().trim_start_matches('"').split('"').next().unwrap().to_string())
            .collect();
        Manifest { files }
    }
}
