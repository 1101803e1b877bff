//! `rows.jsonl`, the batch's journal: each finished row is appended as one line and synced, so a
//! crash or kill loses at most the rows in flight (and leaves at most one torn last line, which
//! the next run drops). A rerun keeps the rows that parse, check ([`BatchRow::checks`]), were
//! computed with the same fingerprint and belong to the job, and computes the rest.

use crate::{BatchError, BatchRow, RowKey};
use affgrasp_geometry::io::write_atomically;
use std::collections::{BTreeMap, BTreeSet};
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The journal's file name in the output folder.
pub const ROWS_JSONL: &str = "rows.jsonl";

/// What a rerun found in the journal.
#[derive(Debug, Default)]
pub(crate) struct Resumed {
    /// Rows reused, by key.
    pub rows: BTreeMap<RowKey, BatchRow>,
    /// Lines dropped: torn, unparsable, failing their digest, another fingerprint or version, a
    /// duplicate, or not of this job.
    pub dropped: usize,
}

/// The open journal.
pub(crate) struct RowStore {
    path: PathBuf,
    file: Mutex<File>,
}

impl RowStore {
    /// Opens `dir/rows.jsonl`, keeping the reusable rows of `jobs` (rewritten to the file, the
    /// rest dropped) and returning them.
    pub fn open(dir: &Path, jobs: &BTreeSet<RowKey>, fingerprint: &str) -> Result<(Self, Resumed), BatchError> {
        std::fs::create_dir_all(dir).map_err(BatchError::io(dir))?;
        let path = dir.join(ROWS_JSONL);
        let mut resumed = Resumed::default();
        if path.exists() {
            let text = std::fs::read(&path).map_err(BatchError::io(&path))?;
            for line in String::from_utf8_lossy(&text).lines().filter(|l| !l.trim().is_empty()) {
                match serde_json::from_str::<BatchRow>(line) {
                    Ok(row) if row.checks() && row.fingerprint == fingerprint && jobs.contains(&row.key()) => {
                        if resumed.rows.insert(row.key(), row).is_some() {
                            resumed.dropped += 1;
                        }
                    }
                    _ => resumed.dropped += 1,
                }
            }
        }
        write_rows(&path, resumed.rows.values())?;
        let file = File::options().append(true).open(&path).map_err(BatchError::io(&path))?;
        Ok((RowStore { path, file: Mutex::new(file) }, resumed))
    }

    /// Appends `row` as one line and syncs it to disk.
    pub fn append(&self, row: &BatchRow) -> Result<(), BatchError> {
        let mut line = row.to_json_line();
        line.push('\n');
        let file = self.file.lock().unwrap_or_else(|e| e.into_inner());
        let mut file: &File = &file;
        file.write_all(line.as_bytes()).and_then(|()| file.sync_data()).map_err(BatchError::io(&self.path))
    }

    /// Rewrites the journal with `rows` in their order (at the end of a job: sorted by key).
    pub fn finish<'a>(self, rows: impl IntoIterator<Item = &'a BatchRow>) -> Result<PathBuf, BatchError> {
        drop(self.file);
        write_rows(&self.path, rows)?;
        Ok(self.path)
    }
}

/// Writes `rows` to `path` through a temporary file and a rename, so that the journal is never
/// half written.
fn write_rows<'a>(path: &Path, rows: impl IntoIterator<Item = &'a BatchRow>) -> Result<(), BatchError> {
    let mut text = String::new();
    for row in rows {
        text.push_str(&row.to_json_line());
        text.push('\n');
    }
    write_atomically(path, text.as_bytes()).map_err(BatchError::io(path))
}

#[cfg(test)]
mod tests {
    use super::*;
    use affgrasp_core::Task;

    fn row(seed: u64, fingerprint: &str) -> BatchRow {
        let key = RowKey { input: "a.obj".into(), task: Task::Pour, seed };
        BatchRow::from_error(&key, None, "boom", 0.5, fingerprint)
    }

    #[test]
    fn a_torn_last_line_is_dropped_and_whole_rows_are_kept() {
        let dir = tempfile::tempdir().unwrap();
        let jobs: BTreeSet<RowKey> = (0..3).map(|s| row(s, "f").key()).collect();
        let (store, resumed) = RowStore::open(dir.path(), &jobs, "f").unwrap();
        assert!(resumed.rows.is_empty());
        store.append(&row(0, "f")).unwrap();
        store.append(&row(1, "f")).unwrap();
        drop(store);
        let path = dir.path().join(ROWS_JSONL);
        let torn = row(2, "f").to_json_line();
        let mut file = File::options().append(true).open(&path).unwrap();
        file.write_all(&torn.as_bytes()[..torn.len() / 2]).unwrap();
        drop(file);
        let (_store, resumed) = RowStore::open(dir.path(), &jobs, "f").unwrap();
        assert_eq!(resumed.rows.keys().map(|k| k.seed).collect::<Vec<_>>(), [0, 1]);
        assert_eq!(resumed.dropped, 1);
        assert_eq!(std::fs::read_to_string(&path).unwrap().lines().count(), 2, "the torn line is gone from the file");
    }

    #[test]
    fn rows_of_another_fingerprint_or_job_or_with_a_bad_digest_are_recomputed() {
        let dir = tempfile::tempdir().unwrap();
        let jobs: BTreeSet<RowKey> = (0..2).map(|s| row(s, "f").key()).collect();
        let mut forged = row(1, "f");
        forged.found = true;
        let lines = [row(0, "old"), forged, row(7, "f"), row(0, "f"), row(0, "f")].map(|r| r.to_json_line() + "\n").concat();
        std::fs::write(dir.path().join(ROWS_JSONL), lines).unwrap();
        let (_store, resumed) = RowStore::open(dir.path(), &jobs, "f").unwrap();
        assert_eq!(resumed.rows.keys().map(|k| k.seed).collect::<Vec<_>>(), [0]);
        assert_eq!(resumed.dropped, 4);
    }
}
