//! The explicit Runge–Kutta stepping routine shared by every tableau.

use super::dense::{self, DenseOutput};
use super::tableau::Tableau;
use super::{Failure, Method, Monitor, Options, Solution, StepHook, System};
use crate::error::{Error, Result};

/// Step-size safety factor.
const SAFETY: f64 = 0.9;
/// Smallest step-size reduction after a rejection.
const MIN_FACTOR: f64 = 0.2;
/// Largest step-size growth after an acceptance.
const MAX_FACTOR: f64 = 10.0;
/// Default number of fixed steps over the whole interval when no step is given.
const FIXED_DEFAULT_STEPS: f64 = 1000.0;

/// Work arrays for one integration.
struct Work {
    k: Vec<Vec<f64>>,
    y_stage: Vec<f64>,
    y_new: Vec<f64>,
}

/// Runs the integration (see [`super::integrate`]).
pub fn run(
    sys: &dyn System,
    t0: f64,
    y0: &[f64],
    t_out: &[f64],
    opts: &Options,
    monitor: Option<Monitor<'_>>,
    hook: Option<StepHook<'_>>,
) -> std::result::Result<Solution, Box<Failure>> {
    let tab = opts.method.tableau();
    let n = sys.dim();
    let stages = tab.b.len();
    let deg = dense::degree(tab);
    let keep_dense = opts.dense || hook.is_some();
    let mut coeffs = vec![0.0; if keep_dense { (deg + 1) * n } else { 0 }];
    let mut w = Work {
        k: vec![vec![0.0; n]; stages + 1 + tab.c_extra.len()],
        y_stage: vec![0.0; n],
        y_new: vec![0.0; n],
    };
    let mut sol = Solution::default();
    if keep_dense {
        sol.dense = Some(DenseOutput {
            degree: deg,
            t: vec![t0],
            c: Vec::new(),
        });
    }
    let mut t = t0;
    let mut y = y0.to_vec();
    let fail = |error: Error, t: f64, y: &[f64], sol: Solution| {
        Box::new(Failure {
            error,
            t_reached: t,
            y_reached: y.to_vec(),
            partial: sol,
        })
    };
    // the whole output up front, fallibly: a machine short of memory gives an error, not an abort
    let rows = t_out.len();
    if sol.t.try_reserve_exact(rows).is_err()
        || !rows
            .checked_mul(n)
            .is_some_and(|len| sol.y.try_reserve_exact(len).is_ok())
    {
        let e = Error::Input(format!(
            "cannot allocate the output of {rows} times x {n} states (the machine is short of memory)"
        ));
        return Err(fail(e, t, &y, Solution::default()));
    }
    let mut f = vec![0.0; n];
    if let Err(e) = sys.rhs(t, &y, &mut f) {
        return Err(fail(at_time(e, t), t, &y, sol));
    }
    sol.evaluations += 1;
    let mut next = 0;
    while next < t_out.len() && t_out[next] <= t {
        push(&mut sol, t_out[next], &y);
        next += 1;
    }
    let t_end = match t_out.last() {
        Some(&te) if te > t0 => te,
        _ => return Ok(sol),
    };
    let adaptive = opts.method != Method::Rk4 && !opts.fixed_step;
    let mut h = match (opts.step, adaptive) {
        (Some(h), _) => h,
        (None, false) => (t_end - t0) / FIXED_DEFAULT_STEPS,
        // Hairer's estimate is only a guess: where the state is rounding noise just above its
        // threshold (a stroke whose s(0) is 1e-17, not 0) it can fall below the smallest step
        // the controller accepts; the controller shrinks a step that is too large anyway
        (None, true) => initial_step(sys, t, &y, &f, tab, opts, &mut w)
            .unwrap_or(1e-6)
            .max(1e-10 * (t_end - t0))
            .max(1e3 * f64::EPSILON * t.abs().max(1.0)),
    };
    let mut just_rejected = false;
    let mut attempts = 0usize;
    // why the right-hand side failed in the latest rejected trial step, if it did
    let mut rhs_failure: Option<Error> = None;
    while t < t_end {
        attempts += 1;
        if let Err(e) = crate::cancel::check() {
            return Err(fail(e, t, &y, sol));
        }
        if attempts > opts.max_steps {
            let e = Error::Integration(format!(
                "max_steps={} exceeded at t={t}; raise max_steps or loosen rtol",
                opts.max_steps
            ));
            return Err(fail(e, t, &y, sol));
        }
        // land on the next output time unless dense output will fill it
        let dense_ok = adaptive && !tab.p.is_empty();
        let target = if dense_ok { t_end } else { t_out[next] };
        let mut step = h.min(target - t);
        if !adaptive {
            // equal RK4 steps between output times
            let span = t_out[next] - t;
            let count = (span / h - 1e-9).ceil().max(1.0);
            step = span / count;
        }
        let h_min = 10.0 * f64::EPSILON * t.abs().max(1.0);
        if step < h_min {
            let e = match rhs_failure.take() {
                Some(cause) => Error::Integration(format!(
                    "step size underflow at t={t} (h={step:.3e}); the last trial step failed: {cause}"
                )),
                None => Error::Integration(format!(
                    "step size underflow at t={t} (h={step:.3e}): the right-hand side is \
                     (nearly) singular there"
                )),
            };
            return Err(fail(e, t, &y, sol));
        }
        sol.evaluations += stages;
        if let Err(e) = trial_step(sys, tab, t, &y, &f, step, &mut w) {
            {
                // a stage left the domain of the right-hand side: retry with a smaller step, unless
                // the exterior solver failed at an admissible shape on the stroke's path (a
                // smaller step only comes closer to the shape it cannot resolve)
                if step <= 4.0 * h_min || !adaptive || e.is_fatal() {
                    return Err(fail(at_time(e, t), t, &y, sol));
                }
                sol.rejected += 1;
                h = step * 0.25;
                just_rejected = true;
                rhs_failure = Some(e);
                continue;
            }
        }
        let err = if adaptive {
            error_norm(tab, step, &y, &w, opts)
        } else {
            0.0
        };
        if err <= 1.0 {
            rhs_failure = None;
            let t_new = if step == target - t { target } else { t + step };
            // outputs inside the step from the dense output, or the step end
            while next < t_out.len() && t_out[next] <= t_new {
                if !dense_ok || t_out[next] == t_new {
                    push(&mut sol, t_out[next], &w.y_new);
                } else {
                    let x = (t_out[next] - t) / step;
                    dense(tab, &y, step, x, &w.k, &mut w.y_stage);
                    push(&mut sol, t_out[next], &w.y_stage);
                }
                next += 1;
            }
            let mut stop = false;
            if keep_dense {
                if let Err(e) = dense::step_coefficients(
                    sys,
                    tab,
                    t,
                    step,
                    &y,
                    &w.y_new,
                    &mut w.k,
                    &mut w.y_stage,
                    &mut coeffs,
                    &mut sol.evaluations,
                ) {
                    return Err(fail(at_time(e, t), t, &y, sol));
                }
                if let Some(d) = sol.dense.as_mut() {
                    if d.c.try_reserve(coeffs.len()).is_err() || d.t.try_reserve(1).is_err() {
                        let e = Error::Memory(format!(
                            "the dense output of {} steps x {} coefficients does not fit in \
                             memory; simulate with dense_output=False",
                            d.t.len(),
                            coeffs.len()
                        ));
                        return Err(fail(e, t, &y, sol));
                    }
                    d.c.extend_from_slice(&coeffs);
                    d.t.push(t_new);
                }
                if let Some(hk) = hook {
                    match hk(t, t_new, &coeffs) {
                        Ok(s) => stop = s,
                        Err(e) => return Err(fail(e, t, &y, sol)),
                    }
                }
            }
            t = t_new;
            std::mem::swap(&mut y, &mut w.y_new);
            f.copy_from_slice(&w.k[stages]);
            sol.steps += 1;
            if let Some(m) = monitor {
                if let Err(e) = m(t) {
                    return Err(fail(e, t, &y, sol));
                }
            }
            if adaptive {
                let mut factor = if err == 0.0 {
                    MAX_FACTOR
                } else {
                    (SAFETY * err.powf(-1.0 / (tab.error_order as f64 + 1.0))).min(MAX_FACTOR)
                };
                if just_rejected {
                    factor = factor.min(1.0);
                }
                h = step * factor;
            }
            just_rejected = false;
            if stop {
                sol.stopped = true;
                return Ok(sol);
            }
        } else {
            sol.rejected += 1;
            let factor = (SAFETY * err.powf(-1.0 / (tab.error_order as f64 + 1.0))).max(MIN_FACTOR);
            h = step * factor;
            just_rejected = true;
        }
    }
    Ok(sol)
}

fn at_time(e: Error, t: f64) -> Error {
    match e {
        e @ (Error::Integration(_) | Error::Memory(_) | Error::Cancelled | Error::Callback(_)) => e,
        other => Error::Integration(format!("at t={t}: {other}")),
    }
}

fn push(sol: &mut Solution, t: f64, y: &[f64]) {
    sol.t.push(t);
    sol.y.extend_from_slice(y);
}

/// One trial step: stages `k[0..s]` (with `k[0] = f`), `y_new`, and the FSAL stage `k[s]`.
fn trial_step(
    sys: &dyn System,
    tab: &Tableau,
    t: f64,
    y: &[f64],
    f: &[f64],
    h: f64,
    w: &mut Work,
) -> Result<()> {
    let n = y.len();
    let stages = tab.b.len();
    w.k[0].copy_from_slice(f);
    for i in 1..stages {
        for d in 0..n {
            let mut acc = 0.0;
            for (j, a) in tab.a[i].iter().enumerate() {
                acc += a * w.k[j][d];
            }
            w.y_stage[d] = y[d] + h * acc;
        }
        sys.rhs(t + tab.c[i] * h, &w.y_stage, &mut w.k[i])?;
        check_finite(&w.k[i], t)?;
    }
    for d in 0..n {
        let mut acc = 0.0;
        for (j, b) in tab.b.iter().enumerate() {
            acc += b * w.k[j][d];
        }
        w.y_new[d] = y[d] + h * acc;
    }
    sys.rhs(t + h, &w.y_new, &mut w.k[stages])?;
    check_finite(&w.k[stages], t)
}

fn check_finite(v: &[f64], t: f64) -> Result<()> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(Error::Integration(format!(
            "the right-hand side is not finite near t={t}"
        )))
    }
}

/// RMS error norm of the step (Hairer's combined estimator for DOP853).
fn error_norm(tab: &Tableau, h: f64, y: &[f64], w: &Work, opts: &Options) -> f64 {
    let n = y.len();
    let mut e5 = 0.0;
    let mut e3 = 0.0;
    for d in 0..n {
        let scale = opts.atol + opts.rtol * y[d].abs().max(w.y_new[d].abs());
        let mut a = 0.0;
        for (j, e) in tab.e.iter().enumerate() {
            a += e * w.k[j][d];
        }
        e5 += (a / scale).powi(2);
        if !tab.e3.is_empty() {
            let mut b = 0.0;
            for (j, e) in tab.e3.iter().enumerate() {
                b += e * w.k[j][d];
            }
            e3 += (b / scale).powi(2);
        }
    }
    if tab.e3.is_empty() {
        h.abs() * (e5 / n as f64).sqrt()
    } else if e5 == 0.0 && e3 == 0.0 {
        0.0
    } else {
        h.abs() * e5 / ((e5 + 0.01 * e3) * n as f64).sqrt()
    }
}

/// Dense output `y(t + x h)` of Dormand–Prince.
fn dense(tab: &Tableau, y: &[f64], h: f64, x: f64, k: &[Vec<f64>], out: &mut [f64]) {
    let q: Vec<f64> = tab
        .p
        .iter()
        .map(|row| {
            let mut acc = 0.0;
            let mut xp = x;
            for c in row.iter() {
                acc += c * xp;
                xp *= x;
            }
            acc
        })
        .collect();
    for d in 0..y.len() {
        let mut acc = 0.0;
        for (j, qj) in q.iter().enumerate() {
            acc += qj * k[j][d];
        }
        out[d] = y[d] + h * acc;
    }
}

/// Hairer's starting step (as in SciPy's `select_initial_step`).
fn initial_step(
    sys: &dyn System,
    t: f64,
    y: &[f64],
    f: &[f64],
    tab: &Tableau,
    opts: &Options,
    w: &mut Work,
) -> Option<f64> {
    let n = y.len() as f64;
    let scale: Vec<f64> = y.iter().map(|v| opts.atol + opts.rtol * v.abs()).collect();
    let rms = |v: &[f64]| {
        (v.iter()
            .zip(&scale)
            .map(|(a, s)| (a / s).powi(2))
            .sum::<f64>()
            / n)
            .sqrt()
    };
    let (d0, d1) = (rms(y), rms(f));
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    for (d, v) in w.y_stage.iter_mut().enumerate() {
        *v = y[d] + h0 * f[d];
    }
    let mut f1 = vec![0.0; y.len()];
    sys.rhs(t + h0, &w.y_stage, &mut f1).ok()?;
    let diff: Vec<f64> = f1.iter().zip(f).map(|(a, b)| a - b).collect();
    let d2 = rms(&diff) / h0;
    let order = tab.error_order as f64 + 1.0;
    let h1 = if d1 <= 1e-15 && d2 <= 1e-15 {
        (1e-6f64).max(h0 * 1e-3)
    } else {
        (0.01 / d1.max(d2)).powf(1.0 / order)
    };
    Some((100.0 * h0).min(h1))
}
