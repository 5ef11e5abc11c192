//! The core's facade for front ends: every item the binding may use, one module per room.
//!
//! The binding (`python`, behind the `python` feature) names only `crate::api`, checked by the
//! layer test in `layers.rs`; a room's internals can move without touching the binding as long
//! as this list keeps its names. Each module re-exports the room's public entry points only.

/// Errors and the checks every front end repeats.
pub mod error {
    pub use crate::error::{require_finite, require_len, Error, Result};
}

/// Every size limit and range (exported to Python as `_core.LIMITS`).
pub use crate::limits;

/// The solvers' memory budget.
pub mod memory {
    pub use crate::memory::{budget, default_budget, effective_budget, in_use, mat, set_budget};
}

/// Complex numbers of the core.
pub mod scalar {
    pub use crate::scalar::Cx;
}

/// Cancellation (Ctrl-C) and the batch runners.
pub mod run {
    pub use crate::batch::{map_items, map_rows, mark_forked, on_pool};
    pub use crate::cancel::{flag, reset};
}

/// Shape families.
pub mod shape {
    pub use crate::shape::chain::{Chain, Frame, Link};
    pub use crate::shape::radial::Mode;
    pub use crate::shape::{Conformal, Curve, Radial, Shape};
}

/// A swimmer's options.
pub mod model {
    pub use crate::model::{BodyModel, LocalBox, Swimmer};
}

/// The exterior solvers' options and reports, the boundary flow, dense solves.
pub mod fluid {
    pub use crate::fluid::dense::{lu_solve_in_place, parallelism};
    pub use crate::fluid::field::Exterior;
    pub use crate::fluid::flow::boundary_flow;
    pub use crate::fluid::resolution::{Resolution, SolverInfo, DEFAULT_MAX};
    pub use crate::fluid::Monopole;
}

/// The mass stage: mass matrices, connection, their exact derivatives.
pub mod mass {
    pub use crate::fluid::bodies::added_mass as added_mass_bodies;
    pub use crate::mass::chain::ChainModel;
    pub use crate::mass::jets::{
        connection_derivative_tensor, rigid_jets, rigid_row_jets, RigidJets, RowJet,
    };
    pub use crate::mass::local::{cached_model, second_derivative_error, SECOND_TOL};
    pub use crate::mass::{
        added_mass, connection, connection_into, fluid_form, mass_form_derivatives, mass_form_into,
        mass_matrices, rigid_rows_jet, rigid_taylor, solver_info,
    };
}

/// Strokes.
pub mod gait {
    pub use crate::gait::{Gait, Interpolation, Stroke};
}

/// The integrators.
pub mod integrate {
    pub use crate::integrate::{
        check_times, dense_degree, integrate, integrate_hooked, integrate_monitored, DenseOutput,
        Failure, Method, Options, Solution, System,
    };
}

/// The equations of motion.
pub mod dynamics {
    pub use crate::dynamics::along::{tabulate, RowsAlong, Tabulated};
    pub use crate::dynamics::{invariants, Driven, Dynamics, PhaseSplit};
}

/// The fluid of a swimmer at an instant: kinematics, pressure, forces, field.
pub mod flow {
    pub use crate::flow::field::Quantity;
    pub use crate::flow::instant::{instant, Instant};
    pub use crate::flow::kinematics::{body_momentum_rate, kinematics, Motion};
    /// The fluid of an articulated chain: kinematics, momentum rate, pressure force.
    pub mod chain {
        pub use crate::flow::chain::{body_momentum_rate, kinematics, pressure_force};
    }
    pub use crate::flow::potential::{
        bie_system, boundary_potential, laurent_field, potential, FieldMethod,
    };
}

/// The curvature of the connection.
pub mod geometry {
    pub use crate::geometry::{chain_curvature, curvature};
}

/// The paper's closed-form model.
pub mod paper {
    pub use crate::paper::{ClosedForm, Printed};
}

/// Brackets, rank and scans.
pub mod control {
    pub use crate::control::bracket::Word;
    pub use crate::control::chain::ChainFields;
    pub use crate::control::swimmer::{BoxedFields, SwimmerFields};
    pub use crate::control::tape::{Op, Tape};
    pub use crate::control::{check_depth, check_tol, rank, scan, Source, TapeSource, Workspace};
}

/// Stroke sensitivities for design.
pub mod design {
    pub use crate::design::{
        along_chain, along_stroke, initial_state, local_model, ChainLocal, FourierStroke, Local,
        RigidJet, Sensitivity,
    };
}

/// Three dimensions: ellipsoids, near-spherical bodies, their exterior solve, Kirchhoff.
pub mod spatial {
    pub use crate::fluid::resolution::check_tol as check_solver_tol;
    pub use crate::spatial::derivatives::{bracket, curvature, LockedJet};
    pub use crate::spatial::ellipsoid::{
        added_mass as ellipsoid_added_mass, added_mass_hessian as ellipsoid_hessian,
        added_mass_jacobian as ellipsoid_jacobian, body_mass as ellipsoid_body_mass, check_axes,
        lamb_coefficients,
    };
    pub use crate::spatial::gauss::{integrate, Options, Report};
    pub use crate::spatial::hessian::{added_mass_hessian, AddedMassHessian};
    pub use crate::spatial::mesh::{Mesh, MeshMoments};
    pub use crate::spatial::panel_solve::{added_mass as mesh_added_mass, PanelInfo};
    pub use crate::spatial::rigid::{invariants, Kirchhoff, M6};
    pub use crate::spatial::sensitivity::{added_mass_jacobian, Varying};
    pub use crate::spatial::source_jacobian::{
        added_mass_jacobian as sources_added_mass_jacobian, SurfaceFamily, VaryingStarMap,
    };
    pub use crate::spatial::sources::{
        added_mass as sources_added_mass, moments as surface_moments, EllipsoidMap,
        Moments as SurfaceMoments, Parametric, StarMap,
    };
    pub use crate::spatial::star::{added_mass, Info, Star};
    pub use crate::spatial::surface::{EllipsoidSurface, Spherical};
    pub use crate::spatial::swimmer::{simulate_stroke, Family, Locked, SpatialModel, Tabulation};
}
