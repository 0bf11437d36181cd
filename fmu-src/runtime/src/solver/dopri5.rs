//! The Dormand–Prince 5(4) embedded Runge–Kutta pair with step-size control.
//!
//! Coefficients from J. R. Dormand and P. J. Prince, "A family of embedded Runge–Kutta
//! formulae", J. Comp. Appl. Math. 6 (1980) 19–26. Error norm, initial step-size guess and the
//! PI step-size controller follow E. Hairer, S. P. Nørsett, G. Wanner, "Solving Ordinary
//! Differential Equations I", 2nd ed., Springer 1993, section II.4 (the code DOPRI5). The
//! solution is propagated with the fifth-order result (local extrapolation); the last stage
//! is the first of the next step (FSAL).
//!
//! Stiffness detection ([`Dopri5::integrate_watching_stiffness`]), after Hairer–Wanner, "Solving
//! Ordinary Differential Equations II", 2nd ed., section IV.2, as in DOPRI5: the last two stages
//! are both evaluated at `t + h`, so `ϱ = ‖k₇ − k₆‖ / ‖y₇ − y₆‖` estimates the dominant
//! eigenvalue's modulus of the Jacobian, and `h·ϱ` near the stability boundary (3.3 on the negative
//! real axis) means the step size is limited by stability rather than accuracy. When `h·ϱ > 3.25`
//! on 15 accepted steps without 6 consecutive steps below that in between, the problem is
//! declared stiff. DOPRI5 makes the test only every 1000 steps until it first fires; here it is
//! made on every accepted step, since it costs two norms against six evaluations of `f`.
//!
//! Dense output ([`Dopri5::dense_output`]), for locating events inside a step: the continuous
//! extension of order 4 of Hairer–Nørsett–Wanner I, section II.6 (Shampine's interpolant, as
//! in DOPRI5's `CONTD5`), `y(t + θh) = r₁ + θ(r₂ + (1−θ)(r₃ + θ(r₄ + (1−θ)r₅)))` with
//! `r₁ = y₀`, `r₂ = y₁ − y₀`, `r₃ = h·k₁ − r₂`, `r₄ = r₂ − h·k₇ − r₃` and `r₅ = h·Σ dᵢkᵢ`. It costs
//! no evaluation of `f` (k₇ is the FSAL stage) and is kept only when an observer asks for it.

use super::{all_finite, error_norm, starting_step, trial_step, Deadline, Halt, SolverError, Stats};

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error coefficients: fifth-order weights minus fourth-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output: the weights of the fourth-degree term of the continuous extension.
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Step-size controller constants (Hairer's DOPRI5 defaults).
const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;
const BETA: f64 = 0.04;

/// Stiffness test: `h·ϱ` above this counts as a step limited by stability,
const STIFF_H_RHO: f64 = 3.25;
/// so many of them make the problem stiff,
const STIFF_STEPS: usize = 15;
/// and so many consecutive steps below it forget the count.
const NON_STIFF_STEPS: usize = 6;

/// Settings and scratch space of the integrator for systems of one dimension.
#[derive(Debug, Clone)]
pub struct Dopri5 {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance per component (`rtol` times the component's error scale, see
    /// [`super::scale`]).
    pub atol: Vec<f64>,
    /// Which components' absolute tolerance follows their running magnitude after every
    /// accepted step ([`super::scale`]); empty (the default): none, the tolerances are fixed.
    pub follows: Vec<bool>,
    /// Internal steps allowed per call of [`Dopri5::integrate`].
    pub max_steps: usize,
    /// Wall-clock time allowed per call (checked every [`super::CLOCK_CHECK_INTERVAL`] steps).
    pub max_duration: std::time::Duration,
    /// Step size to try first on the next call (kept from the last accepted step).
    pub(crate) next_step: Option<f64>,
    pub(crate) err_old: f64,
    /// Stiffness test counts: steps limited by stability, consecutive steps that were not.
    pub(crate) stiff_steps: usize,
    pub(crate) non_stiff_steps: usize,
    k: [Vec<f64>; 7],
    y_stage: Vec<f64>,
    y_new: Vec<f64>,
    /// Dense output of the last accepted step of an observed integration: its start, its size
    /// and the coefficients `r₁ … r₅` (see the module documentation).
    dense_t: f64,
    dense_h: f64,
    dense: [Vec<f64>; 5],
}

impl Dopri5 {
    pub fn new(rtol: f64, atol: Vec<f64>) -> Dopri5 {
        let n = atol.len();
        Dopri5 {
            rtol,
            atol,
            follows: Vec::new(),
            max_steps: 1_000_000,
            max_duration: super::MAX_STEP_DURATION,
            next_step: None,
            err_old: 1e-4,
            stiff_steps: 0,
            non_stiff_steps: 0,
            k: std::array::from_fn(|_| vec![0.0; n]),
            y_stage: vec![0.0; n],
            y_new: vec![0.0; n],
            dense_t: 0.0,
            dense_h: 0.0,
            dense: std::array::from_fn(|_| vec![0.0; n]),
        }
    }

    /// Raises the absolute tolerances of the components that follow their magnitude to
    /// `rtol·|yᵢ|` where that is larger ([`super::scale`]).
    pub fn follow_magnitude(&mut self, y: &[f64]) {
        super::scale::follow(&mut self.atol, &self.follows, self.rtol, y);
    }

    /// Raises the absolute tolerances of the components that follow their magnitude to those
    /// of `other` where they are larger (the other integrator's scale).
    pub fn follow_tolerances(&mut self, other: &[f64]) {
        for ((a, &on), &b) in self.atol.iter_mut().zip(&self.follows).zip(other) {
            if on && b > *a {
                *a = b;
            }
        }
    }

    /// Forgets the step size carried over between calls (after a reset or a jump in inputs).
    pub fn restart(&mut self) {
        self.next_step = None;
        self.err_old = 1e-4;
        self.stiff_steps = 0;
        self.non_stiff_steps = 0;
    }

    /// Integrates `ẏ = f(t, y)` from `t0` to `t1` in place. On error `y` holds the state at the
    /// time the error reports, the last one reached to tolerance.
    pub fn integrate<F>(&mut self, f: F, t0: f64, t1: f64, y: &mut [f64]) -> Result<Stats, SolverError>
    where
        F: Fn(f64, &[f64], &mut [f64]),
    {
        self.run(f, t0, t1, y, false, None).map(|(stats, _)| stats)
    }

    /// As [`Dopri5::integrate`] (with the stiffness test when `watch_stiffness`), calling
    /// `observe(t, y)` after every accepted step with its end time and state. When the observer
    /// answers `true` the integration stops there with [`Halt::Observed`], `y` is the state at
    /// that time, and [`Dopri5::dense_output`] interpolates over the step just taken.
    pub fn integrate_observed<F, O>(
        &mut self,
        f: F,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        watch_stiffness: bool,
        mut observe: O,
    ) -> Result<(Stats, Halt), SolverError>
    where
        F: Fn(f64, &[f64], &mut [f64]),
        O: FnMut(f64, &[f64]) -> bool,
    {
        self.run(f, t0, t1, y, watch_stiffness, Some(&mut observe))
    }

    /// The start time of the step [`Self::dense_output`] covers.
    pub fn dense_start(&self) -> f64 {
        self.dense_t
    }

    /// The state at `t` from the continuous extension of the last accepted step of an observed
    /// integration (`t` within that step).
    pub fn dense_output(&self, t: f64, out: &mut [f64]) {
        let theta = if self.dense_h > 0.0 { (t - self.dense_t) / self.dense_h } else { 0.0 };
        let theta1 = 1.0 - theta;
        let [r1, r2, r3, r4, r5] = &self.dense;
        for (i, o) in out.iter_mut().enumerate() {
            *o = r1[i] + theta * (r2[i] + theta1 * (r3[i] + theta * (r4[i] + theta1 * r5[i])));
        }
    }

    /// Keeps the continuous extension of the step of size `h` from `(t, y)` just accepted
    /// (before the FSAL swap: `k[6]` is `f(t + h, y_new)`).
    fn keep_dense_output(&mut self, t: f64, h: f64, y: &[f64]) {
        self.dense_t = t;
        self.dense_h = h;
        let [k1, _, k3, k4, k5, k6, k7] = &self.k;
        let [r1, r2, r3, r4, r5] = &mut self.dense;
        for i in 0..y.len() {
            let difference = self.y_new[i] - y[i];
            let spline = h * k1[i] - difference;
            r1[i] = y[i];
            r2[i] = difference;
            r3[i] = spline;
            r4[i] = difference - h * k7[i] - spline;
            r5[i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        }
    }

    /// As [`Dopri5::integrate`], but with the stiffness test (see the module documentation). When
    /// it declares the problem stiff, the integration stops after that accepted step and returns
    /// its time: `y` is the state there, to tolerance, and `None` means `t1` was reached with no
    /// stiffness found. The test's counts carry over from one call to the next.
    pub fn integrate_watching_stiffness<F>(
        &mut self,
        f: F,
        t0: f64,
        t1: f64,
        y: &mut [f64],
    ) -> Result<(Stats, Option<f64>), SolverError>
    where
        F: Fn(f64, &[f64], &mut [f64]),
    {
        self.run(f, t0, t1, y, true, None).map(|(stats, halt)| match halt {
            Halt::Stiff(at) => (stats, Some(at)),
            _ => (stats, None),
        })
    }

    #[allow(clippy::type_complexity)]
    fn run<F>(
        &mut self,
        f: F,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        watch: bool,
        mut observe: Option<&mut dyn FnMut(f64, &[f64]) -> bool>,
    ) -> Result<(Stats, Halt), SolverError>
    where
        F: Fn(f64, &[f64], &mut [f64]),
    {
        let n = y.len();
        assert_eq!(n, self.atol.len(), "state dimension differs from the tolerance vector");
        let mut stats = Stats::default();
        let mut t = t0;
        if t1 <= t0 {
            return Ok((stats, Halt::End));
        }
        f(t, y, &mut self.k[0]);
        stats.evaluations += 1;
        if !all_finite(&self.k[0]) {
            return Err(SolverError::NonFinite { time: t });
        }
        let span = t1 - t0;
        let mut h = match self.next_step {
            Some(h) => h.min(span),
            None => self.initial_step(&f, t, y, span, &mut stats),
        };
        let mut last_rejected = false;
        let mut deadline = Deadline::default();
        loop {
            if stats.accepted + stats.rejected >= self.max_steps {
                return Err(SolverError::TooManySteps { time: t, steps: self.max_steps });
            }
            deadline.check(stats.accepted + stats.rejected, t, self.max_duration)?;
            // Finish exactly at t1; avoid a sliver of a last step.
            let remaining = t1 - t;
            let finishing = h >= remaining * (1.0 - 1e-12);
            if finishing {
                h = remaining;
            }
            let min_step = 16.0 * f64::EPSILON * t.abs().max(span);
            if h < min_step {
                return Err(SolverError::StepSizeTooSmall { time: t, step: h });
            }
            let err = self.try_step(&f, t, h, y, &mut stats);
            if err <= 1.0 {
                let fac = if err == 0.0 {
                    FAC_MAX
                } else {
                    (SAFETY * err.powf(-0.2 + 0.75 * BETA) * self.err_old.powf(BETA))
                        .clamp(FAC_MIN, FAC_MAX)
                };
                self.err_old = err.max(1e-4);
                stats.accepted += 1;
                let stiff = watch && self.stiffness_test(h);
                if observe.is_some() {
                    self.keep_dense_output(t, h, y);
                }
                t = if finishing { t1 } else { t + h };
                y.copy_from_slice(&self.y_new);
                self.follow_magnitude(y);
                self.k.swap(0, 6); // FSAL: the last stage is f(t + h, y_new).
                let h_next = if last_rejected { h.min(h * fac) } else { h * fac };
                last_rejected = false;
                if let Some(observe) = observe.as_mut() {
                    if observe(t, y) {
                        self.next_step = Some(if finishing { h_next.max(h) } else { h_next });
                        return Ok((stats, Halt::Observed(t)));
                    }
                }
                if finishing {
                    // Keep the controller's proposal, not the clipped last step.
                    self.next_step = Some(h_next.max(h));
                    return Ok((stats, if stiff { Halt::Stiff(t) } else { Halt::End }));
                }
                if stiff {
                    self.next_step = Some(h_next);
                    return Ok((stats, Halt::Stiff(t)));
                }
                h = h_next;
            } else if err.is_finite() {
                stats.rejected += 1;
                last_rejected = true;
                h *= (SAFETY * err.powf(-0.2)).max(FAC_MIN);
            } else {
                // A non-finite trial: shrink hard; if even tiny steps blow up, the model does.
                stats.rejected += 1;
                last_rejected = true;
                h *= FAC_MIN;
                if h < min_step {
                    return Err(SolverError::NonFinite { time: t });
                }
            }
        }
    }

    /// Hairer's stiffness test after an accepted step of size `h` (before the FSAL swap: `k[5]`
    /// and `k[6]` are `f(t + h, ·)` at `y_stage` and `y_new`). Returns whether the problem is
    /// now declared stiff.
    fn stiffness_test(&mut self, h: f64) -> bool {
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..self.y_new.len() {
            num += (self.k[6][i] - self.k[5][i]).powi(2);
            den += (self.y_new[i] - self.y_stage[i]).powi(2);
        }
        let h_rho = if den > 0.0 { h * (num / den).sqrt() } else { 0.0 };
        if h_rho > STIFF_H_RHO {
            self.non_stiff_steps = 0;
            self.stiff_steps += 1;
        } else {
            self.non_stiff_steps += 1;
            if self.non_stiff_steps >= NON_STIFF_STEPS {
                self.stiff_steps = 0;
            }
        }
        self.stiff_steps >= STIFF_STEPS
    }

    /// One trial step of size `h` from `(t, y)`, with `k[0] = f(t, y)`. Leaves the result in
    /// `y_new`, the last stage in `k[6]`, and returns the scaled error norm.
    fn try_step<F>(&mut self, f: &F, t: f64, h: f64, y: &[f64], stats: &mut Stats) -> f64
    where
        F: Fn(f64, &[f64], &mut [f64]),
    {
        let n = y.len();
        let [k1, k2, k3, k4, k5, k6, k7] = &mut self.k;
        let ys = &mut self.y_stage;
        for i in 0..n {
            ys[i] = y[i] + h * A21 * k1[i];
        }
        f(t + C2 * h, ys, k2);
        for i in 0..n {
            ys[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
        }
        f(t + C3 * h, ys, k3);
        for i in 0..n {
            ys[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        f(t + C4 * h, ys, k4);
        for i in 0..n {
            ys[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        f(t + C5 * h, ys, k5);
        for i in 0..n {
            ys[i] = y[i]
                + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        f(t + h, ys, k6);
        let yn = &mut self.y_new;
        for i in 0..n {
            yn[i] = y[i]
                + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
        }
        f(t + h, yn, k7);
        stats.evaluations += 6;
        let e = |i: usize| h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
        let err = error_norm(e, y, yn, self.rtol, &self.atol);
        if err.is_finite() && all_finite(yn) && all_finite(k7) {
            err
        } else {
            f64::INFINITY
        }
    }

    /// Hairer's starting step size for the order-5 pair.
    fn initial_step<F>(&mut self, f: &F, t: f64, y: &[f64], span: f64, stats: &mut Stats) -> f64
    where
        F: Fn(f64, &[f64], &mut [f64]),
    {
        let (h0, d1) = trial_step(y, &self.k[0], self.rtol, &self.atol, span);
        for ((ys, &yi), &ki) in self.y_stage.iter_mut().zip(y).zip(&self.k[0]) {
            *ys = yi + h0 * ki;
        }
        let [k1, k2, ..] = &mut self.k;
        f(t + h0, &self.y_stage, k2);
        stats.evaluations += 1;
        starting_step(h0, d1, y, k1, k2, self.rtol, &self.atol, 5.0, span)
    }
}


#[cfg(test)]
mod tests {
    use super::*;

    /// ÿ = −ω²y: y = cos ωt, ẏ = −ω sin ωt.
    #[test]
    fn harmonic_oscillator_matches_analytic_solution() {
        let w = 3.0;
        let mut solver = Dopri5::new(1e-10, vec![1e-12; 2]);
        let mut y = [1.0, 0.0];
        let f = |_t: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[1];
            dy[1] = -w * w * y[0];
        };
        let mut t = 0.0;
        for _ in 0..100 {
            solver.integrate(f, t, t + 0.1, &mut y).unwrap();
            t += 0.1;
        }
        assert!((y[0] - (w * t).cos()).abs() < 1e-8, "{} vs {}", y[0], (w * t).cos());
        assert!((y[1] + w * (w * t).sin()).abs() < 3e-8);
    }

    /// The continuous extension inside every step of the harmonic oscillator matches the
    /// analytic solution at eleven points per step to within a small multiple of the tolerance
    /// (a wrong weight would leave an error of the order of the step's change in the state).
    #[test]
    fn dense_output_follows_the_analytic_solution() {
        let w = 2.0;
        let f = |_t: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[1];
            dy[1] = -w * w * y[0];
        };
        for tol in [1e-6, 1e-9] {
            let mut solver = Dopri5::new(tol, vec![tol; 2]);
            let mut y = [1.0, 0.0];
            let mut worst: f64 = 0.0;
            let mut steps = 0;
            let mut t_end = 0.0;
            while t_end < 5.0 {
                let (_, halt) = solver.integrate_observed(f, t_end, 5.0, &mut y, false, |_, _| true).unwrap();
                let Halt::Observed(t1) = halt else { panic!("every step is observed: {halt:?}") };
                steps += 1;
                let mut out = [0.0; 2];
                for j in 0..=10 {
                    let t = t_end + (t1 - t_end) * j as f64 / 10.0;
                    solver.dense_output(t, &mut out);
                    worst = worst.max((out[0] - (w * t).cos()).abs()).max((out[1] + w * (w * t).sin()).abs() / w);
                }
                t_end = t1;
            }
            assert!(steps > 10, "tol {tol}: {steps} steps");
            assert!(worst < 50.0 * tol, "tol {tol}: dense output off by {worst:e}");
        }
    }

    /// The error at the end scales with the tolerance (the controller works).
    #[test]
    fn error_follows_tolerance() {
        let f = |t: f64, y: &[f64], dy: &mut [f64]| dy[0] = -2.0 * t * y[0];
        let exact = (-4.0f64).exp();
        let mut errors = Vec::new();
        for tol in [1e-4, 1e-7, 1e-10] {
            let mut solver = Dopri5::new(tol, vec![tol]);
            let mut y = [1.0];
            solver.integrate(f, 0.0, 2.0, &mut y).unwrap();
            errors.push((y[0] - exact).abs());
            assert!((y[0] - exact).abs() < 100.0 * tol * exact.max(1.0), "tol {tol}: {}", y[0]);
        }
        assert!(errors[2] < errors[1] && errors[1] < errors[0], "{errors:?}");
    }

    #[test]
    fn blow_up_is_reported_with_the_last_good_time() {
        // ẏ = y², y(0) = 1 has y = 1/(1 − t): singular at t = 1.
        let f = |_t: f64, y: &[f64], dy: &mut [f64]| dy[0] = y[0] * y[0];
        let mut solver = Dopri5::new(1e-8, vec![1e-8]);
        let mut y = [1.0];
        let err = solver.integrate(f, 0.0, 2.0, &mut y).unwrap_err();
        let t = err.time();
        assert!(t > 0.99 && t < 1.001, "{err:?}");
        assert!(y[0].is_finite() && y[0] > 1e3, "state left at {}", y[0]);
    }

    #[test]
    fn step_limit_is_reported() {
        let f = |_t: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[1];
            dy[1] = -1e6 * y[0];
        };
        let mut solver = Dopri5::new(1e-10, vec![1e-12; 2]);
        solver.max_steps = 50;
        let mut y = [1.0, 0.0];
        assert!(matches!(
            solver.integrate(f, 0.0, 10.0, &mut y),
            Err(SolverError::TooManySteps { steps: 50, .. })
        ));
    }

    #[test]
    fn nan_derivative_is_reported() {
        let f = |t: f64, _y: &[f64], dy: &mut [f64]| dy[0] = if t > 0.5 { f64::NAN } else { 1.0 };
        let mut solver = Dopri5::new(1e-8, vec![1e-8]);
        let mut y = [0.0];
        let err = solver.integrate(f, 0.0, 1.0, &mut y).unwrap_err();
        assert!(matches!(err, SolverError::NonFinite { .. }), "{err:?}");
        assert!(err.time() <= 0.5 + 1e-12 && (y[0] - err.time()).abs() < 1e-9);
    }

    /// `ẏ = λ(y − cos t) − sin t` (solution `cos t` once the transient has decayed) with
    /// `λ = −10⁴`: after the transient the step size sits at the stability boundary
    /// `h ≈ 3.3/|λ|`, and the test fires within a few dozen steps.
    #[test]
    fn stiffness_is_detected_on_a_stiff_problem() {
        let lambda = -1e4;
        let f = move |t: f64, y: &[f64], dy: &mut [f64]| dy[0] = lambda * (y[0] - t.cos()) - t.sin();
        let mut solver = Dopri5::new(1e-6, vec![1e-6]);
        let mut y = [0.0];
        let (stats, stiff_at) = solver.integrate_watching_stiffness(f, 0.0, 10.0, &mut y).unwrap();
        let t = stiff_at.expect("stiffness must be found");
        assert!(t < 0.05, "found at t = {t} after {stats:?}");
        assert!(stats.accepted < 200, "{stats:?}");
        assert!((y[0] - t.cos()).abs() < 1e-5, "the state at {t} is to tolerance: {}", y[0]);
    }

    /// The same solution without the stiff term, and a lightly damped oscillator: no stiffness,
    /// the end is reached, and the result is that of `integrate`. (At a tolerance as loose as
    /// 1e-3 the accuracy-limited step of the oscillator reaches the stability boundary, hω ≈ 3,
    /// and the test does fire — by its definition rightly: stability, not accuracy, then limits
    /// the step.)
    #[test]
    fn non_stiff_problems_are_not_declared_stiff() {
        let forced = |t: f64, y: &[f64], dy: &mut [f64]| dy[0] = -(y[0] - t.cos()) - t.sin();
        let oscillator = |_t: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[1];
            dy[1] = -100.0 * y[0] - 0.1 * y[1];
        };
        for tol in [1e-3, 1e-6, 1e-9] {
            let (mut a, mut b) = (Dopri5::new(tol, vec![tol]), Dopri5::new(tol, vec![tol]));
            let (mut ya, mut yb) = ([0.0], [0.0]);
            let (sa, stiff) = a.integrate_watching_stiffness(forced, 0.0, 20.0, &mut ya).unwrap();
            let sb = b.integrate(forced, 0.0, 20.0, &mut yb).unwrap();
            assert_eq!((stiff, ya, sa), (None, yb, sb), "tol {tol}");
            if tol < 1e-3 {
                let mut solver = Dopri5::new(tol, vec![tol; 2]);
                let mut y = [1.0, 0.0];
                let (_, stiff) = solver.integrate_watching_stiffness(oscillator, 0.0, 50.0, &mut y).unwrap();
                assert_eq!(stiff, None, "oscillator at tol {tol}");
            }
        }
    }
}
