//! Every size limit of the core, in one place.
//!
//! The Python layer reads them through `swimrs._core.LIMITS` (one table of ranges for its
//! argument checks); the core's own checks use the same constants, so the two never disagree.

/// Most complex coefficients `c_k` of the conformal family.
pub const MAX_COEFFICIENTS: usize = 64;
/// Most modes of a radial family.
pub const MAX_MODES: usize = 256;
/// Largest wavenumber `k` of a radial mode.
pub const MAX_WAVENUMBER: u32 = 512;
/// Fewest samples of a closed curve (polygons: three vertices).
pub const MIN_POINTS: usize = 8;
/// Most samples of a closed curve (the interpolation is a direct DFT).
pub const MAX_POINTS: usize = 8192;
/// Most boundary points one call samples for output.
pub const MAX_SAMPLES: usize = 1 << 20;
/// Most nodes of a quadrature grid, and so of any boundary discretisation.
pub const MAX_NODES: usize = 8192;
/// Fewest boundary nodes of the Nyström solvers.
pub const MIN_BOUNDARY: usize = 16;
/// Most boundary nodes of the Nyström solvers (one cap for every resolution policy).
pub const MAX_BOUNDARY: usize = MAX_NODES;
/// Default cap of the adaptive resolution for sampled curves (below [`MAX_BOUNDARY`] by
/// default; `max_boundary=` raises it up to [`MAX_BOUNDARY`]).
pub const DEFAULT_MAX_CURVE: usize = 4096;
/// Largest polynomial degree whose roots the strip-width estimate computes.
pub const MAX_DEGREE: usize = 256;
/// Largest multipole degree `L` of the 3-D star-shaped solver (`(L + 1)^2` unknowns).
pub const MAX_DEGREE_3D: usize = 64;
/// The smallest `max_degree` of the 3-D solve: two degrees at least 4 apart from 8 up.
pub const MIN_DEGREE_3D: usize = 12;
/// Default cap of the 3-D solver's adaptive degree.
pub const DEFAULT_DEGREE_3D: usize = 40;
/// The smallest `max_resolution` of the 3-D source solve: two resolutions from 16 up.
pub const MIN_RESOLUTION_3D: usize = 24;
/// Largest resolution `N` of the 3-D source solve (`2N (N - 1)` nodes, `N^2 / 4` sources).
pub const MAX_RESOLUTION_3D: usize = 128;
/// Default cap of the 3-D source solve's adaptive resolution.
pub const DEFAULT_RESOLUTION_3D: usize = 80;
/// The smallest `max_panels` of the 3-D panel solve: a mesh of 4 faces refined twice.
pub const MIN_PANELS: usize = 64;
/// Largest panel count of the 3-D panel solve (a dense `N x N` system: 2 GiB at the cap).
pub const MAX_PANELS: usize = 16384;
/// Default cap of the 3-D panel solve's refinement.
pub const DEFAULT_PANELS: usize = 8192;
/// Most spherical-harmonic modes of a near-spherical 3-D family, and their largest degree.
pub const MAX_MODES_3D: usize = 64;
/// Largest degree `l` of a near-spherical mode.
pub const MAX_MODE_DEGREE_3D: usize = 24;
/// Largest jet order of a tape evaluation (the series buffers).
pub const MAX_ORDER: usize = 7;
/// Smallest positive physical scale (a mass, a density, an amplitude).
pub const MIN_SCALE: f64 = 1e-100;
/// Largest physical scale.
pub const MAX_SCALE: f64 = 1e100;
/// Smallest tolerance of the exterior solves (rounding bounds what can be verified).
pub const MIN_SOLVER_TOL: f64 = 1e-13;
/// Smallest and largest tolerance of the flow's boundary quadrature. The smallest is above the
/// rounding floor `8 N eps` of the spectral derivative at the 64 nodes the flow starts from
/// (1.1e-13), so that it can be met; 1e-14 never could.
pub const FLOW_TOL: (f64, f64) = (1e-12, 1e-3);

/// A physical scale `v` named `name`: finite and in `[MIN_SCALE, MAX_SCALE]`, or 0 when `zero`
/// is allowed (a fluid density).
pub fn scale(name: &str, v: f64, zero: bool) -> crate::error::Result<f64> {
    if (zero && v == 0.0) || (MIN_SCALE..=MAX_SCALE).contains(&v) {
        return Ok(v);
    }
    let range = if zero {
        format!("0 or between {MIN_SCALE:e} and {MAX_SCALE:e}")
    } else {
        format!("between {MIN_SCALE:e} and {MAX_SCALE:e}")
    };
    Err(crate::error::Error::Input(format!(
        "{name}={v} must be finite and {range}"
    )))
}

/// The one node-count rule of every boundary discretisation a caller fixes (`n_boundary=` of
/// the swimmer, the flow and the assembled system): an integer in
/// `MIN_BOUNDARY..=MAX_BOUNDARY`, rounded up to a multiple of 8 (the error estimates compare
/// with the solves on every second and every fourth node).
pub fn boundary_nodes(name: &str, n: i64) -> crate::error::Result<usize> {
    if !(MIN_BOUNDARY as i64..=MAX_BOUNDARY as i64).contains(&n) {
        return Err(crate::error::Error::Input(format!(
            "{name}={n} must be between {MIN_BOUNDARY} and {MAX_BOUNDARY} (rounded up to a \
             multiple of 8)"
        )));
    }
    Ok((n as usize).div_ceil(8) * 8)
}
