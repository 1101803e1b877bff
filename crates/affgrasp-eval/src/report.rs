//! [`Report`]: what every long evaluation or benchmark hands to whoever ran it.

use crate::EvalError;
use affgrasp_geometry::io::write_atomically;
use std::path::Path;

/// A finished evaluation or benchmark: a one-line JSON summary, the whole as Markdown, and its
/// files (`report.json`, `report.md`, plots) in a folder.
pub trait Report {
    /// The headline numbers as one line of JSON, keys sorted (`--json`).
    fn summary_json(&self) -> String;
    /// The whole report as Markdown: the command's output without `--json`, and `report.md`
    /// (which may add a section of plots).
    fn to_markdown(&self) -> String;
    /// Writes the report's files into `dir` (created if missing).
    fn write(&self, dir: &Path) -> Result<(), EvalError>;
}

/// Writes `name` with `text` into `dir`.
pub(crate) fn write_file(dir: &Path, name: &str, text: String) -> Result<(), EvalError> {
    let path = dir.join(name);
    write_atomically(&path, text.as_bytes()).map_err(|source| EvalError::Write { path, source })
}

/// Creates `dir` and its parents.
pub(crate) fn create_dir(dir: &Path) -> Result<(), EvalError> {
    std::fs::create_dir_all(dir).map_err(|source| EvalError::Write { path: dir.to_path_buf(), source })
}
