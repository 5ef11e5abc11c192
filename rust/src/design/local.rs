//! The rigid rows of a stroke's right-hand sides without an exterior solve per evaluation:
//! a certified Chebyshev box of shapes ([`crate::mass::local`]) reused by every stroke inside
//! it, else a trigonometric interpolant in time of the rows and their first shape derivatives
//! along the one stroke ([`along_stroke`]), else the solve.
//!
//! Along a stroke `s(t)` of period `T` the rows `[M_r | N](s(t))` and their shape derivatives
//! are periodic analytic functions of `t`: sampled by error-controlled solves at `m`
//! equispaced times (in parallel), `m` doubled from `max(32, 8 H)` to [`MAX_SAMPLES`] until the estimate
//! of [`crate::quadrature::periodic`] is below `solver_tol / 10` (values, relative to their
//! largest entry) and `solver_tol` (derivatives, relative to the larger of the two scales).
//! It pays when `m` is below the integrator's right-hand sides (hundreds at rtol 1e-10).

use super::{mat3, FourierStroke, Jet, RigidJet};
use crate::error::{Error, Result};
use crate::fluid::resolution::SolverInfo;
use crate::limits::MIN_SOLVER_TOL;
use crate::mass::chain::ChainModel;
use crate::mass::taylor::RigidTaylor;
use crate::model::Swimmer;
use crate::quadrature::chebyshev::ChebBox;
use crate::quadrature::periodic::{adaptive, first_samples, largest, lebesgue, Periodic};
use std::sync::Arc;

/// The most samples per period of an along-stroke model.
pub const MAX_SAMPLES: usize = 512;

/// The full swimmer with its rigid rows from a certified box model where the shape lies in the
/// box, else from a model along the stroke, else from the exterior solve.
pub struct Local<'a> {
    /// The swimmer.
    pub sw: &'a Swimmer,
    /// The box model, if one could be certified around the stroke.
    pub model: Option<Arc<ChebBox>>,
    /// The model along the stroke, if one was built (where no box could be).
    pub along: Option<AlongStroke>,
}

/// A certified model of the rigid rows and their first shape derivatives along one stroke.
#[derive(Clone, Debug)]
pub struct AlongStroke {
    /// The interpolant: `3 d` rows, then `n` blocks of `3 d` derivatives.
    pub model: Periodic,
    /// Its estimated relative error (the larger of the values' and the derivatives').
    pub estimate: f64,
}

impl<'a> Local<'a> {
    /// The path for `stroke`: the swimmer's box model where one is (or can be) certified around
    /// it, else the model along the stroke, else the solve; recorded in the swimmer's
    /// `last_path`.
    pub fn for_stroke(sw: &'a Swimmer, stroke: &FourierStroke) -> Result<Self> {
        let model = local_model(sw, stroke)?;
        let along = match &model {
            // the box's rows sampled along the stroke: the integrator then reads an interpolant
            // in time (microseconds) instead of evaluating the box (tens of microseconds)
            Some(m) => along_box(sw, stroke, m)?,
            None => along_stroke(sw, stroke)?,
        };
        let local = Local { sw, model, along };
        if let Ok(mut last) = sw.last_path.lock() {
            *last = local.path();
        }
        Ok(local)
    }

    /// Which path serves the stroke: `"chebyshev"`, `"along_stroke"` or `"solve"`, and the box's
    /// coefficients per row or the samples per period.
    pub fn path(&self) -> (&'static str, usize) {
        match (&self.model, &self.along) {
            (Some(m), _) => ("chebyshev", m.terms()),
            (None, Some(p)) => ("along_stroke", p.model.m),
            _ => ("solve", 0),
        }
    }
}

fn jet_of_rows(rows: &crate::fluid::implicit::RowJets, n: usize, info: SolverInfo) -> Result<Jet> {
    let t = RigidTaylor::from_rows(rows, n, info)?;
    Ok(Jet {
        minv: mat3(&t.minv),
        dminv: t.dminv.iter().map(mat3).collect(),
        a: t.a,
        da: t.da,
    })
}

impl RigidJet for Local<'_> {
    fn n_params(&self) -> usize {
        self.sw.n_params()
    }

    fn jet(&self, s: &[f64]) -> Result<Jet> {
        match &self.model {
            Some(m) if m.contains(s) => {
                let rows = crate::mass::local::model_rows(m, s);
                let info = SolverInfo {
                    method: "chebyshev",
                    n: m.terms(),
                    estimate: m.estimate,
                    tol: self.sw.tol,
                    strip: None,
                    tried: vec![],
                };
                jet_of_rows(&rows, s.len(), info)
            }
            _ => self.sw.jet(s),
        }
    }

    fn jet_at(&self, t: f64, s: &[f64]) -> Result<Jet> {
        match (&self.model, &self.along) {
            (_, Some(a)) => {
                let method = if self.model.is_some() {
                    "chebyshev_along_stroke"
                } else {
                    "along_stroke"
                };
                a.jet_at(t, s.len(), self.sw.tol, method)
            }
            _ => self.jet(s),
        }
    }
}

impl AlongStroke {
    /// The jet at time `t` of the stroke from the interpolant (`n` shape parameters).
    fn jet_at(&self, t: f64, n: usize, tol: f64, method: &'static str) -> Result<Jet> {
        let p = &self.model;
        let d = 3 + n;
        let mut v = vec![0.0; p.width];
        p.eval(t, &mut v);
        let rows = crate::fluid::implicit::RowJets {
            d,
            value: v[..3 * d].to_vec(),
            d1: v[3 * d..].chunks_exact(3 * d).map(|c| c.to_vec()).collect(),
            d2: vec![],
        };
        let info = SolverInfo {
            method,
            n: p.m,
            estimate: self.estimate,
            tol,
            strip: None,
            tried: vec![],
        };
        jet_of_rows(&rows, n, info)
    }
}

/// An articulated chain with its rigid rows along one stroke from an interpolant in time
/// ([`along_chain`]) where one meets `solver_tol`, else from the many-body solve.
pub struct ChainLocal<'a> {
    /// The chain.
    pub chain: &'a ChainModel,
    /// The model along the stroke, if one was built.
    pub along: Option<AlongStroke>,
}

impl<'a> ChainLocal<'a> {
    /// The path for `stroke`: the model along it where one meets the tolerance, else the solve.
    pub fn for_stroke(chain: &'a ChainModel, stroke: &FourierStroke) -> Result<Self> {
        Ok(ChainLocal {
            chain,
            along: along_chain(chain, stroke)?,
        })
    }

    /// `"along_stroke"` and the samples per period, or `"solve"` and 0.
    pub fn path(&self) -> (&'static str, usize) {
        match &self.along {
            Some(p) => ("along_stroke", p.model.m),
            None => ("solve", 0),
        }
    }
}

impl RigidJet for ChainLocal<'_> {
    fn n_params(&self) -> usize {
        self.chain.n_params()
    }

    fn jet(&self, s: &[f64]) -> Result<Jet> {
        self.chain.jet(s)
    }

    fn jet_at(&self, t: f64, s: &[f64]) -> Result<Jet> {
        match &self.along {
            Some(a) => a.jet_at(t, s.len(), self.chain.tol, "along_stroke"),
            None => self.chain.jet(s),
        }
    }
}

/// The model of a chain's rigid rows and their first shape derivatives along `stroke` (as
/// [`along_stroke`]: samples solved to `solver_tol / SAMPLE_TOL`, with exact derivatives by
/// implicit differentiation of the many-body solve), or `None` when [`MAX_SAMPLES`] samples do
/// not meet the estimate.
pub fn along_chain(chain: &ChainModel, stroke: &FourierStroke) -> Result<Option<AlongStroke>> {
    let n = chain.n_params();
    let d = 3 + n;
    let tight_tol = (chain.tol / crate::dynamics::along::SAMPLE_TOL).max(MIN_SOLVER_TOL);
    let tight = chain.with_tol(tight_tol)?;
    along_with((n, chain.tol), stroke, tight_tol, |s| {
        let (full, d1, _) = tight.mass_form_derivatives(s)?;
        Ok(crate::fluid::implicit::RowJets {
            d,
            value: full[..3 * d].to_vec(),
            d1: d1.iter().map(|x| x[..3 * d].to_vec()).collect(),
            d2: vec![],
        })
    })
    .map_err(|e| sample_error(e, tight_tol))
}

/// The box around a stroke's path: its bounding box (sampled at 256 instants) widened by a
/// quarter of its extent and 0.05 on each side, so that the neighbouring strokes an optimiser
/// tries fall inside.
fn stroke_box(stroke: &FourierStroke) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = stroke.n;
    let (mut lo, mut hi) = (vec![f64::INFINITY; n], vec![f64::NEG_INFINITY; n]);
    for k in 0..256 {
        let (s, _) = stroke.eval(stroke.period * k as f64 / 256.0);
        for i in 0..n {
            lo[i] = lo[i].min(s[i]);
            hi[i] = hi[i].max(s[i]);
        }
    }
    // the sampled hull misses at most the curvature between samples: 1 % of the extent
    let pad = |a: f64, b: f64, f: f64, c: f64| f * (b - a) + c;
    let inner_lo = lo
        .iter()
        .zip(&hi)
        .map(|(a, b)| a - pad(*a, *b, 0.01, 1e-9))
        .collect();
    let inner_hi = lo
        .iter()
        .zip(&hi)
        .map(|(a, b)| b + pad(*a, *b, 0.01, 1e-9))
        .collect();
    let outer_lo = lo
        .iter()
        .zip(&hi)
        .map(|(a, b)| a - pad(*a, *b, 0.25, 0.05))
        .collect();
    let outer_hi = lo
        .iter()
        .zip(&hi)
        .map(|(a, b)| b + pad(*a, *b, 0.25, 0.05))
        .collect();
    (inner_lo, inner_hi, outer_lo, outer_hi)
}

/// The swimmer's box model around `stroke`: the cached one when the stroke lies in it, else a
/// new one on the widened box (`None` where none can be certified; that box is remembered so
/// that strokes inside it do not retry).
pub fn local_model(sw: &Swimmer, stroke: &FourierStroke) -> Result<Option<Arc<ChebBox>>> {
    let (lo, hi, wide_lo, wide_hi) = stroke_box(stroke);
    crate::mass::local::cached_model(sw, &lo, &hi, &wide_lo, &wide_hi)
}

/// The model of the rigid rows and their first shape derivatives along `stroke` (module docs),
/// or `None` when [`MAX_SAMPLES`] samples do not meet the estimate. A sample that cannot be
/// solved to the tighter tolerance (a shape near the edge whose solve hits the rounding floor
/// or the node limit at `solver_tol / 8`) raises, saying so and what to do: the solve per
/// right-hand side at that resolution would cost minutes per stroke.
pub fn along_stroke(sw: &Swimmer, stroke: &FourierStroke) -> Result<Option<AlongStroke>> {
    // solved to solver_tol / 8: the interpolant may amplify the samples' errors by its
    // Lebesgue constant between them (as for the strokes, `dynamics::along`)
    let tight = crate::dynamics::along::tighter(sw);
    along_with((sw.n_params(), sw.tol), stroke, tight.tol, |s| {
        crate::mass::rigid_rows_jet(&tight, s)
    })
    .map_err(|e| sample_error(e, tight.tol))
}

/// A sample's `SolverError` explained (the samples are solved to `solver_tol / SAMPLE_TOL`).
fn sample_error(e: Error, tight: f64) -> Error {
    match e {
        Error::Solver(msg) => Error::Solver(format!(
            "the model along the stroke solves its samples to solver_tol/{} = {:.1e} (the \
             interpolant between them may amplify their errors), and a sample cannot be: \
             {msg}; raise solver_tol, or pass local=False for a solve at every right-hand \
             side (slow at this resolution)",
            crate::dynamics::along::SAMPLE_TOL,
            tight
        )),
        other => other,
    }
}

/// The same from the box model `model` (which holds the stroke): samples are evaluations of
/// the box, whose estimate is their error.
pub fn along_box(
    sw: &Swimmer,
    stroke: &FourierStroke,
    model: &ChebBox,
) -> Result<Option<AlongStroke>> {
    along_with((sw.n_params(), sw.tol), stroke, model.estimate, |s| {
        Ok(crate::mass::local::model_rows(model, s))
    })
}

/// The model along `stroke` from `rows(s)` (the rows and their first derivatives), whose own
/// error is at most `base`: its estimate is the interpolant's plus the Lebesgue constant times
/// `base`, and must be below `solver_tol`.
fn along_with(
    (n, tol): (usize, f64),
    stroke: &FourierStroke,
    base: f64,
    rows_of: impl Fn(&[f64]) -> Result<crate::fluid::implicit::RowJets> + Sync,
) -> Result<Option<AlongStroke>> {
    let d = 3 + n;
    let width = 3 * d * (1 + n);
    let sample = |times: &[f64]| -> Result<Vec<f64>> {
        let shapes: Vec<f64> = times.iter().flat_map(|&t| stroke.eval(t).0).collect();
        let mut rows = vec![0.0; times.len() * width];
        crate::batch::map_rows(&shapes, n, width, 0, &mut rows, |s, out| {
            let j = rows_of(s)?;
            out[..3 * d].copy_from_slice(&j.value);
            for (k, dk) in j.d1.iter().enumerate() {
                out[3 * d * (1 + k)..3 * d * (2 + k)].copy_from_slice(dk);
            }
            Ok(())
        })?;
        Ok(rows)
    };
    let accept = |model: &Periodic, samples: &[f64]| {
        let (vs, gs) = (
            largest(samples, width, 0..3 * d),
            largest(samples, width, 3 * d..width),
        );
        let (ev, eg) = (
            model.estimate(0..3 * d, vs),
            model.estimate(3 * d..width, vs.max(gs)),
        );
        // the samples' own errors, amplified between them, count against solver_tol
        let samples = lebesgue(model.m) * base;
        (ev <= 0.1 * tol && eg + samples <= tol).then_some(ev.max(eg) + samples)
    };
    let m0 = first_samples(stroke.harmonics, 32, MAX_SAMPLES);
    let fit = adaptive(stroke.period, width, m0, MAX_SAMPLES, sample, accept)?;
    Ok(fit.map(|(model, estimate)| AlongStroke { model, estimate }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::{Radial, Shape};

    #[test]
    fn the_model_along_a_stroke_meets_solver_tol_between_its_samples() {
        let shape = Shape::Radial(Radial::mason_burdick(0.1).unwrap());
        let sw = crate::model::test_swimmer(shape, "auto", None);
        // one harmonic, amplitude 2 in s2: outside the box the optimisers' neighbours share
        let theta = vec![0.1, 0.0, -0.1, 0.5, 2.0, 0.3, 0.2, 0.0, 0.6];
        let stroke = FourierStroke::new(3, 1, 2.0, theta).unwrap();
        let along = along_stroke(&sw, &stroke)
            .unwrap()
            .expect("a certified model");
        assert!(along.estimate <= sw.tol, "{}", along.estimate);
        let model = along.model;
        let (d, width) = (6, model.width);
        let mut worst = (0.0f64, 0.0f64);
        for i in 0..7 {
            let t = 2.0 * (0.05 + 0.13 * i as f64);
            let mut v = vec![0.0; width];
            model.eval(t, &mut v);
            let exact = crate::mass::rigid_rows_jet(&sw, &stroke.eval(t).0).unwrap();
            let scale = exact.value.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            let dv = v[..3 * d]
                .iter()
                .zip(&exact.value)
                .map(|(a, b)| (a - b).abs());
            worst.0 = worst.0.max(dv.fold(0.0, f64::max) / scale);
            for k in 0..3 {
                let got = &v[3 * d * (1 + k)..3 * d * (2 + k)];
                let dg = got.iter().zip(&exact.d1[k]).map(|(a, b)| (a - b).abs());
                worst.1 = worst.1.max(dg.fold(0.0, f64::max) / scale);
            }
        }
        assert!(
            worst.0 < sw.tol && worst.1 < 10.0 * sw.tol,
            "{worst:?} with m {}",
            model.m
        );
    }
}
