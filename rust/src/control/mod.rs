//! Controllability (the paper's Section 4): control vector fields, Lie brackets with exact
//! Jacobians, the rank of the bracket distribution at a state, and Monte Carlo scans.
//!
//! A control-affine system `q' = f(q) + sum_i g_i(q) u_i` (eq. (4.2), sist_non_lin_affine) is a
//! [`Source`]: a [`tape::Tape`] computing its fields, plus any input jets (the full swimmer's
//! connection and `M_r^-1`, from exact shape derivatives). Brackets of depth `d` need the fields'
//! derivatives to order `d`, which the tape produces exactly on jets ([`jet`]).
//!
//! **Rank.** The columns (one per bracket word) are scaled to unit length — brackets of higher
//! depth carry higher powers of eps and of the state's units, and the rank must not depend on
//! them — and the rank is the number of singular values above `tol * sigma_max`. A column whose
//! norm is below [`ZERO_COLUMN`] times the largest is treated as zero (rounding noise of an
//! identically vanishing bracket must not count).

pub mod bracket;
pub mod chain;
pub use crate::jet;
pub mod scan;
pub mod svd;
pub mod swimmer;
pub mod tape;

use crate::error::{require_finite, require_len, Error, Result};
use crate::jet::JetSpace;
use crate::shape::Shape;
use bracket::Word;
use nalgebra::DMatrix;
use tape::Tape;

/// Default relative rank tolerance on the singular values of the unit-column matrix.
pub const DEFAULT_TOL: f64 = 1e-8;
/// Columns shorter than this times the longest count as zero.
pub const ZERO_COLUMN: f64 = 1e-12;

/// A control-affine system whose fields a tape computes.
pub trait Source: Sync {
    /// The fields (drift first when [`Source::drift`]).
    fn tape(&self) -> &Tape;
    /// Whether field 0 is a drift.
    fn drift(&self) -> bool;
    /// The largest bracket depth the source supports (derivative order of its inputs).
    fn max_depth(&self) -> usize;
    /// Number of input jets.
    fn n_inputs(&self) -> usize;
    /// Checks the state (admissible shape) and fills the input jets of order `r`.
    fn prepare(&self, q: &[f64], space: &JetSpace, r: usize, inputs: &mut [f64]) -> Result<()>;
}

/// A tape with no inputs, optionally checking the shape parameters `q[offset..]`.
#[derive(Clone, Debug)]
pub struct TapeSource {
    /// The fields.
    pub tape: Tape,
    /// Field 0 is a drift.
    pub drift: bool,
    /// A shape family whose admissible set `q[offset..offset + n]` must respect.
    pub shape: Option<(Shape, usize)>,
}

impl Source for TapeSource {
    fn tape(&self) -> &Tape {
        &self.tape
    }
    fn drift(&self) -> bool {
        self.drift
    }
    fn max_depth(&self) -> usize {
        crate::limits::MAX_ORDER
    }
    fn n_inputs(&self) -> usize {
        0
    }
    fn prepare(&self, q: &[f64], _: &JetSpace, _: usize, _: &mut [f64]) -> Result<()> {
        if let Some((shape, o)) = &self.shape {
            shape.validate(&q[*o..*o + shape.n_params()])?;
        }
        Ok(())
    }
}

/// Buffers for the brackets of one source at one depth (one per thread).
#[derive(Clone, Debug)]
pub struct Workspace {
    /// Jet tables of order `depth` in the tape's variables.
    pub space: JetSpace,
    /// The words and their levels.
    pub words: Vec<Word>,
    /// Level of each word.
    pub level: Vec<usize>,
    tables: Vec<[crate::jet::MulTable; 2]>,
    regs: Vec<f64>,
    inputs: Vec<f64>,
    work: Vec<f64>,
    jets: Vec<f64>,
    deps: Vec<u64>,
    tmp: Vec<f64>,
    /// Values of the words at the last state, column-major `dim x words`.
    pub values: Vec<f64>,
}

/// Fails unless `1 <= depth <= max`.
pub fn check_depth(depth: usize, max: usize) -> Result<()> {
    if depth == 0 || depth > max {
        return Err(Error::Input(format!(
            "depth={depth} is out of range: 1 <= depth <= {max} for this model (depth d takes \
             brackets of up to d + 1 fields)"
        )));
    }
    Ok(())
}

impl Workspace {
    /// Buffers for `src` at bracket depth `depth` (0 gives the fields' values only), the
    /// strong accessibility algebra when `src` has a drift.
    pub fn new(src: &dyn Source, depth: usize) -> Result<Self> {
        Self::with_algebra(src, depth, true)
    }

    /// As [`Workspace::new`]; `strong = false` leaves the drift out of the brackets (the Lie
    /// algebra of the control fields alone).
    pub fn with_algebra(src: &dyn Source, depth: usize, strong: bool) -> Result<Self> {
        if depth > src.max_depth() {
            check_depth(depth, src.max_depth())?;
        }
        let tape = src.tape();
        let space = JetSpace::new(tape.vars.len(), depth);
        let (words, level) = bracket::words(tape.fields.len(), src.drift(), depth, strong);
        let nc = space.ncoef;
        let dim = tape.dim;
        Ok(Workspace {
            tables: tape.tables(&space),
            regs: vec![0.0; tape.ops.len() * nc],
            inputs: vec![0.0; src.n_inputs() * nc],
            work: vec![0.0; 4 * nc],
            jets: vec![0.0; words.len() * dim * nc],
            deps: vec![0; words.len() * dim],
            tmp: vec![0.0; nc],
            values: vec![0.0; words.len() * dim],
            space,
            words,
            level,
        })
    }

    /// Buffers for a given list of words (see [`bracket::Word`]; references point to earlier
    /// entries), at the order its deepest word needs.
    pub fn with_words(src: &dyn Source, words: Vec<Word>) -> Result<Self> {
        let tape = src.tape();
        let level = bracket::levels(&words, tape.fields.len()).ok_or_else(|| {
            Error::Input(
                "a bracket word names a field that does not exist or a word that is not \
                 earlier in the list"
                    .into(),
            )
        })?;
        let depth = level.iter().copied().max().unwrap_or(0);
        check_depth(depth.max(1), src.max_depth())?;
        let mut ws = Self::with_algebra(src, depth, true)?;
        let dim = tape.dim;
        let nc = ws.space.ncoef;
        ws.jets = vec![0.0; words.len() * dim * nc];
        ws.deps = vec![0; words.len() * dim];
        ws.values = vec![0.0; words.len() * dim];
        ws.words = words;
        ws.level = level;
        Ok(ws)
    }

    /// Evaluates the tape's registers at `q` (order of the workspace).
    fn registers(&mut self, src: &dyn Source, q: &[f64]) -> Result<()> {
        let tape = src.tape();
        require_len("state q", q, tape.dim)?;
        require_finite("state q", q)?;
        let r = self.space.order;
        src.prepare(q, &self.space, r, &mut self.inputs)?;
        tape.eval(
            &self.space,
            &self.tables,
            q,
            &self.inputs,
            &mut self.regs,
            &mut self.work,
            r,
        )
    }

    /// The values of every word at `q` into [`Workspace::values`].
    pub fn brackets(&mut self, src: &dyn Source, q: &[f64]) -> Result<()> {
        self.registers(src, q)?;
        let tape = src.tape();
        bracket::evaluate(
            tape,
            &self.space,
            &self.regs,
            &self.words,
            &self.level,
            &mut self.jets,
            &mut self.deps,
            &mut self.tmp,
        )?;
        let nc = self.space.ncoef;
        for (i, v) in self.values.iter_mut().enumerate() {
            *v = self.jets[i * nc];
        }
        Ok(())
    }

    /// The fields' values and first derivatives at `q`: `(values[k][a], jac[k][a][b])` with
    /// `jac` over every state coordinate (zero where the field does not depend on it).
    pub fn jacobians(&mut self, src: &dyn Source, q: &[f64]) -> Result<(Vec<f64>, Vec<f64>)> {
        self.registers(src, q)?;
        let tape = src.tape();
        let (dim, nc) = (tape.dim, self.space.ncoef);
        let nf = tape.fields.len();
        let mut val = vec![0.0; nf * dim];
        let mut jac = vec![0.0; nf * dim * dim];
        for (k, f) in tape.fields.iter().enumerate() {
            for (a, reg) in f.iter().enumerate() {
                if let Some(r) = reg {
                    let j = &self.regs[*r as usize * nc..][..nc];
                    val[k * dim + a] = j[0];
                    if self.space.order > 0 {
                        for (b, &sb) in tape.vars.iter().enumerate() {
                            jac[(k * dim + a) * dim + sb] = j[self.space.linear(b)];
                        }
                    }
                }
            }
        }
        Ok((val, jac))
    }
}

/// The rank of a set of vectors (columns of `values`, `dim x m`, column-major).
#[derive(Clone, Debug, PartialEq)]
pub struct Rank {
    /// Numerical rank.
    pub rank: usize,
    /// Singular values of the unit-column matrix, descending, `dim` of them (zero-padded).
    pub singular_values: Vec<f64>,
    /// Columns of a spanning set, greedily in order (each adds a direction).
    pub spanning: Vec<usize>,
    /// Euclidean norm of each column before scaling.
    pub column_norms: Vec<f64>,
}

/// Buffers for [`rank_into`] (one per thread).
#[derive(Clone, Debug)]
pub struct RankWork {
    norms: Vec<f64>,
    scaled: Vec<f64>,
    keep: Vec<usize>,
    svd: svd::SvdWork,
}

impl RankWork {
    /// Buffers for `dim x m` matrices.
    pub fn new(dim: usize, m: usize) -> Self {
        RankWork {
            norms: vec![0.0; m],
            scaled: vec![0.0; dim * m],
            keep: Vec::with_capacity(m),
            svd: svd::SvdWork::new(dim, m),
        }
    }
}

/// The rank of the columns of `values` (`dim x m`, column-major) and their singular values
/// (`sv`, `dim` of them, descending, zero-padded), after the scaling of the module notes.
pub fn rank_into(
    values: &[f64],
    dim: usize,
    m: usize,
    tol: f64,
    w: &mut RankWork,
    sv: &mut [f64],
) -> usize {
    let mut big: f64 = 0.0;
    for j in 0..m {
        let n = values[j * dim..(j + 1) * dim]
            .iter()
            .map(|v| v * v)
            .sum::<f64>()
            .sqrt();
        w.norms[j] = n;
        big = big.max(n);
    }
    w.keep.clear();
    for j in 0..m {
        if big > 0.0 && w.norms[j] > ZERO_COLUMN * big {
            let c = w.keep.len();
            let inv = 1.0 / w.norms[j];
            for i in 0..dim {
                w.scaled[c * dim + i] = values[j * dim + i] * inv;
            }
            w.keep.push(j);
        }
    }
    sv[..dim].fill(0.0);
    let k = w.keep.len();
    if k == 0 {
        return 0;
    }
    let scaled = &w.scaled;
    w.svd
        .singular_values(dim, k, |c| &scaled[c * dim..(c + 1) * dim], sv);
    let cut = tol * sv[0];
    sv[..dim].iter().filter(|&&v| v > cut).count()
}

/// The numerical rank of the columns of `values` (see the module notes for the scaling), with
/// a greedy spanning subset.
pub fn rank(values: &[f64], dim: usize, m: usize, tol: f64) -> Rank {
    let mut w = RankWork::new(dim, m);
    let mut sv = vec![0.0; dim];
    let r = rank_into(values, dim, m, tol, &mut w, &mut sv);
    let a = DMatrix::from_fn(dim, w.keep.len(), |i, c| w.scaled[c * dim + i]);
    Rank {
        rank: r,
        spanning: greedy(&a, &w.keep, tol * sv[0]),
        singular_values: sv,
        column_norms: w.norms,
    }
}

/// Columns of `a` (unit length, original indices `keep`) that each add a direction: modified
/// Gram–Schmidt, twice, accepting a residual above `cut`.
fn greedy(a: &DMatrix<f64>, keep: &[usize], cut: f64) -> Vec<usize> {
    let dim = a.nrows();
    let mut basis: Vec<Vec<f64>> = Vec::new();
    let mut out = Vec::new();
    for (c, &j) in keep.iter().enumerate() {
        if basis.len() == dim {
            break;
        }
        let mut v: Vec<f64> = a.column(c).iter().copied().collect();
        for _ in 0..2 {
            for b in &basis {
                let d: f64 = v.iter().zip(b).map(|(x, y)| x * y).sum();
                for (x, y) in v.iter_mut().zip(b) {
                    *x -= d * y;
                }
            }
        }
        let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if n > cut.max(1e-12) {
            basis.push(v.iter().map(|x| x / n).collect());
            out.push(j);
        }
    }
    out
}

/// Fails unless `tol` is in `(0, 1)`.
pub fn check_tol(tol: f64) -> Result<()> {
    if !(tol > 0.0 && tol < 1.0) {
        return Err(Error::Input(format!(
            "tol={tol} is out of range: 0 < tol < 1 (relative to the largest singular value)"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests;
