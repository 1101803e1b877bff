//! `affgrasp dataset`: the training and test data as NumPy shards.

use super::progress::Bar;
use super::{print_json, CliError};
use affgrasp::dataset::{write_shards, SampleParams, ShardOptions};
use affgrasp::geometry::DENSE_SURFACE_POINTS;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Instances per class (split 70/30 into train and test).
    #[arg(long)]
    objects_per_class: u64,
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
    /// Samples per shard file.
    #[arg(long, default_value_t = 500)]
    shard_size: usize,
    /// Augmented AFF-CNN crops per part, besides the plain one (0: no crops).
    #[arg(long, default_value_t = 2)]
    augmented_crops: usize,
    /// Points sampled on each surface for full views.
    #[arg(long, default_value_t = DENSE_SURFACE_POINTS)]
    surface_points: usize,
    /// Print a JSON summary instead of a progress bar.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<(), CliError> {
    if a.objects_per_class == 0 {
        return Err(CliError::Usage("--objects-per-class must be at least 1".into()));
    }
    let options = ShardOptions {
        objects_per_class: a.objects_per_class,
        shard_size: a.shard_size,
        augmented_crops: a.augmented_crops,
        params: SampleParams { surface_points: a.surface_points, ..Default::default() },
    };
    let bar = Bar::new("dataset", 0, a.json);
    let start = std::time::Instant::now();
    let index = write_shards(&a.out, &options, &|done, total| bar.set(done, total))?;
    bar.finish();
    let samples: usize = index.shards.iter().map(|s| s.samples).sum();
    let crops: usize = index.shards.iter().map(|s| s.crops).sum();
    let secs = start.elapsed().as_secs_f64();
    if a.json {
        print_json(&serde_json::json!({
            "out": a.out, "samples": samples, "crops": crops, "shards": index.shards.len(),
            "kept_shards": index.kept_shards, "seconds": secs,
        }))?;
    } else {
        let kept = match index.kept_shards {
            0 => String::new(),
            k => format!(", {k} of them kept from an interrupted run"),
        };
        say!("{samples} samples and {crops} part crops in {} shards{kept} → {} ({secs:.1} s)", index.shards.len(), a.out.display());
    }
    Ok(())
}
