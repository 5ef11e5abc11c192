//! The one runner of the bindings: every call into the core goes through [`detach`] (one item)
//! or [`chunks`] (many items, with progress), and long single items report through a [`Job`].
//!
//! - **Ctrl-C.** SIGINT sets the core's cancellation flag ([`crate::api::run`], registered at
//!   import next to Python's own handler, which still runs). The core checks the flag inside
//!   long items (integration steps, bracket words, scanned states, batch rows, refinement levels,
//!   LU panels) and stops with [`Error::Cancelled`]; the runner then lets Python run its signal
//!   handler, which raises `KeyboardInterrupt` (or raises it itself if the handler does not).
//!   A call clears the flag when it starts, after Python has handled any earlier signal.
//! - **Callbacks.** A user callable that raises (a callable gait, a progress callback) has its
//!   exception kept in [`keep`]; the core sees [`Error::Callback`], which no step size retries,
//!   and the runner raises the kept exception unchanged.
//! - **Sizes.** Outputs are sized with checked arithmetic against a user-settable limit
//!   ([`output`]) and allocated fallibly, so an absurd request raises instead of aborting.

use crate::api::error::{Error, Result};
use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use std::cell::RefCell;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// Default limit of one output array, in bytes (8 GiB).
pub const DEFAULT_OUTPUT_LIMIT: u64 = 8 << 30;
static OUTPUT_LIMIT: AtomicU64 = AtomicU64::new(DEFAULT_OUTPUT_LIMIT);

thread_local! {
    /// The exception of the last user callback that raised on this thread.
    static KEPT: RefCell<Option<PyErr>> = const { RefCell::new(None) };
}

/// Keeps a callback's exception for the runner and returns the core's [`Error::Callback`].
pub fn keep(e: PyErr) -> Error {
    let msg = e.to_string();
    KEPT.with(|k| *k.borrow_mut() = Some(e));
    Error::Callback(msg)
}

/// The Python exception of a core error: the kept exception of a callback, `KeyboardInterrupt`
/// for a cancellation (after Python's handler ran), else the error's class.
pub fn to_py(e: Error) -> PyErr {
    match e {
        Error::Callback(msg) => KEPT
            .with(|k| k.borrow_mut().take())
            .unwrap_or_else(|| super::errors::SwimrsError::new_err(msg)),
        Error::Cancelled => {
            crate::api::run::reset();
            match Python::attach(|py| py.check_signals()) {
                Err(e) => e,
                Ok(()) => PyKeyboardInterrupt::new_err("interrupted"),
            }
        }
        e => e.into(),
    }
}

/// Lets Python handle a pending signal, then clears the cancellation flag (start of a call).
fn start(py: Python<'_>) -> PyResult<()> {
    py.check_signals()?;
    crate::api::run::reset();
    KEPT.with(|k| k.borrow_mut().take());
    Ok(())
}

/// Runs one item of core work with the GIL released.
pub fn detach<T: Send>(py: Python<'_>, f: impl FnOnce() -> Result<T> + Send) -> PyResult<T> {
    start(py)?;
    py.detach(|| crate::api::run::on_pool(f)).map_err(to_py)
}

/// The user-settable limit of one output, in bytes.
pub fn output_limit() -> u64 {
    OUTPUT_LIMIT.load(Ordering::Relaxed)
}

/// Sets the limit of one output, in bytes (at least 1 MiB).
pub fn set_output_limit(bytes: u64) -> Result<()> {
    if bytes < 1 << 20 {
        return Err(Error::Input(format!(
            "output limit {bytes} bytes must be at least 1 MiB (1048576)"
        )));
    }
    OUTPUT_LIMIT.store(bytes, Ordering::Relaxed);
    Ok(())
}

/// `bytes` in GiB with three significant digits.
fn gib(bytes: f64) -> String {
    let g = bytes / (1u64 << 30) as f64;
    let digits = if g >= 100.0 || g == 0.0 {
        0
    } else {
        (2 - g.log10().floor() as i64).clamp(0, 12) as usize
    };
    if g >= 1e6 {
        format!("{g:.3e} GiB")
    } else {
        format!("{g:.digits$} GiB")
    }
}

/// Checks that `dims` float64 values (their product, in checked arithmetic) fit under the
/// output limit; returns their number. `what` names the output in the message.
pub fn output_size(what: &str, dims: &[usize]) -> Result<usize> {
    let count = dims.iter().try_fold(1usize, |a, &d| a.checked_mul(d));
    let bytes = count.and_then(|c| c.checked_mul(8));
    let shape = dims
        .iter()
        .map(|d| d.to_string())
        .collect::<Vec<_>>()
        .join(", ");
    let limit = output_limit();
    match bytes {
        Some(b) if (b as u64) <= limit => Ok(b / 8),
        _ => {
            let est = dims.iter().map(|&d| d as f64).product::<f64>() * 8.0;
            Err(Error::Input(format!(
                "{what} of shape ({shape}) would need {}, above the output limit of {} \
                 (swimrs.set_output_limit); ask for fewer rows{}",
                gib(est),
                gib(limit as f64),
                if what.contains("scan") {
                    ", or use keep=\"summary\""
                } else {
                    ""
                }
            )))
        }
    }
}

/// A zeroed output of `dims` float64 values, sized by [`output_size`] and allocated fallibly.
pub fn output(what: &str, dims: &[usize]) -> Result<Vec<f64>> {
    let count = output_size(what, dims)?;
    let mut v = Vec::new();
    v.try_reserve_exact(count).map_err(|_| {
        Error::Input(format!(
            "{what}: could not allocate {} (the machine is short of memory)",
            gib(count as f64 * 8.0)
        ))
    })?;
    v.resize(count, 0.0);
    Ok(v)
}

/// Progress of one long item, reported at most every [`Job::INTERVAL`] seconds from inside the
/// work through `progress(done, total)` (the GIL taken for the call).
pub struct Job {
    progress: Option<Py<PyAny>>,
    total: f64,
    last: Mutex<Instant>,
}

impl Job {
    /// Seconds between two progress reports.
    pub const INTERVAL: f64 = 0.2;

    /// A job of `total` units; clears the cancellation flag like [`detach`].
    pub fn new(py: Python<'_>, progress: Option<Py<PyAny>>, total: f64) -> PyResult<Self> {
        start(py)?;
        Ok(Job {
            progress,
            total,
            last: Mutex::new(Instant::now()),
        })
    }

    /// Reports `done` units when the interval has passed (an exception of the callback is
    /// kept, see [`keep`]); call it from the thread that runs the job.
    pub fn tick(&self, done: f64) -> Result<()> {
        let Some(cb) = &self.progress else {
            return Ok(());
        };
        {
            let mut last = self
                .last
                .lock()
                .map_err(|_| Error::Solver("internal: progress lock poisoned".into()))?;
            if last.elapsed().as_secs_f64() < Self::INTERVAL {
                return Ok(());
            }
            *last = Instant::now();
        }
        Python::attach(|py| cb.call1(py, (done, self.total)).map(|_| ())).map_err(keep)
    }
}

/// Runs `f(start, m)` over the items `0..count` in chunks, GIL released, with
/// `progress(done, count)` between chunks: the first chunk is one item per thread, each next
/// one sized from the measured time per item to take about [`CHUNK_SECONDS`] (at most
/// doubling). Ctrl-C stops the work inside a chunk (the core checks the flag per item and
/// inside long items), so the chunk size only sets how often progress is reported; results
/// never depend on it.
pub fn chunks<F>(
    py: Python<'_>,
    count: usize,
    progress: Option<&Bound<'_, PyAny>>,
    mut f: F,
) -> PyResult<()>
where
    F: FnMut(usize, usize) -> Result<()> + Send,
{
    start(py)?;
    let threads = rayon::current_num_threads().max(1);
    let (mut done, mut chunk) = (0usize, threads);
    while done < count {
        let m = chunk.min(count - done);
        let t0 = Instant::now();
        py.detach(|| crate::api::run::on_pool(|| f(done, m)))
            .map_err(to_py)?;
        let per_item = t0.elapsed().as_secs_f64() / m as f64;
        done += m;
        py.check_signals()?;
        if let Some(cb) = progress {
            cb.call1((done, count))?;
        }
        let fit = if per_item > 0.0 {
            (CHUNK_SECONDS / per_item) as usize
        } else {
            usize::MAX
        };
        chunk = fit.clamp(threads, (2 * m).max(threads)).min(1 << 20);
    }
    Ok(())
}

/// Target wall time of one chunk of [`chunks`].
pub const CHUNK_SECONDS: f64 = 0.1;

/// Runs `f(start, m, rows)` over `0..count` in [`chunks`]; `f` fills the `m` rows of `width` of
/// its chunk of one preallocated output (`what` names it in a size error).
pub fn chunked<F>(
    py: Python<'_>,
    what: &str,
    count: usize,
    width: usize,
    progress: Option<&Bound<'_, PyAny>>,
    f: F,
) -> PyResult<Vec<f64>>
where
    F: Fn(usize, usize, &mut [f64]) -> Result<()> + Sync,
{
    let mut out = output(what, &[count, width])?;
    chunks(py, count, progress, |start, m| {
        f(start, m, &mut out[start * width..(start + m) * width])
    })?;
    Ok(out)
}

/// Runs `f` on every row of `rows` (`width` columns), `out_len` outputs per row, in parallel in
/// [`chunked`] pieces.
pub fn run_rows<F>(
    py: Python<'_>,
    what: &str,
    rows: &[f64],
    width: usize,
    out_len: usize,
    progress: Option<&Bound<'_, PyAny>>,
    f: F,
) -> PyResult<Vec<f64>>
where
    F: Fn(&[f64], &mut [f64]) -> Result<()> + Sync + Send,
{
    let k = rows.len().checked_div(width).unwrap_or(0);
    chunked(py, what, k, out_len, progress, |start, m, out| {
        let part = &rows[start * width..(start + m) * width];
        crate::api::run::map_rows(part, width, out_len, start, out, &f)
    })
}

/// Registers the SIGINT flag beside Python's handler, when Python handles SIGINT (not when it
/// is ignored or left at the default); without it, Ctrl-C is seen between chunks only.
pub fn register_interrupt(py: Python<'_>) -> PyResult<()> {
    let signal = py.import("signal")?;
    let handler = signal.call_method1("getsignal", (signal.getattr("SIGINT")?,))?;
    if handler.is_callable() {
        // failing to register leaves Ctrl-C to the checks between chunks
        let _ = signal_hook::flag::register(signal_hook::consts::SIGINT, crate::api::run::flag());
    }
    Ok(())
}
