//! A chain's poses as sums of exponentials in the joint angles: derivatives of every order.
//!
//! The angles are linear in the joint angles `s`, so in link 0's frame every joint position is
//! `p_k = sum_m P_km e^{i theta_m}` (`P_{k+1, m} = P_km + delta_mk next_k - delta_{m, k+1}
//! prev_{k+1}`, see [`super::chain`]), every centroid adds `e^{i theta_k} c_k`, the reference
//! point `r` is a fixed combination of the centroids, and in the body frame
//!
//! `q_k = e^{-i theta_r} (p_k - r) = sum_m C_km e^{i psi_m}`, `psi_m = theta_m - theta_r`,
//!
//! with `psi_m` linear in `s` and `C_km` constant. Hence, for any multi-index `alpha`,
//! `d^alpha q_k = sum_m C_km prod_{a in alpha} (i d psi_m / d s_a) e^{i psi_m}`, and the same for
//! the centroids. The second shape derivatives of the kinematics ([`super::chain::Poses::fields`],
//! [`Chain::body_form`]) need the third derivatives of the poses, which this gives exactly.

use super::chain::{Chain, Frame};
use crate::scalar::Cx;

/// The exponential sums of one chain at one shape.
#[derive(Clone, Debug, PartialEq)]
pub struct PoseSeries {
    /// `C_km` of the link frames' origins `q_k`.
    at: Vec<Vec<Cx<f64>>>,
    /// The same for the links' centroids.
    centroid: Vec<Vec<Cx<f64>>>,
    /// `e^{i psi_m}`.
    phase: Vec<Cx<f64>>,
    /// `d psi_m / d s_j` (`[m][j]`).
    dpsi: Vec<Vec<f64>>,
}

impl PoseSeries {
    /// The series of `chain` at `s` (checked by the caller).
    pub fn new(chain: &Chain, s: &[f64]) -> Self {
        let (k_links, n) = (chain.links.len(), chain.n_params());
        let mut theta = vec![0.0; k_links];
        for k in 0..n {
            theta[k + 1] = theta[k] + s[k];
        }
        let dtheta: Vec<Vec<f64>> = (0..k_links)
            .map(|m| (0..n).map(|j| if j < m { 1.0 } else { 0.0 }).collect())
            .collect();
        let mut p = vec![vec![Cx::zero(); k_links]; k_links];
        for k in 0..n {
            p[k + 1] = p[k].clone();
            p[k + 1][k] += chain.links[k].next;
            p[k + 1][k + 1] = p[k + 1][k + 1] - chain.links[k + 1].prev;
        }
        let mut c = p.clone();
        for (k, ck) in c.iter_mut().enumerate() {
            ck[k] += chain.links[k].curve.centroid();
        }
        let (r, th, dth): (Vec<Cx<f64>>, f64, Vec<f64>) = match chain.frame {
            Frame::Centre => {
                let total = chain.mass();
                let r = (0..k_links)
                    .map(|m| {
                        let mut acc = Cx::zero();
                        for (k, l) in chain.links.iter().enumerate() {
                            acc += c[k][m].scale(l.mass / total);
                        }
                        acc
                    })
                    .collect();
                let th = theta.iter().sum::<f64>() / k_links as f64;
                let dth = (0..n)
                    .map(|j| dtheta.iter().map(|d| d[j]).sum::<f64>() / k_links as f64)
                    .collect();
                (r, th, dth)
            }
            Frame::Link(f) => (c[f].clone(), theta[f], dtheta[f].clone()),
        };
        let minus_r = |rows: Vec<Vec<Cx<f64>>>| -> Vec<Vec<Cx<f64>>> {
            rows.into_iter()
                .map(|row| row.iter().zip(&r).map(|(a, b)| *a - *b).collect())
                .collect()
        };
        PoseSeries {
            at: minus_r(p),
            centroid: minus_r(c),
            phase: theta.iter().map(|t| Cx::cis(t - th)).collect(),
            dpsi: dtheta
                .iter()
                .map(|d| d.iter().zip(&dth).map(|(a, b)| a - b).collect())
                .collect(),
        }
    }

    /// `d^alpha` of `sum_m coef_m e^{i psi_m}`.
    fn derivative(&self, coef: &[Cx<f64>], alpha: &[usize]) -> Cx<f64> {
        let mut out = Cx::zero();
        for (m, c) in coef.iter().enumerate() {
            let mut term = *c * self.phase[m];
            for &a in alpha {
                term = term.mul_i().scale(self.dpsi[m][a]);
            }
            out += term;
        }
        out
    }

    /// `d^alpha q_k / d s_alpha`: the derivative of link `k`'s frame origin along the joint
    /// indices `alpha` (any order, any repeats).
    pub fn at(&self, k: usize, alpha: &[usize]) -> Cx<f64> {
        self.derivative(&self.at[k], alpha)
    }

    /// The same for link `k`'s centroid.
    pub fn centroid(&self, k: usize, alpha: &[usize]) -> Cx<f64> {
        self.derivative(&self.centroid[k], alpha)
    }

    /// `d phi_k / d s_j` (the angles are linear in `s`).
    pub fn rate(&self, k: usize, j: usize) -> f64 {
        self.dpsi[k][j]
    }
}

impl Chain {
    /// The second derivative of [`super::chain::Poses::fields`] along joints `a`, `b`: only
    /// the joint columns' translations move, `v_kj,ab = d_jab q_k - i w_kj d_ab q_k`.
    pub fn fields_second_derivative(&self, series: &PoseSeries, a: usize, b: usize) -> Vec<f64> {
        let (k_links, n) = (self.links.len(), self.n_params());
        let d = 3 + n;
        let mut out = vec![0.0; 3 * k_links * d];
        for k in 0..k_links {
            let qab = series.at(k, &[a, b]);
            for j in 0..n {
                let v = series.at(k, &[j, a, b]) - qab.mul_i().scale(series.rate(k, j));
                out[(3 * k) * d + 3 + j] = v.re;
                out[(3 * k + 1) * d + 3 + j] = v.im;
            }
        }
        out
    }

    /// The second derivative of [`Chain::body_form`] along joints `a`, `b` (product rule on
    /// the centroid Jacobians `J_k`: `J_ab^T D J + J_a^T D J_b + J_b^T D J_a + J^T D J_ab`).
    pub fn body_form_second_derivative(&self, series: &PoseSeries, a: usize, b: usize) -> Vec<f64> {
        let d = 3 + self.n_params();
        let mut out = vec![0.0; d * d];
        for k in 0..self.links.len() {
            let diag = self.link_inertia(k);
            let j0 = self.centroid_jacobian_jet(series, k, &[]);
            let (ja, jb) = (
                self.centroid_jacobian_jet(series, k, &[a]),
                self.centroid_jacobian_jet(series, k, &[b]),
            );
            let jab = self.centroid_jacobian_jet(series, k, &[a, b]);
            for (l, r) in [(&jab, &j0), (&ja, &jb), (&jb, &ja), (&j0, &jab)] {
                super::chain::add_weighted_gram(&mut out, l, &diag, r);
            }
        }
        out
    }

    /// `d^alpha J_k`: the rows `(V_x, V_y, Omega)` of link `k`'s centroid velocity per
    /// generalised velocity, differentiated along `alpha` (the constant entries drop out).
    fn centroid_jacobian_jet(
        &self,
        series: &PoseSeries,
        k: usize,
        alpha: &[usize],
    ) -> Vec<[f64; 3]> {
        let n = self.n_params();
        let c = series.centroid(k, alpha);
        let constant = if alpha.is_empty() { 1.0 } else { 0.0 };
        let mut jac = vec![[0.0; 3]; 3 + n];
        jac[0] = [constant, 0.0, 0.0];
        jac[1] = [0.0, constant, 0.0];
        jac[2] = [-c.im, c.re, constant];
        let mut beta = Vec::with_capacity(alpha.len() + 1);
        for j in 0..n {
            beta.clear();
            beta.push(j);
            beta.extend_from_slice(alpha);
            let v = series.centroid(k, &beta);
            jac[3 + j] = [v.re, v.im, constant * series.rate(k, j)];
        }
        jac
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::chain::Link;
    use crate::shape::curve::Curve;
    use std::f64::consts::PI;

    fn link(a: f64, b: f64, gap: f64, shift: f64) -> Link {
        // an off-centre ellipse, so that the centroid is not the frame's origin
        let pts: Vec<Cx<f64>> = (0..16)
            .map(|j| {
                let t = 2.0 * PI * j as f64 / 16.0;
                Cx::new(a * t.cos() + shift, b * t.sin() + 0.5 * shift)
            })
            .collect();
        Link {
            curve: Curve::new(&pts, false).unwrap(),
            prev: Cx::real(-a - gap / 2.0),
            next: Cx::real(a + gap / 2.0),
            mass: PI * a * b * (1.0 + shift),
        }
    }

    fn chain(frame: Frame) -> Chain {
        let links = vec![
            link(0.5, 0.05, 0.1, 0.0),
            link(0.4, 0.1, 0.1, 0.05),
            link(0.5, 0.08, 0.2, -0.03),
            link(0.3, 0.05, 0.1, 0.02),
        ];
        Chain::new(links, frame).unwrap()
    }

    #[test]
    fn the_series_equals_the_poses_and_their_derivatives() {
        for frame in [Frame::Centre, Frame::Link(0), Frame::Link(2)] {
            let ch = chain(frame);
            let s = [0.4, -0.7, 0.25];
            let (p, ser) = (ch.poses(&s), PoseSeries::new(&ch, &s));
            for k in 0..4 {
                assert!((ser.at(k, &[]) - p.at[k]).abs() < 1e-14, "{frame:?}");
                for a in 0..3 {
                    assert!((ser.at(k, &[a]) - p.d_at[k][a]).abs() < 1e-14);
                    assert!((ser.rate(k, a) - p.d_angle[k][a]).abs() < 1e-15);
                    for b in 0..3 {
                        assert!((ser.at(k, &[a, b]) - p.dd_at[k][a * 3 + b]).abs() < 1e-14);
                    }
                }
            }
        }
    }

    #[test]
    fn second_derivatives_of_the_kinematics_equal_differences_of_the_first() {
        for frame in [Frame::Centre, Frame::Link(1)] {
            let ch = chain(frame);
            let s = [0.4, -0.7, 0.25];
            let ser = PoseSeries::new(&ch, &s);
            let h = 1e-4;
            for b in 0..3 {
                // fourth-order central differences of the exact first derivatives along b
                let mut fd_f = vec![vec![0.0; 3 * 4 * 6]; 3];
                let mut fd_b = vec![vec![0.0; 36]; 3];
                for (m, w) in [(-2.0, 1.0), (-1.0, -8.0), (1.0, 8.0), (2.0, -1.0)] {
                    let mut sp = s;
                    sp[b] += m * h;
                    let p = ch.poses(&sp);
                    for a in 0..3 {
                        for (f, v) in fd_f[a].iter_mut().zip(p.fields_derivative(a)) {
                            *f += w * v / (12.0 * h);
                        }
                        for (f, v) in fd_b[a].iter_mut().zip(ch.body_form_derivative(&p, a)) {
                            *f += w * v / (12.0 * h);
                        }
                    }
                }
                for a in 0..3 {
                    let f2 = ch.fields_second_derivative(&ser, a, b);
                    let b2 = ch.body_form_second_derivative(&ser, a, b);
                    let ef = f2
                        .iter()
                        .zip(&fd_f[a])
                        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
                    let eb = b2
                        .iter()
                        .zip(&fd_b[a])
                        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
                    assert!(
                        ef < 1e-10 && eb < 1e-10,
                        "{frame:?} {a} {b}: {ef:.1e} {eb:.1e}"
                    );
                }
            }
            // symmetric in the pair
            let (x, y) = (
                ch.body_form_second_derivative(&ser, 0, 2),
                ch.body_form_second_derivative(&ser, 2, 0),
            );
            assert!(x.iter().zip(&y).all(|(p, q)| (p - q).abs() < 1e-14));
        }
    }
}
