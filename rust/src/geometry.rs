//! Geometry of swimming: the curvature of the local connection.
//!
//! The paper's `F_ij = d_i A_j - d_j A_i - [A_i, A_j]` (section *Curvature of the connection*),
//! with `A_i` the column `i` of `A` read as an element `(v1, v2, w)` of se(2) and the matrix
//! commutator `[(v, w), (v', w')] = (w J v' - w' J v, 0)`, `J (v1, v2) = (-v2, v1)`. The shape
//! derivatives of `A` are exact ([`crate::mass::taylor`]).

use crate::error::Result;
use crate::model::Swimmer;

/// The curvature `F[c][i][j]` (3 x n x n, row-major) of the swimmer's connection at `s`
/// (section *Curvature of the connection*).
pub fn curvature(sw: &Swimmer, s: &[f64]) -> Result<Vec<f64>> {
    let n = sw.n_params();
    let t = crate::mass::rigid_taylor(sw, s, 1)?;
    let col = |i: usize| [t.a[(0, i)], t.a[(1, i)], t.a[(2, i)]];
    let mut f = vec![0.0; 3 * n * n];
    for i in 0..n {
        for j in 0..n {
            let br = bracket(&col(i), &col(j));
            for c in 0..3 {
                // d_i A_j - d_j A_i - [A_i, A_j]
                f[(c * n + i) * n + j] = t.da[i][(c, j)] - t.da[j][(c, i)] - br[c];
            }
        }
    }
    Ok(f)
}

/// The curvature `F[c][i][j]` (3 x n x n, row-major) from the connection `a` (3 x n, row-major)
/// and its derivatives `da[i]` (each 3 x n): `d_i A_j - d_j A_i - [A_i, A_j]`.
pub fn curvature_from(a: &[f64], da: &[Vec<f64>], n: usize) -> Vec<f64> {
    let col = |i: usize| [a[i], a[n + i], a[2 * n + i]];
    let mut f = vec![0.0; 3 * n * n];
    for i in 0..n {
        for j in 0..n {
            let br = bracket(&col(i), &col(j));
            for c in 0..3 {
                f[(c * n + i) * n + j] = da[i][c * n + j] - da[j][c * n + i] - br[c];
            }
        }
    }
    f
}

/// The curvature of an articulated chain's connection at `s` (3 x n x n, row-major).
pub fn chain_curvature(model: &crate::mass::chain::ChainModel, s: &[f64]) -> Result<Vec<f64>> {
    let (a, da) = model.connection_derivatives(s)?;
    Ok(curvature_from(&a, &da, model.n_params()))
}

/// The se(2) bracket in coordinates `(v1, v2, w)`.
pub fn bracket(x: &[f64; 3], y: &[f64; 3]) -> [f64; 3] {
    [-x[2] * y[1] + y[2] * x[1], x[2] * y[0] - y[2] * x[0], 0.0]
}
