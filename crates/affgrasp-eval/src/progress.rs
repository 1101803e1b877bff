//! How far a long evaluation or benchmark has come, for whoever shows it (the command-line tool
//! draws a bar on stderr; a library caller may log it or ignore it).

/// Receives the progress of [`crate::run_evaluation`] and the benchmarks. Called from worker
/// threads, so it must be `Sync`.
pub trait Progress: Sync {
    /// A new phase begins with `total` items of work (objects, runs, meshes).
    fn phase(&self, name: &str, total: usize);
    /// `items` more items of the current phase are done.
    fn advance(&self, items: usize);
}

/// Progress that goes nowhere.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoProgress;

impl Progress for NoProgress {
    fn phase(&self, _name: &str, _total: usize) {}
    fn advance(&self, _items: usize) {}
}
