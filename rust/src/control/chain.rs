//! The control system of an articulated chain: the fields of eq. (4.2) with the chain's `A`
//! and `M_r^-1` as input jets to first order (their exact first shape derivatives,
//! [`crate::mass::chain`]), so brackets of depth 1 are exact; deeper ones need the chain's
//! second derivatives, which it does not provide yet (refused by [`Source::max_depth`]).

use super::swimmer::{fields_tape, taylor_jet};
use super::tape::Tape;
use super::Source;
use crate::error::{Error, Result};
use crate::jet::JetSpace;
use crate::mass::chain::ChainModel;
use nalgebra::Matrix3;

/// A chain swimmer as a control system.
#[derive(Clone, Debug)]
pub struct ChainFields {
    model: ChainModel,
    tape: Tape,
    free: bool,
    offset: usize,
}

impl ChainFields {
    /// The control system of `model`; `free`: the impulse is a state (drift), otherwise `p = 0`.
    pub fn new(model: ChainModel, free: bool) -> Result<Self> {
        let (tape, offset) = fields_tape(model.n_params(), free)?;
        Ok(ChainFields {
            model,
            tape,
            free,
            offset,
        })
    }
}

impl Source for ChainFields {
    fn tape(&self) -> &Tape {
        &self.tape
    }
    fn drift(&self) -> bool {
        self.free
    }
    fn max_depth(&self) -> usize {
        1
    }
    fn n_inputs(&self) -> usize {
        3 * self.model.n_params() + if self.free { 9 } else { 0 }
    }
    fn prepare(&self, q: &[f64], space: &JetSpace, r: usize, inputs: &mut [f64]) -> Result<()> {
        if r > 1 {
            return Err(Error::Input(format!(
                "brackets of a chain need derivatives of order {r}; chains provide order 1 \
                 (depth 1)"
            )));
        }
        let n = self.model.n_params();
        let d = 3 + n;
        let s = &q[self.offset..];
        let (full, d1, info) = self.model.mass_form_derivatives(s)?;
        let (a, da) = self.model.connection_derivatives_from(&full, &d1, info)?;
        let vars: Vec<usize> = (0..n)
            .map(|l| {
                self.tape
                    .vars
                    .binary_search(&(self.offset + l))
                    .unwrap_or(0)
            })
            .collect();
        let nc = space.ncoef;
        let mut dv = vec![0.0; n];
        for i in 0..3 {
            for j in 0..n {
                for (l, dv) in dv.iter_mut().enumerate() {
                    *dv = da[l][i * n + j];
                }
                let slot = i * n + j;
                let out = &mut inputs[slot * nc..(slot + 1) * nc];
                taylor_jet(space, &vars, a[i * n + j], &dv, &[], r, out);
            }
        }
        if self.free {
            let mr = Matrix3::from_fn(|i, j| full[i * d + j]);
            let minv = mr
                .try_inverse()
                .ok_or_else(|| Error::Solver("M_r is singular".into()))?;
            // d(M_r^-1) = -M_r^-1 dM_r M_r^-1
            let dminv: Vec<Matrix3<f64>> = d1
                .iter()
                .map(|dq| -minv * Matrix3::from_fn(|i, j| dq[i * d + j]) * minv)
                .collect();
            for k in 0..3 {
                for l in 0..3 {
                    for (m, dv) in dv.iter_mut().enumerate() {
                        *dv = dminv[m][(k, l)];
                    }
                    let slot = 3 * n + 3 * k + l;
                    let out = &mut inputs[slot * nc..(slot + 1) * nc];
                    taylor_jet(space, &vars, minv[(k, l)], &dv, &[], r, out);
                }
            }
        }
        Ok(())
    }
}
