//! The flow at one instant, on the boundary: everything the pressure, the forces and the field
//! need, with its exact rate of change along a shape velocity.
//!
//! For the generalized velocities `q = (d1*', d2*', theta', s')` the body-frame potential is
//! `psi = sum_q u_q psi_q(x; s)`. At the `N` nodes `x_j = x(sigma_j; s)` of the boundary this
//! module returns, per field `q`, the boundary velocity `V_q`, the Neumann data times the speed
//! `V_q . (-i x')`, the boundary potential `psi_q` (its zero-flux part: the source part of a
//! field that changes the area vanishes on the boundary, see [`super::Monopole`]) and the net
//! flux, each with its derivative along a shape direction `ds` at fixed `sigma`. With `ds = s'`
//! these are the shape parts of `d/dt` at a fixed boundary parameter, which the unsteady
//! Bernoulli equation needs ([`crate::flow`] assembles the pressure).
//!
//! The derivatives are exact: the conformal family's potentials are Laurent polynomials in the
//! coefficients (dual numbers through [`super::spectral`]); the radial family's come from the
//! star Nyström system on dual numbers, differentiated implicitly (one LU, as in
//! [`super::implicit`]), the flux projection onto the equilibrium density included. A static
//! curve has no shape velocity.

use super::dense::DenseLu;
use super::{bie, spectral, star};
use crate::dual::Dual;
use crate::error::{Error, Result};
use crate::memory;
use crate::quadrature::grid::grid;
use crate::quadrature::polar::Polar;
use crate::scalar::{Cx, Scalar};
use crate::shape::conformal::ConformalMap;
use crate::shape::{BoundarySamples, Shape};
use std::f64::consts::PI;

/// Boundary data of the flow at one shape (see the module docs). Fields are indexed
/// `q = 0..3 + n`; arrays over nodes have length `N`.
#[derive(Clone, Debug)]
pub struct BoundaryFlow {
    /// Nodes `x(sigma_j)`, body frame, `sigma_j = 2 pi j / N`.
    pub x: Vec<Cx<f64>>,
    /// `dx/dsigma` at the nodes.
    pub dx: Vec<Cx<f64>>,
    /// `d x_j / dt` along `ds` (the nodes' own motion in the body frame).
    pub node_rate: Vec<Cx<f64>>,
    /// Boundary velocity `V_q(sigma_j)` of each unit generalized velocity.
    pub velocity: Vec<Vec<Cx<f64>>>,
    /// `V_q . (-i x')`: the Neumann data times the speed.
    pub data: Vec<Vec<f64>>,
    /// Its derivative along `ds`.
    pub ddata: Vec<Vec<f64>>,
    /// Boundary potential (zero-flux part) of each field.
    pub psi: Vec<Vec<f64>>,
    /// Its derivative along `ds` at fixed `sigma`.
    pub dpsi: Vec<Vec<f64>>,
    /// Net flux `\oint V_q . n ds` of each field.
    pub flux: Vec<f64>,
    /// Its derivative along `ds`.
    pub dflux: Vec<f64>,
    /// The equilibrium density at the nodes (per unit `sigma`, `\oint nu dsigma = 1`): the
    /// Neumann data of a unit source whose potential is constant on the body. The zero-flux part
    /// of field `q` has the data `data[q] - flux[q] nu`. Uniform for the conformal family;
    /// `None` for static curves (no field carries flux).
    pub equilibrium: Option<Vec<f64>>,
}

/// `s + eps ds`.
fn seed(s: &[f64], ds: &[f64]) -> Vec<Dual> {
    s.iter().zip(ds).map(|(&v, &d)| Dual { v, d }).collect()
}

fn parts(v: &[Dual]) -> (Vec<f64>, Vec<f64>) {
    (
        v.iter().map(|x| x.v).collect(),
        v.iter().map(|x| x.d).collect(),
    )
}

fn cparts(v: &[Cx<Dual>]) -> (Vec<Cx<f64>>, Vec<Cx<f64>>) {
    (
        v.iter().map(|x| Cx::new(x.re.v, x.im.v)).collect(),
        v.iter().map(|x| Cx::new(x.re.d, x.im.d)).collect(),
    )
}

/// Nodes, velocities, data and their rates from dual boundary samples.
fn geometry(b: &BoundarySamples<Dual>, ds: &[f64]) -> BoundaryFlow {
    let n = b.x.len();
    let mut fields: Vec<Vec<Cx<Dual>>> = vec![
        vec![Cx::real(Dual::one()); n],
        vec![Cx::i(); n],
        b.x.iter().map(|x| x.mul_i()).collect(),
    ];
    fields.extend(b.shape_velocity.iter().cloned());
    let (x, _) = cparts(&b.x);
    let (dx, _) = cparts(&b.dx);
    let mut node_rate = vec![Cx::zero(); n];
    for (k, v) in b.shape_velocity.iter().enumerate() {
        for (r, vj) in node_rate.iter_mut().zip(v) {
            *r += Cx::new(vj.re.v, vj.im.v).scale(ds[k]);
        }
    }
    let mut velocity = Vec::with_capacity(fields.len());
    let (mut data, mut ddata) = (Vec::new(), Vec::new());
    for f in &fields {
        velocity.push(cparts(f).0);
        let g: Vec<Dual> = f
            .iter()
            .zip(&b.dx)
            .map(|(v, d)| v.dot(-d.mul_i()))
            .collect();
        let (gv, gd) = parts(&g);
        data.push(gv);
        ddata.push(gd);
    }
    let nq = fields.len();
    BoundaryFlow {
        x,
        dx,
        node_rate,
        velocity,
        data,
        ddata,
        psi: vec![vec![0.0; n]; nq],
        dpsi: vec![vec![0.0; n]; nq],
        flux: vec![0.0; nq],
        dflux: vec![0.0; nq],
        equilibrium: None,
    }
}

/// The body's boundary as the fluid room sees it: boundary samples on dual numbers (values and
/// rates along a shape direction) and, where the family has one, the exact representation its
/// solver uses. Built from a shape by [`Boundary::of`]; everything after that is the fluid's.
/// (One closed curve; several bodies will be a list of these.)
#[derive(Clone, Debug)]
pub enum Boundary {
    /// The conformal family: its Laurent map (exact potentials).
    Laurent {
        /// Nodes, derivatives and shape velocities with their rates.
        samples: BoundarySamples<Dual>,
        /// The map on dual numbers.
        map: ConformalMap<Dual>,
    },
    /// A star-shaped boundary: its polar table (the star Nyström solve).
    Star {
        /// Nodes, derivatives and shape velocities with their rates.
        samples: BoundarySamples<Dual>,
        /// The polar table on dual numbers.
        polar: Polar<Dual>,
    },
    /// A smooth static curve (no shape velocity; the general Nyström solve).
    Curve {
        /// The samples.
        samples: BoundarySamples<f64>,
    },
}

impl Boundary {
    /// The boundary of the family `shape` at shape `s` on `n` nodes, with rates along `ds`
    /// (length `n_params`). Curves with corners are refused (the velocity is singular there).
    pub fn of(shape: &Shape, s: &[f64], ds: &[f64], n: usize) -> Result<Boundary> {
        shape.validate(s)?;
        let np = shape.n_params();
        if ds.len() != np {
            return Err(Error::Input(format!(
                "the shape velocity has {} entries, expected {np}",
                ds.len()
            )));
        }
        crate::error::require_finite("shape velocity", ds)?;
        if !(8..=crate::limits::MAX_BOUNDARY).contains(&n) || n % 2 != 0 {
            return Err(Error::Input(format!(
                "n={n} nodes must be even and between 8 and {}",
                crate::limits::MAX_BOUNDARY
            )));
        }
        let sd = seed(s, ds);
        Ok(match shape {
            Shape::Conformal(f) => Boundary::Laurent {
                samples: f.samples_t(&sd, n),
                map: ConformalMap::new(&sd, f.normalize_area),
            },
            Shape::Radial(f) => Boundary::Star {
                samples: f.samples_t(&sd, n),
                polar: Polar::of_radial(f, &sd, &*grid(n)?),
            },
            Shape::Curve(c) if c.corners() > 0 => {
                return Err(Error::Input(
                    "the flow of a curve with corners is not evaluated: the velocity is \
                     singular at a corner (give a smooth curve)"
                        .into(),
                ))
            }
            Shape::Curve(_) => Boundary::Curve {
                samples: shape.samples(s, n),
            },
        })
    }

    /// The number of nodes.
    pub fn nodes(&self) -> usize {
        match self {
            Boundary::Laurent { samples, .. } | Boundary::Star { samples, .. } => samples.x.len(),
            Boundary::Curve { samples } => samples.x.len(),
        }
    }
}

/// The boundary flow of the family `shape` at shape `s` on `n` nodes, with rates along `ds`:
/// [`Boundary::of`] then [`boundary_flow_of`].
/// The conformal family uses its exact Laurent potentials and the radial family the star
/// Nyström solve, whichever solver the swimmer's mass matrices use (the two agree to the
/// solver tolerance).
pub fn boundary_flow(shape: &Shape, s: &[f64], ds: &[f64], n: usize) -> Result<BoundaryFlow> {
    boundary_flow_of(&Boundary::of(shape, s, ds, n)?, ds)
}

/// The boundary flow of boundary data with rates along `ds` (the direction its dual parts
/// carry): potentials, fluxes and the equilibrium density, each with its rate.
pub fn boundary_flow_of(boundary: &Boundary, ds: &[f64]) -> Result<BoundaryFlow> {
    let n = boundary.nodes();
    // the Nyström paths hold dual kernels, a dual system and two LU factorisations
    let _mem = match boundary {
        Boundary::Laurent { .. } => None,
        _ => Some(memory::reserve(
            "the boundary flow",
            n,
            memory::nystrom_bytes(n, 32, 3 + ds.len()),
        )?),
    };
    match boundary {
        Boundary::Laurent { samples, map } => {
            let mut out = geometry(samples, ds);
            let g = spectral::neumann_coefficients(map);
            for q in 0..g.fields() {
                let c = g.field(q);
                let psi: Vec<Dual> = (0..n)
                    .map(|j| {
                        let sigma = 2.0 * PI * j as f64 / n as f64;
                        let mut acc = Dual::zero();
                        for (k, gk) in c.iter().enumerate().skip(1) {
                            let (cs, sn) = ((k as f64 * sigma).cos(), (k as f64 * sigma).sin());
                            // -2 Re(conj(g_k) e^{-i k sigma}) / k
                            acc -= (gk.re * Dual::from_f64(cs) - gk.im * Dual::from_f64(sn))
                                * Dual::from_f64(2.0 / k as f64);
                        }
                        acc
                    })
                    .collect();
                (out.psi[q], out.dpsi[q]) = parts(&psi);
                let fl = c[0].re * Dual::from_f64(2.0 * PI);
                (out.flux[q], out.dflux[q]) = (fl.v, fl.d);
            }
            out.equilibrium = Some(vec![1.0 / (2.0 * PI); n]);
            Ok(out)
        }
        Boundary::Star { samples, polar: p } => {
            let mut out = geometry(samples, ds);
            let gr = grid(n)?;
            let k = star::kernels(&gr, p)?;
            let data = p.data(&gr);
            let nq = data.len();
            let mut sys = star::level_system(&gr, &k, &data, 1, nq)?;
            let m = sys.m;
            let w = sys.w;
            let mut values = memory::zeros("the boundary flow", m * m, 0.0)?;
            for (v, d) in values.iter_mut().zip(&sys.matrix) {
                *v = d.v;
            }
            let lu = DenseLu::factor(values, m, "boundary integral equation")?;
            // flux projection onto the equilibrium density, on dual numbers
            let nu = equilibrium_dual(&sys.matrix, m, w)?;
            let rhs_nu = star::level_rhs(&k.lm, gr.kress_for(1), w, std::slice::from_ref(&nu));
            for q in 0..nq {
                let mut fl = Dual::zero();
                for d in &sys.data[q] {
                    fl += *d;
                }
                fl *= Dual::from_f64(w);
                (out.flux[q], out.dflux[q]) = (fl.v, fl.d);
                if q < 3 {
                    continue; // rigid fields carry no flux
                }
                for (r, o) in sys.rhs[q * m..(q + 1) * m].iter_mut().zip(&rhs_nu) {
                    *r -= fl * *o;
                }
            }
            for q in 0..nq {
                let rhs = &sys.rhs[q * m..(q + 1) * m];
                let mut v: Vec<f64> = rhs.iter().map(|r| r.v).collect();
                lu.solve(&mut v);
                // A d psi = d rhs - dA psi
                let mut d: Vec<f64> = rhs.iter().map(|r| r.d).collect();
                for j in 0..m {
                    for i in 0..m {
                        d[i] -= sys.matrix[j * m + i].d * v[j];
                    }
                }
                lu.solve(&mut d);
                out.psi[q] = v;
                out.dpsi[q] = d;
            }
            sys.data.clear();
            out.equilibrium = Some(nu.iter().map(|v| v.v).collect());
            Ok(out)
        }
        Boundary::Curve { samples: b } => {
            let bd = BoundarySamples::<Dual> {
                x: b.x
                    .iter()
                    .map(|x| Cx::new(Dual::from_f64(x.re), Dual::from_f64(x.im)))
                    .collect(),
                dx: b
                    .dx
                    .iter()
                    .map(|x| Cx::new(Dual::from_f64(x.re), Dual::from_f64(x.im)))
                    .collect(),
                ddx: vec![],
                shape_velocity: vec![],
                anchors: None,
            };
            let mut out = geometry(&bd, ds);
            let sol = bie::solve(b, &out.velocity, 1.0, true, false, faer::Par::Seq)?;
            for (q, p) in sol.psi.into_iter().enumerate() {
                out.psi[q] = p;
            }
            Ok(out)
        }
    }
}

/// The equilibrium density of the star system (`((1/2) I + K') nu = 0`, `w sum nu = 1`) with its
/// derivative, from the bordered system of [`star`] on dual numbers: one LU of the values,
/// `B d nu = -dB nu`.
fn equilibrium_dual(matrix: &[Dual], m: usize, w: f64) -> Result<Vec<Dual>> {
    let b = m + 1;
    let mut a = memory::zeros("the equilibrium density", b * b, 0.0)?;
    let mut da = memory::zeros("the equilibrium density", b * b, 0.0)?;
    for j in 0..m {
        for i in 0..m {
            let id = if i == j { 1.0 } else { 0.0 };
            a[j * b + i] = id - matrix[i * m + j].v;
            da[j * b + i] = -matrix[i * m + j].d;
        }
        a[j * b + m] = w;
        a[m * b + j] = 1.0;
    }
    let lu = DenseLu::factor(a, b, "equilibrium density")?;
    let mut v = vec![0.0; b];
    v[m] = 1.0;
    lu.solve(&mut v);
    let mut d = vec![0.0; b];
    for j in 0..b {
        for i in 0..b {
            d[i] -= da[j * b + i] * v[j];
        }
    }
    lu.solve(&mut d);
    Ok((0..m).map(|i| Dual { v: v[i], d: d[i] }).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::{Conformal, Radial};

    /// The exact rates against a central difference of the values along `ds`.
    fn rates_match_differences(sw: &Shape, s: &[f64], ds: &[f64], n: usize) {
        let f = boundary_flow(sw, s, ds, n).unwrap();
        let h = 1e-5;
        let at = |t: f64| {
            let st: Vec<f64> = s.iter().zip(ds).map(|(a, b)| a + t * b).collect();
            boundary_flow(sw, &st, ds, n).unwrap()
        };
        let (p, m) = (at(h), at(-h));
        for q in 0..f.psi.len() {
            for j in 0..n {
                let fd = (p.psi[q][j] - m.psi[q][j]) / (2.0 * h);
                assert!((fd - f.dpsi[q][j]).abs() < 1e-8, "psi q={q} j={j}");
                let fd = (p.data[q][j] - m.data[q][j]) / (2.0 * h);
                assert!((fd - f.ddata[q][j]).abs() < 1e-8, "data q={q} j={j}");
            }
            let fd = (p.flux[q] - m.flux[q]) / (2.0 * h);
            assert!((fd - f.dflux[q]).abs() < 1e-8, "flux q={q}");
        }
        // the flux is the integral of the data
        for q in 0..f.psi.len() {
            let w = 2.0 * PI / n as f64;
            let total: f64 = f.data[q].iter().sum::<f64>() * w;
            assert!((total - f.flux[q]).abs() < 1e-12, "q={q}");
        }
    }

    #[test]
    fn conformal_rates_are_the_derivatives_of_the_values() {
        let sw = Shape::Conformal(Conformal::new(2, false).unwrap());
        rates_match_differences(&sw, &[0.15, -0.05, 0.08, 0.04], &[0.3, 0.2, -0.4, 0.1], 64);
    }

    #[test]
    fn star_rates_are_the_derivatives_of_the_values() {
        let sw = Shape::Radial(Radial::mason_burdick(0.2).unwrap());
        rates_match_differences(&sw, &[0.4, -0.3, 0.2], &[0.5, 0.2, -0.3], 64);
    }
}
