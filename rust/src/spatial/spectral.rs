//! The double Fourier sphere: spectral calculus on a closed surface `X(u, v)` given as a map of
//! the sphere's angles (`u` the azimuth on `[0, 2 pi)`, `v` the polar angle on `[0, pi]`).
//!
//! A smooth function on the sphere, written in `(u, v)`, continues to `v in [-pi, 0)` by
//! `f(u, -v) = f(u + pi, v)`: the continuation is smooth and `2 pi`-periodic in both angles
//! [Merilees 1973; Townsend, Wilber & Wright 2016, § 2]. On the grid `u_i = i pi / N`
//! (`i < 2N`), `v_j = j pi / N` (`j < 2N`, the rows `j > N` being the continuation) both
//! directions are periodic, so the derivatives of `X` are Fourier derivatives (Trefethen's
//! differentiation matrices) and an integral over `[0, pi]` of the continued, odd-in-`v` area
//! element is exact for every trigonometric polynomial of degree below `N`:
//!
//! `int_0^pi h(v) dv = sum_{0 < j < N} W_j h(v_j)`, `W_j = (4 / N) sum_{k odd, k < N} sin(k v_j) / k`,
//!
//! for `h(v) = -h(-v)` continued as above (the area element `X_v x X_u` changes sign under the
//! continuation and vanishes at the poles, so the pole rows carry no weight).

use std::f64::consts::PI;

/// Trefethen's first-derivative matrix on `n` (even) equispaced points of a period `2 pi`,
/// row-major: `D[j][k] = (-1)^(j - k) cot((j - k) h / 2) / 2`, zero diagonal
/// [Trefethen, *Spectral Methods in MATLAB*, (3.10)].
pub fn diff1(n: usize) -> Vec<f64> {
    let h = 2.0 * PI / n as f64;
    let mut d = vec![0.0; n * n];
    for j in 0..n {
        for k in 0..n {
            if j != k {
                let m = j as f64 - k as f64;
                let sign = if (j + k) % 2 == 0 { 1.0 } else { -1.0 };
                d[j * n + k] = 0.5 * sign / (0.5 * m * h).tan();
            }
        }
    }
    d
}

/// The second-derivative matrix: `D2[j][k] = -(-1)^(j - k) / (2 sin^2((j - k) h / 2))`,
/// diagonal `-pi^2 / (3 h^2) - 1/6` [Trefethen, (3.12)].
pub fn diff2(n: usize) -> Vec<f64> {
    let h = 2.0 * PI / n as f64;
    let mut d = vec![0.0; n * n];
    for j in 0..n {
        for k in 0..n {
            d[j * n + k] = if j == k {
                -PI * PI / (3.0 * h * h) - 1.0 / 6.0
            } else {
                let sign = if (j + k) % 2 == 0 { 1.0 } else { -1.0 };
                let s = (0.5 * (j as f64 - k as f64) * h).sin();
                -0.5 * sign / (s * s)
            };
        }
    }
    d
}

/// The weights `W_j` of the polar integral (module docs), `j = 0..=N` (zero at the poles);
/// `N` even.
pub fn polar_weights(n: usize) -> Vec<f64> {
    (0..=n)
        .map(|j| {
            let v = j as f64 * PI / n as f64;
            let sum: f64 = (1..n)
                .step_by(2)
                .map(|k| (k as f64 * v).sin() / k as f64)
                .sum();
            if j == 0 || j == n {
                0.0
            } else {
                4.0 / n as f64 * sum
            }
        })
        .collect()
}

/// The periodic band-limited interpolant's kernel on `n` (even) points and its derivative at
/// `x`: `S(x) = sin(n x / 2) / (n tan(x / 2))` [Trefethen, (3.8)]; `n` even.
pub fn sinc(n: usize, x: f64) -> (f64, f64) {
    let nf = n as f64;
    let half = 0.5 * x;
    let s = half.sin();
    if s.abs() < 1e-12 {
        // a node (S is 2 pi-periodic for even n): the kernel's value and its flat top
        return (1.0, 0.0);
    }
    let (sn, cn) = (nf * half).sin_cos();
    let c = half.cos();
    let value = sn * c / (nf * s);
    let slope = 0.5 * cn * c / s - 0.5 * sn / (nf * s * s);
    (value, slope)
}

/// The continued grid `D[i][j]` (`2N x 2N`, row-major in `i`) of the samples `x[i][j]`
/// (`2N x (N + 1)`, `j = 0..=N`): rows `j > N` are `x[(i + N) mod 2N][2N - j]`.
pub fn continued(x: &[[f64; 3]], n: usize) -> Vec<[f64; 3]> {
    let (nu, nv) = (2 * n, n + 1);
    let mut d = vec![[0.0; 3]; nu * nu];
    for i in 0..nu {
        for j in 0..nu {
            d[i * nu + j] = if j <= n {
                x[i * nv + j]
            } else {
                x[((i + n) % nu) * nv + (nu - j)]
            };
        }
    }
    d
}

/// `sum_k m[a][k] g(k)` for every `a`, along one direction of the continued grid: `along_u`
/// applies `m` (`2N x 2N`) to the first index, else to the second.
pub fn apply(m: &[f64], d: &[[f64; 3]], nu: usize, along_u: bool) -> Vec<[f64; 3]> {
    let mut out = vec![[0.0; 3]; nu * nu];
    for i in 0..nu {
        for j in 0..nu {
            let mut acc = [0.0; 3];
            for k in 0..nu {
                let (w, p) = if along_u {
                    (m[i * nu + k], d[k * nu + j])
                } else {
                    (m[j * nu + k], d[i * nu + k])
                };
                if w != 0.0 {
                    for c in 0..3 {
                        acc[c] += w * p[c];
                    }
                }
            }
            out[i * nu + j] = acc;
        }
    }
    out
}

/// The interpolant of the continued grid `d` (`2N x 2N`) and its `u`, `v` derivatives at
/// `(u, v)`.
pub fn interpolate(d: &[[f64; 3]], nu: usize, u: f64, v: f64) -> [[f64; 3]; 3] {
    let h = 2.0 * PI / nu as f64;
    let su: Vec<(f64, f64)> = (0..nu).map(|i| sinc(nu, u - i as f64 * h)).collect();
    let sv: Vec<(f64, f64)> = (0..nu).map(|j| sinc(nu, v - j as f64 * h)).collect();
    let mut out = [[0.0; 3]; 3];
    for i in 0..nu {
        let mut row = [[0.0; 3]; 2];
        for j in 0..nu {
            let p = d[i * nu + j];
            for c in 0..3 {
                row[0][c] += sv[j].0 * p[c];
                row[1][c] += sv[j].1 * p[c];
            }
        }
        for c in 0..3 {
            out[0][c] += su[i].0 * row[0][c];
            out[1][c] += su[i].1 * row[0][c];
            out[2][c] += su[i].0 * row[1][c];
        }
    }
    out
}

/// One direction of the 2-D DFT of `nu x nu` complex triples (`[re, im]` per component):
/// `out[a][k] = sum_j x[a][j] e^{-i k t_j}` along the second index (`along_u = false`) or
/// the same along the first.
fn dft(x: &[[[f64; 2]; 3]], nu: usize, along_u: bool) -> Vec<[[f64; 2]; 3]> {
    let (sn, cs): (Vec<f64>, Vec<f64>) = (0..nu)
        .map(|t| (2.0 * PI * t as f64 / nu as f64).sin_cos())
        .unzip();
    let mut out = vec![[[0.0; 2]; 3]; nu * nu];
    for a in 0..nu {
        for k in 0..nu {
            let mut acc = [[0.0; 2]; 3];
            for j in 0..nu {
                let t = (k * j) % nu;
                let z = if along_u {
                    x[j * nu + a]
                } else {
                    x[a * nu + j]
                };
                for c in 0..3 {
                    acc[c][0] += z[c][0] * cs[t] + z[c][1] * sn[t];
                    acc[c][1] += z[c][1] * cs[t] - z[c][0] * sn[t];
                }
            }
            out[if along_u { k * nu + a } else { a * nu + k }] = acc;
        }
    }
    out
}

/// The largest 2-D Fourier coefficient of the continued grid `d` (`nu x nu`, `nu = 2N`) with a
/// wavenumber of at least `N / 2` in either angle, over the largest coefficient: how well the
/// grid resolves the map (algebraic for a map that is not smooth on the sphere, below rounding
/// for a trigonometric polynomial of low degree).
pub fn tail(d: &[[f64; 3]], nu: usize) -> f64 {
    let complex: Vec<[[f64; 2]; 3]> = d.iter().map(|p| p.map(|c| [c, 0.0])).collect();
    let f = dft(&dft(&complex, nu, false), nu, true);
    let n = nu / 2;
    let wave = |k: usize| if k < n { k } else { nu - k };
    let (mut big, mut top) = (0.0_f64, 0.0_f64);
    for k1 in 0..nu {
        for k2 in 0..nu {
            let m = f[k1 * nu + k2]
                .iter()
                .map(|z| (z[0] * z[0] + z[1] * z[1]).sqrt())
                .fold(0.0, f64::max);
            big = big.max(m);
            if wave(k1).max(wave(k2)) >= n / 2 {
                top = top.max(m);
            }
        }
    }
    top / big.max(f64::MIN_POSITIVE)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_and_weights_are_spectral() {
        let n = 8;
        let nu = 2 * n;
        let h = 2.0 * PI / nu as f64;
        let f = |x: f64| (2.0 * x).sin() + (3.0 * x).cos();
        let (d1, d2) = (diff1(nu), diff2(nu));
        for j in 0..nu {
            let x = j as f64 * h;
            let a: f64 = (0..nu).map(|k| d1[j * nu + k] * f(k as f64 * h)).sum();
            let b: f64 = (0..nu).map(|k| d2[j * nu + k] * f(k as f64 * h)).sum();
            assert!((a - (2.0 * (2.0 * x).cos() - 3.0 * (3.0 * x).sin())).abs() < 1e-12);
            assert!((b - (-4.0 * (2.0 * x).sin() - 9.0 * (3.0 * x).cos())).abs() < 1e-11);
            let (s, ds) = sinc(nu, 0.3 - x);
            assert!(s.is_finite() && ds.is_finite());
        }
        // int_0^pi sin v dv = 2 and int_0^pi sin 3v dv = 2/3, both odd continuations
        let w = polar_weights(n);
        let q = |k: f64| -> f64 {
            (0..=n)
                .map(|j| w[j] * (k * j as f64 * PI / n as f64).sin())
                .sum()
        };
        assert!((q(1.0) - 2.0).abs() < 1e-14);
        assert!((q(3.0) - 2.0 / 3.0).abs() < 1e-14);
        // the unit sphere's map is of degree 1: no tail; a mode of degree N/2 is all tail
        let grid = |f: &dyn Fn(f64, f64) -> [f64; 3]| -> Vec<[f64; 3]> {
            (0..nu * nu)
                .map(|k| f((k / nu) as f64 * h, (k % nu) as f64 * h))
                .collect()
        };
        let ball = grid(&|u, v| [v.sin() * u.cos(), v.sin() * u.sin(), v.cos()]);
        assert!(tail(&ball, nu) < 1e-14);
        let high = grid(&|u, v| [(4.0 * v).cos() + u.cos(), 0.0, 0.0]);
        assert!((tail(&high, nu) - 1.0).abs() < 1e-12);
    }
}
