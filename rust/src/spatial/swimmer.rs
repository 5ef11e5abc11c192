//! A deforming body in a 3-D ideal fluid: the locked mass matrix, the local connection and the
//! motion along a stroke \[ZC, §§ 3–4\] on SE(3).
//!
//! Body + fluid kinetic energy `T = (1/2) xi^T M_r xi + xi^T N s' + (1/2) s'^T M_d s'` with
//! `xi = (V, Omega)` in the body frame. The body has uniform density, its frame's origin is
//! its centre of mass and its own angular momentum of deformation is left out (as for the
//! planar radial family), so the body adds `diag(M, M, M, I(s))` to `M_r` and nothing to `N`;
//! the fluid adds its form over the rigid and the shape Neumann data. For the near-spherical
//! family the shape data of `s_j` are `(eps Y_j e_r - dc/ds_j) . n` (the boundary's velocity in
//! the body frame); a volume change is allowed (in 3-D a source has finite energy).
//!
//! The body-frame impulse `mu = M_r xi + N s'` obeys Kirchhoff's equations
//! ([`super::rigid::coadjoint`]) for any shape motion, so the spatial impulse is conserved and
//! `xi = -A s' + M_r^-1 mu` with the local connection `A = M_r^-1 N`. Along a periodic stroke
//! `A(s(t))` and `M_r^-1(s(t))` are trigonometric interpolants in `t`
//! ([`crate::quadrature::periodic`]), sampled until their estimate meets the tolerance; the
//! motion is then integrated by the Gauss method ([`super::gauss`]), which keeps `|P|^2`,
//! `P . Pi` and `|q|^2` to rounding.

use super::ellipsoid;
use super::gauss::{integrate, Options, Report};
use super::rigid::{dot, rate_with, spd_inverse, M6};
use super::sensitivity::Varying;
use super::star::{adaptive_form, Info, Node};
use super::surface::Spherical;
use crate::error::{Error, Result};
use crate::gait::{Gait, Stroke};
use crate::quadrature::periodic;

/// A 3-D shape family.
#[derive(Clone, Debug)]
pub enum Family {
    /// Semi-axes `(a, b, c)` (Lamb's masses; mirror-symmetric, so `N = 0`).
    Ellipsoid,
    /// `r = 1 + eps sum s_j Y_{l_j m_j}`.
    Spherical {
        /// `(l_j, m_j)`.
        modes: Vec<(i64, i64)>,
        /// The amplitude scale.
        eps: f64,
    },
}

/// A 3-D swimmer: a family, the body's mass, the fluid's density, the solve's options.
#[derive(Clone, Debug)]
pub struct SpatialModel {
    /// The shape family.
    pub family: Family,
    /// Body mass.
    pub mass: f64,
    /// Fluid density.
    pub rho: f64,
    /// Relative tolerance of the mass matrices.
    pub tol: f64,
    /// The largest multipole degree.
    pub max_degree: usize,
}

/// The mass matrices at one shape.
#[derive(Clone, Debug)]
pub struct Locked {
    /// `M_r`, body + fluid.
    pub mass: M6,
    /// `M_r^-1`.
    pub inverse: M6,
    /// `N`, 6 rows of `n` (row-major).
    pub coupling: Vec<f64>,
    /// `A = M_r^-1 N`, 6 rows of `n`.
    pub connection: Vec<f64>,
    /// What the solve did (`None` for Lamb's closed form).
    pub info: Option<Info>,
}

impl SpatialModel {
    /// Shape parameters of the family.
    pub fn n_params(&self) -> usize {
        match &self.family {
            Family::Ellipsoid => 3,
            Family::Spherical { modes, .. } => modes.len(),
        }
    }

    /// `M_r`, `N`, `A` at `s`.
    pub fn locked(&self, s: &[f64]) -> Result<Locked> {
        let n = self.n_params();
        crate::error::require_len("s", s, n)?;
        let (mass, coupling, info) = match &self.family {
            Family::Ellipsoid => {
                let axes = ellipsoid::check_axes(s)?;
                let f = ellipsoid::added_mass(axes, self.rho);
                let b = ellipsoid::body_mass(axes, self.mass);
                let m = std::array::from_fn(|i| {
                    std::array::from_fn(|j| if i == j { f[i] + b[i] } else { 0.0 })
                });
                (m, vec![0.0; 6 * n], None)
            }
            Family::Spherical { modes, eps } => {
                let sf = Spherical::new(modes, *eps, s)?;
                let (_, c, inertia) = sf.moments();
                let dc = sf.centre_derivative();
                let data = shape_data(&sf, c, &dc);
                let k = 6 + n;
                let (f, info) =
                    adaptive_form(&sf, 8, self.max_degree, self.tol, k, self.rho, &data)?;
                let mut m: M6 = std::array::from_fn(|i| std::array::from_fn(|j| f[i * k + j]));
                for i in 0..3 {
                    m[i][i] += self.mass;
                    for j in 0..3 {
                        m[3 + i][3 + j] += self.mass * inertia[i][j];
                    }
                }
                let coupling = (0..6)
                    .flat_map(|i| (0..n).map(move |j| (i, j)))
                    .map(|(i, j)| f[i * k + 6 + j])
                    .collect();
                (m, coupling, Some(info))
            }
        };
        self.assemble(mass, coupling, info)
    }

    /// `M_r`, `M_r^-1`, `N` and `A = M_r^-1 N` from `M_r` and `N`.
    pub(super) fn assemble(
        &self,
        mass: M6,
        coupling: Vec<f64>,
        info: Option<Info>,
    ) -> Result<Locked> {
        let n = self.n_params();
        let inverse = spd_inverse(&mass, "the locked mass matrix")?;
        let mut connection = vec![0.0; 6 * n];
        for i in 0..6 {
            for j in 0..n {
                connection[i * n + j] = (0..6).map(|k| inverse[i][k] * coupling[k * n + j]).sum();
            }
        }
        Ok(Locked {
            mass,
            inverse,
            coupling,
            connection,
            info,
        })
    }
}

/// The Neumann data of the near-spherical family about its centre of mass `c`: the rigid
/// motions `N`, `(x - c) x N`, then each shape velocity `(eps Y_j e_r - dc_j) . N` (the
/// boundary's velocity in the body frame).
pub(super) fn shape_data<'a>(
    sf: &'a Spherical,
    c: [f64; 3],
    dc: &'a [[f64; 3]],
) -> impl Fn(&Node, &mut [f64]) + Sync + 'a {
    move |node: &Node, out: &mut [f64]| {
        let y = [node.x[0] - c[0], node.x[1] - c[1], node.x[2] - c[2]];
        out[..3].copy_from_slice(&node.n);
        out[3..6].copy_from_slice(&super::rigid::cross(y, node.n));
        let en = dot(node.x, node.n) / dot(node.x, node.x).sqrt();
        for (j, d) in dc.iter().enumerate() {
            let dr = sf.radius_derivative(node.theta, node.phi, j).0;
            out[6 + j] = dr * en - dot(*d, node.n);
        }
    }
}

/// Most samples per period of a stroke's tabulation.
pub const MAX_SAMPLES: usize = 256;

/// What a stroke's tabulation did: samples per period and the estimate.
#[derive(Clone, Copy, Debug)]
pub struct Tabulation {
    /// Samples per period.
    pub samples: usize,
    /// The interpolants' estimated relative error.
    pub estimate: f64,
}

/// The states along a stroke, the body velocities `xi` at the same times, the integrator's
/// report and the tabulation's.
pub type StrokeRun = (Vec<Vec<f64>>, Vec<[f64; 6]>, Report, Tabulation);

/// The motion under the periodic stroke `gait` from `y0 = (mu, q, X)` at the times `t_out`
/// (from 0, increasing).
pub fn simulate_stroke(
    model: &SpatialModel,
    gait: &Gait,
    y0: &[f64],
    t_out: &[f64],
    opts: Options,
) -> Result<StrokeRun> {
    let n = model.n_params();
    if gait.n_params() != n {
        return Err(Error::Input(format!(
            "the stroke has {} shape parameters; the family has {n}",
            gait.n_params()
        )));
    }
    let Some(period) = gait.period() else {
        return Err(Error::Input(
            "a 3-D stroke must be periodic (a Fourier gait)".into(),
        ));
    };
    let width = 6 * n + 36;
    let tab_tol = (0.1 * opts.rtol).max(10.0 * model.tol);
    let sample = |times: &[f64]| -> Result<Vec<f64>> {
        use rayon::prelude::*;
        let rows = times
            .par_iter()
            .map(|&t| -> Result<Vec<f64>> {
                crate::cancel::check()?;
                let (mut s, mut ds) = (vec![0.0; n], vec![0.0; n]);
                gait.eval(t, &mut s, &mut ds)?;
                let l = model
                    .locked(&s)
                    .map_err(|e| e.at(format!("the stroke at t = {t}")))?;
                let mut row = l.connection;
                row.extend(l.inverse.iter().flatten());
                Ok(row)
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(rows.concat())
    };
    // the connection relative to its largest entry, or to 1e-3 eps where it is smaller (a
    // connection that vanishes by symmetry is then held to 1e-3 eps tab_tol absolutely)
    let floor = match &model.family {
        Family::Ellipsoid => f64::INFINITY,
        Family::Spherical { eps, .. } => 1e-3 * eps.abs(),
    };
    let accept = |fit: &periodic::Periodic, samples: &[f64]| -> Option<f64> {
        let sa = periodic::largest(samples, width, 0..6 * n).max(floor);
        let sm = periodic::largest(samples, width, 6 * n..width);
        let e = fit
            .estimate(0..6 * n, sa)
            .max(fit.estimate(6 * n..width, sm));
        (e <= tab_tol).then_some(e)
    };
    let harmonics = match gait {
        Gait::Fourier { cos, mean, .. } => cos.len() / mean.len().max(1),
        Gait::Samples { .. } => 0,
    };
    let m0 = periodic::first_samples(harmonics.max(1), 16, MAX_SAMPLES);
    let Some((fit, estimate)) = periodic::adaptive(period, width, m0, MAX_SAMPLES, sample, accept)?
    else {
        return Err(Error::Solver(format!(
            "the stroke's connection could not be tabulated to {tab_tol:e} with {MAX_SAMPLES} \
             samples per period; relax rtol or solver_tol, or take a smoother stroke"
        )));
    };
    let tab = Tabulation {
        samples: fit.m,
        estimate,
    };
    let mut row = vec![0.0; width];
    let (mut s, mut ds) = (vec![0.0; n], vec![0.0; n]);
    let velocity =
        |t: f64, y: &[f64], row: &mut [f64], s: &mut [f64], ds: &mut [f64]| -> Result<[f64; 6]> {
            fit.eval(t, row);
            gait.eval(t, s, ds)?;
            let mut xi = [0.0; 6];
            for i in 0..6 {
                let a: f64 = (0..n).map(|j| row[i * n + j] * ds[j]).sum();
                let b: f64 = (0..6).map(|k| row[6 * n + 6 * i + k] * y[k]).sum();
                xi[i] = b - a;
            }
            Ok(xi)
        };
    let mut rhs = |t: f64, y: &[f64], dy: &mut [f64]| -> Result<()> {
        let xi = velocity(t, y, &mut row, &mut s, &mut ds)?;
        rate_with(y, &xi, dy);
        Ok(())
    };
    let h0 = period / 64.0;
    let (ys, rep) = integrate(&mut rhs, y0, t_out, h0, opts)?;
    let mut row = vec![0.0; width];
    let mut xis = Vec::with_capacity(ys.len());
    for (t, y) in t_out.iter().zip(&ys) {
        xis.push(velocity(*t, y, &mut row, &mut s, &mut ds)?);
    }
    Ok((ys, xis, rep, tab))
}
