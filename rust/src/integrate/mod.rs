//! Time integration: explicit Runge–Kutta methods with tableaux as data ([`tableau`]) and one
//! stepping routine ([`rk`]).
//!
//! RK4 takes fixed steps; Dormand–Prince 5(4) and DOP853 \[DP\] \[HNW\] adapt the step to an error estimate
//! measured in the RMS norm of `err_i / (atol + rtol max(|y_i|, |y_new_i|))`, as Hairer's codes
//! and SciPy do. Dormand–Prince fills output times from its dense output; DOP853 and RK4 shorten
//! steps to land on them. A right-hand side that fails inside a trial step (a stage outside the
//! admissible shapes) rejects the step; if it still fails at the smallest step, or the step size
//! underflows, or `max_steps` is exceeded, integration stops with a [`Failure`] that carries the
//! time reached and the trajectory so far.

pub mod dense;
pub mod rk;
pub mod tableau;

pub use dense::DenseOutput;

use crate::error::{Error, Result};

/// A first-order system `y' = F(t, y)`.
pub trait System {
    /// Dimension of `y`.
    fn dim(&self) -> usize;
    /// Writes `F(t, y)` into `dy`.
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<()>;
}

/// Integration method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Classical Runge–Kutta, order 4, fixed step.
    Rk4,
    /// Dormand–Prince 5(4), adaptive, dense output.
    Dopri5,
    /// Dormand–Prince 8(5,3), adaptive.
    Dop853,
}

impl Method {
    /// Parses `"rk4"`, `"dopri5"` (alias `"rk45"`) or `"dop853"`.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "rk4" => Ok(Method::Rk4),
            "dopri5" | "rk45" => Ok(Method::Dopri5),
            "dop853" => Ok(Method::Dop853),
            _ => Err(Error::Input(format!(
                "unknown method {name:?}; expected \"rk4\", \"dopri5\" or \"dop853\""
            ))),
        }
    }

    /// The method's tableau.
    pub fn tableau(&self) -> &'static tableau::Tableau {
        match self {
            Method::Rk4 => &tableau::RK4,
            Method::Dopri5 => &tableau::DOPRI5,
            Method::Dop853 => &tableau::DOP853,
        }
    }
}

/// Degree of the dense-output polynomial of a method ([`dense`]).
pub fn dense_degree(method: Method) -> usize {
    dense::degree(method.tableau())
}

/// Integration options.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// Method.
    pub method: Method,
    /// Relative tolerance (adaptive methods).
    pub rtol: f64,
    /// Absolute tolerance (adaptive methods).
    pub atol: f64,
    /// Most steps (accepted and rejected) before giving up.
    pub max_steps: usize,
    /// Fixed step of RK4 (and of any method with `fixed_step`), or the first step of the
    /// adaptive methods (`None`: automatic; 1000 equal steps when fixed).
    pub step: Option<f64>,
    /// Take fixed steps with any tableau (for convergence studies).
    pub fixed_step: bool,
    /// Keep the continuous extension of every step ([`dense`]; DOP853 pays three right-hand
    /// side evaluations per step for it, the others nothing).
    pub dense: bool,
}

impl Options {
    /// Checks the tolerances, the step and `max_steps`.
    pub fn validate(&self) -> Result<()> {
        if !(self.rtol.is_finite() && self.rtol > 0.0) {
            return Err(Error::Input(format!(
                "rtol={} must be finite and > 0",
                self.rtol
            )));
        }
        if !(self.atol.is_finite() && self.atol >= 0.0) {
            return Err(Error::Input(format!(
                "atol={} must be finite and >= 0",
                self.atol
            )));
        }
        if self.max_steps == 0 {
            return Err(Error::Input("max_steps must be > 0".into()));
        }
        if let Some(h) = self.step {
            if !(h.is_finite() && h > 0.0) {
                return Err(Error::Input(format!("step={h} must be finite and > 0")));
            }
        }
        Ok(())
    }
}

/// States at the output times.
#[derive(Clone, Debug, Default)]
pub struct Solution {
    /// Output times reached.
    pub t: Vec<f64>,
    /// States, `t.len() x dim`, row-major.
    pub y: Vec<f64>,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand side evaluations.
    pub evaluations: usize,
    /// The continuous extension, when asked for ([`Options::dense`]) or when a [`StepHook`] ran.
    pub dense: Option<DenseOutput>,
    /// A [`StepHook`] ended the run (at the end of the last step of `dense`).
    pub stopped: bool,
}

/// Why integration stopped early, when, and what it had computed.
#[derive(Clone, Debug)]
pub struct Failure {
    /// The cause (an [`Error::Integration`] message naming the time reached).
    pub error: Error,
    /// Time of the last accepted state.
    pub t_reached: f64,
    /// The last accepted state.
    pub y_reached: Vec<f64>,
    /// Output so far.
    pub partial: Solution,
}

/// Checks that output times are finite, non-decreasing and not before `t0`.
pub fn check_times(t0: f64, t_out: &[f64]) -> Result<()> {
    if !t0.is_finite() {
        return Err(Error::Input(format!("t0={t0} must be finite")));
    }
    let mut prev = t0;
    for (i, &t) in t_out.iter().enumerate() {
        if !t.is_finite() || t < prev {
            return Err(Error::Input(format!(
                "output time {i} ({t}) must be finite and not before the previous one ({prev})"
            )));
        }
        prev = t;
    }
    Ok(())
}

/// Called after every accepted step with the time reached; an error stops the integration
/// (the bindings use it for progress and Ctrl-C). It never changes the steps taken.
pub type Monitor<'a> = &'a dyn Fn(f64) -> Result<()>;

/// Called after every accepted step with its start, its end and its dense coefficients
/// (`(degree + 1) x dim`, see [`dense`]); `Ok(true)` ends the run there (an event found by the
/// caller, such as a terminal event of the Python API).
pub type StepHook<'a> = &'a dyn Fn(f64, f64, &[f64]) -> Result<bool>;

/// Integrates `sys` from `(t0, y0)` and returns the states at `t_out` (non-decreasing, `>= t0`).
pub fn integrate(
    sys: &dyn System,
    t0: f64,
    y0: &[f64],
    t_out: &[f64],
    opts: &Options,
) -> std::result::Result<Solution, Box<Failure>> {
    rk::run(sys, t0, y0, t_out, opts, None, None)
}

/// [`integrate`] with a [`Monitor`] called after every accepted step.
pub fn integrate_monitored(
    sys: &dyn System,
    t0: f64,
    y0: &[f64],
    t_out: &[f64],
    opts: &Options,
    monitor: Monitor<'_>,
) -> std::result::Result<Solution, Box<Failure>> {
    rk::run(sys, t0, y0, t_out, opts, Some(monitor), None)
}

/// [`integrate_monitored`] with a [`StepHook`] after every accepted step (which implies the
/// dense output).
pub fn integrate_hooked(
    sys: &dyn System,
    t0: f64,
    y0: &[f64],
    t_out: &[f64],
    opts: &Options,
    monitor: Monitor<'_>,
    hook: StepHook<'_>,
) -> std::result::Result<Solution, Box<Failure>> {
    rk::run(sys, t0, y0, t_out, opts, Some(monitor), Some(hook))
}

#[cfg(test)]
mod tests;
