//! The one error type of the numerical core.
//!
//! Every fallible function of the core returns [`Result`]. The Python layer maps each variant to
//! one exception class of the `swimrs.SwimrsError` hierarchy (see `python/errors.rs`); messages
//! name the offending value and the admissible range, because they reach the user verbatim.

use thiserror::Error;

/// Errors of the numerical core.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    /// The shape parameters leave the admissible set of the shape family.
    #[error("{0}")]
    Shape(String),
    /// A numerical solver failed (singular system, non-finite result, forbidden net flux).
    #[error("{0}")]
    Solver(String),
    /// An argument is outside its admissible range, has the wrong length, or is not finite.
    #[error("{0}")]
    Input(String),
    /// The working memory a solve needs is above the memory budget, or the system refused an
    /// allocation ([`crate::memory`]); the message names the work, `N`, the bytes and the budget.
    #[error("{0}")]
    Memory(String),
    /// Time integration failed (the message names the time reached).
    #[error("{0}")]
    Integration(String),
    /// The work was cancelled (Ctrl-C, see [`crate::cancel`]); the bindings raise
    /// `KeyboardInterrupt`.
    #[error("interrupted")]
    Cancelled,
    /// A user callback (a Python callable gait, a progress callback) raised; the bindings keep
    /// its exception and raise it unchanged.
    #[error("a callback raised: {0}")]
    Callback(String),
}

impl Error {
    /// The same error, its message prefixed by `what: ` (which row or state of a batch failed).
    pub fn at(self, what: impl std::fmt::Display) -> Error {
        let m = |s: String| format!("{what}: {s}");
        match self {
            Error::Shape(s) => Error::Shape(m(s)),
            Error::Solver(s) => Error::Solver(m(s)),
            Error::Input(s) => Error::Input(m(s)),
            Error::Integration(s) => Error::Integration(m(s)),
            Error::Memory(s) => Error::Memory(m(s)),
            e @ (Error::Cancelled | Error::Callback(_)) => e,
        }
    }

    /// Whether no retry can help: a solver that failed at an admissible shape, a cancellation
    /// or a callback that raised (the integrator stops instead of shrinking its step).
    pub fn is_fatal(&self) -> bool {
        matches!(
            self,
            Error::Solver(_) | Error::Memory(_) | Error::Cancelled | Error::Callback(_)
        )
    }
}

/// Result type of the core.
pub type Result<T> = std::result::Result<T, Error>;

/// Fails with [`Error::Input`] unless every value is finite; `what` names the argument.
pub fn require_finite(what: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(Error::Input(format!(
            "{what} must be finite, but entry {i} is {}",
            values[i]
        ))),
    }
}

/// Fails with [`Error::Input`] unless `values.len() == expected`.
pub fn require_len(what: &str, values: &[f64], expected: usize) -> Result<()> {
    if values.len() == expected {
        Ok(())
    } else {
        Err(Error::Input(format!(
            "{what} must have {expected} entries, got {}",
            values.len()
        )))
    }
}

/// Fails with [`Error::Solver`] unless every computed value is finite.
pub fn require_finite_result(what: &str, values: &[f64]) -> Result<()> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(Error::Solver(format!(
            "{what} is not finite (overflow or a degenerate shape); reduce the size of the inputs"
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finite_check_names_the_entry() {
        let e = require_finite("s", &[0.0, f64::NAN]).unwrap_err();
        assert_eq!(
            e,
            Error::Input("s must be finite, but entry 1 is NaN".into())
        );
        assert!(require_finite("s", &[1.0, 2.0]).is_ok());
    }

    #[test]
    fn length_check_names_both_lengths() {
        let e = require_len("s", &[0.0], 4).unwrap_err();
        assert!(e.to_string().contains("4 entries, got 1"));
    }
}
