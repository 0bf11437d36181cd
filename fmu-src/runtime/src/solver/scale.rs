//! The error scale of the error-controlled integrators: the absolute tolerance of each state.
//!
//! Both [`super::dopri5`] and [`super::rodas`] accept a step when the weighted RMS norm of its
//! error estimate, `√(mean((eᵢ / (atolᵢ + rtol·max(|yᵢ|, |y₁ᵢ|)))²))`, is at most 1. The relative
//! term alone fails where a state passes through zero, so `atolᵢ` sets the magnitude below which
//! component i is measured absolutely: `atolᵢ = rtol · sᵢ` with `sᵢ` the state's *scale*.
//!
//! **The rule.** For a state whose variable declares a `nominal`, `sᵢ = |nominal|`, fixed for
//! the run — the convention of FMI importers and Modelica tools (absolute tolerance = relative
//! tolerance × nominal), so that an FMU integrates itself as an importer would integrate it.
//! For a state without one, the scale is the largest magnitude the state has had in the run,
//! with a floor:
//!
//! `sᵢ = max(|xᵢ(t₀)|, max over accepted steps and communication points of |xᵢ|, FLOOR)`.
//!
//! - The *start value* gives a state that starts away from zero (a static deflection, a
//!   temperature, a pressure) its scale from the first step.
//! - The *running magnitude* gives an oscillating or growing state its scale once it has
//!   moved: a deflection of 0.1 mm gets `atol = rtol · 1e-4 m` after its first swing, where the
//!   FMI default nominal 1 would give `rtol · 1 m`, ten thousand times its amplitude — and
//!   errors of up to 4e-4 of its range at `rtol = 1e-6`, against 2e-6 with the running scale
//!   (the pad isolator of `examples/PadIsolator.mo`: `tests/nominal.rs`, docs/numerics.md).
//! - The scale never shrinks, so a state that swings through zero keeps the scale of its
//!   swing, and the control of a step depends on nothing that comes after it.
//! - The *floor* ([`FLOOR`]) keeps a state that starts at zero from being measured purely
//!   relatively, where the error bound `rtol·|x|` vanishes with `x`: the first steps would shrink
//!   towards the rounding of `t`, and a state that stays at zero up to rounding noise (a
//!   velocity that cancels to 1e-20) would have its noise controlled. Below the floor a state is
//!   treated as zero: at `rtol = 1e-6` the absolute error allowed is 1e-12 (in the state's
//!   unit), far below the resolution anyone reads but far above the rounding of an `f` whose
//!   terms are below 1e3 in SI units.
//!
//! The other codes a reader may know do this differently: CVODE and DASSL take a user's
//! absolute tolerance vector; fmpy (Model Exchange with CVode) builds it as the relative
//! tolerance times `fmi2GetNominalsOfContinuousStates`, 1 for an undeclared nominal, and
//! Modelica tools scale by `nominal` likewise; Hairer's DOPRI5 and RADAU5 and MATLAB's `ode45`
//! use `atol + rtol·max(|y₀|, |y₁|)` over one step only, which is what the relative term here
//! is. The running magnitude is the part the FMU adds, because its importer cannot know the
//! scale of a state the model does not declare.
//!
//! **Determinism.** The scale is held in the integrators' `atol` vectors, which are part of
//! an FMU state (`fmu_state::format` writes them), and which components follow their
//! magnitude is a function of the model's interface ([`follows_magnitude`]), so a restored state
//! continues bitwise. The two integrators of an instance are brought to the same scale, and to
//! the magnitudes of the states at the communication points passed since (`share`), whenever
//! one of them is about to integrate and whenever an FMU state is taken (`Peak`), so a switch
//! from one to the other changes nothing.

use crate::variables::{ModelInfo, Type};

/// Below this magnitude (in the state's unit) a state without a `nominal` counts as zero for the
/// error control; see the module documentation.
pub const FLOOR: f64 = 1e-6;

/// The declared `nominal` of each continuous state, `None` where the variable declares none.
pub fn declared_nominals(info: &ModelInfo) -> Vec<Option<f64>> {
    info.states
        .iter()
        .map(|&vr| match info.real(vr).map(|v| v.ty) {
            Some(Type::Real { nominal: Some(n), .. }) => Some(n.abs()),
            _ => None,
        })
        .collect()
}

/// Whether each state's scale follows its running magnitude (it declares no `nominal`).
pub fn follows_magnitude(info: &ModelInfo) -> Vec<bool> {
    declared_nominals(info).iter().map(Option::is_none).collect()
}

/// The absolute tolerances at the start of a run from the state `x0` at the start time: the rule
/// of the module documentation before the first step.
pub fn initial_tolerances(rtol: f64, nominals: &[Option<f64>], x0: &[f64]) -> Vec<f64> {
    nominals.iter().zip(x0).map(|(nominal, x)| rtol * nominal.unwrap_or_else(|| x.abs().max(FLOOR))).collect()
}

/// Raises the absolute tolerance of every component that follows its magnitude to `rtol·|yᵢ|`
/// where that is larger. Returns whether any changed.
pub(crate) fn follow(atol: &mut [f64], follows: &[bool], rtol: f64, y: &[f64]) -> bool {
    let mut changed = false;
    for ((a, &on), &v) in atol.iter_mut().zip(follows).zip(y) {
        let wanted = rtol * v.abs();
        // `wanted > *a` is false for a NaN, so a failed trial never spoils the scale.
        if on && wanted > *a {
            *a = wanted;
            changed = true;
        }
    }
    changed
}

/// Brings the two integrators of an instance to the larger of their scales and that of the
/// state `x` (after a communication step, whichever integrator — or the exact stepper — took it).
/// Allocates nothing, and returns at once when no state follows its magnitude (every state
/// declares a nominal), so the exact stepper's hot path pays a scan of `n` flags.
pub(crate) fn share(dopri5: &mut super::dopri5::Dopri5, rodas: &mut super::rodas::Rodas, x: &[f64]) {
    if !dopri5.follows.contains(&true) && !rodas.follows.contains(&true) {
        return;
    }
    dopri5.follow_magnitude(x);
    rodas.follow_magnitude(x);
    dopri5.follow_tolerances(&rodas.atol);
    rodas.follow_tolerances(&dopri5.atol);
}

/// The largest magnitude of each state at the communication points since the integrators'
/// scales were last raised by [`share`]. A run of exact steps needs no error scale, so the
/// instance keeps only this maximum per state after each of them and raises both integrators'
/// scales by it when one of them is about to integrate or an FMU state is taken
/// ([`Peak::settle`]). The bits are those of raising them after every step:
/// `rtol·max|xᵢ| = max(rtol·|xᵢ|)`, since rounding is monotone.
#[derive(Debug, Clone, Default)]
pub(crate) struct Peak {
    magnitude: Vec<f64>,
    pending: bool,
    /// No state follows its magnitude (every one declares a `nominal`): nothing to record.
    fixed: bool,
}

impl Peak {
    /// A peak for integrators whose components follow their magnitude where `follows` says.
    pub(crate) fn new(follows: &[bool]) -> Peak {
        Peak { magnitude: vec![0.0; follows.len()], pending: false, fixed: !follows.contains(&true) }
    }

    /// Records the state at a communication point.
    #[inline(always)] // on every step's path
    pub(crate) fn observe(&mut self, x: &[f64]) {
        if self.fixed {
            return;
        }
        if self.magnitude.len() != x.len() {
            self.magnitude = vec![0.0; x.len()];
        }
        let peak = &mut self.magnitude[..x.len()];
        for i in 0..x.len() {
            let a = x[i].abs();
            // A select the compiler makes one `maxpd` per two states; false for NaN, as in `follow`.
            peak[i] = if a > peak[i] { a } else { peak[i] };
        }
        self.pending = true;
    }

    /// Raises both integrators' scales by the magnitudes recorded, and forgets them.
    pub(crate) fn settle(&mut self, dopri5: &mut super::dopri5::Dopri5, rodas: &mut super::rodas::Rodas) {
        if self.pending {
            share(dopri5, rodas, &self.magnitude);
            self.clear();
        }
    }

    /// Forgets the magnitudes recorded (new integrators, or integrators restored from an FMU
    /// state, whose scales already hold their history).
    pub(crate) fn clear(&mut self) {
        self.magnitude.fill(0.0);
        self.pending = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::dopri5::Dopri5;
    use crate::solver::rodas::Rodas;

    /// A forced, lightly damped oscillator of amplitude about `a`, starting at rest at zero:
    /// `ÿ + 2ζω·ẏ + ω²·y = a·ω²·sin(Ω·t)` with ω = 60, ζ = 0.03, Ω = 75 rad/s.
    fn oscillator(a: f64) -> impl Fn(f64, &[f64], &mut [f64]) {
        move |t, y, dy| {
            let (w, zeta, forcing) = (60.0_f64, 0.03, 75.0_f64);
            dy[0] = y[1];
            dy[1] = a * w * w * (forcing * t).sin() - 2.0 * zeta * w * y[1] - w * w * y[0];
        }
    }

    /// The oscillator's exact solution from rest (steady response plus the free one that
    /// cancels it at t = 0).
    fn exact(a: f64, t: f64) -> f64 {
        let (w, zeta, forcing) = (60.0_f64, 0.03_f64, 75.0_f64);
        // Steady state y = P sin(Ωt) + Q cos(Ωt).
        let (re, im) = (w * w - forcing * forcing, 2.0 * zeta * w * forcing);
        let den = re * re + im * im;
        let (p, q) = (a * w * w * re / den, -a * w * w * im / den);
        // Free response e^{-ζωt}(C cos(ω_d t) + D sin(ω_d t)) with y(0) = ẏ(0) = 0.
        let wd = w * (1.0 - zeta * zeta).sqrt();
        let c = -q;
        let d = (-p * forcing + zeta * w * c) / wd;
        p * (forcing * t).sin() + q * (forcing * t).cos() + (-zeta * w * t).exp() * (c * (wd * t).cos() + d * (wd * t).sin())
    }

    /// Runs the oscillator on 20 ms communication steps to 2 s; the largest error of y relative
    /// to its range, and the accepted steps.
    fn run(mut dopri5: Dopri5, a: f64, follows: &[bool]) -> (f64, usize) {
        let f = oscillator(a);
        let mut y = [0.0, 0.0];
        let (mut error, mut lo, mut hi, mut steps) = (0.0_f64, 0.0_f64, 0.0_f64, 0);
        for k in 0..100 {
            let (t0, t1) = (k as f64 * 0.02, (k + 1) as f64 * 0.02);
            steps += dopri5.integrate(&f, t0, t1, &mut y).unwrap().accepted;
            follow(&mut dopri5.atol, follows, dopri5.rtol, &y);
            let reference = exact(a, t1);
            error = error.max((y[0] - reference).abs());
            (lo, hi) = (lo.min(reference), hi.max(reference));
        }
        (error / (hi - lo), steps)
    }

    #[test]
    fn the_analytic_reference_solves_the_oscillator() {
        // Residual of the equation by central differences of the closed form.
        let (a, h) = (1e-4, 1e-4);
        for t in [0.1, 0.7, 1.9] {
            let y = |t: f64| exact(a, t);
            let (yd, ydd) = ((y(t + h) - y(t - h)) / (2.0 * h), (y(t + h) - 2.0 * y(t) + y(t - h)) / (h * h));
            let mut dy = [0.0; 2];
            oscillator(a)(t, &[y(t), yd], &mut dy);
            // The central difference is exact to h²/12·y⁗ ≈ 5e-6 here; a wrong constant of the
            // closed form would leave a residual of the order of a·ω² = 0.36.
            assert!((ydd - dy[1]).abs() < 1e-4 * a * 3600.0, "t = {t}: ÿ {ydd} against {}", dy[1]);
        }
        let h = 1e-7;
        assert!(exact(a, 0.0).abs() < 1e-20 && (exact(a, h) - exact(a, -h)).abs() / (2.0 * h) < 1e-9 * a);
    }

    #[test]
    fn a_small_state_without_nominal_is_integrated_to_its_own_scale() {
        let (rtol, a) = (1e-6, 1e-4);
        let nominals = [None, None];
        let follows = [true, true];
        let mut dopri5 = Dopri5::new(rtol, initial_tolerances(rtol, &nominals, &[0.0, 0.0]));
        dopri5.follows = follows.to_vec();
        let (scaled, _) = run(dopri5, a, &follows);
        // The FMI default: nominal 1 for both states, fixed.
        let (unscaled, _) = run(Dopri5::new(rtol, vec![rtol; 2]), a, &[false, false]);
        println!("0.1 mm oscillator at rtol 1e-6: error / range {scaled:.3e} (running scale), {unscaled:.3e} (nominal 1)");
        assert!(scaled <= 1e-5, "running scale: error {scaled:e} of the range");
        assert!(unscaled > 30.0 * scaled, "nominal 1: error {unscaled:e} of the range, running scale {scaled:e}");
    }

    #[test]
    fn rodas_follows_the_same_scale() {
        // The oscillator through Rodas with finite-difference Jacobians, whose increments follow
        // the scale too.
        let (rtol, a) = (1e-6, 1e-4);
        let run = |mut rodas: Rodas| {
            let f = oscillator(a);
            let no_jacobian = |_: f64, _: &[f64], _: &mut nalgebra::DMatrix<f64>| false;
            let mut y = [0.0, 0.0];
            let (mut error, mut lo, mut hi) = (0.0_f64, 0.0_f64, 0.0_f64);
            for k in 0..100 {
                let (t0, t1) = (k as f64 * 0.02, (k + 1) as f64 * 0.02);
                rodas.integrate(&f, no_jacobian, t0, t1, &mut y).unwrap();
                let reference = exact(a, t1);
                error = error.max((y[0] - reference).abs());
                (lo, hi) = (lo.min(reference), hi.max(reference));
            }
            error / (hi - lo)
        };
        let mut rodas = Rodas::new(rtol, initial_tolerances(rtol, &[None, None], &[0.0, 0.0]));
        rodas.follows = vec![true; 2];
        let scaled = run(rodas);
        let unscaled = run(Rodas::new(rtol, vec![rtol; 2]));
        println!("0.1 mm oscillator through Rodas at rtol 1e-6: error / range {scaled:.3e} (running scale), {unscaled:.3e} (nominal 1)");
        assert!(scaled <= 1e-5, "running scale: error {scaled:e} of the range");
        assert!(unscaled > 30.0 * scaled, "nominal 1: error {unscaled:e}, running scale {scaled:e}");
    }

    #[test]
    fn the_error_is_independent_of_the_unit_the_state_is_written_in() {
        // The same oscillator in metres and in micrometres: with the running scale the relative
        // errors agree closely, as they would with a nominal declared in each unit.
        let rtol = 1e-6;
        let errors: Vec<f64> = [1e-4, 1e2]
            .iter()
            .map(|&a| {
                let mut dopri5 = Dopri5::new(rtol, initial_tolerances(rtol, &[None, None], &[0.0, 0.0]));
                dopri5.follows = vec![true; 2];
                run(dopri5, a, &[true, true]).0
            })
            .collect();
        println!("error / range in m and in µm: {errors:?}");
        assert!(errors[0] <= 1e-5 && errors[1] <= 1e-5, "{errors:?}");
        assert!(errors[0] / errors[1] < 3.0 && errors[1] / errors[0] < 3.0, "{errors:?}");
    }

    #[test]
    fn the_floor_keeps_a_state_starting_at_zero_cheap() {
        // A state that starts at zero and grows to 1: with the floor it costs few steps more
        // than with a declared nominal of 1.
        let rtol = 1e-6;
        let f = |t: f64, _: &[f64], dy: &mut [f64]| dy[0] = (3.0 * t).cos() * 3.0;
        let steps = |atol: Vec<f64>, follows: bool| {
            let mut d = Dopri5::new(rtol, atol);
            d.follows = vec![follows];
            let mut y = [0.0];
            let stats = d.integrate(f, 0.0, 2.0, &mut y).unwrap();
            assert!((y[0] - 6.0_f64.sin()).abs() < 1e-5, "{}", y[0]);
            stats.accepted + stats.rejected
        };
        let declared = steps(vec![rtol], false);
        let floor = steps(initial_tolerances(rtol, &[None], &[0.0]), true);
        println!("a state from 0 to 1: {floor} steps with the floor, {declared} with nominal 1");
        assert!(floor <= declared + 40, "floor: {floor} steps, nominal 1: {declared}");
        // A state that stays at zero costs nothing: its error estimate is zero (with no floor it
        // would be 0/0). The RMS norm averages over one more component, hence `<=`.
        let g = |_: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[1];
            dy[1] = -y[0];
            if let Some(d) = dy.get_mut(2) {
                *d = 0.0;
            }
        };
        let run = |n: usize| {
            let mut d = Dopri5::new(rtol, initial_tolerances(rtol, &vec![None; n], &[1.0, 0.0, 0.0][..n]));
            d.follows = vec![true; n];
            let mut y = [1.0, 0.0, 0.0];
            d.integrate(g, 0.0, 10.0, &mut y[..n]).unwrap().accepted
        };
        assert!(run(3) <= run(2), "{} steps with a zero state, {} without", run(3), run(2));
    }

    #[test]
    fn rounding_noise_at_zero_is_below_the_floor() {
        // A third state whose derivative is zero up to rounding (terms of 1e3 that cancel): with
        // the floor it costs no extra steps; with a scale of almost nothing its noise would be
        // controlled.
        let rtol = 1e-6;
        let g = |t: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[1];
            dy[1] = -y[0];
            if let Some(d) = dy.get_mut(2) {
                let big = 1e3 * (7.0 * t).sin();
                *d = (y[0] + big) - big - y[0];
            }
        };
        // Steps to t = 10 with the noisy state's scale at `floor`; an error stops the count.
        let steps = |n: usize, floor: f64| {
            let mut atol = initial_tolerances(rtol, &vec![None; n], &[1.0, 0.0, 0.0][..n]);
            if n == 3 {
                atol[2] = rtol * floor;
            }
            let mut d = Dopri5::new(rtol, atol);
            d.follows = vec![true; n];
            d.max_steps = 100_000;
            let mut y = [1.0, 0.0, 0.0];
            d.integrate(g, 0.0, 10.0, &mut y[..n]).map(|s| s.accepted + s.rejected)
        };
        let (clean, noisy) = (steps(2, FLOOR).unwrap(), steps(3, FLOOR).unwrap());
        let tiny = steps(3, 1e-30);
        println!("oscillator: {clean} steps; with a noisy zero state: {noisy} (floor {FLOOR:e}), {tiny:?} (floor 1e-30)");
        assert!(noisy <= clean + 2, "{noisy} steps with the noisy state, {clean} without");
        assert!(tiny.is_err() || tiny.unwrap() > 2 * clean, "a scale of 1e-30 was expected to control the noise: {tiny:?}");
    }

    #[test]
    fn a_declared_nominal_is_kept_and_the_scale_never_shrinks() {
        let rtol = 1e-6;
        let nominals = [Some(1e-3), None];
        let mut atol = initial_tolerances(rtol, &nominals, &[5.0, 2.0]);
        assert_eq!(atol, vec![rtol * 1e-3, rtol * 2.0]);
        let follows = [false, true];
        assert!(follow(&mut atol, &follows, rtol, &[10.0, 3.0]));
        assert_eq!(atol, vec![rtol * 1e-3, rtol * 3.0]);
        assert!(!follow(&mut atol, &follows, rtol, &[0.0, -1.0]));
        assert!(!follow(&mut atol, &follows, rtol, &[f64::NAN, f64::NAN]));
        assert_eq!(atol, vec![rtol * 1e-3, rtol * 3.0]);
    }

    #[test]
    fn the_integrators_share_one_scale() {
        let rtol = 1e-6;
        let mut d = Dopri5::new(rtol, vec![rtol * FLOOR; 2]);
        let mut r = Rodas::new(rtol, vec![rtol * FLOOR; 2]);
        d.follows = vec![true, false];
        r.follows = vec![true, false];
        d.follow_magnitude(&[4.0, 4.0]);
        share(&mut d, &mut r, &[1.0, 9.0]);
        assert_eq!(d.atol, vec![rtol * 4.0, rtol * FLOOR]);
        assert_eq!(r.atol, d.atol);
    }

    #[test]
    fn a_settled_peak_gives_the_scales_of_sharing_every_step() {
        let rtol = 1.3e-7; // not a power of two: products round
        let states: Vec<[f64; 3]> = (0..50).map(|k| {
            let t = k as f64 * 0.37;
            [t.sin() * 1e-3, -t * 7.1, (3.0 * t).cos() + 0.1]
        }).collect();
        let new = || {
            let mut d = Dopri5::new(rtol, vec![rtol * FLOOR; 3]);
            let mut r = Rodas::new(rtol, vec![rtol * FLOOR; 3]);
            d.follows = vec![true, true, false];
            r.follows = d.follows.clone();
            (d, r)
        };
        let (mut d_each, mut r_each) = new();
        let (mut d_peak, mut r_peak) = new();
        let mut peak = Peak::default();
        for x in &states {
            share(&mut d_each, &mut r_each, x);
            peak.observe(x);
        }
        assert_eq!(d_peak.atol, vec![rtol * FLOOR; 3], "nothing raised before settling");
        peak.settle(&mut d_peak, &mut r_peak);
        assert_eq!(d_peak.atol, d_each.atol);
        assert_eq!(r_peak.atol, r_each.atol);
        assert_eq!(d_peak.atol[1], rtol * states[49][1].abs(), "the largest magnitude");
        // Settled: a second settle changes nothing, and a cleared peak raises nothing.
        peak.settle(&mut d_peak, &mut r_peak);
        assert_eq!(d_peak.atol, d_each.atol);
        peak.observe(&[1e3, 1e3, 1e3]);
        peak.clear();
        peak.settle(&mut d_peak, &mut r_peak);
        assert_eq!(d_peak.atol, d_each.atol);
        // Every state with a nominal: nothing is recorded, nothing raised.
        let mut fixed = Peak::new(&[false, false, false]);
        fixed.observe(&[1e3, 1e3, 1e3]);
        fixed.settle(&mut d_peak, &mut r_peak);
        assert_eq!(d_peak.atol, d_each.atol);
    }
}
