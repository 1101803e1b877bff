use super::{print_json, CliError};
use affgrasp::core::ObjectClass;
use affgrasp::geometry::io::{write_obj, write_ply, PlyData};
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Object class: bottle, can, hammer, knife, mug, pan, pen, screwdriver, spoon, wine_glass.
    #[arg(long)]
    class: String,
    /// Instance seed.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Output file: .ply (with per-vertex `label`: 0 none, 1 cut, 2 poke, 3 pound, 4 pour, 5 support) or .obj.
    #[arg(long)]
    out: PathBuf,
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<(), CliError> {
    let class: ObjectClass = a.class.parse()?;
    let object = affgrasp::synth::generate(class, a.seed)?;
    let mesh = &object.mesh;
    match a.out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("ply") => {
            // Parts are separate closed components, so every vertex lies on exactly one part.
            let mut labels = vec![0u8; mesh.vertices().len()];
            for (face, label) in mesh.faces().iter().zip(object.face_affordances()) {
                for &v in face {
                    labels[v as usize] = label.id();
                }
            }
            write_ply(
                &a.out,
                &PlyData {
                    points: mesh.vertices().to_vec(),
                    labels: Some(labels),
                    faces: Some(mesh.faces().to_vec()),
                    ..Default::default()
                },
            )?;
        }
        Some("obj") => write_obj(&a.out, mesh)?,
        _ => return Err(CliError::Usage(format!("--out {} must end in .ply or .obj", a.out.display()))),
    }
    let (lo, hi) = mesh.aabb();
    let ext = hi - lo;
    if a.json {
        print_json(&serde_json::json!({
            "class": class.name(), "seed": a.seed, "out": a.out,
            "vertices": mesh.vertices().len(), "faces": mesh.faces().len(),
            "extent_m": [ext.x, ext.y, ext.z],
            "parts": object.parts.iter().map(|p| serde_json::json!({"name": p.name, "affordance": p.affordance.name()})).collect::<Vec<_>>(),
        }))?;
    } else {
        say!(
            "{class} #{}: {} vertices, {} faces, {:.3} × {:.3} × {:.3} m, parts: {} → {}",
            a.seed,
            mesh.vertices().len(),
            mesh.faces().len(),
            ext.x,
            ext.y,
            ext.z,
            object.parts.iter().map(|p| format!("{} ({})", p.name, p.affordance)).collect::<Vec<_>>().join(", "),
            a.out.display()
        );
    }
    Ok(())
}
