//! The progress bar of long commands (eval, bench-grasp, bench-planner, demo): rate and ETA on
//! stderr, hidden with `--json` or when stderr is not a terminal.

use affgrasp::eval::Progress;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;

/// A bar on stderr (or a hidden one).
pub struct Bar(ProgressBar);

impl Bar {
    /// A bar over `total` items named `name`; hidden when `quiet` (the command prints JSON) or
    /// when stderr is not a terminal.
    pub fn new(name: &str, total: usize, quiet: bool) -> Self {
        let bar = ProgressBar::with_draw_target(Some(total as u64), target(quiet));
        bar.set_style(
            ProgressStyle::with_template("{msg:>14} [{bar:30}] {pos}/{len} {per_sec} ETA {eta}")
                .expect("the template is valid")
                .progress_chars("=> "),
        );
        bar.set_message(name.to_string());
        Bar(bar)
    }

    /// `items` more done.
    pub fn advance(&self, items: usize) {
        self.0.inc(items as u64);
    }

    /// `done` of `total` items.
    pub fn set(&self, done: usize, total: usize) {
        self.0.set_length(total as u64);
        self.0.set_position(done as u64);
    }

    /// Runs `f` (which prints to stdout) with the bar cleared, then redraws it.
    pub fn suspend<R>(&self, f: impl FnOnce() -> R) -> R {
        self.0.suspend(f)
    }

    /// Clears the bar.
    pub fn finish(&self) {
        self.0.finish_and_clear();
    }
}

impl Progress for Bar {
    fn phase(&self, name: &str, total: usize) {
        self.0.set_message(name.to_string());
        self.0.set_length(total as u64);
        self.0.reset();
    }

    fn advance(&self, items: usize) {
        Bar::advance(self, items);
    }
}

fn target(quiet: bool) -> ProgressDrawTarget {
    if quiet || !std::io::stderr().is_terminal() {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    }
}
