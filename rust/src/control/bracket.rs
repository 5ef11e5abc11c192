//! Lie brackets of vector fields on jets: `[X, Y] = DY X - DX Y` (the paper's convention,
//! section *Swimmer controllability*, via `ad_f g = [f, g]`).
//!
//! Words are right-nested brackets `[X_k, [X_(k-1), ... [X_1, g_j]]]`, which span the Lie
//! algebra the fields generate. Depth `d` means every word of length `<= d + 1`:
//! - driftless (`impulse = "zero"`): level 0 is `g_1..g_n`, level `k` is `[g_i, w]` for every
//!   word `w` of level `k - 1` (at level 1 only `i < j`, by antisymmetry);
//! - with drift (`impulse = "free"`): the strong accessibility algebra (definition sad): level 0
//!   is `g_1..g_n`, level `k` is `[X, w]` with `X` in `{f, g_1..g_n}`.
//!
//! Fields are jets of order `K = depth` about the state; a word of level `k` is exact to order
//! `K - k`, so the top level gives exact values.

use super::jet::JetSpace;
use super::tape::Tape;

/// A bracket word: a field, `[field, word]`, or `[word, word]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Word {
    /// Field `k` of the tape.
    Field(usize),
    /// `[field, word]` (the right-nested words of [`words`]).
    Bracket(usize, usize),
    /// `[word, word]`, both earlier in the list (any word, e.g. `[[g1,g2],[g1,g3]]`).
    Pair(usize, usize),
}

/// Levels (number of brackets) of a word list whose `Bracket` and `Pair` entries name earlier
/// words; `None` when a reference is not earlier or a field index is out of range.
pub fn levels(words: &[Word], n_fields: usize) -> Option<Vec<usize>> {
    let mut out: Vec<usize> = Vec::with_capacity(words.len());
    for (i, w) in words.iter().enumerate() {
        let l = match *w {
            Word::Field(k) => (k < n_fields).then_some(0)?,
            Word::Bracket(x, v) => (x < n_fields && v < i).then(|| out[v] + 1)?,
            Word::Pair(a, b) => (a < i && b < i).then(|| out[a] + out[b] + 1)?,
        };
        out.push(l);
    }
    Some(out)
}

/// The words of depth `depth` over the tape's fields; `drift`: field 0 is the drift, and
/// `strong`: brackets with it are included (the strong accessibility algebra; otherwise the Lie
/// algebra of the control fields alone, as in theorem drift_not_zero).
pub fn words(n_fields: usize, drift: bool, depth: usize, strong: bool) -> (Vec<Word>, Vec<usize>) {
    let first = usize::from(drift);
    let left = if drift && !strong { 1 } else { 0 };
    let mut out: Vec<Word> = (first..n_fields).map(Word::Field).collect();
    let mut level = vec![0; out.len()];
    let mut start = 0;
    for l in 1..=depth {
        let end = out.len();
        for w in start..end {
            for x in left..n_fields {
                if let Word::Field(j) = out[w] {
                    // [g_j, g_j] = 0 and [g_x, g_j] = -[g_j, g_x]
                    if x == j || (x >= first && x > j) {
                        continue;
                    }
                }
                out.push(Word::Bracket(x, w));
                level.push(l);
            }
        }
        start = end;
    }
    (out, level)
}

/// The name of word `w`, e.g. `[g1,[g2,g3]]`, with fields named `names`.
pub fn word_name(words: &[Word], w: usize, names: &[String]) -> String {
    match words[w] {
        Word::Field(k) => names[k].clone(),
        Word::Bracket(x, v) => format!("[{},{}]", names[x], word_name(words, v, names)),
        Word::Pair(a, b) => format!(
            "[{},{}]",
            word_name(words, a, names),
            word_name(words, b, names)
        ),
    }
}

/// Jets of every word: `out[(w * dim + a) * nc..]` is component `a` of word `w`; `deps`
/// holds the jet variables each component depends on (as [`Tape::deps`]; 0: constant or zero),
/// so vanishing derivatives are skipped. `regs` are the evaluated tape registers.
pub fn evaluate(
    tape: &Tape,
    space: &JetSpace,
    regs: &[f64],
    words: &[Word],
    level: &[usize],
    out: &mut [f64],
    deps: &mut [u64],
    tmp: &mut [f64],
) -> crate::error::Result<()> {
    let nc = space.ncoef;
    let dim = tape.dim;
    let k_max = space.order;
    let field = |k: usize, a: usize| tape.fields[k][a].map(|r| &regs[r as usize * nc..][..nc]);
    let fdeps = |k: usize, a: usize| tape.fields[k][a].map_or(0, |r| tape.deps[r as usize]);
    let (mut xv, mut yv) = ([0.0; 64], [0.0; 64]);
    for w in 0..words.len() {
        // a deep word of a wide system costs up to a second: Ctrl-C is checked per word
        crate::cancel::check()?;
        let (done, rest) = out.split_at_mut(w * dim * nc);
        let dst = &mut rest[..dim * nc];
        let (deps_done, deps_rest) = deps.split_at_mut(w * dim);
        match words[w] {
            Word::Field(k) => {
                for a in 0..dim {
                    let o = &mut dst[a * nc..(a + 1) * nc];
                    match field(k, a) {
                        Some(j) => o.copy_from_slice(j),
                        None => o.fill(0.0),
                    }
                    deps_rest[a] = fdeps(k, a);
                }
            }
            Word::Bracket(x, v) => {
                let r = k_max - level[w];
                let len = space.len(r);
                let y = |a: usize| &done[(v * dim + a) * nc..][..nc];
                let ydeps = |a: usize| deps_done[v * dim + a];
                if r == 0 {
                    // values only: dense dot products with the gradients (coefficients 1..=nv)
                    let nv = tape.vars.len();
                    for (b, &sb) in tape.vars.iter().enumerate() {
                        xv[b] = field(x, sb).map_or(0.0, |j| j[0]);
                        yv[b] = y(sb)[0];
                    }
                    for a in 0..dim {
                        let (dya, dxa) = (ydeps(a), fdeps(x, a));
                        let mut acc = 0.0;
                        if dya != 0 {
                            let g = &y(a)[1..=nv];
                            acc += g.iter().zip(&xv[..nv]).map(|(p, q)| p * q).sum::<f64>();
                        }
                        if dxa != 0 {
                            let g = &field(x, a).unwrap_or(&[])[1..=nv];
                            acc -= g.iter().zip(&yv[..nv]).map(|(p, q)| p * q).sum::<f64>();
                        }
                        dst[a * nc] = acc;
                        deps_rest[a] = u64::from(dya | dxa != 0);
                    }
                    continue;
                }
                for a in 0..dim {
                    let o = &mut dst[a * nc..(a + 1) * nc];
                    o[..len].fill(0.0);
                    let mut m = 0u64;
                    let (dya, dxa) = (ydeps(a), fdeps(x, a));
                    for (b, &sb) in tape.vars.iter().enumerate() {
                        let bit = 1u64 << b;
                        // DY X: (d_b Y_a) X_sb
                        if dya & bit != 0 {
                            if let Some(xs) = field(x, sb) {
                                if r == 0 {
                                    o[0] += y(a)[space.linear(b)] * xs[0];
                                } else if r == 1 {
                                    space.deriv_mul_acc1(y(a), b, xs, 1.0, o);
                                } else {
                                    space.deriv(y(a), b, tmp, r);
                                    space.mul_acc(tmp, xs, 1.0, o, r);
                                }
                                m |= dya | fdeps(x, sb);
                            }
                        }
                        // - DX Y: (d_b X_a) Y_sb
                        if dxa & bit != 0 && (ydeps(sb) != 0 || y(sb)[0] != 0.0) {
                            let xa = field(x, a).unwrap_or(&[]);
                            if r == 0 {
                                o[0] -= xa[space.linear(b)] * y(sb)[0];
                            } else if r == 1 {
                                space.deriv_mul_acc1(xa, b, y(sb), -1.0, o);
                            } else {
                                space.deriv(xa, b, tmp, r);
                                space.mul_acc(tmp, y(sb), -1.0, o, r);
                            }
                            m |= dxa | ydeps(sb);
                        }
                    }
                    // a bracket that received no term is identically zero
                    deps_rest[a] = m;
                }
            }
            Word::Pair(u, v) => {
                // [U, V] = DV U - DU V with both words' jets (exact to orders above r)
                let r = k_max - level[w];
                let len = space.len(r);
                let jet = |w: usize, a: usize| &done[(w * dim + a) * nc..][..nc];
                let dep = |w: usize, a: usize| deps_done[w * dim + a];
                for a in 0..dim {
                    let o = &mut dst[a * nc..(a + 1) * nc];
                    o[..len].fill(0.0);
                    let mut m = 0u64;
                    for (b, &sb) in tape.vars.iter().enumerate() {
                        let bit = 1u64 << b;
                        for (x, y, sign) in [(u, v, 1.0), (v, u, -1.0)] {
                            // sign (d_b Y_a) X_sb
                            if dep(y, a) & bit != 0 && (dep(x, sb) != 0 || jet(x, sb)[0] != 0.0) {
                                space.deriv(jet(y, a), b, tmp, r);
                                space.mul_acc(tmp, jet(x, sb), sign, o, r);
                                m |= dep(y, a) | dep(x, sb);
                            }
                        }
                    }
                    deps_rest[a] = m;
                }
            }
        }
    }
    Ok(())
}
