//! The exterior Neumann problem on a closed triangulated surface by flat panels, with
//! Richardson extrapolation in the panel size and its error estimate.
//!
//! The polyhedron is the body. Outside it the potential of a rigid motion obeys Green's
//! identity on the surface, `phi(x) / 2 - ∫ phi dG/dn_y dS = - ∫ G dphi/dn dS` with
//! `G = 1 / (4 pi |x - y|)` and `n` out of the body. With `phi` constant on each flat panel,
//! collocation at the centroids `x_i` and the kernels integrated exactly over each panel
//! ([`super::panels`]), this is `(I / 2 - D) phi = - S g`, `D_ij = Omega_j(x_i) / 4 pi`,
//! `S_ij = ∫_j dS / (4 pi |x_i - y|)`, with the data `g = (n, x_c x n)` at the centroids.
//! The added mass is `M_kl = - rho sum_i phi_k,i g_l,i A_i` (symmetrised).
//!
//! The panels are refined within the same faces (each cut into four, [`super::mesh::refine`])
//! while they number at most `max_panels` (three levels at least); from each three successive
//! levels, the observed order `p = log2(|M_1 - M_0| / |M_2 - M_1|)` (for the last three it must
//! lie in `[1/2, 4]`) and Richardson's `M = M_2 + (M_2 - M_1) / (2^p - 1)`. The estimate is the
//! difference between the last two extrapolants (the error of the coarser), or with three
//! levels only the size of the last correction, `|M_2 - M_1| / (2^p - 1)` (the error of
//! `M_2`): both more than the error of the `M` returned.
//!
//! The surface must not pass through itself: no two faces sharing no vertex may cross (an
//! edge of one through the other), and from every panel's centroid, at every level, the rest
//! of the surface must subtend exactly `-2 pi`. The solve runs about the centroid in units of
//! `sqrt(area / 4 pi)`, so the estimate is the same wherever the body sits; the matrix is
//! then taken about the origin exactly.

use super::mesh::{refine, Mesh};
use super::panels::{frame, kernels, Panel};
use super::rigid::{cross, M6, V3};
use super::star::{difference, Info};
use crate::error::{Error, Result};
use crate::fluid::dense::{lu_solve_in_place, parallelism};
use crate::memory;
use rayon::prelude::*;
use std::f64::consts::PI;

/// Columns of the panel matrix computed in parallel between two Ctrl-C checks.
const BLOCK: usize = 64;

/// How far a centroid's solid angle may be from `-2 pi` (over `4 pi`) on a surface that does
/// not pass through itself: the exact formula leaves rounding only.
const ANGLE_TOL: f64 = 1e-6;

/// The 6x6 form `-rho sum_i phi_k,i g_l,i A_i` (row-major) on the panels `t` of refinement
/// `level` (panel `i` lies in face `i / 4^level`), with the check that no centroid sees the
/// surface under an angle other than `-2 pi`.
pub fn form(t: &[[V3; 3]], rho: f64, level: usize) -> Result<Vec<f64>> {
    let n = t.len();
    let frames: Vec<(V3, V3, f64)> = t.iter().map(frame).collect();
    let data: Vec<[f64; 6]> = frames
        .iter()
        .map(|(c, nn, _)| {
            let r = cross(*c, *nn);
            [nn[0], nn[1], nn[2], r[0], r[1], r[2]]
        })
        .collect();
    let _hold = memory::reserve_sized(
        "the panel solve",
        &format!("on {n} panels"),
        n.saturating_mul(n).saturating_mul(8) + n * (BLOCK + 8) * 16,
        "lower max_panels or give a coarser mesh",
    )?;
    let mut k = memory::mat("the panel matrix", n, n, |_, _| 0.0)?;
    let mut rhs = memory::mat("the panel data", n, 6, |_, _| 0.0)?;
    let mut angle = vec![0.0; n];
    for j0 in (0..n).step_by(BLOCK) {
        crate::cancel::check()?;
        let cols: Vec<(Vec<f64>, Vec<f64>)> = (j0..(j0 + BLOCK).min(n))
            .into_par_iter()
            .map(|j| {
                let mut d = vec![0.0; n];
                let mut s = vec![0.0; n];
                let panel = Panel::new(&t[j]);
                for (i, (c, _, _)) in frames.iter().enumerate() {
                    let (omega, single) = kernels(*c, &panel);
                    // the panel's own centroid is on its plane: no angle
                    d[i] = if i == j { 0.0 } else { omega / (4.0 * PI) };
                    s[i] = single / (4.0 * PI);
                }
                (d, s)
            })
            .collect();
        for (jj, (d, s)) in cols.iter().enumerate() {
            let j = j0 + jj;
            let g = data[j];
            for i in 0..n {
                k[(i, j)] = -d[i];
                angle[i] += d[i];
                for (l, gl) in g.iter().enumerate() {
                    rhs[(i, l)] -= s[i] * gl;
                }
            }
        }
    }
    if let Some(i) = (0..n).find(|&i| (angle[i] + 0.5).abs() > ANGLE_TOL) {
        return Err(Error::Shape(format!(
            "the surface passes through itself near face {}: the rest of it subtends {:.3} pi \
             from a point of the face, not -2 pi",
            i >> (2 * level),
            4.0 * angle[i]
        )));
    }
    for i in 0..n {
        k[(i, i)] += 0.5;
    }
    lu_solve_in_place(&mut k, &mut rhs, parallelism(n), "the panel solve")?;
    let mut out = vec![0.0; 36];
    for (i, ((_, _, a), g)) in frames.iter().zip(&data).enumerate() {
        for r in 0..6 {
            for c in 0..6 {
                out[r * 6 + c] -= rho * rhs[(i, r)] * g[c] * a;
            }
        }
    }
    if out.iter().any(|v| !v.is_finite()) {
        return Err(Error::Solver(format!(
            "the panel solve on {n} panels is not finite"
        )));
    }
    Ok(out)
}

/// Richardson's extrapolant of three successive levels `a, b, c` and the observed order
/// `p = log2(|b - a| / |c - b|)` in the Frobenius norm (the forms are about the centroid, so
/// the order is the same for the body turned or moved); infinite, and `c` itself, when
/// `c = b`.
fn extrapolate(a: &[f64], b: &[f64], c: &[f64]) -> (f64, Vec<f64>) {
    let diff = |x: &[f64], y: &[f64]| -> f64 {
        x.iter()
            .zip(y)
            .map(|(p, q)| (p - q) * (p - q))
            .sum::<f64>()
            .sqrt()
    };
    let (d1, d2) = (diff(b, a), diff(c, b));
    if d2 == 0.0 {
        return (f64::INFINITY, c.to_vec());
    }
    let p = (d1 / d2).log2();
    let w = 1.0 / (2f64.powf(p) - 1.0);
    (p, c.iter().zip(b).map(|(x, y)| x + w * (x - y)).collect())
}

/// The form `f` over twists about the centroid `c` taken about the origin: `Y^T f Y` with
/// `Y = [[I, -[c]x], [0, I]]` (a twist `(v, w)` about the origin is `(v + w x c, w)` about
/// `c`), symmetrised.
fn about_origin(f: &[f64], c: V3) -> [[f64; 6]; 6] {
    let mut y = [[0.0; 6]; 6];
    for (i, row) in y.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    let cx = [[0.0, -c[2], c[1]], [c[2], 0.0, -c[0]], [-c[1], c[0], 0.0]];
    for i in 0..3 {
        for j in 0..3 {
            y[i][3 + j] = -cx[i][j];
        }
    }
    let sym = |i: usize, j: usize| 0.5 * (f[i * 6 + j] + f[j * 6 + i]);
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let mut v = 0.0;
            for k in 0..6 {
                for l in 0..6 {
                    v += y[k][i] * sym(k, l) * y[l][j];
                }
            }
            v
        })
    })
}

/// What the extrapolated panel solve did: its report and the observed order `p`.
pub type PanelInfo = (Info, f64);

/// The 6x6 added mass about the coordinates' origin (module docs), or [`Error::Solver`] when
/// the estimate exceeds `tol`, fewer than three levels fit under `max_panels`, or the
/// observed order is outside `[1/2, 4]`.
pub fn added_mass(mesh: &Mesh, rho: f64, tol: f64, max_panels: usize) -> Result<(M6, PanelInfo)> {
    let (area, _, centroid) = mesh.moments();
    let len = (area / (4.0 * PI)).sqrt();
    // about the centroid in units of len: the estimate does not depend on the coordinates
    let scaled: Vec<[V3; 3]> = mesh
        .triangles()
        .iter()
        .map(|t| t.map(|p| std::array::from_fn(|k| (p[k] - centroid[k]) / len)))
        .collect();
    let m = scaled.len();
    let cap = crate::limits::MAX_PANELS;
    if 16 * m > max_panels {
        let advice = if 16 * m > cap {
            format!("give a mesh of at most {} faces", cap / 16)
        } else {
            format!("raise max_panels to {} (at most {cap})", 16 * m)
        };
        return Err(Error::Solver(format!(
            "the panel solve's error estimate needs the mesh's {m} faces refined twice \
             ({} panels), above max_panels={max_panels}; {advice}",
            16 * m
        )));
    }
    if let Some((i, j)) = mesh.crossing() {
        return Err(Error::Shape(format!(
            "the surface passes through itself: faces {i} and {j} cross"
        )));
    }
    let mut levels = vec![scaled];
    while levels[levels.len() - 1].len() * 4 <= max_panels {
        let next = refine(&levels[levels.len() - 1]);
        levels.push(next);
    }
    let mut forms: Vec<Vec<f64>> = vec![];
    let mut tried = vec![];
    for (l, t) in levels.iter().enumerate() {
        let f = form(t, 1.0, l)?;
        if let Some(prev) = forms.last() {
            tried.push((t.len(), difference(&f, prev, 6)));
        }
        forms.push(f);
    }
    let extrapolants: Vec<(f64, Vec<f64>)> = (2..forms.len())
        .map(|k| extrapolate(&forms[k - 2], &forms[k - 1], &forms[k]))
        .collect();
    let q = forms.len();
    let (order, best) = extrapolants[q - 3].clone();
    let finite = |f: &[f64]| f.iter().all(|v| v.is_finite());
    if !extrapolants.iter().all(|(_, f)| finite(f)) {
        return Err(Error::Solver(format!(
            "the panel solve's extrapolation is not finite (successive refinements differ by \
             {:?}): check the mesh",
            tried.iter().map(|t| t.1).collect::<Vec<_>>()
        )));
    }
    if order.is_finite() && !(0.5..=4.0).contains(&order) {
        return Err(Error::Solver(format!(
            "the panel solve does not converge regularly: successive refinements differ by \
             {:.3e} then {:.3e} (observed order {order:.2}, outside [0.5, 4]) up to {} panels; \
             raise max_panels (at most {}) or check the mesh",
            tried[q - 3].1,
            tried[q - 2].1,
            levels[q - 1].len(),
            crate::limits::MAX_PANELS
        )));
    }
    let estimate = if q >= 4 {
        difference(&best, &extrapolants[q - 4].1, 6)
    } else if order.is_finite() {
        tried[q - 2].1 / (2f64.powf(order) - 1.0)
    } else {
        0.0 // the last two levels agree exactly
    };
    let n = levels[q - 1].len();
    if estimate > tol {
        return Err(Error::Solver(format!(
            "the panel solve did not reach solver_tol={tol:e}: its estimate is {estimate:.3e} \
             on {n} panels (observed order {order:.2}); raise max_panels (at most {}), give a \
             coarser mesh, or relax solver_tol",
            crate::limits::MAX_PANELS
        )));
    }
    let pow = |i: usize| if i < 3 { len } else { len * len };
    let dimensional: Vec<f64> = (0..36)
        .map(|x| best[x] * rho * len * pow(x / 6) * pow(x % 6))
        .collect();
    let out = about_origin(&dimensional, centroid);
    if out.iter().flatten().any(|v| !v.is_finite()) {
        return Err(Error::Solver(format!(
            "the panel solve's added mass overflows a double (size {len:.3e}, fluid density \
             {rho:e})"
        )));
    }
    let info = Info {
        method: "panels",
        n,
        estimate,
        tol,
        tried,
    };
    Ok((out, (info, order)))
}
