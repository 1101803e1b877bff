//! How far a long evaluation or benchmark has come, for whoever shows it (the command-line tool
//! draws a bar on stderr; a library caller may log it or ignore it).

use crate::EvalError;

/// Receives the progress of [`crate::run_evaluation`] and the benchmarks. Called from worker
/// threads, so it must be `Sync`.
pub trait Progress: Sync {
    /// A new phase begins with `total` items of work (objects, runs, meshes).
    fn phase(&self, name: &str, total: usize);
    /// `items` more items of the current phase are done.
    fn advance(&self, items: usize);
    /// Whether the caller wants the run stopped: every item checks before it starts, and the run
    /// ends with [`EvalError::Cancelled`]. Never, by default.
    fn cancelled(&self) -> bool {
        false
    }
}

/// [`EvalError::Cancelled`] when `progress` says stop: each item's first line.
pub(crate) fn checkpoint(progress: &dyn Progress) -> Result<(), EvalError> {
    if progress.cancelled() {
        Err(EvalError::Cancelled)
    } else {
        Ok(())
    }
}

/// Progress that goes nowhere.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoProgress;

impl Progress for NoProgress {
    fn phase(&self, _name: &str, _total: usize) {}
    fn advance(&self, _items: usize) {}
}
