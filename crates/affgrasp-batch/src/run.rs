//! [`run_batch`]: the job's rows computed on a pool of worker threads, journalled as they finish,
//! and written out as JSON Lines, Parquet and a summary at the end.

use crate::inputs::{resolve_inputs, BatchInput};
use crate::jobs::TaskSelection;
use crate::parquet_file::write_parquet;
use crate::store::RowStore;
use crate::{fingerprint, BatchError, BatchRow, BatchSummary, RowKey};
use affgrasp_core::{ObjectClass, Task};
use affgrasp_eval::Progress;
use affgrasp_geometry::io::write_atomically;
use affgrasp_pipeline::{sorted_json, GraspRequest, Observation, Pipeline, PipelineError, View};
use affgrasp_planner::PlannerError;
use affgrasp_robot::ObjectPlacement;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Version of [`BatchReport`]'s JSON (bumped on any change of its keys or their meaning).
pub const BATCH_REPORT_VERSION: u32 = 1;

/// What a batch runs.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchConfig {
    /// Folders, manifests, globs or object files ([`resolve_inputs`]).
    pub inputs: Vec<String>,
    /// The tasks per object.
    pub tasks: TaskSelection,
    /// The seeds per object and task.
    pub seeds: Vec<u64>,
    /// The output folder (`rows.jsonl`, `rows.parquet`, `summary.json`, `summary.md`, `logs/`).
    pub out: PathBuf,
    /// Worker threads (`None`: one per core).
    pub threads: Option<usize>,
    /// Where every object rests on the table (`None`: the workcell's spot).
    pub placement: Option<ObjectPlacement>,
    /// Write an MCAP log per row to `out/logs/`.
    pub logs: bool,
}

/// The files a batch wrote.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BatchFiles {
    /// Every row, one JSON object per line, sorted by (input, task, seed).
    pub rows_jsonl: PathBuf,
    /// The same rows as a Parquet table.
    pub rows_parquet: PathBuf,
    /// [`BatchReport`] as JSON.
    pub summary_json: PathBuf,
    /// The summary table in Markdown.
    pub summary_md: PathBuf,
}

/// What a batch did (`summary.json`, `affgrasp batch --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BatchReport {
    /// [`BATCH_REPORT_VERSION`].
    pub version: u32,
    /// Objects resolved from the inputs.
    pub objects: usize,
    /// Rows of the job (objects × their tasks × seeds).
    pub rows: usize,
    /// Rows reused from an earlier run's journal.
    pub resumed: usize,
    /// Rows computed by this run.
    pub computed: usize,
    /// Journal lines an earlier run left that were not reused (torn, stale or not of this job).
    pub dropped: usize,
    /// Worker threads.
    pub threads: usize,
    /// Seconds this run took, end to end.
    pub wall_s: f64,
    /// Rows computed per second of `wall_s` (`None` when none was computed).
    pub rows_per_s: Option<f64>,
    /// Per class and task.
    pub summary: BatchSummary,
    /// [`crate::fingerprint`] of the settings.
    pub fingerprint: String,
    /// The files written.
    pub files: BatchFiles,
}

impl BatchReport {
    /// The report as JSON (sorted keys; pretty for `summary.json`).
    pub fn to_json(&self, pretty: bool) -> String {
        sorted_json(self, pretty)
    }
}

/// One row to compute.
struct Job {
    key: RowKey,
    path: PathBuf,
    true_class: Option<ObjectClass>,
}

/// Runs `config`'s job with `pipeline`: the objects resolved, each (object, task, seed) not
/// already in `out/rows.jsonl` computed on `config.threads` workers (a pipeline error on one
/// object becomes its rows' error, not the batch's), each row journalled as it finishes, then
/// every row written sorted to `rows.jsonl` and `rows.parquet`, and the summary to
/// `summary.json` and `summary.md`. Every row is the same at any thread count. `progress` gets
/// a `classify` phase (objects whose afforded tasks need the CO-CNN's class) and a `grasp`
/// phase (the rows to compute), and is asked before each item whether to stop.
pub fn run_batch(pipeline: &Pipeline, config: &BatchConfig, progress: &dyn Progress) -> Result<BatchReport, BatchError> {
    let started = Instant::now();
    if config.seeds.is_empty() {
        return Err(BatchError::Job("no seed given".into()));
    }
    if config.tasks == TaskSelection::Tasks(Vec::new()) {
        return Err(BatchError::Job("no task given".into()));
    }
    let objects = resolve_inputs(&config.inputs)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(config.threads.unwrap_or(0))
        .build()
        .map_err(|e| BatchError::Threads { threads: config.threads.unwrap_or(0), reason: e.to_string() })?;
    let fingerprint = fingerprint(pipeline, config.placement, config.logs);
    let log_dir = config.out.join("logs");
    if config.logs {
        std::fs::create_dir_all(&log_dir).map_err(BatchError::io(&log_dir))?;
    }
    pool.install(|| {
        let jobs = jobs(pipeline, &objects, config, progress)?;
        let keys: BTreeSet<RowKey> = jobs.iter().map(|j| j.key.clone()).collect();
        let (store, resumed) = RowStore::open(&config.out, &keys, &fingerprint)?;
        let pending: Vec<&Job> = jobs.iter().filter(|j| !resumed.rows.contains_key(&j.key)).collect();
        progress.phase("grasp", pending.len());
        let computed: Vec<BatchRow> = pending
            .par_iter()
            .map(|job| {
                if progress.cancelled() {
                    return Err(BatchError::Cancelled);
                }
                let row = grasp_row(pipeline, job, config, &log_dir, &fingerprint)?;
                store.append(&row)?;
                progress.advance(1);
                Ok(row)
            })
            .collect::<Result<_, _>>()?;
        let resumed_count = resumed.rows.len();
        let mut rows: BTreeMap<RowKey, BatchRow> = resumed.rows;
        let computed_count = computed.len();
        rows.extend(computed.into_iter().map(|r| (r.key(), r)));
        let rows: Vec<BatchRow> = rows.into_values().collect();
        let rows_jsonl = store.finish(&rows)?;
        let rows_parquet = write_parquet(&config.out, &rows)?;
        let wall_s = started.elapsed().as_secs_f64();
        let report = BatchReport {
            version: BATCH_REPORT_VERSION,
            objects: objects.len(),
            rows: rows.len(),
            resumed: resumed_count,
            computed: computed_count,
            dropped: resumed.dropped,
            threads: pool.current_num_threads(),
            wall_s,
            rows_per_s: (computed_count > 0).then(|| computed_count as f64 / wall_s),
            summary: BatchSummary::of(&rows),
            fingerprint: fingerprint.clone(),
            files: BatchFiles {
                rows_jsonl,
                rows_parquet,
                summary_json: config.out.join("summary.json"),
                summary_md: config.out.join("summary.md"),
            },
        };
        write_atomically(&report.files.summary_json, report.to_json(true).as_bytes())
            .map_err(BatchError::io(&report.files.summary_json))?;
        write_atomically(&report.files.summary_md, report.summary.to_markdown().as_bytes())
            .map_err(BatchError::io(&report.files.summary_md))?;
        Ok(report)
    })
}

/// Every (object, task, seed) of the job, in order.
fn jobs(pipeline: &Pipeline, objects: &[BatchInput], config: &BatchConfig, progress: &dyn Progress) -> Result<Vec<Job>, BatchError> {
    let unknown = objects.iter().filter(|o| o.true_class.is_none()).count();
    let read_classes = config.tasks == TaskSelection::Afforded && unknown > 0;
    if read_classes {
        progress.phase("classify", unknown);
    }
    let tasks_per_object: Vec<Vec<Task>> = objects
        .par_iter()
        .map(|object| {
            let class = match object.true_class {
                None if read_classes => {
                    if progress.cancelled() {
                        return Err(BatchError::Cancelled);
                    }
                    let class = read_class(pipeline, &object.path);
                    progress.advance(1);
                    class
                }
                class => class,
            };
            Ok(config.tasks.tasks_for(class))
        })
        .collect::<Result<_, _>>()?;
    let mut jobs = Vec::new();
    for (object, tasks) in objects.iter().zip(tasks_per_object) {
        for task in tasks {
            for &seed in &config.seeds {
                let key = RowKey { input: object.path.display().to_string(), task, seed };
                jobs.push(Job { key, path: object.path.clone(), true_class: object.true_class });
            }
        }
    }
    Ok(jobs)
}

/// The CO-CNN's class of the object in `path` (its full view at seed 0); `None` when the file
/// cannot be observed — its rows then cover every task and each carries the error.
fn read_class(pipeline: &Pipeline, path: &Path) -> Option<ObjectClass> {
    let observation = Observation::from_file(path, View::full(0), pipeline.config().shell_voxel).ok()?;
    pipeline.classify(&observation.cloud).ok().map(|c| c.class)
}

/// One row: `affgrasp grasp` on the job's object, or the error it stopped with.
fn grasp_row(pipeline: &Pipeline, job: &Job, config: &BatchConfig, log_dir: &Path, fingerprint: &str) -> Result<BatchRow, BatchError> {
    let started = Instant::now();
    let key = &job.key;
    let log = config.logs.then(|| log_dir.join(log_name(key)));
    let request = GraspRequest {
        input: Some(&job.path),
        task: key.task,
        view: View::full(key.seed),
        seed: key.seed,
        log: log.as_deref(),
        placement: config.placement,
    };
    match pipeline.grasp_file(&request) {
        Ok((_, report)) => Ok(BatchRow::from_report(key, job.true_class, &report, fingerprint)),
        Err(PipelineError::Planner(PlannerError::Cancelled)) => Err(BatchError::Cancelled),
        Err(error) => Ok(BatchRow::from_error(key, job.true_class, &error.to_string(), started.elapsed().as_secs_f64(), fingerprint)),
    }
}

/// `<file stem>-<8 hex digits of the path's hash>-<task>-<seed>.mcap`: readable, and distinct for
/// objects of the same name in different folders.
fn log_name(key: &RowKey) -> String {
    use sha2::{Digest, Sha256};
    let stem = Path::new(&key.input).file_stem().and_then(|s| s.to_str()).unwrap_or("object");
    let stem: String = stem.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '-' }).collect();
    let hash = Sha256::digest(key.input.as_bytes());
    format!("{stem}-{:02x}{:02x}{:02x}{:02x}-{}-{}.mcap", hash[0], hash[1], hash[2], hash[3], key.task, key.seed)
}
