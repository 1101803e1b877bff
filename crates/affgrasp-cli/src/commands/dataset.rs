use super::{print_json, CliError};
use affgrasp::dataset::{write_shards, SampleParams, ShardOptions};
use indicatif::{ProgressBar, ProgressStyle};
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
    #[arg(long, default_value_t = 30_000)]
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
    let bar = if a.json { ProgressBar::hidden() } else { ProgressBar::new(0) };
    bar.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} samples, {elapsed} elapsed, ETA {eta}").expect("valid template"));
    let start = std::time::Instant::now();
    let index = write_shards(&a.out, &options, &|done, total| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    })?;
    bar.finish_and_clear();
    let samples: usize = index.shards.iter().map(|s| s.samples).sum();
    let crops: usize = index.shards.iter().map(|s| s.crops).sum();
    let secs = start.elapsed().as_secs_f64();
    if a.json {
        print_json(&serde_json::json!({"out": a.out, "samples": samples, "crops": crops, "shards": index.shards.len(), "seconds": secs}));
    } else {
        println!("{samples} samples and {crops} part crops in {} shards → {} ({secs:.1} s)", index.shards.len(), a.out.display());
    }
    Ok(())
}
