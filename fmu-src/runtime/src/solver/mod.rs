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
//!   constant and harmonic forcing), or, when the form changed since the last step,
//! - [`action`]: the action of the matrix exponential on one vector (Taylor series with
//!   scaling), so that a step under a new form costs matrix–vector products only;
//! - [`steady`]: not an integrator — the periodic steady state of a linear form, to start a
//!   simulation on it.
//!
//! All leave the state at the last time they reached, and say when that is short of the goal.
//!
//! **Error scale.** The two error-controlled integrators measure a step's error against
//! `atolᵢ + rtol·|yᵢ|`; [`scale`] sets `atolᵢ = rtol·sᵢ` from the state's declared `nominal` or,
//! where there is none, from the largest magnitude the state has had in the run (start value
//! included) with a floor, so that a 0.1 mm deflection is not measured against 1 m.
//!
//! **Bounded work.** Every call returns in bounded time, whatever the model's parameters:
//! - the error-controlled integrators count internal steps (accepted and rejected) against
//!   their `max_steps` and, every [`CLOCK_CHECK_INTERVAL`] internal steps, the wall-clock time
//!   of the call against their `max_duration` ([`MAX_STEP_DURATION`] unless changed); either limit ends the call with
//!   [`SolverError::TooManySteps`] or [`SolverError::TimeLimit`];
//! - the exact stepper refuses a matrix exponential whose argument `A·h` is not finite or has a
//!   1-norm above [`exact::MAX_EXPONENT_NORM`] ([`SolverError::ExponentTooLarge`]). Without
//!   that guard nalgebra's scaling and squaring computes its number of squarings from the
//!   norms of `A⁴…A¹⁰`, which overflow to infinity for a huge `A·h`; the count then saturates
//!   at `u64::MAX` and the squaring loop never ends (a support stiffness of 1e100 N/m hangs
//!   the step), and a NaN in the Padé denominator makes its LU solve fail, which nalgebra
//!   unwraps (a panic).

pub mod action;
pub mod dopri5;
pub mod exact;
pub mod jacobian;
pub mod rodas;
pub mod scale;
pub mod steady;
pub mod step_clock;
mod step_map;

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
    /// The call ran longer than its wall-clock limit (seconds).
    TimeLimit { time: f64, seconds: f64 },
    /// The exact stepper's matrix exponential `e^{A·h}` was refused: `A·h` is not finite or its
    /// 1-norm (`norm`) exceeds [`exact::MAX_EXPONENT_NORM`].
    ExponentTooLarge { time: f64, norm: f64 },
}

/// Default wall-clock limit of one integrator call (one communication step, or the part of it one
/// integrator takes). A backstop behind the step counts: it fires only when single steps are
/// unusually expensive (a large model, a slow machine, a very long step of a non-linear or
/// stiff model). Half a second, so that with the last internal step no call reaches a second.
pub const MAX_STEP_DURATION: std::time::Duration = std::time::Duration::from_millis(500);

/// The integrators read the clock once per so many internal steps (the first reading at the
/// first multiple), so that a cheap step pays nothing for the limit.
pub const CLOCK_CHECK_INTERVAL: usize = 64;

/// The wall-clock half of the work limit: started lazily at the first check, so the common
/// short call never reads the clock.
#[derive(Debug, Default)]
pub(crate) struct Deadline {
    started: Option<std::time::Instant>,
}

impl Deadline {
    /// Called after every internal step with the count of steps so far; `Err` once the call
    /// has run longer than `limit` (measured from its first clock reading).
    pub(crate) fn check(&mut self, steps: usize, time: f64, limit: std::time::Duration) -> Result<(), SolverError> {
        if steps == 0 || !steps.is_multiple_of(CLOCK_CHECK_INTERVAL) {
            return Ok(());
        }
        let now = std::time::Instant::now();
        let started = *self.started.get_or_insert(now);
        if now.duration_since(started) > limit {
            return Err(SolverError::TimeLimit { time, seconds: limit.as_secs_f64() });
        }
        Ok(())
    }
}

impl SolverError {
    /// The time the state was left at.
    pub fn time(&self) -> f64 {
        match *self {
            SolverError::StepSizeTooSmall { time, .. }
            | SolverError::TooManySteps { time, .. }
            | SolverError::NonFinite { time }
            | SolverError::TimeLimit { time, .. }
            | SolverError::ExponentTooLarge { time, .. } => time,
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
            SolverError::TimeLimit { time, seconds } => {
                write!(f, "the integration took longer than its limit of {seconds} s (stopped at t = {time} s)")
            }
            SolverError::ExponentTooLarge { time, norm } if norm.is_finite() => write!(
                f,
                "the exact step's matrix exponential e^(A*h) at t = {time} s has |A*h| = {norm:e}, above the limit {:e}: \
                 the model's time constants are too short for this step (take shorter communication steps)",
                exact::MAX_EXPONENT_NORM
            ),
            SolverError::ExponentTooLarge { time, .. } => write!(
                f,
                "the exact step's system matrix A*h at t = {time} s is not finite (parameters or inputs too large)"
            ),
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
