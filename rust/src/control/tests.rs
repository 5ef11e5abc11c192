use super::swimmer::SwimmerFields;
use super::tape::{Op, Tape};
use super::*;
use crate::dynamics::invariants;
use crate::fluid::resolution::Resolution;
use crate::fluid::Monopole;
use crate::model::{BodyModel, Swimmer};
use crate::shape::{Conformal, Radial};

/// The unicycle `x' = cos(th) u1, y' = sin(th) u1, th' = u2`.
fn unicycle() -> TapeSource {
    let ops = vec![Op::Var(2), Op::Cos(0), Op::Sin(0), Op::Const(1.0)];
    let g1 = vec![Some(1), Some(2), None];
    let g2 = vec![None, None, Some(3)];
    TapeSource {
        tape: Tape::new(ops, 3, vec![g1, g2], &[]).unwrap(),
        drift: false,
        shape: None,
    }
}

/// The chained form `x1' = u1, x2' = u2, x_k' = x_(k-1) u1` on `R^dim`.
fn chained(dim: usize) -> TapeSource {
    let mut ops = vec![Op::Const(1.0)];
    let mut g1 = vec![Some(0), None];
    for k in 1..dim - 1 {
        ops.push(Op::Var(k));
        g1.push(Some(ops.len() as u32 - 1));
    }
    let mut g2 = vec![None; dim];
    g2[1] = Some(0);
    TapeSource {
        tape: Tape::new(ops, dim, vec![g1, g2], &[]).unwrap(),
        drift: false,
        shape: None,
    }
}

fn rank_at(src: &dyn Source, q: &[f64], depth: usize) -> Rank {
    let mut ws = Workspace::new(src, depth).unwrap();
    ws.brackets(src, q).unwrap();
    rank(&ws.values, src.tape().dim, ws.words.len(), DEFAULT_TOL)
}

#[test]
fn unicycle_bracket_is_the_sideways_direction() {
    let src = unicycle();
    let th = 0.7;
    let mut ws = Workspace::new(&src, 1).unwrap();
    ws.brackets(&src, &[0.3, -0.2, th]).unwrap();
    // [g1, g2] = Dg2 g1 - Dg1 g2 = (sin th, -cos th, 0)
    assert_eq!(ws.words[2], bracket::Word::Bracket(0, 1));
    let v = &ws.values[6..9];
    assert!((v[0] - th.sin()).abs() < 1e-15 && (v[1] + th.cos()).abs() < 1e-15);
    assert_eq!(rank_at(&src, &[0.0, 0.0, th], 1).rank, 3);
    assert_eq!(rank_at(&src, &[0.0, 0.0, th], 1).spanning, vec![0, 1, 2]);
}

#[test]
fn brackets_of_words_follow_antisymmetry_and_jacobi() {
    use bracket::Word::{Bracket, Field, Pair};
    let src = chained(5);
    let q = [0.3, -0.7, 0.2, 0.9, -0.4];
    // 0: g1, 1: g2, 2: [g1,g2], 3: [g2,g1], 4: [g1,[g1,g2]], 5: [[g1,g2],g1], 6: [[g1,g2],[g1,g2]]
    let words = vec![
        Field(0),
        Field(1),
        Bracket(0, 1),
        Pair(1, 0),
        Bracket(0, 2),
        Pair(2, 0),
        Pair(2, 2),
    ];
    let mut ws = Workspace::with_words(&src, words).unwrap();
    ws.brackets(&src, &q).unwrap();
    let v = |w: usize| &ws.values[w * 5..(w + 1) * 5];
    for k in 0..5 {
        assert_eq!(v(2)[k], -v(3)[k]);
        assert_eq!(v(4)[k], -v(5)[k]);
        assert_eq!(v(6)[k], 0.0);
    }
    // [g1, [g1, g2]] of the chained form is (0, 0, 0, 1, 0)
    assert_eq!(v(4), &[0.0, 0.0, 0.0, 1.0, 0.0]);
    assert!(Workspace::with_words(&src, vec![Field(0), Pair(0, 3)]).is_err());
    assert!(Workspace::with_words(&src, vec![Field(7)]).is_err());
}

#[test]
fn chained_form_needs_depth_three() {
    let src = chained(5);
    let q = [0.1, 0.2, -0.3, 0.4, 0.5];
    let ranks: Vec<usize> = (1..=3).map(|d| rank_at(&src, &q, d).rank).collect();
    assert_eq!(ranks, vec![3, 4, 5]);
}

#[test]
fn tape_derivatives_match_the_closed_form() {
    // y = exp(x0) / (1 + x1^2) + ln(x0) sin(x1), second-order jet at (0.7, -0.4)
    let ops = vec![
        Op::Var(0),
        Op::Var(1),
        Op::Exp(0),
        Op::Const(1.0),
        Op::Pow(1, 2.0),
        Op::Add(3, 4),
        Op::Div(2, 5),
        Op::Ln(0),
        Op::Sin(1),
        Op::Mul(7, 8),
        Op::Add(6, 9),
    ];
    let tape = Tape::new(ops, 2, vec![vec![Some(10), None]], &[]).unwrap();
    let space = jet::JetSpace::new(2, 2);
    let mut regs = vec![0.0; 11 * space.ncoef];
    let mut work = vec![0.0; 4 * space.ncoef];
    let (a, b) = (0.7f64, -0.4f64);
    let tables = tape.tables(&space);
    tape.eval(&space, &tables, &[a, b], &[], &mut regs, &mut work, 2)
        .unwrap();
    let y = &regs[10 * space.ncoef..];
    let d = 1.0 + b * b;
    let exact_ab = -2.0 * b * a.exp() / (d * d) + b.cos() / a;
    assert!((y[0] - (a.exp() / d + a.ln() * b.sin())).abs() < 1e-14);
    assert!((y[space.quadratic(0, 1)] - exact_ab).abs() < 1e-13);
    let exact_aa = a.exp() / d - b.sin() / (a * a);
    assert!((y[space.quadratic(0, 0)] - exact_aa / 2.0).abs() < 1e-13);
}

fn conformal_swimmer(m: usize) -> Swimmer {
    let shape = crate::shape::Shape::Conformal(Conformal::new(m, false).unwrap());
    Swimmer::new(
        shape,
        1.3,
        0.8,
        BodyModel::Paper,
        "spectral",
        Resolution::AUTO,
        Monopole::Drop,
        1e-12,
    )
    .unwrap()
}

#[test]
fn spatial_impulse_gradients_annihilate_every_bracket() {
    let src = SwimmerFields::new(conformal_swimmer(1), true).unwrap();
    let q = [0.2, -0.1, 0.4, 0.3, -0.2, 0.1, 0.05, -0.04];
    let mut ws = Workspace::new(&src, 2).unwrap();
    ws.brackets(&src, &q).unwrap();
    let dim = 8;
    // gradients of the three invariants by central differences
    let h = 1e-6;
    let mut worst: f64 = 0.0;
    let mut scale: f64 = 0.0;
    for c in 0..3 {
        let grad: Vec<f64> = (0..dim)
            .map(|k| {
                let (mut a, mut b) = (q, q);
                a[k] += h;
                b[k] -= h;
                (invariants(&a)[c] - invariants(&b)[c]) / (2.0 * h)
            })
            .collect();
        for w in 0..ws.words.len() {
            let col = &ws.values[w * dim..(w + 1) * dim];
            let dot: f64 = col.iter().zip(&grad).map(|(x, y)| x * y).sum();
            worst = worst.max(dot.abs());
            scale = scale.max(col.iter().map(|x| x.abs()).fold(0.0, f64::max));
        }
    }
    assert!(worst < 1e-8 * scale, "{worst} vs {scale}");
    let r = rank(&ws.values, dim, ws.words.len(), DEFAULT_TOL);
    assert_eq!(r.rank, dim - 3, "{:?}", r.singular_values);
}

#[test]
fn scans_do_not_depend_on_chunking() {
    // m = 2: (a1, b1, a2, b2); the ellipse modes alone cannot translate (central symmetry)
    let src = SwimmerFields::new(conformal_swimmer(2), false).unwrap();
    let low = [-1.0, -1.0, -3.0, -0.1, -0.1, -0.1, -0.1];
    let high = [1.0, 1.0, 3.0, 0.1, 0.1, 0.1, 0.1];
    let w = scan::row_width(7);
    let rows = |start: u64, count: usize| {
        let mut out = vec![0.0; count * w];
        scan::scan(&src, 1, true, &low, &high, 7, start, DEFAULT_TOL, &mut out).unwrap();
        out
    };
    let all = rows(0, 10);
    assert_eq!(all, [rows(0, 4), rows(4, 6)].concat());
    let ranks: Vec<f64> = (0..10).map(|i| all[i * w + 7]).collect();
    assert!(ranks.iter().all(|&r| r == 7.0), "{ranks:?}");
}

#[test]
fn bad_inputs_are_errors() {
    let src = unicycle();
    assert!(Workspace::new(&src, 9).is_err());
    assert!(scan::check_box(&[1.0, 0.0, 0.0], &[0.0, 1.0, 1.0], 3).is_err());
    let mut ws = Workspace::new(&src, 1).unwrap();
    assert!(ws.brackets(&src, &[0.0, f64::NAN, 0.0]).is_err());
    assert!(check_tol(0.0).is_err() && check_tol(1.5).is_err());
    let mb = crate::shape::Shape::Radial(Radial::mason_burdick(0.1).unwrap());
    let sw = Swimmer::new(
        mb,
        1.0,
        1.0,
        BodyModel::Paper,
        "bie",
        Resolution::Fixed(64),
        Monopole::Drop,
        1e-12,
    )
    .unwrap();
    let src = SwimmerFields::new(sw, false).unwrap();
    let mut ws = Workspace::new(&src, 1).unwrap();
    // r = 1 + 0.1 * 20 cos 2 sigma < 0 somewhere: not admissible
    assert!(ws.brackets(&src, &[0.0, 0.0, 0.0, 20.0, 0.0, 0.0]).is_err());
}
