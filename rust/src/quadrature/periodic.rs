//! Trigonometric interpolation of a vector-valued periodic function of time.
//!
//! The function is sampled at `m` equispaced times `t_k = k T / m` (`m` a power of two, so the
//! samples of `m / 2` are reused by `m`); the interpolant is
//!
//! ```text
//! p(t) = a_0 + sum_{k=1}^{m/2} (a_k cos k w t + b_k sin k w t),   w = 2 pi / T,
//! ```
//!
//! with `a_k = 2 Re c_k / m`, `b_k = -2 Im c_k / m` from the discrete Fourier transform
//! `c_k = sum_j v_j e^{-2 pi i j k / m}` (the Nyquist term halved, `b_{m/2} = 0`). For a function
//! analytic in a strip about the real axis the coefficients decay geometrically and the
//! interpolation error is bounded by twice the aliased tail (Trefethen & Weideman, *SIAM Rev.*
//! 56, 2014, Thm. 3.1).
//!
//! **Error estimate** (relative to a scale the caller gives per group of components): the mass
//! of the coefficients of the top quarter of the band, `k >= 3m/8` — an upper bound of the
//! unresolved tail when the decay is geometric at a rate the band resolves. The consumer doubles
//! `m` until it is below its tolerance.

use super::fourier::dft;
use crate::scalar::Cx;
use std::f64::consts::PI;

/// A trigonometric interpolant of a `width`-vector periodic function.
#[derive(Clone, Debug)]
pub struct Periodic {
    /// Period.
    pub period: f64,
    /// Samples per period.
    pub m: usize,
    /// Components.
    pub width: usize,
    /// `a_k` then `b_k`, `width` each, for `k = 0..=m/2` (k-major: contiguous per `k`).
    coef: Vec<f64>,
}

impl Periodic {
    /// Fits the interpolant from `samples` (`m` rows of `width`, at `t_k = k T / m`).
    pub fn fit(period: f64, width: usize, samples: &[f64]) -> Self {
        let m = samples.len() / width;
        let half = m / 2;
        let mut coef = vec![0.0; (half + 1) * 2 * width];
        let mut line = vec![Cx::real(0.0); m];
        for c in 0..width {
            for (j, z) in line.iter_mut().enumerate() {
                *z = Cx::real(samples[j * width + c]);
            }
            let f = dft(&line);
            for k in 0..=half {
                let w = if k == 0 || k == half { 1.0 } else { 2.0 } / m as f64;
                coef[k * 2 * width + c] = w * f[k].re;
                coef[k * 2 * width + width + c] = if k == half { 0.0 } else { -w * f[k].im };
            }
        }
        Periodic {
            period,
            m,
            width,
            coef,
        }
    }

    /// The estimate of components `range`, relative to `scale`: the coefficient mass of the top
    /// quarter of the band (module docs), the largest over the components.
    pub fn estimate(&self, range: std::ops::Range<usize>, scale: f64) -> f64 {
        let (half, w) = (self.m / 2, self.width);
        let mut worst = 0.0f64;
        for c in range {
            let tail: f64 = (3 * self.m / 8..=half)
                .map(|k| self.coef[k * 2 * w + c].abs() + self.coef[k * 2 * w + w + c].abs())
                .sum();
            worst = worst.max(tail);
        }
        if scale > 0.0 {
            worst / scale
        } else {
            worst
        }
    }

    /// The interpolant at time `t` into `out` (`width`).
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        let w = self.width;
        let theta = 2.0 * PI * (t / self.period).rem_euclid(1.0);
        let (s1, c1) = theta.sin_cos();
        out[..w].copy_from_slice(&self.coef[..w]);
        // cos k theta, sin k theta by the angle-addition recurrence, re-anchored every 16 steps
        let (mut ck, mut sk) = (1.0f64, 0.0f64);
        for k in 1..=self.m / 2 {
            if k % 16 == 0 {
                let (s, c) = (k as f64 * theta).sin_cos();
                (ck, sk) = (c, s);
            } else {
                (ck, sk) = (ck * c1 - sk * s1, sk * c1 + ck * s1);
            }
            let a = &self.coef[k * 2 * w..k * 2 * w + w];
            let b = &self.coef[k * 2 * w + w..(k + 1) * 2 * w];
            for ((o, x), y) in out[..w].iter_mut().zip(a).zip(b) {
                *o += x * ck + y * sk;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_analytic_periodic_function_is_interpolated_and_its_estimate_bounds_the_error() {
        // f(t) = 1 / (1.5 - cos t), coefficients ~ (1.5 - sqrt(1.25))^k = 0.382^k
        let f = |t: f64| [1.0 / (1.5 - t.cos()), (2.0 * t).sin() / (1.5 - t.cos())];
        let period = 2.0 * PI;
        let mut errs = vec![];
        for m in [16usize, 32, 64] {
            let samples: Vec<f64> = (0..m)
                .flat_map(|k| f(period * k as f64 / m as f64))
                .collect();
            let p = Periodic::fit(period, 2, &samples);
            let mut e = 0.0f64;
            for i in 0..97 {
                let t = -3.0 + 0.37 * i as f64;
                let mut v = [0.0; 2];
                p.eval(t, &mut v);
                let want = f(t);
                e = e.max((v[0] - want[0]).abs()).max((v[1] - want[1]).abs());
            }
            let est = p.estimate(0..2, 2.0);
            assert!(
                est >= e / 2.0 / 10.0,
                "m {m}: estimate {est:.1e} vs error {e:.1e}"
            );
            errs.push(e);
        }
        // geometric: 0.382^16 = 2.6e-7 per doubling once resolved
        assert!(
            errs[1] < 1e-2 * errs[0] && errs[2] < 1e-5 * errs[1] && errs[2] < 1e-12,
            "{errs:?}"
        );
        // exact at the samples
        let m = 32;
        let samples: Vec<f64> = (0..m)
            .flat_map(|k| f(period * k as f64 / m as f64))
            .collect();
        let p = Periodic::fit(period, 2, &samples);
        let mut v = [0.0; 2];
        p.eval(period * 5.0 / 32.0, &mut v);
        assert!((v[0] - samples[10]).abs() < 1e-14);
    }
}
