//! Finite-difference derivatives of `f(t, y)`, for the implicit integrator when a model gives
//! no Jacobian of its own.
//!
//! Column `j` of `∂f/∂y` is the forward difference
//!
//! `(f(t, y + δⱼ·eⱼ) − f(t, y)) / δⱼ`,  `δⱼ = √ε · max(|yⱼ|, typⱼ) · sign(yⱼ)`,
//!
//! with `ε` the machine epsilon and `typⱼ` the typical magnitude of `yⱼ` (the state's nominal).
//! The increment balances truncation error (∝ δ) against cancellation (∝ ε/δ), which leaves
//! about half the digits of `f`; `δⱼ` is then replaced by the difference `(yⱼ + δⱼ) − yⱼ` actually
//! represented in floating point. J. E. Dennis and R. B. Schnabel, "Numerical Methods for
//! Unconstrained Optimization and Nonlinear Equations", Prentice-Hall 1983, section 5.4 and
//! Algorithm A5.6.3.
//!
//! The time derivative `∂f/∂t` that a Rosenbrock method needs for a non-autonomous system is the
//! same forward difference in `t`, with the step size as the typical magnitude of `t` (the time
//! a step spans is the scale on which `f` is resolved). It is exactly zero for an autonomous
//! model, whose `f` does not read `t`.

use nalgebra::DMatrix;

/// A Jacobian source that never provides one: the integrator differentiates numerically.
pub fn none(_t: f64, _y: &[f64], _jacobian: &mut DMatrix<f64>) -> bool {
    false
}

/// The forward-difference increment for a value `v` of typical magnitude `typical`.
fn increment(v: f64, typical: f64) -> f64 {
    let delta = f64::EPSILON.sqrt() * v.abs().max(typical.abs());
    let delta = if delta > 0.0 { delta } else { f64::EPSILON.sqrt() };
    let delta = if v < 0.0 { -delta } else { delta };
    // The increment the sum actually carries.
    (v + delta) - v
}

/// Fills `jacobian` (n×n, column-major) with forward differences of `f` at `(t, y)`, given
/// `f0 = f(t, y)`. `y` is restored before return; `work` is scratch of length n. Returns the
/// number of evaluations of `f` (n).
pub fn forward_difference<F>(
    f: &F,
    t: f64,
    y: &mut [f64],
    f0: &[f64],
    typical: &[f64],
    jacobian: &mut DMatrix<f64>,
    work: &mut [f64],
) -> usize
where
    F: Fn(f64, &[f64], &mut [f64]),
{
    let n = y.len();
    debug_assert_eq!(jacobian.shape(), (n, n));
    for j in 0..n {
        let saved = y[j];
        let delta = increment(saved, typical[j]);
        y[j] = saved + delta;
        f(t, y, work);
        y[j] = saved;
        let mut column = jacobian.column_mut(j);
        for i in 0..n {
            column[i] = (work[i] - f0[i]) / delta;
        }
    }
    n
}

/// Writes the forward difference of `f` in time at `(t, y)` into `ft`, given `f0 = f(t, y)`
/// and the step size `h` as the time scale. `work` is scratch of length n. Costs one evaluation.
pub fn time_derivative<F>(f: &F, t: f64, h: f64, y: &[f64], f0: &[f64], ft: &mut [f64], work: &mut [f64])
where
    F: Fn(f64, &[f64], &mut [f64]),
{
    let delta = increment(t, h);
    f(t + delta, y, work);
    for ((d, &w), &f0) in ft.iter_mut().zip(work.iter()).zip(f0) {
        *d = (w - f0) / delta;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f(y) = (y₀²·y₁, sin y₀ + e^{y₁}): the differences agree with the analytic Jacobian to
    /// about √ε relative to its entries.
    #[test]
    fn forward_differences_match_the_analytic_jacobian() {
        let f = |_t: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[0] * y[0] * y[1];
            dy[1] = y[0].sin() + y[1].exp();
        };
        for (y0, y1) in [(1.3, -0.7), (-2.0, 0.0), (0.0, 3.0), (1e-8, 1e6_f64.ln())] {
            let mut y = [y0, y1];
            let mut f0 = [0.0; 2];
            f(0.0, &y, &mut f0);
            let mut jac = DMatrix::zeros(2, 2);
            let mut work = [0.0; 2];
            let evaluations = forward_difference(&f, 0.0, &mut y, &f0, &[1.0, 1.0], &mut jac, &mut work);
            assert_eq!(evaluations, 2);
            assert_eq!(y, [y0, y1], "the state is restored");
            let exact = DMatrix::from_column_slice(2, 2, &[2.0 * y0 * y1, y0.cos(), y0 * y0, y1.exp()]);
            let scale = exact.amax().max(1.0);
            let error = (&jac - &exact).amax() / scale;
            assert!(error < 1e-6, "at {y:?}: {jac} vs {exact}, relative error {error:e}");
        }
    }

    /// The increment follows the typical magnitude for small values, so a state that starts at
    /// zero with a large nominal is not differentiated on the scale of rounding.
    #[test]
    fn increment_is_scaled_by_the_typical_magnitude() {
        let root_eps = f64::EPSILON.sqrt();
        assert!((increment(0.0, 1e3) - 1e3 * root_eps).abs() < 1e-3 * 1e3 * root_eps);
        assert!((increment(-5e4, 1.0) + 5e4 * root_eps).abs() < 1e-3 * 5e4 * root_eps);
        assert!(increment(0.0, 0.0) > 0.0);
    }

    #[test]
    fn time_derivative_of_a_forced_system() {
        let f = |t: f64, y: &[f64], dy: &mut [f64]| dy[0] = -y[0] + (3.0 * t).sin();
        let (t, y) = (0.4, [2.0]);
        let mut f0 = [0.0];
        f(t, &y, &mut f0);
        let (mut ft, mut work) = ([0.0], [0.0]);
        time_derivative(&f, t, 0.01, &y, &f0, &mut ft, &mut work);
        assert!((ft[0] - 3.0 * (3.0 * t).cos()).abs() < 1e-6, "{}", ft[0]);
        let autonomous = |_t: f64, y: &[f64], dy: &mut [f64]| dy[0] = -y[0];
        autonomous(t, &y, &mut f0);
        time_derivative(&autonomous, t, 0.01, &y, &f0, &mut ft, &mut work);
        assert_eq!(ft[0], 0.0);
    }
}
