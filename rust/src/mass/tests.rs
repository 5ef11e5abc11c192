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

/// The rows of a jet at `s + x` (the Taylor polynomial).
fn eval_jet(rows: &super::jets::RowJet, n: usize, x: &[f64]) -> Vec<f64> {
    let mons = crate::jet::monomials(n, rows.order);
    let mut out = vec![0.0; rows.coef[0].len()];
    for (m, c) in mons.iter().zip(&rows.coef) {
        let w: f64 = m.iter().zip(x).map(|(&e, &v)| v.powi(e as i32)).product();
        out.iter_mut().zip(c).for_each(|(o, v)| *o += w * v);
    }
    out
}

fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

fn rigid_rows_at(sw: &Swimmer, s: &[f64]) -> Vec<f64> {
    let d = 3 + s.len();
    let mut full = vec![0.0; d * d];
    rigid_form_into(sw, s, &mut full).unwrap();
    full.truncate(3 * d);
    full
}

#[test]
fn row_jets_to_order_two_equal_the_hyper_dual_rows() {
    use super::jets::rigid_row_jets;
    for (shape, solver, s) in [
        (
            Shape::Radial(Radial::mason_burdick(0.1).unwrap()),
            "auto",
            vec![0.6, -0.4, 0.9],
        ),
        (
            Shape::Conformal(Conformal::new(2, false).unwrap()),
            "spectral",
            vec![0.12, -0.05, 0.08, 0.1],
        ),
        (
            Shape::Conformal(Conformal::new(2, false).unwrap()),
            "bie",
            vec![0.12, -0.05, 0.08, 0.1],
        ),
    ] {
        let sw = swimmer(shape, solver, None);
        let n = s.len();
        let (jet, info, est) = rigid_row_jets(&sw, &s, 2).unwrap();
        let (mut old, _) = super::fluid_rows(&sw, &s, 2).unwrap();
        old.add(&super::body_rows(&sw, &s, 2).unwrap());
        let space = crate::jet::JetSpace::new(n, 2);
        // each block against the value's scale (some derivative blocks vanish)
        let scale = old.value.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let diff = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max)
                / scale
        };
        let mut e = diff(&jet.coef[0], &old.value);
        for k in 0..n {
            e = e.max(diff(&jet.coef[space.linear(k)], &old.d1[k]));
            for l in k..n {
                let f = if k == l { 0.5 } else { 1.0 };
                let want: Vec<f64> = old.d2[k * n + l].iter().map(|v| f * v).collect();
                e = e.max(diff(&jet.coef[space.quadratic(k, l)], &want));
            }
        }
        println!("{solver}: {e:.2e} N={} est={est:?}", info.n);
        assert!(e < 1e-10, "{solver}: {e}");
    }
}

#[test]
fn row_jets_reproduce_the_rows_to_their_truncation_order() {
    // the Taylor polynomial of order K at s against direct solves at s + h v: the remainder
    // falls like h^(K + 1) (measured: 7.8e-5, 1.0e-5, 1.3e-6 at K = 2; 7.2e-9, 5.6e-11,
    // 4.3e-13 at K = 6 for h = 0.4, 0.2, 0.1)
    use super::jets::rigid_row_jets;
    let sw = swimmer(
        Shape::Radial(Radial::mason_burdick(0.1).unwrap()),
        "auto",
        None,
    );
    let s = [0.6, -0.4, 0.9];
    let v = [0.7, 0.5, -0.5];
    for order in [2usize, 4, 6] {
        let (jet, _, est) = rigid_row_jets(&sw, &s, order).unwrap();
        assert!(
            est.len() == order + 1 && est.iter().all(|e| *e <= 1e-12),
            "{est:?}"
        );
        let errs: Vec<f64> = [0.4, 0.2, 0.1]
            .iter()
            .map(|h| {
                let x: Vec<f64> = v.iter().map(|c| c * h).collect();
                let sx: Vec<f64> = s.iter().zip(&x).map(|(a, b)| a + b).collect();
                max_rel(&eval_jet(&jet, 3, &x), &rigid_rows_at(&sw, &sx))
            })
            .collect();
        let slope = (errs[0] / errs[1]).log2();
        let p = (order + 1) as f64;
        assert!((slope - p).abs() < 0.4, "order {order}: {errs:?}");
        if order < 6 {
            let slope = (errs[1] / errs[2]).log2();
            assert!((slope - p).abs() < 0.4, "order {order}: {errs:?}");
        } else {
            assert!(errs[2] < 1e-12, "{errs:?}");
        }
    }
}

#[test]
fn conformal_jets_to_order_six_agree_between_spectral_and_nystrom() {
    use super::jets::rigid_row_jets;
    let shape = Shape::Conformal(Conformal::new(2, false).unwrap());
    let s = [0.12, -0.05, 0.08, 0.1];
    let (a, _, _) = rigid_row_jets(&swimmer(shape.clone(), "spectral", None), &s, 6).unwrap();
    let (b, info, est) = rigid_row_jets(&swimmer(shape, "bie", None), &s, 6).unwrap();
    let space = crate::jet::JetSpace::new(4, 6);
    // a degree whose coefficients are small is compared with the value's scale
    let value_scale = a.coef[0].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for j in 0..=6 {
        let lo = if j == 0 { 0 } else { space.len(j - 1) };
        let flat = |r: &super::jets::RowJet| r.coef[lo..space.len(j)].concat();
        let (x, y) = (flat(&a), flat(&b));
        let scale = x.iter().fold(value_scale, |m, v| m.max(v.abs()));
        let e = x
            .iter()
            .zip(&y)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max)
            / scale;
        assert!(
            e < 1e-10,
            "degree {j}: {e:.2e} (N = {}, estimates {est:?})",
            info.n
        );
    }
}

#[test]
fn connection_jets_equal_the_second_order_taylor_data_and_converge() {
    use super::jets::rigid_jets;
    let sw = swimmer(
        Shape::Radial(Radial::mason_burdick(0.1).unwrap()),
        "auto",
        None,
    );
    let s = [0.6, -0.4, 0.9];
    let t = super::rigid_taylor(&sw, &s, 2).unwrap();
    let j = rigid_jets(&sw, &s, 2).unwrap();
    let sp = &j.space;
    let scale = t.a.amax();
    for a in 0..3 {
        for b in 0..3 {
            let c = &j.a[a * 3 + b];
            assert!((c[0] - t.a[(a, b)]).abs() < 1e-14 * scale);
            for k in 0..3 {
                assert!((c[sp.linear(k)] - t.da[k][(a, b)]).abs() < 1e-11 * scale);
                for l in k..3 {
                    let f = if k == l { 0.5 } else { 1.0 };
                    let want = f * t.d2a[k * 3 + l][(a, b)];
                    assert!(
                        (c[sp.quadratic(k, l)] - want).abs() < 1e-10 * scale,
                        "{k}{l}"
                    );
                }
            }
            let m = &j.minv[a * 3 + b];
            assert!((m[sp.linear(1)] - t.dminv[1][(a, b)]).abs() < 1e-11 * t.minv.amax());
        }
    }
    // the order-5 polynomial of A against the connection at s + h v: remainder ~ h^6
    let j = rigid_jets(&sw, &s, 5).unwrap();
    let mons = crate::jet::monomials(3, 5);
    let v = [-0.3, 0.8, 0.4];
    let errs: Vec<f64> = [0.4, 0.2]
        .iter()
        .map(|h| {
            let x: Vec<f64> = v.iter().map(|c| c * h).collect();
            let sx: Vec<f64> = s.iter().zip(&x).map(|(a, b)| a + b).collect();
            let want = super::connection(&sw, &sx).unwrap();
            let got: Vec<f64> =
                j.a.iter()
                    .map(|c| {
                        mons.iter()
                            .zip(c)
                            .map(|(m, cm)| {
                                cm * m
                                    .iter()
                                    .zip(&x)
                                    .map(|(&e, &y)| y.powi(e as i32))
                                    .product::<f64>()
                            })
                            .sum()
                    })
                    .collect();
            max_rel(&got, &want)
        })
        .collect();
    let slope = (errs[0] / errs[1]).log2();
    assert!((slope - 6.0).abs() < 0.5, "{errs:?}");
}

#[test]
fn the_box_model_meets_solver_tol_off_its_grid_and_refuses_inadmissible_boxes() {
    use super::local::{model_rows, rows_model};
    use super::rigid_rows_jet;
    let sw = swimmer(
        Shape::Radial(Radial::mason_burdick(0.1).unwrap()),
        "auto",
        None,
    );
    let (lo, hi) = ([-1.55, -1.55, -0.05], [1.55, 1.55, 0.05]);
    let model = rows_model(&sw, &lo, &hi)
        .unwrap()
        .expect("a certified model");
    assert!(model.degrees[2] < model.degrees[0], "{:?}", model.degrees);
    let mut worst = (0.0f64, 0.0f64);
    for i in 0..12 {
        let t = i as f64 / 12.0;
        let s = [
            lo[0] + (hi[0] - lo[0]) * ((0.37 + 0.618 * t * 12.0) % 1.0),
            lo[1] + (hi[1] - lo[1]) * ((0.11 + 0.414 * t * 12.0) % 1.0),
            lo[2] + (hi[2] - lo[2]) * ((0.73 + 0.732 * t * 12.0) % 1.0),
        ];
        let (got, want) = (model_rows(&model, &s), rigid_rows_jet(&sw, &s).unwrap());
        worst.0 = worst.0.max(max_rel(&got.value, &want.value));
        for k in 0..3 {
            worst.1 = worst.1.max(max_rel(&got.d1[k], &want.d1[k]));
        }
    }
    assert!(worst.0 < sw.tol && worst.1 < 100.0 * sw.tol, "{worst:?}");
    // eps s = 12 for the first mode puts the boundary through the origin: no model
    assert!(rows_model(&sw, &[-12.0, 0.0, 0.0], &[1.0, 0.1, 0.1])
        .unwrap()
        .is_none());
}

#[test]
fn the_box_models_second_derivatives_match_the_exact_ones_off_its_grid() {
    use super::local::{model_rows2, rows_model, second_derivative_error, SECOND_TOL};
    let sw = swimmer(
        Shape::Radial(Radial::mason_burdick(0.1).unwrap()),
        "auto",
        None,
    );
    let (lo, hi) = ([-1.0; 3], [1.0; 3]);
    let model = rows_model(&sw, &lo, &hi)
        .unwrap()
        .expect("a certified model");
    let checked = second_derivative_error(&sw, &model).unwrap();
    assert!(checked <= SECOND_TOL, "{checked:.1e} solver_tol");
    // at other points than the check's, against the exact second-order rows
    let mut worst = 0.0f64;
    for i in 0..6 {
        let s = [
            -0.83 + 0.31 * i as f64,
            0.57 - 0.23 * i as f64,
            0.11 * i as f64 - 0.4,
        ];
        let got = model_rows2(&model, &s);
        let want = super::rigid_rows_to(&sw, &s, 2).unwrap();
        // the model's value and gradient are eval's; its Hessian is symmetric
        let first = super::local::model_rows(&model, &s);
        assert_eq!(got.value, first.value);
        // relative to the largest value or derivative there, as the check measures
        let scale = want
            .d1
            .iter()
            .chain(&want.d2)
            .flatten()
            .chain(&want.value)
            .fold(0.0f64, |a, v| a.max(v.abs()));
        for k in 0..3 {
            for l in k..3 {
                let (g, w) = (&got.d2[k * 3 + l], &want.d2[k * 3 + l]);
                let e = g
                    .iter()
                    .zip(w)
                    .map(|(x, y)| (x - y).abs())
                    .fold(0.0, f64::max);
                worst = worst.max(e / scale);
                assert_eq!(got.d2[k * 3 + l], got.d2[l * 3 + k]);
            }
        }
    }
    assert!(worst < SECOND_TOL * sw.tol, "{worst:.1e}");
    println!("second derivatives: checks {checked:.1e} solver_tol, elsewhere {worst:.1e}");
}
