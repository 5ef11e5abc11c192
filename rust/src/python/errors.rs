//! The exception hierarchy, declared once and mapped from the core's [`Error`] in one place.

use crate::api::error::Error;
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(
    swimrs,
    SwimrsError,
    PyValueError,
    "Base class of every swimrs error (a ValueError): catch it to catch them all.

Example
-------
>>> import swimrs
>>> try:
...     swimrs.ConformalShape(m=1).validate([2.0, 0.0])
... except swimrs.SwimrsError as e:
...     print(type(e).__name__, isinstance(e, ValueError))
ShapeError True"
);
create_exception!(
    swimrs,
    ShapeError,
    SwimrsError,
    "Shape parameters outside the admissible set (the message gives the measured margin).

Example
-------
>>> import swimrs
>>> try:
...     swimrs.RadialShape.mason_burdick(eps=0.5).validate([3.0, 0.0, 0.0])
... except swimrs.ShapeError as e:
...     print(str(e).split(':')[0])
shape parameter s=[3, 0, 0] leaves the admissible set of the radial family"
);
create_exception!(
    swimrs,
    SolverError,
    SwimrsError,
    "A numerical solver failed or could not reach its tolerance (the message says why).

Example
-------
>>> import swimrs
>>> sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1), max_boundary=64)
>>> try:
...     sw.mass_matrices([0.0, -9.5, 0.0])
... except swimrs.SolverError as e:
...     print('cannot reach solver_tol' in str(e))
True"
);
create_exception!(
    swimrs,
    InputError,
    SwimrsError,
    "An argument is out of range, mis-shaped or not finite (the message names it and the range).

Example
-------
>>> import swimrs
>>> try:
...     swimrs.Swimmer(swimrs.ConformalShape(m=1), mass=-1.0)
... except swimrs.InputError as e:
...     print(e)
mass=-1.0 must be finite and between 1e-100 and 1e+100"
);
create_exception!(
    swimrs,
    IntegrationError,
    SwimrsError,
    "Time integration failed; ``t_reached`` and the ``partial`` trajectory say how far it got.

Example
-------
>>> import numpy as np, swimrs
>>> from swimrs import gaits
>>> sw = swimrs.Swimmer(swimrs.ConformalShape(m=1))
>>> try:
...     sw.simulate(gaits.Circle((0, 1), 0.3, 2 * np.pi, 2), 10.0, max_steps=3)
... except swimrs.IntegrationError as e:
...     print(e.t_reached < 10.0, len(e.partial.t) > 0)
True True"
);

create_exception!(
    swimrs,
    MemoryLimitError,
    SolverError,
    "A solve needs more working memory than the memory budget allows, or the system refused an
allocation; the message names the work, the node count ``N``, the bytes and the budget
(:func:`swimrs.set_memory_budget`).

Example
-------
>>> import swimrs
>>> old = swimrs.memory_budget()
>>> swimrs.set_memory_budget(1 << 20)
>>> sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1), n_boundary=1024)
>>> try:
...     sw.mass_matrices([0.0, 0.0, 0.0])
... except swimrs.MemoryLimitError as e:
...     print('N=1024' in str(e), 'memory budget' in str(e))
True True
>>> swimrs.set_memory_budget(None)
>>> swimrs.memory_budget() == old
True"
);

impl From<Error> for PyErr {
    fn from(e: Error) -> PyErr {
        match e {
            Error::Shape(m) => ShapeError::new_err(m),
            Error::Solver(m) => SolverError::new_err(m),
            Error::Input(m) => InputError::new_err(m),
            Error::Integration(m) => IntegrationError::new_err(m),
            Error::Memory(m) => MemoryLimitError::new_err(m),
            e @ (Error::Cancelled | Error::Callback(_)) => super::runner::to_py(e),
        }
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("SwimrsError", py.get_type::<SwimrsError>())?;
    m.add("ShapeError", py.get_type::<ShapeError>())?;
    m.add("SolverError", py.get_type::<SolverError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("IntegrationError", py.get_type::<IntegrationError>())?;
    m.add("MemoryLimitError", py.get_type::<MemoryLimitError>())?;
    Ok(())
}
