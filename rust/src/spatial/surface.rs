//! Star-shaped surfaces of the 3-D families.
//!
//! - [`Spherical`]: `r = 1 + eps sum_j s_j Y_{l_j m_j}(theta, phi)`, the 3-D analogue of the
//!   Mason–Burdick family; admissible while `min r > 0`. Uniform density: the body frame's
//!   origin is the centre of mass `c = (1/V) int r^4 e_r / 4 dOmega`, `V = int r^3 / 3 dOmega`.
//! - [`EllipsoidSurface`]: `r = (sin^2 theta cos^2 phi / a^2 + sin^2 theta sin^2 phi / b^2 +
//!   cos^2 theta / c^2)^(-1/2)`.

use super::harmonics::{legendre, real_harmonics};
use super::sensitivity::Varying;
use super::star::Star;
use crate::error::{Error, Result};
use crate::limits::{MAX_MODES_3D, MAX_MODE_DEGREE_3D};
use crate::quadrature::legendre::gauss_legendre;

/// A near-spherical surface `r = 1 + eps sum_j s_j Y_{l_j m_j}`.
#[derive(Clone, Debug)]
pub struct Spherical {
    /// `(l_j, m_j)`.
    pub modes: Vec<(usize, i64)>,
    /// `eps s_j`.
    pub amplitudes: Vec<f64>,
    /// The family's `eps` (the shape parameters are the `s_j`).
    pub eps: f64,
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
            if l < 0 || l as usize > MAX_MODE_DEGREE_3D || m.unsigned_abs() > l as u64 {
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
            eps,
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
        let (mut v, mut c, mut io) = (0.0, [0.0; 3], [[0.0; 3]; 3]);
        for (e, th, ph, dw) in self.quadrature() {
            let r = self.radius(th, ph).0;
            v += dw * r.powi(3) / 3.0;
            for i in 0..3 {
                c[i] += dw * r.powi(4) / 4.0 * e[i];
                for j in 0..3 {
                    let d = if i == j { 1.0 } else { 0.0 };
                    io[i][j] += dw * r.powi(5) / 5.0 * (d - e[i] * e[j]);
                }
            }
        }
        centre_inertia(v, c, &io)
    }
}

/// `(V, c = C / V, I_C = I_O / V - (|c|^2 1 - c c^T))` from the integrals `V`, `C`, `I_O`.
fn centre_inertia(v: f64, c: [f64; 3], io: &[[f64; 3]; 3]) -> (f64, [f64; 3], [[f64; 3]; 3]) {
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

/// How the centre of mass and the inertia move with the `s_j`.
#[derive(Clone, Debug)]
pub struct MomentJet {
    /// `dc / ds_i`.
    pub dc: Vec<[f64; 3]>,
    /// `d^2 c / ds_i ds_j`, `[i][j]`.
    pub d2c: Vec<Vec<[f64; 3]>>,
    /// `dI_C / ds_i` of the unit-mass inertia about the centre of mass.
    pub di: Vec<[[f64; 3]; 3]>,
    /// The volume, centre and unit-mass inertia themselves ([`Spherical::moments`]).
    pub moments: (f64, [f64; 3], [[f64; 3]; 3]),
}

impl Spherical {
    /// The centre's first and second derivatives and the inertia's first, with
    /// `V = int r^3 / 3`, `C = int r^4 e_r / 4`, `I_O = int r^5 (1 - e_r e_r^T) / 5` over
    /// `dOmega` and `dr_i = eps Y_i`: `c = C / V`,
    /// `V dc_i = dC_i - c dV_i`,
    /// `V d^2c_ij = d^2C_ij - dc_i dV_j - dc_j dV_i - c d^2V_ij`,
    /// `dI_C,i = dI_O,i / V - I_O dV_i / V^2 - (2 c . dc_i 1 - dc_i c^T - c dc_i^T)`;
    /// Gauss–Legendre exact for the degree `5 lmax + 2` as [`Spherical::moments`].
    pub fn moment_jet(&self) -> MomentJet {
        let n = self.modes.len();
        let (mut v, mut c, mut io) = (0.0, [0.0; 3], [[0.0; 3]; 3]);
        let (mut dv, mut dcn, mut dio) = (vec![0.0; n], vec![[0.0; 3]; n], vec![[[0.0; 3]; 3]; n]);
        let (mut d2v, mut d2cn) = (vec![vec![0.0; n]; n], vec![vec![[0.0; 3]; n]; n]);
        for (e, th, ph, dw) in self.quadrature() {
            let r = self.radius(th, ph).0;
            let proj = |i: usize, j: usize| if i == j { 1.0 } else { 0.0 } - e[i] * e[j];
            v += dw * r.powi(3) / 3.0;
            let dr: Vec<f64> = (0..n)
                .map(|i| self.radius_derivative(th, ph, i).0)
                .collect();
            for a in 0..3 {
                c[a] += dw * r.powi(4) / 4.0 * e[a];
                for b in 0..3 {
                    io[a][b] += dw * r.powi(5) / 5.0 * proj(a, b);
                }
            }
            for i in 0..n {
                dv[i] += dw * r * r * dr[i];
                for a in 0..3 {
                    dcn[i][a] += dw * r.powi(3) * dr[i] * e[a];
                    for b in 0..3 {
                        dio[i][a][b] += dw * r.powi(4) * dr[i] * proj(a, b);
                    }
                }
                for j in 0..n {
                    d2v[i][j] += dw * 2.0 * r * dr[i] * dr[j];
                    for a in 0..3 {
                        d2cn[i][j][a] += dw * 3.0 * r * r * dr[i] * dr[j] * e[a];
                    }
                }
            }
        }
        let moments = centre_inertia(v, c, &io);
        let c: [f64; 3] = c.map(|x| x / v);
        let dc: Vec<[f64; 3]> = (0..n)
            .map(|i| std::array::from_fn(|a| (dcn[i][a] - c[a] * dv[i]) / v))
            .collect();
        let d2c = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        std::array::from_fn(|a| {
                            (d2cn[i][j][a] - dc[i][a] * dv[j] - dc[j][a] * dv[i] - c[a] * d2v[i][j])
                                / v
                        })
                    })
                    .collect()
            })
            .collect();
        let di = (0..n)
            .map(|i| {
                let cdc = c[0] * dc[i][0] + c[1] * dc[i][1] + c[2] * dc[i][2];
                std::array::from_fn(|a| {
                    std::array::from_fn(|b| {
                        let d = if a == b { 1.0 } else { 0.0 };
                        dio[i][a][b] / v
                            - io[a][b] * dv[i] / (v * v)
                            - (2.0 * cdc * d - dc[i][a] * c[b] - c[a] * dc[i][b])
                    })
                })
            })
            .collect();
        MomentJet {
            dc,
            d2c,
            di,
            moments,
        }
    }

    /// `d c / d s_j` of the centre of mass for each mode (per unit `s_j`, the family's `eps`
    /// included): [`MomentJet::dc`].
    pub fn centre_derivative(&self) -> Vec<[f64; 3]> {
        self.moment_jet().dc
    }

    /// The product Gauss–Legendre x equispaced grid exact for polynomials of degree
    /// `5 lmax + 2` on the sphere: `(e_r, theta, phi, weight)` per node.
    fn quadrature(&self) -> impl Iterator<Item = ([f64; 3], f64, f64, f64)> {
        let nt = (5 * self.lmax + 6) / 2 + 2;
        let nph = 2 * nt;
        let (xs, ws) = gauss_legendre(nt);
        xs.into_iter().zip(ws).flat_map(move |(x, w)| {
            let st = (1.0 - x * x).sqrt();
            (0..nph).map(move |k| {
                let ph = 2.0 * std::f64::consts::PI * k as f64 / nph as f64;
                let dw = w * 2.0 * std::f64::consts::PI / nph as f64;
                ([st * ph.cos(), st * ph.sin(), x], x.acos(), ph, dw)
            })
        })
    }
}

/// The Legendre table's length at the largest mode degree.
pub(super) const HALF: usize = (MAX_MODE_DEGREE_3D + 1) * (MAX_MODE_DEGREE_3D + 2) / 2;
/// The harmonics' table length at the largest mode degree.
pub(super) const FULL: usize = (MAX_MODE_DEGREE_3D + 1) * (MAX_MODE_DEGREE_3D + 1);

impl Star for Spherical {
    fn band(&self) -> usize {
        self.lmax
    }
    fn radius(&self, theta: f64, phi: f64) -> (f64, f64, f64) {
        let l = self.lmax;
        let n = (l + 1) * (l + 1);
        let half = (l + 1) * (l + 2) / 2;
        let (mut p, mut dp) = ([0.0; HALF], [0.0; HALF]);
        let (mut y, mut yt, mut yp) = ([0.0; FULL], [0.0; FULL], [0.0; FULL]);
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

/// `f = r^-2 = sin^2 theta g + cos^2 theta / c^2`, `g = cos^2 phi / a^2 + sin^2 phi / b^2`,
/// and its angular derivatives at one direction, with the direction's sines and cosines.
struct EllipsoidForm {
    st: f64,
    ct: f64,
    sp: f64,
    cp: f64,
    f: f64,
    ft: f64,
    fp: f64,
}

impl EllipsoidSurface {
    fn form(&self, theta: f64, phi: f64) -> EllipsoidForm {
        let [a, b, c] = self.axes;
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = phi.sin_cos();
        let g = cp * cp / (a * a) + sp * sp / (b * b);
        EllipsoidForm {
            st,
            ct,
            sp,
            cp,
            f: st * st * g + ct * ct / (c * c),
            ft: 2.0 * st * ct * (g - 1.0 / (c * c)),
            fp: st * st * 2.0 * sp * cp * (1.0 / (b * b) - 1.0 / (a * a)),
        }
    }
}

impl Star for EllipsoidSurface {
    fn radius(&self, theta: f64, phi: f64) -> (f64, f64, f64) {
        let EllipsoidForm { f, ft, fp, .. } = self.form(theta, phi);
        let r = 1.0 / f.sqrt();
        let k = -0.5 * r / f;
        (r, k * ft, k * fp)
    }
}

impl Varying for Spherical {
    /// The parameters are the `s_j`: `dr / ds_j = eps Y_j`.
    fn n_params(&self) -> usize {
        self.modes.len()
    }
    /// `|eps|`: a unit `s_j` moves the unit sphere's surface by `eps Y_j`.
    fn param_scale(&self) -> f64 {
        self.eps.abs()
    }
    fn radius_derivative(&self, theta: f64, phi: f64, j: usize) -> (f64, f64, f64) {
        let (l, m) = self.modes[j];
        let (y, yt, yp) = super::harmonics::single(l, m, theta, phi);
        (self.eps * y, self.eps * yt, self.eps * yp)
    }
    /// `r` is linear in the `s_j`: no second derivatives.
    fn radius_second_derivative(
        &self,
        _: f64,
        _: f64,
        _: usize,
        _: usize,
    ) -> Option<(f64, f64, f64)> {
        Some((0.0, 0.0, 0.0))
    }
}

impl Varying for EllipsoidSurface {
    /// The parameters are the semi-axes: with `r = f^(-1/2)`,
    /// `f = sin^2 theta (cos^2 phi / a^2 + sin^2 phi / b^2) + cos^2 theta / c^2`,
    /// `dr = -r^3 df / 2` and `d r_theta = -(3/2) r^2 dr f_theta - r^3 d f_theta / 2`
    /// (the same for `phi`).
    fn n_params(&self) -> usize {
        3
    }
    fn radius_derivative(&self, theta: f64, phi: f64, j: usize) -> (f64, f64, f64) {
        let [a, b, c] = self.axes;
        let EllipsoidForm {
            st,
            ct,
            sp,
            cp,
            f,
            ft,
            fp,
        } = self.form(theta, phi);
        // d/d(axis j) of g, 1/c^2 and 1/b^2 - 1/a^2
        let (dg, dic2, dba) = match j {
            0 => (-2.0 * cp * cp / a.powi(3), 0.0, 2.0 / a.powi(3)),
            1 => (-2.0 * sp * sp / b.powi(3), 0.0, -2.0 / b.powi(3)),
            _ => (0.0, -2.0 / c.powi(3), 0.0),
        };
        let df = st * st * dg + ct * ct * dic2;
        let dft = 2.0 * st * ct * (dg - dic2);
        let dfp = st * st * 2.0 * sp * cp * dba;
        let r = 1.0 / f.sqrt();
        let r3 = r * r * r;
        let dr = -0.5 * r3 * df;
        let d = |fx: f64, dfx: f64| -1.5 * r * r * dr * fx - 0.5 * r3 * dfx;
        (dr, d(ft, dft), d(fp, dfp))
    }
    /// With `u = (1/a^2, 1/b^2, 1/c^2)` the form is linear in `u`: `f = w . u`,
    /// `f_theta = w_theta . u`, `f_phi = w_phi . u`, `du_k = -2 / a_k^3`,
    /// `d^2 u_k = 6 / a_k^4`; then `r = G_0(f)`, `r_theta = G_1(f) f_theta` with
    /// `G_0 = f^-1/2`, `G_1 = -f^-3/2 / 2`, differentiated twice by the chain rule.
    fn radius_second_derivative(
        &self,
        theta: f64,
        phi: f64,
        i: usize,
        j: usize,
    ) -> Option<(f64, f64, f64)> {
        let EllipsoidForm {
            st,
            ct,
            sp,
            cp,
            f,
            ft,
            fp,
        } = self.form(theta, phi);
        let w = [st * st * cp * cp, st * st * sp * sp, ct * ct];
        let wt = [
            2.0 * st * ct * cp * cp,
            2.0 * st * ct * sp * sp,
            -2.0 * st * ct,
        ];
        let wp = [-2.0 * st * st * sp * cp, 2.0 * st * st * sp * cp, 0.0];
        let a = self.axes;
        let du = |k: usize| -2.0 / a[k].powi(3);
        let d2u = |k: usize| {
            if i == j && k == i {
                6.0 / a[k].powi(4)
            } else {
                0.0
            }
        };
        let (dfi, dfj, d2f) = (w[i] * du(i), w[j] * du(j), w[i] * d2u(i));
        let g1 = -0.5 * f.powf(-1.5);
        let (g0p, g0pp) = (g1, 0.75 * f.powf(-2.5));
        let (g1p, g1pp) = (0.75 * f.powf(-2.5), -1.875 * f.powf(-3.5));
        let d2r = g0pp * dfi * dfj + g0p * d2f;
        let second = |fx: f64, wx: &[f64; 3]| {
            let (dxi, dxj, d2x) = (wx[i] * du(i), wx[j] * du(j), wx[i] * d2u(i));
            g1pp * dfi * dfj * fx + g1p * (d2f * fx + dfi * dxj + dfj * dxi) + g1 * d2x
        };
        Some((d2r, second(ft, &wt), second(fp, &wp)))
    }
}
