use super::*;
use crate::scalar::Cx;
use std::f64::consts::PI;

fn circle(c: Cx<f64>, r: f64) -> Curve {
    let pts: Vec<Cx<f64>> = (0..16)
        .map(|j| c + Cx::cis(2.0 * PI * j as f64 / 16.0).scale(r))
        .collect();
    Curve::new(&pts, false).unwrap()
}

#[test]
fn a_cylinder_in_a_circular_tank_has_the_closed_form_added_mass() {
    // m = rho pi a^2 (b^2 + a^2) / (b^2 - a^2), no rotational added mass
    for (a, b) in [(1.0, 2.0), (1.0, 1.25), (0.3, 3.0)] {
        let (m, info) = added_mass(
            &[circle(Cx::zero(), a)],
            Some(&circle(Cx::zero(), b)),
            1.5,
            Resolution::AUTO,
            1e-12,
        )
        .unwrap();
        let exact = 1.5 * PI * a * a * (b * b + a * a) / (b * b - a * a);
        for (k, want) in [
            (0, exact),
            (4, exact),
            (8, 0.0),
            (1, 0.0),
            (2, 0.0),
            (5, 0.0),
        ] {
            assert!(
                (m[k] - want).abs() <= 1e-12 * exact,
                "a={a} b={b} entry {k}: {} vs {want} ({info:?})",
                m[k]
            );
        }
        assert!(info.estimate <= 1e-12);
    }
}

#[test]
fn far_apart_bodies_tend_to_their_single_matrices_like_the_inverse_square() {
    let one = added_mass(
        &[circle(Cx::zero(), 1.0)],
        None,
        1.0,
        Resolution::AUTO,
        1e-12,
    )
    .unwrap()
    .0;
    assert!((one[0] - PI).abs() < 1e-12 && (one[4] - PI).abs() < 1e-12);
    let coupling = |d: f64| {
        let (m, _) = added_mass(
            &[
                circle(Cx::real(-d / 2.0), 1.0),
                circle(Cx::real(d / 2.0), 1.0),
            ],
            None,
            1.0,
            Resolution::AUTO,
            1e-12,
        )
        .unwrap();
        // the x-x coupling of the two bodies: -2 pi a^4 / d^2 to leading order
        m[3]
    };
    for d in [20.0, 40.0, 80.0] {
        let c = coupling(d);
        let lead = 2.0 * PI / (d * d);
        assert!(
            (c.abs() - lead).abs() < 3.0 * lead / (d * d),
            "d={d}: {c} vs {lead}"
        );
    }
}

#[test]
fn overlapping_bodies_and_bad_counts_are_refused() {
    let e = added_mass(
        &[circle(Cx::zero(), 1.0), circle(Cx::real(1.0), 1.0)],
        None,
        1.0,
        Resolution::AUTO,
        1e-12,
    )
    .unwrap_err();
    assert!(matches!(e, Error::Shape(_)), "{e}");
    assert!(added_mass(&[], None, 1.0, Resolution::AUTO, 1e-12).is_err());
    let e = added_mass(
        &[circle(Cx::zero(), 1.0), circle(Cx::real(2.0 + 1e-6), 1.0)],
        None,
        1.0,
        Resolution::Auto { max: 512 },
        1e-12,
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("closest approach 1.0") && matches!(e, Error::Solver(_)),
        "{e}"
    );
}

#[test]
fn derivatives_under_rigid_motions_agree_with_differences() {
    // body 1 of two ellipses translates and turns; its matrix moves with it
    let pts = |c: Cx<f64>| -> Vec<Cx<f64>> {
        (0..16)
            .map(|j| {
                let t = 2.0 * PI * j as f64 / 16.0;
                c + Cx::new(0.8 * t.cos(), 0.3 * t.sin())
            })
            .collect()
    };
    let (a, b) = (
        Curve::new(&pts(Cx::zero()), false).unwrap(),
        Curve::new(&pts(Cx::zero()), false).unwrap(),
    );
    let place = |h: f64| {
        vec![
            Placed::fixed(&a),
            Placed {
                curve: &b,
                at: Cx::new(1.9 + 0.3 * h, 0.4 - 0.2 * h),
                angle: 0.5 + 0.7 * h,
            },
        ]
    };
    // d/dh of the placement: at' = (0.3, -0.2), angle' = 0.7; as a motion about the origin
    let at = Cx::new(1.9, 0.4);
    let motion = vec![vec![
        Motion {
            v: Cx::zero(),
            w: 0.0,
        },
        Motion {
            v: Cx::new(0.3, -0.2) - at.mul_i().scale(0.7),
            w: 0.7,
        },
    ]];
    let res = Resolution::Fixed(256);
    let (m, dm, _, _) =
        added_mass_derivatives(&place(0.0), &motion, &[], 1.0, res, 1e-12, Noun::Body).unwrap();
    let mut fd = vec![0.0; m.len()];
    for (k, w) in [(-2.0, 1.0), (-1.0, -8.0), (1.0, 8.0), (2.0, -1.0)] {
        let h = 1e-3;
        let (mk, _) = added_mass_placed(&place(k * h), None, 1.0, res, 1e-12, Noun::Body).unwrap();
        for (f, v) in fd.iter_mut().zip(&mk) {
            *f += w * v / (12.0 * h);
        }
    }
    let scale = dm[0].iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let err = fd
        .iter()
        .zip(&dm[0])
        .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
    assert!(scale > 0.1 && err < 1e-10 * scale, "{err} {scale}");
}

#[test]
fn second_derivatives_along_a_curved_path_agree_with_differences_of_the_first() {
    // three ellipses; bodies 1 and 2 move along a path curved in (h1, h2), so that q_ab != 0 and
    // the angles' rates multiply: every term of the second derivative is exercised
    let ell = |a: f64, b: f64| -> Curve {
        let pts: Vec<Cx<f64>> = (0..16)
            .map(|j| Cx::cis(2.0 * PI * j as f64 / 16.0))
            .map(|z| Cx::new(a * z.re, b * z.im))
            .collect();
        Curve::new(&pts, false).unwrap()
    };
    let curves = [ell(0.8, 0.3), ell(0.6, 0.2), ell(0.5, 0.25)];
    // pose of body k at h: q_k(h), phi_k(h) (phi linear in h, q quadratic)
    type Pose = (Cx<f64>, f64, [Cx<f64>; 2], [f64; 2], [Cx<f64>; 4]);
    let pose = |k: usize, h: [f64; 2]| -> Pose {
        let (c0, ca, cb, caa, cab, cbb) = match k {
            0 => (
                Cx::zero(),
                Cx::zero(),
                Cx::zero(),
                Cx::zero(),
                Cx::zero(),
                Cx::zero(),
            ),
            1 => (
                Cx::new(1.9, 0.4),
                Cx::new(0.3, -0.2),
                Cx::new(0.1, 0.25),
                Cx::new(0.2, 0.1),
                Cx::new(-0.15, 0.3),
                Cx::new(0.05, -0.2),
            ),
            _ => (
                Cx::new(-0.6, 1.5),
                Cx::new(-0.1, 0.2),
                Cx::new(0.3, 0.0),
                Cx::new(0.0, -0.1),
                Cx::new(0.2, 0.1),
                Cx::new(0.1, 0.1),
            ),
        };
        let (w0, wa, wb) = match k {
            0 => (0.0, 0.0, 0.0),
            1 => (0.5, 0.7, -0.4),
            _ => (-0.3, 0.2, 0.6),
        };
        let q = c0
            + ca.scale(h[0])
            + cb.scale(h[1])
            + caa.scale(0.5 * h[0] * h[0])
            + cab.scale(h[0] * h[1])
            + cbb.scale(0.5 * h[1] * h[1]);
        let qa = ca + caa.scale(h[0]) + cab.scale(h[1]);
        let qb = cb + cab.scale(h[0]) + cbb.scale(h[1]);
        (
            q,
            w0 + wa * h[0] + wb * h[1],
            [qa, qb],
            [wa, wb],
            [caa, cab, cab, cbb],
        )
    };
    let res = Resolution::Fixed(192);
    let eval = |h: [f64; 2], second: bool| {
        let poses: Vec<Pose> = (0..3).map(|k| pose(k, h)).collect();
        let placed: Vec<Placed<'_>> = (0..3)
            .map(|k| Placed {
                curve: &curves[k],
                at: poses[k].0,
                angle: poses[k].1,
            })
            .collect();
        let motions: Vec<Vec<Motion>> = (0..2)
            .map(|a| {
                poses
                    .iter()
                    .map(|p| Motion {
                        v: p.2[a] - p.0.mul_i().scale(p.3[a]),
                        w: p.3[a],
                    })
                    .collect()
            })
            .collect();
        let pairs: Vec<Pair> = if second {
            [(0, 0), (0, 1), (1, 1)]
                .iter()
                .map(|&(a, b)| Pair {
                    a,
                    b,
                    accel: poses
                        .iter()
                        .map(|p| Acceleration {
                            at: p.0,
                            ddq: p.4[2 * a + b],
                            ddphi: 0.0,
                        })
                        .collect(),
                })
                .collect()
        } else {
            vec![]
        };
        let (_, d1, d2, _) =
            added_mass_derivatives(&placed, &motions, &pairs, 1.0, res, 1e-12, Noun::Body).unwrap();
        (d1, d2)
    };
    let (_, d2) = eval([0.0, 0.0], true);
    let h = 1e-3;
    for (pi, &(a, b)) in [(0, 0), (0, 1), (1, 1)].iter().enumerate() {
        // fourth-order differences along b of the exact first derivative along a
        let mut fd = vec![0.0; d2[pi].len()];
        for (m, w) in [(-2.0, 1.0), (-1.0, -8.0), (1.0, 8.0), (2.0, -1.0)] {
            let mut at = [0.0; 2];
            at[b] = m * h;
            let (d1, _) = eval(at, false);
            for (f, v) in fd.iter_mut().zip(&d1[a]) {
                *f += w * v / (12.0 * h);
            }
        }
        let scale = d2[pi].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let err = fd
            .iter()
            .zip(&d2[pi])
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        // measured: 4e-12, 5e-13, 5e-13 relative (the differences' own error)
        assert!(
            scale > 0.01 && err < 1e-10 * scale,
            "({a}, {b}): {err:.2e} of {scale:.2e}"
        );
    }
}
