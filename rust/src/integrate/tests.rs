//! Convergence orders on a problem with a known solution, and the adaptive controller.

use super::*;

/// The harmonic oscillator `y'' = -y` with a time-dependent forcing-free phase: `y = (cos, -sin)`.
struct Oscillator;

impl System for Oscillator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<()> {
        dy[0] = y[1];
        dy[1] = -y[0];
        Ok(())
    }
}

/// `y' = -2 t y`, `y = exp(-t^2)`: non-autonomous, checks the nodes `c`.
struct Gaussian;

impl System for Gaussian {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<()> {
        dy[0] = -2.0 * t * y[0];
        Ok(())
    }
}

fn fixed(method: Method, h: f64) -> Options {
    Options {
        method,
        rtol: 1e-6,
        atol: 1e-6,
        max_steps: 1_000_000,
        step: Some(h),
        fixed_step: true,
        dense: false,
    }
}

/// Adaptive steps at rtol 1e-10, atol 1e-12.
fn adaptive(method: Method) -> Options {
    Options {
        method,
        rtol: 1e-10,
        atol: 1e-12,
        max_steps: 100_000,
        step: None,
        fixed_step: false,
        dense: false,
    }
}

fn slope(method: Method, hs: &[f64], sys: &dyn System, exact: f64) -> f64 {
    let y0 = if sys.dim() == 2 {
        vec![1.0, 0.0]
    } else {
        vec![1.0]
    };
    let errs: Vec<f64> = hs
        .iter()
        .map(|&h| {
            let s = integrate(sys, 0.0, &y0, &[2.0], &fixed(method, h)).unwrap();
            (s.y[0] - exact).abs()
        })
        .collect();
    let n = hs.len() as f64;
    let lx: Vec<f64> = hs.iter().map(|h| h.ln()).collect();
    let ly: Vec<f64> = errs.iter().map(|e| e.ln()).collect();
    let mx = lx.iter().sum::<f64>() / n;
    let my = ly.iter().sum::<f64>() / n;
    let num: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let den: f64 = lx.iter().map(|x| (x - mx).powi(2)).sum();
    num / den
}

#[test]
fn orders_of_the_three_tableaux() {
    let e = 2f64.cos();
    let g = (-4.0f64).exp();
    for (method, hs, order) in [
        (Method::Rk4, vec![0.2, 0.1, 0.05, 0.025], 4.0),
        (Method::Dopri5, vec![0.4, 0.2, 0.1, 0.05], 5.0),
        (Method::Dop853, vec![1.0, 0.5, 0.25], 8.0),
    ] {
        let p = slope(method, &hs, &Oscillator, e);
        assert!((p - order).abs() < 0.3, "{method:?}: slope {p}");
        let small: Vec<f64> = hs.iter().map(|h| h / 4.0).collect();
        let p = slope(method, &small, &Gaussian, g);
        assert!((p - order).abs() < 0.35, "{method:?} gaussian: slope {p}");
    }
}

#[test]
fn adaptive_methods_meet_the_tolerance_and_dense_output_is_accurate() {
    let t_out: Vec<f64> = (0..=40).map(|k| 0.25 * k as f64).collect();
    for method in [Method::Dopri5, Method::Dop853] {
        let opts = adaptive(method);
        let s = integrate(&Oscillator, 0.0, &[1.0, 0.0], &t_out, &opts).unwrap();
        assert_eq!(s.t, t_out);
        let worst = t_out
            .iter()
            .enumerate()
            .map(|(i, &t)| {
                (s.y[2 * i] - t.cos())
                    .abs()
                    .max((s.y[2 * i + 1] + t.sin()).abs())
            })
            .fold(0.0, f64::max);
        assert!(worst < 1e-8, "{method:?}: {worst}");
        assert!(s.steps < 2000, "{method:?}: {} steps", s.steps);
    }
}

/// A right-hand side that fails beyond t = 1.
struct Wall;

impl System for Wall {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, _y: &[f64], dy: &mut [f64]) -> Result<()> {
        if t > 1.0 {
            return Err(Error::Shape("left the admissible set".into()));
        }
        dy[0] = 1.0;
        Ok(())
    }
}

#[test]
fn failure_carries_the_time_reached_and_the_partial_output() {
    let opts = Options {
        method: Method::Dopri5,
        rtol: 1e-8,
        atol: 1e-10,
        max_steps: 10_000,
        step: None,
        fixed_step: false,
        dense: false,
    };
    let f = integrate(&Wall, 0.0, &[0.0], &[0.5, 1.0, 2.0], &opts).unwrap_err();
    assert!((f.t_reached - 1.0).abs() < 1e-6, "{}", f.t_reached);
    assert_eq!(f.partial.t, vec![0.5]);
    assert!(matches!(f.error, Error::Integration(ref m) if m.contains("admissible")));
    let opts = Options {
        max_steps: 3,
        ..opts
    };
    let f = integrate(&Oscillator, 0.0, &[1.0, 0.0], &[100.0], &opts).unwrap_err();
    assert!(f.error.to_string().contains("max_steps=3"));
}

/// `y = (1e-17, 0, 0)` (rounding noise, just above the noise threshold of Hairer's initial
/// step estimate) with `y' = (0, 0.3, 0)` and `rtol = 1e-10, atol = 1e-12`: the estimate was
/// 1e-16, below the smallest step, and the run failed at `t = 0` (found by the planner, whose
/// strokes start at a rest shape computed as `mean + sum cos_h`).
struct Drift;

impl System for Drift {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&self, t: f64, _y: &[f64], dy: &mut [f64]) -> Result<()> {
        dy[0] = -0.3 * t;
        dy[1] = 0.3;
        dy[2] = 0.0;
        Ok(())
    }
}

#[test]
fn a_noise_sized_initial_state_does_not_stop_the_run() {
    for method in [Method::Dopri5, Method::Dop853] {
        let opts = adaptive(method);
        let s = integrate(&Drift, 0.0, &[-5.55e-17, 0.0, 0.0], &[1.0], &opts).unwrap();
        assert!((s.y[0] - (-5.55e-17 - 0.15)).abs() < 1e-12);
        assert!((s.y[1] - 0.3).abs() < 1e-12);
    }
}

/// Largest error of the dense output against `(cos t, -sin t)` at 7 interior points of every
/// step, fixed steps `h` over `[0, 2]`.
fn dense_error(method: Method, h: f64) -> f64 {
    let opts = Options {
        dense: true,
        ..fixed(method, h)
    };
    let s = integrate(&Oscillator, 0.0, &[1.0, 0.0], &[2.0], &opts).unwrap();
    let d = s.dense.expect("dense output");
    let width = (d.degree + 1) * 2;
    assert_eq!(d.c.len(), (d.t.len() - 1) * width);
    let mut worst: f64 = 0.0;
    let mut y = [0.0; 2];
    for i in 0..d.t.len() - 1 {
        for j in 1..8 {
            let x = j as f64 / 8.0;
            dense::eval(&d.c[i * width..(i + 1) * width], d.degree, x, &mut y);
            let t = d.t[i] + x * (d.t[i + 1] - d.t[i]);
            worst = worst
                .max((y[0] - t.cos()).abs())
                .max((y[1] + t.sin()).abs());
        }
    }
    worst
}

#[test]
fn dense_output_converges_at_the_order_of_each_extension() {
    // RK4's Hermite interpolant: 4; Dormand–Prince's quartic: 5 (local error of an order-4
    // extension); DOP853's contd8: 8 (order 7)
    for (method, order, h) in [
        (Method::Rk4, 4.0, 0.1),
        (Method::Dopri5, 5.0, 0.1),
        (Method::Dop853, 8.0, 0.2),
    ] {
        let (e1, e2) = (dense_error(method, h), dense_error(method, h / 2.0));
        let slope = (e1 / e2).log2();
        assert!(
            slope > order - 0.3 && slope < order + 1.3,
            "{method:?}: dense-output errors {e1:.3e}, {e2:.3e}, slope {slope:.2}"
        );
    }
}

#[test]
fn dense_output_meets_the_tolerance_of_an_adaptive_run_and_matches_its_steps() {
    for method in [Method::Dopri5, Method::Dop853] {
        let opts = Options {
            dense: true,
            ..adaptive(method)
        };
        let s = integrate(&Oscillator, 0.0, &[1.0, 0.0], &[5.0], &opts).unwrap();
        let d = s.dense.expect("dense output");
        assert_eq!(d.t.len(), s.steps + 1);
        let width = (d.degree + 1) * 2;
        let mut y = [0.0; 2];
        let mut worst: f64 = 0.0;
        for i in 0..d.t.len() - 1 {
            let c = &d.c[i * width..(i + 1) * width];
            // the polynomial starts at the step's state and ends at the next one
            dense::eval(c, d.degree, 1.0, &mut y);
            if i + 2 < d.t.len() {
                let next = &d.c[(i + 1) * width..(i + 1) * width + 2];
                assert!((y[0] - next[0]).abs() < 1e-14 && (y[1] - next[1]).abs() < 1e-14);
            }
            for j in 0..=10 {
                let x = j as f64 / 10.0;
                dense::eval(c, d.degree, x, &mut y);
                let t = d.t[i] + x * (d.t[i + 1] - d.t[i]);
                worst = worst
                    .max((y[0] - t.cos()).abs())
                    .max((y[1] + t.sin()).abs());
            }
        }
        assert!(
            worst < 1e-8,
            "{method:?}: dense error {worst:.3e} at rtol 1e-10"
        );
    }
}

#[test]
fn a_step_hook_ends_the_run_after_its_step() {
    let opts = adaptive(Method::Dopri5);
    let hook = |_t0: f64, t1: f64, _c: &[f64]| -> Result<bool> { Ok(t1 > 1.0) };
    let never = |_t: f64| -> Result<()> { Ok(()) };
    let s = integrate_hooked(
        &Oscillator,
        0.0,
        &[1.0, 0.0],
        &[0.5, 1.5, 3.0],
        &opts,
        &never,
        &hook,
    )
    .unwrap();
    assert!(s.stopped);
    let d = s.dense.expect("a hook implies the dense output");
    let last = *d.t.last().unwrap();
    assert!(last > 1.0 && d.t[d.t.len() - 2] <= 1.0, "stopped at {last}");
    assert!(s.t.iter().all(|&t| t <= last));
}
