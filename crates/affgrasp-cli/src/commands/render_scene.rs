//! `affgrasp render-scene`: a mesh resting on the workcell's table seen by the virtual depth
//! camera (a structured-light sensor's noise, quantisation, missing returns and flying pixels;
//! docs/sensor.md). Writes what a real camera's recorder would: `depth.png` (16-bit, mm),
//! `intrinsics.json`, `camera_pose.json`, and the scene's cloud `scene.ply` (world frame, the
//! label 1 on the object's points, 0 on the table's) — the inputs of `affgrasp grasp --scene`
//! and `--intrinsics`.

use super::CliError;
use affgrasp::geometry::io::{load_mesh, write_ply, PlyData};
use affgrasp::geometry::{Intrinsics, SensorNoise, TriMesh};
use affgrasp::pipeline::Pipeline;
use affgrasp::robot::ObjectPlacement;
use affgrasp::scene::{render_table_scene, write_depth_png, CameraPose, CameraView, TableTop};
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Mesh (.obj .stl .ply), metres, z up.
    input: PathBuf,
    /// Where the object rests on the table: x,y (metres, world) and the turn about z (degrees).
    #[arg(long, value_name = "X,Y,YAW", value_parser = super::grasp::parse_object_pose, allow_hyphen_values = true)]
    object_pose: Option<ObjectPlacement>,
    /// The camera's distance from the object (metres).
    #[arg(long, default_value_t = 0.7)]
    distance: f64,
    /// The camera's elevation above the table's plane (degrees).
    #[arg(long, default_value_t = 40.0)]
    elevation: f64,
    /// The camera's azimuth about the vertical through the object (degrees; 180: from the robot's side).
    #[arg(long, default_value_t = 180.0, allow_negative_numbers = true)]
    azimuth: f64,
    /// Seed of the sensor's noise.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// An exact camera: no noise, quantisation, missing returns or flying pixels.
    #[arg(long)]
    exact: bool,
    /// The folder to write into.
    #[arg(long, default_value = "out/scene")]
    out: PathBuf,
}

pub fn run(a: Args) -> Result<(), CliError> {
    let pipeline = Pipeline::bundled()?;
    let cell = &pipeline.robot().workcell;
    let mesh = load_mesh(&a.input)?;
    let placement = a.object_pose.unwrap_or(cell.default_object);
    let pose = cell.object_pose(&placement, mesh.vertices()).map_err(affgrasp::pipeline::PipelineError::from)?;
    let world = TriMesh::new(mesh.vertices().iter().map(|v| pose * v).collect(), mesh.faces().to_vec())?;
    let table = TableTop { center_xy_m: cell.table.center_xy_m, size_xy_m: cell.table.size_xy_m, top_z_m: cell.table.top_z_m };
    let view = CameraView { distance_m: a.distance, elevation_deg: a.elevation, azimuth_deg: a.azimuth };
    let noise = if a.exact { SensorNoise::exact() } else { SensorNoise::structured_light() };
    let intrinsics = Intrinsics::structured_light_vga();
    let scene = render_table_scene(&world, &table, &view, &intrinsics, &noise, a.seed).map_err(affgrasp::pipeline::PipelineError::from)?;
    std::fs::create_dir_all(&a.out).map_err(|source| CliError::Write { path: a.out.clone(), source })?;
    let scene_err = |e: affgrasp::scene::SceneError| CliError::Pipeline(e.into());
    write_depth_png(&a.out.join("depth.png"), &scene.image, scene.info.depth_scale_m).map_err(scene_err)?;
    write_json(&a.out.join("intrinsics.json"), &scene.info)?;
    write_json(&a.out.join("camera_pose.json"), &CameraPose::new(&scene.pose))?;
    let labels = scene.on_object.iter().map(|&o| u8::from(o)).collect();
    write_ply(a.out.join("scene.ply"), &PlyData { points: scene.points.clone(), labels: Some(labels), ..PlyData::default() })?;
    let object = scene.on_object.iter().filter(|&&o| o).count();
    say!(
        "{}: {} points ({} on the object) seen from {:.2} m at {:.0}° elevation, {:.0}° azimuth; wrote depth.png, intrinsics.json, camera_pose.json, scene.ply",
        a.out.display(),
        scene.points.len(),
        object,
        a.distance,
        a.elevation,
        a.azimuth
    );
    Ok(())
}

/// Writes `value` as pretty JSON.
fn write_json(path: &std::path::Path, value: &impl serde::Serialize) -> Result<(), CliError> {
    let text = serde_json::to_string_pretty(value).expect("camera files serialise") + "\n";
    affgrasp::geometry::io::write_atomically(path, text.as_bytes()).map_err(|source| CliError::Write { path: path.to_path_buf(), source })
}
