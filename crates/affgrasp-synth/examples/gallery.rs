//! Writes a few instances of every class as OBJ files, one `usemtl aff_<id>` group per
//! affordance label, for `docs/gallery/render_gallery.py`.
//!
//! `cargo run -p affgrasp-synth --example gallery -- <out_dir> [instances_per_class]`

use affgrasp_core::ObjectClass;
use affgrasp_synth::{generate, SynthObject};
use std::error::Error;
use std::fmt::Write as _;
use std::path::PathBuf;

/// The object as OBJ text; faces are grouped by affordance with `usemtl aff_<label id>`.
fn to_obj(o: &SynthObject) -> String {
    let mut s = format!("# affgrasp-synth {} seed {}\n", o.class, o.seed);
    for v in o.mesh.vertices() {
        let _ = writeln!(s, "v {:.6} {:.6} {:.6}", v.x, v.y, v.z);
    }
    let labels = o.face_affordances();
    let mut current = None;
    for (f, label) in o.mesh.faces().iter().zip(labels) {
        if current != Some(label) {
            let _ = writeln!(s, "usemtl aff_{}", label.id());
            current = Some(label);
        }
        let _ = writeln!(s, "f {} {} {}", f[0] + 1, f[1] + 1, f[2] + 1);
    }
    s
}

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let out = PathBuf::from(args.next().unwrap_or_else(|| "target/synth-gallery".into()));
    let per_class: u64 = args.next().map(|a| a.parse()).transpose()?.unwrap_or(4);
    std::fs::create_dir_all(&out)?;
    for class in ObjectClass::ALL {
        for seed in 0..per_class {
            let o = generate(class, seed)?;
            let path = out.join(format!("{}_{seed}.obj", class.name()));
            std::fs::write(&path, to_obj(&o))?;
        }
    }
    println!("wrote {} objects to {}", per_class * ObjectClass::ALL.len() as u64, out.display());
    Ok(())
}
