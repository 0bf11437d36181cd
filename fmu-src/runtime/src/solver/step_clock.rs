//! The step clock of the exact stepper: which step length it integrates when a host keeps time
//! on a grid, so that its exponentials are reused for steps that differ only by rounding.
//!
//! Hosts that keep time on a grid — libcosim, `cosim` and `fmu simulate` with
//! `t_k = (t₀ + k·h) ns / 10⁹`, fmpy-style hosts with `t_k = k·h` in floating point — pass
//! `h_k = t_{k+1} − t_k`, which differs from the nominal step by the rounding of the two times:
//! `|h_k − h| ≤ ulp(t_k)/2 + ulp(t_{k+1})/2` (the difference of two close floats is exact). At
//! `t = 60 s` that is `7·10⁻¹⁵ s`, `10⁻¹¹` of a 1 ms step: far below what the time stamps
//! themselves resolve, yet comparing `h` bit for bit would recompute `e^{A·h}` in most steps.
//!
//! So the stepper integrates a *reference* step `r` (the length its `Φ` and `Γ` belong to)
//! whenever that keeps its state within the host's rounding of time, and keeps account
//! ([`StepClock`]): the state is the exact solution at `t_FMU − lag`, where
//! `lag = Σ (h_k − r)` over the steps integrated with `r`. A step `h` from `t₀` reuses `r` when
//! the lag after it stays within
//!
//! `|lag + h − r| ≤ 4·(ulp(max(|t₀|, |t₀ + h|)) + ulp(h))` ([`reuse_bound`]),
//!
//! a few units in the last place of the times involved, i.e. the state is never further from the
//! FMU's time than the time's own representation resolves (plus a few ulp of `h`, the rounding
//! of the step itself). The error this allows in the state is `‖ẋ‖·|lag|`, exactly the error of
//! reading the time stamp `t` a few ulp off, which the host's `t` already carries. On a grid,
//! `Σ h_k` telescopes to `t_N − t₀`, so the lag does not grow with the number of steps except
//! through `r`'s own deviation from the nominal step; when the lag would leave the bound, one
//! *correction* step integrates `h + lag` (the state catches up with the FMU's time, the lag is
//! 0) and the reference becomes the mean step seen so far, `r + lag/n` over the `n` steps of
//! `r`, which is closer to the nominal step the longer the window was: a grid run recomputes its
//! exponential a logarithmic number of times (from `t₀ = 1000 s`, 9 times in 60 000 steps of
//! 1 ms: `grid_steps_far_from_zero_stay_within_the_bound`). The FMU's time still advances by exactly the `h` the host gave; only the matrix is
//! reused. The harmonic solution does not depend on the step; its phase advances by the step
//! integrated, so the whole state is the exact solution at its own time. With a constant `h`
//! the reference is `h` and the lag 0: the same bits as comparing `h` exactly. The clock is part
//! of an FMU state (so a restored run makes the same choices and continues bitwise).
//!
//! This module owns the criterion ([`reuse_bound`]) and the bookkeeping ([`StepClock`]); the
//! exponentials and their caches are [`super::exact`]'s.

/// The spacing of the floats at `|x|` (the distance to the next larger magnitude); 0 for a
/// non-finite `x`, so that no step is reused on it.
fn ulp(x: f64) -> f64 {
    let x = x.abs();
    if x.is_finite() {
        f64::from_bits(x.to_bits() + 1) - x
    } else {
        0.0
    }
}

/// How far, in seconds, the state may lag the FMU's time after a step of `h` from `t0` (see the
/// module documentation).
pub fn reuse_bound(t0: f64, h: f64) -> f64 {
    4.0 * (ulp(t0.abs().max((t0 + h).abs())) + ulp(h))
}

/// Which step length the exact stepper integrates (see the module documentation). Part of an
/// FMU state.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepClock {
    /// The step whose `Φ` and `Γ` are reused.
    pub reference: Option<f64>,
    /// `Σ (h_k − reference)` over the steps integrated with the reference: the state is the
    /// solution at the FMU's time minus `lag`.
    pub lag: f64,
    /// Steps integrated with the reference since it was chosen.
    pub reused: u64,
}

impl StepClock {
    /// The length to integrate for a host step `h` from `t0`, and the clock after that step.
    #[inline]
    pub(crate) fn plan(&self, h: f64, t0: f64) -> (f64, StepClock) {
        // The reference step itself with no lag (a host stepping with a constant `h`): what the
        // first case below gives, without computing its bound.
        if self.reference == Some(h) && self.lag == 0.0 {
            return (h, StepClock { reused: self.reused + 1, ..*self });
        }
        let bound = reuse_bound(t0, h);
        match self.reference {
            Some(r) if (self.lag + (h - r)).abs() <= bound => {
                (r, StepClock { reference: Some(r), lag: self.lag + (h - r), reused: self.reused + 1 })
            }
            Some(r) if self.lag != 0.0 && self.lag.abs() <= 0.5 * h => {
                // Correction: the state catches up with the FMU's time; the next reference is
                // the mean step of the steps just integrated with `r`.
                let mean = if self.reused > 0 { r + self.lag / self.reused as f64 } else { h };
                (h + self.lag, StepClock { reference: Some(mean), lag: 0.0, reused: 0 })
            }
            Some(_) if self.lag != 0.0 => (h, *self), // a step too short to correct the lag in
            _ => (h, StepClock { reference: Some(h), lag: 0.0, reused: 0 }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Harmonic, LinearForm};
    use crate::solver::exact::ExactStepper;
    use nalgebra::{DMatrix, DVector};

    /// A damped oscillator `ÿ + 2ζω₀ẏ + ω₀²y = F·sin(Ωt)` with the forcing's phase as third state.
    fn oscillator(zeta: f64, w0: f64, force: f64, frequency: f64) -> LinearForm {
        LinearForm {
            a: DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, -w0 * w0, -2.0 * zeta * w0, 0.0, 0.0, 0.0, 0.0]),
            b: DVector::from_vec(vec![0.0, 0.0, frequency]),
            harmonic: Some(Harmonic { g: DVector::from_vec(vec![0.0, force, 0.0]), frequency, phase_state: 2, phase_factor: 1.0 }),
        }
    }

    /// Steps `n` host steps of a grid from `start` (`time(k)` the host's `t_k`), returning the
    /// state, the stepper, and the largest |lag| / bound seen.
    fn run_on_grid(form: &LinearForm, time: impl Fn(u64) -> f64, n: u64) -> ([f64; 3], ExactStepper, f64) {
        let mut stepper = ExactStepper::new();
        let mut x = [0.01, 0.0, 0.0];
        let mut worst: f64 = 0.0;
        for k in 0..n {
            let (t0, t1) = (time(k), time(k + 1));
            stepper.step(form, &mut x, t1 - t0, t0).unwrap();
            worst = worst.max(stepper.clock().lag.abs() / reuse_bound(t0, t1 - t0));
        }
        (x, stepper, worst)
    }

    /// 60 s of 1 ms steps as hosts on a clock give them: from a nanosecond clock
    /// (`t_k = k·10⁶ ns / 10⁹`) and from a float grid (`t_k = k·10⁻³`), `h = t_{k+1} − t_k`, which
    /// differs from 1e-3 in its last bits in most steps. One exponential, and the state agrees
    /// with the constant-`h` run to 1e-12 of the amplitude.
    #[test]
    fn grid_steps_reuse_the_exponential() {
        let form = oscillator(0.05, 60.0, 400.0, 210.0);
        let h = 1e-3;
        let mut reference = ExactStepper::new();
        let mut x_constant = [0.01, 0.0, 0.0];
        let mut t = 0.0;
        let mut amplitude: f64 = 0.0;
        for _ in 0..60_000 {
            reference.step(&form, &mut x_constant, h, t).unwrap();
            t += h;
            amplitude = amplitude.max(x_constant[0].abs());
        }
        assert_eq!(reference.exponentials, 1);
        let nanoseconds = |k: u64| (k * 1_000_000) as f64 / 1e9;
        let float_grid = |k: u64| k as f64 * 1e-3;
        let bits_differ = (0..60_000u64).filter(|&k| nanoseconds(k + 1) - nanoseconds(k) != h).count();
        assert!(bits_differ > 10_000, "the grid must exercise the criterion: {bits_differ} steps differ from h");
        for (name, clock) in [("nanosecond clock", &nanoseconds as &dyn Fn(u64) -> f64), ("float grid", &float_grid)] {
            let (x, stepper, worst) = run_on_grid(&form, clock, 60_000);
            assert_eq!(stepper.exponentials, 1, "{name}: Φ must be reused");
            assert!(worst <= 1.0, "{name}: lag {worst} of its bound");
            let deviation = (x[0] - x_constant[0]).abs().max((x[1] - x_constant[1]).abs() / 210.0);
            assert!(deviation <= 1e-12 * amplitude, "{name}: {deviation:e} of amplitude {amplitude:e}");
        }
    }

    /// Far from t = 0 the first grid step is itself a few ulp of t off the nominal step, so the
    /// lag grows; correction steps keep it within its bound and the reference converges to the
    /// nominal step: few exponentials, and the state within `‖ẋ‖·bound` of the constant-`h` run.
    #[test]
    fn grid_steps_far_from_zero_stay_within_the_bound() {
        let form = oscillator(0.05, 60.0, 400.0, 210.0);
        let start_ns: u64 = 1_000_000_000_000; // t = 1000 s
        let nanoseconds = |k: u64| (start_ns + k * 1_000_000) as f64 / 1e9;
        let (x, stepper, worst) = run_on_grid(&form, nanoseconds, 60_000);
        assert!(worst <= 1.0, "lag {worst} of its bound");
        assert!(stepper.exponentials <= 12, "{} exponentials in 60 000 steps", stepper.exponentials);
        let mut reference = ExactStepper::new();
        let mut x_constant = [0.01, 0.0, 0.0];
        let mut speed: f64 = 0.0;
        for k in 0..60_000 {
            reference.step(&form, &mut x_constant, 1e-3, nanoseconds(k)).unwrap();
            speed = speed.max(x_constant[1].abs());
        }
        // The constant run integrates 60 000·fl(1e-3) s, the grid run 60 s − lag: they differ by
        // 60 000·|fl(1e-3) − 1e-3| + |lag|.
        let time_difference = 60_000.0 * 2.1e-20 + reuse_bound(1060.0, 1e-3);
        let deviation = (x[0] - x_constant[0]).abs();
        assert!(deviation <= speed * time_difference + 1e-12 * 0.01, "{deviation:e} vs {:e}", speed * time_difference);
    }

    /// A step that is not the grid's (a short last step, an event's sub-interval) corrects the
    /// lag: it integrates `h + lag`, so the state catches up with the FMU's time, and the next
    /// reference is the mean step seen. A step too short for that is integrated as given, the
    /// lag carried over it.
    #[test]
    fn a_different_step_corrects_the_lag() {
        let form = oscillator(0.1, 2.0, 0.0, 1.0);
        let lagging = StepClock { reference: Some(0.1), lag: 3e-15, reused: 3 };
        let mut stepper = ExactStepper::new();
        stepper.set_clock(lagging);
        let mut x = [1.0, 0.0, 0.0];
        stepper.step(&form, &mut x, 0.3, 5.0).unwrap();
        assert_eq!(stepper.clock(), StepClock { reference: Some(0.1 + 1e-15), lag: 0.0, reused: 0 });
        let mut y = [1.0, 0.0, 0.0];
        ExactStepper::new().step(&form, &mut y, 0.3 + 3e-15, 5.0).unwrap();
        assert_eq!(x, y, "the correction step integrates h + lag");

        stepper.set_clock(lagging);
        let mut x = [1.0, 0.0, 0.0];
        stepper.step(&form, &mut x, 1e-15, 5.0).unwrap();
        assert_eq!(stepper.clock(), lagging, "too short to correct in: the lag is kept");
        let mut y = [1.0, 0.0, 0.0];
        let mut fresh = ExactStepper::new();
        fresh.set_last_form(&form); // the same (cached-matrix) path as `stepper`'s second step
        fresh.step(&form, &mut y, 1e-15, 5.0).unwrap();
        assert_eq!(x, y);
        // A failed step leaves the clock alone.
        let mut x = [f64::MAX, f64::MAX, 0.0];
        assert!(stepper.step(&form, &mut x, 0.1, 5.0).is_err());
        assert_eq!(stepper.clock(), lagging);
    }
}
