//! Dataset shards on disk from Python: `write_dataset`, all of `affgrasp dataset`, and its three
//! steps for a distributed runner (`affgrasp.ray.generate_dataset`): `dataset_shards` readies the
//! folder and names the shards, `write_dataset_shard` makes one, `write_dataset_index` writes the
//! index last. Whichever way they are made, the files are byte for byte those of
//! `affgrasp dataset` with the same options.

use crate::errors::{DatasetGenerationError, OrPyErr};
use crate::interrupt::interruptible;
use crate::json::{from_py, to_py};
use affgrasp_dataset::{
    make_shard, plan_shards, prepare_dataset_dir, write_index, write_shards, SampleParams, ShardEntry, ShardOptions, ShardPlan,
};
use affgrasp_geometry::DENSE_SURFACE_POINTS;
use pyo3::prelude::*;
use std::path::PathBuf;

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(write_dataset, m)?)?;
    m.add_function(wrap_pyfunction!(dataset_shards, m)?)?;
    m.add_function(wrap_pyfunction!(write_dataset_shard, m)?)?;
    m.add_function(wrap_pyfunction!(write_dataset_index, m)?)?;
    Ok(())
}

fn options(objects_per_class: u64, shard_size: usize, augmented_crops: usize, surface_points: usize) -> PyResult<ShardOptions> {
    if objects_per_class == 0 {
        return Err(DatasetGenerationError::new_err("objects_per_class must be at least 1"));
    }
    Ok(ShardOptions { objects_per_class, shard_size, augmented_crops, params: SampleParams { surface_points, ..Default::default() } })
}

/// `affgrasp dataset`: the train and test splits, full and partial views, as NumPy shards in
/// `out` (resuming an interrupted run). Returns index.json as a dict, with `kept_shards`.
#[pyfunction]
#[pyo3(signature = (out, objects_per_class, *, shard_size=500, augmented_crops=2, surface_points=DENSE_SURFACE_POINTS))]
fn write_dataset(
    py: Python<'_>,
    out: PathBuf,
    objects_per_class: u64,
    shard_size: usize,
    augmented_crops: usize,
    surface_points: usize,
) -> PyResult<Bound<'_, PyAny>> {
    let options = options(objects_per_class, shard_size, augmented_crops, surface_points)?;
    let index = interruptible(py, |_| write_shards(&out, &options, &|_, _| ()).py_err())?;
    let dict = to_py(py, &index)?;
    dict.set_item("kept_shards", index.kept_shards)?;
    Ok(dict)
}

/// Readies `out` for shards (creates it, removes a killed run's temporary files and the old
/// index) and returns the shards' prefixes in index order.
#[pyfunction]
#[pyo3(signature = (out, objects_per_class, *, shard_size=500))]
fn dataset_shards(out: PathBuf, objects_per_class: u64, shard_size: usize) -> PyResult<Vec<String>> {
    let plans = plan_shards(&options(objects_per_class, shard_size, 0, DENSE_SURFACE_POINTS)?).py_err()?;
    prepare_dataset_dir(&out).py_err()?;
    Ok(plans.into_iter().map(|p| p.prefix).collect())
}

fn plan_of(options: &ShardOptions, prefix: &str) -> PyResult<ShardPlan> {
    let plans = plan_shards(options).py_err()?;
    plans
        .into_iter()
        .find(|p| p.prefix == prefix)
        .ok_or_else(|| DatasetGenerationError::new_err(format!("no shard {prefix:?} in this dataset")))
}

/// Makes shard `prefix` in `out` (or keeps it when an earlier run with the same options finished
/// it). Returns `{"entry": …, "kept": bool}`; the entry goes to `write_dataset_index`.
#[pyfunction]
#[pyo3(signature = (out, prefix, objects_per_class, *, shard_size=500, augmented_crops=2, surface_points=DENSE_SURFACE_POINTS))]
fn write_dataset_shard<'py>(
    py: Python<'py>,
    out: PathBuf,
    prefix: &str,
    objects_per_class: u64,
    shard_size: usize,
    augmented_crops: usize,
    surface_points: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let options = options(objects_per_class, shard_size, augmented_crops, surface_points)?;
    let plan = plan_of(&options, prefix)?;
    let (entry, kept) = interruptible(py, |_| make_shard(&out, &plan, &options).py_err())?;
    to_py(py, &serde_json::json!({"entry": entry, "kept": kept}))
}

/// Writes `out/index.json` from every shard's entry (in the order `dataset_shards` gave), last.
/// Returns it as a dict, with `kept_shards`.
#[pyfunction]
#[pyo3(signature = (out, entries, objects_per_class, *, shard_size=500, augmented_crops=2, surface_points=DENSE_SURFACE_POINTS, kept_shards=0))]
#[allow(clippy::too_many_arguments)]
fn write_dataset_index<'py>(
    py: Python<'py>,
    out: PathBuf,
    entries: &Bound<'py, PyAny>,
    objects_per_class: u64,
    shard_size: usize,
    augmented_crops: usize,
    surface_points: usize,
    kept_shards: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let options = options(objects_per_class, shard_size, augmented_crops, surface_points)?;
    let entries: Vec<ShardEntry> = from_py(py, entries, "entries: not shard entries", DatasetGenerationError::new_err)?;
    let expected: Vec<String> = plan_shards(&options).py_err()?.into_iter().map(|p| p.prefix).collect();
    let given: Vec<&str> = entries.iter().map(|e| e.prefix.as_str()).collect();
    if given != expected {
        return Err(DatasetGenerationError::new_err(format!("entries: expected the shards {expected:?} in this order, got {given:?}")));
    }
    let index = write_index(&out, &options, entries, kept_shards).py_err()?;
    let dict = to_py(py, &index)?;
    dict.set_item("kept_shards", index.kept_shards)?;
    Ok(dict)
}
