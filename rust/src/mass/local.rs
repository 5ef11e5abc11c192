//! A certified local model of the rigid rows: Chebyshev interpolation on a box of shapes.
//!
//! Strokes and optimisers revisit the same region of shape space thousands of times; there the
//! rigid rows `[M_r | N]` (body plus fluid, what the motion and its sensitivities need) are an
//! analytic function of a few parameters, and a [`ChebBox`] of them gives the rows *and their
//! exact-to-the-model first derivatives* for a few microseconds instead of a differentiated
//! exterior solve. The model is certified before use:
//!
//! - the box must be admissible: for the radial family `F(sigma; s)` is affine in `s`, so the
//!   box is admissible exactly when its `2^n` vertices are; other families get no model;
//! - every sample is an error-controlled solve (`solver_tol`);
//! - the degree along each axis is chosen from the coefficients' decay: starting from 8 on the
//!   widest axis (in proportion to the width on the others, at least 4), an axis is doubled (up
//!   to [`MAX_DEGREE`]) while its last two coefficient layers exceed `solver_tol / 10` of the
//!   largest entry, and the box is refused early when the decay measured so far predicts a
//!   degree above `1.25 MAX_DEGREE` or the grid would pass [`MAX_POINTS`] solves; the
//!   interpolant's own estimate (module `chebyshev`) must
//!   then be below `solver_tol`;
//! - the rows at [`CHECKS`] points off the grid (a Halton sequence in the box) must agree with
//!   direct solves within `solver_tol`, value and (by central differences of the model against
//!   the exact first derivatives) gradient alike.
//!
//! Otherwise there is no model and the caller solves directly. Measured on Mason–Burdick
//! `eps = 0.1` boxes (see `benches/bench_local.py`).

use super::{rigid_form_into, Swimmer};
use crate::error::{Error, Result};
use crate::fluid::implicit::RowJets;
use crate::model::LocalBox;
use crate::quadrature::chebyshev::{grid, ChebBox};
use crate::shape::Shape;
use std::collections::HashMap;
use std::sync::Arc;

/// Points off the grid where the model is checked against direct solves.
pub const CHECKS: usize = 8;
/// The largest degree along an axis (Lobatto grids of degree `2^k` are nested, so raising the
/// degree reuses the samples already solved).
pub const MAX_DEGREE: usize = 32;
/// The most grid points (solves) of a box: an optimiser's strokes near the edge of the
/// admissible set asked for `33 × 33 × 17 = 18,513` (7 s on 2 cores) for a box that then
/// failed, or served one stroke, where the model along each stroke costs about 0.15 s.
pub const MAX_POINTS: usize = 12_000;
/// Largest number of shape parameters a box model is built for (`(p + 1)^n` samples).
pub const MAX_PARAMS: usize = 3;

fn halton(i: usize, base: usize) -> f64 {
    let (mut f, mut r, mut k) = (1.0, 0.0, i);
    while k > 0 {
        f /= base as f64;
        r += f * (k % base) as f64;
        k /= base;
    }
    r
}

/// The rigid rows (`3 x d`, body plus fluid) at `s`, by a direct solve.
fn rows_at(sw: &Swimmer, s: &[f64]) -> Result<Vec<f64>> {
    let d = 3 + s.len();
    let mut full = vec![0.0; d * d];
    rigid_form_into(sw, s, &mut full)?;
    full.truncate(3 * d);
    Ok(full)
}

fn max_rel(a: &[f64], b: &[f64], scale: f64) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

/// The certified model of the rigid rows on `[lo, hi]`, or `None` when the box is not
/// admissible, the family has no model, or the model cannot meet `solver_tol`.
pub fn rows_model(sw: &Swimmer, lo: &[f64], hi: &[f64]) -> Result<Option<ChebBox>> {
    let n = sw.n_params();
    if !matches!(sw.shape, Shape::Radial(_)) || n == 0 || n > MAX_PARAMS || lo.len() != n {
        return Ok(None);
    }
    let vertices = 1usize << n;
    for v in 0..vertices {
        let x: Vec<f64> = (0..n)
            .map(|k| if v >> k & 1 == 1 { hi[k] } else { lo[k] })
            .collect();
        if sw.shape.validate(&x).is_err() {
            return Ok(None);
        }
    }
    let d = 3 + n;
    let wmax = (0..n).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    let mut degrees: Vec<usize> = (0..n)
        .map(|k| {
            ((8.0 * (hi[k] - lo[k]) / wmax).ceil() as usize)
                .next_power_of_two()
                .max(4)
        })
        .collect();
    let mut solved: HashMap<Vec<u64>, Vec<f64>> = HashMap::new();
    loop {
        let points = grid(lo, hi, &degrees);
        let fresh: Vec<f64> = points
            .iter()
            .filter(|x| !solved.contains_key(&key(x)))
            .flatten()
            .copied()
            .collect();
        let mut rows = vec![0.0; fresh.len() / n * 3 * d];
        crate::batch::map_rows(&fresh, n, 3 * d, 0, &mut rows, |s, out| {
            out.copy_from_slice(&rows_at(sw, s)?);
            Ok(())
        })?;
        for (x, r) in fresh.chunks_exact(n).zip(rows.chunks_exact(3 * d)) {
            solved.insert(key(x), r.to_vec());
        }
        let samples: Vec<f64> = points
            .iter()
            .flat_map(|x| solved[&key(x)].clone())
            .collect();
        let model = ChebBox::fit(lo, hi, &degrees, 3 * d, &samples)?;
        let tails = model.axis_tails();
        let short: Vec<usize> = (0..n).filter(|&k| tails[k] > 0.1 * sw.tol).collect();
        if short.is_empty() {
            return Ok((model.estimate <= sw.tol && check(sw, &model, lo, hi)?).then_some(model));
        }
        if short.iter().any(|&k| {
            degrees[k] >= MAX_DEGREE || needed_degree(degrees[k], tails[k], sw.tol) > LIMIT
        }) {
            return Ok(None);
        }
        for k in short {
            degrees[k] *= 2;
        }
        // past MAX_POINTS solves the model along each stroke is the cheaper path
        if degrees.iter().map(|p| p + 1).product::<usize>() > MAX_POINTS {
            return Ok(None);
        }
    }
}

/// Past this predicted degree a box is refused before its next doubling (a quarter above
/// [`MAX_DEGREE`]: the prediction is a model, and an axis that would just make it is kept).
const LIMIT: f64 = 1.25 * MAX_DEGREE as f64;

/// The degree an axis needs for its tail to reach `solver_tol / 10`, if its coefficients keep
/// decaying at the rate measured from the largest one (1, relative) to its tail at degree `p`:
/// `p ln(tol / 10) / ln(tail)`. A box that would need more than [`LIMIT`] is refused at once
/// instead of after solving up to [`MAX_DEGREE`] (which on the Mason–Burdick strokes near the
/// edge of the admissible set cost 6–8 s of solves for a box that then failed).
fn needed_degree(p: usize, tail: f64, tol: f64) -> f64 {
    if !(tail > 0.0 && tail < 1.0) {
        return if tail >= 1.0 { f64::INFINITY } else { 0.0 };
    }
    p as f64 * (0.1 * tol).ln() / tail.ln()
}

fn key(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

/// The [`CHECKS`] off-grid check points in `[lo, hi]` (a Halton sequence in up to 3 axes).
fn check_points(lo: &[f64], hi: &[f64]) -> Vec<Vec<f64>> {
    const PRIMES: [usize; 3] = [2, 3, 5];
    (1..=CHECKS)
        .map(|i| {
            (0..lo.len())
                .map(|k| lo[k] + (hi[k] - lo[k]) * halton(i, PRIMES[k]))
                .collect()
        })
        .collect()
}

/// The model against direct solves (value) and exact first derivatives at the check points.
fn check(sw: &Swimmer, model: &ChebBox, lo: &[f64], hi: &[f64]) -> Result<bool> {
    let n = lo.len();
    for s in check_points(lo, hi) {
        let jets = super::rigid_rows_jet(sw, &s)?;
        let mut value = vec![0.0; model.width];
        let mut grad = vec![0.0; n * model.width];
        model.eval(&s, &mut value, Some(&mut grad));
        let scale = jets.value.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if max_rel(&value, &jets.value, scale) > sw.tol {
            return Ok(false);
        }
        let gscale = jets.d1.concat().iter().fold(scale, |a, v| a.max(v.abs()));
        for k in 0..n {
            let g = &grad[k * model.width..(k + 1) * model.width];
            // derivatives carry the box's scale: held to 100 solver_tol of the larger scale
            if max_rel(g, &jets.d1[k], gscale) > 100.0 * sw.tol {
                return Ok(false);
            }
        }
    }
    Ok(true)
}

fn inside(lo: &[f64], hi: &[f64], blo: &[f64], bhi: &[f64]) -> bool {
    lo.len() == blo.len() && (0..lo.len()).all(|i| blo[i] <= lo[i] && hi[i] <= bhi[i])
}

/// The swimmer's box model for shapes in `[lo, hi]`: the cached one when it holds the box,
/// else a new one built on `[build_lo, build_hi]` (which must hold `[lo, hi]`), cached in the
/// swimmer's `local`; `None` where none can be certified (that box is remembered, so that
/// boxes inside it do not retry).
pub fn cached_model(
    sw: &Swimmer,
    lo: &[f64],
    hi: &[f64],
    build_lo: &[f64],
    build_hi: &[f64],
) -> Result<Option<Arc<ChebBox>>> {
    let poisoned = |_| Error::Solver("internal: the box-model cache was poisoned".into());
    let mut cache = sw.local.lock().map_err(poisoned)?;
    match &*cache {
        Some(LocalBox::Model(m)) if inside(lo, hi, &m.lo, &m.hi) => return Ok(Some(m.clone())),
        Some(LocalBox::Failed(a, b)) if inside(lo, hi, a, b) => return Ok(None),
        _ => {}
    }
    let model = rows_model(sw, build_lo, build_hi)?.map(Arc::new);
    *cache = Some(match &model {
        Some(m) => LocalBox::Model(m.clone()),
        None => LocalBox::Failed(build_lo.to_vec(), build_hi.to_vec()),
    });
    Ok(model)
}

/// The rows and their first derivatives from the model at `s` (inside its box).
pub fn model_rows(model: &ChebBox, s: &[f64]) -> RowJets {
    let n = s.len();
    let w = model.width;
    let mut value = vec![0.0; w];
    let mut grad = vec![0.0; n * w];
    model.eval(s, &mut value, Some(&mut grad));
    RowJets {
        d: 3 + n,
        value,
        d1: grad.chunks_exact(w).map(|c| c.to_vec()).collect(),
        d2: vec![],
    }
}

/// The largest relative error of the model's second derivatives at the [`CHECKS`] off-grid
/// points, against the exact second-order rows (relative to the largest value, first or
/// second derivative there). Scans that need the Hessian of the rows use the model only where
/// this is within [`SECOND_TOL`] `solver_tol`.
pub fn second_derivative_error(sw: &Swimmer, model: &ChebBox) -> Result<f64> {
    let n = model.lo.len();
    let mut worst = 0.0f64;
    for s in check_points(&model.lo, &model.hi) {
        let exact = super::rigid_rows_to(sw, &s, 2)?;
        let got = model_rows2(model, &s);
        let scale = exact
            .d1
            .iter()
            .chain(&exact.d2)
            .flatten()
            .chain(&exact.value)
            .fold(0.0f64, |a, v| a.max(v.abs()));
        for k in 0..n {
            for l in k..n {
                worst = worst.max(max_rel(&got.d2[k * n + l], &exact.d2[k * n + l], scale));
            }
        }
    }
    Ok(worst / sw.tol)
}

/// How many `solver_tol` the second derivatives of a box model may miss by at its checks
/// (spectral differentiation loses about `p^2` per derivative; 13 was measured on the
/// Mason–Burdick box `[-1, 1]^3`).
pub const SECOND_TOL: f64 = 1e3;

/// The rows and their first and second derivatives from the model at `s` (inside its box).
pub fn model_rows2(model: &ChebBox, s: &[f64]) -> RowJets {
    let n = s.len();
    let w = model.width;
    let mut value = vec![0.0; w];
    let mut grad = vec![0.0; n * w];
    let mut hess = vec![0.0; n * n * w];
    model.eval2(s, &mut value, &mut grad, &mut hess);
    RowJets {
        d: 3 + n,
        value,
        d1: grad.chunks_exact(w).map(|c| c.to_vec()).collect(),
        d2: hess.chunks_exact(w).map(|c| c.to_vec()).collect(),
    }
}
