//! `affgrasp detect`: per-point affordance scores of every task (the AFF-CNN over the sliding
//! windows, each window's vote corrected by the class the CO-CNN reads, as the pipeline scores).

use super::input::ObjectArgs;
use super::models::{default_weights_dir, load};
use super::{print_json, CliError};
use affgrasp::core::Task;
use affgrasp::detect::{accumulate_scores_given_class, classify, window_probabilities};
use affgrasp::geometry::io::{write_npy, write_ply, NpyArray, PlyData};
use affgrasp::pipeline::{class_prior, ClassCalibrationFile, CLASS_CALIBRATION_FILE};
use affgrasp::voxel::voxelize;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    object: ObjectArgs,
    /// Output: .ply (points with float properties score_cut … score_support) or .npy (N×5 float32 in task order).
    #[arg(long)]
    out: PathBuf,
    /// Weights folder (uses its aff_cnn.json, co_cnn.json and class_calibration.json).
    #[arg(long)]
    weights: Option<PathBuf>,
    /// Print one JSON summary.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<(), CliError> {
    let ext = a.out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    if !matches!(ext.as_deref(), Some("ply" | "npy")) {
        return Err(CliError::Usage(format!("--out {} must end in .ply or .npy", a.out.display())));
    }
    let weights = a.weights.unwrap_or_else(default_weights_dir);
    let aff = load(&weights, "aff_cnn.json")?;
    let co = load(&weights, "co_cnn.json")?;
    let calibration = ClassCalibrationFile::read(&weights.join(CLASS_CALIBRATION_FILE))?.calibration()?;
    let cloud = a.object.points()?;
    let v = voxelize(&cloud)?;
    let class = calibration.calibrate(classify(&co, &v.grid)?);
    let votes = window_probabilities(&aff, &v.grid)?;
    let scores = accumulate_scores_given_class(&votes, &class_prior(&class)?).point_scores(&v.transform, cloud.points());
    let class_probability = class.class_probabilities[class.class.index()];
    if ext.as_deref() == Some("npy") {
        let flat: Vec<f32> = scores.iter().flatten().copied().collect();
        write_npy(&a.out, &NpyArray::from_f32(vec![scores.len(), 5], &flat))?;
    } else {
        let scalars = Task::ALL.iter().map(|t| (format!("score_{}", t.name()), scores.iter().map(|s| s[t.index()]).collect())).collect();
        write_ply(
            &a.out,
            &PlyData { points: cloud.points().to_vec(), normals: cloud.normals().map(<[_]>::to_vec), scalars, ..Default::default() },
        )?;
    }
    let mean: Vec<f32> = (0..5).map(|t| scores.iter().map(|s| s[t]).sum::<f32>() / scores.len().max(1) as f32).collect();
    if a.json {
        print_json(
            &serde_json::json!({"points": scores.len(), "out": a.out, "class": class.class.name(), "class_probability": class_probability, "mean_scores": Task::ALL.iter().zip(&mean).map(|(t, m)| (t.name(), *m)).collect::<std::collections::BTreeMap<_, _>>()}),
        )?;
    } else {
        let parts: Vec<String> = Task::ALL.iter().zip(&mean).map(|(t, m)| format!("{t} {m:.2}")).collect();
        say!(
            "{} points scored as a {} (p = {class_probability:.2}) (mean: {}) → {}",
            scores.len(),
            class.class,
            parts.join(", "),
            a.out.display()
        );
    }
    Ok(())
}
