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
//! unresolved tail when the decay is geometric at a rate the band resolves; where the
//! coefficients' monotone envelope decays at a measured rate `rho <= 1/2` over both the second
//! and the third eighths of the band, the smaller tail that rate predicts beyond the band, with
//! a safety factor 10 ([`rate_tail`]; the same model-with-measured-rate policy as the exterior
//! solves' estimates). The consumer doubles `m` until it is below its tolerance.

use super::fourier::dft;
use crate::error::Result;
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

    /// The estimate of components `range`, relative to `scale`, the largest over the
    /// components: per component the smaller of the top quarter's coefficient mass and, where
    /// the coefficients decay at a measured rate `rho <= 1/2`, the tail that rate predicts
    /// (module docs).
    pub fn estimate(&self, range: std::ops::Range<usize>, scale: f64) -> f64 {
        let (half, w) = (self.m / 2, self.width);
        let mut worst = 0.0f64;
        let mut size = vec![0.0; half + 1];
        for c in range {
            for (k, e) in size.iter_mut().enumerate() {
                *e = self.coef[k * 2 * w + c].abs() + self.coef[k * 2 * w + w + c].abs();
            }
            let quarter: f64 = size[3 * self.m / 8..].iter().sum();
            worst = worst.max(quarter.min(rate_tail(&size, self.m)));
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

/// Samples a periodic function at `m = m0, 2 m0, …` points per period until `accept` takes the
/// interpolant. `sample(times)` returns the function at `times` (rows of `width`); each
/// doubling samples only the odd multiples of `T / m` (the even ones are the previous samples).
/// `accept(model, samples)` returns the estimate to accept with, or `None`; past `max_m`
/// samples the fit returns `None`.
pub fn adaptive<S, A>(
    period: f64,
    width: usize,
    m0: usize,
    max_m: usize,
    mut sample: S,
    accept: A,
) -> Result<Option<(Periodic, f64)>>
where
    S: FnMut(&[f64]) -> Result<Vec<f64>>,
    A: Fn(&Periodic, &[f64]) -> Option<f64>,
{
    let mut m = m0;
    let mut samples: Vec<f64> = vec![];
    loop {
        let fresh: Vec<usize> = (0..m)
            .filter(|k| samples.is_empty() || k % 2 == 1)
            .collect();
        let times: Vec<f64> = fresh
            .iter()
            .map(|&k| period * k as f64 / m as f64)
            .collect();
        let rows = sample(&times)?;
        let mut all = vec![0.0; m * width];
        for (i, &k) in fresh.iter().enumerate() {
            all[k * width..(k + 1) * width].copy_from_slice(&rows[i * width..(i + 1) * width]);
        }
        if !samples.is_empty() {
            for k in 0..m / 2 {
                all[2 * k * width..(2 * k + 1) * width]
                    .copy_from_slice(&samples[k * width..(k + 1) * width]);
            }
        }
        samples = all;
        let model = Periodic::fit(period, width, &samples);
        if let Some(estimate) = accept(&model, &samples) {
            return Ok(Some((model, estimate)));
        }
        if m >= max_m {
            return Ok(None);
        }
        m *= 2;
    }
}

/// The first number of samples for a stroke of `harmonics` harmonics: a band of at least
/// four times its harmonics (a function nonlinear in the shape holds its multiples), at least
/// `floor`, a power of two, at most `max_m`; no estimate from samples can see content aliased
/// onto the band.
pub fn first_samples(harmonics: usize, floor: usize, max_m: usize) -> usize {
    (8 * harmonics).next_power_of_two().clamp(floor, max_m)
}

/// A bound of the Lebesgue constant of equispaced trigonometric interpolation at `m` points,
/// `1 + (2/pi) ln m` (Zygmund, *Trigonometric Series*, ch. X): errors `<= e` in the samples
/// give errors `<= lebesgue(m) e` between them.
pub fn lebesgue(m: usize) -> f64 {
    1.0 + 2.0 / PI * (m.max(1) as f64).ln()
}

/// The largest rate of decay trusted by [`rate_tail`].
pub const MAX_RATE: f64 = 0.5;

/// The interpolation error the coefficients' decay predicts: `size[k] = |a_k| + |b_k|` for
/// `k = 0..=m/2`; with the monotone envelope `E_k = max_{j >= k} size[j]` and the rate `rho`,
/// the slower of `(E_{m/4} / E_{m/8})` and `(E_{3m/8} / E_{m/4})` per `m/8` steps, the tail
/// beyond the band is `E_{3m/8} rho^(m/8 + 1) / (1 - rho)` and the error at most twice that
/// (aliasing); times 10 for safety. Infinite when `rho > MAX_RATE` or `m < 16` (no rate is
/// measured: the caller keeps the top quarter's mass).
pub fn rate_tail(size: &[f64], m: usize) -> f64 {
    if m < 16 || size.len() != m / 2 + 1 {
        return f64::INFINITY;
    }
    let env = |k: usize| size[k..].iter().fold(0.0f64, |a, v| a.max(*v));
    let (k1, k2, k3) = (m / 8, m / 4, 3 * m / 8);
    let (e1, e2, e3) = (env(k1), env(k2), env(k3));
    if e1 == 0.0 {
        return 0.0;
    }
    let step = 1.0 / (m / 8) as f64;
    let rho = (e2 / e1)
        .powf(step)
        .max((e3 / e2.max(f64::MIN_POSITIVE)).powf(step));
    if !(rho <= MAX_RATE) {
        return f64::INFINITY;
    }
    10.0 * 2.0 * e3 * rho.powi((m / 8 + 1) as i32) / (1.0 - rho)
}

/// The largest absolute value of components `range` over `samples` (rows of `width`).
pub fn largest(samples: &[f64], width: usize, range: std::ops::Range<usize>) -> f64 {
    samples
        .chunks_exact(width)
        .flat_map(|c| c[range.clone()].iter())
        .fold(0.0f64, |a, v| a.max(v.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;

    type Case = Box<dyn Fn(f64) -> f64>;

    /// The largest error of the `m`-sample interpolant of `f` at 211 off-sample times.
    fn error_of(f: &dyn Fn(f64) -> f64, m: usize) -> (Periodic, f64) {
        let period = 2.0 * PI;
        let samples: Vec<f64> = (0..m).map(|k| f(period * k as f64 / m as f64)).collect();
        let p = Periodic::fit(period, 1, &samples);
        let mut e = 0.0f64;
        for i in 0..211 {
            let t = 0.0123 + period * i as f64 / 211.0;
            let mut v = [0.0];
            p.eval(t, &mut v);
            e = e.max((v[0] - f(t)).abs());
        }
        (p, e)
    }

    #[test]
    fn the_estimate_bounds_the_error_for_fast_slow_gapped_and_aliased_spectra() {
        // 1 / (a - cos t): coefficients ~ r^k, r = a - sqrt(a^2 - 1)
        let poisson = |a: f64| move |t: f64| 1.0 / (a - t.cos());
        let cases: Vec<(&str, Case)> = vec![
            ("r 0.10", Box::new(poisson(5.05))),
            ("r 0.38", Box::new(poisson(1.5))),
            ("r 0.62", Box::new(poisson(1.1))),
            (
                "gapped, harmonics 3k",
                Box::new(|t: f64| 1.0 / (1.3 - (3.0 * t).cos())),
            ),
            (
                "aliased at 16",
                Box::new(|t: f64| (20.0 * t).cos() + 1.0 / (5.05 - t.cos())),
            ),
            ("entire", Box::new(|t: f64| (t.sin()).exp())),
        ];
        for (name, f) in &cases {
            for m in [16usize, 32, 64, 128] {
                // at 16 samples cos 20t is exactly cos 4t: no estimate from samples can tell,
                // so the callers start with a band wider than the input's harmonics
                if name.starts_with("aliased") && m == 16 {
                    continue;
                }
                let (p, e) = error_of(f.as_ref(), m);
                let est = p.estimate(0..1, 1.0);
                // an estimate that accepts (below 1e-2) bounds the error (to rounding)
                assert!(
                    est >= e || est > 1e-2 || e < 5e-14,
                    "{name}, m {m}: estimate {est:.2e} below the error {e:.2e}"
                );
            }
        }
        // the measured rate pays where the decay is fast: r = 0.1 is resolved to 1e-15 by
        // 32 samples, and the estimate says so (the top quarter's mass alone says 1e-12)
        let (p, e) = error_of(&poisson(5.05), 32);
        let est = p.estimate(0..1, 1.0);
        assert!(e < 1e-15 && est < 1e-13, "{e:.1e} {est:.1e}");
    }

    #[test]
    fn the_lebesgue_bound_holds_for_the_interpolant_as_fitted() {
        // the cardinal functions: the interpolant of each unit sample (identity samples),
        // their absolute sum maximised over a fine grid of times
        for m in [16usize, 32, 64, 128, 256] {
            let mut eye = vec![0.0; m * m];
            for k in 0..m {
                eye[k * m + k] = 1.0;
            }
            let p = Periodic::fit(2.0 * PI, m, &eye);
            let mut v = vec![0.0; m];
            let mut worst = 0.0f64;
            for i in 0..(8 * m) {
                p.eval(2.0 * PI * (i as f64 + 0.5) / (8 * m) as f64, &mut v);
                worst = worst.max(v.iter().map(|x| x.abs()).sum());
            }
            let bound = lebesgue(m);
            assert!(
                worst <= bound && worst >= 0.6 * bound,
                "m {m}: Lebesgue constant {worst:.3} against the bound {bound:.3}"
            );
        }
    }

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
