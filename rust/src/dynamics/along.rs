//! The full swimmer driven by a Fourier stroke, its rigid rows tabulated along the stroke.
//!
//! Along a stroke `s(t)` of period `T` the rigid rows `[M_r | N](s(t))` (eq. (3.40), Ham1) are
//! a periodic analytic function of `t`. They are sampled by error-controlled exterior solves at
//! `m` equispaced times (in parallel) and replaced by their trigonometric interpolant
//! ([`crate::quadrature::periodic`]), `m` doubled from [`first_samples`] to [`MAX_SAMPLES`] until the
//! estimate (the top quarter of the spectrum, relative to the rows' largest entry) is below
//! `solver_tol / 10`. The samples are solved to `solver_tol / 8` ([`SAMPLE_TOL`]): between
//! samples the interpolant can amplify their errors by its Lebesgue constant
//! ([`crate::quadrature::periodic::lebesgue`], under 4.6 at 256 samples), so the reported
//! estimate is the interpolant's plus that constant times the samples', and must be below
//! `solver_tol`. The integrator's right-hand side then costs an interpolant evaluation
//! and a 3 x 3 Cholesky instead of an exterior solve: it pays once `m` is below the
//! right-hand sides of the run (about 200 per period at rtol 1e-10).
//!
//! The interpolant is read at the stroke's time `t`, not at the integrated shape `q[6..]`:
//! the two differ by the integrator's own error in `s`, which moves `A` by that error times
//! `dA/ds`, below the integration tolerance. Where no interpolant meets the estimate, or a
//! sample is refused (an inadmissible shape on the stroke, a solve that cannot meet
//! `solver_tol`), the run solves per right-hand side as before and raises there if it must.

use super::Dynamics;
use crate::error::Result;
use crate::fluid::resolution::SolverInfo;
use crate::gait::{Gait, Stroke};
use crate::mass::Rigid;
use crate::model::Swimmer;
use crate::quadrature::periodic::{self, adaptive, largest, lebesgue, Periodic};
use nalgebra::Vector3;

/// The most samples per period (beyond it the solve per right-hand side is cheaper).
pub const MAX_SAMPLES: usize = 256;

/// The samples are solved to `solver_tol / SAMPLE_TOL`.
pub const SAMPLE_TOL: f64 = 8.0;

/// The swimmer with `solver_tol / SAMPLE_TOL` (no tighter than the solvers allow).
pub fn tighter(sw: &Swimmer) -> Swimmer {
    let mut tight = sw.clone();
    tight.tol = (sw.tol / SAMPLE_TOL).max(crate::limits::MIN_SOLVER_TOL);
    tight
}

/// A model whose rigid rows `[M_r | N]` can be tabulated along a stroke: the full swimmer and
/// an articulated chain.
pub trait Rows: Dynamics {
    /// Its `solver_tol`.
    fn tol(&self) -> f64;
    /// The rigid rows (`3 (3 + n)`, row-major) at `s`, solved to `solver_tol / SAMPLE_TOL`,
    /// and the solve's estimate.
    fn tight_rows(&self, s: &[f64], out: &mut [f64]) -> Result<f64>;
}

impl Rows for Swimmer {
    fn tol(&self) -> f64 {
        self.tol
    }
    fn tight_rows(&self, s: &[f64], out: &mut [f64]) -> Result<f64> {
        let tight = tighter(self);
        let d = 3 + self.n_params();
        let mut full = vec![0.0; d * d];
        let info = crate::mass::rigid_form_into(&tight, s, &mut full)?;
        out.copy_from_slice(&full[..3 * d]);
        Ok(info.estimate)
    }
}

impl Rows for crate::mass::chain::ChainModel {
    fn tol(&self) -> f64 {
        self.tol
    }
    fn tight_rows(&self, s: &[f64], out: &mut [f64]) -> Result<f64> {
        let tight = self.with_tol((self.tol / SAMPLE_TOL).max(crate::limits::MIN_SOLVER_TOL))?;
        let (full, info) = tight.mass_form(s)?;
        out.copy_from_slice(&full[..out.len()]);
        Ok(info.estimate)
    }
}

/// The rigid rows of a swimmer along one periodic stroke.
#[derive(Clone, Debug)]
pub struct RowsAlong {
    /// The interpolant of the `3 (3 + n)` rigid rows (row-major).
    pub model: Periodic,
    /// Shape parameters.
    pub n: usize,
    /// The estimated relative error: the interpolant's plus the Lebesgue constant times the
    /// samples' solves'.
    pub estimate: f64,
    /// The swimmer's `solver_tol`.
    pub tol: f64,
}

impl RowsAlong {
    /// The rows of a swimmer along `stroke` (period `period`) from `m0` samples up, or `None`
    /// when [`MAX_SAMPLES`] samples do not meet the estimate (module docs).
    pub fn fit(sw: &dyn Rows, stroke: &dyn Stroke, period: f64, m0: usize) -> Result<Option<Self>> {
        // the samples are solved to SAMPLE_TOL solver_tol: interpolation amplifies their errors
        // by at most the Lebesgue constant (under 4.6 for 256 samples) between them
        let n = sw.n_params();
        let d = 3 + n;
        let width = 3 * d;
        let solves = std::cell::Cell::new(0.0f64);
        let sample = |times: &[f64]| -> Result<Vec<f64>> {
            let mut shapes = vec![0.0; times.len() * n];
            let mut rate = vec![0.0; n];
            for (t, s) in times.iter().zip(shapes.chunks_exact_mut(n.max(1))) {
                stroke.eval(*t, s, &mut rate)?;
            }
            // each sample's rows, then its solve's estimate in the last slot
            let mut rows = vec![0.0; times.len() * (width + 1)];
            crate::batch::map_rows(&shapes, n, width + 1, 0, &mut rows, |s, out| {
                out[width] = sw.tight_rows(s, &mut out[..width])?;
                Ok(())
            })?;
            let mut values = Vec::with_capacity(times.len() * width);
            for r in rows.chunks_exact(width + 1) {
                values.extend_from_slice(&r[..width]);
                solves.set(solves.get().max(r[width]));
            }
            Ok(values)
        };
        let accept = |model: &Periodic, samples: &[f64]| {
            let e = model.estimate(0..width, largest(samples, width, 0..width));
            // the samples' own errors, amplified between them, count against solver_tol
            let total = e + lebesgue(model.m) * solves.get();
            (e <= 0.1 * sw.tol() && total <= sw.tol()).then_some(total)
        };
        let fit = adaptive(period, width, m0, MAX_SAMPLES, sample, accept)?;
        Ok(fit.map(|(model, estimate)| RowsAlong {
            model,
            n,
            estimate,
            tol: sw.tol(),
        }))
    }

    /// `M_r` and `N` at time `t`.
    pub fn rigid_at(&self, t: f64) -> Result<Rigid> {
        let mut rows = vec![0.0; self.model.width];
        self.model.eval(t, &mut rows);
        let info = SolverInfo {
            method: "along_stroke",
            n: self.model.m,
            estimate: self.estimate,
            tol: self.tol,
            strip: None,
            tried: vec![],
        };
        Rigid::new(&rows, self.n, info)
    }
}

/// The full swimmer whose rigid rows are read from a [`RowsAlong`] at the stroke's time.
pub struct Tabulated<'a> {
    /// The swimmer (for calls without a time).
    pub sw: &'a dyn Rows,
    /// Its rows along the stroke driving the motion.
    pub rows: RowsAlong,
}

impl Tabulated<'_> {
    /// Which path serves the run, its size and its estimate: `("along_stroke", m, estimate)`.
    pub fn path(&self) -> (&'static str, usize, f64) {
        ("along_stroke", self.rows.model.m, self.rows.estimate)
    }
}

impl Dynamics for Tabulated<'_> {
    fn n_params(&self) -> usize {
        self.sw.n_params()
    }

    fn velocity_parts(&self, q: &[f64], u: &[f64]) -> Result<(Vector3<f64>, Vector3<f64>)> {
        self.sw.velocity_parts(q, u)
    }

    fn velocity_parts_at(
        &self,
        t: f64,
        q: &[f64],
        u: &[f64],
    ) -> Result<(Vector3<f64>, Vector3<f64>)> {
        Ok(self.rows.rigid_at(t)?.velocity_parts(&q[3..6], u))
    }
}

/// The first number of samples for a stroke of `harmonics` harmonics
/// ([`periodic::first_samples`] from 16).
pub fn first_samples(harmonics: usize) -> usize {
    periodic::first_samples(harmonics, 16, MAX_SAMPLES)
}

/// The tabulated swimmer for a run of `sw` under `gait` to `t_end`, where it pays: a Fourier
/// gait (analytic, so the interpolant converges geometrically) and a run of at least half a
/// period. `None` where it does not apply or no interpolant meets the estimate; an error of a
/// sample other than a cancellation also gives `None` (the run meets it, or not, by itself).
pub fn tabulate<'a>(sw: &'a dyn Rows, gait: &Gait, t_end: f64) -> Result<Option<Tabulated<'a>>> {
    let Gait::Fourier { period, cos, .. } = gait else {
        return Ok(None);
    };
    if t_end < 0.5 * period {
        return Ok(None);
    }
    match RowsAlong::fit(
        sw,
        gait,
        *period,
        first_samples(cos.len() / sw.n_params().max(1)),
    ) {
        Ok(Some(rows)) => Ok(Some(Tabulated { sw, rows })),
        Ok(None) => Ok(None),
        Err(crate::error::Error::Cancelled) => Err(crate::error::Error::Cancelled),
        Err(_) => Ok(None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::{Radial, Shape};

    #[test]
    fn the_tabulated_rows_meet_solver_tol_between_their_samples() {
        let shape = Shape::Radial(Radial::mason_burdick(0.1).unwrap());
        let sw = crate::model::test_swimmer(shape, "auto", None);
        let period = 2.0;
        // two harmonics, amplitude 1.5: well inside the admissible set, not near its centre
        let g = Gait::fourier(
            period,
            vec![0.2, 0.0, -0.1],
            vec![1.0, 0.0, 0.3, 0.0, 0.2, 0.0],
            vec![0.0, 1.5, 0.0, 0.1, 0.0, 0.4],
        )
        .unwrap();
        let rows = RowsAlong::fit(&sw, &g, period, first_samples(2))
            .unwrap()
            .expect("a certified interpolant");
        assert!(rows.estimate <= sw.tol, "{}", rows.estimate);
        let (mut worst, mut s, mut u) = (0.0f64, vec![0.0; 3], vec![0.0; 3]);
        let mut full = vec![0.0; 36];
        for i in 0..9 {
            let t = period * (0.031 + 0.107 * i as f64);
            g.eval(t, &mut s, &mut u).unwrap();
            crate::mass::rigid_form_into(&sw, &s, &mut full).unwrap();
            let got = rows.rigid_at(t).unwrap();
            let scale = full[..18].iter().fold(0.0f64, |a, v| a.max(v.abs()));
            for r in 0..3 {
                for c in 0..3 {
                    worst = worst.max((got.mr[(r, c)] - full[r * 6 + c]).abs() / scale);
                }
                for c in 0..3 {
                    worst =
                        worst.max((got.coupling[r * 3 + c] - full[r * 6 + 3 + c]).abs() / scale);
                }
            }
        }
        assert!(worst < sw.tol, "{worst:.1e} with m {}", rows.model.m);
    }

    #[test]
    fn only_fourier_strokes_of_half_a_period_or_more_are_tabulated() {
        let shape = Shape::Radial(Radial::mason_burdick(0.1).unwrap());
        let sw = crate::model::test_swimmer(shape, "auto", None);
        let g = Gait::fourier(1.0, vec![0.0; 3], vec![1.0, 0.0, 0.0], vec![0.0, 1.0, 0.0]).unwrap();
        assert!(tabulate(&sw, &g, 0.4).unwrap().is_none());
        let tab = tabulate(&sw, &g, 0.5).unwrap().expect("tabulated");
        assert_eq!(tab.path().0, "along_stroke");
        let samples = Gait::samples(
            vec![0.0, 0.5, 1.0],
            vec![0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0],
            crate::gait::Interpolation::Periodic,
        )
        .unwrap();
        assert!(tabulate(&sw, &samples, 5.0).unwrap().is_none());
        // a stroke through an inadmissible shape is left to the solve (which raises there)
        let wild = Gait::fourier(1.0, vec![0.0; 3], vec![30.0, 0.0, 0.0], vec![0.0; 3]).unwrap();
        assert!(tabulate(&sw, &wild, 1.0).unwrap().is_none());
    }
}
