//! Truncated multivariate Taylor polynomials ("jets") of a fixed order in a few variables.
//!
//! A jet of order `K` in `n` variables stores the Taylor coefficients of a function about a
//! point, `sum_{|a| <= K} c_a delta^a`, with the monomials in graded order, so the jet truncated
//! to order `r <= K` is a prefix of the coefficient slice. Products, derivatives and the
//! elementary functions act exactly on the coefficients, so derivatives of vector fields come
//! out exact (to rounding) with no step size. Truncation bookkeeping: a jet whose coefficients
//! are exact up to degree `r` gives, after `d/d delta_b`, a jet exact up to degree `r - 1`, and
//! products never move garbage above degree `r` below it — so the Lie brackets of
//! the control room's `bracket` module can run every level in the same space.

/// Monomial tables of the jets of order `order` in `nvars` variables.
#[derive(Clone, Debug)]
pub struct JetSpace {
    /// Number of variables.
    pub nvars: usize,
    /// Truncation order.
    pub order: usize,
    /// Number of coefficients `C(nvars + order, order)`.
    pub ncoef: usize,
    /// Per monomial, the variables it contains (bit `b` for variable `b`).
    masks: Vec<u64>,
    /// `deg_end[r]`: number of monomials of degree `<= r`.
    deg_end: Vec<usize>,
    /// `(i, j, k)` with `x^i x^j = x^k`, sorted by the degree of `k`.
    mul: Vec<(u32, u32, u32)>,
    mul_end: Vec<usize>,
    /// Per variable `b`: `(src, dst, factor)` with `d/dx_b (x^src) = factor x^dst`, by degree.
    deriv: Vec<Vec<(u32, u32, f64)>>,
    deriv_end: Vec<Vec<usize>>,
    /// `quad[b nv + c] = (index of x_b x_c, d(x_b x_c)/dx_b / x_c)` (order >= 2).
    quad: Vec<(u32, f64)>,
}

/// The exponents of the monomials of `nvars` variables to `order`, in graded order.
pub(crate) fn monomials(nvars: usize, order: usize) -> Vec<Vec<u8>> {
    let mut out = vec![vec![0u8; nvars]];
    let mut prev = vec![vec![0u8; nvars]];
    for _ in 0..order {
        let mut next: Vec<Vec<u8>> = Vec::new();
        for m in &prev {
            // extend only at or after the last non-zero variable: each monomial once
            let last = m.iter().rposition(|&e| e > 0).unwrap_or(0);
            for v in last..nvars {
                let mut e = m.clone();
                e[v] += 1;
                next.push(e);
            }
        }
        out.extend(next.iter().cloned());
        prev = next;
    }
    out
}

impl JetSpace {
    /// The tables for `nvars` variables to order `order`.
    pub fn new(nvars: usize, order: usize) -> Self {
        let mons = monomials(nvars, order);
        let deg = |m: &[u8]| m.iter().map(|&e| e as usize).sum::<usize>();
        let index: std::collections::HashMap<Vec<u8>, usize> = mons
            .iter()
            .cloned()
            .enumerate()
            .map(|(i, m)| (m, i))
            .collect();
        let deg_end: Vec<usize> = (0..=order)
            .map(|r| mons.iter().filter(|m| deg(m) <= r).count())
            .collect();
        let mut mul = Vec::new();
        for (i, a) in mons.iter().enumerate() {
            for (j, b) in mons.iter().enumerate() {
                if deg(a) + deg(b) <= order {
                    let c: Vec<u8> = a.iter().zip(b).map(|(x, y)| x + y).collect();
                    mul.push((i as u32, j as u32, index[&c] as u32));
                }
            }
        }
        mul.sort_by_key(|&(_, _, k)| (deg(&mons[k as usize]), k));
        let mul_end = (0..=order)
            .map(|r| mul.iter().filter(|t| deg(&mons[t.2 as usize]) <= r).count())
            .collect();
        let mut deriv = Vec::with_capacity(nvars);
        let mut deriv_end = Vec::with_capacity(nvars);
        for b in 0..nvars {
            let mut list = Vec::new();
            for (i, m) in mons.iter().enumerate() {
                if m[b] > 0 {
                    let mut e = m.clone();
                    e[b] -= 1;
                    list.push((i as u32, index[&e] as u32, m[b] as f64));
                }
            }
            list.sort_by_key(|&(_, k, _)| (deg(&mons[k as usize]), k));
            deriv_end.push(
                (0..=order)
                    .map(|r| {
                        list.iter()
                            .filter(|t| deg(&mons[t.1 as usize]) <= r)
                            .count()
                    })
                    .collect(),
            );
            deriv.push(list);
        }
        let masks = mons
            .iter()
            .map(|m| {
                (0..nvars)
                    .filter(|&v| m[v] > 0)
                    .fold(0u64, |a, v| a | (1 << v))
            })
            .collect();
        let mut quad = Vec::new();
        if order >= 2 {
            for b in 0..nvars {
                for c in 0..nvars {
                    let mut e = vec![0u8; nvars];
                    e[b] += 1;
                    e[c] += 1;
                    quad.push((index[&e] as u32, if b == c { 2.0 } else { 1.0 }));
                }
            }
        }
        JetSpace {
            nvars,
            order,
            masks,
            quad,
            ncoef: mons.len(),
            deg_end,
            mul,
            mul_end,
            deriv,
            deriv_end,
        }
    }

    /// Number of coefficients of a jet truncated to order `r`.
    pub fn len(&self, r: usize) -> usize {
        self.deg_end[r.min(self.order)]
    }

    /// Index of the linear monomial `x_b`.
    pub fn linear(&self, b: usize) -> usize {
        1 + b
    }

    /// Index of the monomial `x_b x_c`, `b <= c` (order >= 2).
    pub fn quadratic(&self, b: usize, c: usize) -> usize {
        let (b, c) = (b.min(c), b.max(c));
        // degree-2 monomials are listed by first variable, then second
        let before: usize = (0..b).map(|v| self.nvars - v).sum();
        1 + self.nvars + before + (c - b)
    }

    /// The product table of a jet depending on the variables `ma` by one depending on `mb`
    /// (bit masks): the full table without the terms that vanish.
    pub fn table(&self, ma: u64, mb: u64) -> MulTable {
        let sub = |i: u32, m: u64| self.masks[i as usize] & !m == 0;
        let t: Vec<(u32, u32, u32)> = self
            .mul
            .iter()
            .copied()
            .filter(|&(i, j, _)| sub(i, ma) && sub(j, mb))
            .collect();
        let end = (0..=self.order)
            .map(|r| {
                t.iter()
                    .filter(|x| (x.2 as usize) < self.deg_end[r])
                    .count()
            })
            .collect();
        MulTable { t, end }
    }

    /// `out = a * b` to order `r` with a restricted table.
    pub fn mul_t(&self, t: &MulTable, a: &[f64], b: &[f64], out: &mut [f64], r: usize) {
        out[..self.len(r)].fill(0.0);
        for &(i, j, m) in &t.t[..t.end[r.min(self.order)]] {
            out[m as usize] += a[i as usize] * b[j as usize];
        }
    }

    /// `out = a * b` to order `r`.
    pub fn mul(&self, a: &[f64], b: &[f64], out: &mut [f64], r: usize) {
        out[..self.len(r)].fill(0.0);
        self.mul_acc(a, b, 1.0, out, r);
    }

    /// `out += k a * b` to order `r`.
    pub fn mul_acc(&self, a: &[f64], b: &[f64], k: f64, out: &mut [f64], r: usize) {
        for &(i, j, m) in &self.mul[..self.mul_end[r.min(self.order)]] {
            out[m as usize] += k * a[i as usize] * b[j as usize];
        }
    }

    /// `out += k (d a / d x_b) x` to order 1, for `a` exact to order 2 (the common case of the
    /// brackets one level below the top; no table lookups).
    pub fn deriv_mul_acc1(&self, a: &[f64], b: usize, x: &[f64], k: f64, out: &mut [f64]) {
        let nv = self.nvars;
        let d0 = k * a[1 + b];
        out[0] += d0 * x[0];
        let row = &self.quad[b * nv..(b + 1) * nv];
        let kx0 = k * x[0];
        for c in 0..nv {
            let (idx, f) = row[c];
            out[1 + c] += d0 * x[1 + c] + f * kx0 * a[idx as usize];
        }
    }

    /// `out = d a / d x_b` to order `r`.
    pub fn deriv(&self, a: &[f64], b: usize, out: &mut [f64], r: usize) {
        out[..self.len(r)].fill(0.0);
        for &(src, dst, f) in &self.deriv[b][..self.deriv_end[b][r.min(self.order)]] {
            out[dst as usize] += f * a[src as usize];
        }
    }

    /// `out = g(a)` to order `r`, given the Taylor coefficients `t[k] = g^(k)(a0) / k!` of `g`
    /// at the value `a0 = a[0]` (`t.len() > r`); `square` is the table of `a * a`, `work` holds
    /// two scratch jets.
    pub fn compose(
        &self,
        square: &MulTable,
        a: &[f64],
        t: &[f64],
        out: &mut [f64],
        work: &mut [f64],
        r: usize,
    ) {
        let len = self.len(r);
        let (pow, tmp) = work.split_at_mut(self.ncoef);
        // pow = delta^k, delta = a - a0
        pow[..len].copy_from_slice(&a[..len]);
        pow[0] = 0.0;
        out[..len].fill(0.0);
        out[0] = t[0];
        for k in 1..=r {
            for i in 0..len {
                out[i] += t[k] * pow[i];
            }
            if k < r {
                self.mul_t(square, pow, a, tmp, r);
                // tmp = pow * a = pow * delta + a0 pow
                for i in 0..len {
                    pow[i] = tmp[i] - a[0] * pow[i];
                }
            }
        }
    }
}

/// A product table restricted to the monomials two jets can have (see [`JetSpace::table`]).
#[derive(Clone, Debug, Default)]
pub struct MulTable {
    t: Vec<(u32, u32, u32)>,
    end: Vec<usize>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_indices() {
        let j = JetSpace::new(3, 2);
        assert_eq!(j.ncoef, 10);
        assert_eq!(j.len(1), 4);
        assert_eq!(j.quadratic(0, 0), 4);
        assert_eq!(j.quadratic(2, 2), 9);
        assert_eq!(JetSpace::new(5, 3).ncoef, 56);
    }

    #[test]
    fn product_and_series_match_the_exact_polynomial() {
        // a = 1 + x + 2y, b = 3 - y: a b = 3 + 3x + 5y - xy - 2y^2
        let j = JetSpace::new(2, 2);
        let mut a = vec![0.0; 6];
        let mut b = vec![0.0; 6];
        a[0] = 1.0;
        a[j.linear(0)] = 1.0;
        a[j.linear(1)] = 2.0;
        b[0] = 3.0;
        b[j.linear(1)] = -1.0;
        let mut c = vec![0.0; 6];
        j.mul(&a, &b, &mut c, 2);
        assert_eq!(c[0], 3.0);
        assert_eq!(c[j.linear(0)], 3.0);
        assert_eq!(c[j.linear(1)], 5.0);
        assert_eq!(c[j.quadratic(0, 1)], -1.0);
        assert_eq!(c[j.quadratic(1, 1)], -2.0);
        assert_eq!(c[j.quadratic(0, 0)], 0.0);
        // 1 / a about a0 = 1: 1 - d + d^2, d = x + 2y
        let mut r = vec![0.0; 6];
        let mut w = vec![0.0; 12];
        j.compose(&j.table(3, 3), &a, &[1.0, -1.0, 1.0], &mut r, &mut w, 2);
        assert_eq!(r[j.quadratic(0, 1)], 4.0);
        assert_eq!(r[j.quadratic(1, 1)], 4.0);
        // d/dy (a b) = 5 - x - 4y
        let mut d = vec![0.0; 6];
        j.deriv(&c, 1, &mut d, 1);
        assert_eq!(&d[..3], &[5.0, -1.0, -4.0]);
    }
}
