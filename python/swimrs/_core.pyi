"""Type stubs of the compiled core (checked by ``python -m mypy.stubtest swimrs._core``)."""

from collections.abc import Callable
from typing import Any, final

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "InputError",
    "IntegrationError",
    "MemoryLimitError",
    "Shape",
    "ShapeError",
    "SolverError",
    "Swimmer",
    "SwimrsError",
    "__version__",
    "LIMITS",
    "ClosedForm",
    "ControlSystem",
    "Gait",
    "added_mass",
    "added_mass_bodies",
    "Chain",
    "lu_solve",
    "exterior_cauchy",
    "Flow",
    "flow_at",
    "flow_kinematics",
    "body_momentum_rate",
    "invariants",
    "output_limit",
    "set_output_limit",
    "memory_budget",
    "after_fork",
    "set_memory_budget",
    "simulate",
    "simulate_many",
    "stroke_sensitivity",
    "spatial_ellipsoid",
    "spatial_ellipsoid_star",
    "spatial_added_mass_hessian",
    "spatial_mesh_added_mass",
    "spatial_mesh_check",
    "spatial_sources_added_mass",
    "spatial_sources_jacobian",
    "spatial_surface_moments",
    "spatial_kirchhoff",
    "spatial_lamb",
    "spatial_added_mass_jacobian",
    "spatial_curvature_batch",
    "spatial_locked",
    "spatial_locked_jet",
    "spatial_stroke",
    "spatial_star_added_mass",
    "spatial_star_moments",
    "spatial_star_radius",
]

__version__: str
LIMITS: dict[str, float]

class SwimrsError(ValueError): ...
class ShapeError(SwimrsError): ...
class SolverError(SwimrsError): ...
class InputError(SwimrsError): ...
class IntegrationError(SwimrsError): ...
class MemoryLimitError(SolverError): ...

_F = NDArray[np.float64]
# a 3-D swimmer: (kind, modes, eps, mass, fluid_density, solver_tol, max_degree)
_Family = tuple[str, list[tuple[int, int]], float, float, float, float, int]
_C = NDArray[np.complex128]
_Progress = Callable[[int, int], object] | None

@final
class Shape:
    @staticmethod
    def conformal(m: int, normalize_area: bool) -> Shape: ...
    @staticmethod
    def radial(modes: list[tuple[str, int]], eps: float) -> Shape: ...
    @staticmethod
    def curve(points_: _C, recentre: bool, corners: list[int] | None = None) -> Shape: ...
    @property
    def kind(self) -> str: ...
    @property
    def corners(self) -> int: ...
    @property
    def data_tail(self) -> float: ...
    @property
    def n_params(self) -> int: ...
    def validate(self, s: _F) -> None: ...
    def boundary(self, s: _F, n: int) -> _C: ...
    def area(self, s: _F) -> float: ...
    def centroid(self, s: _F) -> tuple[float, float]: ...
    def t_norm(self, s: _F) -> float: ...
    def min_radius(self, s: _F) -> float: ...

@final
class Swimmer:
    def __new__(
        cls,
        shape: Shape,
        mass: float,
        fluid_density: float,
        body: str,
        solver: str,
        n_boundary: int | None,
        monopole: str,
        solver_tol: float,
        max_boundary: int | None,
    ) -> Swimmer: ...
    @property
    def n_params(self) -> int: ...
    @property
    def n_boundary(self) -> int | None: ...
    @property
    def solver(self) -> str: ...
    @property
    def solver_tol(self) -> float: ...
    def solver_info(self, s: _F, order: int = 0) -> dict[str, object]: ...
    def mass_matrices(self, s: _F) -> tuple[_F, _F, _F]: ...
    def mass_matrices_batch(self, s: _F, progress: _Progress = None) -> _F: ...
    def mass_matrices_derivatives_batch(self, s: _F, progress: _Progress = None) -> _F: ...
    def connection(self, s: _F) -> _F: ...
    def connection_batch(self, s: _F, progress: _Progress = None) -> _F: ...
    def fluid_flux(self, s: _F) -> _F: ...
    def connection_derivatives(self, s: _F) -> tuple[_F, _F]: ...
    def connection_second_derivatives(self, s: _F) -> _F: ...
    @property
    def local_model(self) -> dict[str, Any] | None: ...
    def curvature(self, s: _F) -> _F: ...
    def connection_derivatives_batch(self, s: _F, order: int, progress: _Progress = None) -> _F: ...
    def curvature_batch(self, s: _F, progress: _Progress = None) -> _F: ...
    def bie_system(self, s: _F, n: int) -> tuple[_F, _F]: ...
    def boundary_potential(self, s: _F, velocity: _F) -> tuple[_C, _F]: ...
    def potential(self, s: _F, velocity: _F, points_: _C, method: str = "auto") -> _F: ...
    def boundary_flow(self, s: _F, ds: _F, n: int) -> dict[str, Any]: ...
    def laurent_field(self, s: _F, velocity: _F, points_: _C) -> tuple[_C, _C]: ...
    def rigid_rows_jet(self, s: _F) -> tuple[_F, _F]: ...

def added_mass(
    points_: _C,
    fluid_density: float,
    n_boundary: int | None = None,
    solver_tol: float = 1e-12,
    max_boundary: int | None = None,
    corners: list[int] | None = None,
) -> tuple[_F, dict[str, object]]: ...
def added_mass_bodies(
    bodies: list[tuple[_C, list[int] | None]],
    container: tuple[_C, list[int] | None] | None,
    fluid_density: float,
    n_boundary: int | None = None,
    solver_tol: float = 1e-12,
    max_boundary: int | None = None,
) -> tuple[_F, dict[str, object]]: ...
def lu_solve(a: _F, b: _F) -> _F: ...
def exterior_cauchy(
    x: _C, dx: _C, h: _C, inside: tuple[float, float], points_: _C
) -> tuple[_C, _C]: ...
def output_limit() -> int: ...
def set_output_limit(nbytes: int) -> None: ...
def memory_budget() -> dict[str, int | str]: ...
def after_fork() -> None: ...
def set_memory_budget(nbytes: int | None) -> None: ...

@final
class Flow:
    @property
    def n(self) -> int: ...
    @property
    def error_estimate(self) -> float: ...
    def info(self) -> dict[str, Any]: ...
    def force(self) -> _F: ...
    def nodes(self) -> _C: ...
    def boundary_pressure(self) -> _F: ...
    def boundary_motion(self) -> _C: ...
    def boundary_velocity(self) -> _C: ...
    def field(self, quantities: list[str], points_: _C) -> _C: ...
    def field_pressure(self, points_: _C) -> _F: ...

def flow_at(
    model: Swimmer,
    s: _F,
    s_dot: _F,
    s_ddot: _F,
    xi: _F,
    xi_dot: _F,
    pose: _F,
    tol: float,
    n_boundary: int | None = None,
) -> Flow: ...
def flow_kinematics(model: Swimmer, s: _F, s_dot: _F, s_ddot: _F, p: _F) -> tuple[_F, _F]: ...
def body_momentum_rate(
    model: Swimmer, s: _F, s_dot: _F, s_ddot: _F, xi: _F, xi_dot: _F, pose: _F
) -> _F: ...
def invariants(states: _F) -> tuple[_F, _F]: ...

@final
class Gait:
    @staticmethod
    def fourier(period: float, mean: _F, cos: _F, sin: _F) -> Gait: ...
    @staticmethod
    def samples(t: _F, s: _F, kind: str) -> Gait: ...
    @property
    def n_params(self) -> int: ...
    @property
    def period(self) -> float | None: ...
    def eval(self, t: _F) -> tuple[_F, _F]: ...

@final
class Chain:
    def __new__(
        cls,
        links: list[tuple[_C, list[int] | None, tuple[float, float], tuple[float, float], float]],
        frame_: str,
        fluid_density: float,
        interaction: bool,
        n_boundary: int | None = None,
        solver_tol: float = 1e-12,
        max_boundary: int | None = None,
        margin: float = 0.0,
    ) -> Chain: ...
    @property
    def n_params(self) -> int: ...
    @property
    def solver_tol(self) -> float: ...
    def mass_matrices(self, s: _F) -> tuple[_F, _F, _F]: ...
    def mass_matrices_batch(self, s: _F, progress: _Progress = None) -> _F: ...
    def connection(self, s: _F) -> _F: ...
    def connection_batch(self, s: _F, progress: _Progress = None) -> _F: ...
    def connection_derivatives(self, s: _F) -> tuple[_F, _F]: ...
    def connection_second_derivatives(self, s: _F) -> _F: ...
    def mass_form_second_derivatives(self, s: _F) -> _F: ...
    def mass_form_derivatives(self, s: _F) -> tuple[_F, _F]: ...
    def curvature(self, s: _F) -> _F: ...
    def links_added_mass(self, s: _F) -> tuple[_F, dict[str, object]]: ...
    def solver_info(self, s: _F) -> dict[str, object]: ...
    def check_shape(self, s: _F) -> None: ...
    def fluid_velocity(self, s: _F, u: _F, pts: _C, tol: float) -> tuple[_C, dict[str, Any]]: ...
    def fluid_flow(
        self, s: _F, u: _F, du: _F, pts: _C, tol: float
    ) -> tuple[_C, _F, _F, _F, dict[str, Any]]: ...
    def flow_kinematics(
        self, s: _F, s_dot: _F, s_ddot: _F, p: _F
    ) -> tuple[tuple[float, float, float], tuple[float, float, float]]: ...
    def body_momentum_rate(
        self, s: _F, s_dot: _F, s_ddot: _F, xi: _F, xi_dot: _F, pose: _F
    ) -> tuple[float, float, float]: ...
    def pressure_force(
        self, s: _F, s_dot: _F, s_ddot: _F, xi: _F, xi_dot: _F, pose: _F, tol: float
    ) -> tuple[tuple[float, float, float], _F, dict[str, Any]]: ...
    def poses(self, s: _F) -> tuple[_C, _F]: ...

@final
class ClosedForm:
    def __new__(
        cls,
        m0: _F,
        m1: _F,
        c: _F,
        shape: Shape,
        printed: tuple[float, float, float] | None = None,
    ) -> ClosedForm: ...
    def connection(self, s: _F) -> _F: ...

@final
class ControlSystem:
    @staticmethod
    def from_tape(
        ops: list[tuple[str, int, int, float]],
        dim: int,
        fields: list[list[int | None]],
        drift: bool,
        shape: Shape | None = None,
        shape_offset: int = 0,
    ) -> ControlSystem: ...
    @staticmethod
    def from_chain(model: Chain, free: bool) -> ControlSystem: ...
    @staticmethod
    def from_swimmer(model: Swimmer, free: bool) -> ControlSystem: ...
    @property
    def dim(self) -> int: ...
    @property
    def drift(self) -> bool: ...
    @property
    def n_fields(self) -> int: ...
    @property
    def max_depth(self) -> int: ...
    def words(self, depth: int, strong: bool = True) -> tuple[list[tuple[int, int]], list[int]]: ...
    def fields(self, q: _F) -> tuple[_F, _F]: ...
    def brackets(self, q: _F, depth: int, strong: bool = True) -> _F: ...
    def word_values(self, q: _F, words: list[tuple[int, int]]) -> _F: ...
    def rank(
        self, q: _F, depth: int, tol: float, strong: bool = True
    ) -> tuple[int, _F, list[int], list[float], _F]: ...
    def ranks(
        self,
        states: _F,
        depth: int,
        tol: float,
        progress: _Progress = None,
        strong: bool = True,
    ) -> _F: ...
    def scan(
        self,
        depth: int,
        low: _F,
        high: _F,
        seed: int,
        start: int,
        count: int,
        tol: float,
        progress: _Progress = None,
        strong: bool = True,
        local: bool = False,
    ) -> _F: ...

_Output = tuple[_F, _F, tuple[int, int, int]]
_Traced = tuple[_F, _F, tuple[int, int, int], tuple[_F, _F] | None, tuple[str, int, float]]

def simulate(
    model: Swimmer | ClosedForm,
    gait: Gait | Callable[[float], object],
    q0: _F,
    t_out: _F,
    method: str,
    rtol: float,
    atol: float,
    max_steps: int,
    step: float | None = None,
    fixed_step: bool = False,
    progress: Callable[[float, float], object] | None = None,
    phases: bool = False,
    dense: bool = False,
    on_step: Callable[[float, float, _F], object] | None = None,
) -> _Traced: ...
def stroke_sensitivity(
    model: Swimmer | ClosedForm,
    harmonics: int,
    period: float,
    theta: _F,
    impulse: tuple[float, float, float],
    rtol: float,
    atol: float,
    max_steps: int,
    local: bool = False,
) -> tuple[_F, _F, tuple[int, int, int]]: ...
def simulate_many(
    model: Swimmer | ClosedForm,
    gaits: list[Gait],
    q0: _F,
    t_out: _F,
    method: str,
    rtol: float,
    atol: float,
    max_steps: int,
    step: float | None = None,
    fixed_step: bool = False,
    progress: _Progress = None,
    dense: bool = False,
) -> list[_Traced]: ...

# three dimensions (swimrs.spatial)
def spatial_ellipsoid(axes: list[float], fluid_density: float, mass: float) -> tuple[_F, _F]: ...
def spatial_lamb(ratio: float) -> tuple[float, float, float]: ...
def spatial_star_added_mass(
    modes: list[tuple[int, int]],
    eps: float,
    s: list[float],
    fluid_density: float,
    solver_tol: float,
    max_degree: int,
) -> tuple[_F, dict[str, Any], float, tuple[float, float, float], _F]: ...
def spatial_star_moments(
    modes: list[tuple[int, int]], eps: float, s: list[float]
) -> tuple[float, tuple[float, float, float], _F]: ...
def spatial_star_radius(
    modes: list[tuple[int, int]], eps: float, s: list[float], theta: list[float], phi: list[float]
) -> list[float]: ...
def spatial_ellipsoid_star(
    axes: list[float], fluid_density: float, solver_tol: float, max_degree: int
) -> tuple[_F, dict[str, Any]]: ...
def spatial_sources_added_mass(
    kind: str,
    surface: Callable[[_F, _F], _F] | None,
    modes: list[tuple[int, int]],
    eps: float,
    s: list[float],
    fluid_density: float,
    solver_tol: float,
    max_resolution: int,
) -> tuple[_F, dict[str, Any]]: ...
def spatial_sources_jacobian(
    kind: str,
    modes: list[tuple[int, int]],
    eps: float,
    s: list[float],
    fluid_density: float,
    solver_tol: float,
    max_resolution: int,
) -> tuple[_F, _F, dict[str, Any]]: ...
def spatial_added_mass_hessian(
    kind: str,
    modes: list[tuple[int, int]],
    eps: float,
    s: list[float],
    fluid_density: float,
    solver_tol: float,
    max_degree: int,
) -> tuple[_F, _F, _F, dict[str, Any] | None]: ...
def spatial_mesh_check(
    vertices: NDArray[np.float64], faces: NDArray[np.int64]
) -> tuple[list[tuple[int, int, int]], bool, tuple[float, float, tuple[float, float, float]]]: ...
def spatial_mesh_added_mass(
    vertices: NDArray[np.float64],
    faces: NDArray[np.int64],
    fluid_density: float,
    solver_tol: float,
    max_panels: int,
) -> tuple[_F, dict[str, Any]]: ...
def spatial_surface_moments(
    surface: Callable[[_F, _F], _F], n: int
) -> tuple[float, float, list[float], float, str | None]: ...
def spatial_kirchhoff(
    mass_matrix: list[float],
    y0: list[float],
    t: list[float],
    rtol: float,
    atol: float,
    max_steps: int,
) -> tuple[_F, tuple[int, int, int]]: ...
def spatial_added_mass_jacobian(
    kind: str,
    modes: list[tuple[int, int]],
    eps: float,
    s: list[float],
    fluid_density: float,
    solver_tol: float,
    max_degree: int,
) -> tuple[_F, _F, dict[str, Any] | None]: ...
def spatial_curvature_batch(
    family: _Family,
    s: _F,
    progress: _Progress = None,
) -> _F: ...
def spatial_locked_jet(
    family: _Family,
    s: list[float],
) -> tuple[_F, _F, _F, _F, _F, _F, dict[str, Any] | None]: ...
def spatial_locked(
    family: _Family,
    s: list[float],
) -> tuple[_F, _F, _F, dict[str, Any] | None]: ...
def spatial_stroke(
    family: _Family,
    gait: Gait,
    y0: list[float],
    t: list[float],
    rtol: float,
    atol: float,
    max_steps: int,
) -> tuple[_F, _F, tuple[int, int, int], tuple[int, float]]: ...
