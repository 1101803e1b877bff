//! `Dataset` and `PartCrops`: batches of training or test data generated on demand in parallel,
//! by the same voxelizer that inference uses. Ctrl-C stops a batch being made.

use crate::errors::DatasetGenerationError;
use crate::interrupt::interruptible;
use affgrasp_core::Cancel;
use affgrasp_dataset::{dataset_specs, make_sample, part_crops, scan_view_specs, DatasetPlan, SampleParams, SampleSpec, ScanView, Split};
use affgrasp_geometry::DENSE_SURFACE_POINTS;
use affgrasp_voxel::{CropAugmentation, GRID};
use numpy::ndarray::{Array1, Array4};
use numpy::IntoPyArray;
use pyo3::exceptions::PyStopIteration;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rayon::prelude::*;

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Dataset>()?;
    m.add_class::<PartCrops>()?;
    Ok(())
}

fn generation_error(e: affgrasp_dataset::DatasetError) -> PyErr {
    DatasetGenerationError::new_err(e.to_string())
}

/// Ends a batch's remaining samples once Ctrl-C raised `cancel` ([`interruptible`] raises the
/// `KeyboardInterrupt` itself).
fn stop_if(cancel: &Cancel) -> PyResult<()> {
    if cancel.is_cancelled() {
        Err(DatasetGenerationError::new_err("cancelled"))
    } else {
        Ok(())
    }
}

fn parse_split(split: &str) -> PyResult<Split> {
    match split {
        "train" => Ok(Split::Train),
        "test" => Ok(Split::Test),
        other => Err(DatasetGenerationError::new_err(format!("split must be 'train' or 'test', not {other:?}"))),
    }
}

/// The specs of `view`: `full` and `partial` (the paper's full and sphere partial views),
/// `table` (the table-top depth camera) and `scan` (whole surfaces degraded as a scan).
fn plan_specs(split: &str, objects_per_class: u64, view: &str, epoch: u64, shuffle: bool) -> PyResult<Vec<SampleSpec>> {
    let split = parse_split(split)?;
    let plan = |partial| DatasetPlan { objects_per_class, split, partial, epoch };
    let mut specs = match view {
        "full" => dataset_specs(&plan(false)),
        "partial" => dataset_specs(&plan(true)),
        "table" => scan_view_specs(&plan(true), ScanView::TableTop),
        "scan" => scan_view_specs(&plan(true), ScanView::Scan),
        other => return Err(DatasetGenerationError::new_err(format!("view must be 'full', 'partial', 'table' or 'scan', not {other:?}"))),
    };
    if shuffle {
        specs.shuffle(&mut rand_chacha::ChaCha8Rng::seed_from_u64(epoch ^ 0x5EED));
    }
    Ok(specs)
}

/// The specs of one pass and how far the iteration has got.
struct SpecCursor {
    specs: Vec<SampleSpec>,
    next: usize,
    batch: usize,
}

impl SpecCursor {
    fn new(specs: Vec<SampleSpec>, batch: usize) -> PyResult<Self> {
        if batch == 0 {
            return Err(DatasetGenerationError::new_err("the batch size must be at least 1"));
        }
        Ok(Self { specs, next: 0, batch })
    }

    /// The next batch of specs and where the batch after it starts, or Python's `StopIteration`
    /// at the end of the pass. The cursor moves on only when the caller sets `next` to that start,
    /// once the batch is made: a batch that a Ctrl-C or an error stopped is made again by the next
    /// call, not skipped.
    fn next_chunk(&self) -> PyResult<(&[SampleSpec], usize)> {
        if self.next >= self.specs.len() {
            return Err(PyStopIteration::new_err(()));
        }
        let end = (self.next + self.batch).min(self.specs.len());
        Ok((&self.specs[self.next..end], end))
    }
}

/// Whole-object samples: each batch is a dict of `grids` (B,50,50,50) uint8, `labels`
/// (B,50,50,50) uint8 per-voxel affordance ids, `classes`, `orientations`, `instances` (B,) int64.
#[pyclass(module = "affgrasp")]
pub struct Dataset {
    cursor: SpecCursor,
    params: SampleParams,
}

#[pymethods]
impl Dataset {
    #[new]
    #[pyo3(signature = (split, objects_per_class, *, view="full", epoch=0, batch_size=50, shuffle=true, surface_points=DENSE_SURFACE_POINTS))]
    fn new(
        split: &str,
        objects_per_class: u64,
        view: &str,
        epoch: u64,
        batch_size: usize,
        shuffle: bool,
        surface_points: usize,
    ) -> PyResult<Self> {
        let cursor = SpecCursor::new(plan_specs(split, objects_per_class, view, epoch, shuffle)?, batch_size)?;
        Ok(Self { cursor, params: SampleParams { surface_points, ..Default::default() } })
    }

    /// Number of samples in one pass.
    fn __len__(&self) -> usize {
        self.cursor.specs.len()
    }

    fn __iter__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    fn __next__<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let params = self.params;
        let (chunk, end) = self.cursor.next_chunk()?;
        let samples = interruptible(py, |cancel| {
            chunk
                .par_iter()
                .map(|s| {
                    stop_if(cancel)?;
                    make_sample(s, &params).map_err(generation_error)
                })
                .collect::<PyResult<Vec<_>>>()
        })?;
        self.cursor.next = end;
        let n = samples.len();
        let mut grids = Vec::with_capacity(n * GRID * GRID * GRID);
        let mut labels = Vec::with_capacity(n * GRID * GRID * GRID);
        for s in &samples {
            grids.extend_from_slice(s.grid.cells());
            labels.extend_from_slice(&s.labels);
        }
        let shape = (n, GRID, GRID, GRID);
        let d = PyDict::new(py);
        d.set_item("grids", Array4::from_shape_vec(shape, grids).expect("shape").into_pyarray(py))?;
        d.set_item("labels", Array4::from_shape_vec(shape, labels).expect("shape").into_pyarray(py))?;
        let col = |f: &dyn Fn(&affgrasp_dataset::Sample) -> i64| samples.iter().map(f).collect::<Array1<i64>>();
        d.set_item("classes", col(&|s| s.spec.class.index() as i64).into_pyarray(py))?;
        d.set_item("orientations", col(&|s| s.spec.orientation.index() as i64).into_pyarray(py))?;
        d.set_item("instances", col(&|s| s.spec.instance as i64).into_pyarray(py))?;
        Ok(d)
    }
}

/// AFF-CNN part crops: each batch is a dict of `grids` (B,50,50,50) uint8 and `tasks` (B,)
/// int64 (0 cut … 4 support), `classes` (B,) int64. Batches hold the crops of `batch_objects`
/// objects (every part that affords a task: one plain crop and `augmented` augmented ones).
#[pyclass(module = "affgrasp")]
pub struct PartCrops {
    cursor: SpecCursor,
    augmented: usize,
    epoch: u64,
    params: SampleParams,
}

#[pymethods]
impl PartCrops {
    #[new]
    #[pyo3(signature = (split, objects_per_class, *, view="full", epoch=0, batch_objects=16, augmented=2, shuffle=true, surface_points=DENSE_SURFACE_POINTS))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        split: &str,
        objects_per_class: u64,
        view: &str,
        epoch: u64,
        batch_objects: usize,
        augmented: usize,
        shuffle: bool,
        surface_points: usize,
    ) -> PyResult<Self> {
        let cursor = SpecCursor::new(plan_specs(split, objects_per_class, view, epoch, shuffle)?, batch_objects)?;
        Ok(Self { cursor, augmented, epoch, params: SampleParams { surface_points, ..Default::default() } })
    }

    /// Number of objects in one pass.
    fn __len__(&self) -> usize {
        self.cursor.specs.len()
    }

    fn __iter__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    fn __next__<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (params, augmented, epoch) = (self.params, self.augmented, self.epoch);
        let (chunk, end) = self.cursor.next_chunk()?;
        let made = interruptible(py, |cancel| {
            chunk
                .par_iter()
                .map(|s| {
                    stop_if(cancel)?;
                    let sample = make_sample(s, &params).map_err(generation_error)?;
                    let crops = part_crops(&sample, augmented, &CropAugmentation::default(), epoch).map_err(generation_error)?;
                    Ok((s.class.index() as i64, crops))
                })
                .collect::<PyResult<Vec<_>>>()
        })?;
        self.cursor.next = end;
        let mut grids = Vec::new();
        let mut tasks = Vec::new();
        let mut classes = Vec::new();
        for (class, crops) in &made {
            for c in crops {
                grids.extend_from_slice(c.grid.cells());
                tasks.push(c.task.index() as i64);
                classes.push(*class);
            }
        }
        let n = tasks.len();
        let d = PyDict::new(py);
        d.set_item("grids", Array4::from_shape_vec((n, GRID, GRID, GRID), grids).expect("shape").into_pyarray(py))?;
        d.set_item("tasks", Array1::from(tasks).into_pyarray(py))?;
        d.set_item("classes", Array1::from(classes).into_pyarray(py))?;
        Ok(d)
    }
}
