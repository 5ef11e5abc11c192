//! The flow in the fluid from its boundary values: Cauchy integrals evaluated close to the
//! boundary, and the conformal family's Laurent series.
//!
//! **Cauchy integrals.** A function `h` analytic outside the curve and bounded at infinity is
//! `h(x) = h_inf - (1/2 pi i) \oint h(y) / (y - x) dy` (counter-clockwise curve), with
//! `h_inf = (1/2 pi i) \oint h(y) / (y - x0) dy` for any `x0` inside. The trapezoid rule on the
//! nodes converges exponentially, like `exp(-2 pi d N / L)` at distance `d` (perimeter `L`), so it
//! loses every digit at distances of the node spacing. Far from the curve (`2 pi d / h >= 40`
//! for the local node spacing `h`) the sum runs on the nodes in the barycentric form
//! (\[IPP\]; \[BWV\])
//! `h(x) - h_inf = [\oint (h - h_inf)/(y - x) dy] / [\oint dy/(y - x) - 2 pi i]`, whose
//! numerator and denominator err alike. Closer, the curve and the values are re-sampled from
//! their trigonometric interpolants (spectrally accurate for smooth data) on panels of 16
//! Gauss–Legendre nodes, and the panels near the point are integrated exactly against the
//! degree-15 polynomial interpolant of the data (\[HO\]: the moments
//! `p_k = \int t^k / (t - t0) dt` by recursion from `p_0 = log((1 - t0) / (-1 - t0))`), the
//! logarithm's branch fixed by the total winding number, zero outside. The cost per point does
//! not depend on its distance to the curve. Points inside the body (the side of the nearest
//! boundary point's normal) get `NaN`; points on the boundary get the boundary value.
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
use crate::shape::nearest_node;
use rayon::prelude::*;
use std::f64::consts::PI;
use std::sync::OnceLock;

/// Trigonometric interpolation coefficients `c_k`, `k = -N/2..N/2` stored at `k mod N`, with the
/// Nyquist term split evenly (so that the interpolant of real data is real).
fn coefficients(v: &[Cx<f64>]) -> Vec<Cx<f64>> {
    let n = v.len();
    let roots: Vec<Cx<f64>> = (0..n)
        .map(|k| Cx::cis(-2.0 * PI * k as f64 / n as f64))
        .collect();
    (0..n)
        .map(|k| {
            let mut acc = Cx::zero();
            for (j, vj) in v.iter().enumerate() {
                acc += *vj * roots[(k * j) % n];
            }
            acc.scale(1.0 / n as f64)
        })
        .collect()
}

/// The trigonometric interpolant with coefficients `c` and its first two derivatives at `sigma`.
fn trig(c: &[Cx<f64>], sigma: f64) -> [Cx<f64>; 3] {
    let n = c.len();
    let half = n / 2;
    let base = Cx::cis(sigma);
    let mut e = Cx::real(1.0);
    let mut out = [Cx::zero(); 3];
    for k in 0..=half {
        if k % 16 == 0 {
            e = Cx::cis(k as f64 * sigma);
        }
        let kk = k as f64;
        if n % 2 == 0 && k == half {
            // the Nyquist slot: c cos(N sigma / 2)
            let (cs, sn) = (e.re, e.im);
            out[0] += c[k].scale(cs);
            out[1] += c[k].scale(-kk * sn);
            out[2] += c[k].scale(-kk * kk * cs);
        } else {
            let t = c[k] * e;
            out[0] += t;
            out[1] += t.mul_i().scale(kk);
            out[2] += t.scale(-kk * kk);
            if k > 0 {
                let t = c[n - k] * e.conj();
                out[0] += t;
                out[1] += t.mul_i().scale(-kk);
                out[2] += t.scale(-kk * kk);
            }
        }
        e = e * base;
    }
    out
}

/// Nodes and weights of the 16-point Gauss–Legendre rule on `[-1, 1]`, increasing.
fn gauss_legendre() -> ([f64; GL], [f64; GL]) {
    let (xs, ws) = crate::quadrature::legendre::gauss_legendre(GL);
    (
        std::array::from_fn(|i| xs[GL - 1 - i]),
        std::array::from_fn(|i| ws[GL - 1 - i]),
    )
}

/// Nodes per panel.
const GL: usize = 16;

/// One panel: its Gauss–Legendre nodes on the curve, `dy` weights, the values there and the
/// chord's midpoint and half-length (the affine map to `[-1, 1]`).
struct Panel {
    y: [Cx<f64>; GL],
    dy: [Cx<f64>; GL],
    h: Vec<[Cx<f64>; GL]>,
    mid: Cx<f64>,
    half: Cx<f64>,
}

/// Boundary data of analytic functions outside a smooth closed curve, ready for evaluation.
pub struct Exterior {
    n: usize,
    x: Vec<Cx<f64>>,
    dy: Vec<Cx<f64>>,
    h: Vec<Vec<Cx<f64>>>,
    coef_x: Vec<Cx<f64>>,
    coef_h: Vec<Vec<Cx<f64>>>,
    /// `h_inf` of each function.
    pub h_inf: Vec<Cx<f64>>,
    panels: OnceLock<Vec<Panel>>,
}

impl Exterior {
    /// From the curve's nodes `x` (counter-clockwise, `sigma_j = 2 pi j / N`), its derivative
    /// `dx/dsigma`, the values `h[f][j]` of bounded analytic functions and a point inside.
    pub fn new(x: &[Cx<f64>], dx: &[Cx<f64>], h: &[Vec<Cx<f64>>], inside: Cx<f64>) -> Result<Self> {
        let n = x.len();
        let max = crate::limits::MAX_BOUNDARY;
        if !(8..=max).contains(&n) || h.iter().any(|v| v.len() != n) || dx.len() != n {
            return Err(Error::Input(format!(
                "boundary data need 8 to {max} nodes and one value per node ({n} nodes)"
            )));
        }
        let w = 2.0 * PI / n as f64;
        let dy: Vec<Cx<f64>> = dx.iter().map(|d| d.scale(w)).collect();
        let wind: Cx<f64> = x
            .iter()
            .zip(&dy)
            .fold(Cx::zero(), |a, (y, d)| a + d.quot(*y - inside));
        // also refuses a NaN (a reference point on a node)
        if !((wind.im - 2.0 * PI).abs() <= 1e-9 * 2.0 * PI) {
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
        Ok(Exterior {
            n,
            x: x.to_vec(),
            dy,
            h: h.to_vec(),
            coef_x: coefficients(x),
            coef_h: h.iter().map(|v| coefficients(v)).collect(),
            h_inf,
            panels: OnceLock::new(),
        })
    }

    /// The panels (made on first use, before any parallel loop over points: a `OnceLock`
    /// initialised from inside rayon workers can re-enter itself through work stealing):
    /// `max(8, N / 4)` of them, 16 nodes each, so that a panel spans two periods of the
    /// interpolants' top wavenumber `N / 2`. The degree-15 interpolant on a panel is exact to
    /// about `1e-10` at wavenumber `N / 4` and `2e-5` at `N / 2`: the accuracy rests on the
    /// data's upper wavenumbers being small, which `swimrs.fluid.Flow` checks.
    fn panels(&self) -> &[Panel] {
        self.panels.get_or_init(|| {
            let np = (self.n / 4).max(8);
            let (gx, gw) = gauss_legendre();
            let hw = PI / np as f64;
            (0..np)
                .into_par_iter()
                .map(|p| {
                    let centre = (2 * p + 1) as f64 * hw;
                    let mut y = [Cx::zero(); GL];
                    let mut dy = [Cx::zero(); GL];
                    let mut h = vec![[Cx::zero(); GL]; self.coef_h.len()];
                    for j in 0..GL {
                        let sg = centre + hw * gx[j];
                        let [xv, dxv, _] = trig(&self.coef_x, sg);
                        y[j] = xv;
                        dy[j] = dxv.scale(gw[j] * hw);
                        for (f, c) in self.coef_h.iter().enumerate() {
                            h[f][j] = trig(c, sg)[0];
                        }
                    }
                    let a = trig(&self.coef_x, centre - hw)[0];
                    let b = trig(&self.coef_x, centre + hw)[0];
                    Panel {
                        y,
                        dy,
                        h,
                        mid: (a + b).scale(0.5),
                        half: (b - a).scale(0.5),
                    }
                })
                .collect()
        })
    }

    /// The nearest point of the curve to `p`: `(sigma, x, x')` by Newton on `|x(sigma) - p|^2`
    /// from the nearest node.
    fn nearest(&self, p: Cx<f64>, j: usize) -> (f64, Cx<f64>, Cx<f64>) {
        let mut sg = 2.0 * PI * j as f64 / self.n as f64;
        let h = 2.0 * PI / self.n as f64;
        let (lo, hi) = (sg - h, sg + h);
        for _ in 0..30 {
            let [x, dx, ddx] = trig(&self.coef_x, sg);
            let r = x - p;
            let g1 = r.dot(dx);
            let g2 = dx.norm_sqr() + r.dot(ddx);
            let step = if g2 > 0.0 {
                g1 / g2
            } else {
                g1 / dx.norm_sqr()
            };
            sg = (sg - step).clamp(lo, hi);
            if step.abs() < 1e-15 {
                break;
            }
        }
        let [x, dx, _] = trig(&self.coef_x, sg);
        (sg, x, dx)
    }

    /// The functions at the points: `out[f][p]`; `NaN` inside the body.
    pub fn eval(&self, points: &[Cx<f64>]) -> Result<Vec<Vec<Cx<f64>>>> {
        let nf = self.coef_h.len();
        let two_pi_i = Cx::new(0.0, 2.0 * PI);
        // made here, outside the parallel loop (see `panels`)
        let _ = self.panels();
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
                let (jb, best) = nearest_node(&self.x, p);
                let sp = self.dy[jb].abs();
                if 2.0 * PI * best / sp >= 40.0 {
                    let mut den = Cx::zero();
                    let mut num = vec![Cx::zero(); nf];
                    for (j, (y, d)) in self.x.iter().zip(&self.dy).enumerate() {
                        let c = d.quot(*y - p);
                        den += c;
                        for f in 0..nf {
                            num[f] += (self.h[f][j] - self.h_inf[f]) * c;
                        }
                    }
                    if den.im > PI {
                        return Ok(vec![Cx::new(f64::NAN, f64::NAN); nf]);
                    }
                    let den = den - two_pi_i;
                    return Ok((0..nf).map(|f| self.h_inf[f] + num[f].quot(den)).collect());
                }
                let (sg, y0, dy0) = self.nearest(p, jb);
                let r = p - y0;
                if self.touches(r, y0, dy0) {
                    return Ok(self.coef_h.iter().map(|c| trig(c, sg)[0]).collect());
                }
                // outward normal of a counter-clockwise curve: -i x'
                if r.dot(-dy0.mul_i()) < 0.0 {
                    return Ok(vec![Cx::new(f64::NAN, f64::NAN); nf]);
                }
                Ok(self.near(p))
            })
            .collect::<Result<_>>()?;
        Ok((0..nf)
            .map(|f| per_point.iter().map(|v| v[f]).collect())
            .collect())
    }

    /// A point of the fluid near the curve: Gauss–Legendre on the far panels, Helsing–Ojala on
    /// the near ones, the branch of the logarithms fixed by the winding number.
    /// Whether `p - y0 = r` (`y0` the nearest curve point, `dy0` the tangent there) puts `p`
    /// on the curve, where [`Self::eval`] returns the data's interpolant instead of the
    /// integral.
    fn touches(&self, r: Cx<f64>, y0: Cx<f64>, dy0: Cx<f64>) -> bool {
        r.abs() <= 1e-14 * dy0.abs().max(y0.abs())
    }

    /// For each point, whether it lies on the curve ([`Self::eval`] returns the boundary
    /// data's interpolant there, not `h_inf` plus the Cauchy integral).
    pub fn on_curve(&self, points: &[Cx<f64>]) -> Vec<bool> {
        points
            .iter()
            .map(|&p| {
                if !(p.re.is_finite() && p.im.is_finite()) {
                    return false;
                }
                let (jb, best) = nearest_node(&self.x, p);
                if 2.0 * PI * best / self.dy[jb].abs() >= 40.0 {
                    return false;
                }
                let (_, y0, dy0) = self.nearest(p, jb);
                self.touches(p - y0, y0, dy0)
            })
            .collect()
    }

    fn near(&self, p: Cx<f64>) -> Vec<Cx<f64>> {
        let nf = self.coef_h.len();
        let mut sum = vec![Cx::zero(); nf];
        let mut wind = Cx::zero();
        let mut closest: Option<(f64, Vec<Cx<f64>>)> = None;
        for pn in self.panels() {
            let t0 = (p - pn.mid).quot(pn.half);
            if t0.abs() >= 1.6 {
                for j in 0..GL {
                    let c = pn.dy[j].quot(pn.y[j] - p);
                    wind += c;
                    for f in 0..nf {
                        sum[f] += pn.h[f][j] * c;
                    }
                }
                continue;
            }
            let (ints, at_t0, p0) = helsing_ojala(pn, t0);
            wind += p0;
            for f in 0..nf {
                sum[f] += ints[f];
            }
            if closest.as_ref().map_or(true, |(d, _)| t0.abs() < *d) {
                closest = Some((t0.abs(), at_t0));
            }
        }
        // outside, the total winding is zero: a logarithm on the wrong branch adds 2 pi i m
        // times the (interpolated) value at the point
        let m = (wind.im / (2.0 * PI)).round();
        if m != 0.0 {
            if let Some((_, at)) = closest {
                for f in 0..nf {
                    sum[f] = sum[f] - at[f] * Cx::new(0.0, 2.0 * PI * m);
                }
            }
        }
        let two_pi_i = Cx::new(0.0, 2.0 * PI);
        (0..nf)
            .map(|f| self.h_inf[f] - sum[f].quot(two_pi_i))
            .collect()
    }
}

/// The panel's Cauchy integrals `\int h(y) / (y - p) dy` of each function by the exact integral
/// of the degree-15 interpolant in the panel's variable `t` (target `t0`), the interpolants'
/// values at `t0`, and `p_0` (principal logarithm).
fn helsing_ojala(pn: &Panel, t0: Cx<f64>) -> (Vec<Cx<f64>>, Vec<Cx<f64>>, Cx<f64>) {
    let t: Vec<Cx<f64>> = pn.y.iter().map(|y| (*y - pn.mid).quot(pn.half)).collect();
    // moments p_k = \int_{-1}^{1} t^k / (t - t0) dt
    let mut mom = [Cx::zero(); GL];
    mom[0] = complex_log((Cx::real(1.0) - t0).quot(Cx::real(-1.0) - t0));
    for k in 0..GL - 1 {
        let odd = if k % 2 == 0 {
            2.0 / (k + 1) as f64
        } else {
            0.0
        };
        mom[k + 1] = t0 * mom[k] + Cx::real(odd);
    }
    // Vandermonde V c = h (column k: t^k), solved by Gaussian elimination with pivoting
    let mut a = vec![Cx::zero(); GL * GL];
    for (j, tj) in t.iter().enumerate() {
        let mut pw = Cx::real(1.0);
        for k in 0..GL {
            a[j * GL + k] = pw;
            pw = pw * *tj;
        }
    }
    let rhs: Vec<Vec<Cx<f64>>> = pn.h.iter().map(|v| v.to_vec()).collect();
    let coef = solve_complex(a, rhs);
    let mut ints = Vec::with_capacity(coef.len());
    let mut at = Vec::with_capacity(coef.len());
    for c in &coef {
        let mut acc = Cx::zero();
        let mut val = Cx::zero();
        let mut pw = Cx::real(1.0);
        for k in 0..GL {
            acc += c[k] * mom[k];
            val += c[k] * pw;
            pw = pw * t0;
        }
        ints.push(acc);
        at.push(val);
    }
    (ints, at, mom[0])
}

/// Solves the dense complex system `a x = b_r` (row-major `a`, `GL x GL`) for each right-hand
/// side by Gaussian elimination with partial pivoting.
fn solve_complex(mut a: Vec<Cx<f64>>, mut b: Vec<Vec<Cx<f64>>>) -> Vec<Vec<Cx<f64>>> {
    let n = GL;
    for col in 0..n {
        let piv = (col..n)
            .max_by(|&i, &j| a[i * n + col].abs().total_cmp(&a[j * n + col].abs()))
            .unwrap_or(col);
        if piv != col {
            for k in 0..n {
                a.swap(col * n + k, piv * n + k);
            }
            for r in b.iter_mut() {
                r.swap(col, piv);
            }
        }
        let d = a[col * n + col];
        if d.abs() == 0.0 {
            continue;
        }
        for i in col + 1..n {
            let f = a[i * n + col].quot(d);
            if f.abs() == 0.0 {
                continue;
            }
            for k in col..n {
                let v = a[col * n + k];
                a[i * n + k] = a[i * n + k] - f * v;
            }
            for r in b.iter_mut() {
                let v = r[col];
                r[i] = r[i] - f * v;
            }
        }
    }
    for r in b.iter_mut() {
        for i in (0..n).rev() {
            let mut acc = r[i];
            for k in i + 1..n {
                acc = acc - a[i * n + k] * r[k];
            }
            r[i] = acc.quot(a[i * n + i]);
        }
    }
    b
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
        for d in [1.0, 1e-1, 1e-2, 1e-3, 1e-4, 1e-6, 1e-9] {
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
