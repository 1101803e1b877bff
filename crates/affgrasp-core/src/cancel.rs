//! Stopping a long call from outside: the Python front end raises the flag on Ctrl-C, and the
//! long loops (the planner's batches, evaluation and benchmark items) look at it between units of
//! work and end early with a "cancelled" error.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// A flag shared between a long call and whoever may stop it. Clones share the flag; a new one is
/// down. Two tokens are equal when they share a flag.
#[derive(Debug, Clone, Default)]
pub struct Cancel(Arc<AtomicBool>);

impl Cancel {
    /// A flag that is down.
    pub fn new() -> Self {
        Self::default()
    }

    /// Raises the flag: every call holding a clone stops at its next check.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// Whether the flag is up.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

impl PartialEq for Cancel {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clones_share_the_flag_and_fresh_tokens_do_not() {
        let a = Cancel::new();
        let b = a.clone();
        let c = Cancel::new();
        a.cancel();
        assert!(b.is_cancelled() && !c.is_cancelled());
        assert_eq!(a, b);
        assert_ne!(a, c);
    }
}
