//! The control system of the full swimmer (eq. (3.44), Ham_reconstr written as eq. (4.2),
//! sist_non_lin_affine).
//!
//! With `xi = M_r^-1 p - A(s) u`, the reconstruction `(d', theta') = (R(theta) xi_12, xi_3)` and
//! the impulse rows `p' = (xi_3 p2, -xi_3 p1, xi_2 p1 - xi_1 p2)` are linear in `xi`, so
//! - the drift `f` is those rows with `xi = M_r^-1 p` (and `s' = 0`);
//! - the control field `g_i` is those rows with `xi = -A_i` (column `i` of `A`) and `s' = e_i`.
//!
//! With `impulse = "zero"` the invariant set `p = 0` has the driftless system on
//! `(d1, d2, theta, s)`: the same `g_i` without the impulse rows. `A` and `M_r^-1` enter the
//! tape as input jets built from their exact shape derivatives: `mass::rigid_taylor` to order 2,
//! the multivariate jets of `mass::jets` above, so brackets of every depth up to
//! `limits::MAX_ORDER` are exact.

use super::tape::{Op, Tape};
use super::Source;
use crate::error::Result;
use crate::fluid::resolution::SolverInfo;
use crate::jet::{monomials, JetSpace};
use crate::mass::taylor::RigidTaylor;
use crate::model::Swimmer;
use crate::quadrature::chebyshev::ChebBox;
use std::collections::HashMap;
use std::sync::Arc;

/// The full swimmer as a control system.
#[derive(Clone, Debug)]
pub struct SwimmerFields {
    model: Swimmer,
    tape: Tape,
    free: bool,
    offset: usize,
}

/// Appends operations and returns their registers.
struct Builder(Vec<Op>);

impl Builder {
    fn op(&mut self, o: Op) -> u32 {
        self.0.push(o);
        (self.0.len() - 1) as u32
    }
    fn mul(&mut self, a: u32, b: u32) -> u32 {
        self.op(Op::Mul(a, b))
    }
    fn add(&mut self, a: u32, b: u32) -> u32 {
        self.op(Op::Add(a, b))
    }
    fn sub(&mut self, a: u32, b: u32) -> u32 {
        self.op(Op::Sub(a, b))
    }
    /// The rows of `xi`: `R(theta) (xi1, xi2)`, `xi3` and, with `p`, the impulse rows.
    fn rows(&mut self, xi: [u32; 3], c: u32, sn: u32, p: Option<[u32; 3]>) -> Vec<Option<u32>> {
        let (a, b) = (self.mul(c, xi[0]), self.mul(sn, xi[1]));
        let d1 = self.sub(a, b);
        let (a, b) = (self.mul(sn, xi[0]), self.mul(c, xi[1]));
        let d2 = self.add(a, b);
        let mut out = vec![Some(d1), Some(d2), Some(xi[2])];
        if let Some(p) = p {
            let r1 = self.mul(xi[2], p[1]);
            let t = self.mul(xi[2], p[0]);
            let r2 = self.op(Op::Neg(t));
            let (a, b) = (self.mul(xi[1], p[0]), self.mul(xi[0], p[1]));
            let r3 = self.sub(a, b);
            out.extend([Some(r1), Some(r2), Some(r3)]);
        }
        out
    }
}

/// The tape of the fields of eq. (4.2) for `n` shape parameters, with inputs `A` (`3 n`) and,
/// when `free`, `M_r^-1` (9), and the index of the first shape parameter in the state.
pub(crate) fn fields_tape(n: usize, free: bool) -> Result<(Tape, usize)> {
    let offset = if free { 6 } else { 3 };
    let dim = offset + n;
    let mut b = Builder(Vec::new());
    let th = b.op(Op::Var(2));
    let c = b.op(Op::Cos(th));
    let sn = b.op(Op::Sin(th));
    let one = b.op(Op::Const(1.0));
    let mut fields = Vec::new();
    let p = if free {
        let p: Vec<u32> = (0..3).map(|k| b.op(Op::Var(3 + k))).collect();
        let p = [p[0], p[1], p[2]];
        let mut v = [0u32; 3];
        for (k, vk) in v.iter_mut().enumerate() {
            let m: Vec<u32> = (0..3)
                .map(|l| {
                    let e = b.op(Op::Input(3 * n + 3 * k + l));
                    b.mul(e, p[l])
                })
                .collect();
            let t = b.add(m[0], m[1]);
            *vk = b.add(t, m[2]);
        }
        let mut f = b.rows(v, c, sn, Some(p));
        f.resize(dim, None);
        fields.push(f);
        Some(p)
    } else {
        None
    };
    for i in 0..n {
        let w: Vec<u32> = (0..3)
            .map(|k| {
                let a = b.op(Op::Input(k * n + i));
                b.op(Op::Neg(a))
            })
            .collect();
        let mut g = b.rows([w[0], w[1], w[2]], c, sn, p);
        g.resize(dim, None);
        g[offset + i] = Some(one);
        fields.push(g);
    }
    let shape_vars: Vec<usize> = (offset..dim).collect();
    let tape = Tape::new(b.0, dim, fields, &shape_vars)?;
    Ok((tape, offset))
}

impl SwimmerFields {
    /// The control system of `model`; `free`: the impulse is a state (drift), otherwise `p = 0`.
    pub fn new(model: Swimmer, free: bool) -> Result<Self> {
        let n = model.n_params();
        if n == 0 {
            return Err(crate::error::Error::Input(
                "the shape family has no parameters (a static curve): there are no controls".into(),
            ));
        }
        let (tape, offset) = fields_tape(n, free)?;
        Ok(SwimmerFields {
            model,
            tape,
            free,
            offset,
        })
    }
}

impl SwimmerFields {
    /// The jet-variable index of each shape parameter.
    fn jet_vars(&self, n: usize) -> Vec<usize> {
        jet_vars(&self.tape, self.offset, n)
    }

    /// The input jets to any order `r` from the multivariate jets of `A` and `M_r^-1`
    /// ([`crate::mass::jets`]), their monomials placed among the tape's jet variables.
    fn prepare_jets(
        &self,
        q: &[f64],
        space: &JetSpace,
        r: usize,
        inputs: &mut [f64],
    ) -> Result<()> {
        let n = self.model.n_params();
        let j = crate::mass::jets::rigid_jets(&self.model, &q[self.offset..], r)?;
        let index: HashMap<Vec<u8>, usize> = monomials(space.nvars, space.order)
            .into_iter()
            .enumerate()
            .map(|(i, m)| (m, i))
            .collect();
        let vars = self.jet_vars(n);
        let place: Vec<usize> = monomials(n, r)
            .iter()
            .map(|m| {
                let mut e = vec![0u8; space.nvars];
                for (l, &v) in vars.iter().enumerate() {
                    e[v] += m[l];
                }
                index[&e]
            })
            .collect();
        let nc = space.ncoef;
        let mut put = |slot: usize, c: &[f64]| {
            let out = &mut inputs[slot * nc..(slot + 1) * nc];
            out[..space.len(r)].fill(0.0);
            for (&k, v) in place.iter().zip(c) {
                out[k] = *v;
            }
        };
        for (slot, c) in j.a.iter().enumerate() {
            put(slot, c);
        }
        if self.free {
            for (k, c) in j.minv.iter().enumerate() {
                put(3 * n + k, c);
            }
        }
        Ok(())
    }
}

/// Writes the jet `v + sum_l d[l] x_l + (1/2) sum_lm d2[l m] x_l x_m` (over the jet variables
/// `vars[l]`) into `out`.
pub(crate) fn taylor_jet(
    space: &JetSpace,
    vars: &[usize],
    v: f64,
    d: &[f64],
    d2: &[f64],
    r: usize,
    out: &mut [f64],
) {
    out[..space.len(r)].fill(0.0);
    out[0] = v;
    if r >= 1 {
        for (l, &b) in vars.iter().enumerate() {
            out[space.linear(b)] = d[l];
        }
    }
    if r >= 2 {
        let n = vars.len();
        for l in 0..n {
            for m in l..n {
                let k = if l == m { 0.5 } else { 1.0 };
                out[space.quadratic(vars[l], vars[m])] = k * d2[l * n + m];
            }
        }
    }
}

impl Source for SwimmerFields {
    fn tape(&self) -> &Tape {
        &self.tape
    }
    fn drift(&self) -> bool {
        self.free
    }
    fn max_depth(&self) -> usize {
        crate::limits::MAX_ORDER
    }
    fn n_inputs(&self) -> usize {
        3 * self.model.n_params() + if self.free { 9 } else { 0 }
    }
    fn prepare(&self, q: &[f64], space: &JetSpace, r: usize, inputs: &mut [f64]) -> Result<()> {
        if r > 2 {
            return self.prepare_jets(q, space, r, inputs);
        }
        let t = crate::mass::rigid_taylor(&self.model, &q[self.offset..], r)?;
        self.fill_taylor(&t, space, r, inputs);
        Ok(())
    }
}

impl SwimmerFields {
    /// The swimmer.
    pub fn swimmer(&self) -> &Swimmer {
        &self.model
    }

    /// Index of the first shape parameter in the state.
    pub fn offset(&self) -> usize {
        self.offset
    }

    /// The input jets to order `r <= 2` from the value and derivatives of `A` and `M_r^-1`.
    fn fill_taylor(&self, t: &RigidTaylor, space: &JetSpace, r: usize, inputs: &mut [f64]) {
        let vars = self.jet_vars(self.model.n_params());
        fill_taylor(t, space, &vars, self.free, r, inputs);
    }
}

/// The tape's jet variables of the `n` shape parameters, which start at `offset` in the state.
pub(crate) fn jet_vars(tape: &Tape, offset: usize, n: usize) -> Vec<usize> {
    (0..n)
        .map(|l| tape.vars.binary_search(&(offset + l)).unwrap_or(0))
        .collect()
}

/// The input jets to order `r <= 2` of the fields' tape from the value and derivatives of `A`
/// (slots `i * n + j`) and, with a `free` impulse, of `M_r^-1` (slots `3 n + 3 k + l`), the
/// shape parameters being the tape's jet variables `vars`.
pub(crate) fn fill_taylor(
    t: &RigidTaylor,
    space: &JetSpace,
    vars: &[usize],
    free: bool,
    r: usize,
    inputs: &mut [f64],
) {
    let n = vars.len();
    let nc = space.ncoef;
    let mut d = vec![0.0; n];
    let mut d2 = vec![0.0; n * n];
    let mut put = |slot: usize, v: f64, d: &[f64], d2: &[f64]| {
        taylor_jet(
            space,
            vars,
            v,
            d,
            d2,
            r,
            &mut inputs[slot * nc..(slot + 1) * nc],
        );
    };
    for i in 0..3 {
        for j in 0..n {
            if r >= 1 {
                for l in 0..n {
                    d[l] = t.da[l][(i, j)];
                }
            }
            if r >= 2 {
                for lm in 0..n * n {
                    d2[lm] = t.d2a[lm][(i, j)];
                }
            }
            put(i * n + j, t.a[(i, j)], &d, &d2);
        }
    }
    if free {
        for k in 0..3 {
            for l in 0..3 {
                if r >= 1 {
                    for m in 0..n {
                        d[m] = t.dminv[m][(k, l)];
                    }
                }
                if r >= 2 {
                    for lm in 0..n * n {
                        d2[lm] = t.d2minv[lm][(k, l)];
                    }
                }
                put(3 * n + 3 * k + l, t.minv[(k, l)], &d, &d2);
            }
        }
    }
}

/// The full swimmer's control system with its input jets from a certified box model of the
/// rigid rows (`mass::local`) where the shape lies in the box: to order 1, and to order 2 when
/// `second`; higher orders and shapes outside from the solve. The box's values meet
/// `solver_tol` and its first derivatives 100 `solver_tol` at its off-grid checks; `second` is
/// for a box whose second derivatives met `mass::local::SECOND_TOL` `solver_tol` there.
pub struct BoxedFields<'a> {
    /// The swimmer's system.
    pub fields: &'a SwimmerFields,
    /// The box model.
    pub model: Arc<ChebBox>,
    /// Whether the box serves the second-order jets too.
    pub second: bool,
}

impl Source for BoxedFields<'_> {
    fn tape(&self) -> &Tape {
        self.fields.tape()
    }
    fn drift(&self) -> bool {
        self.fields.drift()
    }
    fn max_depth(&self) -> usize {
        self.fields.max_depth()
    }
    fn n_inputs(&self) -> usize {
        self.fields.n_inputs()
    }
    fn prepare(&self, q: &[f64], space: &JetSpace, r: usize, inputs: &mut [f64]) -> Result<()> {
        let s = &q[self.fields.offset..];
        if r > 1 + self.second as usize || !self.model.contains(s) {
            return self.fields.prepare(q, space, r, inputs);
        }
        let rows = if r == 2 {
            crate::mass::local::model_rows2(&self.model, s)
        } else {
            crate::mass::local::model_rows(&self.model, s)
        };
        let info = SolverInfo {
            method: "chebyshev",
            n: self.model.terms(),
            estimate: self.model.estimate,
            tol: self.fields.model.tol,
            strip: None,
            tried: vec![],
        };
        let t = RigidTaylor::from_rows(&rows, s.len(), info)?;
        self.fields.fill_taylor(&t, space, r, inputs);
        Ok(())
    }
}
