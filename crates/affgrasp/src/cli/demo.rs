//! The main job on bundled defaults. Today it runs the pipeline's first stages (Algorithm 1,
//! lines 1–2 and 12) on the bundled example objects: load, sample densely or render a partial
//! view, voxelize, cut the sliding windows.

use super::input::{object_points, ViewOptions};
use super::{print_json, CliError};
use affgrasp_geometry::io::{write_npy, NpyArray};
use affgrasp_voxel::{sliding_windows, voxelize, GRID};
use std::path::{Path, PathBuf};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Objects to run on (default: every file in the bundled assets/examples/).
    objects: Vec<PathBuf>,
    /// Where to write the grids.
    #[arg(long, default_value = "out/demo")]
    out: PathBuf,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    json: bool,
}

/// The bundled example objects (made by `affgrasp synth`), found from the working directory or
/// from this crate's location in the repository.
fn bundled_examples() -> Result<Vec<PathBuf>, CliError> {
    let candidates = [PathBuf::from("assets/examples"), Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/examples")];
    let dir = candidates.iter().find(|d| d.is_dir()).ok_or_else(|| CliError::Usage("cannot find assets/examples; run from the repository root or name the objects".into()))?;
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|source| affgrasp_geometry::GeometryError::Io { path: dir.clone(), source })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "ply"))
        .collect();
    files.sort();
    Ok(files)
}

pub fn run(a: Args) -> Result<(), CliError> {
    let objects = if a.objects.is_empty() { bundled_examples()? } else { a.objects.clone() };
    std::fs::create_dir_all(&a.out).map_err(|source| affgrasp_geometry::GeometryError::Io { path: a.out.clone(), source })?;
    let windows = sliding_windows();
    let mut rows = Vec::new();
    if !a.json {
        println!("{:<28} {:>8} {:>9} {:>9} {:>8} {:>9}", "object", "view", "points", "voxels", "mm/vox", "windows");
    }
    for path in &objects {
        let name = path.file_stem().and_then(|s| s.to_str()).unwrap_or("object").to_string();
        for partial in [false, true] {
            let start = std::time::Instant::now();
            let view = ViewOptions { partial, view_seed: 1, surface_points: 30_000, seed: 0 };
            let cloud = object_points(path, &view)?;
            let v = voxelize(&cloud)?;
            let busy = windows.iter().filter(|w| !w.is_empty_in(&v.grid)).count();
            let kind = if partial { "partial" } else { "full" };
            let out = a.out.join(format!("{name}.{kind}.grid.npy"));
            write_npy(&out, &NpyArray::from_u8(vec![GRID, GRID, GRID], v.grid.cells()))?;
            let secs = start.elapsed().as_secs_f64();
            if !a.json {
                println!("{name:<28} {kind:>8} {:>9} {:>9} {:>8.2} {:>5}/{}", cloud.len(), v.grid.occupied_count(), v.transform.voxel_size * 1e3, busy, windows.len());
            }
            rows.push(serde_json::json!({
                "object": path, "view": kind, "points": cloud.len(), "occupied_voxels": v.grid.occupied_count(),
                "voxel_size_m": v.transform.voxel_size, "non_empty_windows": busy, "windows": windows.len(),
                "grid": out, "seconds": secs,
            }));
        }
    }
    if a.json {
        print_json(&serde_json::json!({"version": 1, "results": rows}));
    } else {
        println!("grids written to {}", a.out.display());
    }
    Ok(())
}
