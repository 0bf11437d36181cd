//! Ramp inputs given as value and first derivative (`fmi2SetRealInputDerivatives`) on the
//! tractor, and its output derivatives (`fmi2GetRealOutputDerivatives`).
//!
//! A ramp `u(t) = u₀ + r·t` fed at 10 ms steps as value + derivative must match
//! - an independent reference: the model's right-hand side with the ramp inside, integrated by
//!   Dormand–Prince at rtol 1e-12 straight from the initial state (no communication steps), and
//! - a 0.1 ms run with the input held over each step,
//!
//! better than the same 10 ms run with the input held. `M_res` and `z1` enter the linear form
//! affinely (the exact path); `omega` and `c_d` change the system matrix or the harmonic (the
//! adaptive path).

use fmu_runtime::solver::dopri5::Dopri5;
use fmu_runtime::{Integrator, Model, Slave, Store};
use tractor_engine::interface::vr;
use tractor_engine::TractorEngine;

type TractorSlave = Slave<TractorEngine>;

const T_END: f64 = 1.0;

fn started(u: u32, u0: f64) -> TractorSlave {
    let mut s = TractorSlave::new("ramps", None, false);
    s.set_integrator(Integrator::Automatic);
    s.setup_experiment(Some(1e-10), 0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    s.set_real(&[u], &[u0]).unwrap();
    s.exit_initialization_mode().unwrap();
    s
}

/// The states at every 10 ms point of a run with steps `h`, input `u = u0 + r·t` set at each
/// communication point, with its derivative when `ramp`.
fn run(u: u32, u0: f64, r: f64, h: f64, ramp: bool) -> Vec<Vec<f64>> {
    let mut s = started(u, u0);
    let n = (T_END / h).round() as usize;
    let every = (0.01 / h).round() as usize;
    let mut states = vec![s.continuous_state().to_vec()];
    for i in 0..n {
        let t = i as f64 * h;
        s.set_real(&[u], &[u0 + r * t]).unwrap();
        if ramp {
            s.set_real_input_derivatives(&[u], &[1], &[r]).unwrap();
        }
        s.do_step(t, h).unwrap();
        if (i + 1) % every == 0 {
            states.push(s.continuous_state().to_vec());
        }
    }
    states
}

/// The independent reference at the same 10 ms points.
fn reference(u: u32, u0: f64, r: f64) -> Vec<Vec<f64>> {
    let s = started(u, u0);
    let model = TractorEngine::default();
    let base: Store = {
        let mut store = Store::with_start_values(model.info());
        store.reals[u as usize] = u0;
        store
    };
    let f = |t: f64, x: &[f64], dx: &mut [f64]| {
        let mut store = base.clone();
        store.reals[u as usize] = u0 + r * t;
        model.derivatives(&store, t, x, dx);
    };
    let nominals = model.info().state_nominals();
    let mut dopri = Dopri5::new(1e-12, nominals.iter().map(|n| 1e-12 * n).collect());
    let mut x = s.continuous_state().to_vec();
    let mut states = vec![x.clone()];
    for k in 0..100 {
        dopri.integrate(f, k as f64 * 0.01, (k + 1) as f64 * 0.01, &mut x).unwrap();
        states.push(x.clone());
    }
    states
}

/// Largest difference of the power unit's displacement and the frame's pitch (states 2 and 1).
fn distance(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(p, q)| ((p[2] - q[2]).abs() / 1e-3).max((p[1] - q[1]).abs() / 1e-3)).fold(0.0, f64::max)
}

fn check_ramp(u: u32, u0: f64, r: f64, exact_tolerance: f64) {
    let ramped = run(u, u0, r, 0.01, true);
    let held = run(u, u0, r, 0.01, false);
    let fine = run(u, u0, r, 1e-4, false);
    let independent = reference(u, u0, r);
    let (ramp_err, held_err) = (distance(&ramped, &independent), distance(&held, &independent));
    let (ramp_fine, held_fine) = (distance(&ramped, &fine), distance(&held, &fine));
    eprintln!("input {u}: vs reference ramp {ramp_err:.3e}, held {held_err:.3e}; vs 0.1 ms held: ramp {ramp_fine:.3e}, held {held_fine:.3e}");
    assert!(ramp_err < exact_tolerance, "ramped 10 ms run off the reference by {ramp_err:e}");
    assert!(held_err > 100.0 * ramp_err, "held {held_err:e} vs ramped {ramp_err:e}");
    assert!(ramp_fine < held_fine / 10.0, "against the 0.1 ms run: ramp {ramp_fine:e}, held {held_fine:e}");
}

#[test]
fn ramping_resistance_moment_is_integrated_exactly() {
    check_ramp(vr::M_RES, 0.0, 4000.0, 1e-9);
}

#[test]
fn ramping_ground_displacement_is_integrated_exactly() {
    check_ramp(vr::Z1, 0.0, 0.02, 1e-9);
}

#[test]
fn ramping_crank_speed_runs_the_adaptive_integrator() {
    check_ramp(vr::OMEGA, 150.0, 50.0, 1e-6);
}

#[test]
fn ramping_support_stiffness_runs_the_adaptive_integrator() {
    check_ramp(vr::C_D, 300e3, -50e3, 1e-6);
}

/// Output derivatives against a one-sided second-order difference of the outputs along the
/// FMU's own trajectory, with a crank-speed ramp continuing over the two small steps.
#[test]
fn output_derivatives_match_differences_of_outputs_in_time() {
    let outputs = [vr::Y_D, vr::PHI, vr::F_D, vr::F_U, vr::Y1];
    let omega_rate = 40.0;
    let mut s = started(vr::OMEGA, 150.0);
    s.do_step(0.0, 0.3).unwrap();
    s.set_real_input_derivatives(&[vr::OMEGA], &[1], &[omega_rate]).unwrap();
    let mut rates = [0.0; 5];
    s.get_real_output_derivatives(&outputs, &[1; 5], &mut rates).unwrap();
    let mut y = [[0.0; 5]; 3];
    s.get_real(&outputs, &mut y[0]).unwrap();
    let delta = 1e-5;
    for (k, values) in y.iter_mut().enumerate().skip(1) {
        s.set_real_input_derivatives(&[vr::OMEGA], &[1], &[omega_rate]).unwrap();
        s.do_step(0.3 + (k - 1) as f64 * delta, delta).unwrap();
        s.get_real(&outputs, values).unwrap();
    }
    for i in 0..5 {
        let difference = (-3.0 * y[0][i] + 4.0 * y[1][i] - y[2][i]) / (2.0 * delta);
        assert!((rates[i] - difference).abs() < 1e-4 * difference.abs(), "output {}: {} vs {difference}", outputs[i], rates[i]);
    }
    // The input derivative counts: F_u = U·(kω)²·sin(kθ) moves with ω̇ too.
    s.set_real_input_derivatives(&[vr::OMEGA], &[1], &[0.0]).unwrap();
    let mut without = [0.0];
    s.get_real_output_derivatives(&[vr::F_U], &[1], &mut without).unwrap();
    s.set_real_input_derivatives(&[vr::OMEGA], &[1], &[omega_rate]).unwrap();
    let mut with = [0.0];
    s.get_real_output_derivatives(&[vr::F_U], &[1], &mut with).unwrap();
    assert!((with[0] - without[0]).abs() > 1e-3 * without[0].abs().max(1.0), "{} vs {}", with[0], without[0]);
}
