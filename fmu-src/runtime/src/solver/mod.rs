//! Integration of the continuous state between two communication points.
//!
//! Three integrators, chosen per step by the runtime (the rule is in [`crate::slave`]):
//! - [`dopri5`]: the Dormand–Prince 5(4) embedded Runge–Kutta pair with step-size control, for
//!   any non-stiff model; it can watch for stiffness (Hairer's test) to hand over to
//! - [`rodas`]: the L-stable Rosenbrock method RODAS of order 4(3), for stiff models, with the
//!   model's Jacobian or
//! - [`jacobian`]: forward-difference Jacobians (and time derivatives) when the model has none;
//! - [`exact`]: exact discretization of a model that is linear in its state over the step
//!   (matrix exponential of the homogeneous part, closed-form particular solutions of the
//!   constant and harmonic forcing).
//!
//! All leave the state at the last time they reached, and say when that is short of the goal.

pub mod dopri5;
pub mod exact;
pub mod jacobian;
pub mod rodas;

/// Why an integration stopped short of the end of the step. Each variant carries the time the
/// state was left at, which the runtime reports as `fmi2LastSuccessfulTime`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SolverError {
    /// The step size needed for the tolerance fell below what the time resolution allows.
    StepSizeTooSmall { time: f64, step: f64 },
    /// More internal steps than the limit within one communication step.
    TooManySteps { time: f64, steps: usize },
    /// The derivatives or the new state were NaN or infinite.
    NonFinite { time: f64 },
}

impl SolverError {
    /// The time the state was left at.
    pub fn time(&self) -> f64 {
        match *self {
            SolverError::StepSizeTooSmall { time, .. }
            | SolverError::TooManySteps { time, .. }
            | SolverError::NonFinite { time } => time,
        }
    }
}

impl std::fmt::Display for SolverError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            SolverError::StepSizeTooSmall { time, step } => write!(
                f,
                "step size {step:e} s needed for the tolerance is too small at t = {time} s"
            ),
            SolverError::TooManySteps { time, steps } => {
                write!(f, "more than {steps} integrator steps in one communication step (stopped at t = {time} s)")
            }
            SolverError::NonFinite { time } => {
                write!(f, "the state became NaN or infinite at t = {time} s")
            }
        }
    }
}

/// Where an observed integration ([`dopri5::Dopri5::integrate_observed`],
/// [`rodas::Rodas::integrate_observed`]) stopped, without error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Halt {
    /// The end time was reached.
    End,
    /// The stiffness test fired after the accepted step ending at this time (Dormand–Prince only).
    Stiff(f64),
    /// The observer asked to stop after the accepted step ending at this time; the integrator's
    /// dense output covers that step.
    Observed(f64),
}

/// Work done by an integrator over one call, for the solver log.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    pub accepted: usize,
    pub rejected: usize,
    /// Evaluations of `f`, including those for finite-difference derivatives.
    pub evaluations: usize,
    /// Jacobians evaluated (implicit method only).
    pub jacobians: usize,
    /// LU decompositions of the iteration matrix (implicit method only).
    pub decompositions: usize,
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, other: Stats) {
        self.accepted += other.accepted;
        self.rejected += other.rejected;
        self.evaluations += other.evaluations;
        self.jacobians += other.jacobians;
        self.decompositions += other.decompositions;
    }
}

/// The weighted root-mean-square norm both error-controlled integrators use (Hairer, Nørsett,
/// Wanner, Solving ODEs I, II.4): `√(mean((vᵢ / (atolᵢ + rtol·|yᵢ|))²))`, with `yᵢ` the
/// larger of the magnitudes the caller passes.
pub(crate) fn weighted_rms(v: impl Fn(usize) -> f64, magnitude: impl Fn(usize) -> f64, rtol: f64, atol: &[f64]) -> f64 {
    let n = atol.len();
    let sum: f64 = (0..n).map(|i| (v(i) / (atol[i] + rtol * magnitude(i))).powi(2)).sum();
    (sum / n.max(1) as f64).sqrt()
}

/// The norm of a step's error estimate `e`, scaled by the old and new states.
pub(crate) fn error_norm(e: impl Fn(usize) -> f64, y: &[f64], y_new: &[f64], rtol: f64, atol: &[f64]) -> f64 {
    weighted_rms(e, |i| y[i].abs().max(y_new[i].abs()), rtol, atol)
}

/// Hairer's starting step size (Solving ODEs I, II.4, "Starting step size"), first half: the
/// trial step `h₀` and `d₁ = ‖f₀‖`. The caller evaluates `f₁ = f(t + h₀, y + h₀·f₀)` and passes
/// it to [`starting_step`].
pub(crate) fn trial_step(y: &[f64], f0: &[f64], rtol: f64, atol: &[f64], span: f64) -> (f64, f64) {
    let d0 = weighted_rms(|i| y[i], |i| y[i].abs(), rtol, atol);
    let d1 = weighted_rms(|i| f0[i], |i| y[i].abs(), rtol, atol);
    let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
    (h0.min(span), d1)
}

/// Second half: the step from the estimate of the second derivative, for a method whose error
/// estimate is of order `order − 1`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn starting_step(h0: f64, d1: f64, y: &[f64], f0: &[f64], f1: &[f64], rtol: f64, atol: &[f64], order: f64, span: f64) -> f64 {
    let d2 = weighted_rms(|i| f1[i] - f0[i], |i| y[i].abs(), rtol, atol) / h0;
    let h1 = if !d2.is_finite() {
        h0 * 1e-3
    } else if d1.max(d2) <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d1.max(d2)).powf(1.0 / order)
    };
    (100.0 * h0).min(h1).min(span)
}

pub(crate) fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}
