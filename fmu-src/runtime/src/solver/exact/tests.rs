//! Tests of the exact stepper against closed-form solutions and of its caches.

use super::*;
use crate::model::Harmonic;

/// Damped oscillator ÿ + 2ζω₀ẏ + ω₀²y = F/m·sin(Ωt) (+ constant), against the textbook
/// solution: steady-state amplitude F/m / √((ω₀² − Ω²)² + (2ζω₀Ω)²) plus the static part.
/// States (y, ẏ, ψ) with ψ̇ = Ω the phase of the forcing.
fn oscillator(zeta: f64, w0: f64, force: f64, constant: f64, frequency: f64) -> LinearForm {
    LinearForm {
        a: DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, -w0 * w0, -2.0 * zeta * w0, 0.0, 0.0, 0.0, 0.0]),
        b: DVector::from_vec(vec![0.0, constant, frequency]),
        harmonic: Some(Harmonic { g: DVector::from_vec(vec![0.0, force, 0.0]), frequency, phase_state: 2, phase_factor: 1.0 }),
    }
}

#[test]
fn steady_state_of_forced_damped_oscillator() {
    let (zeta, w0, f, c, w) = (0.1, 10.0, 5.0, 2.0, 7.0);
    let form = oscillator(zeta, w0, f, c, w);
    let mut stepper = ExactStepper::new();
    let mut x = [0.0, 0.0, 0.0];
    let h = 0.01;
    let mut t = 0.0;
    let mut peak: f64 = 0.0;
    while t < 30.0 - 1e-9 {
        stepper.step(&form, &mut x, h, t).unwrap();
        t += h;
        if t > 25.0 {
            peak = peak.max((x[0] - c / (w0 * w0)).abs());
        }
    }
    let amplitude = f / ((w0 * w0 - w * w).powi(2) + (2.0 * zeta * w0 * w).powi(2)).sqrt();
    assert!((peak - amplitude).abs() < 1e-3 * amplitude, "{peak} vs {amplitude}");
    assert_eq!(stepper.exponentials, 1, "Φ and Γ must be reused while A and h are unchanged");
}

/// The complete solution at one instant, from the general solution of the same equation.
#[test]
fn matches_closed_form_solution_pointwise() {
    let (zeta, w0, f, w) = (0.05, 4.0, 3.0, 2.5);
    let form = oscillator(zeta, w0, f, 0.0, w);
    let (y0, v0) = (0.3, -0.2);
    let mut x = [y0, v0, 0.0];
    ExactStepper::new().step(&form, &mut x, 1.7, 0.0).unwrap();
    // Particular: y_p = P sin Ωt + Q cos Ωt.
    let den = (w0 * w0 - w * w).powi(2) + (2.0 * zeta * w0 * w).powi(2);
    let p = f * (w0 * w0 - w * w) / den;
    let q = -f * 2.0 * zeta * w0 * w / den;
    // Homogeneous: e^{−ζω₀t}(A cos ω_d t + B sin ω_d t), fitted to the initial values.
    let wd = w0 * (1.0 - zeta * zeta).sqrt();
    let ca = y0 - q;
    let cb = (v0 - p * w + zeta * w0 * ca) / wd;
    let t: f64 = 1.7;
    let y = (-zeta * w0 * t).exp() * (ca * (wd * t).cos() + cb * (wd * t).sin())
        + p * (w * t).sin()
        + q * (w * t).cos();
    assert!((x[0] - y).abs() < 1e-12, "{} vs {y}", x[0]);
}

/// Undamped resonance: y = F/(2ω) · (sin ωt / ω − t cos ωt) from rest.
#[test]
fn undamped_resonance_uses_the_augmented_exponential() {
    let (w, f) = (3.0, 2.0);
    let form = oscillator(0.0, w, f, 0.0, w);
    let mut x = [0.0, 0.0, 0.0];
    let mut stepper = ExactStepper::new();
    stepper.step(&form, &mut x, 5.0, 0.0).unwrap();
    let t: f64 = 5.0;
    let y = f / (2.0 * w) * ((w * t).sin() / w - t * (w * t).cos());
    assert!((x[0] - y).abs() < 1e-10 * y.abs().max(1.0), "{} vs {y}", x[0]);
}

/// A ramp force on a damped oscillator, against its closed-form solution: for
/// `ÿ + 2ζω₀ẏ + ω₀²y = r·t` from rest, `y = r/ω₀²·(t − 2ζ/ω₀) + e^{−ζω₀t}(C cos ω_d t + D sin ω_d t)`
/// with `C = 2ζr/ω₀³` and `D` fitting `ẏ(0) = 0`.
#[test]
fn ramp_forcing_matches_closed_form() {
    let (zeta, w0, r) = (0.2, 3.0, 1.5);
    let form = oscillator(zeta, w0, 0.0, 0.0, 0.0);
    let b1 = DVector::from_vec(vec![0.0, r, 0.0]);
    let mut x = [0.0, 0.0, 0.0];
    let t: f64 = 2.3;
    ExactStepper::new().step_with_ramp(&form, &b1, &mut x, t, 0.0).unwrap();
    let wd = w0 * (1.0 - zeta * zeta).sqrt();
    let c = 2.0 * zeta * r / w0.powi(3);
    // ẏ(0) = r/ω₀² − ζω₀C + ω_d D = 0.
    let d = (zeta * w0 * c - r / (w0 * w0)) / wd;
    let y = r / (w0 * w0) * (t - 2.0 * zeta / w0) + (-zeta * w0 * t).exp() * (c * (wd * t).cos() + d * (wd * t).sin());
    assert!((x[0] - y).abs() < 1e-12, "{} vs {y}", x[0]);
}

#[test]
fn caches_follow_the_matrix_and_the_step() {
    let mut stepper = ExactStepper::new();
    let mut x = [1.0, 0.0, 0.0];
    let form = oscillator(0.1, 2.0, 0.0, 0.0, 1.0);
    stepper.step(&form, &mut x, 0.1, 0.0).unwrap();
    stepper.step(&form, &mut x, 0.1, 0.1).unwrap();
    assert_eq!(stepper.exponentials, 1);
    stepper.step(&form, &mut x, 0.2, 0.2).unwrap();
    assert_eq!(stepper.exponentials, 2);
    // A new A: the step applies the exponential to the state instead of forming it...
    let stiffer = oscillator(0.1, 3.0, 0.0, 0.0, 1.0);
    stepper.form_changed();
    stepper.step(&stiffer, &mut x, 0.2, 0.4).unwrap();
    assert_eq!((stepper.exponentials, stepper.actions), (2, 2));
    // ... and the next step under the same A forms it, to reuse it.
    stepper.form_changed();
    stepper.step(&stiffer, &mut x, 0.2, 0.6).unwrap();
    stepper.step(&stiffer, &mut x, 0.2, 0.8).unwrap();
    assert_eq!((stepper.exponentials, stepper.actions), (3, 2));
    // A new b alone keeps Φ and Γ.
    let mut pushed = stiffer.clone();
    pushed.b[1] = 4.0;
    stepper.form_changed();
    stepper.step(&pushed, &mut x, 0.2, 1.0).unwrap();
    assert_eq!((stepper.exponentials, stepper.actions), (3, 2));
}

/// Stiffness, damping, forcing and its frequency change at every step: the steps by the
/// action of the exponential agree with the cached-matrix path (forced by declaring every
/// form the last one) to 1e-12 of the response.
#[test]
fn action_steps_agree_with_the_matrix_path_when_the_form_changes_every_step() {
    let h = 1e-3;
    let form_at = |k: usize| {
        let s = (k as f64 * 0.013).sin();
        oscillator(0.05 + 0.02 * s, 40.0 + 8.0 * s, 300.0 + 50.0 * s, 20.0, 120.0 + 30.0 * s)
    };
    let (mut by_action, mut by_matrix) = (ExactStepper::new(), ExactStepper::new());
    let (mut xa, mut xm) = ([1e-3, 0.0, 0.0], [1e-3, 0.0, 0.0]);
    let (mut largest, mut worst): (f64, f64) = (0.0, 0.0);
    for k in 0..3000 {
        let form = form_at(k);
        let t = k as f64 * h;
        by_action.form_changed();
        by_action.step(&form, &mut xa, h, t).unwrap();
        by_matrix.set_last_form(&form);
        by_matrix.step(&form, &mut xm, h, t).unwrap();
        largest = largest.max(xm[0].abs());
        worst = worst.max((xa[0] - xm[0]).abs());
        assert!((xa[1] - xm[1]).abs() <= 1e-12 * 40.0 * largest.max(1e-3), "step {k}: {xa:?} vs {xm:?}");
    }
    assert_eq!((by_action.actions, by_action.exponentials), (3000, 0));
    assert_eq!((by_matrix.actions, by_matrix.exponentials), (0, 3000));
    assert!(worst <= 1e-12 * largest, "largest difference {worst:e} of a response of {largest:e}");
}

/// A stiffness of 1e100 (ω₀ = 1e50 rad/s): nalgebra's exponential would never return; the
/// stepper refuses it, leaves the state alone and reports the norm.
#[test]
fn refuses_a_huge_exponent_and_keeps_the_state() {
    let form = oscillator(0.1, 1e50, 1.0, 0.0, 3.0);
    let mut x = [0.1, 0.2, 0.3];
    let err = ExactStepper::new().step(&form, &mut x, 0.01, 2.0).unwrap_err();
    match err {
        SolverError::ExponentTooLarge { time, norm } => {
            assert_eq!(time, 2.0);
            assert!(norm > 1e97 && norm.is_finite(), "{norm}");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(x, [0.1, 0.2, 0.3]);
}

/// Entries that overflow when multiplied by the step give an infinite norm; a NaN entry a
/// NaN norm: both refused.
#[test]
fn refuses_non_finite_exponents() {
    let mut stepper = ExactStepper::new();
    let mut x = [0.0, 0.0, 0.0];
    let mut form = oscillator(0.1, 1e154, 0.0, 0.0, 1.0);
    let err = stepper.step(&form, &mut x, 1e10, 0.0).unwrap_err();
    assert!(matches!(err, SolverError::ExponentTooLarge { norm, .. } if norm == f64::INFINITY), "{err:?}");
    form.a[(1, 1)] = f64::NAN;
    stepper.form_changed();
    let err = stepper.step(&form, &mut x, 0.1, 0.0).unwrap_err();
    assert!(matches!(err, SolverError::ExponentTooLarge { norm, .. } if norm.is_nan()), "{err:?}");
    assert_eq!(x, [0.0, 0.0, 0.0]);
    // Then a sane form works again: no stale cache survives the failures.
    let sane = oscillator(0.1, 2.0, 0.0, 0.0, 1.0);
    stepper.form_changed();
    let mut x = [1.0, 0.0, 0.0];
    stepper.step(&sane, &mut x, 0.1, 0.0).unwrap();
    assert!(x.iter().all(|v| v.is_finite()) && x[0] < 1.0);
}

/// At the limit the exponential is still right: a pure decay ẏ = −λy over λh = 1e9 is 0,
/// and at λh = 20 it is e^{−20} to rounding.
#[test]
fn large_but_allowed_exponents_are_accurate() {
    let decay = |lambda: f64| LinearForm {
        a: DMatrix::from_row_slice(2, 2, &[-lambda, 0.0, 0.0, 0.0]),
        b: DVector::zeros(2),
        harmonic: None,
    };
    let mut x = [1.0, 0.0];
    ExactStepper::new().step(&decay(1e9), &mut x, 1.0, 0.0).unwrap();
    assert!(x[0].abs() < 1e-300, "{}", x[0]);
    let mut x = [1.0, 0.0];
    ExactStepper::new().step(&decay(20.0), &mut x, 1.0, 0.0).unwrap();
    assert!((x[0] - (-20.0f64).exp()).abs() < 1e-12 * (-20.0f64).exp(), "{}", x[0]);
}

/// A harmonic forcing so large that its particular solution overflows fails a step on the
/// cached path. The action of the exponential needs no particular solution: it gives the
/// (finite) response of the first 0.1 s, `y ≈ F·Ω·t³/6` from rest, or, where its balancing
/// overflows, refuses the step too; never a wrong state.
#[test]
fn refuses_an_overflowing_harmonic_amplitude() {
    let form = oscillator(0.01, 0.5, f64::MAX, 0.0, 1.0);
    let mut x = [0.0, 0.0, 0.0];
    let mut cached = ExactStepper::new();
    cached.set_last_form(&form);
    let err = cached.step(&form, &mut x, 0.1, 0.0).unwrap_err();
    assert!(matches!(err, SolverError::NonFinite { .. }), "{err:?}");
    assert_eq!(x, [0.0, 0.0, 0.0]);
    match ExactStepper::new().step(&form, &mut x, 0.1, 0.0) {
        Ok(()) => {
            let y = f64::MAX * 1e-3 / 6.0;
            assert!((x[0] - y).abs() < 1e-2 * y, "{} vs {y}", x[0]);
        }
        Err(err) => {
            assert!(matches!(err, SolverError::NonFinite { .. }), "{err:?}");
            assert_eq!(x, [0.0, 0.0, 0.0]);
        }
    }
}
