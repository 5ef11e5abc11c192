//! The body's kinetic-energy form and its shape derivatives.
//!
//! Conformal family: the uniform disk's mass carried by `chi` (with or without the material's
//! angular momentum `L`, [`BodyModel`]). Radial family and curves: uniform density in the current
//! region, frame at its centre of mass, `diag(M, M, I(s))` on the rigid block. See the shape
//! modules for the formulas.

use super::Swimmer;
use crate::dual::{Dual, HyperDual};
use crate::error::Result;
use crate::fluid::implicit::{seed_dual, seed_hyper, RowJets};
use crate::model::BodyModel;
use crate::scalar::Scalar;
use crate::shape::Shape;

/// Adds the body kinetic-energy form (row-major `(3 + n)^2`) to `out`.
pub fn add_body_form(sw: &Swimmer, s: &[f64], out: &mut [f64]) {
    match &sw.shape {
        Shape::Conformal(f) => f.add_body_form(s, sw.mass, sw.body == BodyModel::Transported, out),
        Shape::Radial(f) => add_into(out, &f.body_form(s, sw.mass)),
        Shape::Curve(f) => add_into(out, &f.body_form(sw.mass)),
    }
}

/// The rigid rows (3 x d) of the body form over any scalar.
pub(crate) fn body_rows_t<T: Scalar>(sw: &Swimmer, s: &[T]) -> Vec<T> {
    let d = 3 + sw.n_params();
    match &sw.shape {
        Shape::Conformal(f) => {
            let mut out = vec![T::zero(); d * d];
            f.add_body_form(s, sw.mass, sw.body == BodyModel::Transported, &mut out);
            out.truncate(3 * d);
            out
        }
        Shape::Radial(f) => {
            let mut out = vec![T::zero(); 3 * d];
            out[0] = T::from_f64(sw.mass);
            out[d + 1] = T::from_f64(sw.mass);
            out[2 * d + 2] = f.inertia_t(s, sw.mass);
            out
        }
        Shape::Curve(f) => {
            let b = f.body_form(sw.mass);
            b.iter().map(|v| T::from_f64(*v)).collect()
        }
    }
}

/// The rigid rows of the body form with their exact shape derivatives to `order`.
pub(crate) fn body_rows(sw: &Swimmer, s: &[f64], order: usize) -> Result<RowJets> {
    rows_by_passes(
        s,
        3 + sw.n_params(),
        order,
        |x: &[Dual]| Ok(body_rows_t(sw, x)),
        |x: &[HyperDual]| Ok(body_rows_t(sw, x)),
        body_rows_t(sw, s),
    )
}

/// The [`RowJets`] of rows given as a function over any scalar: dual passes along each direction
/// for order 1, hyper-dual passes along each pair `k <= l` for order 2.
pub(crate) fn rows_by_passes(
    s: &[f64],
    d: usize,
    order: usize,
    dual: impl Fn(&[Dual]) -> Result<Vec<Dual>>,
    hyper: impl Fn(&[HyperDual]) -> Result<Vec<HyperDual>>,
    value: Vec<f64>,
) -> Result<RowJets> {
    let n = s.len();
    let mut out = RowJets::zeros(d, n, order);
    out.value.copy_from_slice(&value[..3 * d]);
    if order == 1 {
        for k in 0..n {
            let r = dual(&seed_dual(s, k))?;
            out.d1[k] = r[..3 * d].iter().map(|x| x.d).collect();
        }
    } else if order >= 2 {
        for k in 0..n {
            for l in k..n {
                let r = hyper(&seed_hyper(s, k, l))?;
                if k == l {
                    out.d1[k] = r[..3 * d].iter().map(|x| x.a).collect();
                }
                let c: Vec<f64> = r[..3 * d].iter().map(|x| x.c).collect();
                out.d2[k * n + l] = c.clone();
                out.d2[l * n + k] = c;
            }
        }
    }
    Ok(out)
}

fn add_into(out: &mut [f64], form: &[f64]) {
    for (o, f) in out.iter_mut().zip(form) {
        *o += f;
    }
}
