//! Writes the starting corpus of every fuzz target into `<out>/<target>/`, from affgrasp's own
//! writers and the files it ships. The committed corpora (`fuzz/corpus/`) grew from these.
//!
//! `cargo run -p affgrasp-fuzz --example write_seeds -- fuzz/corpus`

use affgrasp_geometry::io::{write_npy, write_obj, write_ply, NpyArray, PlyData};
use affgrasp_geometry::{sample_surface, DepthImage, Intrinsics, TriMesh, Vector};
use affgrasp_scene::{write_depth_png, CameraInfo, CameraPose};
use nalgebra::{Isometry3, Vector3};
use std::path::{Path, PathBuf};

type Error = Box<dyn std::error::Error>;

fn main() -> Result<(), Error> {
    let out = PathBuf::from(std::env::args().nth(1).ok_or("usage: write_seeds OUT_DIR")?);
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mesh = TriMesh::cuboid([0.02, 0.03, 0.05])?;
    let samples = sample_surface(&mesh, 200, 1)?.cloud;
    let normals_of_samples = samples.normals().ok_or("samples carry normals")?;

    let dir = folder(&out, "obj")?;
    write_obj(dir.join("cuboid.obj"), &mesh)?;

    let dir = folder(&out, "stl")?;
    std::fs::write(dir.join("cuboid_ascii.stl"), ascii_stl(&mesh))?;
    std::fs::write(dir.join("cuboid_binary.stl"), binary_stl(&mesh))?;

    let dir = folder(&out, "ply")?;
    let labels: Vec<u8> = (0..mesh.vertices().len()).map(|i| (i % 3) as u8).collect();
    let normals: Vec<Vector> = mesh.vertices().iter().map(|p| p.coords.normalize()).collect();
    let full = PlyData {
        points: mesh.vertices().to_vec(),
        normals: Some(normals),
        labels: Some(labels),
        faces: Some(mesh.faces().to_vec()),
        scalars: vec![],
    };
    write_ply(dir.join("binary_le_labels_faces.ply"), &full)?;
    write_ply(dir.join("binary_le_points.ply"), &PlyData { points: samples.points().to_vec(), ..PlyData::default() })?;
    std::fs::write(dir.join("ascii_labels_faces.ply"), ascii_ply(&full))?;
    std::fs::write(dir.join("binary_be_faces.ply"), big_endian_ply(&mesh))?;

    let dir = folder(&out, "xyz")?;
    let xyz: String = samples.points().iter().map(|p| format!("{} {} {}\n", p.x, p.y, p.z)).collect();
    std::fs::write(dir.join("points.xyz"), xyz)?;
    let xyzn: String = samples
        .points()
        .iter()
        .zip(normals_of_samples)
        .map(|(p, n)| format!("{},{},{},{},{},{}\n", p.x, p.y, p.z, n.x, n.y, n.z))
        .collect();
    std::fs::write(dir.join("points_normals.xyz"), format!("# x y z nx ny nz\n{xyzn}"))?;

    let flat: Vec<f32> = samples.points().iter().flat_map(|p| [p.x as f32, p.y as f32, p.z as f32]).collect();
    let dir = folder(&out, "npy")?;
    write_npy(dir.join("points_f32.npy"), &NpyArray::from_f32(vec![samples.points().len(), 3], &flat))?;
    write_npy(dir.join("grid_u8.npy"), &NpyArray::from_u8(vec![2, 2, 2], &[0, 1, 0, 1, 1, 0, 1, 0]))?;

    let dir = folder(&out, "detect")?;
    std::fs::write(dir.join("cuboid_samples.bin"), flat.iter().flat_map(|v| v.to_le_bytes()).collect::<Vec<u8>>())?;

    let fixtures = root.join("crates/affgrasp-cnn/tests/fixtures");
    copy(&root.join("assets/weights/aff_cnn.json"), &folder(&out, "model_card")?)?;
    copy(&root.join("assets/weights/co_cnn.json"), &folder(&out, "model_card")?)?;
    copy(&fixtures.join("tiny_aff_ceil.safetensors"), &folder(&out, "safetensors")?)?;
    for name in ["tiny_aff_ceil.onnx", "tiny_aff_ceil.matmul.onnx", "tiny_aff_ceil.float64.onnx"] {
        copy(&fixtures.join(name), &folder(&out, "onnx")?)?;
    }
    copy(&root.join("assets/robots/sdh.urdf"), &folder(&out, "urdf")?)?;
    copy(&root.join("assets/workcell/kr5_table.json"), &folder(&out, "workcell")?)?;
    copy(&root.join("assets/weights/affordance_threshold.json"), &folder(&out, "threshold_file")?)?;
    std::fs::write(
        folder(&out, "manifest")?.join("manifest.json"),
        r#"{"meshes": [{"file": "mug.obj", "labels": "mug.ply", "class": "mug", "orientation_bin": 3},
 {"file": "can.obj", "labels": "can.ply", "class": "can", "orientation_bin": null}]}"#,
    )?;

    let info = CameraInfo::new(&Intrinsics::structured_light_vga(), 0.001);
    std::fs::write(folder(&out, "camera_info")?.join("intrinsics.json"), serde_json::to_string_pretty(&info)?)?;
    let pose = CameraPose::new(&Isometry3::new(Vector3::new(0.8, 0.1, 0.6), Vector3::new(0.1, 2.0, 0.3)));
    std::fs::write(folder(&out, "camera_pose")?.join("camera_pose.json"), serde_json::to_string_pretty(&pose)?)?;
    let small = affgrasp_fuzz::DEPTH_PNG_INFO;
    let depth_m = (0..small.width * small.height).map(|i| if i % 7 == 0 { 0.0 } else { 0.5 + 0.001 * i as f64 }).collect();
    write_depth_png(
        &folder(&out, "depth_png")?.join("depth.png"),
        &DepthImage { width: small.width, height: small.height, depth_m },
        0.001,
    )?;
    Ok(())
}

fn folder(out: &Path, target: &str) -> Result<PathBuf, Error> {
    let dir = out.join(target);
    std::fs::create_dir_all(&dir)?;
    Ok(dir)
}

fn copy(file: &Path, dir: &Path) -> Result<(), Error> {
    std::fs::copy(file, dir.join(file.file_name().ok_or("a file name")?))?;
    Ok(())
}

fn triangles(mesh: &TriMesh) -> impl Iterator<Item = [[f32; 3]; 3]> + '_ {
    mesh.faces().iter().map(|f| f.map(|i| mesh.vertices()[i as usize]).map(|p| [p.x as f32, p.y as f32, p.z as f32]))
}

fn ascii_stl(mesh: &TriMesh) -> String {
    let mut s = String::from("solid cuboid\n");
    for t in triangles(mesh) {
        s.push_str("  facet normal 0 0 0\n    outer loop\n");
        for v in t {
            s.push_str(&format!("      vertex {} {} {}\n", v[0], v[1], v[2]));
        }
        s.push_str("    endloop\n  endfacet\n");
    }
    s + "endsolid cuboid\n"
}

fn binary_stl(mesh: &TriMesh) -> Vec<u8> {
    let mut b = vec![0u8; 80];
    b.extend_from_slice(&(mesh.faces().len() as u32).to_le_bytes());
    for t in triangles(mesh) {
        b.extend_from_slice(&[0u8; 12]);
        for v in t {
            v.iter().for_each(|c| b.extend_from_slice(&c.to_le_bytes()));
        }
        b.extend_from_slice(&[0, 0]);
    }
    b
}

fn ascii_ply(data: &PlyData) -> String {
    let faces = data.faces.as_deref().unwrap_or(&[]);
    let mut s = format!(
        "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\nproperty uchar label\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        data.points.len(),
        faces.len()
    );
    let normals = data.normals.as_deref().unwrap_or(&[]);
    let labels = data.labels.as_deref().unwrap_or(&[]);
    for ((p, n), l) in data.points.iter().zip(normals).zip(labels) {
        s.push_str(&format!("{} {} {} {} {} {} {l}\n", p.x, p.y, p.z, n.x, n.y, n.z));
    }
    for f in faces {
        s.push_str(&format!("3 {} {} {}\n", f[0], f[1], f[2]));
    }
    s
}

fn big_endian_ply(mesh: &TriMesh) -> Vec<u8> {
    let header = format!(
        "ply\nformat binary_big_endian 1.0\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\nelement face {}\nproperty list uchar uint vertex_indices\nend_header\n",
        mesh.vertices().len(),
        mesh.faces().len()
    );
    let mut b = header.into_bytes();
    for p in mesh.vertices() {
        [p.x, p.y, p.z].iter().for_each(|c| b.extend_from_slice(&c.to_be_bytes()));
    }
    for f in mesh.faces() {
        b.push(3);
        f.iter().for_each(|i| b.extend_from_slice(&i.to_be_bytes()));
    }
    b
}
