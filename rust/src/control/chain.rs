//! The control system of an articulated chain: the fields of eq. (4.2) with the chain's `A`
//! and `M_r^-1` as input jets to second order (their exact first and second shape derivatives,
//! [`crate::mass::chain::ChainModel::rigid_taylor`]), so brackets up to depth 2 are exact.

use super::swimmer::{fields_tape, fill_taylor, jet_vars};
use super::tape::Tape;
use super::Source;
use crate::error::{Error, Result};
use crate::jet::JetSpace;
use crate::mass::chain::ChainModel;

/// The deepest bracket a chain's exact derivatives serve (order 2 of `A` and `M_r^-1`).
pub const CHAIN_DEPTH: usize = 2;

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
        CHAIN_DEPTH
    }
    fn n_inputs(&self) -> usize {
        3 * self.model.n_params() + if self.free { 9 } else { 0 }
    }
    fn prepare(&self, q: &[f64], space: &JetSpace, r: usize, inputs: &mut [f64]) -> Result<()> {
        if r > CHAIN_DEPTH {
            return Err(Error::Input(format!(
                "brackets of a chain need derivatives of order {r}; chains provide order \
                 {CHAIN_DEPTH} (depth {CHAIN_DEPTH})"
            )));
        }
        let n = self.model.n_params();
        let t = self.model.rigid_taylor(&q[self.offset..], r)?;
        let vars = jet_vars(&self.tape, self.offset, n);
        fill_taylor(&t, space, &vars, self.free, r, inputs);
        Ok(())
    }
}
