//! Long calls that Ctrl-C stops. The work runs with the GIL released on a scoped thread while the
//! calling thread waits for it, checking Python's signal handlers every [`POLL`]; when one raises
//! (`KeyboardInterrupt` on Ctrl-C), the work's [`Cancel`] flag goes up, the work stops at its next
//! check (a planner batch, an evaluation item, a sample), and the exception reaches the caller.
//! Python runs signal handlers on its main thread only, so a call from another thread runs to
//! its end, as a pure-Python one would.

use affgrasp_core::Cancel;
use pyo3::prelude::*;
use std::sync::mpsc;
use std::time::Duration;

/// How often the waiting thread runs Python's signal handlers.
const POLL: Duration = Duration::from_millis(20);

/// Runs `work` without the GIL, stoppable by Ctrl-C as the module documentation says.
pub(crate) fn interruptible<T: Send>(py: Python<'_>, work: impl FnOnce(&Cancel) -> PyResult<T> + Send) -> PyResult<T> {
    let cancel = Cancel::new();
    py.detach(|| {
        std::thread::scope(|scope| {
            let (done, finished) = mpsc::channel::<()>();
            let cancel = &cancel;
            let worker = scope.spawn(move || {
                let result = work(cancel);
                let _ = done.send(());
                result
            });
            let mut interrupt = None;
            while let Err(mpsc::RecvTimeoutError::Timeout) = finished.recv_timeout(POLL) {
                if let Err(e) = Python::attach(|py| py.check_signals()) {
                    cancel.cancel();
                    interrupt = Some(e);
                    break;
                }
            }
            let result = worker.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic));
            match interrupt {
                Some(e) => Err(e),
                None => result,
            }
        })
    })
}
