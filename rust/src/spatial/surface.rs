//! Star-shaped surfaces of the 3-D families.
//!
//! - [`Spherical`]: `r = 1 + eps sum_j s_j Y_{l_j m_j}(theta, phi)`, the 3-D analogue of the
//!   Mason–Burdick family; admissible while `min r > 0`. Uniform density: the body frame's
//!   origin is the centre of mass `c = (1/V) int r^4 e_r / 4 dOmega`, `V = int r^3 / 3 dOmega`.
//! - [`EllipsoidSurface`]: `r = (sin^2 theta cos^2 phi / a^2 + sin^2 theta sin^2 phi / b^2 +
//!   cos^2 theta / c^2)^(-1/2)`.

use super::harmonics::{gauss_legendre, legendre, real_harmonics};
use super::star::Star;
use crate::error::{Error, Result};
use crate::limits::{MAX_MODES_3D, MAX_MODE_DEGREE_3D};

/// A near-spherical surface `r = 1 + eps sum_j s_j Y_{l_j m_j}`.
#[derive(Clone, Debug)]
pub struct Spherical {
    /// `(l_j, m_j)`.
    pub modes: Vec<(usize, i64)>,
    /// `eps s_j`.
    pub amplitudes: Vec<f64>,
    lmax: usize,
}

impl Spherical {
    /// The surface of modes `modes` with amplitudes `eps s`; checks the modes and `min r > 0`.
    pub fn new(modes: &[(i64, i64)], eps: f64, s: &[f64]) -> Result<Self> {
        if modes.len() > MAX_MODES_3D {
            return Err(Error::Input(format!(
                "{} modes; a near-spherical family has at most {MAX_MODES_3D}",
                modes.len()
            )));
        }
        if s.len() != modes.len() {
            return Err(Error::Input(format!(
                "s has {} entries; the family has {} modes",
                s.len(),
                modes.len()
            )));
        }
        let mut out = vec![];
        for &(l, m) in modes {
            if l < 0 || l as usize > MAX_MODE_DEGREE_3D || m.abs() > l {
                return Err(Error::Input(format!(
                    "mode (l={l}, m={m}) must have 0 <= l <= {MAX_MODE_DEGREE_3D} and |m| <= l"
                )));
            }
            out.push((l as usize, m));
        }
        crate::error::require_finite("s", s)?;
        crate::error::require_finite("eps", &[eps])?;
        let lmax = out.iter().map(|m| m.0).max().unwrap_or(0);
        let sf = Spherical {
            modes: out,
            amplitudes: s.iter().map(|v| eps * v).collect(),
            lmax,
        };
        let rmin = sf.min_radius();
        if !(rmin > 0.0) {
            return Err(Error::Shape(format!(
                "the near-spherical shape has min r = {rmin:.6} <= 0: not a star-shaped body \
                 (admissible while min r > 0)"
            )));
        }
        Ok(sf)
    }

    /// The volume and centre of mass (uniform density), by Gauss–Legendre on a grid that is
    /// exact for the polynomial integrands `r^3`, `r^4 e_r` of degree `4 lmax + 1`.
    pub fn volume_centre(&self) -> (f64, [f64; 3]) {
        let (v, c, _) = self.moments();
        (v, c)
    }

    /// The volume, the centre of mass and the inertia tensor of the uniform solid of unit mass
    /// about its centre of mass: `I_O = (1/V) int r^5 / 5 (1 - e_r e_r^T) dOmega`, then
    /// `I_C = I_O - (|c|^2 1 - c c^T)`; Gauss–Legendre exact for the degree `5 lmax + 2`.
    pub fn moments(&self) -> (f64, [f64; 3], [[f64; 3]; 3]) {
        let nt = (5 * self.lmax + 6) / 2 + 2;
        let nph = 2 * nt;
        let (xs, ws) = gauss_legendre(nt);
        let (mut v, mut c, mut io) = (0.0, [0.0; 3], [[0.0; 3]; 3]);
        for (x, w) in xs.iter().zip(&ws) {
            let s = (1.0 - x * x).sqrt();
            for k in 0..nph {
                let ph = 2.0 * std::f64::consts::PI * k as f64 / nph as f64;
                let r = self.radius(x.acos(), ph).0;
                let dw = w * 2.0 * std::f64::consts::PI / nph as f64;
                v += dw * r.powi(3) / 3.0;
                let e = [s * ph.cos(), s * ph.sin(), *x];
                for i in 0..3 {
                    c[i] += dw * r.powi(4) / 4.0 * e[i];
                    for j in 0..3 {
                        let d = if i == j { 1.0 } else { 0.0 };
                        io[i][j] += dw * r.powi(5) / 5.0 * (d - e[i] * e[j]);
                    }
                }
            }
        }
        let c = [c[0] / v, c[1] / v, c[2] / v];
        let cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        let inertia = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let d = if i == j { 1.0 } else { 0.0 };
                io[i][j] / v - (cc * d - c[i] * c[j])
            })
        });
        (v, c, inertia)
    }
}

impl Spherical {
    /// `d c / d s_j` of the centre of mass for each mode:
    /// `(int r^3 dr_j e_r dOmega - c int r^2 dr_j dOmega) / V` with `dr_j = eps Y_j`... per unit
    /// `s_j`; `eps` is the family's (the amplitudes are `eps s`).
    pub fn centre_derivative(&self, eps: f64) -> Vec<[f64; 3]> {
        let (v, c) = self.volume_centre();
        let nt = (4 * self.lmax + 6) / 2 + 2;
        let nph = 2 * nt;
        let (xs, ws) = gauss_legendre(nt);
        let n = (self.lmax + 1) * (self.lmax + 1);
        let half = (self.lmax + 1) * (self.lmax + 2) / 2;
        let (mut p, mut dp) = (vec![0.0; half], vec![0.0; half]);
        let (mut y, mut yt, mut yp) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut out = vec![[0.0; 3]; self.modes.len()];
        let mut dv = vec![0.0; self.modes.len()];
        for (x, w) in xs.iter().zip(&ws) {
            let s = (1.0 - x * x).sqrt();
            legendre(self.lmax, *x, s, &mut p, &mut dp);
            for k in 0..nph {
                let ph = 2.0 * std::f64::consts::PI * k as f64 / nph as f64;
                real_harmonics(self.lmax, ph, &p, &dp, &mut y, &mut yt, &mut yp);
                let r = self.radius(x.acos(), ph).0;
                let dw = w * 2.0 * std::f64::consts::PI / nph as f64;
                let e = [s * ph.cos(), s * ph.sin(), *x];
                for (j, &(l, m)) in self.modes.iter().enumerate() {
                    let dr = eps * y[super::harmonics::index(l, m)];
                    dv[j] += dw * r * r * dr;
                    for i in 0..3 {
                        out[j][i] += dw * r.powi(3) * dr * e[i];
                    }
                }
            }
        }
        for j in 0..out.len() {
            for i in 0..3 {
                out[j][i] = (out[j][i] - c[i] * dv[j]) / v;
            }
        }
        out
    }
}

impl Star for Spherical {
    fn radius(&self, theta: f64, phi: f64) -> (f64, f64, f64) {
        let l = self.lmax;
        let n = (l + 1) * (l + 1);
        let half = (l + 1) * (l + 2) / 2;
        let (mut p, mut dp) = ([0.0; 325], [0.0; 325]);
        let (mut y, mut yt, mut yp) = ([0.0; 625], [0.0; 625], [0.0; 625]);
        legendre(l, theta.cos(), theta.sin(), &mut p[..half], &mut dp[..half]);
        real_harmonics(
            l,
            phi,
            &p[..half],
            &dp[..half],
            &mut y[..n],
            &mut yt[..n],
            &mut yp[..n],
        );
        let (mut r, mut rt, mut rp) = (1.0, 0.0, 0.0);
        for (&(l, m), a) in self.modes.iter().zip(&self.amplitudes) {
            let i = super::harmonics::index(l, m);
            r += a * y[i];
            rt += a * yt[i];
            rp += a * yp[i];
        }
        (r, rt, rp)
    }
}

/// An ellipsoid's surface as a star-shaped surface about its centre.
#[derive(Clone, Copy, Debug)]
pub struct EllipsoidSurface {
    /// Semi-axes along `x, y, z`.
    pub axes: [f64; 3],
}

impl Star for EllipsoidSurface {
    fn radius(&self, theta: f64, phi: f64) -> (f64, f64, f64) {
        let [a, b, c] = self.axes;
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = phi.sin_cos();
        let g = cp * cp / (a * a) + sp * sp / (b * b);
        let f = st * st * g + ct * ct / (c * c);
        let ft = 2.0 * st * ct * (g - 1.0 / (c * c));
        let fp = st * st * 2.0 * sp * cp * (1.0 / (b * b) - 1.0 / (a * a));
        let r = 1.0 / f.sqrt();
        let k = -0.5 * r / f;
        (r, k * ft, k * fp)
    }
}
