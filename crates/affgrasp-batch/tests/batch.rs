//! `run_batch` end to end on bundled example objects and a broken file: the same rows at one and
//! two threads, errors as rows, and a cancelled job that resumes to the uninterrupted rows.

use affgrasp_batch::{run_batch, BatchConfig, BatchError, BatchRow, TaskSelection, ROWS_JSONL};
use affgrasp_core::Task;
use affgrasp_eval::{NoProgress, Progress};
use affgrasp_pipeline::Pipeline;
use parquet::file::reader::{FileReader, SerializedFileReader};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

const EXAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/examples");

/// Knife and can, each for cut and pour (one of the two not afforded), seed 0, and a broken OBJ:
/// 6 rows.
fn config(out: &Path, broken: &Path, threads: usize) -> BatchConfig {
    BatchConfig {
        inputs: vec![format!("{EXAMPLES}/knife.ply"), format!("{EXAMPLES}/can.ply"), broken.display().to_string()],
        tasks: TaskSelection::Tasks(vec![Task::Cut, Task::Pour]),
        seeds: vec![0],
        out: out.to_path_buf(),
        threads: Some(threads),
        placement: None,
        logs: false,
    }
}

fn untimed(rows: &[BatchRow]) -> Vec<BatchRow> {
    rows.iter().map(BatchRow::without_timings).collect()
}

fn read_rows(out: &Path) -> Vec<BatchRow> {
    std::fs::read_to_string(out.join(ROWS_JSONL)).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect()
}

fn broken_obj(dir: &Path) -> std::path::PathBuf {
    let path = dir.join("broken.obj");
    std::fs::write(&path, "v 0 0 0\nv 1 0 nan\nf 1 2 3\n").unwrap();
    path
}

#[test]
fn rows_are_the_same_at_one_and_two_threads_and_a_broken_file_gives_error_rows() {
    let tmp = tempfile::tempdir().unwrap();
    let broken = broken_obj(tmp.path());
    let pipeline = Pipeline::bundled().unwrap();
    let one = run_batch(&pipeline, &config(&tmp.path().join("one"), &broken, 1), &NoProgress).unwrap();
    let two = run_batch(&pipeline, &config(&tmp.path().join("two"), &broken, 2), &NoProgress).unwrap();
    assert_eq!((one.objects, one.rows, one.computed, one.resumed), (3, 6, 6, 0));
    assert_eq!((one.threads, two.threads), (1, 2));
    let rows = read_rows(&tmp.path().join("one"));
    assert_eq!(untimed(&rows), untimed(&read_rows(&tmp.path().join("two"))), "same rows at any thread count");
    let mut keys: Vec<_> = rows.iter().map(BatchRow::key).collect();
    keys.dedup();
    assert_eq!(keys.len(), 6, "every row once, sorted by key");
    assert!(rows.iter().all(BatchRow::checks));

    let errors: Vec<&BatchRow> = rows.iter().filter(|r| r.error.is_some()).collect();
    assert_eq!(errors.len(), 2);
    assert!(errors.iter().all(|r| r.input.ends_with("broken.obj") && r.stage == "error" && r.class.is_none() && !r.found));
    let not_afforded = rows.iter().filter(|r| r.reason.contains("does not afford")).count();
    assert_eq!(not_afforded, 2, "knife/pour and can/cut");
    assert_eq!(one.summary.total.errors, 2);
    assert_eq!(one.summary.total.rows, 6);

    let reader = SerializedFileReader::new(std::fs::File::open(&one.files.rows_parquet).unwrap()).unwrap();
    assert_eq!(reader.metadata().file_metadata().num_rows(), 6);
    let markdown = std::fs::read_to_string(&one.files.summary_md).unwrap();
    assert!(markdown.contains("| can | pour | 1 |"), "{markdown}");
}

/// Stops the job after `after` rows have finished.
struct StopAfter {
    after: usize,
    done: AtomicUsize,
}

impl Progress for StopAfter {
    fn phase(&self, _name: &str, _total: usize) {}
    fn advance(&self, items: usize) {
        self.done.fetch_add(items, Ordering::SeqCst);
    }
    fn cancelled(&self) -> bool {
        self.done.load(Ordering::SeqCst) >= self.after
    }
}

#[test]
fn a_cancelled_batch_keeps_its_finished_rows_and_the_rerun_computes_only_the_rest() {
    let tmp = tempfile::tempdir().unwrap();
    let broken = broken_obj(tmp.path());
    let pipeline = Pipeline::bundled().unwrap();
    let out = tmp.path().join("out");
    let stop = StopAfter { after: 3, done: AtomicUsize::new(0) };
    let cancelled = run_batch(&pipeline, &config(&out, &broken, 2), &stop);
    assert!(matches!(cancelled, Err(BatchError::Cancelled)), "{cancelled:?}");
    let kept = read_rows(&out).len();
    assert!((3..6).contains(&kept), "{kept} rows journalled");

    let resumed = run_batch(&pipeline, &config(&out, &broken, 2), &NoProgress).unwrap();
    assert_eq!((resumed.resumed, resumed.computed, resumed.rows), (kept, 6 - kept, 6));
    let whole = tmp.path().join("whole");
    run_batch(&pipeline, &config(&whole, &broken, 2), &NoProgress).unwrap();
    assert_eq!(untimed(&read_rows(&out)), untimed(&read_rows(&whole)), "the resumed rows are the uninterrupted ones");

    let again = run_batch(&pipeline, &config(&out, &broken, 1), &NoProgress).unwrap();
    assert_eq!((again.resumed, again.computed), (6, 0), "a finished job is not recomputed");
}
