//! Exact first shape derivatives of the 3-D swimmer's locked mass matrix, coupling and local
//! connection, and the connection's curvature.
//!
//! The fluid's form over the rigid and shape Neumann data moves as in [`super::sensitivity`];
//! its data move with the nodes and with the centre of mass: along `s_i` the rigid columns by
//! `dN` and `(dx - dc_i) x N + (x - c) x dN`, the shape column `j` by
//! `eps Y_j e_r . dN - d^2c_ji . N - dc_j . dN`. The body adds `M diag(1, 1, 1, I_C)` with
//! `dI_C` from [`super::surface::MomentJet`]. Then `dA_i = M_r^-1 (dN_i - dM_r,i A)`, and
//! the curvature `F_ij = d_i A_j - d_j A_i - [A_i, A_j]` with the se(3) bracket
//! `[(V1, W1), (V2, W2)] = (W1 x V2 - W2 x V1, W1 x W2)` \[ZC, § 4\].

use super::rigid::dot;
use super::rigid::{cross, M6};
use super::sensitivity::{adaptive_jacobian, Data, NodeTangent, Varying};
use super::star::Node;
use super::surface::Spherical;
use super::swimmer::{shape_data, Family, Locked, SpatialModel};
use crate::error::Result;

/// The locked data at one shape and their derivatives.
#[derive(Clone, Debug)]
pub struct LockedJet {
    /// `M_r`, `N`, `A` and what the solve did.
    pub locked: Locked,
    /// `dM_r / ds_i`.
    pub dmass: Vec<M6>,
    /// `dA / ds_i`, 6 rows of `n` (row-major) each.
    pub dconnection: Vec<Vec<f64>>,
}

impl SpatialModel {
    /// `M_r`, `N`, `A` at `s` and their exact first derivatives along every `s_i`.
    pub fn locked_jet(&self, s: &[f64]) -> Result<LockedJet> {
        let n = self.n_params();
        let (locked, dmass, dcoupling) = match &self.family {
            // mirror-symmetric: N = 0 at every shape, so A and its derivatives vanish
            Family::Ellipsoid => {
                let locked = self.locked(s)?;
                let axes = [s[0], s[1], s[2]];
                let f = super::ellipsoid::added_mass_jacobian(axes, self.rho);
                let dmass = (0..3)
                    .map(|i| {
                        let b = body_mass_jacobian(axes, self.mass, i);
                        std::array::from_fn(|a| {
                            std::array::from_fn(|c| if a == c { f[i][a] + b[a] } else { 0.0 })
                        })
                    })
                    .collect();
                (locked, dmass, vec![vec![0.0; 6 * n]; n])
            }
            Family::Spherical { modes, eps } => {
                let sf = Spherical::new(modes, *eps, s)?;
                self.spherical_jet(&sf)?
            }
        };
        let dconnection = (0..n)
            .map(|i| {
                (0..6 * n)
                    .map(|x| {
                        let (r, j) = (x / n, x % n);
                        (0..6)
                            .map(|k| {
                                let dm_a: f64 = (0..6)
                                    .map(|m| dmass[i][k][m] * locked.connection[m * n + j])
                                    .sum();
                                locked.inverse[r][k] * (dcoupling[i][k * n + j] - dm_a)
                            })
                            .sum()
                    })
                    .collect()
            })
            .collect();
        Ok(LockedJet {
            locked,
            dmass,
            dconnection,
        })
    }

    fn spherical_jet(&self, sf: &Spherical) -> Result<(Locked, Vec<M6>, Vec<Vec<f64>>)> {
        let n = self.n_params();
        let k = 6 + n;
        let jet = sf.moment_jet();
        let (_, c, inertia) = jet.moments;
        let (dc, d2c) = (&jet.dc, &jet.d2c);
        let data = shape_data(sf, c, dc);
        let tangent = |node: &Node, t: &NodeTangent, i: usize, out: &mut [f64]| {
            let y = std::array::from_fn(|a| node.x[a] - c[a]);
            let dy = std::array::from_fn(|a| t.x[a] - dc[i][a]);
            let (u, v) = (cross(dy, node.n), cross(y, t.n));
            out[..3].copy_from_slice(&t.n);
            for a in 0..3 {
                out[3 + a] = u[a] + v[a];
            }
            let len = dot(node.x, node.x).sqrt();
            let er_dn = dot(node.x, t.n) / len;
            for j in 0..n {
                let dr = sf.radius_derivative(node.theta, node.phi, j).0;
                out[6 + j] = dr * er_dn - dot(d2c[j][i], node.n) - dot(dc[j], t.n);
            }
        };
        let problem = Data {
            k,
            rho: self.rho,
            value: &data,
            tangent: &tangent,
        };
        let ((f, df), info) = adaptive_jacobian(sf, 8, self.max_degree, self.tol, &problem)?;
        let block = |f: &[f64], body: &dyn Fn(usize, usize) -> f64| -> (M6, Vec<f64>) {
            let m = std::array::from_fn(|a| std::array::from_fn(|b| f[a * k + b] + body(a, b)));
            let cpl = (0..6 * n).map(|x| f[(x / n) * k + 6 + x % n]).collect();
            (m, cpl)
        };
        let body = |a: usize, b: usize| match (a < 3, b < 3) {
            (true, true) if a == b => self.mass,
            (false, false) => self.mass * inertia[a - 3][b - 3],
            _ => 0.0,
        };
        let (mass, coupling) = block(&f, &body);
        let mut dmass = Vec::with_capacity(n);
        let mut dcoupling = Vec::with_capacity(n);
        for (i, d) in df.iter().enumerate() {
            let dbody = |a: usize, b: usize| {
                if a >= 3 && b >= 3 {
                    self.mass * jet.di[i][a - 3][b - 3]
                } else {
                    0.0
                }
            };
            let (m, cpl) = block(d, &dbody);
            dmass.push(m);
            dcoupling.push(cpl);
        }
        let locked = self.assemble(mass, coupling, Some(info))?;
        Ok((locked, dmass, dcoupling))
    }
}

/// `d/da_i` of the solid ellipsoid's `(M, M, M, I_x, I_y, I_z)`, `I_x = M (b^2 + c^2) / 5`.
fn body_mass_jacobian(axes: [f64; 3], mass: f64, i: usize) -> [f64; 6] {
    let mut out = [0.0; 6];
    for x in 0..3 {
        if x != i {
            out[3 + x] = mass * 2.0 * axes[i] / 5.0;
        }
    }
    out
}

/// The se(3) bracket of body velocities.
pub fn bracket(x: &[f64; 6], y: &[f64; 6]) -> [f64; 6] {
    let (v1, w1) = ([x[0], x[1], x[2]], [x[3], x[4], x[5]]);
    let (v2, w2) = ([y[0], y[1], y[2]], [y[3], y[4], y[5]]);
    let (a, b, c) = (cross(w1, v2), cross(w2, v1), cross(w1, w2));
    [a[0] - b[0], a[1] - b[1], a[2] - b[2], c[0], c[1], c[2]]
}

/// The curvature `F[c][i][j]` (6 x n x n, flattened) of the connection from a [`LockedJet`].
pub fn curvature(jet: &LockedJet, n: usize) -> Vec<f64> {
    let a = &jet.locked.connection;
    let col = |j: usize| -> [f64; 6] { std::array::from_fn(|r| a[r * n + j]) };
    let mut f = vec![0.0; 6 * n * n];
    for i in 0..n {
        for j in 0..n {
            let br = bracket(&col(i), &col(j));
            for c in 0..6 {
                let d = jet.dconnection[i][c * n + j] - jet.dconnection[j][c * n + i];
                f[(c * n + i) * n + j] = d - br[c];
            }
        }
    }
    f
}
