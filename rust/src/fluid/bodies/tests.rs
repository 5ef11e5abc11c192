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
    let (m, dm, _) =
        added_mass_derivatives(&place(0.0), &motion, 1.0, res, 1e-12, Noun::Body).unwrap();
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
