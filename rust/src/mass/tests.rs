//! The mass stage against its oracles: two solvers on every block, the rigid rows alone, the
//! area-preserving family's zero flux, the Mason–Burdick added mass to first order in eps.

use super::{fluid_form, mass_form_into, mass_matrices, rigid_form_into};
use crate::fluid::resolution::Resolution;
use crate::fluid::Monopole;
use crate::model::{test_swimmer as swimmer, BodyModel, Swimmer};
use crate::shape::{Conformal, Radial, Shape};

#[test]
fn spectral_and_boundary_integral_agree_on_every_block() {
    let shape = Shape::Conformal(Conformal::new(2, false).unwrap());
    let s = [0.12, -0.05, 0.08, 0.1];
    let a = mass_matrices(&swimmer(shape.clone(), "spectral", None), &s).unwrap();
    let b = mass_matrices(&swimmer(shape, "bie", Some(128)), &s).unwrap();
    let err = a
        .full
        .iter()
        .zip(&b.full)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(err < 1e-12, "max difference {err}");
}

#[test]
fn rigid_rows_alone_equal_the_full_solve() {
    let shape = Shape::Radial(Radial::mason_burdick(0.2).unwrap());
    let sw = swimmer(shape, "auto", Some(96));
    let s = [0.6, -0.4, 0.9];
    let mut full = vec![0.0; 36];
    let mut rigid = vec![0.0; 36];
    mass_form_into(&sw, &s, &mut full).unwrap();
    rigid_form_into(&sw, &s, &mut rigid).unwrap();
    for i in 0..6 {
        for j in 0..6 {
            if i < 3 || j < 3 {
                assert!(
                    (full[6 * i + j] - rigid[6 * i + j]).abs() < 1e-13,
                    "{i} {j}"
                );
            }
        }
    }
}

#[test]
fn normalized_family_has_no_flux() {
    let shape = Shape::Conformal(Conformal::new(2, true).unwrap());
    let sw = Swimmer::new(
        shape,
        1.0,
        1.0,
        BodyModel::Paper,
        "auto",
        Resolution::AUTO,
        Monopole::Error,
        1e-12,
    )
    .unwrap();
    let (_, flux) = fluid_form(&sw, &[0.1, 0.05, -0.07, 0.02]).unwrap();
    assert!(flux.iter().all(|f| f.abs() < 1e-14), "{flux:?}");
}

#[test]
fn mason_burdick_translational_added_mass_to_first_order() {
    let shape = Shape::Radial(Radial::mason_burdick(0.01).unwrap());
    let sw = swimmer(shape, "auto", None);
    let m = mass_matrices(&sw, &[1.0, 0.0, 0.0]).unwrap().mr();
    let pi = std::f64::consts::PI;
    let want = 0.8 * pi * (1.0 - 2.0 * 0.01);
    // second-order remainder: 2.25 eps^2 rho pi (measured)
    assert!((m[(0, 0)] - 1.3 - want).abs() < 3.0 * 0.8 * pi * 1e-4);
}
