//! RODAS: a stiffly accurate, L-stable Rosenbrock method of order 4 with an embedded
//! third-order solution, for stiff systems.
//!
//! **Method.** Six stages of a linearly implicit Runge–Kutta (Rosenbrock) method. With
//! `W = I − γ·h·J`, `J = ∂f/∂y(t, y)`, `f_t = ∂f/∂t(t, y)` and stage values `uᵢ` (the "transformed"
//! form that needs no matrix–vector products):
//!
//! `W·uᵢ = γh·( f(t + cᵢh, y + Σⱼ<ᵢ aᵢⱼuⱼ) + dᵢ·h·f_t ) + γ·Σⱼ<ᵢ cᵢⱼuⱼ`,
//!
//! `ŷ = y + Σⱼ≤₄ a₅ⱼuⱼ + u₅` (order 3), `y₁ = ŷ + u₆` (order 4, propagated), error estimate `u₆`.
//!
//! The sixth stage is evaluated at `ŷ` and `y₁` is its result, so the method is stiffly accurate
//! and its stability function vanishes at infinity: it is L-stable, and stiff components are
//! damped in one step rather than left to oscillate. Coefficients are those of RODAS
//! (`γ = 1/4`, `c = (0, 0.386, 0.21, 0.63, 1, 1)`), constructed in E. Hairer, G. Wanner, "Solving
//! Ordinary Differential Equations II", 2nd ed., Springer 1996, section VI.4, and published with
//! their Fortran code RODAS (coefficient set 1). The unit tests check them against the order
//! conditions of Rosenbrock methods up to order 4 (ibid., section IV.7), against the consistency
//! of `cᵢ` and `dᵢ` with the stage coefficients, and by the observed order and damping.
//!
//! **Jacobian.** RODAS is a Rosenbrock method, not a W-method: its order conditions assume the
//! exact Jacobian at the start of each step. So `J` (the model's analytic one, or forward
//! differences, see [`super::jacobian`]) and `f_t` (forward difference) are evaluated once per
//! accepted step, at its new starting point, and reused for the retries after a rejection, which
//! start from the same point; only `W` is decomposed again (LU with partial pivoting, nalgebra)
//! for each new `h`. A finite-difference Jacobian is exact to about √ε relative to its
//! entries, a perturbation of the order conditions far below any usable tolerance.
//!
//! **Step size.** The error norm is that of Dormand–Prince: RMS of `u₆ / (atolᵢ + rtol·max(|yᵢ|,
//! |y₁ᵢ|))`, accepted when ≤ 1. New steps follow the predictive controller of K. Gustafsson
//! ("Control-theoretic techniques for stepsize selection in implicit Runge–Kutta methods", ACM
//! TOMS 20 (1994) 496–517) as used in RODAS (Hairer–Wanner II, section IV.8), with exponent 1/4,
//! safety factor 0.9 and step ratios within [0.2, 6]. The first step is Hairer's estimate for a
//! method of order 3 (Solving ODEs I, II.4); the step size and the controller's memory carry over
//! from one call to the next. Each call stops exactly at its end time.
//!
//! **Dense output** ([`Rodas::dense_output`]), for locating events inside a step: the continuous
//! extension of RODAS (Hairer–Wanner II, section VI.4, as in the code's `CONTRO`),
//! `y(t + θh) = (1−θ)·y₀ + θ·(y₁ + (1−θ)·(q₁ + θ·q₂))`, with `q₁`, `q₂` fixed combinations of the
//! first five stage values `uᵢ` of the step; it costs no evaluation of `f`.

use nalgebra::{DMatrix, DVectorViewMut, Dyn, LU};

use super::{all_finite, error_norm, jacobian, starting_step, trial_step, Deadline, Halt, SolverError, Stats};

const GAMMA: f64 = 0.25;
const STAGES: usize = 6;
/// `cᵢ`: the stage times as fractions of the step.
const C: [f64; STAGES] = [0.0, 0.386, 0.21, 0.63, 1.0, 1.0];
/// `dᵢ = Σⱼ γᵢⱼ`: the coefficients of the time derivative.
const D: [f64; STAGES] = [0.25, -0.1043, 0.1035, -0.036_200_000_000_000_23, 0.0, 0.0];
const A51: f64 = 1.221_224_509_226_641;
const A52: f64 = 6.019_134_481_288_629;
const A53: f64 = 12.537_083_329_320_87;
const A54: f64 = -0.687_886_036_105_895;
/// `aᵢⱼ` (row i, j < i): the stage arguments. Row 6 is row 5 plus `u₅`: stage 6 is evaluated
/// at the embedded solution.
const A: [[f64; STAGES - 1]; STAGES] = [
    [0.0; 5],
    [1.544, 0.0, 0.0, 0.0, 0.0],
    [0.946_678_528_081_582_6, 0.255_701_169_898_328_4, 0.0, 0.0, 0.0],
    [3.314_825_187_068_521, 2.896_124_015_972_201, 0.998_641_913_997_781_7, 0.0, 0.0],
    [A51, A52, A53, A54, 0.0],
    [A51, A52, A53, A54, 1.0],
];
/// `cᵢⱼ` (row i, j < i): the coupling of earlier stages through `W`.
const CC: [[f64; STAGES - 1]; STAGES] = [
    [0.0; 5],
    [-5.6688, 0.0, 0.0, 0.0, 0.0],
    [-2.430_093_356_833_875, -0.206_359_915_709_191_5, 0.0, 0.0, 0.0],
    [-0.107_352_905_815_137_5, -9.594_562_251_023_355, -20.470_286_148_096_16, 0.0, 0.0],
    [7.496_443_313_967_647, -10.246_804_314_643_52, -33.999_903_528_199_05, 11.708_908_932_061_6, 0.0],
    [8.083_246_795_921_522, -7.981_132_988_064_893, -31.521_594_328_743_71, 16.319_305_431_231_36, -6.058_818_238_834_054],
];

/// Dense output: `q₁ = Σ H[0][j]·uⱼ`, `q₂ = Σ H[1][j]·uⱼ` over the first five stages.
const H: [[f64; STAGES - 1]; 2] = [
    [10.126_235_083_445_86, -7.487_995_877_610_167, -34.800_918_615_557_47, -7.992_771_707_568_823, 1.025_137_723_295_662],
    [-0.676_280_339_280_125_3, 6.087_714_651_680_015, 16.430_843_208_924_78, 24.767_225_114_183_86, -6.594_389_125_716_872],
];

/// Step-size controller constants.
const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 6.0;
/// Order of the error estimate plus one: the controller's exponent is its inverse.
const ERROR_ORDER: f64 = 4.0;

/// Settings, controller memory and scratch space of the integrator for systems of one dimension.
#[derive(Debug, Clone)]
pub struct Rodas {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance per component (`rtol` times the component's error scale, see
    /// [`super::scale`]). `atolᵢ / rtol` is also the typical magnitude of component i for
    /// finite differences.
    pub atol: Vec<f64>,
    /// Which components' absolute tolerance follows their running magnitude after every
    /// accepted step ([`super::scale`]); empty (the default): none, the tolerances are fixed.
    pub follows: Vec<bool>,
    /// Internal steps (accepted and rejected) allowed per call of [`Rodas::integrate`].
    pub max_steps: usize,
    /// Wall-clock time allowed per call (checked every [`super::CLOCK_CHECK_INTERVAL`] steps).
    pub max_duration: std::time::Duration,
    /// Step size to try first on the next call.
    pub(crate) next_step: Option<f64>,
    /// Gustafsson's controller memory: the last accepted step and its error.
    pub(crate) last_accepted: Option<(f64, f64)>,
    /// Whether the last Jacobian came from the caller (`true`) or from finite differences.
    pub(crate) analytic_jacobian: bool,
    jacobian: DMatrix<f64>,
    typical: Vec<f64>,
    f0: Vec<f64>,
    ft: Vec<f64>,
    u: [Vec<f64>; STAGES],
    y_stage: Vec<f64>,
    dy: Vec<f64>,
    y_new: Vec<f64>,
    /// Dense output of the last accepted step of an observed integration: its start, its size,
    /// `y₀`, `y₁`, `q₁` and `q₂` (see the module documentation).
    dense_t: f64,
    dense_h: f64,
    dense: [Vec<f64>; 4],
}

impl Rodas {
    pub fn new(rtol: f64, atol: Vec<f64>) -> Rodas {
        let n = atol.len();
        let typical = atol.iter().map(|a| a / rtol).collect();
        Rodas {
            rtol,
            atol,
            follows: Vec::new(),
            max_steps: 100_000,
            max_duration: super::MAX_STEP_DURATION,
            next_step: None,
            last_accepted: None,
            analytic_jacobian: false,
            jacobian: DMatrix::zeros(n, n),
            typical,
            f0: vec![0.0; n],
            ft: vec![0.0; n],
            u: std::array::from_fn(|_| vec![0.0; n]),
            y_stage: vec![0.0; n],
            dy: vec![0.0; n],
            y_new: vec![0.0; n],
            dense_t: 0.0,
            dense_h: 0.0,
            dense: std::array::from_fn(|_| vec![0.0; n]),
        }
    }

    /// Raises the absolute tolerances of the components that follow their magnitude to
    /// `rtol·|yᵢ|` where that is larger ([`super::scale`]), and their typical magnitudes with them.
    pub fn follow_magnitude(&mut self, y: &[f64]) {
        if super::scale::follow(&mut self.atol, &self.follows, self.rtol, y) {
            self.retype();
        }
    }

    /// Raises the absolute tolerances of the components that follow their magnitude to those
    /// of `other` where they are larger (the other integrator's scale).
    pub fn follow_tolerances(&mut self, other: &[f64]) {
        let mut changed = false;
        for ((a, &on), &b) in self.atol.iter_mut().zip(&self.follows).zip(other) {
            if on && b > *a {
                *a = b;
                changed = true;
            }
        }
        if changed {
            self.retype();
        }
    }

    /// The typical magnitudes of the finite differences from the tolerances, as [`Rodas::new`]
    /// computes them (so that a restored integrator has the same bits).
    fn retype(&mut self) {
        for (typical, a) in self.typical.iter_mut().zip(&self.atol) {
            *typical = a / self.rtol;
        }
    }

    /// Forgets the step size and controller memory carried over between calls.
    pub fn restart(&mut self) {
        self.next_step = None;
        self.last_accepted = None;
    }

    /// Whether the Jacobian of the last step came from the caller's `jacobian` rather than
    /// from finite differences.
    pub fn jacobian_is_analytic(&self) -> bool {
        self.analytic_jacobian
    }

    /// Integrates `ẏ = f(t, y)` from `t0` to `t1` in place. `jacobian(t, y, J)` fills
    /// `J = ∂f/∂y` (zeroed before the call) and returns `true`, or returns `false` to have it
    /// computed by finite differences ([`jacobian::none`] always does). On error `y` holds the
    /// state at the time the error reports, the last one reached to tolerance.
    pub fn integrate<F, J>(&mut self, f: F, jacobian: J, t0: f64, t1: f64, y: &mut [f64]) -> Result<Stats, SolverError>
    where
        F: Fn(f64, &[f64], &mut [f64]),
        J: Fn(f64, &[f64], &mut DMatrix<f64>) -> bool,
    {
        self.run(f, jacobian, t0, t1, y, None).map(|(stats, _)| stats)
    }

    /// As [`Rodas::integrate`], calling `observe(t, y)` after every accepted step with its end
    /// time and state. When the observer answers `true` the integration stops there with
    /// [`Halt::Observed`], `y` is the state at that time, and [`Rodas::dense_output`]
    /// interpolates over the step just taken.
    pub fn integrate_observed<F, J, O>(
        &mut self,
        f: F,
        jacobian: J,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        mut observe: O,
    ) -> Result<(Stats, Halt), SolverError>
    where
        F: Fn(f64, &[f64], &mut [f64]),
        J: Fn(f64, &[f64], &mut DMatrix<f64>) -> bool,
        O: FnMut(f64, &[f64]) -> bool,
    {
        self.run(f, jacobian, t0, t1, y, Some(&mut observe))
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
        let [y0, y1, q1, q2] = &self.dense;
        for (i, o) in out.iter_mut().enumerate() {
            *o = theta1 * y0[i] + theta * (y1[i] + theta1 * (q1[i] + theta * q2[i]));
        }
    }

    /// Keeps the continuous extension of the step of size `h` from `(t, y)` just accepted (the
    /// stage values and `y_new` are those of the step).
    fn keep_dense_output(&mut self, t: f64, h: f64, y: &[f64]) {
        self.dense_t = t;
        self.dense_h = h;
        let [y0, y1, q1, q2] = &mut self.dense;
        for i in 0..y.len() {
            y0[i] = y[i];
            y1[i] = self.y_new[i];
            q1[i] = (0..STAGES - 1).map(|j| H[0][j] * self.u[j][i]).sum();
            q2[i] = (0..STAGES - 1).map(|j| H[1][j] * self.u[j][i]).sum();
        }
    }

    #[allow(clippy::type_complexity)]
    fn run<F, J>(
        &mut self,
        f: F,
        jacobian: J,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        mut observe: Option<&mut dyn FnMut(f64, &[f64]) -> bool>,
    ) -> Result<(Stats, Halt), SolverError>
    where
        F: Fn(f64, &[f64], &mut [f64]),
        J: Fn(f64, &[f64], &mut DMatrix<f64>) -> bool,
    {
        let n = y.len();
        assert_eq!(n, self.atol.len(), "state dimension differs from the tolerance vector");
        let mut stats = Stats::default();
        let mut t = t0;
        if t1 <= t0 {
            return Ok((stats, Halt::End));
        }
        f(t, y, &mut self.f0);
        stats.evaluations += 1;
        if !all_finite(&self.f0) {
            return Err(SolverError::NonFinite { time: t });
        }
        let span = t1 - t0;
        let mut h = match self.next_step {
            Some(h) => h.min(span),
            None => self.initial_step(&f, t, y, span, &mut stats),
        };
        let mut new_point = true;
        let mut last_rejected = false;
        let mut deadline = Deadline::default();
        loop {
            if stats.accepted + stats.rejected >= self.max_steps {
                return Err(SolverError::TooManySteps { time: t, steps: self.max_steps });
            }
            deadline.check(stats.accepted + stats.rejected, t, self.max_duration)?;
            let planned = h;
            let remaining = t1 - t;
            let finishing = h >= remaining * (1.0 - 1e-12);
            if finishing {
                h = remaining;
            }
            let min_step = 16.0 * f64::EPSILON * t.abs().max(span);
            if h < min_step {
                return Err(SolverError::StepSizeTooSmall { time: t, step: h });
            }
            if new_point {
                self.linearize(&f, &jacobian, t, h, y, &mut stats)?;
                new_point = false;
            }
            let err = self.try_step(&f, t, h, y, &mut stats);
            if err <= 1.0 {
                stats.accepted += 1;
                let mut ratio = (SAFETY * err.powf(-1.0 / ERROR_ORDER)).clamp(FAC_MIN, FAC_MAX);
                if let Some((h_acc, err_acc)) = self.last_accepted {
                    let predicted = SAFETY * (h / h_acc) * (err_acc / (err * err)).powf(1.0 / ERROR_ORDER);
                    ratio = ratio.min(predicted.clamp(FAC_MIN, FAC_MAX));
                }
                self.last_accepted = Some((h, err.max(1e-2)));
                let mut h_next = h * ratio;
                if last_rejected {
                    h_next = h_next.min(h);
                }
                last_rejected = false;
                if observe.is_some() {
                    self.keep_dense_output(t, h, y);
                }
                t = if finishing { t1 } else { t + h };
                y.copy_from_slice(&self.y_new);
                self.follow_magnitude(y);
                let observed = observe.as_mut().is_some_and(|observe| observe(t, y));
                if finishing || observed {
                    // A last step clipped to the end says little about the step size the
                    // solution allows: keep the planned one if it was larger.
                    self.next_step = Some(if h < planned { h_next.max(planned) } else { h_next });
                    return Ok((stats, if observed { Halt::Observed(t) } else { Halt::End }));
                }
                f(t, y, &mut self.f0);
                stats.evaluations += 1;
                if !all_finite(&self.f0) {
                    return Err(SolverError::NonFinite { time: t });
                }
                new_point = true;
                h = h_next;
            } else if err.is_finite() {
                stats.rejected += 1;
                last_rejected = true;
                h *= (SAFETY * err.powf(-1.0 / ERROR_ORDER)).clamp(FAC_MIN, 1.0);
            } else {
                // A non-finite or singular trial: shrink hard; if even tiny steps fail, the model
                // is at fault.
                stats.rejected += 1;
                last_rejected = true;
                h *= FAC_MIN;
                if h < min_step {
                    return Err(SolverError::NonFinite { time: t });
                }
            }
        }
    }

    /// Evaluates `J` and `f_t` at `(t, y)`, with `f0 = f(t, y)` already computed.
    fn linearize<F, J>(&mut self, f: &F, jac: &J, t: f64, h: f64, y: &mut [f64], stats: &mut Stats) -> Result<(), SolverError>
    where
        F: Fn(f64, &[f64], &mut [f64]),
        J: Fn(f64, &[f64], &mut DMatrix<f64>) -> bool,
    {
        self.jacobian.fill(0.0);
        self.analytic_jacobian = jac(t, y, &mut self.jacobian);
        if !self.analytic_jacobian {
            stats.evaluations +=
                jacobian::forward_difference(f, t, y, &self.f0, &self.typical, &mut self.jacobian, &mut self.dy);
        }
        jacobian::time_derivative(f, t, h, y, &self.f0, &mut self.ft, &mut self.dy);
        stats.evaluations += 1;
        stats.jacobians += 1;
        if self.jacobian.iter().all(|v| v.is_finite()) && all_finite(&self.ft) {
            Ok(())
        } else {
            Err(SolverError::NonFinite { time: t })
        }
    }

    /// One trial step of size `h` from `(t, y)` with the current `f0`, `J` and `f_t`. Leaves the
    /// result in `y_new` and returns the scaled error norm (infinite when `W` is singular or a
    /// value is not finite).
    fn try_step<F>(&mut self, f: &F, t: f64, h: f64, y: &[f64], stats: &mut Stats) -> f64
    where
        F: Fn(f64, &[f64], &mut [f64]),
    {
        let n = y.len();
        let mut w = &self.jacobian * (-GAMMA * h);
        for i in 0..n {
            w[(i, i)] += 1.0;
        }
        let lu = LU::<f64, Dyn, Dyn>::new(w);
        stats.decompositions += 1;
        if !lu.is_invertible() {
            return f64::INFINITY;
        }
        let gh = GAMMA * h;
        for i in 0..STAGES {
            let (done, rest) = self.u.split_at_mut(i);
            let ui = &mut rest[0];
            if i == 0 {
                self.dy.copy_from_slice(&self.f0);
            } else {
                for k in 0..n {
                    self.y_stage[k] = y[k] + (0..i).map(|j| A[i][j] * done[j][k]).sum::<f64>();
                }
                f(t + C[i] * h, &self.y_stage, &mut self.dy);
                stats.evaluations += 1;
            }
            for k in 0..n {
                let coupling: f64 = (0..i).map(|j| CC[i][j] * done[j][k]).sum();
                ui[k] = gh * (self.dy[k] + D[i] * h * self.ft[k]) + GAMMA * coupling;
            }
            if !lu.solve_mut(&mut DVectorViewMut::from_slice(ui, n)) {
                return f64::INFINITY;
            }
        }
        // y_stage is the argument of the last stage: the embedded solution.
        let error = &self.u[STAGES - 1];
        for ((yn, &ys), &e) in self.y_new.iter_mut().zip(&self.y_stage).zip(error) {
            *yn = ys + e;
        }
        let err = error_norm(|k| error[k], y, &self.y_new, self.rtol, &self.atol);
        if err.is_finite() && all_finite(&self.y_new) {
            err
        } else {
            f64::INFINITY
        }
    }

    /// Hairer's starting step size for an error estimate of order 3, with `f0 = f(t, y)`
    /// computed.
    fn initial_step<F>(&mut self, f: &F, t: f64, y: &[f64], span: f64, stats: &mut Stats) -> f64
    where
        F: Fn(f64, &[f64], &mut [f64]),
    {
        let (h0, d1) = trial_step(y, &self.f0, self.rtol, &self.atol, span);
        for ((ys, &yi), &fi) in self.y_stage.iter_mut().zip(y).zip(&self.f0) {
            *ys = yi + h0 * fi;
        }
        f(t + h0, &self.y_stage, &mut self.dy);
        stats.evaluations += 1;
        starting_step(h0, d1, y, &self.f0, &self.dy, self.rtol, &self.atol, ERROR_ORDER, span)
    }
}


#[cfg(test)]
mod tests {
    use nalgebra::DVector;

    use super::*;

    /// The method in standard form: `α` (stage arguments), `Γ` (with `γ` on the diagonal), and
    /// the weights of the propagated and the embedded solution, recovered from the transformed
    /// coefficients by `Γ⁻¹ = I/γ − C`, `α = A·Γ`, `b = Γᵀ·m` (Hairer–Wanner II, IV.7).
    fn standard_form() -> (DMatrix<f64>, DMatrix<f64>, DVector<f64>, DVector<f64>) {
        let lower = |m: &[[f64; STAGES - 1]; STAGES]| {
            DMatrix::from_fn(STAGES, STAGES, |i, j| if j < i { m[i][j] } else { 0.0 })
        };
        let gamma_inverse = DMatrix::identity(STAGES, STAGES) / GAMMA - lower(&CC);
        let gamma = gamma_inverse.try_inverse().expect("Γ⁻¹ is triangular with 1/γ on the diagonal");
        let alpha = lower(&A) * &gamma;
        let m = DVector::from_row_slice(&[A51, A52, A53, A54, 1.0, 1.0]);
        let m_hat = DVector::from_row_slice(&[A51, A52, A53, A54, 1.0, 0.0]);
        let b = gamma.transpose() * m;
        let b_hat = gamma.transpose() * m_hat;
        (alpha, gamma, b, b_hat)
    }

    #[test]
    fn stage_times_and_time_coefficients_are_the_row_sums() {
        let (alpha, gamma, _, _) = standard_form();
        for i in 0..STAGES {
            assert!((alpha.row(i).sum() - C[i]).abs() < 1e-12, "c{}: {} vs {}", i + 1, alpha.row(i).sum(), C[i]);
            assert!((gamma.row(i).sum() - D[i]).abs() < 1e-12, "d{}: {} vs {}", i + 1, gamma.row(i).sum(), D[i]);
        }
    }

    /// The order conditions of Rosenbrock methods (Hairer–Wanner II, IV.7): up to order 4 for
    /// the propagated solution, up to order 3 for the embedded one. `β = α + Γ − γI` (strictly
    /// lower), `β' = β·1`, `αᵢ = Σⱼ αᵢⱼ`.
    #[test]
    fn coefficients_satisfy_the_order_conditions() {
        let (alpha, gamma, b, b_hat) = standard_form();
        let g = GAMMA;
        let beta = &alpha + &gamma - DMatrix::identity(STAGES, STAGES) * g;
        let ones = DVector::from_element(STAGES, 1.0);
        let a = &alpha * &ones;
        let beta1 = &beta * &ones;
        let a2 = a.component_mul(&a);
        let conditions = |w: &DVector<f64>| {
            vec![
                ("Σ b = 1", w.sum(), 1.0),
                ("Σ b β' = 1/2 − γ", w.dot(&beta1), 0.5 - g),
                ("Σ b α² = 1/3", w.dot(&a2), 1.0 / 3.0),
                ("Σ b β β' = 1/6 − γ + γ²", w.dot(&(&beta * &beta1)), 1.0 / 6.0 - g + g * g),
                ("Σ b α³ = 1/4", w.dot(&a2.component_mul(&a)), 0.25),
                ("Σ b α (α β') = 1/8 − γ/3", w.dot(&a.component_mul(&(&alpha * &beta1))), 0.125 - g / 3.0),
                ("Σ b β α² = 1/12 − γ/3", w.dot(&(&beta * &a2)), 1.0 / 12.0 - g / 3.0),
                ("Σ b β β β' = 1/24 − γ/2 + 3γ²/2 − γ³", w.dot(&(&beta * &beta * &beta1)),
                    1.0 / 24.0 - g / 2.0 + 1.5 * g * g - g * g * g),
            ]
        };
        for (name, value, expected) in conditions(&b) {
            assert!((value - expected).abs() < 1e-10, "order 4 solution, {name}: {value} vs {expected}");
        }
        let embedded = conditions(&b_hat);
        for (name, value, expected) in &embedded[..4] {
            assert!((value - expected).abs() < 1e-10, "order 3 solution, {name}: {value} vs {expected}");
        }
        // And the embedded solution is not of order 4 (else the estimate would be zero).
        assert!(embedded[4..].iter().any(|(_, v, e)| (v - e).abs() > 1e-4));
    }

    /// L-stability: the stability function `R(z) = 1 + z·bᵀ(I − zB)⁻¹·1`, `B = α + Γ`, tends to
    /// zero as `z → −∞`, and `|R| ≤ 1` on the left half-plane (sampled on the imaginary axis,
    /// where the maximum of an A-stable function lies).
    #[test]
    fn stability_function_is_l_stable() {
        let (alpha, gamma, b, _) = standard_form();
        let big_b = &alpha + &gamma;
        let ones = DVector::from_element(STAGES, 1.0);
        let at_infinity = 1.0 - b.dot(&(big_b.clone().try_inverse().unwrap() * &ones));
        assert!(at_infinity.abs() < 1e-12, "R(∞) = {at_infinity:e}");
        for k in 0..=400 {
            let y = 10f64.powf(-3.0 + 9.0 * k as f64 / 400.0);
            // R(iy) with complex arithmetic on the real 2s×2s form of (I − iyB).
            let s = STAGES;
            let m = DMatrix::from_fn(2 * s, 2 * s, |i, j| {
                let (bi, bj) = (i % s, j % s);
                let identity = if bi == bj { 1.0 } else { 0.0 };
                match (i < s, j < s) {
                    (true, true) | (false, false) => identity,
                    (true, false) => y * big_b[(bi, bj)],
                    (false, true) => -y * big_b[(bi, bj)],
                }
            });
            let mut rhs = DVector::zeros(2 * s);
            rhs.rows_mut(0, s).fill(1.0);
            let v = m.lu().solve(&rhs).unwrap();
            // 1 + iy·bᵀ(vr + i·vi) = (1 − y·bᵀvi) + i·y·bᵀvr.
            let (vr, vi) = (v.rows(0, s), v.rows(s, s));
            let re = 1.0 - y * b.dot(&vi);
            let im = y * b.dot(&vr);
            assert!(re.hypot(im) <= 1.0 + 1e-12, "|R({y}i)| = {}", re.hypot(im));
        }
    }

    /// `y₁' = y₁²·cos t`, `y₂' = −(2 − sin t)·y₁·y₂`: non-linear, non-autonomous, with the
    /// solution `y₁ = 1/(2 − sin t)`, `y₂ = e^{−t}` from `y(0) = (1/2, 1)`.
    fn nonlinear(t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[0] * y[0] * t.cos();
        dy[1] = -(2.0 - t.sin()) * y[0] * y[1];
    }

    fn nonlinear_jacobian(t: f64, y: &[f64], j: &mut DMatrix<f64>) -> bool {
        j[(0, 0)] = 2.0 * y[0] * t.cos();
        j[(1, 0)] = -(2.0 - t.sin()) * y[1];
        j[(1, 1)] = -(2.0 - t.sin()) * y[0];
        true
    }

    fn nonlinear_solution(t: f64) -> [f64; 2] {
        [1.0 / (2.0 - t.sin()), (-t).exp()]
    }

    /// The same system made autonomous with `y₃ = t`, so that the order is observed without the
    /// finite-difference time derivative (whose error is of relative size √ε).
    fn autonomous(_t: f64, y: &[f64], dy: &mut [f64]) {
        nonlinear(y[2], y, dy);
        dy[2] = 1.0;
    }

    fn autonomous_jacobian(_t: f64, y: &[f64], j: &mut DMatrix<f64>) -> bool {
        let t = y[2];
        nonlinear_jacobian(t, y, j);
        j[(0, 2)] = -y[0] * y[0] * t.sin();
        j[(1, 2)] = t.cos() * y[0] * y[1];
        true
    }

    /// Error at t = 1 after fixed steps of size `h`, propagating the fourth-order solution or the
    /// embedded one.
    fn fixed_step_error(h: f64, embedded: bool) -> f64 {
        let mut rodas = Rodas::new(1e-6, vec![1e-6; 3]);
        let mut stats = Stats::default();
        let mut y = [0.5, 1.0, 0.0];
        let steps = (1.0 / h).round() as usize;
        for s in 0..steps {
            let t = s as f64 * h;
            autonomous(t, &y, &mut rodas.f0);
            rodas.linearize(&autonomous, &autonomous_jacobian, t, h, &mut y, &mut stats).unwrap();
            assert!(rodas.ft.iter().all(|&d| d == 0.0));
            rodas.try_step(&autonomous, t, h, &y, &mut stats);
            y.copy_from_slice(if embedded { &rodas.y_stage } else { &rodas.y_new });
        }
        let exact = nonlinear_solution(1.0);
        (y[0] - exact[0]).abs().max((y[1] - exact[1]).abs())
    }

    #[test]
    fn observed_orders_are_four_and_three() {
        for (embedded, order) in [(false, 4.0), (true, 3.0)] {
            let errors: Vec<f64> = [0.05, 0.025, 0.0125].iter().map(|&h| fixed_step_error(h, embedded)).collect();
            for pair in errors.windows(2) {
                let observed = (pair[0] / pair[1]).log2();
                assert!((observed - order).abs() < 0.1, "order {order} expected, observed {observed} ({errors:?})");
            }
        }
    }

    /// One step far into the stiff range damps the solution of `y' = λy` to ~ R(∞) = 0.
    #[test]
    fn stiff_components_are_damped_in_one_step() {
        let lambda = -1e12;
        let mut rodas = Rodas::new(1e-6, vec![1e-6]);
        let mut stats = Stats::default();
        let mut y = [1.0];
        let f = |_t: f64, y: &[f64], dy: &mut [f64]| dy[0] = lambda * y[0];
        f(0.0, &y, &mut rodas.f0);
        rodas.linearize(&f, &jacobian::none, 0.0, 1.0, &mut y, &mut stats).unwrap();
        rodas.try_step(&f, 0.0, 1.0, &y, &mut stats);
        assert!(rodas.y_new[0].abs() < 1e-10, "y after one step of hλ = {lambda:e}: {}", rodas.y_new[0]);
    }

    #[test]
    fn error_follows_tolerance_and_the_end_is_exact() {
        let exact = nonlinear_solution(2.0);
        let mut errors = Vec::new();
        for tol in [1e-4, 1e-6, 1e-8, 1e-10] {
            let mut rodas = Rodas::new(tol, vec![tol; 2]);
            let mut y = [0.5, 1.0];
            // Several calls, as over communication steps: each must end exactly at its goal.
            for k in 0..8 {
                let (t0, t1) = (0.25 * k as f64, 0.25 * (k + 1) as f64);
                rodas.integrate(nonlinear, nonlinear_jacobian, t0, t1, &mut y).unwrap();
            }
            let error = (y[0] - exact[0]).abs().max((y[1] - exact[1]).abs());
            assert!(error < 10.0 * tol, "tol {tol:e}: error {error:e}");
            errors.push(error);
        }
        assert!(errors.windows(2).all(|e| e[1] < e[0]), "{errors:?}");
    }

    #[test]
    fn finite_differences_replace_a_missing_jacobian() {
        let exact = nonlinear_solution(2.0);
        let mut rodas = Rodas::new(1e-8, vec![1e-8; 2]);
        let mut y = [0.5, 1.0];
        let stats = rodas.integrate(nonlinear, jacobian::none, 0.0, 2.0, &mut y).unwrap();
        assert!(!rodas.jacobian_is_analytic());
        assert!((y[0] - exact[0]).abs() < 1e-7 && (y[1] - exact[1]).abs() < 1e-7, "{y:?} vs {exact:?}");
        // n = 2 difference evaluations and one in time per Jacobian.
        assert!(stats.evaluations >= 6 * stats.accepted + 3 * stats.jacobians, "{stats:?}");
        assert_eq!(stats.jacobians, stats.accepted, "one Jacobian per accepted step: {stats:?}");
        assert_eq!(stats.decompositions, stats.accepted + stats.rejected, "{stats:?}");
    }

    #[test]
    fn blow_up_is_reported_with_the_last_good_time() {
        // ẏ = y², y(0) = 1 has y = 1/(1 − t): singular at t = 1.
        let f = |_t: f64, y: &[f64], dy: &mut [f64]| dy[0] = y[0] * y[0];
        let mut rodas = Rodas::new(1e-8, vec![1e-8]);
        let mut y = [1.0];
        let err = rodas.integrate(f, jacobian::none, 0.0, 2.0, &mut y).unwrap_err();
        let t = err.time();
        assert!(t > 0.99 && t < 1.001, "{err:?}");
        assert!(y[0].is_finite() && y[0] > 1e3, "state left at {}", y[0]);
    }

    /// The continuous extension inside every step of the harmonic oscillator matches the
    /// analytic solution at eleven points per step to within a small multiple of the tolerance
    /// (a wrong coefficient would leave an error of the order of the step's change in the state).
    #[test]
    fn dense_output_follows_the_analytic_solution() {
        let w = 2.0;
        let f = |_t: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[1];
            dy[1] = -w * w * y[0];
        };
        for tol in [1e-5, 1e-8] {
            let mut rodas = Rodas::new(tol, vec![tol; 2]);
            let mut y = [1.0, 0.0];
            let (mut worst, mut steps, mut t_end): (f64, usize, f64) = (0.0, 0, 0.0);
            while t_end < 5.0 {
                let (_, halt) = rodas.integrate_observed(f, jacobian::none, t_end, 5.0, &mut y, |_, _| true).unwrap();
                let Halt::Observed(t1) = halt else { panic!("every step is observed: {halt:?}") };
                steps += 1;
                let mut out = [0.0; 2];
                for j in 0..=10 {
                    let t = t_end + (t1 - t_end) * j as f64 / 10.0;
                    rodas.dense_output(t, &mut out);
                    worst = worst.max((out[0] - (w * t).cos()).abs()).max((out[1] + w * (w * t).sin()).abs() / w);
                }
                t_end = t1;
            }
            assert!(steps > 10, "tol {tol}: {steps} steps");
            assert!(worst < 100.0 * tol, "tol {tol}: dense output off by {worst:e}");
        }
    }

    #[test]
    fn nan_derivative_is_reported() {
        let f = |t: f64, _y: &[f64], dy: &mut [f64]| dy[0] = if t > 0.5 { f64::NAN } else { 1.0 };
        let mut rodas = Rodas::new(1e-8, vec![1e-8]);
        let mut y = [0.0];
        let err = rodas.integrate(f, jacobian::none, 0.0, 1.0, &mut y).unwrap_err();
        assert!(matches!(err, SolverError::NonFinite { .. }), "{err:?}");
        assert!(err.time() <= 0.5 + 1e-12 && (y[0] - err.time()).abs() < 1e-9, "{err:?}, y = {}", y[0]);
    }

    #[test]
    fn nan_jacobian_is_reported() {
        let f = |_t: f64, y: &[f64], dy: &mut [f64]| dy[0] = -y[0];
        let jac = |t: f64, _y: &[f64], j: &mut DMatrix<f64>| {
            j[(0, 0)] = if t > 0.5 { f64::NAN } else { -1.0 };
            true
        };
        let mut rodas = Rodas::new(1e-8, vec![1e-8]);
        let mut y = [1.0];
        let err = rodas.integrate(f, jac, 0.0, 1.0, &mut y).unwrap_err();
        assert!(matches!(err, SolverError::NonFinite { .. }), "{err:?}");
        // The Jacobian is evaluated where an accepted step begins: the first such point past 0.5.
        assert!(err.time() > 0.5 && err.time() < 0.75, "{err:?}");
        assert!((y[0] - (-err.time()).exp()).abs() < 1e-7);
    }

    #[test]
    fn step_limit_is_reported() {
        let f = |t: f64, _y: &[f64], dy: &mut [f64]| dy[0] = (100.0 * t).cos();
        let mut rodas = Rodas::new(1e-10, vec![1e-10]);
        rodas.max_steps = 20;
        let mut y = [0.0];
        let err = rodas.integrate(f, jacobian::none, 0.0, 10.0, &mut y).unwrap_err();
        assert!(matches!(err, SolverError::TooManySteps { steps: 20, .. }), "{err:?}");
        assert!((y[0] - (100.0 * err.time()).sin() / 100.0).abs() < 1e-8);
    }
}
