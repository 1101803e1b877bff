//! `affgrasp classify`: the CO-CNN's class and z-orientation of one object.

use super::input::ObjectArgs;
use super::models::{default_weights_dir, load};
use super::{print_json, CliError};
use affgrasp::detect::classify;
use affgrasp::voxel::voxelize;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    object: ObjectArgs,
    /// Weights folder (uses its co_cnn.json).
    #[arg(long)]
    weights: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<(), CliError> {
    let co = load(&a.weights.unwrap_or_else(default_weights_dir), "co_cnn.json")?;
    let cloud = a.object.points()?;
    let v = voxelize(&cloud)?;
    let c = classify(&co, &v.grid)?;
    let p = c.class_probabilities[c.class.index()];
    if a.json {
        print_json(&serde_json::json!({
            "class": c.class.name(),
            "class_probability": p,
            "orientation_bin": if c.class.is_rotationally_symmetric() { None } else { Some(c.orientation.index()) },
            "orientation_deg": if c.class.is_rotationally_symmetric() { None } else { Some(c.orientation.index() * 10) },
            "class_probabilities": affgrasp::core::ObjectClass::ALL.iter().zip(&c.class_probabilities).map(|(k, p)| (k.name(), *p)).collect::<std::collections::BTreeMap<_, _>>(),
        }))?;
    } else if c.class.is_rotationally_symmetric() {
        say!("{} (p = {p:.3}); rotationally symmetric, no orientation", c.class);
    } else {
        say!(
            "{} (p = {p:.3}), rotated {}° about z from its nominal frame (bin {})",
            c.class,
            c.orientation.index() * 10,
            c.orientation.index()
        );
    }
    Ok(())
}
