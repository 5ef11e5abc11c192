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
use crate::fluid::bodies::geometry::{approaches, check_disjoint};
use crate::fluid::bodies::pressure::BodiesMotion;
use crate::fluid::bodies::refine::nearest;
use crate::fluid::bodies::{
    added_mass, added_mass_derivatives, added_mass_placed, body_field_placed, body_flow_placed,
    body_forces_placed, Acceleration, AddedMassJets, BodyFlow, Motion, Noun, Pair, Placed,
};
use crate::fluid::implicit::RowJets;
use crate::fluid::resolution::{check_tol, Resolution, SolverInfo};
use crate::mass::taylor::RigidTaylor;
use crate::scalar::Cx;
use crate::shape::chain::{Chain, Poses};
use crate::shape::chain_series::PoseSeries;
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

    /// The same model held to another `solver_tol` (its cached solves are not shared).
    pub fn with_tol(&self, tol: f64) -> Result<Self> {
        let mut out = self.clone();
        out.tol = check_tol(tol)?;
        out.isolated = Arc::default();
        Ok(out)
    }

    /// Fails with [`Error::Shape`] unless `s` is admissible: the joint angles in range and
    /// every two links at least `margin` apart.
    pub fn check_shape(&self, s: &[f64]) -> Result<()> {
        self.placed(s).map(|_| ())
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
        check_disjoint(&refs, None, Noun::Link).map_err(|e| match e {
            Error::Shape(m) => Error::Shape(format!("at s={s:?}: {m}")),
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

    /// Each link's own added mass in its frame (solved once, cached), with the worst report.
    fn isolated(&self) -> Result<(Vec<[f64; 9]>, SolverInfo)> {
        self.isolated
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
            .clone()
    }

    /// The isolated links' `(3K, 3K)` added mass at the poses and its derivatives to `order`
    /// along the joints: `M_k = T_k^T M_k^own T_k`, `dM_k = dT_k^T M T_k + T_k^T M dT_k`, and
    /// the same product rule once more along each pair `a <= b` (the angles are linear in `s`).
    fn isolated_placed(&self, poses: &Poses, order: usize) -> Result<AddedMassJets> {
        let (own, info) = self.isolated()?;
        let (k_links, n) = (own.len(), self.n_params());
        let d = 3 * k_links;
        let mut m = vec![0.0; d * d];
        let mut dm = vec![vec![0.0; d * d]; if order >= 1 { n } else { 0 }];
        let pairs = upper_pairs(n, order);
        let mut dm2 = vec![vec![0.0; d * d]; pairs.len()];
        // link k's block: out[k, k] += L^T M_k^own R
        let sandwich =
            |out: &mut [f64], k: usize, l: &[[f64; 3]; 3], own: &[f64; 9], r: &[[f64; 3]; 3]| {
                let mut block = [0.0; 9];
                add_sandwich(&mut block, l.as_flattened(), own, r.as_flattened(), 3);
                for (a, row) in block.chunks_exact(3).enumerate() {
                    for (b, v) in row.iter().enumerate() {
                        out[(3 * k + a) * d + 3 * k + b] += v;
                    }
                }
            };
        for (k, own) in own.iter().enumerate() {
            let (q, phi) = (poses.at[k], poses.angle[k]);
            let t = to_link(q, phi);
            sandwich(&mut m, k, &t, own, &t);
            let dt: Vec<[[f64; 3]; 3]> = (0..dm.len())
                .map(|a| to_link_rate(q, phi, poses.d_at[k][a], poses.d_angle[k][a]))
                .collect();
            for (dm, dt) in dm.iter_mut().zip(&dt) {
                sandwich(dm, k, dt, own, &t);
                sandwich(dm, k, &t, own, dt);
            }
            for (dm2, &(a, b)) in dm2.iter_mut().zip(&pairs) {
                let jet = |i: usize| (poses.d_at[k][i], poses.d_angle[k][i]);
                let tab = to_link_second(q, phi, jet(a), jet(b), poses.dd_at[k][a * n + b]);
                for (l, r) in [(&tab, &t), (&dt[a], &dt[b]), (&dt[b], &dt[a]), (&t, &tab)] {
                    sandwich(dm2, k, l, own, r);
                }
            }
        }
        Ok((m, dm, dm2, info))
    }

    /// The `(3K, 3K)` added mass of the links at `s` about the body frame's origin.
    pub fn links_added_mass(&self, s: &[f64]) -> Result<(Vec<f64>, SolverInfo)> {
        let (poses, placed) = self.placed(s)?;
        self.links_added_mass_at(&poses, &placed)
    }

    /// [`Self::links_added_mass`] of links already placed ([`Self::placed`]).
    fn links_added_mass_at(
        &self,
        poses: &Poses,
        placed: &[Placed<'_>],
    ) -> Result<(Vec<f64>, SolverInfo)> {
        if self.interaction {
            return added_mass_placed(
                placed,
                None,
                self.rho,
                self.resolution,
                self.tol,
                Noun::Link,
            );
        }
        let (m, _, _, info) = self.isolated_placed(poses, 0)?;
        Ok((m, info))
    }

    /// The full kinetic-energy form (row-major `(3 + n)^2`), body plus fluid, at `s`.
    pub fn mass_form(&self, s: &[f64]) -> Result<(Vec<f64>, SolverInfo)> {
        let j = self.mass_form_jets(s, 0)?;
        Ok((j.value, j.info))
    }

    /// The full form at `s` and its exact derivatives along each joint angle (`F^T M F` by the
    /// product rule: the kinematics analytically, `M` by implicit differentiation or, for
    /// isolated links, analytically).
    pub fn mass_form_derivatives(
        &self,
        s: &[f64],
    ) -> Result<(Vec<f64>, Vec<Vec<f64>>, SolverInfo)> {
        let j = self.mass_form_jets(s, 1)?;
        Ok((j.value, j.d1, j.info))
    }

    /// The full form at `s` (row-major `(3 + n)^2`) and its exact derivatives to `order <= 2`
    /// along the joint angles: `Phi = B + F^T M F` differentiated by the product rule, the
    /// kinematics `B`, `F` analytically ([`PoseSeries`] for the third derivatives of the poses
    /// that `F_ab` needs), `M` by implicit differentiation of the exterior solve (its second
    /// derivatives along each pair of joints, [`crate::fluid::bodies::derivative`]) or, for
    /// isolated links, from `T_k^T M_k^own T_k`.
    pub fn mass_form_jets(&self, s: &[f64], order: usize) -> Result<FormJets> {
        if order > 2 {
            return Err(Error::Input(format!(
                "order={order}: a chain's exact shape derivatives are built to order 2"
            )));
        }
        let (poses, placed) = self.placed(s)?;
        let n = self.n_params();
        let pairs = upper_pairs(n, order);
        let (m, dm, dm2, info) = if order == 0 {
            let (m, info) = self.links_added_mass_at(&poses, &placed)?;
            (m, vec![], vec![], info)
        } else if self.interaction {
            let motions: Vec<Vec<Motion>> = (0..n)
                .map(|q| {
                    (0..placed.len())
                        .map(|k| {
                            let (v, w) = poses.motion(k, q);
                            Motion { v, w }
                        })
                        .collect()
                })
                .collect();
            let second: Vec<Pair> = pairs
                .iter()
                .map(|&(a, b)| Pair {
                    a,
                    b,
                    accel: (0..placed.len())
                        .map(|k| Acceleration {
                            at: poses.at[k],
                            ddq: poses.dd_at[k][a * n + b],
                            ddphi: 0.0,
                        })
                        .collect(),
                })
                .collect();
            added_mass_derivatives(
                &placed,
                &motions,
                &second,
                self.rho,
                self.resolution,
                self.tol,
                Noun::Link,
            )?
        } else {
            self.isolated_placed(&poses, order)?
        };
        let d = 3 + n;
        let f = poses.fields();
        let mut value = self.chain.body_form(&poses);
        add_sandwich(&mut value, &f, &m, &f, d);
        crate::error::require_finite_result("the chain's mass matrix", &value)?;
        let df: Vec<Vec<f64>> = (0..dm.len()).map(|q| poses.fields_derivative(q)).collect();
        let mut d1 = Vec::with_capacity(n);
        for (q, dmq) in dm.iter().enumerate() {
            let mut dq = self.chain.body_form_derivative(&poses, q);
            add_sandwich(&mut dq, &df[q], &m, &f, d);
            add_sandwich(&mut dq, &f, &m, &df[q], d);
            add_sandwich(&mut dq, &f, dmq, &f, d);
            crate::error::require_finite_result("the chain's mass matrix derivative", &dq)?;
            d1.push(dq);
        }
        let mut d2 = vec![vec![]; if order >= 2 { n * n } else { 0 }];
        if order >= 2 {
            let series = PoseSeries::new(&self.chain, s);
            for (&(a, b), dmab) in pairs.iter().zip(&dm2) {
                let fab = self.chain.fields_second_derivative(&series, a, b);
                let mut out = self.chain.body_form_second_derivative(&series, a, b);
                let (fa, fb, ma, mb) = (&df[a], &df[b], &dm[a], &dm[b]);
                for (l, mm, r) in [
                    (&fab, &m, &f),
                    (&f, &m, &fab),
                    (fa, &m, fb),
                    (fb, &m, fa),
                    (fa, mb, &f),
                    (&f, mb, fa),
                    (fb, ma, &f),
                    (&f, ma, fb),
                    (&f, dmab, &f),
                ] {
                    add_sandwich(&mut out, l, mm, r, d);
                }
                crate::error::require_finite_result("the chain's second mass derivative", &out)?;
                d2[b * n + a] = out.clone();
                d2[a * n + b] = out;
            }
        }
        Ok(FormJets {
            value,
            d1,
            d2,
            info,
        })
    }

    /// `A(s)`, `M_r(s)^-1` and their exact shape derivatives to `order <= 2`
    /// ([`RigidTaylor`]): what the curvature and the brackets of the control fields need.
    pub fn rigid_taylor(&self, s: &[f64], order: usize) -> Result<RigidTaylor> {
        let j = self.mass_form_jets(s, order)?;
        let rows = |m: &[f64]| m[..3 * (3 + self.n_params())].to_vec();
        let jets = RowJets {
            d: 3 + self.n_params(),
            value: rows(&j.value),
            d1: j.d1.iter().map(|m| rows(m)).collect(),
            d2: j.d2.iter().map(|m| rows(m)).collect(),
        };
        RigidTaylor::from_rows(&jets, self.n_params(), j.info)
    }

    /// The connection `A` (3 x n, row-major) and its derivatives `dA/ds_q`:
    /// `dA = M_r^-1 (dN - dM_r A)`.
    pub fn connection_derivatives(&self, s: &[f64]) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
        let (full, d1, info) = self.mass_form_derivatives(s)?;
        self.connection_derivatives_from(&full, &d1, info)
    }

    /// [`Self::connection_derivatives`] from the form and its derivatives
    /// ([`Self::mass_form_derivatives`]), for callers that need both (one derivative solve).
    pub fn connection_derivatives_from(
        &self,
        full: &[f64],
        d1: &[Vec<f64>],
        info: SolverInfo,
    ) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
        let n = self.n_params();
        let d = 3 + n;
        let rigid = Rigid::new(full, n, info)?;
        let mut a = vec![0.0; 3 * n];
        rigid.connection_into(&mut a);
        let da = d1
            .iter()
            .map(|dq| {
                let mut out = vec![0.0; 3 * n];
                for j in 0..n {
                    let mut rhs = nalgebra::Vector3::zeros();
                    for r in 0..3 {
                        let dmr_a: f64 = (0..3).map(|c| dq[r * d + c] * a[c * n + j]).sum();
                        rhs[r] = dq[r * d + 3 + j] - dmr_a;
                    }
                    let x = rigid.solve(rhs);
                    for r in 0..3 {
                        out[r * n + j] = x[r];
                    }
                }
                out
            })
            .collect();
        Ok((a, da))
    }

    /// `(F_x, F_y, tau)` of the fluid on each link (`3K`, body-frame components, torque about
    /// the body frame's origin) from the pressure, at shape `s` moving with the generalized
    /// velocity `u = (xi, s')` and acceleration `du = (xi', s'')`, the boundary quadrature held
    /// to `tol` ([`crate::fluid::bodies::pressure`]). Isolated links each feel their own fluid.
    pub fn link_forces(
        &self,
        s: &[f64],
        u: &[f64],
        du: &[f64],
        tol: f64,
    ) -> Result<(Vec<f64>, SolverInfo)> {
        let (poses, placed) = self.placed(s)?;
        let k_links = placed.len();
        let BodiesMotion { w, dw, rate } = links_motion(&poses, u, du)?;
        let solve = |bodies: &[Placed<'_>], range: std::ops::Range<usize>| {
            let m = BodiesMotion {
                w: w[3 * range.start..3 * range.end].to_vec(),
                dw: dw[3 * range.start..3 * range.end].to_vec(),
                rate: rate[range].to_vec(),
            };
            body_forces_placed(bodies, &m, self.rho, self.resolution, tol, Noun::Link)
        };
        if self.interaction {
            return solve(&placed, 0..k_links);
        }
        let mut out = Vec::with_capacity(3 * k_links);
        let mut worst: Option<SolverInfo> = None;
        for k in 0..k_links {
            let (fk, info) = solve(&placed[k..k + 1], k..k + 1)?;
            out.extend(fk);
            if worst.as_ref().map_or(true, |w| info.estimate > w.estimate) {
                worst = Some(info);
            }
        }
        Ok((out, worst.expect("a chain has links")))
    }

    /// The fluid velocity `u + i v` (body-frame components) at `points` (body frame) around
    /// the links at `s` moving with `u = (xi, s')`, `NaN` inside a link, held to `tol`
    /// ([`crate::fluid::bodies::body_field_placed`]). Only with interaction: isolated links
    /// each have their own fluid, and no field between them.
    pub fn field(
        &self,
        s: &[f64],
        u: &[f64],
        points: &[Cx<f64>],
        tol: f64,
    ) -> Result<(Vec<Cx<f64>>, SolverInfo)> {
        self.one_fluid()?;
        let (poses, placed) = self.placed(s)?;
        let d = 3 + self.n_params();
        crate::error::require_len("u", u, d)?;
        crate::error::require_finite("u", u)?;
        let f = poses.fields();
        let w = mat_vec(&f, u, d);
        body_field_placed(&placed, &w, points, self.resolution, tol, Noun::Link)
    }

    /// The flow at `points` (body frame) around the interacting links at `s` moving with
    /// `u = (xi, s')` and accelerating with `du = (xi', s'')`: the velocity `u + i v` (body-frame
    /// components), the potential and the stream function (zero at infinity) and the pressure
    /// `p = -rho (d phi / dt + |u|^2 / 2)` at the fixed lab points (zero at infinity), each
    /// `NaN` inside a link ([`crate::fluid::bodies::body_flow_placed`]).
    pub fn flow(
        &self,
        s: &[f64],
        u: &[f64],
        du: &[f64],
        points: &[Cx<f64>],
        tol: f64,
    ) -> Result<(BodyFlow, Vec<f64>, SolverInfo)> {
        self.one_fluid()?;
        let (poses, placed) = self.placed(s)?;
        let m = links_motion(&poses, u, du)?;
        let (flow, info) = body_flow_placed(
            &placed,
            &m.w,
            Some((&m.dw, &m.rate)),
            points,
            self.resolution,
            tol,
            Noun::Link,
        )?;
        let rate = flow
            .potential_rate
            .as_deref()
            .ok_or_else(|| Error::Solver("the flow's potential rate was not computed".into()))?;
        let pressure = flow
            .velocity
            .iter()
            .zip(rate)
            .map(|(v, r)| -self.rho * (r + 0.5 * v.norm_sqr()))
            .collect();
        Ok((flow, pressure, info))
    }

    /// Fails unless the links share one fluid (`interaction`): the isolated-link model gives
    /// each link its own, so there is no one field around the chain.
    fn one_fluid(&self) -> Result<()> {
        if self.interaction {
            return Ok(());
        }
        Err(Error::Input(
            "the isolated-link model (interaction=False) gives each link its own fluid: there \
             is no one field around the chain; use interaction=True"
                .into(),
        ))
    }

    /// `M_r` and `N` at `s`, factored once.
    pub fn rigid(&self, s: &[f64]) -> Result<Rigid> {
        let (full, info) = self.mass_form(s)?;
        Rigid::new(&full, self.n_params(), info)
    }
}

/// The full form of a chain and its exact derivatives ([`ChainModel::mass_form_jets`]).
#[derive(Clone, Debug)]
pub struct FormJets {
    /// The form, row-major `(3 + n)^2`.
    pub value: Vec<f64>,
    /// Its derivative along each joint (empty at order 0).
    pub d1: Vec<Vec<f64>>,
    /// Its second derivatives at `a * n + b` (empty below order 2).
    pub d2: Vec<Vec<f64>>,
    /// What the exterior solve did.
    pub info: SolverInfo,
}

/// The pairs of joints `a <= b` whose second derivatives `order` asks for (none below 2), in
/// the order the solve and the isolated links both use.
fn upper_pairs(n: usize, order: usize) -> Vec<(usize, usize)> {
    if order < 2 {
        return vec![];
    }
    (0..n).flat_map(|a| (a..n).map(move |b| (a, b))).collect()
}

/// The links' rigid velocities `w = F u`, their rates `w' = F du + F' u` and the rates of
/// their poses relative to the frame, at poses moving with `u = (xi, s')`, `du = (xi', s'')`.
fn links_motion(poses: &Poses, u: &[f64], du: &[f64]) -> Result<BodiesMotion> {
    let n = poses.d_angle.first().map_or(0, |v| v.len());
    let d = 3 + n;
    crate::error::require_len("u", u, d)?;
    crate::error::require_len("du", du, d)?;
    crate::error::require_finite("u", u)?;
    crate::error::require_finite("du", du)?;
    let s_dot = &u[3..];
    let f = poses.fields();
    let times = |m: &[f64], v: &[f64]| mat_vec(m, v, d);
    let w = times(&f, u);
    let mut dw = times(&f, du);
    for (q, sq) in s_dot.iter().enumerate() {
        for (a, b) in dw.iter_mut().zip(times(&poses.fields_derivative(q), u)) {
            *a += sq * b;
        }
    }
    let rate: Vec<Motion> = (0..poses.at.len())
        .map(|k| {
            s_dot.iter().enumerate().fold(
                Motion {
                    v: Cx::real(0.0),
                    w: 0.0,
                },
                |acc, (q, sq)| {
                    let (v, w) = poses.motion(k, q);
                    Motion {
                        v: acc.v + v.scale(*sq),
                        w: acc.w + w * sq,
                    }
                },
            )
        })
        .collect();
    Ok(BodiesMotion { w, dw, rate })
}

/// `M v` for `M` row-major with `cols` columns (the links' velocities `F u`).
fn mat_vec(m: &[f64], v: &[f64], cols: usize) -> Vec<f64> {
    m.chunks_exact(cols)
        .map(|row| row.iter().zip(v).map(|(a, b)| a * b).sum())
        .collect()
}

/// `out += L^T M R` (`L`, `R` row-major `rows x d`, `M` row-major `rows x rows`).
fn add_sandwich(out: &mut [f64], l: &[f64], m: &[f64], r: &[f64], d: usize) {
    let rows = l.len() / d;
    // M R first (rows x d), then L^T (M R)
    let mut mr = vec![0.0; rows * d];
    for i in 0..rows {
        for j in 0..rows {
            let mij = m[i * rows + j];
            if mij != 0.0 {
                for b in 0..d {
                    mr[i * d + b] += mij * r[j * d + b];
                }
            }
        }
    }
    for i in 0..rows {
        for a in 0..d {
            let lia = l[i * d + a];
            if lia != 0.0 {
                for b in 0..d {
                    out[a * d + b] += lia * mr[i * d + b];
                }
            }
        }
    }
}

/// The map `(v, omega) -> (u, w)` of [`to_link`] and its derivatives, from the corresponding
/// derivative of `E = e^{-i phi}`, of `E i q` and of the constant corner: the columns are
/// `E`, `E i` and `E i q` (real and imaginary rows), the last row `(0, 0, corner)`.
fn link_map(e: Cx<f64>, eiq: Cx<f64>, corner: f64) -> [[f64; 3]; 3] {
    let ei = e.mul_i();
    [
        [e.re, ei.re, eiq.re],
        [e.im, ei.im, eiq.im],
        [0.0, 0.0, corner],
    ]
}

/// The rate of [`to_link`] when `q` and `phi` change at `dq`, `dphi`:
/// `E_a = -i phi_a E`, `(E i q)_a = E_a i q + E i q_a`.
fn to_link_rate(q: Cx<f64>, phi: f64, dq: Cx<f64>, dphi: f64) -> [[f64; 3]; 3] {
    let e = Cx::cis(-phi);
    let ea = e.mul_i().scale(-dphi);
    link_map(ea, ea * q.mul_i() + e * dq.mul_i(), 0.0)
}

/// The second derivative of [`to_link`] along `a`, `b` with `(q_a, phi_a)`, `(q_b, phi_b)`,
/// `q_ab` (and `phi_ab = 0`): `E_ab = -phi_a phi_b E`,
/// `(E i q)_ab = E_ab i q + E_a i q_b + E_b i q_a + E i q_ab`.
fn to_link_second(
    q: Cx<f64>,
    phi: f64,
    (qa, pa): (Cx<f64>, f64),
    (qb, pb): (Cx<f64>, f64),
    qab: Cx<f64>,
) -> [[f64; 3]; 3] {
    let e = Cx::cis(-phi);
    let (ea, eb) = (e.mul_i().scale(-pa), e.mul_i().scale(-pb));
    let eab = e.scale(-pa * pb);
    let eiq = eab * q.mul_i() + ea * qb.mul_i() + eb * qa.mul_i() + e * qab.mul_i();
    link_map(eab, eiq, 0.0)
}

/// `T` with `(u, w)_link = T (v, omega)`: the motion `v + i omega x` seen at the link frame's
/// origin `q`, in its axes rotated by `phi`: `u = e^{-i phi} (v + i omega q)`, `w = omega`.
fn to_link(q: Cx<f64>, phi: f64) -> [[f64; 3]; 3] {
    let e = Cx::cis(-phi);
    link_map(e, e * q.mul_i(), 1.0)
}
