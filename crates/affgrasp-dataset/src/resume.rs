//! Resuming an interrupted `write_shards`: each finished shard gets a record,
//! `<prefix>.done.json`, written after its arrays (every file is written whole or not at all, see
//! [`affgrasp_geometry::io::AtomicFile`]). A later run with the same options keeps a shard whose
//! record is there and whose files still hash to what it lists; any other shard is made again.

use crate::shards::{ShardEntry, ShardOptions};
use crate::DatasetError;
use affgrasp_geometry::io::write_atomically;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::Path;

/// `<prefix>.done.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ShardRecord {
    /// The run's options as text ([`options_key`]): a shard is kept only by a run that would
    /// write the same bytes.
    options: String,
    /// What the shard holds.
    entry: ShardEntry,
    /// Each file of the shard and the SHA-256 of its bytes (lower-case hex).
    files: Vec<(String, String)>,
}

/// What fixes a shard's bytes, as text: the dataset format, the version of the code that made it
/// (a newer generator makes other samples from the same options) and every option.
fn options_key(options: &ShardOptions) -> String {
    format!("affgrasp-dataset-1 affgrasp-dataset {} {options:?}", env!("CARGO_PKG_VERSION"))
}

fn record_path(dir: &Path, prefix: &str) -> std::path::PathBuf {
    dir.join(format!("{prefix}.done.json"))
}

fn sha256_of(path: &Path) -> Option<String> {
    let bytes = std::fs::read(path).ok()?;
    Some(Sha256::digest(&bytes).iter().map(|b| format!("{b:02x}")).collect())
}

/// The entry of shard `prefix` when an earlier run with `options` finished it and its files are
/// intact; `None` when it must be made (again).
pub(crate) fn finished_shard(dir: &Path, prefix: &str, options: &ShardOptions) -> Option<ShardEntry> {
    let text = std::fs::read_to_string(record_path(dir, prefix)).ok()?;
    let record: ShardRecord = serde_json::from_str(&text).ok()?;
    let intact = record.options == options_key(options)
        && record.entry.prefix == prefix
        && record.files.iter().all(|(name, hash)| sha256_of(&dir.join(name)).as_ref() == Some(hash));
    intact.then_some(record.entry)
}

/// Marks shard `entry` finished: its `files` (names in `dir`) as they are now.
pub(crate) fn record_finished_shard(dir: &Path, entry: &ShardEntry, files: &[String], options: &ShardOptions) -> Result<(), DatasetError> {
    let path = record_path(dir, &entry.prefix);
    let files = files
        .iter()
        .map(|name| {
            let hash = sha256_of(&dir.join(name))
                .ok_or_else(|| DatasetError::Io { path: dir.join(name), source: std::io::Error::other("cannot read back a shard file") })?;
            Ok((name.clone(), hash))
        })
        .collect::<Result<_, DatasetError>>()?;
    let record = ShardRecord { options: options_key(options), entry: entry.clone(), files };
    let json = serde_json::to_string_pretty(&record).expect("plain data serialises");
    write_atomically(&path, json.as_bytes()).map_err(|source| DatasetError::Io { path, source })
}
