//! Dense output: on every accepted step `[t, t + h]` the method's continuous extension, stored
//! as a polynomial in `x = (t' - t) / h in [0, 1]`,
//!
//! `y(t + x h) = sum_m c_m x^m`, `c_0 = y(t)`,
//!
//! so that one evaluator (Horner's rule, here and in Python) serves every method:
//!
//! - Dormand–Prince 5(4): its quartic extension (\[DP\]; `p` of the tableau), order 4, no extra
//!   evaluation;
//! - DOP853: Hairer's `contd8` (\[HNW\] II.6), order 7, three extra right-hand side evaluations
//!   per step (`c_extra`, `a_extra`, `d`);
//! - RK4: the cubic Hermite interpolant of `y` and `y'` at the step's ends — error `O(h^4)` per
//!   step, the order of RK4's own global error, with no extra evaluation.

use super::tableau::Tableau;
use super::System;
use crate::error::Result;

/// The continuous extension of a whole run: one polynomial per accepted step.
#[derive(Clone, Debug, Default)]
pub struct DenseOutput {
    /// Polynomial degree (4, 7 or 3); each step has `degree + 1` coefficient rows.
    pub degree: usize,
    /// Step boundaries: `t[i]` to `t[i + 1]` is step `i` (steps + 1 entries).
    pub t: Vec<f64>,
    /// Coefficients, `steps x (degree + 1) x dim`, row-major.
    pub c: Vec<f64>,
}

/// Degree of the dense polynomial of a tableau.
pub fn degree(tab: &Tableau) -> usize {
    if !tab.d.is_empty() {
        7
    } else if !tab.p.is_empty() {
        tab.p[0].len()
    } else {
        3
    }
}

/// Coefficients `c_0..c_degree` (each `dim` long, in `out`) of the accepted step from `(t, y)`
/// by `h` to `y_new`, from its stages `k` (`k[stages]` is `f(t + h, y_new)`; DOP853's extra
/// stages are computed into `k[stages + 1..]`, three evaluations, counted in `evaluations`).
#[allow(clippy::too_many_arguments)]
pub fn step_coefficients(
    sys: &dyn System,
    tab: &Tableau,
    t: f64,
    h: f64,
    y: &[f64],
    y_new: &[f64],
    k: &mut [Vec<f64>],
    stage: &mut [f64],
    out: &mut [f64],
    evaluations: &mut usize,
) -> Result<()> {
    let n = y.len();
    let stages = tab.b.len();
    let deg = degree(tab);
    out[..n].copy_from_slice(y);
    if !tab.d.is_empty() {
        // the three extra stages of contd8
        for (r, (&c, a)) in tab.c_extra.iter().zip(tab.a_extra).enumerate() {
            for d in 0..n {
                let mut acc = 0.0;
                for (j, aj) in a.iter().enumerate() {
                    acc += aj * k[j][d];
                }
                stage[d] = y[d] + h * acc;
            }
            sys.rhs(t + c * h, stage, &mut k[stages + 1 + r])?;
            *evaluations += 1;
        }
        // Hairer's nested form y + x(F0 + (1-x)(F1 + x(F2 + (1-x)(F3 + x(F4 + (1-x)(F5 + x F6))))))
        // expanded into powers of x, per component
        for d in 0..n {
            let delta = y_new[d] - y[d];
            let mut f = [0.0; 7];
            f[0] = delta;
            f[1] = h * k[0][d] - delta;
            f[2] = 2.0 * delta - h * (k[stages][d] + k[0][d]);
            for (r, row) in tab.d.iter().enumerate() {
                let mut acc = 0.0;
                for (j, dj) in row.iter().enumerate() {
                    acc += dj * k[j][d];
                }
                f[3 + r] = h * acc;
            }
            let mut poly = [0.0; 8];
            for (i, &fi) in f.iter().enumerate().rev() {
                poly[0] += fi;
                // F6, F4, F2, F0 are multiplied by x; F5, F3, F1 by (1 - x)
                if (6 - i) % 2 == 0 {
                    shift(&mut poly);
                } else {
                    let before = poly;
                    shift(&mut poly);
                    for m in 0..8 {
                        poly[m] = before[m] - poly[m];
                    }
                }
            }
            for m in 1..=deg {
                out[m * n + d] = poly[m];
            }
            // the constant term of the product is zero: y itself is c_0
        }
    } else if !tab.p.is_empty() {
        for m in 1..=deg {
            for d in 0..n {
                let mut acc = 0.0;
                for (j, row) in tab.p.iter().enumerate() {
                    acc += row[m - 1] * k[j][d];
                }
                out[m * n + d] = h * acc;
            }
        }
    } else {
        // cubic Hermite of (y, f) at both ends
        for d in 0..n {
            let delta = y_new[d] - y[d];
            let (f0, f1) = (h * k[0][d], h * k[stages][d]);
            out[n + d] = f0;
            out[2 * n + d] = 3.0 * delta - 2.0 * f0 - f1;
            out[3 * n + d] = -2.0 * delta + f0 + f1;
        }
    }
    Ok(())
}

/// Multiplies a polynomial (coefficients by power) by `x`.
fn shift(p: &mut [f64; 8]) {
    for m in (1..8).rev() {
        p[m] = p[m - 1];
    }
    p[0] = 0.0;
}

/// `sum_m c_m x^m` at `x` for one step's coefficients (`(degree + 1) x dim`), into `out`.
pub fn eval(c: &[f64], degree: usize, x: f64, out: &mut [f64]) {
    let n = out.len();
    out.copy_from_slice(&c[degree * n..(degree + 1) * n]);
    for m in (0..degree).rev() {
        for d in 0..n {
            out[d] = out[d] * x + c[m * n + d];
        }
    }
}
