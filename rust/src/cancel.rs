//! Cancellation of long work: one process-wide flag, checked inside long items.
//!
//! The Python bindings set it from SIGINT (Ctrl-C) and clear it when a call starts; the core
//! checks it between integration steps, bracket words, scanned states, batch rows, refinement
//! levels and the column blocks of large LU factorisations, and stops with
//! [`Error::Cancelled`]. Without the bindings nothing sets it and a check is one relaxed load.

use crate::error::{Error, Result};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, LazyLock};

static FLAG: LazyLock<Arc<AtomicBool>> = LazyLock::new(|| Arc::new(AtomicBool::new(false)));

/// The flag itself, for a signal handler to set (`signal_hook::flag::register`).
pub fn flag() -> Arc<AtomicBool> {
    Arc::clone(&FLAG)
}

/// Fails with [`Error::Cancelled`] once cancellation was requested.
#[inline]
pub fn check() -> Result<()> {
    if FLAG.load(Ordering::Relaxed) {
        Err(Error::Cancelled)
    } else {
        Ok(())
    }
}

/// Whether cancellation was requested.
pub fn requested() -> bool {
    FLAG.load(Ordering::Relaxed)
}

/// Clears the flag (at the start of a call: a Ctrl-C before it belongs to Python).
pub fn reset() {
    FLAG.store(false, Ordering::Relaxed);
}
