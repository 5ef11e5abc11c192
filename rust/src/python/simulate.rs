//! `_core.Gait`, `_core.ClosedForm`, `_core.simulate` and `_core.simulate_many`.

use super::convert::{rows2, vec1};
use super::errors::{InputError, IntegrationError};
use super::runner::{chunks, keep, output_size, to_py, Job};
use super::shape::Shape;
use super::swimmer::Swimmer;
use crate::api::dynamics::{tabulate, Driven, Dynamics, PhaseSplit, Tabulated};
use crate::api::error::{Error, Result};
use crate::api::gait::{self, Interpolation, Stroke};
use crate::api::integrate::{self, check_times, DenseOutput, Failure, Method, Options, Solution};
use crate::api::paper::{self, Printed};
use crate::api::run::on_pool;
use crate::api::shape;
use numpy::ndarray::Array2;
use numpy::ndarray::Array3;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

/// A gait evaluated in Rust.
#[pyclass(module = "swimrs._core", frozen)]
pub struct Gait {
    pub(super) inner: gait::Gait,
}

#[pymethods]
impl Gait {
    /// `s(t) = mean + sum_h cos[h] cos(h w t) + sin[h] sin(h w t)`; cos, sin of shape (H, n).
    #[staticmethod]
    fn fourier(
        period: f64,
        mean: PyReadonlyArray1<'_, f64>,
        cos: PyReadonlyArray2<'_, f64>,
        sin: PyReadonlyArray2<'_, f64>,
    ) -> PyResult<Self> {
        let (c, _, _) = rows2(&cos);
        let (s, _, _) = rows2(&sin);
        Ok(Gait {
            inner: gait::Gait::fourier(period, vec1(&mean), c, s)?,
        })
    }

    /// Interpolated samples: t (k,), s (k, n), kind "linear" | "cubic" | "periodic".
    #[staticmethod]
    fn samples(
        t: PyReadonlyArray1<'_, f64>,
        s: PyReadonlyArray2<'_, f64>,
        kind: &str,
    ) -> PyResult<Self> {
        let kind = Interpolation::parse(kind)?;
        let (sv, _, _) = rows2(&s);
        Ok(Gait {
            inner: gait::Gait::samples(vec1(&t), sv, kind)?,
        })
    }

    /// Number of shape parameters.
    #[getter]
    fn n_params(&self) -> usize {
        self.inner.n_params()
    }

    /// The period (None for a non-periodic gait).
    #[getter]
    fn period(&self) -> Option<f64> {
        self.inner.period()
    }

    /// `(s(t), s'(t))` at each time of `t` (k,): two (k, n) arrays.
    fn eval<'py>(&self, py: Python<'py>, t: PyReadonlyArray1<'py, f64>) -> PyResult<Pair2<'py>> {
        let ts = vec1(&t);
        let n = self.inner.n_params();
        let (mut s, mut ds) = (vec![0.0; ts.len() * n], vec![0.0; ts.len() * n]);
        for (i, &ti) in ts.iter().enumerate() {
            crate::api::error::require_finite("time t", &[ti])?;
            self.inner
                .eval(ti, &mut s[i * n..(i + 1) * n], &mut ds[i * n..(i + 1) * n])?;
        }
        Ok((to2(py, ts.len(), n, s)?, to2(py, ts.len(), n, ds)?))
    }
}

type Pair2<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);

fn to2<'py>(
    py: Python<'py>,
    r: usize,
    c: usize,
    v: Vec<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let a = Array2::from_shape_vec((r, c), v)
        .map_err(|_| Error::Solver("internal: bad result shape".into()))?;
    Ok(a.into_pyarray(py))
}

/// The paper's closed-form model with coefficient data from `swimrs.paper`.
#[pyclass(module = "swimrs._core", frozen)]
pub struct ClosedForm {
    inner: paper::ClosedForm,
}

#[pymethods]
impl ClosedForm {
    #[new]
    #[pyo3(signature = (m0, m1, c, shape, printed=None))]
    fn new(
        m0: PyReadonlyArray1<'_, f64>,
        m1: PyReadonlyArray1<'_, f64>,
        c: PyReadonlyArray1<'_, f64>,
        shape: &Shape,
        printed: Option<(f64, f64, f64)>,
    ) -> PyResult<Self> {
        let radial = match &shape.inner {
            shape::Shape::Radial(r) => r.clone(),
            _ => {
                return Err(Error::Input(
                    "the closed-form model needs a radial shape family".into(),
                )
                .into())
            }
        };
        let printed = printed.map(|(eps, mass, rho)| Printed { eps, mass, rho });
        Ok(ClosedForm {
            inner: paper::ClosedForm::new(vec1(&m0), vec1(&m1), vec1(&c), printed, radial)?,
        })
    }

    /// The connection `A(s)` (3, n) of the derived model.
    fn connection<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let s = vec1(&s);
        crate::api::error::require_len("shape parameter s", &s, self.inner.n)?;
        to2(py, 3, self.inner.n, self.inner.connection(&s))
    }
}

/// A Python callable `t -> (s, s')`: the slow path.
struct PyStroke {
    f: Py<PyAny>,
    n: usize,
}

impl Stroke for PyStroke {
    fn n_params(&self) -> usize {
        self.n
    }

    fn eval(&self, t: f64, s: &mut [f64], ds: &mut [f64]) -> Result<()> {
        // an exception of the callable, and a malformed result, end the run: both are kept
        // and raised unchanged (no smaller step can help)
        Python::attach(|py| -> Result<()> {
            let bad = |m: String| {
                keep(InputError::new_err(format!(
                    "the gait callable at t={t}: {m}"
                )))
            };
            let out = self.f.call1(py, (t,)).map_err(keep)?;
            let (a, b): (Vec<f64>, Vec<f64>) = out.extract(py).map_err(|_| {
                bad(format!(
                    "must return two sequences of {} real numbers (s, s'), got {}",
                    self.n,
                    short_repr(out.bind(py))
                ))
            })?;
            if a.len() != self.n || b.len() != self.n {
                return Err(bad(format!(
                    "returned {} and {} values, expected {}",
                    a.len(),
                    b.len(),
                    self.n
                )));
            }
            if let Some(i) = (0..self.n).find(|&i| !(a[i].is_finite() && b[i].is_finite())) {
                return Err(bad(format!(
                    "returned a value that is not finite: s[{i}]={}, s'[{i}]={}",
                    a[i], b[i]
                )));
            }
            s.copy_from_slice(&a);
            ds.copy_from_slice(&b);
            Ok(())
        })
    }
}

/// At most 80 characters of `repr(x)`.
fn short_repr(x: &Bound<'_, PyAny>) -> String {
    let r = x
        .repr()
        .map(|r| r.to_string())
        .unwrap_or_else(|_| "?".into());
    if r.chars().count() > 80 {
        format!("{}...", r.chars().take(77).collect::<String>())
    } else {
        r
    }
}

/// The dynamics of a `_core.Swimmer` or `_core.ClosedForm` (a cheap copy).
fn dynamics(model: &Bound<'_, PyAny>) -> PyResult<Model> {
    if let Ok(sw) = model.cast::<Swimmer>() {
        return Ok(Model::Full(sw.get().inner.clone()));
    }
    if let Ok(cf) = model.cast::<ClosedForm>() {
        return Ok(Model::Closed(cf.get().inner.clone()));
    }
    if let Ok(ch) = model.cast::<super::chain::Chain>() {
        return Ok(Model::Chain(ch.get().inner.clone()));
    }
    Err(Error::Input("model must be a Swimmer or a paper.ClosedFormModel".into()).into())
}

enum Model {
    Full(crate::api::model::Swimmer),
    Closed(paper::ClosedForm),
    Chain(crate::api::mass::ChainModel),
}

impl Model {
    fn get(&self) -> &dyn Dynamics {
        match self {
            Model::Full(s) => s,
            Model::Closed(c) => c,
            Model::Chain(c) => c,
        }
    }
}

fn options(
    method: &str,
    rtol: f64,
    atol: f64,
    max_steps: i64,
    step: Option<f64>,
    fixed_step: bool,
    dense: bool,
) -> Result<Options> {
    if max_steps <= 0 {
        return Err(Error::Input(format!("max_steps={max_steps} must be > 0")));
    }
    let o = Options {
        method: Method::parse(method)?,
        rtol,
        atol,
        max_steps: max_steps as usize,
        step,
        fixed_step,
        dense,
    };
    o.validate()?;
    Ok(o)
}

type Output<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray2<f64>>,
    (usize, usize, usize),
);

fn output<'py>(py: Python<'py>, sol: Solution, dim: usize) -> PyResult<Output<'py>> {
    let k = sol.t.len();
    let stats = (sol.steps, sol.rejected, sol.evaluations);
    Ok((
        PyArray1::from_vec(py, sol.t),
        to2(py, k, dim, sol.y)?,
        stats,
    ))
}

/// The dense output as `(t, c)`: step boundaries (steps + 1,) and coefficients
/// (steps, degree + 1, dim) of `y(t_i + x h_i) = sum_m c[i, m] x^m`.
type Dense<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray3<f64>>);

/// Which path gave a run its mass matrices: `"along_stroke"` (`dynamics::along`, with the
/// samples per period and its estimate), `"solve"` or `"closed_form"`.
type RowsPath = (&'static str, usize, f64);

/// A trajectory's arrays: [`Output`], its dense output when kept, and its [`RowsPath`].
type Traced<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray2<f64>>,
    (usize, usize, usize),
    Option<Dense<'py>>,
    RowsPath,
);

fn dense_to_py<'py>(py: Python<'py>, d: DenseOutput, dim: usize) -> PyResult<Dense<'py>> {
    let steps = d.t.len().saturating_sub(1);
    let c = Array3::from_shape_vec((steps, d.degree + 1, dim), d.c)
        .map_err(|_| Error::Solver("internal: bad dense output shape".into()))?;
    Ok((PyArray1::from_vec(py, d.t), c.into_pyarray(py)))
}

fn traced<'py>(
    py: Python<'py>,
    mut sol: Solution,
    dim: usize,
    path: RowsPath,
) -> PyResult<Traced<'py>> {
    let dense = sol.dense.take();
    let (t, y, stats) = output(py, sol, dim)?;
    let dense = match dense {
        Some(d) => Some(dense_to_py(py, d, dim)?),
        None => None,
    };
    Ok((t, y, stats, dense, path))
}

fn failure_to_py(py: Python<'_>, f: Failure, dim: usize, index: Option<usize>) -> PyErr {
    if matches!(f.error, Error::Cancelled | Error::Callback(_)) {
        return to_py(f.error);
    }
    let msg = match index {
        Some(i) => format!("item {i}: {}", f.error),
        None => f.error.to_string(),
    };
    let err = IntegrationError::new_err(msg);
    let value = err.value(py);
    let t_reached = f.t_reached;
    let attach = || -> PyResult<()> {
        let (t, y, _) = output(py, f.partial, dim)?;
        value.setattr("t_reached", t_reached)?;
        value.setattr("t", t)?;
        value.setattr("y", y)?;
        value.setattr("index", index)?;
        Ok(())
    };
    match attach() {
        Ok(()) => err,
        Err(e) => e,
    }
}

fn check_state(model: &dyn Dynamics, q0: &[f64]) -> Result<()> {
    crate::api::error::require_len(
        "initial state (pose, impulse, shape)",
        q0,
        6 + model.n_params(),
    )?;
    crate::api::error::require_finite("initial state (pose, impulse, shape)", q0)
}

/// Integrates a model driven by a gait (a `_core.Gait`, or a Python callable `t -> (s, s')`).
/// Ctrl-C stops it between steps; every 0.2 s it calls `progress(t, t_end)`. With `phases`, the
/// dynamic and geometric phases are integrated beside the state (6 more columns).
#[pyfunction]
#[pyo3(signature = (model, gait, q0, t_out, method, rtol, atol, max_steps, step=None, fixed_step=false, progress=None, phases=false, dense=false, on_step=None))]
pub fn simulate<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyAny>,
    gait: &Bound<'py, PyAny>,
    q0: PyReadonlyArray1<'py, f64>,
    t_out: PyReadonlyArray1<'py, f64>,
    method: &str,
    rtol: f64,
    atol: f64,
    max_steps: i64,
    step: Option<f64>,
    fixed_step: bool,
    progress: Option<Py<PyAny>>,
    phases: bool,
    dense: bool,
    on_step: Option<Py<PyAny>>,
) -> PyResult<Traced<'py>> {
    let m = dynamics(model)?;
    let dynm = m.get();
    let (mut q0, t_out) = (vec1(&q0), vec1(&t_out));
    let opts = options(method, rtol, atol, max_steps, step, fixed_step, dense)?;
    check_state(dynm, &q0)?;
    check_times(0.0, &t_out)?;
    if phases {
        q0.extend_from_slice(&[0.0; 6]);
    }
    let dim = q0.len();
    let t_end = t_out.last().copied().unwrap_or(0.0);
    output_size("trajectory", &[t_out.len(), dim])?;
    let job = Job::new(py, progress, t_end)?;
    let monitor = |t: f64| job.tick(t);
    // events: the Python hook sees every accepted step's polynomial and may end the run
    let width = (integrate::dense_degree(opts.method) + 1) * dim;
    let hook = |t0: f64, t1: f64, c: &[f64]| -> Result<bool> {
        let Some(f) = on_step.as_ref() else {
            return Ok(false);
        };
        Python::attach(|py| {
            let coeffs = Array2::from_shape_vec((width / dim, dim), c.to_vec())
                .map_err(|_| Error::Solver("internal: bad step coefficients".into()))?
                .into_pyarray(py);
            let out = f.call1(py, (t0, t1, coeffs)).map_err(keep)?;
            out.is_truthy(py).map_err(keep)
        })
    };
    let run = |model: &dyn Dynamics, stroke: &dyn Stroke| {
        let go = |sys: &dyn integrate::System| {
            if on_step.is_some() {
                integrate::integrate_hooked(sys, 0.0, &q0, &t_out, &opts, &monitor, &hook)
            } else {
                integrate::integrate_monitored(sys, 0.0, &q0, &t_out, &opts, &monitor)
            }
        };
        if phases {
            go(&PhaseSplit { model, stroke })
        } else {
            go(&Driven { model, stroke })
        }
    };
    let mut path: RowsPath = ("solve", 0, f64::NAN);
    if matches!(m, Model::Closed(_)) {
        path.0 = "closed_form";
    }
    let result = if let Ok(g) = gait.cast::<Gait>() {
        let stroke = &g.get().inner;
        if stroke.n_params() != dynm.n_params() {
            return Err(Error::Input(format!(
                "the gait has {} shape parameters, the model {}",
                stroke.n_params(),
                dynm.n_params()
            ))
            .into());
        }
        // the rows tabulated along a Fourier stroke, where that pays (`dynamics::along`)
        let tab = match &m {
            Model::Full(sw) => py.detach(|| on_pool(|| tabulate(sw, stroke, t_end)))?,
            Model::Chain(c) => py.detach(|| on_pool(|| tabulate(c, stroke, t_end)))?,
            Model::Closed(_) => None,
        };
        if let Some(t) = &tab {
            path = t.path();
        }
        let model: &dyn Dynamics = match &tab {
            Some(t) => t,
            None => dynm,
        };
        py.detach(|| on_pool(|| run(model, stroke)))
    } else if gait.is_callable() {
        let stroke = PyStroke {
            f: gait.clone().unbind(),
            n: dynm.n_params(),
        };
        py.detach(|| on_pool(|| run(dynm, &stroke)))
    } else {
        return Err(
            Error::Input("gait must be a swimrs gait or a callable t -> (s, s')".into()).into(),
        );
    };
    match result {
        Ok(sol) => traced(py, sol, dim, path),
        Err(f) => Err(failure_to_py(py, *f, dim, None)),
    }
}

/// Integrates an ensemble in parallel: `gaits` (one per item, or one for all) and initial
/// states `q0` (k, 6 + n). Results are identical to serial `simulate` calls.
#[pyfunction]
#[pyo3(signature = (model, gaits, q0, t_out, method, rtol, atol, max_steps, step=None, fixed_step=false, progress=None, dense=false))]
pub fn simulate_many<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyAny>,
    gaits: Vec<Bound<'py, Gait>>,
    q0: PyReadonlyArray2<'py, f64>,
    t_out: PyReadonlyArray1<'py, f64>,
    method: &str,
    rtol: f64,
    atol: f64,
    max_steps: i64,
    step: Option<f64>,
    fixed_step: bool,
    progress: Option<&Bound<'py, PyAny>>,
    dense: bool,
) -> PyResult<Vec<Traced<'py>>> {
    let m = dynamics(model)?;
    let dynm = m.get();
    let (q, k, w) = rows2(&q0);
    let t_out = vec1(&t_out);
    let opts = options(method, rtol, atol, max_steps, step, fixed_step, dense)?;
    check_times(0.0, &t_out)?;
    let dim = 6 + dynm.n_params();
    if w != dim {
        return Err(
            Error::Input(format!("initial states must have {dim} columns, got {w}")).into(),
        );
    }
    if gaits.len() != k && gaits.len() != 1 {
        return Err(
            Error::Input(format!("give one gait or {k} gaits, got {}", gaits.len())).into(),
        );
    }
    let strokes: Vec<gait::Gait> = gaits.iter().map(|g| g.get().inner.clone()).collect();
    for (i, g) in strokes.iter().enumerate() {
        if g.n_params() != dynm.n_params() {
            return Err(Error::Input(format!(
                "gait {i} has {} shape parameters, the model {}",
                g.n_params(),
                dynm.n_params()
            ))
            .into());
        }
    }
    for i in 0..k {
        check_state(dynm, &q[i * dim..(i + 1) * dim])
            .map_err(|e| Error::Input(format!("item {i}: {e}")))?;
    }
    output_size("ensemble of trajectories", &[k, t_out.len(), dim])?;
    // each stroke's rows tabulated where that pays, as `simulate` does (so that each item
    // equals its serial run bitwise)
    let t_end = t_out.last().copied().unwrap_or(0.0);
    let tabs: Vec<Option<Tabulated<'_>>> = match &m {
        Model::Full(sw) => py.detach(|| {
            on_pool(|| {
                strokes
                    .iter()
                    .map(|g| tabulate(sw, g, t_end))
                    .collect::<Result<Vec<_>>>()
            })
        })?,
        Model::Chain(c) => py.detach(|| {
            on_pool(|| {
                strokes
                    .iter()
                    .map(|g| tabulate(c, g, t_end))
                    .collect::<Result<Vec<_>>>()
            })
        })?,
        Model::Closed(_) => strokes.iter().map(|_| None).collect(),
    };
    let paths: Vec<RowsPath> = tabs
        .iter()
        .map(|t| match (t, &m) {
            (Some(t), _) => t.path(),
            (None, Model::Full(_) | Model::Chain(_)) => ("solve", 0, f64::NAN),
            (None, Model::Closed(_)) => ("closed_form", 0, f64::NAN),
        })
        .collect();
    let mut sols: Vec<Solution> = Vec::with_capacity(k);
    let mut failed: Option<(usize, Box<Failure>)> = None;
    let run = chunks(py, k, progress, |start, m| {
        let part = crate::api::run::map_items(start, m, |i| {
            let j = if strokes.len() == 1 { 0 } else { i };
            let model: &dyn Dynamics = match &tabs[j] {
                Some(t) => t,
                None => dynm,
            };
            let sys = Driven {
                model,
                stroke: &strokes[j],
            };
            integrate::integrate(&sys, 0.0, &q[i * dim..(i + 1) * dim], &t_out, &opts)
        });
        match part {
            Ok(v) => {
                sols.extend(v);
                Ok(())
            }
            Err((i, f)) => {
                let e = f.error.clone();
                failed = Some((i, f));
                Err(e)
            }
        }
    });
    if let Some((i, f)) = failed {
        return Err(failure_to_py(py, *f, dim, Some(i)));
    }
    run?;
    let mut out = Vec::with_capacity(k);
    for (i, sol) in sols.into_iter().enumerate() {
        let j = if strokes.len() == 1 { 0 } else { i };
        out.push(traced(py, sol, dim, paths[j])?);
    }
    Ok(out)
}

/// The net motion of one period of a Fourier stroke and its exact gradient with respect to the
/// coefficients `theta = (mean, cos_1..cos_H, sin_1..sin_H)` (each `n`): forward sensitivities
/// ([`crate::api::design`]) integrated with the motion. Returns the final `(pose, impulse)` (6,), the
/// sensitivities (6, P) and the integrator's statistics.
#[pyfunction]
#[pyo3(signature = (model, harmonics, period, theta, impulse, rtol, atol, max_steps, local=false))]
pub fn stroke_sensitivity<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyAny>,
    harmonics: usize,
    period: f64,
    theta: PyReadonlyArray1<'py, f64>,
    impulse: (f64, f64, f64),
    rtol: f64,
    atol: f64,
    max_steps: i64,
    local: bool,
) -> PyResult<Output<'py>> {
    use crate::api::design::RigidJet;
    use crate::api::design::Sensitivity;
    use crate::api::design::{initial_state, ChainLocal, FourierStroke, Local};
    let m = dynamics(model)?;
    let n = match &m {
        Model::Full(s) => RigidJet::n_params(s),
        Model::Closed(c) => RigidJet::n_params(c),
        Model::Chain(c) => Dynamics::n_params(c),
    };
    let stroke = FourierStroke::new(n, harmonics, period, vec1(&theta))?;
    let (boxed, chained);
    let jet: &dyn RigidJet = match &m {
        Model::Full(s) if local => {
            boxed = py.detach(|| on_pool(|| Local::for_stroke(s, &stroke)))?;
            &boxed
        }
        Model::Chain(c) if local => {
            chained = py.detach(|| on_pool(|| ChainLocal::for_stroke(c, &stroke)))?;
            &chained
        }
        Model::Full(s) => s,
        Model::Closed(c) => c,
        Model::Chain(c) => c,
    };
    let p0 = [impulse.0, impulse.1, impulse.2];
    crate::api::error::require_finite("impulse", &p0)?;
    let opts = options("dop853", rtol, atol, max_steps, None, false, false)?;
    let np = stroke.n_coefficients();
    let y0 = initial_state(p0, np);
    let dim = y0.len();
    let t_out = [period];
    let sys = Sensitivity {
        model: jet,
        stroke: &stroke,
    };
    let _job = Job::new(py, None, period)?;
    let result = py.detach(|| {
        crate::api::run::on_pool(|| integrate::integrate(&sys, 0.0, &y0, &t_out, &opts))
    });
    match result {
        Ok(sol) => output(py, sol, dim),
        Err(f) => Err(failure_to_py(py, *f, dim, None)),
    }
}

type Invariants<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<f64>>);

/// Spatial impulse `R(theta)(p1, p2)` (k, 2) and angular impulse `p3 + d x R(theta)(p1, p2)`
/// (k,) of states (k, 6 + n), by [`crate::api::dynamics::invariants`].
#[pyfunction]
pub fn invariants<'py>(
    py: Python<'py>,
    states: PyReadonlyArray2<'py, f64>,
) -> PyResult<Invariants<'py>> {
    let (q, k, w) = rows2(&states);
    if w < 6 {
        return Err(Error::Input(format!("states must have at least 6 columns, got {w}")).into());
    }
    let (mut lin, mut ang) = (Vec::with_capacity(2 * k), Vec::with_capacity(k));
    for row in q.chunks_exact(w) {
        let [px, py_, l] = crate::api::dynamics::invariants(row);
        lin.extend([px, py_]);
        ang.push(l);
    }
    let lin = Array2::from_shape_vec((k, 2), lin)
        .map_err(|_| Error::Solver("internal: invariants do not fit (k, 2)".into()))?;
    Ok((lin.into_pyarray(py), PyArray1::from_vec(py, ang)))
}
