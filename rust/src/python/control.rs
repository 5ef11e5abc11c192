//! `_core.ControlSystem`: a control-affine system (a compiled tape or the full swimmer) with its
//! brackets, ranks and scans.

use super::runner::{chunked, detach};
use super::shape::Shape;
use super::swimmer::Swimmer;
use crate::api::control::{check_depth, check_tol, rank, scan, Source, TapeSource, Workspace};
use crate::api::control::{BoxedFields, ChainFields, SwimmerFields};
use crate::api::control::{Op, Tape};
use crate::api::error::Error;
use crate::api::mass::{cached_model, second_derivative_error, SECOND_TOL};
use crate::api::run::on_pool;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

enum Src {
    Tape(TapeSource),
    Swimmer(SwimmerFields),
    Chain(ChainFields),
}

impl Src {
    fn get(&self) -> &dyn Source {
        match self {
            Src::Tape(t) => t,
            Src::Swimmer(s) => s,
            Src::Chain(c) => c,
        }
    }
}

/// A control-affine system `q' = f(q) + sum_i g_i(q) u_i`.
#[pyclass(module = "swimrs._core", frozen)]
pub struct ControlSystem {
    src: Src,
}

type Mat<'py> = Bound<'py, PyArray2<f64>>;
/// Words as `(left field or -1, right word or field)` and their levels.
type Words = (Vec<(i64, usize)>, Vec<usize>);
/// Rank, singular values, spanning word indices, column norms, word values `(n_words, dim)`.
type RankOut<'py> = (
    usize,
    Bound<'py, PyArray1<f64>>,
    Vec<usize>,
    Vec<f64>,
    Mat<'py>,
);

fn mat(py: Python<'_>, r: usize, c: usize, v: Vec<f64>) -> PyResult<Mat<'_>> {
    let a = Array2::from_shape_vec((r, c), v)
        .map_err(|_| Error::Solver("internal: bad result shape".into()))?;
    Ok(a.into_pyarray(py))
}

impl ControlSystem {
    fn workspace(&self, depth: usize, strong: bool) -> PyResult<Workspace> {
        Ok(Workspace::with_algebra(self.src.get(), depth, strong)?)
    }
}

#[pymethods]
impl ControlSystem {
    /// A system from a tape: `ops` as `(code, a, b, c)`, `fields[k][i]` a register or `None`.
    #[staticmethod]
    #[pyo3(signature = (ops, dim, fields, drift, shape=None, shape_offset=0))]
    fn from_tape(
        ops: Vec<(String, u32, u32, f64)>,
        dim: usize,
        fields: Vec<Vec<Option<u32>>>,
        drift: bool,
        shape: Option<&Shape>,
        shape_offset: usize,
    ) -> PyResult<Self> {
        let ops = ops
            .iter()
            .map(|(c, a, b, x)| Op::parse(c, *a, *b, *x))
            .collect::<crate::api::error::Result<Vec<_>>>()?;
        if fields.len() < 1 + usize::from(drift) {
            return Err(Error::Input("the system needs at least one control field".into()).into());
        }
        let shape = shape.map(|s| (s.inner.clone(), shape_offset));
        if let Some((s, o)) = &shape {
            if o + s.n_params() > dim {
                return Err(Error::Input(format!(
                    "shape parameters at {o}..{} exceed the state dimension {dim}",
                    o + s.n_params()
                ))
                .into());
            }
        }
        Ok(ControlSystem {
            src: Src::Tape(TapeSource {
                tape: Tape::new(ops, dim, fields, &[])?,
                drift,
                shape,
            }),
        })
    }

    /// The full swimmer; `free`: impulse in the state (drift), else `p = 0`.
    #[staticmethod]
    fn from_swimmer(model: &Swimmer, free: bool) -> PyResult<Self> {
        Ok(ControlSystem {
            src: Src::Swimmer(SwimmerFields::new(model.inner.clone(), free)?),
        })
    }

    /// An articulated chain; `free`: impulse in the state (drift), else `p = 0`.
    #[staticmethod]
    fn from_chain(model: &super::chain::Chain, free: bool) -> PyResult<Self> {
        Ok(ControlSystem {
            src: Src::Chain(ChainFields::new(model.inner.clone(), free)?),
        })
    }

    /// State dimension.
    #[getter]
    fn dim(&self) -> usize {
        self.src.get().tape().dim
    }

    /// Whether field 0 is a drift.
    #[getter]
    fn drift(&self) -> bool {
        self.src.get().drift()
    }

    /// Number of fields (drift included).
    #[getter]
    fn n_fields(&self) -> usize {
        self.src.get().tape().fields.len()
    }

    /// The largest bracket depth.
    #[getter]
    fn max_depth(&self) -> usize {
        self.src.get().max_depth()
    }

    /// The bracket words of `depth` as `(left field, right word)` (`left = -1`: a field);
    /// `strong = false` leaves the drift out of the brackets.
    #[pyo3(signature = (depth, strong=true))]
    fn words(&self, depth: usize, strong: bool) -> PyResult<Words> {
        let ws = self.workspace(depth, strong)?;
        let w = ws
            .words
            .iter()
            .map(|w| match *w {
                crate::api::control::Word::Field(k) => Ok((-1, k)),
                crate::api::control::Word::Bracket(x, v) => Ok((x as i64, v)),
                crate::api::control::Word::Pair(..) => Err(Error::Solver(
                    "internal: a generated word list holds a pair".into(),
                )),
            })
            .collect::<crate::api::error::Result<Vec<_>>>()?;
        Ok((w, ws.level))
    }

    /// Values `(n_fields, dim)` and Jacobians `(n_fields, dim, dim)` of the fields at `q`.
    fn fields<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<(Mat<'py>, Bound<'py, numpy::PyArray3<f64>>)> {
        let q = super::convert::vec1(&q);
        let mut ws = self.workspace(1.min(self.src.get().max_depth()), true)?;
        let (v, j) = detach(py, || ws.jacobians(self.src.get(), &q))?;
        let (nf, d) = (self.n_fields(), self.dim());
        let jac = numpy::ndarray::Array3::from_shape_vec((nf, d, d), j)
            .map_err(|_| Error::Solver("internal: bad result shape".into()))?;
        Ok((mat(py, nf, d, v)?, jac.into_pyarray(py)))
    }

    /// Values `(n_words, dim)` of every bracket word of `depth` at `q`.
    #[pyo3(signature = (q, depth, strong=true))]
    fn brackets<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'py, f64>,
        depth: usize,
        strong: bool,
    ) -> PyResult<Mat<'py>> {
        let q = super::convert::vec1(&q);
        let mut ws = self.workspace(depth, strong)?;
        detach(py, || ws.brackets(self.src.get(), &q))?;
        mat(py, ws.words.len(), self.dim(), ws.values)
    }

    /// Values `(n_words, dim)` at `q` of a list of words, each `(-1, field)` or `(a, b)` for the
    /// bracket `[word a, word b]` of earlier entries.
    fn word_values<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'py, f64>,
        words: Vec<(i64, usize)>,
    ) -> PyResult<Mat<'py>> {
        use crate::api::control::Word;
        let q = super::convert::vec1(&q);
        let list: Vec<Word> = words
            .iter()
            .map(|&(a, b)| {
                if a < 0 {
                    Word::Field(b)
                } else {
                    Word::Pair(a as usize, b)
                }
            })
            .collect();
        let n = list.len();
        let mut ws = Workspace::with_words(self.src.get(), list)?;
        detach(py, || ws.brackets(self.src.get(), &q))?;
        mat(py, n, self.dim(), ws.values)
    }

    /// `(rank, singular values, spanning word indices, column norms, word values)` at `q`.
    #[pyo3(signature = (q, depth, tol, strong=true))]
    fn rank<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'py, f64>,
        depth: usize,
        tol: f64,
        strong: bool,
    ) -> PyResult<RankOut<'py>> {
        check_depth(depth, self.max_depth())?;
        check_tol(tol)?;
        let q = super::convert::vec1(&q);
        let mut ws = self.workspace(depth, strong)?;
        let dim = self.dim();
        let r = detach(py, || -> crate::api::error::Result<_> {
            ws.brackets(self.src.get(), &q)?;
            Ok(rank(&ws.values, dim, ws.words.len(), tol))
        })?;
        let n = ws.words.len();
        Ok((
            r.rank,
            PyArray1::from_vec(py, r.singular_values),
            r.spanning,
            r.column_norms,
            mat(py, n, dim, ws.values)?,
        ))
    }

    /// Ranks and singular values at the rows of `states` (`(k, dim)`): rows
    /// `(state, rank, singular values)`, GIL released, Ctrl-C and `progress` between chunks.
    #[pyo3(signature = (states, depth, tol, progress=None, strong=true))]
    fn ranks<'py>(
        &self,
        py: Python<'py>,
        states: PyReadonlyArray2<'py, f64>,
        depth: usize,
        tol: f64,
        progress: Option<&Bound<'py, PyAny>>,
        strong: bool,
    ) -> PyResult<Mat<'py>> {
        let (rows, k, width) = super::convert::rows2(&states);
        let dim = self.dim();
        if width != dim {
            return Err(
                Error::Input(format!("each state must have {dim} entries, got {width}")).into(),
            );
        }
        check_depth(depth, self.max_depth())?;
        check_tol(tol)?;
        let w = scan::row_width(dim);
        let out = chunked(py, "rank rows", k, w, progress, |start, m, out| {
            scan::ranks(
                self.src.get(),
                depth,
                strong,
                &rows[start * dim..(start + m) * dim],
                start as u64,
                tol,
                out,
            )
        })?;
        mat(py, k, w, out)
    }

    /// Scan states `start..start + count` (rows `(state, rank, singular values)`), GIL released,
    /// in chunks of under a second with Ctrl-C checks and `progress(done, total)` between them.
    /// With `local` (the full radial swimmer at depth 1 or 2), the input jets come from the
    /// swimmer's certified box model of the rigid rows on the scan's shape box where one can be
    /// certified (`mass::local`; at depth 2 its second derivatives checked too), else from the
    /// solve.
    #[pyo3(signature = (depth, low, high, seed, start, count, tol, progress=None, strong=true, local=false))]
    fn scan<'py>(
        &self,
        py: Python<'py>,
        depth: usize,
        low: PyReadonlyArray1<'py, f64>,
        high: PyReadonlyArray1<'py, f64>,
        seed: u64,
        start: u64,
        count: usize,
        tol: f64,
        progress: Option<&Bound<'py, PyAny>>,
        strong: bool,
        local: bool,
    ) -> PyResult<Mat<'py>> {
        let (low, high) = (super::convert::vec1(&low), super::convert::vec1(&high));
        let dim = self.dim();
        check_depth(depth, self.max_depth())?;
        check_tol(tol)?;
        scan::check_box(&low, &high, dim)?;
        let boxed = match &self.src {
            Src::Swimmer(f) if local && depth <= 2 => {
                let k = f.offset();
                let (lo, hi) = (&low[k..], &high[k..]);
                let sw = f.swimmer();
                py.detach(|| {
                    on_pool(|| -> crate::api::error::Result<Option<BoxedFields<'_>>> {
                        let Some(model) = cached_model(sw, lo, hi, lo, hi)? else {
                            return Ok(None);
                        };
                        // depth 2 needs the rows' Hessian: the box serves it where its
                        // second derivatives pass their check, else the solve serves all
                        let second =
                            depth == 2 && second_derivative_error(sw, &model)? <= SECOND_TOL;
                        Ok((depth == 1 || second).then_some(BoxedFields {
                            fields: f,
                            model,
                            second,
                        }))
                    })
                })?
            }
            _ => None,
        };
        let src: &dyn Source = match &boxed {
            Some(b) => b,
            None => self.src.get(),
        };
        let w = scan::row_width(dim);
        let out = chunked(py, "rank scan", count, w, progress, |first, _, out| {
            scan::scan(
                src,
                depth,
                strong,
                &low,
                &high,
                seed,
                start + first as u64,
                tol,
                out,
            )
        })?;
        mat(py, count, w, out)
    }
}
