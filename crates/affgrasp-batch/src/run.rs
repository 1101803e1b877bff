//! [`run_batch`]: the job's rows computed on a pool of worker threads, journalled as they finish,
//! and written out as JSON Lines, Parquet and a summary at the end.

use crate::inputs::resolve_inputs;
use crate::jobs::TaskSelection;
use crate::parquet_file::write_parquet;
use crate::store::RowStore;
use crate::{fingerprint, grasp_row, log_name, plan_jobs, BatchError, BatchJob, BatchRow, BatchSummary, RowKey};
use affgrasp_eval::Progress;
use affgrasp_geometry::io::write_atomically;
use affgrasp_pipeline::{sorted_json, Pipeline};
use affgrasp_robot::ObjectPlacement;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;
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
    /// The output folder (`rows.jsonl`, `rows.parquet`, `summary.json`, `summary.md`, `summary.png`, `logs/`).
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
    /// Found, lifted and held per class and task, as bars.
    pub summary_png: PathBuf,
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

/// Runs `config`'s job with `pipeline`: the objects resolved, each (object, task, seed) not
/// already in `out/rows.jsonl` computed on `config.threads` workers (a pipeline error on one
/// object becomes its rows' error, not the batch's), each row journalled as it finishes, then
/// every row written sorted to `rows.jsonl` and `rows.parquet`, and the summary to
/// `summary.json`, `summary.md` and `summary.png`. Every row is the same at any thread count.
/// `progress` gets a `classify` phase (objects whose afforded tasks need the CO-CNN's class) and
/// a `grasp` phase (the rows to compute), and is asked before each item whether to stop.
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
        let jobs = plan_jobs(pipeline, &objects, &config.tasks, &config.seeds, progress)?;
        let keys: BTreeSet<RowKey> = jobs.iter().map(|j| j.key.clone()).collect();
        let (store, resumed) = RowStore::open(&config.out, &keys, &fingerprint)?;
        let pending: Vec<&BatchJob> = jobs.iter().filter(|j| !resumed.rows.contains_key(&j.key)).collect();
        progress.phase("grasp", pending.len());
        let computed: Vec<BatchRow> = pending
            .par_iter()
            .map(|job| {
                if progress.cancelled() {
                    return Err(BatchError::Cancelled);
                }
                let log = config.logs.then(|| log_dir.join(log_name(&job.key)));
                let row = grasp_row(pipeline, job, config.placement, log.as_deref(), &fingerprint)?;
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
                summary_png: config.out.join("summary.png"),
            },
        };
        write_atomically(&report.files.summary_json, report.to_json(true).as_bytes())
            .map_err(BatchError::io(&report.files.summary_json))?;
        write_atomically(&report.files.summary_md, report.summary.to_markdown().as_bytes())
            .map_err(BatchError::io(&report.files.summary_md))?;
        report.summary.write_plot(&report.files.summary_png)?;
        Ok(report)
    })
}
