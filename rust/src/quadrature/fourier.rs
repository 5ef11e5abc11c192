//! Discrete Fourier transforms of periodic boundary samples, and the spectral derivative and
//! antiderivative at the nodes `sigma_j = 2 pi j / N`.
//!
//! `c_k = sum_j v_j e^{-2 pi i j k / N}` (NumPy's `fft` convention). Powers of two use the
//! iterative radix-2 algorithm; other `N` (fixed node counts such as 10 or 50) the direct sum on a
//! table of roots of unity, `O(N^2)`: they are small.

use crate::scalar::Cx;
use std::f64::consts::PI;

/// The forward transform `c_k = sum_j v_j e^{-2 pi i j k / N}`.
pub fn dft(v: &[Cx<f64>]) -> Vec<Cx<f64>> {
    transform(v, -1.0)
}

/// The inverse transform `v_j = (1/N) sum_k c_k e^{2 pi i j k / N}`.
pub fn idft(c: &[Cx<f64>]) -> Vec<Cx<f64>> {
    let n = c.len() as f64;
    transform(c, 1.0)
        .into_iter()
        .map(|z| z.scale(1.0 / n))
        .collect()
}

fn transform(v: &[Cx<f64>], sign: f64) -> Vec<Cx<f64>> {
    let n = v.len();
    if n <= 1 {
        return v.to_vec();
    }
    let roots: Vec<Cx<f64>> = (0..n)
        .map(|k| Cx::cis(sign * 2.0 * PI * k as f64 / n as f64))
        .collect();
    if !n.is_power_of_two() {
        return (0..n)
            .map(|k| {
                let mut acc = Cx::real(0.0);
                for (j, x) in v.iter().enumerate() {
                    acc += *x * roots[(j * k) % n];
                }
                acc
            })
            .collect();
    }
    // bit-reversed copy, then butterflies
    let bits = n.trailing_zeros();
    let mut a: Vec<Cx<f64>> = (0..n)
        .map(|j| v[j.reverse_bits() >> (usize::BITS - bits)])
        .collect();
    let mut len = 2;
    while len <= n {
        let step = n / len;
        for start in (0..n).step_by(len) {
            for k in 0..len / 2 {
                let w = roots[k * step];
                let (x, y) = (a[start + k], a[start + k + len / 2] * w);
                a[start + k] = x + y;
                a[start + k + len / 2] = x - y;
            }
        }
        len *= 2;
    }
    a
}

/// `\oint v dsigma` of periodic samples at `sigma_j = 2 pi j / N` (the trapezoid rule, exact
/// for trigonometric polynomials of degree below `N`).
pub fn integral(v: &[f64]) -> f64 {
    2.0 * PI / v.len().max(1) as f64 * v.iter().sum::<f64>()
}

/// The signed wavenumber of coefficient `k` (NumPy's `fftfreq(n, 1/n)`).
pub fn wavenumber(k: usize, n: usize) -> f64 {
    if k < n.div_ceil(2) {
        k as f64
    } else {
        k as f64 - n as f64
    }
}

/// The trigonometric interpolant of the periodic samples `v` (`N` nodes) at `m >= N`
/// equispaced nodes (zero padding; the Nyquist mode of even `N` split evenly, so real data stay
/// real): exact for trigonometric polynomials of degree below `N / 2`.
pub fn upsample(v: &[Cx<f64>], m: usize) -> Vec<Cx<f64>> {
    let n = v.len();
    if m <= n || n == 0 {
        return v.to_vec();
    }
    let c = dft(v);
    let mut out = vec![Cx::zero(); m];
    let half = n / 2;
    for (k, ck) in c.iter().enumerate() {
        if n % 2 == 0 && k == half {
            out[half] += ck.scale(0.5);
            out[m - half] += ck.scale(0.5);
        } else if k < n.div_ceil(2) {
            out[k] = *ck;
        } else {
            out[m - (n - k)] = *ck;
        }
    }
    idft(&out)
        .into_iter()
        .map(|z| z.scale(m as f64 / n as f64))
        .collect()
}

/// `dv/dsigma` of real periodic samples (the Nyquist mode of even `N` dropped).
pub fn derivative(v: &[f64]) -> Vec<f64> {
    let n = v.len();
    let c = dft(&v.iter().map(|&x| Cx::real(x)).collect::<Vec<_>>());
    let d: Vec<Cx<f64>> = c
        .iter()
        .enumerate()
        .map(|(k, &ck)| {
            if n % 2 == 0 && k == n / 2 {
                Cx::real(0.0)
            } else {
                ck.mul_i().scale(wavenumber(k, n))
            }
        })
        .collect();
    idft(&d).into_iter().map(|z| z.re).collect()
}

/// `int_0^sigma v` at the nodes of real periodic samples (exact for trigonometric polynomials;
/// the mean grows linearly, the Nyquist mode of even `N` integrates to zero at the nodes).
pub fn cumulative(v: &[f64]) -> Vec<f64> {
    let n = v.len();
    let c: Vec<Cx<f64>> = dft(&v.iter().map(|&x| Cx::real(x)).collect::<Vec<_>>())
        .into_iter()
        .map(|z| z.scale(1.0 / n as f64))
        .collect();
    let mean = c[0].re;
    let ck: Vec<Cx<f64>> = c
        .iter()
        .enumerate()
        .map(|(k, &z)| {
            if k == 0 || (n % 2 == 0 && k == n / 2) {
                Cx::real(0.0)
            } else {
                // c / (i k)
                z.quot(Cx::new(0.0, wavenumber(k, n)))
            }
        })
        .collect();
    let total = ck.iter().fold(Cx::real(0.0), |a, &b| a + b);
    let series = idft(&ck);
    (0..n)
        .map(|j| {
            let sigma = 2.0 * PI * j as f64 / n as f64;
            mean * sigma + series[j].re * n as f64 - total.re
        })
        .collect()
}

/// The largest coefficient `|c_k| / N` with `|k| >= N / 4` against `max |v|`: how well `N`
/// nodes resolve the samples (zero for a trigonometric polynomial of degree below `N / 4`).
pub fn upper_tail(v: &[Cx<f64>]) -> f64 {
    let n = v.len();
    let size = v.iter().fold(0.0f64, |a, z| a.max(z.abs())).max(1e-300);
    let c = dft(v);
    let worst = c
        .iter()
        .enumerate()
        .filter(|(k, _)| wavenumber(*k, n).abs() >= (n / 4) as f64)
        .fold(0.0f64, |a, (_, z)| a.max(z.abs() / n as f64));
    worst / size
}

#[cfg(test)]
mod tests {
    use super::*;

    fn samples(n: usize, f: impl Fn(f64) -> f64) -> Vec<f64> {
        (0..n).map(|j| f(2.0 * PI * j as f64 / n as f64)).collect()
    }

    #[test]
    fn fast_and_direct_transforms_agree_and_invert() {
        for n in [8usize, 10, 16, 50, 64] {
            let v: Vec<Cx<f64>> = (0..n)
                .map(|j| Cx::new((j as f64 * 0.7).sin(), (j as f64 * 1.3).cos()))
                .collect();
            let c = dft(&v);
            // the direct sum at one wavenumber
            let k = 3 % n;
            let mut want = Cx::real(0.0);
            for (j, x) in v.iter().enumerate() {
                want += *x * Cx::cis(-2.0 * PI * (j * k) as f64 / n as f64);
            }
            assert!((c[k] - want).abs() < 1e-12, "n={n}");
            let back = idft(&c);
            for (a, b) in back.iter().zip(&v) {
                assert!((*a - *b).abs() < 1e-13, "n={n}");
            }
        }
    }

    #[test]
    fn upsampling_is_exact_for_a_trigonometric_polynomial() {
        let f = |t: f64| Cx::new((3.0 * t).cos() + 0.5 * (2.0 * t).sin(), t.sin());
        let v: Vec<Cx<f64>> = (0..16).map(|j| f(2.0 * PI * j as f64 / 16.0)).collect();
        let up = upsample(&v, 64);
        for (j, u) in up.iter().enumerate() {
            assert!((*u - f(2.0 * PI * j as f64 / 64.0)).abs() < 1e-14);
        }
    }

    #[test]
    fn derivative_and_antiderivative_of_a_trigonometric_polynomial() {
        for n in [10usize, 32] {
            let f = |t: f64| 0.3 + (2.0 * t).sin() - 0.5 * (3.0 * t).cos();
            let df = samples(n, |t| 2.0 * (2.0 * t).cos() + 1.5 * (3.0 * t).sin());
            // int_0^t f = 0.3 t + (1 - cos 2t)/2 - sin(3t)/6
            let intf = samples(n, |t| {
                0.3 * t + 0.5 * (1.0 - (2.0 * t).cos()) - (3.0 * t).sin() / 6.0
            });
            let v = samples(n, f);
            for (a, b) in derivative(&v).iter().zip(&df) {
                assert!((a - b).abs() < 1e-13, "n={n}");
            }
            for (a, b) in cumulative(&v).iter().zip(&intf) {
                assert!((a - b).abs() < 1e-13, "n={n}");
            }
        }
    }

    #[test]
    fn the_tail_sees_unresolved_modes_only() {
        let low: Vec<Cx<f64>> = samples(32, |t| (3.0 * t).cos())
            .into_iter()
            .map(Cx::real)
            .collect();
        assert!(upper_tail(&low) < 1e-15);
        let high: Vec<Cx<f64>> = samples(32, |t| (3.0 * t).cos() + 1e-3 * (9.0 * t).cos())
            .into_iter()
            .map(Cx::real)
            .collect();
        let t = upper_tail(&high);
        assert!((t - 0.5e-3 / (1.0 + 1e-3)).abs() < 1e-6, "{t}");
    }
}
