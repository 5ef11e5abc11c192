//! The mass matrices of an articulated chain in the fluid.
//!
//! Every generalised velocity `(v_x, v_y, omega, s')` moves each link rigidly, so the fluid's
//! kinetic energy is `(1/2) V^T F^T M F V`: `F` the `(3K, 3 + n)` matrix of the links' rigid
//! motions about the body frame's origin ([`Poses::fields`]) and `M` the `(3K, 3K)` added mass of
//! the links where they are. With `interaction` `M` is the multiply connected exterior solve of
//! all links together ([`crate::fluid::bodies`]); without, it is block diagonal, each link's own
//! added mass (solved once in its own frame, error-controlled) moved to its pose: with `T_k` the
//! map from a rigid motion about the origin to one about the link's frame origin in its axes,
//! `M_k = T_k^T M_k^own T_k`. The body form is the links' masses and inertias through the same
//! kinematics ([`Chain::body_form`]).

use super::Rigid;
use crate::error::{Error, Result};
use crate::fluid::bodies::geometry::approaches;
use crate::fluid::bodies::refine::nearest;
use crate::fluid::bodies::{added_mass, added_mass_placed, Placed};
use crate::fluid::resolution::{check_tol, Resolution, SolverInfo};
use crate::scalar::Cx;
use crate::shape::chain::{Chain, Poses};
use std::sync::{Arc, OnceLock};

/// Nodes per link of the probe that checks where the links are.
const PROBE: usize = 128;

type Isolated = Arc<OnceLock<Result<(Vec<[f64; 9]>, SolverInfo)>>>;

/// A chain swimmer: the chain, the fluid and the solver's options.
#[derive(Clone, Debug)]
pub struct ChainModel {
    /// The links and the body frame.
    pub chain: Chain,
    /// Fluid density `rho >= 0`.
    pub rho: f64,
    /// Whether the links interact through the fluid (else each link's added mass is its own).
    pub interaction: bool,
    /// How the exterior solves choose their nodes.
    pub resolution: Resolution,
    /// Relative tolerance of the exterior solves.
    pub tol: f64,
    /// The smallest gap allowed between two links.
    pub margin: f64,
    isolated: Isolated,
}

impl ChainModel {
    /// Checks the options.
    pub fn new(
        chain: Chain,
        rho: f64,
        interaction: bool,
        resolution: Resolution,
        tol: f64,
        margin: f64,
    ) -> Result<Self> {
        let rho = crate::limits::scale("fluid_density", rho, true)?;
        let tol = check_tol(tol)?;
        if !(margin.is_finite() && margin >= 0.0) {
            return Err(Error::Input(format!(
                "margin={margin} must be finite and >= 0 (the smallest gap between two links)"
            )));
        }
        Ok(ChainModel {
            chain,
            rho,
            interaction,
            resolution,
            tol,
            margin,
            isolated: Arc::default(),
        })
    }

    /// Number of shape parameters.
    pub fn n_params(&self) -> usize {
        self.chain.n_params()
    }

    /// The links placed at `s`, after checking `s` and the gaps between the links.
    fn placed(&self, s: &[f64]) -> Result<(Poses, Vec<Placed<'_>>)> {
        self.chain.validate(s)?;
        let poses = self.chain.poses(s);
        let placed: Vec<Placed<'_>> = self
            .chain
            .links
            .iter()
            .enumerate()
            .map(|(k, l)| Placed {
                curve: &l.curve,
                at: poses.at[k],
                angle: poses.angle[k],
            })
            .collect();
        // a probe of 128 nodes per link places them; the closest pair's gap is then refined
        let probe: Vec<_> = placed.iter().map(|p| p.samples(PROBE)).collect();
        let refs: Vec<_> = probe.iter().collect();
        crate::fluid::bodies::geometry::check_disjoint(&refs, None).map_err(|e| match e {
            Error::Shape(m) => Error::Shape(format!(
                "at s={s:?}: {}",
                m.replace("bodies", "links").replace("body ", "link ")
            )),
            e => e,
        })?;
        let h = 2.0 * std::f64::consts::PI / PROBE as f64;
        for ap in approaches(&refs) {
            if ap.gap
                > self.margin
                    + 0.5 * h * (probe[ap.a].dx[ap.at_a].abs() + probe[ap.b].dx[ap.at_b].abs())
            {
                continue;
            }
            let (ta, tb) = (h * ap.at_a as f64, h * ap.at_b as f64);
            let (a, b) = (&placed[ap.a], &placed[ap.b]);
            let gap = match (a.samples_at(&[ta]), b.samples_at(&[tb])) {
                (Some(xa), Some(_)) => {
                    let t = nearest(b, xa.x[0], tb, h).map_or(tb, |r| r.0);
                    let yb = b.samples_at(&[t]).map_or(xa.x[0], |y| y.x[0]);
                    nearest(a, yb, ta, h).map_or(ap.gap, |r| r.1)
                }
                _ => ap.gap,
            };
            if gap < self.margin {
                return Err(Error::Shape(format!(
                    "links {} and {} are {gap:.3e} apart at s={s:?}, closer than the margin \
                     {:.3e}; keep the joint angles where the links stay apart (or lower \
                     margin=)",
                    ap.a, ap.b, self.margin
                )));
            }
        }
        Ok((poses, placed))
    }

    /// The `(3K, 3K)` added mass of the links at `s` about the body frame's origin.
    pub fn links_added_mass(&self, s: &[f64]) -> Result<(Vec<f64>, SolverInfo)> {
        let (poses, placed) = self.placed(s)?;
        if self.interaction {
            return added_mass_placed(&placed, None, self.rho, self.resolution, self.tol);
        }
        let (own, info) = self
            .isolated
            .get_or_init(|| {
                let mut worst: Option<SolverInfo> = None;
                let mut out = Vec::new();
                for l in &self.chain.links {
                    let (m, info) = added_mass(
                        std::slice::from_ref(&l.curve),
                        None,
                        self.rho,
                        self.resolution,
                        self.tol,
                    )?;
                    out.push(std::array::from_fn(|i| m[i]));
                    if worst.as_ref().map_or(true, |w| info.estimate > w.estimate) {
                        worst = Some(info);
                    }
                }
                Ok((out, worst.expect("a chain has links")))
            })
            .clone()?;
        let k_links = own.len();
        let d = 3 * k_links;
        let mut m = vec![0.0; d * d];
        for (k, own) in own.iter().enumerate() {
            let t = to_link(poses.at[k], poses.angle[k]);
            for a in 0..3 {
                for b in 0..3 {
                    let mut acc = 0.0;
                    for i in 0..3 {
                        for j in 0..3 {
                            acc += t[i][a] * own[3 * i + j] * t[j][b];
                        }
                    }
                    m[(3 * k + a) * d + 3 * k + b] = acc;
                }
            }
        }
        Ok((m, info))
    }

    /// The full kinetic-energy form (row-major `(3 + n)^2`), body plus fluid, at `s`.
    pub fn mass_form(&self, s: &[f64]) -> Result<(Vec<f64>, SolverInfo)> {
        let (m, info) = self.links_added_mass(s)?;
        let poses = self.chain.poses(s);
        let f = poses.fields();
        let (rows, d) = (3 * self.chain.links.len(), 3 + self.n_params());
        let mut out = self.chain.body_form(&poses);
        for a in 0..d {
            for b in 0..d {
                let mut acc = 0.0;
                for i in 0..rows {
                    let fi = f[i * d + a];
                    if fi == 0.0 {
                        continue;
                    }
                    for j in 0..rows {
                        acc += fi * m[i * rows + j] * f[j * d + b];
                    }
                }
                out[a * d + b] += acc;
            }
        }
        crate::error::require_finite_result("the chain's mass matrix", &out)?;
        Ok((out, info))
    }

    /// `M_r` and `N` at `s`, factored once.
    pub fn rigid(&self, s: &[f64]) -> Result<Rigid> {
        let (full, info) = self.mass_form(s)?;
        Rigid::new(&full, self.n_params(), info)
    }
}

/// `T` with `(u, w)_link = T (v, omega)`: the motion `v + i omega x` seen at the link frame's
/// origin `q`, in its axes rotated by `phi`: `u = e^{-i phi} (v + i omega q)`, `w = omega`.
fn to_link(q: Cx<f64>, phi: f64) -> [[f64; 3]; 3] {
    let (sn, cs) = phi.sin_cos();
    // R^T = [[cs, sn], [-sn, cs]]; i q = (-q_y, q_x)
    [
        [cs, sn, cs * -q.im + sn * q.re],
        [-sn, cs, -sn * -q.im + cs * q.re],
        [0.0, 0.0, 1.0],
    ]
}
