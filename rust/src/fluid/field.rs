//! The flow in the fluid from its boundary values: Cauchy integrals evaluated close to the
//! boundary, and the conformal family's Laurent series.
//!
//! **Cauchy integrals.** A function `h` analytic outside the curve and bounded at infinity is
//! `h(x) = h_inf - (1/2 pi i) \oint h(y) / (y - x) dy` (counter-clockwise curve), with
//! `h_inf = (1/2 pi i) \oint h(y) / (y - x0) dy` for any `x0` inside. The trapezoid rule on the
//! nodes converges exponentially, like `exp(-2 pi d N / L)` at distance `d` (perimeter `L`), so it
//! loses every digit at distances of the node spacing. Two remedies make it accurate up to the
//! boundary: the barycentric form (Ioakimidis; Helsing & Ojala 2008; Barnett, Wu & Veerapaneni
//! 2015) `h(x) - h_inf = [\oint (h - h_inf)/(y - x) dy] / [\oint dy/(y - x) - 2 pi i]`, whose
//! numerator and denominator err alike, and **upsampling**: the boundary and the values are
//! trigonometric interpolants of the nodes (spectrally accurate for smooth data), so the sums can
//! run on `2^k N` nodes with the `k` each point needs (`2 pi d N_f / L_loc >= 40`, up to
//! [`MAX_FINE`] nodes). Points inside the body get `NaN` (the sum of `dy/(y - x)` is the winding
//! number).
//!
//! **Laurent series.** For the conformal family the complex potential is known in closed form in
//! the conformal variable `z = phi^-1(x)`: `W(z) = -2 sum_{n>=1} conj(g_n) z^-n / n + g_0 log z`
//! (its real part is the potential; `g_0 log z` is the area change's source, zero on the body,
//! its cut taken along the negative real axis of the body frame),
//! and the complex velocity `u - i v = W'(z) / phi'(z)`.

use super::spectral;
use crate::error::{Error, Result};
use crate::scalar::Cx;
use crate::shape::conformal::ConformalMap;
use rayon::prelude::*;
use std::f64::consts::PI;
use std::sync::OnceLock;

/// Most nodes the upsampled sums use.
pub const MAX_FINE: usize = 1 << 16;

/// Trigonometric interpolation coefficients `c_k`, `k = -N/2..N/2` stored at `k mod N`, with the
/// Nyquist term split evenly (so that the interpolant of real data is real).
fn coefficients(v: &[Cx<f64>]) -> Vec<Cx<f64>> {
    let n = v.len();
    (0..n)
        .map(|k| {
            let mut acc = Cx::zero();
            for (j, vj) in v.iter().enumerate() {
                acc += *vj * Cx::cis(-2.0 * PI * ((k * j) % n) as f64 / n as f64);
            }
            acc.scale(1.0 / n as f64)
        })
        .collect()
}

/// The interpolants with coefficients `c[f]` at `m` nodes, and the derivative of the first
/// (the curve's `dx/dsigma`): `(values[f], derivative)`.
fn resample(c: &[&[Cx<f64>]], m: usize) -> (Vec<Vec<Cx<f64>>>, Vec<Cx<f64>>) {
    let n = c[0].len();
    let half = n / 2;
    let rows: Vec<(Vec<Cx<f64>>, Cx<f64>)> = (0..m)
        .into_par_iter()
        .map(|j| {
            let base = Cx::cis(2.0 * PI * j as f64 / m as f64);
            // e^{i k sigma} for k = 0..=N/2 by products (|e| = 1: e^{-ik sigma} is the conjugate)
            let mut pow = Vec::with_capacity(half + 1);
            let mut e = Cx::real(1.0);
            for k in 0..=half {
                pow.push(if k % 16 == 0 {
                    Cx::cis(2.0 * PI * ((j * k) % m) as f64 / m as f64)
                } else {
                    e
                });
                e = pow[k] * base;
            }
            let wave = |k: usize| -> (Cx<f64>, f64) {
                if k <= half {
                    (pow[k], k as f64)
                } else {
                    (pow[n - k].conj(), k as f64 - n as f64)
                }
            };
            let mut vals = vec![Cx::zero(); c.len()];
            let mut deriv = Cx::zero();
            for k in 0..n {
                let (ek, kk) = wave(k);
                let nyquist = n % 2 == 0 && k == half;
                for (f, cf) in c.iter().enumerate() {
                    // the Nyquist slot is split between +N/2 and -N/2 (a cosine)
                    let t = if nyquist {
                        cf[k].scale(ek.re)
                    } else {
                        cf[k] * ek
                    };
                    vals[f] += t;
                }
                if !nyquist {
                    deriv += (c[0][k] * ek).mul_i().scale(kk);
                } else {
                    // d/dsigma of cos(N sigma / 2) c
                    deriv += c[0][k].scale(-(half as f64) * ek.im);
                }
            }
            (vals, deriv)
        })
        .collect();
    let values = (0..c.len())
        .map(|f| rows.iter().map(|r| r.0[f]).collect())
        .collect();
    (values, rows.into_iter().map(|r| r.1).collect())
}

/// One level of the sums: nodes, `dy = x' dsigma` and the values of each function.
struct Level {
    x: Vec<Cx<f64>>,
    dy: Vec<Cx<f64>>,
    h: Vec<Vec<Cx<f64>>>,
}

/// Boundary data of analytic functions outside a smooth closed curve, ready for evaluation.
pub struct Exterior {
    n: usize,
    coef_x: Vec<Cx<f64>>,
    coef_h: Vec<Vec<Cx<f64>>>,
    /// `h_inf` of each function.
    pub h_inf: Vec<Cx<f64>>,
    levels: Vec<OnceLock<Level>>,
}

impl Exterior {
    /// From the curve's nodes `x` (counter-clockwise, `sigma_j = 2 pi j / N`), its derivative
    /// `dx/dsigma`, the values `h[f][j]` of bounded analytic functions and a point inside.
    pub fn new(x: &[Cx<f64>], dx: &[Cx<f64>], h: &[Vec<Cx<f64>>], inside: Cx<f64>) -> Result<Self> {
        let n = x.len();
        if n < 8 || h.iter().any(|v| v.len() != n) || dx.len() != n {
            return Err(Error::Input(format!(
                "boundary data need 8 or more nodes and one value per node ({n} nodes)"
            )));
        }
        let w = 2.0 * PI / n as f64;
        let dy: Vec<Cx<f64>> = dx.iter().map(|d| d.scale(w)).collect();
        let wind: Cx<f64> = x
            .iter()
            .zip(&dy)
            .fold(Cx::zero(), |a, (y, d)| a + d.quot(*y - inside));
        if (wind.im - 2.0 * PI).abs() > 1e-6 {
            return Err(Error::Solver(format!(
                "the point ({}, {}) is not inside the body (winding number {:.3}): no interior \
                 reference point for the Cauchy integrals",
                inside.re,
                inside.im,
                wind.im / (2.0 * PI)
            )));
        }
        let two_pi_i = Cx::new(0.0, 2.0 * PI);
        let h_inf = h
            .iter()
            .map(|v| {
                let s = v
                    .iter()
                    .zip(x.iter().zip(&dy))
                    .fold(Cx::zero(), |a, (hv, (y, d))| {
                        a + (*hv * *d).quot(*y - inside)
                    });
                s.quot(two_pi_i)
            })
            .collect();
        let levels = (0..=(MAX_FINE / n).max(1).ilog2())
            .map(|_| OnceLock::new())
            .collect();
        let ex = Exterior {
            n,
            coef_x: coefficients(x),
            coef_h: h.iter().map(|v| coefficients(v)).collect(),
            h_inf,
            levels,
        };
        // level 0 holds the given nodes exactly
        let _ = ex.levels[0].set(Level {
            x: x.to_vec(),
            dy,
            h: h.to_vec(),
        });
        Ok(ex)
    }

    fn level(&self, k: usize) -> &Level {
        self.levels[k].get_or_init(|| {
            let m = self.n << k;
            let w = 2.0 * PI / m as f64;
            let mut all: Vec<&[Cx<f64>]> = vec![&self.coef_x];
            all.extend(self.coef_h.iter().map(|c| &c[..]));
            let (mut values, dx) = resample(&all, m);
            let x = values.remove(0);
            Level {
                x,
                dy: dx.into_iter().map(|d| d.scale(w)).collect(),
                h: values,
            }
        })
    }

    /// The functions at the points: `out[f][p]`; `NaN` inside the body.
    pub fn eval(&self, points: &[Cx<f64>]) -> Result<Vec<Vec<Cx<f64>>>> {
        let nf = self.coef_h.len();
        let two_pi_i = Cx::new(0.0, 2.0 * PI);
        let top = self.levels.len() - 1;
        let per_point: Vec<Vec<Cx<f64>>> = points
            .par_iter()
            .map(|&p| {
                crate::cancel::check()?;
                if !(p.re.is_finite() && p.im.is_finite()) {
                    return Err(Error::Input(format!(
                        "field point ({}, {}) is not finite",
                        p.re, p.im
                    )));
                }
                let mut k = 0;
                loop {
                    let lv = self.level(k);
                    // distance to the nearest node against the local node spacing
                    let (mut best, mut sp) = (f64::INFINITY, 0.0);
                    for (y, d) in lv.x.iter().zip(&lv.dy) {
                        let r = (p - *y).abs();
                        if r < best {
                            best = r;
                            sp = d.abs();
                        }
                    }
                    if best == 0.0 {
                        // on a node: the boundary value itself
                        let j = lv.x.iter().position(|y| *y == p).unwrap_or(0);
                        return Ok((0..nf).map(|f| lv.h[f][j]).collect());
                    }
                    if k == top || 2.0 * PI * best / sp >= 40.0 {
                        let mut den = Cx::zero();
                        let mut num = vec![Cx::zero(); nf];
                        for (j, (y, d)) in lv.x.iter().zip(&lv.dy).enumerate() {
                            let c = d.quot(*y - p);
                            den += c;
                            for f in 0..nf {
                                num[f] += (lv.h[f][j] - self.h_inf[f]) * c;
                            }
                        }
                        if den.im > PI {
                            return Ok(vec![Cx::new(f64::NAN, f64::NAN); nf]);
                        }
                        let den = den - two_pi_i;
                        return Ok((0..nf).map(|f| self.h_inf[f] + num[f].quot(den)).collect());
                    }
                    k += 1;
                }
            })
            .collect::<Result<_>>()?;
        Ok((0..nf)
            .map(|f| per_point.iter().map(|v| v[f]).collect())
            .collect())
    }
}

/// The conformal family's complex potential `W` and complex velocity `u - i v` at body-frame
/// points, for the Neumann coefficients `g` (`g_0..g_{m+1}`) of one combined velocity; `NaN`
/// inside the body. `locate` maps a field point to `z = phi^-1(x)` (`None` inside).
pub fn laurent_field(
    map: &ConformalMap<f64>,
    g: &[Cx<f64>],
    points: &[Cx<f64>],
    locate: impl Fn(Cx<f64>) -> Result<Option<Cx<f64>>> + Sync,
) -> Result<Vec<(Cx<f64>, Cx<f64>)>> {
    points
        .par_iter()
        .map(|&p| {
            crate::cancel::check()?;
            let Some(z) = locate(p)? else {
                return Ok((Cx::new(f64::NAN, f64::NAN), Cx::new(f64::NAN, f64::NAN)));
            };
            let zinv = Cx::real(1.0).quot(z);
            // W and dW/dz
            // the source's log z = log x + log(z / x): its cut along the negative real axis of
            // the body frame, where the Cauchy path has it (z / x stays near 1/lambda)
            let mut w = Cx::real(g[0].re) * (complex_log(p) + complex_log(z.quot(p)));
            let mut dw = Cx::real(g[0].re) * zinv;
            let mut zp = zinv;
            for (n, gn) in g.iter().enumerate().skip(1) {
                w += (gn.conj() * zp).scale(-2.0 / n as f64);
                zp = zp * zinv;
                dw += (gn.conj() * zp).scale(2.0);
            }
            // dphi/dz
            let mut dphi = Cx::real(1.0);
            let mut zk = zinv * zinv;
            for (k, &c) in map.c.iter().enumerate() {
                dphi = dphi - (c * zk).scale((k + 1) as f64);
                zk = zk * zinv;
            }
            let dphi = dphi.scale(map.lambda);
            Ok((w, dw.quot(dphi)))
        })
        .collect()
}

/// The principal logarithm.
pub fn complex_log(z: Cx<f64>) -> Cx<f64> {
    Cx::new(z.abs().ln(), z.im.atan2(z.re))
}

/// Neumann coefficients of the combined velocity `u` at shape `s`.
pub fn conformal_coefficients(s: &[f64], normalize: bool, u: &[f64]) -> Vec<Cx<f64>> {
    spectral::neumann_coefficients(&ConformalMap::new(s, normalize)).combine(u)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cauchy_of_a_dipole_outside_an_ellipse_close_to_the_boundary() {
        // h = 1/(x - 0.3) + 2: analytic outside the ellipse x = 2 cos t + i sin t; as a function
        // of t its pole is 0.55 from the real axis, so 128 nodes resolve it to rounding
        let n = 128;
        let x: Vec<Cx<f64>> = (0..n)
            .map(|j| {
                let t = 2.0 * PI * j as f64 / n as f64;
                Cx::new(2.0 * t.cos(), t.sin())
            })
            .collect();
        let dx: Vec<Cx<f64>> = (0..n)
            .map(|j| {
                let t = 2.0 * PI * j as f64 / n as f64;
                Cx::new(-2.0 * t.sin(), t.cos())
            })
            .collect();
        let f = |p: Cx<f64>| Cx::real(1.0).quot(p - Cx::real(0.3)) + Cx::real(2.0);
        let h: Vec<Cx<f64>> = x.iter().map(|&p| f(p)).collect();
        let ex = Exterior::new(&x, &dx, &[h], Cx::zero()).unwrap();
        assert!((ex.h_inf[0] - Cx::real(2.0)).abs() < 1e-13);
        for d in [1.0, 1e-1, 1e-2, 1e-3, 1e-4] {
            let t: f64 = 0.7;
            let (b, nrm) = (
                Cx::new(2.0 * t.cos(), t.sin()),
                Cx::new(t.cos(), 2.0 * t.sin()),
            );
            let p = b + nrm.scale(d / nrm.abs());
            let v = ex.eval(&[p]).unwrap()[0][0];
            assert!((v - f(p)).abs() < 1e-11, "d={d}: {}", (v - f(p)).abs());
        }
        assert!(ex.eval(&[Cx::new(0.5, 0.1)]).unwrap()[0][0].re.is_nan());
    }
}
