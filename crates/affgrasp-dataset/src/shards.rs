use crate::resume::{finished_shard, record_finished_shard};
use crate::{dataset_specs, make_sample, part_crops, DatasetError, DatasetPlan, SampleParams, SampleSpec, Split, View};
use affgrasp_geometry::io::{write_atomically, PARTIAL_MARKER};
use affgrasp_geometry::io::{write_npy, NpyArray};
use affgrasp_voxel::{CropAugmentation, GRID};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What to write.
#[derive(Debug, Clone, Copy)]
pub struct ShardOptions {
    /// Instances `0..objects_per_class` of every class are split into train and test.
    pub objects_per_class: u64,
    /// Samples per shard file.
    pub shard_size: usize,
    /// Augmented crops per part (besides the plain one); 0 writes no crops at all.
    pub augmented_crops: usize,
    /// Sampling density and camera of every sample.
    pub params: SampleParams,
}

/// `index.json`: what the directory holds.
#[derive(Debug, Clone, Serialize)]
pub struct ShardIndex {
    /// The layout's name and version, `"affgrasp-dataset-1"`.
    pub format: &'static str,
    /// [`ShardOptions::objects_per_class`] of the run that wrote the directory.
    pub objects_per_class: u64,
    /// The grid's side in voxels (every grid array is N×grid×grid×grid).
    pub grid: usize,
    /// Class names in index order (the class indices of the `meta` arrays).
    pub classes: Vec<&'static str>,
    /// Task names in index order (the task indices of the `crops_meta` arrays).
    pub tasks: Vec<&'static str>,
    /// Every shard written, train before test, full before partial.
    pub shards: Vec<ShardEntry>,
    /// How many of the shards an earlier, interrupted run with the same options had finished and
    /// this run kept (not in `index.json`, which is the same however the run got there).
    #[serde(skip)]
    pub kept_shards: usize,
}

/// One shard's files.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardEntry {
    /// The split its samples belong to.
    pub split: Split,
    /// Whether its samples are partial views (else full views).
    pub partial: bool,
    /// Samples in its `grids`, `labels` and `meta` files.
    pub samples: usize,
    /// Part crops in its `crops` and `crops_meta` files (0, with no files, when none are written).
    pub crops: usize,
    /// The shared start of its file names, e.g. `train-full-00000`.
    pub prefix: String,
}

/// One shard to make: where its files go (their shared prefix), which split and view its
/// samples are, and the samples.
#[derive(Debug, Clone, PartialEq)]
pub struct ShardPlan {
    /// The shared start of its file names, e.g. `train-full-00000`.
    pub prefix: String,
    /// The split of its samples.
    pub split: Split,
    /// Whether its samples are partial views.
    pub partial: bool,
    /// Its samples, in order.
    pub specs: Vec<SampleSpec>,
}

/// Every shard of the dataset that `options` describe, in the order of `index.json`: train
/// before test, full before partial, [`ShardOptions::shard_size`] samples each.
pub fn plan_shards(options: &ShardOptions) -> Result<Vec<ShardPlan>, DatasetError> {
    if options.shard_size == 0 {
        return Err(DatasetError::Parameter { name: "shard_size", reason: "must be at least 1".into() });
    }
    let mut shards = Vec::new();
    for split in [Split::Train, Split::Test] {
        for partial in [false, true] {
            let plan = DatasetPlan { objects_per_class: options.objects_per_class, split, partial, epoch: 0 };
            for (k, chunk) in dataset_specs(&plan).chunks(options.shard_size).enumerate() {
                let split_name = match split {
                    Split::Train => "train",
                    Split::Test => "test",
                };
                let prefix = format!("{split_name}-{}-{k:05}", if partial { "partial" } else { "full" });
                shards.push(ShardPlan { prefix, split, partial, specs: chunk.to_vec() });
            }
        }
    }
    Ok(shards)
}

/// Readies `dir` for a run that writes shards into it: creates it, removes the temporary files a
/// killed run left, and removes `index.json` — it says the whole dataset is there, so it goes
/// until this run writes it again (a rerun with other options, interrupted, must not leave the
/// index of the old run).
pub fn prepare_dataset_dir(dir: &Path) -> Result<(), DatasetError> {
    std::fs::create_dir_all(dir).map_err(|source| DatasetError::Io { path: dir.to_path_buf(), source })?;
    remove_partial_files(dir)?;
    let index_path = dir.join("index.json");
    match std::fs::remove_file(&index_path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(DatasetError::Io { path: index_path, source: e }),
        _ => Ok(()),
    }
}

/// Makes shard `plan` in `dir` (its samples in parallel) and records it finished — unless an
/// earlier run with the same `options` finished it and its files are intact, when it is kept.
/// Returns its entry and whether it was kept. The files are the same at any thread count.
pub fn make_shard(dir: &Path, plan: &ShardPlan, options: &ShardOptions) -> Result<(ShardEntry, bool), DatasetError> {
    if let Some(entry) = finished_shard(dir, &plan.prefix, options) {
        return Ok((entry, true));
    }
    let (entry, files) = write_shard(dir, &plan.prefix, &plan.specs, options)?;
    let entry = ShardEntry { split: plan.split, partial: plan.partial, ..entry };
    record_finished_shard(dir, &entry, &files, options)?;
    Ok((entry, false))
}

/// Writes `dir/index.json` for the shards `entries` (in [`plan_shards`] order), the last file of
/// a dataset; `kept_shards` is reported, not written.
pub fn write_index(dir: &Path, options: &ShardOptions, shards: Vec<ShardEntry>, kept_shards: usize) -> Result<ShardIndex, DatasetError> {
    let index = ShardIndex {
        format: "affgrasp-dataset-1",
        objects_per_class: options.objects_per_class,
        grid: GRID,
        classes: affgrasp_core::ObjectClass::ALL.iter().map(|c| c.name()).collect(),
        tasks: affgrasp_core::Task::ALL.iter().map(|t| t.name()).collect(),
        shards,
        kept_shards,
    };
    let index_path = dir.join("index.json");
    let json = serde_json::to_string_pretty(&index).expect("index serialises");
    write_atomically(&index_path, json.as_bytes()).map_err(|source| DatasetError::Io { path: index_path, source })?;
    Ok(index)
}

/// Writes the train and test splits, full and partial, as shards under `dir`, calling
/// `progress(samples_done, samples_total)` as it goes: [`prepare_dataset_dir`], then
/// [`make_shard`] for each of [`plan_shards`], then [`write_index`]. Samples are made in
/// parallel; the files are identical at any thread count, and identical to those of the same
/// steps run shard by shard elsewhere (the Python package's Ray tasks).
///
/// Resumes an interrupted run: a shard that a run with the same options finished, whose files
/// are intact, is kept rather than made again (each finished shard has a `<prefix>.done.json` listing
/// its files' SHA-256); `index.json` is written
/// last, so its presence says the whole dataset is there.
pub fn write_shards(dir: &Path, options: &ShardOptions, progress: &(dyn Fn(usize, usize) + Sync)) -> Result<ShardIndex, DatasetError> {
    let plans = plan_shards(options)?;
    prepare_dataset_dir(dir)?;
    let total: usize = plans.iter().map(|p| p.specs.len()).sum();
    let (mut done, mut kept_shards, mut entries) = (0, 0, Vec::with_capacity(plans.len()));
    for plan in &plans {
        let (entry, kept) = make_shard(dir, plan, options)?;
        kept_shards += usize::from(kept);
        entries.push(entry);
        done += plan.specs.len();
        progress(done, total);
    }
    write_index(dir, options, entries, kept_shards)
}

/// Removes the temporary files that a killed run left (a folder is written by one run at a time).
fn remove_partial_files(dir: &Path) -> Result<(), DatasetError> {
    let io = |source| DatasetError::Io { path: dir.to_path_buf(), source };
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let path = entry.map_err(io)?.path();
        let stray = path.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.starts_with('.') && n.contains(PARTIAL_MARKER));
        if stray {
            std::fs::remove_file(&path).map_err(|source| DatasetError::Io { path, source })?;
        }
    }
    Ok(())
}

/// Makes and writes one shard; returns its entry and the names of its files.
fn write_shard(dir: &Path, prefix: &str, specs: &[SampleSpec], options: &ShardOptions) -> Result<(ShardEntry, Vec<String>), DatasetError> {
    let made: Vec<_> = specs
        .par_iter()
        .map(|spec| {
            let sample = make_sample(spec, &options.params)?;
            let crops = if options.augmented_crops > 0 {
                part_crops(&sample, options.augmented_crops, &CropAugmentation::default(), 0)?
            } else {
                Vec::new()
            };
            Ok((sample, crops))
        })
        .collect::<Result<_, DatasetError>>()?;
    let cells = GRID * GRID * GRID;
    let n = made.len();
    let mut grids = Vec::with_capacity(n * cells);
    let mut labels = Vec::with_capacity(n * cells);
    let mut meta = Vec::with_capacity(n * 5);
    let mut crop_grids = Vec::new();
    let mut crop_meta = Vec::new();
    for (sample, crops) in &made {
        grids.extend_from_slice(sample.grid.cells());
        labels.extend_from_slice(&sample.labels);
        let (partial, view_seed) = match sample.spec.view {
            View::Full => (0, 0),
            View::Partial { view_seed } => (1, view_seed as i64),
            View::TableTop { view_seed } => (2, view_seed as i64),
            View::Scan { view_seed } => (3, view_seed as i64),
        };
        meta.extend_from_slice(&[
            sample.spec.class.index() as i64,
            sample.spec.instance as i64,
            sample.spec.orientation.index() as i64,
            partial,
            view_seed,
        ]);
        for c in crops {
            crop_grids.extend_from_slice(c.grid.cells());
            crop_meta.extend_from_slice(&[c.task.index() as i64, sample.spec.class.index() as i64, sample.spec.instance as i64]);
        }
    }
    let mut files = Vec::new();
    let mut write = |name: String, array: NpyArray| -> Result<(), DatasetError> {
        let path: PathBuf = dir.join(&name);
        write_npy(&path, &array).map_err(DatasetError::from)?;
        files.push(name);
        Ok(())
    };
    write(format!("{prefix}.grids.npy"), NpyArray::from_u8(vec![n, GRID, GRID, GRID], &grids))?;
    write(format!("{prefix}.labels.npy"), NpyArray::from_u8(vec![n, GRID, GRID, GRID], &labels))?;
    write(format!("{prefix}.meta.npy"), NpyArray::from_i64(vec![n, 5], &meta))?;
    let m = crop_meta.len() / 3;
    if options.augmented_crops > 0 {
        write(format!("{prefix}.crops.npy"), NpyArray::from_u8(vec![m, GRID, GRID, GRID], &crop_grids))?;
        write(format!("{prefix}.crops_meta.npy"), NpyArray::from_i64(vec![m, 3], &crop_meta))?;
    }
    Ok((ShardEntry { split: Split::Train, partial: false, samples: n, crops: m, prefix: prefix.to_string() }, files))
}
