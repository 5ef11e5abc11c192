use super::ellipsoid::{added_mass as lamb, body_mass, lamb_coefficients};
use super::gauss::{integrate, Options};
use super::rigid::{invariants, Kirchhoff, M6};
use super::star::{added_mass, ladder, Star};
use super::surface::{EllipsoidSurface, Spherical};
use std::f64::consts::PI;

fn diag(d: [f64; 6]) -> M6 {
    std::array::from_fn(|i| std::array::from_fn(|j| if i == j { d[i] } else { 0.0 }))
}

#[test]
fn the_sphere_has_half_the_displaced_mass_and_no_rotational_term() {
    let m = lamb([1.0, 1.0, 1.0], 1.0);
    let half = 2.0 * PI / 3.0;
    for i in 0..3 {
        assert!((m[i] - half).abs() < 1e-15 * half);
        assert!(m[3 + i].abs() < 1e-15);
    }
    let (k, info) = added_mass(
        &EllipsoidSurface { axes: [1.0; 3] },
        [0.0; 3],
        1.0,
        1e-12,
        40,
    )
    .unwrap();
    for i in 0..6 {
        for j in 0..6 {
            let e = if i == j && i < 3 { half } else { 0.0 };
            assert!((k[i][j] - e).abs() < 1e-13, "{i} {j} {} {info:?}", k[i][j]);
        }
    }
}

#[test]
fn lambs_printed_coefficients_of_prolate_spheroids() {
    let printed = [
        (1.5, [0.30375, 0.62208, 0.09512]),
        (2.0, [0.21002, 0.70421, 0.23942]),
        (3.0, [0.12197, 0.80390, 0.46568]),
        (5.0, [0.05912, 0.89426, 0.69985]),
        (10.0, [0.02071, 0.96023, 0.88354]),
    ];
    for (ratio, k) in printed {
        let got = lamb_coefficients(ratio).unwrap();
        for i in 0..3 {
            assert!(
                (got[i] - k[i]).abs() <= 0.5e-5,
                "ratio {ratio}: k{i} = {} printed {}",
                got[i],
                k[i]
            );
        }
    }
}

#[test]
fn a_triaxial_ellipsoid_through_the_star_solver_matches_carlson() {
    // a gentle one, so that the debug build of `cargo test` stays quick; the Python suite
    // (release) checks (1.2, 1, 0.9), (1, 0.9, 1.1), (1.15, 0.95, 1.05) to 1e-10
    for axes in [[1.06, 1.0, 0.96]] {
        let exact = lamb(axes, 1.0);
        let (k, info) = added_mass(&EllipsoidSurface { axes }, [0.0; 3], 1.0, 1e-11, 36).unwrap();
        let big = exact.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for i in 0..6 {
            for j in 0..6 {
                let e = if i == j { exact[i] } else { 0.0 };
                assert!(
                    (k[i][j] - e).abs() < 1e-10 * big,
                    "{axes:?} {i} {j}: {} vs {e}; {info:?}",
                    k[i][j]
                );
            }
        }
    }
}

#[test]
fn a_near_spherical_body_converges_geometrically() {
    let sf = Spherical::new(&[(2, 0), (3, 1), (3, -2)], 0.1, &[1.0, 0.7, -0.5]).unwrap();
    let (_, c) = sf.volume_centre();
    // to 1e-9 (degree 20), so that the debug build stays quick; the Python suite goes to 1e-13
    let (k, info) = added_mass(&sf, c, 1.0, 1e-9, 48).unwrap();
    assert!(info.estimate <= 1e-9, "{info:?}");
    for i in 0..6 {
        for j in 0..6 {
            assert!((k[i][j] - k[j][i]).abs() < 1e-12);
        }
    }
    // the estimates fall at least 10x per level once converging
    let e: Vec<f64> = info.tried.iter().skip(1).map(|t| t.1).collect();
    for w in e.windows(2) {
        assert!(w[1] < 0.3 * w[0], "{info:?}");
    }
}

fn spheroid_body(ratio: f64, mass: f64) -> M6 {
    let axes = [ratio, 1.0, 1.0];
    let f = lamb(axes, 1.0);
    let b = body_mass(axes, mass);
    diag(std::array::from_fn(|i| f[i] + b[i]))
}

#[test]
fn kirchhoff_keeps_energy_and_casimirs_over_100_time_units() {
    // a triaxial body with a generic impulse: tumbling and drifting
    let axes = [1.5, 1.0, 0.7];
    let f = lamb(axes, 1.0);
    let b = body_mass(axes, 2.0);
    let mut m = diag(std::array::from_fn(|i| f[i] + b[i]));
    m[0][4] = 0.3;
    m[4][0] = 0.3; // a translation-rotation coupling, as a body off its centre has
    let kir = Kirchhoff::new(&m).unwrap();
    let y0 = [
        0.8, -0.3, 0.5, 0.2, 0.7, -0.4, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ];
    let t: Vec<f64> = (0..=20).map(|k| 5.0 * k as f64).collect();
    let mut f = |_t: f64, y: &[f64], dy: &mut [f64]| {
        kir.rate(y, dy);
        Ok(())
    };
    let opts = Options {
        rtol: 1e-12,
        atol: 1e-12,
        max_steps: 1_000_000,
    };
    let (ys, rep) = integrate(&mut f, &y0, &t, 0.05, opts).unwrap();
    let (c0, s0) = invariants(&y0);
    let e0 = kir.energy(&y0[..6]);
    for y in &ys {
        let (c, s) = invariants(y);
        assert!((kir.energy(&y[..6]) - e0).abs() < 1e-12 * e0);
        assert!((c[0] - c0[0]).abs() < 1e-12 * c0[0]);
        assert!((c[1] - c0[1]).abs() < 1e-12 * c0[0]);
        assert!((c[2] - 1.0).abs() < 1e-12);
        for i in 0..6 {
            assert!(
                (s[i] - s0[i]).abs() < 1e-9,
                "spatial impulse {i}: {} vs {} ({rep:?})",
                s[i],
                s0[i]
            );
        }
    }
}

#[test]
fn the_munk_moment_destabilises_axial_translation_at_the_linear_rate() {
    let ratio = 3.0;
    let m = spheroid_body(ratio, 0.5 * 4.0 * PI * ratio / 3.0);
    let kir = Kirchhoff::new(&m).unwrap();
    let p = 1.0;
    let delta = 1e-9;
    // sigma^2 = p^2 (1/m1 - 1/m2) / J2
    let sigma = p * ((1.0 / m[0][0] - 1.0 / m[1][1]) / m[4][4]).sqrt();
    let y0 = [
        p, delta, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ];
    let t_end = (1e-4 / delta).ln() / sigma; // delta cosh grows to about 1e-4
    let t: Vec<f64> = (0..=10).map(|k| t_end * k as f64 / 10.0).collect();
    let mut f = |_t: f64, y: &[f64], dy: &mut [f64]| {
        kir.rate(y, dy);
        Ok(())
    };
    let opts = Options {
        rtol: 1e-13,
        atol: 1e-20,
        max_steps: 1_000_000,
    };
    let (ys, _) = integrate(&mut f, &y0, &t, 0.01, opts).unwrap();
    for (tk, y) in t.iter().zip(&ys) {
        let lin = delta * (sigma * tk).cosh();
        // P_2 = delta cosh(sigma t) to the linearisation's error O(delta^2 cosh^2)
        assert!((y[1] - lin).abs() < 1e-5 * lin, "t={tk}: {} vs {lin}", y[1]);
    }
}

#[test]
fn a_spheres_moments_and_a_shifted_one() {
    let sf = Spherical::new(&[(1, 0)], 0.0, &[1.0]).unwrap();
    let (v, c, i) = sf.moments();
    assert!((v - 4.0 * PI / 3.0).abs() < 1e-14);
    assert!(c.iter().all(|x| x.abs() < 1e-15));
    for a in 0..3 {
        assert!((i[a][a] - 0.4).abs() < 1e-14); // 2/5 M R^2
    }
    // r = 1 + eps Y_10 is, to first order in eps, the unit sphere shifted along z by
    // eps sqrt(3 / 4 pi): the centre moves by that much
    let eps = 1e-4;
    let sf = Spherical::new(&[(1, 0)], eps, &[1.0]).unwrap();
    let (_, c, _) = sf.moments();
    let shift = eps * (3.0 / (4.0 * PI)).sqrt();
    assert!((c[2] - shift).abs() < 10.0 * eps * eps, "{c:?} {shift}");
}

#[test]
fn the_connection_respects_the_families_symmetries() {
    use super::swimmer::{Family, SpatialModel};
    let model = |modes: Vec<(i64, i64)>| SpatialModel {
        family: Family::Spherical { modes, eps: 0.1 },
        mass: 1.0,
        rho: 1.0,
        tol: 1e-12,
        max_degree: 40,
    };
    // the sphere: no coupling
    let l = model(vec![(2, 0), (3, 0)]).locked(&[0.0, 0.0]).unwrap();
    assert!(l.coupling.iter().all(|v| v.abs() < 1e-14));
    // axisymmetric: only V_z
    let l = model(vec![(2, 0), (3, 0)]).locked(&[0.5, 0.3]).unwrap();
    for i in 0..6 {
        for j in 0..2 {
            let a = l.connection[i * 2 + j];
            assert!(
                if i == 2 {
                    j == 1 || a.abs() > 1e-4
                } else {
                    a.abs() < 1e-13
                },
                "{i} {j} {a}"
            );
        }
    }
    // mirror-symmetric about the three coordinate planes: none
    let l = model(vec![(2, 0), (4, 0), (2, 2)])
        .locked(&[0.5, -0.3, 0.4])
        .unwrap();
    assert!(l.connection.iter().all(|v| v.abs() < 1e-14));
    // the ellipsoid: Lamb's masses, no coupling
    let e = SpatialModel {
        family: Family::Ellipsoid,
        mass: 2.0,
        rho: 1.0,
        tol: 1e-12,
        max_degree: 40,
    };
    let l = e.locked(&[2.0, 1.0, 1.0]).unwrap();
    let lamb = super::ellipsoid::added_mass([2.0, 1.0, 1.0], 1.0);
    assert!((l.mass[0][0] - 2.0 - lamb[0]).abs() < 1e-14);
    assert!(l.connection.iter().all(|v| *v == 0.0));
}

#[test]
fn the_ladder_compares_degrees_at_least_four_apart() {
    for max in 12..=64 {
        for start in [4, 8, 12, 20, 28, 60, 70] {
            let l = ladder(start, max);
            assert!(l.len() >= 2, "{start} {max} {l:?}");
            assert_eq!(*l.last().unwrap(), max);
            assert!(
                l.windows(2).all(|w| w[1] >= w[0] + 4),
                "{start} {max} {l:?}"
            );
        }
    }
    assert_eq!(ladder(8, 37), vec![8, 12, 16, 20, 28, 37]);
}

#[test]
fn the_smallest_radius_finds_a_dent_at_a_pole() {
    // Y_l0 peaks at the poles, beyond the last Gauss ring: r(0) = 1 - a sqrt((2l + 1) / 4 pi).
    let s = Spherical::new(&[(6, 0)], 1.0, &[-0.5]).unwrap();
    let y0 = (13.0 / (4.0 * PI)).sqrt();
    assert!((s.min_radius() - (1.0 - 0.5 * y0)).abs() < 1e-14);
    let e = Spherical::new(&[(8, 0)], 1.0, &[-0.87])
        .unwrap_err()
        .to_string();
    assert!(e.contains("min r = -0.0119"), "{e}");
}

#[test]
fn the_star_solves_derivative_matches_lambs_exact_one() {
    use crate::dual::Dual;
    // light for the debug build of `cargo test`; the Python suite holds 1e-10 at 1.2 : 1 : 0.9
    let axes = [1.1, 1.0, 0.95];
    let sf = EllipsoidSurface { axes };
    let (m, dm, info) =
        super::sensitivity::added_mass_jacobian(&sf, [0.0; 3], &[[0.0; 3]; 3], 1.0, 1e-8, 40)
            .unwrap();
    assert!(info.estimate <= 1e-8, "{info:?}");
    let exact = lamb(axes, 1.0);
    for j in 0..3 {
        let d = lamb(
            std::array::from_fn(|i| Dual {
                v: axes[i],
                d: if i == j { 1.0 } else { 0.0 },
            }),
            1.0,
        );
        for i in 0..6 {
            assert!((m[i][i] - exact[i]).abs() < 1e-8 * exact[0], "{i}");
            assert!(
                (dm[j][i][i] - d[i].d).abs() < 1e-7,
                "{j} {i}: {} {}",
                dm[j][i][i],
                d[i].d
            );
        }
    }
}

#[test]
fn the_connections_derivative_matches_central_differences() {
    use super::swimmer::{Family, SpatialModel};
    let model = SpatialModel {
        family: Family::Spherical {
            modes: vec![(2, 1), (3, -2)],
            eps: 0.1,
        },
        mass: 1.0,
        rho: 1.0,
        tol: 1e-10,
        max_degree: 24,
    };
    let s0 = [0.3, -0.4];
    let jet = model.locked_jet(&s0).unwrap();
    let h = 1e-3;
    for i in 0..2 {
        let at = |d: f64| {
            let mut s = s0;
            s[i] += d;
            model.locked(&s).unwrap().connection
        };
        let (p, m) = (at(h), at(-h));
        for x in 0..12 {
            let fd = (p[x] - m[x]) / (2.0 * h);
            // the central difference's h^2 remainder bounds the agreement
            assert!((jet.dconnection[i][x] - fd).abs() < 1e-6, "{i} {x}");
        }
    }
    let f = super::derivatives::curvature(&jet, 2);
    // F[c][0][1] = -F[c][1][0] exactly, and the loop in (s_0, s_1) moves the body
    let big = (0..6).map(|c| f[c * 4 + 1].abs()).fold(0.0, f64::max);
    assert!(
        (0..6).all(|c| f[c * 4 + 1] == -f[c * 4 + 2]) && big > 1e-4,
        "{f:?}"
    );
}
