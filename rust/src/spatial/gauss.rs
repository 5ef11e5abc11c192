//! The 4-stage Gauss–Legendre Runge–Kutta method (order 8) with step-doubling error control
//! \[HNW, II.7\], \[HLW, IV.2\].
//!
//! A Gauss method keeps every quadratic invariant of the flow exactly (up to the stage solve and
//! rounding), whatever the step: for Kirchhoff's equations the energy, `|P|^2`, `P . Pi` and
//! `|q|^2`. The stages are solved by fixed-point iteration to rounding; a step whose iteration
//! does not contract is retried at half the size. Each accepted step is two half steps, checked
//! against one full step: `err = |y_2 - y_1| / (2^8 - 1)`, held to `atol + rtol |y|` per
//! component. The two half steps are kept, without extrapolation (which would lose the
//! invariants).

use crate::cancel;
use crate::error::{Error, Result};

const S: usize = 4;

/// The tableau `(A, b, c)` of the 4-stage Gauss method: `c` the Gauss–Legendre nodes on
/// `[0, 1]`, `A` from the collocation conditions `sum_j a_ij c_j^(k-1) = c_i^k / k`.
fn tableau() -> ([[f64; S]; S], [f64; S], [f64; S]) {
    let r = (6.0_f64 / 5.0).sqrt();
    let lo = ((3.0 - 2.0 * r) / 7.0).sqrt();
    let hi = ((3.0 + 2.0 * r) / 7.0).sqrt();
    let c = [
        0.5 - 0.5 * hi,
        0.5 - 0.5 * lo,
        0.5 + 0.5 * lo,
        0.5 + 0.5 * hi,
    ];
    // A = C V^-1 with V_jk = c_j^(k-1), C_ik = c_i^k / k: solve V^T a_i = (c_i^k / k)_k
    let mut a = [[0.0; S]; S];
    let mut b = [0.0; S];
    let solve = |rhs: [f64; S]| -> [f64; S] {
        // Lagrange basis on the nodes: a_ij = int_0^{c_i} l_j, with l_j's monomial coefficients
        let mut out = [0.0; S];
        for j in 0..S {
            // coefficients of l_j(t) = prod_{m != j} (t - c_m) / (c_j - c_m)
            let mut poly = [0.0; S];
            poly[0] = 1.0;
            let mut deg = 0;
            let mut den = 1.0;
            for m in 0..S {
                if m == j {
                    continue;
                }
                den *= c[j] - c[m];
                for k in (0..=deg).rev() {
                    poly[k + 1] += poly[k];
                    poly[k] *= -c[m];
                }
                deg += 1;
            }
            out[j] = (0..S).map(|k| poly[k] * rhs[k]).sum::<f64>() / den;
        }
        out
    };
    for i in 0..S {
        a[i] = solve(std::array::from_fn(|k| {
            c[i].powi(k as i32 + 1) / (k as f64 + 1.0)
        }));
    }
    let bb = solve(std::array::from_fn(|k| 1.0 / (k as f64 + 1.0)));
    b.copy_from_slice(&bb);
    (a, b, c)
}

/// Options of [`integrate`].
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// Relative tolerance of the local error.
    pub rtol: f64,
    /// Absolute tolerance of the local error.
    pub atol: f64,
    /// Most accepted steps.
    pub max_steps: usize,
}

/// What [`integrate`] did.
#[derive(Clone, Debug, Default)]
pub struct Report {
    /// Accepted steps (each two half steps).
    pub steps: usize,
    /// Rejected attempts.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub rhs: usize,
}

/// The right-hand side `dy = f(t, y)`.
pub trait Rate {
    /// Writes `f(t, y)` into `dy`.
    fn rate(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<()>;
}

impl<F: FnMut(f64, &[f64], &mut [f64]) -> Result<()>> Rate for F {
    fn rate(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<()> {
        self(t, y, dy)
    }
}

struct Stepper {
    a: [[f64; S]; S],
    b: [f64; S],
    c: [f64; S],
    k: Vec<Vec<f64>>,
    z: Vec<f64>,
    f: Vec<f64>,
    rhs: usize,
}

/// The most fixed-point sweeps of the stage equations in one step.
const MAX_SWEEPS: usize = 100;

impl Stepper {
    /// One Gauss step of size `h` from `(t, y)` into `out`; `Ok(false)` if the stage iteration
    /// did not contract.
    fn step<R: Rate>(
        &mut self,
        sys: &mut R,
        t: f64,
        y: &[f64],
        h: f64,
        out: &mut [f64],
    ) -> Result<bool> {
        let n = y.len();
        sys.rate(t, y, &mut self.f)?;
        self.rhs += 1;
        for ki in self.k.iter_mut() {
            ki.copy_from_slice(&self.f);
        }
        let scale = y.iter().map(|v| v.abs()).fold(1e-300_f64, f64::max);
        let mut last = f64::INFINITY;
        let (mut calm, mut worst) = (0, f64::INFINITY);
        for _ in 0..MAX_SWEEPS {
            // `change`: the largest update; `worst`: the largest relative to its own component
            // (`|y_m| + |h k_m|`), so a small component converges to its own digits.
            let (mut change, mut rel) = (0.0_f64, 0.0_f64);
            for i in 0..S {
                for m in 0..n {
                    self.z[m] = y[m] + h * (0..S).map(|j| self.a[i][j] * self.k[j][m]).sum::<f64>();
                }
                sys.rate(t + self.c[i] * h, &self.z, &mut self.f)?;
                self.rhs += 1;
                for m in 0..n {
                    let d = (h * (self.f[m] - self.k[i][m])).abs();
                    change = change.max(d);
                    rel = rel.max(d / (y[m].abs() + (h * self.f[m]).abs() + 1e-300));
                }
                self.k[i].copy_from_slice(&self.f);
            }
            if !change.is_finite() {
                return Ok(false);
            }
            worst = rel;
            if rel <= 4.0 * f64::EPSILON {
                calm += 1;
                if calm == 2 {
                    break;
                }
            } else if change > 0.9 * last && change > 1e3 * f64::EPSILON * scale {
                return Ok(false);
            }
            last = change;
        }
        // Out of sweeps: accept a stage iteration stalled at rounding, reject (and so halve the
        // step) one still moving.
        if calm < 2 && worst > 64.0 * f64::EPSILON {
            return Ok(false);
        }
        for m in 0..n {
            out[m] = y[m] + h * (0..S).map(|i| self.b[i] * self.k[i][m]).sum::<f64>();
        }
        Ok(out.iter().all(|v| v.is_finite()))
    }
}

/// Integrates `y' = f(t, y)` from `(t_out[0], y0)` and returns the states at every time of
/// `t_out` (increasing). `h0` is the first trial step.
pub fn integrate<R: Rate>(
    sys: &mut R,
    y0: &[f64],
    t_out: &[f64],
    h0: f64,
    opts: Options,
) -> Result<(Vec<Vec<f64>>, Report)> {
    if !(opts.rtol.is_finite() && (1e-16..1.0).contains(&opts.rtol)) {
        return Err(Error::Input(format!(
            "rtol={} must be in [1e-16, 1)",
            opts.rtol
        )));
    }
    if !(opts.atol.is_finite() && opts.atol >= 0.0) {
        return Err(Error::Input(format!(
            "atol={} must be finite and >= 0",
            opts.atol
        )));
    }
    if let Some(i) = t_out.windows(2).position(|w| !(w[1] >= w[0])) {
        return Err(Error::Input(format!(
            "the output times must be finite and increasing; t[{}] = {} after {}",
            i + 1,
            t_out[i + 1],
            t_out[i]
        )));
    }
    let n = y0.len();
    let (a, b, c) = tableau();
    let mut st = Stepper {
        a,
        b,
        c,
        k: vec![vec![0.0; n]; S],
        z: vec![0.0; n],
        f: vec![0.0; n],
        rhs: 0,
    };
    let mut report = Report::default();
    let mut out = Vec::with_capacity(t_out.len());
    let Some(&t0) = t_out.first() else {
        return Ok((out, report));
    };
    let mut t = t0;
    let mut y = y0.to_vec();
    out.push(y.clone());
    let (mut full, mut half, mut two) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut h = h0;
    for &target in &t_out[1..] {
        while t < target {
            cancel::check()?;
            if report.steps >= opts.max_steps {
                return Err(Error::Integration(format!(
                    "the Gauss integrator took max_steps={} steps and reached t = {t}",
                    opts.max_steps
                )));
            }
            let last = t + h >= target;
            let hh = if last { target - t } else { h };
            let ok = st.step(sys, t, &y, hh, &mut full)?
                && st.step(sys, t, &y, 0.5 * hh, &mut half)?
                && st.step(sys, t + 0.5 * hh, &half.clone(), 0.5 * hh, &mut two)?;
            let err = if ok {
                (0..n)
                    .map(|m| {
                        (two[m] - full[m]).abs()
                            / 255.0
                            / (opts.atol + opts.rtol * y[m].abs().max(two[m].abs()))
                    })
                    .fold(0.0_f64, f64::max)
            } else {
                f64::INFINITY
            };
            if err <= 1.0 {
                t = if last { target } else { t + hh };
                y.copy_from_slice(&two);
                report.steps += 1;
                let grow = if err > 0.0 {
                    0.9 * err.powf(-1.0 / 9.0)
                } else {
                    2.0
                };
                if !last {
                    h = hh * grow.clamp(0.2, 2.0);
                }
            } else {
                report.rejected += 1;
                h = hh
                    * if err.is_finite() {
                        (0.9 * err.powf(-1.0 / 9.0)).clamp(0.1, 0.9)
                    } else {
                        0.5
                    };
                if h < 1e-14 * t.abs().max(1.0) {
                    return Err(Error::Integration(format!(
                        "the Gauss integrator's step fell to {h:e} at t = {t}"
                    )));
                }
            }
        }
        out.push(y.clone());
    }
    report.rhs = st.rhs;
    Ok((out, report))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tableau_is_gauss() {
        let (a, b, c) = tableau();
        // order conditions up to b . c^7 = 1/8 and the symplecticity b_i a_ij + b_j a_ji = b_i b_j
        for k in 0..8 {
            let s: f64 = (0..S).map(|i| b[i] * c[i].powi(k)).sum();
            assert!((s - 1.0 / (k as f64 + 1.0)).abs() < 1e-15, "{k}");
        }
        for i in 0..S {
            for j in 0..S {
                let r = b[i] * a[i][j] + b[j] * a[j][i] - b[i] * b[j];
                assert!(r.abs() < 1e-15, "{i} {j} {r:e}");
            }
        }
    }

    #[test]
    fn a_harmonic_oscillator_keeps_its_energy_and_phase() {
        let mut f = |_t: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[1];
            dy[1] = -y[0];
            Ok(())
        };
        let t: Vec<f64> = (0..=10).map(|k| k as f64 * 10.0).collect();
        let opts = Options {
            rtol: 1e-12,
            atol: 1e-14,
            max_steps: 100_000,
        };
        let (ys, _) = integrate(&mut f, &[1.0, 0.0], &t, 0.1, opts).unwrap();
        for (tk, y) in t.iter().zip(&ys) {
            assert!((y[0] - tk.cos()).abs() < 1e-10, "{tk}");
            let e = y[0] * y[0] + y[1] * y[1] - 1.0;
            assert!(e.abs() < 1e-13, "{tk}: {e:e}");
        }
    }
}
