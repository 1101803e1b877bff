//! `affgrasp voxelize`: the 50³ grid of one object, as a NumPy file.

use super::input::ObjectArgs;
use super::{print_json, CliError};
use affgrasp::geometry::io::{write_npy, NpyArray};
use affgrasp::voxel::{sliding_windows, voxelize, GRID};
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    object: ObjectArgs,
    /// Output grid: a (50, 50, 50) uint8 .npy indexed [x, y, z].
    #[arg(long)]
    out: PathBuf,
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<(), CliError> {
    let cloud = a.object.points()?;
    let v = voxelize(&cloud)?;
    write_npy(&a.out, &NpyArray::from_u8(vec![GRID, GRID, GRID], v.grid.cells()))?;
    let windows = sliding_windows();
    let occupied_windows = windows.iter().filter(|w| !w.is_empty_in(&v.grid)).count();
    let o = v.transform.origin;
    if a.json {
        print_json(&serde_json::json!({
            "input": a.object.input, "out": a.out, "points": cloud.len(), "partial": a.object.view.partial,
            "occupied_voxels": v.grid.occupied_count(), "voxel_size_m": v.transform.voxel_size,
            "origin_m": [o.x, o.y, o.z], "windows": windows.len(), "non_empty_windows": occupied_windows,
        }))?;
    } else {
        say!(
            "{} points → {} occupied voxels of {GRID}³ ({:.2} mm voxels); {occupied_windows} of {} windows hold points → {}",
            cloud.len(),
            v.grid.occupied_count(),
            v.transform.voxel_size * 1000.0,
            windows.len(),
            a.out.display()
        );
    }
    Ok(())
}
