//! The one error type of a batch job.

use std::path::PathBuf;
use thiserror::Error;

/// Why a batch job could not run or finish. An error of the pipeline on one object is not one of
/// these: it becomes that object's rows, with the error as their reason ([`crate::BatchRow::error`]).
#[derive(Debug, Error)]
pub enum BatchError {
    /// The caller stopped the job ([`affgrasp_eval::Progress::cancelled`]; Ctrl-C). The rows
    /// finished before are kept in `rows.jsonl`, and a rerun resumes from them.
    #[error("the batch was cancelled")]
    Cancelled,
    /// An input names nothing usable: a missing path, a glob that matches no file, a folder with
    /// no mesh or cloud in it.
    #[error("input {input:?}: {reason}")]
    Input {
        /// The input as given.
        input: String,
        /// Why.
        reason: String,
    },
    /// A `--tasks` or `--seeds` list that cannot be read, or an empty job.
    #[error("invalid batch job: {0}")]
    Job(String),
    /// A manifest could not be read, or the summary plot drawn.
    #[error(transparent)]
    Eval(#[from] affgrasp_eval::EvalError),
    /// A file of the output folder could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The Parquet file could not be written.
    #[error("cannot write {path}: {reason}")]
    Parquet {
        /// The file.
        path: PathBuf,
        /// The Parquet library's message.
        reason: String,
    },
    /// The worker threads could not be started.
    #[error("cannot start {threads} worker threads: {reason}")]
    Threads {
        /// Threads asked for.
        threads: usize,
        /// Why.
        reason: String,
    },
}

impl BatchError {
    pub(crate) fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> BatchError {
        let path = path.into();
        move |source| BatchError::Io { path, source }
    }
}
