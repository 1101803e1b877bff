//! The real meshes of `shared/meshes` must fall inside each class's generated size range.
//! Skips with a note when the shared folder is absent, except under CI (`CI=true`), where a
//! missing folder fails.

use affgrasp_core::ObjectClass;
use affgrasp_synth::generate;
use std::path::Path;

#[path = "../../../tests/support/shared_meshes.rs"]
mod shared;
use shared::shared_meshes as meshes_dir;

const SEEDS: u64 = 300;
/// Slack on the generated span: a real mesh may lie up to 10 % beyond the extreme instances.
const SLACK: f64 = 0.10;

/// Vertices of an OBJ file (only the `v` lines matter for extents).
fn obj_vertices(path: &Path) -> Vec<[f64; 3]> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|l| {
            let c: Vec<f64> = l.split_whitespace().take(3).map(|t| t.parse().expect("vertex coordinate")).collect();
            [c[0], c[1], c[2]]
        })
        .collect()
}

fn extents(points: impl Iterator<Item = [f64; 3]>) -> [f64; 3] {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]]
}

/// What is compared: x, y, z extents for oriented classes; for rotationally symmetric ones
/// the larger and smaller xy extent and the height.
fn measures(class: ObjectClass, e: [f64; 3]) -> [f64; 3] {
    if class.is_rotationally_symmetric() {
        [e[0].max(e[1]), e[0].min(e[1]), e[2]]
    } else {
        e
    }
}

#[test]
fn real_meshes_lie_within_the_generated_size_ranges() {
    let Some(dir) = meshes_dir() else { return };
    let manifest: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap();
    let meshes = manifest["meshes"].as_array().unwrap();
    assert!(!meshes.is_empty(), "the manifest of {} lists no meshes", dir.display());
    let mut failures = Vec::new();
    for entry in meshes {
        let class: ObjectClass = entry["class"].as_str().unwrap().parse().unwrap();
        let angle = -entry["rotation_deg_about_z"].as_f64().unwrap().to_radians();
        let (s, c) = angle.sin_cos();
        let vertices = obj_vertices(&dir.join(entry["file"].as_str().unwrap()));
        let real = measures(class, extents(vertices.iter().map(|p| [c * p[0] - s * p[1], s * p[0] + c * p[1], p[2]])));
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [0.0f64; 3];
        for seed in 0..SEEDS {
            let o = generate(class, seed).unwrap();
            let m = measures(class, extents(o.mesh.vertices().iter().map(|p| [p.x, p.y, p.z])));
            for k in 0..3 {
                lo[k] = lo[k].min(m[k]);
                hi[k] = hi[k].max(m[k]);
            }
        }
        let names = if class.is_rotationally_symmetric() { ["xy major", "xy minor", "height"] } else { ["x", "y", "z"] };
        for k in 0..3 {
            let ok = real[k] >= lo[k] * (1.0 - SLACK) && real[k] <= hi[k] * (1.0 + SLACK);
            println!(
                "{:<12} {:<9} real {:.4} m   generated {:.4} .. {:.4} m   {}",
                class.name(),
                names[k],
                real[k],
                lo[k],
                hi[k],
                if ok { "ok" } else { "OUTSIDE" }
            );
            if !ok {
                failures.push(format!("{} {}", class, names[k]));
            }
        }
    }
    assert!(failures.is_empty(), "real meshes outside the generated range: {failures:?}");
}
