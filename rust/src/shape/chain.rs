//! Articulated bodies: rigid links joined by revolute joints, the shape being the joint angles.
//!
//! Link `k` is a static closed curve in its own frame with two joint points, `prev` (towards
//! link `k - 1`) and `next` (towards link `k + 1`). With the relative joint angles `s` the links'
//! poses in the frame of link 0 are
//!
//! `theta_0 = 0`, `p_0 = 0`, `theta_{k+1} = theta_k + s_k`,
//! `p_{k+1} = p_k + e^{i theta_k} next_k - e^{i theta_{k+1}} prev_{k+1}`,
//!
//! (a point `y` of link `k`'s frame sits at `p_k + e^{i theta_k} y`). The body frame is then
//! placed at a reference pose `(r, theta_r)`: the centre of mass of the links with their mean
//! orientation (`Frame::Centre`, GeometricSystemPlotter's `com-mean`) or the centroid and
//! orientation of one link (`Frame::Link`). In the body frame link `k` has the pose
//! `(q_k, phi_k) = (e^{-i theta_r} (p_k - r), theta_k - theta_r)`.
//!
//! A unit rate of joint `j` moves link `k` rigidly: every point `x` of it (body coordinates)
//! with `v_kj + i w_kj x`, `w_kj = d phi_k / d s_j`, `v_kj = d q_k / d s_j - i w_kj q_k`. Together
//! with the body frame's own motion `(v_x, v_y, omega)` (velocity `v + i omega x` of every link)
//! these make the `(3K, 3 + n)` matrix [`Poses::fields`] that maps the generalised velocity to
//! each link's rigid motion about the body frame's origin.

use super::curve::Curve;
use crate::error::{Error, Result};
use crate::scalar::Cx;

/// One rigid link: its curve (in its own frame) and its two joint points.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// The boundary, in the link's frame.
    pub curve: Curve,
    /// The joint towards the previous link (unused for the first).
    pub prev: Cx<f64>,
    /// The joint towards the next link (unused for the last).
    pub next: Cx<f64>,
    /// The link's mass.
    pub mass: f64,
}

/// Where the body frame of a chain sits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Frame {
    /// The links' centre of mass, with their mean orientation.
    Centre,
    /// The centroid and orientation of link `k`.
    Link(usize),
}

/// An articulated chain of `K >= 2` links (`K - 1` shape parameters).
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// The links, in order.
    pub links: Vec<Link>,
    /// The body frame.
    pub frame: Frame,
}

/// The links' poses in the body frame at one shape and their rates.
#[derive(Clone, Debug, PartialEq)]
pub struct Poses {
    /// `q_k`: where the origin of link `k`'s frame sits.
    pub at: Vec<Cx<f64>>,
    /// `phi_k`: the link's orientation.
    pub angle: Vec<f64>,
    /// `d q_k / d s_j` (`[k][j]`).
    pub d_at: Vec<Vec<Cx<f64>>>,
    /// `d phi_k / d s_j`.
    pub d_angle: Vec<Vec<f64>>,
    /// `d^2 q_k / d s_a d s_b` (`[k][a * n + b]`; the angles are linear in `s`).
    pub dd_at: Vec<Vec<Cx<f64>>>,
}

impl Chain {
    /// Checks the links (at least two, positive masses) and the frame.
    pub fn new(links: Vec<Link>, frame: Frame) -> Result<Self> {
        if links.len() < 2 {
            return Err(Error::Input(format!(
                "a chain needs at least 2 links, got {}",
                links.len()
            )));
        }
        if let Some(k) = links
            .iter()
            .position(|l| !(l.mass.is_finite() && l.mass > 0.0))
        {
            return Err(Error::Input(format!(
                "link {k}'s mass {} must be finite and > 0",
                links[k].mass
            )));
        }
        if let Frame::Link(k) = frame {
            if k >= links.len() {
                return Err(Error::Input(format!(
                    "frame={k} must name a link, between 0 and {}",
                    links.len() - 1
                )));
            }
        }
        Ok(Chain { links, frame })
    }

    /// Number of shape parameters (joint angles).
    pub fn n_params(&self) -> usize {
        self.links.len() - 1
    }

    /// Total mass.
    pub fn mass(&self) -> f64 {
        self.links.iter().map(|l| l.mass).sum()
    }

    /// Checks the length and finiteness of `s` (the gap between links is checked where the
    /// boundary is sampled).
    pub fn validate(&self, s: &[f64]) -> Result<()> {
        let n = self.n_params();
        if s.len() != n {
            return Err(Error::Input(format!(
                "a chain of {} links has {n} joint angles, got {} values",
                self.links.len(),
                s.len()
            )));
        }
        if let Some(i) = s.iter().position(|v| !v.is_finite()) {
            return Err(Error::Input(format!(
                "joint angle s[{i}]={} is not finite",
                s[i]
            )));
        }
        Ok(())
    }

    /// The links' poses in the body frame and their derivatives (see the module docs).
    pub fn poses(&self, s: &[f64]) -> Poses {
        let (k_links, n) = (self.links.len(), self.n_params());
        // in link 0's frame
        let mut theta = vec![0.0; k_links];
        let mut p = vec![Cx::zero(); k_links];
        let mut dtheta = vec![vec![0.0; n]; k_links];
        let mut dp = vec![vec![Cx::zero(); n]; k_links];
        for k in 0..k_links - 1 {
            theta[k + 1] = theta[k] + s[k];
            let (a, b) = (Cx::cis(theta[k]), Cx::cis(theta[k + 1]));
            let (next, prev) = (self.links[k].next, self.links[k + 1].prev);
            p[k + 1] = p[k] + a * next - b * prev;
            for j in 0..n {
                dtheta[k + 1][j] = dtheta[k][j] + if j == k { 1.0 } else { 0.0 };
                dp[k + 1][j] = dp[k][j] + (a * next).mul_i().scale(dtheta[k][j])
                    - (b * prev).mul_i().scale(dtheta[k + 1][j]);
            }
        }
        // the reference pose and its derivatives
        let centroid = |k: usize| p[k] + Cx::cis(theta[k]) * self.links[k].curve.centroid();
        let d_centroid = |k: usize, j: usize| {
            dp[k][j]
                + (Cx::cis(theta[k]) * self.links[k].curve.centroid())
                    .mul_i()
                    .scale(dtheta[k][j])
        };
        let (r, th, dr, dth): (Cx<f64>, f64, Vec<Cx<f64>>, Vec<f64>) = match self.frame {
            Frame::Centre => {
                let m = self.mass();
                let mut r = Cx::zero();
                for (k, l) in self.links.iter().enumerate() {
                    r += centroid(k).scale(l.mass / m);
                }
                let th = theta.iter().sum::<f64>() / k_links as f64;
                let dr = (0..n)
                    .map(|j| {
                        let mut acc = Cx::zero();
                        for (k, l) in self.links.iter().enumerate() {
                            acc += d_centroid(k, j).scale(l.mass / m);
                        }
                        acc
                    })
                    .collect();
                let dth = (0..n)
                    .map(|j| dtheta.iter().map(|d| d[j]).sum::<f64>() / k_links as f64)
                    .collect();
                (r, th, dr, dth)
            }
            Frame::Link(f) => (
                centroid(f),
                theta[f],
                (0..n).map(|j| d_centroid(f, j)).collect(),
                dtheta[f].clone(),
            ),
        };
        // second derivatives (theta and theta_r are linear in s)
        let mut ddp = vec![vec![Cx::zero(); n * n]; k_links];
        for k in 0..k_links - 1 {
            let (a, b) = (Cx::cis(theta[k]), Cx::cis(theta[k + 1]));
            let (next, prev) = (self.links[k].next, self.links[k + 1].prev);
            for x in 0..n {
                for y in 0..n {
                    let t0 = dtheta[k][x] * dtheta[k][y];
                    let t1 = dtheta[k + 1][x] * dtheta[k + 1][y];
                    ddp[k + 1][x * n + y] =
                        ddp[k][x * n + y] - (a * next).scale(t0) + (b * prev).scale(t1);
                }
            }
        }
        let dd_centroid = |k: usize, xy: usize, x: usize, y: usize| {
            let c = Cx::cis(theta[k]) * self.links[k].curve.centroid();
            ddp[k][xy] - c.scale(dtheta[k][x] * dtheta[k][y])
        };
        let ddr: Vec<Cx<f64>> = (0..n * n)
            .map(|xy| {
                let (x, y) = (xy / n, xy % n);
                match self.frame {
                    Frame::Centre => {
                        let m = self.mass();
                        let mut acc = Cx::zero();
                        for (k, l) in self.links.iter().enumerate() {
                            acc += dd_centroid(k, xy, x, y).scale(l.mass / m);
                        }
                        acc
                    }
                    Frame::Link(f) => dd_centroid(f, xy, x, y),
                }
            })
            .collect();
        let back = Cx::cis(-th);
        let at: Vec<Cx<f64>> = p.iter().map(|pk| back * (*pk - r)).collect();
        let angle: Vec<f64> = theta.iter().map(|t| t - th).collect();
        let d_at: Vec<Vec<Cx<f64>>> = (0..k_links)
            .map(|k| {
                (0..n)
                    .map(|j| back * (dp[k][j] - dr[j]) - at[k].mul_i().scale(dth[j]))
                    .collect()
            })
            .collect();
        let d_angle = (0..k_links)
            .map(|k| (0..n).map(|j| dtheta[k][j] - dth[j]).collect())
            .collect();
        // q = B D, B = e^{-i theta_r}, D = p - r: q_ab = B D_ab - i th_b B D_a - i th_a q_b
        let dd_at = (0..k_links)
            .map(|k| {
                (0..n * n)
                    .map(|xy| {
                        let (x, y) = (xy / n, xy % n);
                        let da = back * (dp[k][x] - dr[x]);
                        back * (ddp[k][xy] - ddr[xy])
                            - da.mul_i().scale(dth[y])
                            - d_at[k][y].mul_i().scale(dth[x])
                    })
                    .collect()
            })
            .collect();
        Poses {
            at,
            angle,
            d_at,
            d_angle,
            dd_at,
        }
    }

    /// The kinetic-energy form of the links (row-major `(3 + n)^2`) over `(v_x, v_y, omega, s')`:
    /// `sum_k J_k^T diag(m_k, m_k, I_k) J_k`, `J_k` the velocity of link `k`'s centroid and its
    /// angular velocity, `I_k` its moment of inertia about its centroid (uniform density).
    pub fn body_form(&self, poses: &Poses) -> Vec<f64> {
        let d = 3 + self.n_params();
        let mut out = vec![0.0; d * d];
        for k in 0..self.links.len() {
            let (jac, diag) = self.centroid_jacobian(poses, k);
            add_weighted_gram(&mut out, &jac, &diag, &jac);
        }
        out
    }

    /// The derivative of [`Chain::body_form`] along joint `q` (product rule on `J_k`).
    pub fn body_form_derivative(&self, poses: &Poses, q: usize) -> Vec<f64> {
        let d = 3 + self.n_params();
        let mut out = vec![0.0; d * d];
        for k in 0..self.links.len() {
            let (jac, diag) = self.centroid_jacobian(poses, k);
            let djac = self.centroid_jacobian_derivative(poses, k, q);
            add_weighted_gram(&mut out, &djac, &diag, &jac);
            add_weighted_gram(&mut out, &jac, &diag, &djac);
        }
        out
    }

    /// `J_k`: for each of the `3 + n` velocities, the rows `(V_x, V_y, Omega)` of link `k`'s
    /// centroid velocity and angular velocity; and `diag(m_k, m_k, I_k)`.
    fn centroid_jacobian(&self, poses: &Poses, k: usize) -> (Vec<[f64; 3]>, [f64; 3]) {
        let (n, l) = (self.n_params(), &self.links[k]);
        let rc = Cx::cis(poses.angle[k]) * l.curve.centroid();
        let c = poses.at[k] + rc;
        let mut jac = vec![[0.0; 3]; 3 + n];
        jac[0] = [1.0, 0.0, 0.0];
        jac[1] = [0.0, 1.0, 0.0];
        jac[2] = [-c.im, c.re, 1.0];
        for j in 0..n {
            let w = poses.d_angle[k][j];
            let v = poses.d_at[k][j] + rc.mul_i().scale(w);
            jac[3 + j] = [v.re, v.im, w];
        }
        (jac, self.link_inertia(k))
    }

    /// `diag(m_k, m_k, I_k)`: link `k`'s mass and its moment of inertia about its centroid.
    pub(super) fn link_inertia(&self, k: usize) -> [f64; 3] {
        let l = &self.links[k];
        [l.mass, l.mass, l.curve.body_form(l.mass)[8]]
    }

    /// `dJ_k / ds_q` (the angular rates are linear in the joint rates: their rows vanish).
    fn centroid_jacobian_derivative(&self, poses: &Poses, k: usize, q: usize) -> Vec<[f64; 3]> {
        let n = self.n_params();
        let rc = Cx::cis(poses.angle[k]) * self.links[k].curve.centroid();
        let wq = poses.d_angle[k][q];
        let dc = poses.d_at[k][q] + rc.mul_i().scale(wq);
        let mut djac = vec![[0.0; 3]; 3 + n];
        djac[2] = [-dc.im, dc.re, 0.0];
        for j in 0..n {
            let w = poses.d_angle[k][j];
            let dv = poses.dd_at[k][j * n + q] - rc.scale(w * wq);
            djac[3 + j] = [dv.re, dv.im, 0.0];
        }
        djac
    }
}

/// `out[a][b] += sum_r l[a][r] w[r] r[b][r]` (row-major `d x d`, `d = l.len()`).
pub(super) fn add_weighted_gram(out: &mut [f64], l: &[[f64; 3]], w: &[f64; 3], r: &[[f64; 3]]) {
    let d = l.len();
    for a in 0..d {
        for b in 0..d {
            out[a * d + b] += (0..3).map(|i| l[a][i] * w[i] * r[b][i]).sum::<f64>();
        }
    }
}

impl Poses {
    /// The derivative of [`Poses::fields`] along joint `q`.
    pub fn fields_derivative(&self, q: usize) -> Vec<f64> {
        let (k_links, n) = (self.at.len(), self.d_at.first().map_or(0, |v| v.len()));
        let d = 3 + n;
        let mut out = vec![0.0; 3 * k_links * d];
        for k in 0..k_links {
            for j in 0..n {
                let w = self.d_angle[k][j];
                let dv = self.dd_at[k][j * n + q] - self.d_at[k][q].mul_i().scale(w);
                out[(3 * k) * d + 3 + j] = dv.re;
                out[(3 * k + 1) * d + 3 + j] = dv.im;
            }
        }
        out
    }

    /// The rigid motions of the links along joint `q` (about the origin): `v + i w x`.
    pub fn motion(&self, k: usize, q: usize) -> (Cx<f64>, f64) {
        let w = self.d_angle[k][q];
        (self.d_at[k][q] - self.at[k].mul_i().scale(w), w)
    }

    /// The `(3K) x (3 + n)` matrix (row-major) of each link's rigid motion `(v_x, v_y, omega)`
    /// about the body frame's origin per unit generalised velocity `(v_x, v_y, omega, s')`.
    pub fn fields(&self) -> Vec<f64> {
        let (k_links, n) = (self.at.len(), self.d_at.first().map_or(0, |v| v.len()));
        let d = 3 + n;
        let mut out = vec![0.0; 3 * k_links * d];
        for k in 0..k_links {
            let row = |r: usize| (3 * k + r) * d;
            out[row(0)] = 1.0;
            out[row(1) + 1] = 1.0;
            out[row(2) + 2] = 1.0;
            for j in 0..n {
                let w = self.d_angle[k][j];
                let v = self.d_at[k][j] - self.at[k].mul_i().scale(w);
                out[row(0) + 3 + j] = v.re;
                out[row(1) + 3 + j] = v.im;
                out[row(2) + 3 + j] = w;
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn ellipse_link(a: f64, b: f64, gap: f64) -> Link {
        let pts: Vec<Cx<f64>> = (0..16)
            .map(|j| {
                let t = 2.0 * PI * j as f64 / 16.0;
                Cx::new(a * t.cos(), b * t.sin())
            })
            .collect();
        Link {
            curve: Curve::new(&pts, false).unwrap(),
            prev: Cx::real(-a - gap / 2.0),
            next: Cx::real(a + gap / 2.0),
            mass: PI * a * b,
        }
    }

    #[test]
    fn poses_and_their_rates_agree_with_differences() {
        for frame in [Frame::Centre, Frame::Link(1), Frame::Link(0)] {
            let chain = Chain::new(vec![ellipse_link(0.5, 0.05, 0.1); 3], frame).unwrap();
            let s = [0.4, -0.7];
            let p = chain.poses(&s);
            for j in 0..2 {
                let h = 1e-6;
                let mut sp = s;
                sp[j] += h;
                let mut sm = s;
                sm[j] -= h;
                let (pp, pm) = (chain.poses(&sp), chain.poses(&sm));
                for k in 0..3 {
                    let fd = (pp.at[k] - pm.at[k]).scale(0.5 / h);
                    assert!((fd - p.d_at[k][j]).abs() < 1e-8, "{frame:?} {k} {j}");
                    let fa = (pp.angle[k] - pm.angle[k]) / (2.0 * h);
                    assert!((fa - p.d_angle[k][j]).abs() < 1e-8);
                }
            }
            for a in 0..2 {
                let h = 1e-6;
                let mut sp = s;
                sp[a] += h;
                let mut sm = s;
                sm[a] -= h;
                let (pp, pm) = (chain.poses(&sp), chain.poses(&sm));
                for k in 0..3 {
                    for b in 0..2 {
                        let fd = (pp.d_at[k][b] - pm.d_at[k][b]).scale(0.5 / h);
                        assert!((fd - p.dd_at[k][b * 2 + a]).abs() < 1e-7, "{frame:?}");
                    }
                }
                let (bp, bm) = (chain.body_form(&pp), chain.body_form(&pm));
                let db = chain.body_form_derivative(&p, a);
                let (fp, fm) = (pp.fields(), pm.fields());
                let df = p.fields_derivative(a);
                for i in 0..bp.len() {
                    assert!(((bp[i] - bm[i]) / (2.0 * h) - db[i]).abs() < 1e-7);
                }
                for i in 0..fp.len() {
                    assert!(((fp[i] - fm[i]) / (2.0 * h) - df[i]).abs() < 1e-7);
                }
            }
            // joints coincide
            for k in 0..2 {
                let a = p.at[k] + Cx::cis(p.angle[k]) * chain.links[k].next;
                let b = p.at[k + 1] + Cx::cis(p.angle[k + 1]) * chain.links[k + 1].prev;
                assert!((a - b).abs() < 1e-14);
            }
        }
        // the centre frame: the centre of mass at the origin, mean angle zero
        let chain = Chain::new(vec![ellipse_link(0.5, 0.05, 0.1); 3], Frame::Centre).unwrap();
        let p = chain.poses(&[0.4, -0.7]);
        let mut com = Cx::zero();
        for k in 0..3 {
            com += p.at[k] + Cx::cis(p.angle[k]) * chain.links[k].curve.centroid();
        }
        assert!(com.abs() < 1e-14 && p.angle.iter().sum::<f64>().abs() < 1e-14);
    }
}
