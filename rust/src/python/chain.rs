//! `_core.Chain`: an articulated swimmer (rigid links, revolute joints) in the fluid.

use super::convert::{array, complex_array, points, row_major, shape_rows, vec1};
use super::runner::{detach, run_rows};
use super::shape::make_curve;
use super::swimmer::{info_dict, resolution};
use crate::api::error::{Error, Result};
use crate::api::flow::chain as flow_chain;
use crate::api::flow::Motion;
use crate::api::fluid::SolverInfo;
use crate::api::mass::ChainModel;
use crate::api::scalar::Cx;
use crate::api::shape::{Chain as CoreChain, Frame, Link};
use numpy::{Complex64, PyArray1, PyArrayDyn, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A link as given: samples, corner indices, the two joints `(x, y)` and its mass.
type LinkArgs<'py> = (
    PyReadonlyArray1<'py, Complex64>,
    Option<Vec<i64>>,
    (f64, f64),
    (f64, f64),
    f64,
);

/// The chain's force, each link's force and the solve's report.
type Forces<'py> = ([f64; 3], Bound<'py, PyArrayDyn<f64>>, Bound<'py, PyDict>);

type Poses<'py> = (Bound<'py, PyArray1<Complex64>>, Bound<'py, PyArray1<f64>>);

/// Velocity, potential, stream function, pressure at points, and the solve's report.
type FlowArrays<'py> = (
    Bound<'py, PyArray1<Complex64>>,
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyDict>,
);

/// Two arrays: a value and its derivatives.
type Pair<'py> = (Bound<'py, PyArrayDyn<f64>>, Bound<'py, PyArrayDyn<f64>>);

type Blocks<'py> = (
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<f64>>,
);

/// An articulated chain swimmer: links, body frame, fluid and solver options.
#[pyclass(module = "swimrs._core", frozen)]
pub struct Chain {
    pub(crate) inner: ChainModel,
}

fn frame(name: &str) -> Result<Frame> {
    if name == "centre" || name == "center" {
        return Ok(Frame::Centre);
    }
    name.parse::<usize>().map(Frame::Link).map_err(|_| {
        Error::Input(format!(
            "frame={name:?} must be \"centre\" or the index of a link"
        ))
    })
}

#[pymethods]
impl Chain {
    /// Builds the chain model; `frame` is `"centre"` or a link index (as a string).
    #[new]
    #[pyo3(signature = (links, frame_, fluid_density, interaction, n_boundary=None, solver_tol=1e-12, max_boundary=None, margin=0.0))]
    #[allow(clippy::too_many_arguments)]
    fn new<'py>(
        links: Vec<LinkArgs<'py>>,
        frame_: &str,
        fluid_density: f64,
        interaction: bool,
        n_boundary: Option<i64>,
        solver_tol: f64,
        max_boundary: Option<i64>,
        margin: f64,
    ) -> PyResult<Self> {
        let links = links
            .into_iter()
            .map(|(p, c, prev, next, mass)| -> Result<Link> {
                let joint = |z: (f64, f64)| Cx::new(z.0, z.1);
                Ok(Link {
                    curve: make_curve(&points(&p), false, c)?,
                    prev: joint(prev),
                    next: joint(next),
                    mass,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let chain = CoreChain::new(links, frame(frame_)?)?;
        let res = resolution(n_boundary, max_boundary, true)?;
        let inner = ChainModel::new(chain, fluid_density, interaction, res, solver_tol, margin)?;
        Ok(Chain { inner })
    }

    /// Number of joint angles.
    #[getter]
    fn n_params(&self) -> usize {
        self.inner.n_params()
    }

    /// The relative tolerance of the exterior solves.
    #[getter]
    fn solver_tol(&self) -> f64 {
        self.inner.tol
    }

    /// `(M_r, N, M_d)` at `s` (n,).
    fn mass_matrices<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Blocks<'py>> {
        let s = vec1(&s);
        let n = self.inner.n_params();
        let d = 3 + n;
        let (full, _) = detach(py, || self.inner.mass_form(&s))?;
        let block = |r: std::ops::Range<usize>, c: std::ops::Range<usize>| -> Vec<f64> {
            r.flat_map(|i| c.clone().map(move |j| (i, j)))
                .map(|(i, j)| full[i * d + j])
                .collect()
        };
        Ok((
            array(py, (3, 3), block(0..3, 0..3))?,
            array(py, (3, n), block(0..3, 3..d))?,
            array(py, (n, n), block(3..d, 3..d))?,
        ))
    }

    /// Full mass matrices (k, 3 + n, 3 + n) for a batch `s` (k, n), in parallel over shapes.
    #[pyo3(signature = (s, progress=None))]
    fn mass_matrices_batch<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray2<'py, f64>,
        progress: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.inner.n_params();
        let (rows, k) = shape_rows(&s, n)?;
        let d = 3 + n;
        let full = run_rows(py, "mass matrices", &rows, n, d * d, progress, |r, out| {
            out.copy_from_slice(&self.inner.mass_form(r)?.0);
            Ok(())
        })?;
        array(py, (k, d, d), full)
    }

    /// The local connection (k, 3, n) for a batch `s` (k, n), in parallel over shapes.
    #[pyo3(signature = (s, progress=None))]
    fn connection_batch<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray2<'py, f64>,
        progress: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.inner.n_params();
        let (rows, k) = shape_rows(&s, n)?;
        let a = run_rows(py, "connections", &rows, n, 3 * n, progress, |r, out| {
            self.inner.rigid(r)?.connection_into(out);
            Ok(())
        })?;
        array(py, (k, 3, n), a)
    }

    /// The local connection `A(s) = M_r^-1 N` (3, n).
    fn connection<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let s = vec1(&s);
        let n = self.inner.n_params();
        let a = detach(py, || -> Result<Vec<f64>> {
            let mut a = vec![0.0; 3 * n];
            self.inner.rigid(&s)?.connection_into(&mut a);
            Ok(a)
        })?;
        array(py, (3, n), a)
    }

    /// The connection (3, n) and its exact derivatives (n, 3, n), `[q]` along joint `q`.
    fn connection_derivatives<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Pair<'py>> {
        let s = vec1(&s);
        let n = self.inner.n_params();
        let (a, da) = detach(py, || self.inner.connection_derivatives(&s))?;
        Ok((array(py, (3, n), a)?, array(py, (n, 3, n), da.concat())?))
    }

    /// Exact second derivatives of the connection `d2A[k, l] = d^2 A / d s_k d s_l`
    /// (n, n, 3, n).
    fn connection_second_derivatives<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let s = vec1(&s);
        let n = self.inner.n_params();
        let d2 = detach(py, || self.inner.rigid_taylor(&s, 2))?.d2a;
        array(py, (n, n, 3, n), row_major(&d2))
    }

    /// The full mass form's exact second derivatives (n, n, d, d), `d = 3 + n`.
    fn mass_form_second_derivatives<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let s = vec1(&s);
        let n = self.inner.n_params();
        let d = 3 + n;
        let j = detach(py, || self.inner.mass_form_jets(&s, 2))?;
        array(py, (n, n, d, d), j.d2.concat())
    }

    /// The full mass form (d, d) and its exact derivatives (n, d, d), `d = 3 + n`.
    fn mass_form_derivatives<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Pair<'py>> {
        let s = vec1(&s);
        let n = self.inner.n_params();
        let d = 3 + n;
        let (v, d1, _) = detach(py, || self.inner.mass_form_derivatives(&s))?;
        Ok((array(py, (d, d), v)?, array(py, (n, d, d), d1.concat())?))
    }

    /// The curvature of the connection (3, n, n) at `s`.
    fn curvature<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let s = vec1(&s);
        let n = self.inner.n_params();
        let f = detach(py, || {
            crate::api::geometry::chain_curvature(&self.inner, &s)
        })?;
        array(py, (3, n, n), f)
    }

    /// The links' (3K, 3K) added mass at `s` about the body frame's origin, and the report.
    fn links_added_mass<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<(Bound<'py, PyArrayDyn<f64>>, Bound<'py, PyDict>)> {
        let s = vec1(&s);
        let k = self.inner.chain.links.len();
        let (m, info): (Vec<f64>, SolverInfo) = detach(py, || self.inner.links_added_mass(&s))?;
        Ok((array(py, (3 * k, 3 * k), m)?, info_dict(py, &info)?))
    }

    /// What the exterior solve at `s` did.
    fn solver_info<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let s = vec1(&s);
        let (_, info) = detach(py, || self.inner.links_added_mass(&s))?;
        info_dict(py, &info)
    }

    /// Fails with `ShapeError` unless `s` keeps the links apart by the margin.
    fn check_shape(&self, py: Python<'_>, s: PyReadonlyArray1<'_, f64>) -> PyResult<()> {
        let s = vec1(&s);
        detach(py, || self.inner.check_shape(&s))
    }

    /// `(xi, xi_dot)` of a free chain with impulse `p` at `(s, s_dot, s_ddot)` (eq. (3.44)).
    fn flow_kinematics(
        &self,
        py: Python<'_>,
        s: PyReadonlyArray1<'_, f64>,
        s_dot: PyReadonlyArray1<'_, f64>,
        s_ddot: PyReadonlyArray1<'_, f64>,
        p: [f64; 3],
    ) -> PyResult<([f64; 3], [f64; 3])> {
        let (s, sd, sdd) = (vec1(&s), vec1(&s_dot), vec1(&s_ddot));
        let m = detach(py, || {
            flow_chain::kinematics(&self.inner, &s, &sd, &sdd, p, [0.0; 3])
        })?;
        Ok((m.xi, m.xi_dot))
    }

    /// The rate of change of the links' own momentum `(F_x, F_y, torque)` (lab force, torque
    /// about the body frame's origin) at an instant of a motion.
    #[allow(clippy::too_many_arguments)]
    fn body_momentum_rate(
        &self,
        py: Python<'_>,
        s: PyReadonlyArray1<'_, f64>,
        s_dot: PyReadonlyArray1<'_, f64>,
        s_ddot: PyReadonlyArray1<'_, f64>,
        xi: [f64; 3],
        xi_dot: [f64; 3],
        pose: [f64; 3],
    ) -> PyResult<[f64; 3]> {
        let m = motion(&s, &s_dot, &s_ddot, xi, xi_dot, pose);
        let out = detach(py, || flow_chain::body_momentum_rate(&self.inner, &m))?;
        Ok(out)
    }

    /// The pressure force on the chain `(F_x, F_y, torque)` (lab force, torque about the body
    /// frame's origin), the force and torque on each link (K, 3) in body-frame components, and
    /// what the solve did.
    #[allow(clippy::too_many_arguments)]
    fn pressure_force<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
        s_dot: PyReadonlyArray1<'py, f64>,
        s_ddot: PyReadonlyArray1<'py, f64>,
        xi: [f64; 3],
        xi_dot: [f64; 3],
        pose: [f64; 3],
        tol: f64,
    ) -> PyResult<Forces<'py>> {
        let m = motion(&s, &s_dot, &s_ddot, xi, xi_dot, pose);
        let (total, links, info) = detach(py, || flow_chain::pressure_force(&self.inner, &m, tol))?;
        let k = links.len() / 3;
        Ok((total, array(py, (k, 3), links)?, info_dict(py, &info)?))
    }

    /// The fluid velocity `u + i v` (P,) complex, body-frame components, at `points` (body
    /// frame) around the links at `s` moving with `u = (xi, s')`; `NaN` inside a link. Also
    /// what the solve did.
    fn fluid_velocity<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
        u: PyReadonlyArray1<'py, f64>,
        pts: PyReadonlyArray1<'py, Complex64>,
        tol: f64,
    ) -> PyResult<(Bound<'py, PyArray1<Complex64>>, Bound<'py, PyDict>)> {
        let (s, u) = (vec1(&s), vec1(&u));
        let x = points(&pts);
        let (v, info) = detach(py, || self.inner.field(&s, &u, &x, tol))?;
        Ok((complex_array(py, &v), info_dict(py, &info)?))
    }

    /// The flow at `points` (body frame) around the links at `s` moving with `u = (xi, s')`,
    /// `du = (xi', s'')`: velocity (P,) complex (body-frame components), potential, stream
    /// function and pressure (P,) each (`NaN` inside a link), and what the solve did.
    fn fluid_flow<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
        u: PyReadonlyArray1<'py, f64>,
        du: PyReadonlyArray1<'py, f64>,
        pts: PyReadonlyArray1<'py, Complex64>,
        tol: f64,
    ) -> PyResult<FlowArrays<'py>> {
        let (s, u, du) = (vec1(&s), vec1(&u), vec1(&du));
        let x = points(&pts);
        let (flow, pressure, info) = detach(py, || self.inner.flow(&s, &u, &du, &x, tol))?;
        let np = x.len();
        Ok((
            complex_array(py, &flow.velocity),
            array(py, (np,), flow.potential)?,
            array(py, (np,), flow.stream)?,
            array(py, (np,), pressure)?,
            info_dict(py, &info)?,
        ))
    }

    /// The links' poses in the body frame at `s`: frame origins (K,) complex, angles (K,).
    fn poses<'py>(&self, py: Python<'py>, s: PyReadonlyArray1<'py, f64>) -> PyResult<Poses<'py>> {
        let s = vec1(&s);
        self.inner.chain.validate(&s)?;
        let p = self.inner.chain.poses(&s);
        Ok((complex_array(py, &p.at), PyArray1::from_vec(py, p.angle)))
    }
}

/// The motion at an instant, from the arrays as given (checked by the core).
fn motion(
    s: &PyReadonlyArray1<'_, f64>,
    s_dot: &PyReadonlyArray1<'_, f64>,
    s_ddot: &PyReadonlyArray1<'_, f64>,
    xi: [f64; 3],
    xi_dot: [f64; 3],
    pose: [f64; 3],
) -> Motion {
    Motion {
        s: vec1(s),
        s_dot: vec1(s_dot),
        s_ddot: vec1(s_ddot),
        xi,
        xi_dot,
        pose,
    }
}
