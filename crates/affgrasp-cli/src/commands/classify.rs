//! `affgrasp classify`: the CO-CNN's class and z-orientation of one object.

use super::input::ObjectArgs;
use super::models::{default_weights_dir, load};
use super::{print_json, CliError};
use affgrasp::detect::classify;
use affgrasp::pipeline::{ClassCalibrationFile, PipelineConfig, CLASS_CALIBRATION_FILE};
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
    let weights = a.weights.unwrap_or_else(default_weights_dir);
    let co = load(&weights, "co_cnn.json")?;
    let calibration = ClassCalibrationFile::read(&weights.join(CLASS_CALIBRATION_FILE))?.calibration()?;
    let cloud = a.object.points()?;
    let v = voxelize(&cloud)?;
    let c = calibration.calibrate(classify(&co, &v.grid)?);
    let p = c.class_probabilities[c.class.index()];
    let uncertain = p < PipelineConfig::default().uncertain_class_below;
    let (runner_up, runner_up_p) = c.runner_up();
    let candidates = c.orientation_candidates();
    if a.json {
        print_json(&serde_json::json!({
            "class": c.class.name(),
            "class_probability": p,
            "class_uncertain": uncertain,
            "runner_up_class": runner_up.name(),
            "runner_up_probability": runner_up_p,
            "orientation_bin": if c.class.is_rotationally_symmetric() { None } else { Some(c.orientation.index()) },
            "orientation_deg": if c.class.is_rotationally_symmetric() { None } else { Some(c.orientation.index() * 10) },
            "orientation_candidates": candidates.iter().flatten().map(|o| serde_json::json!({
                "bin": o.bin.index(), "deg": o.bin.index() * 10, "probability": o.probability,
            })).collect::<Vec<_>>(),
            "class_probabilities": affgrasp::core::ObjectClass::ALL.iter().zip(&c.class_probabilities).map(|(k, p)| (k.name(), *p)).collect::<std::collections::BTreeMap<_, _>>(),
        }))?;
        return Ok(());
    }
    match candidates {
        None => say!("{} (p = {p:.3}); rotationally symmetric, no orientation", c.class),
        Some([read, opposite]) => say!(
            "{} (p = {p:.3}), rotated {}° about z from its nominal frame (bin {}; that half circle p = {:.2}, the opposite one {}° p = {:.2})",
            c.class,
            read.bin.index() * 10,
            read.bin.index(),
            read.probability,
            opposite.bin.index() * 10,
            opposite.probability
        ),
    }
    if uncertain {
        say!("uncertain: runner-up {runner_up} (p = {runner_up_p:.3})");
    }
    Ok(())
}
