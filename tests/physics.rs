//! Physics of the tractor model, checked against independent references: matrix properties,
//! energy conservation, static deflection, agreement of the two integrators, and independence
//! of the communication step.

use fmu_runtime::{Integrator, Slave, Status};
use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use proptest::prelude::*;
use tractor_engine::interface::vr;
use tractor_engine::mechanics::Tractor;
use tractor_engine::TractorEngine;

type TractorSlave = Slave<TractorEngine>;

/// An initialized slave with the given parameter/input values set during initialization.
fn slave(values: &[(u32, f64)], integrator: Integrator, tolerance: Option<f64>) -> TractorSlave {
    let mut s = TractorSlave::new("physics", None, false);
    s.set_integrator(integrator);
    s.setup_experiment(tolerance, 0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    let (vrs, vals): (Vec<u32>, Vec<f64>) = values.iter().cloned().unzip();
    s.set_real(&vrs, &vals).unwrap();
    s.exit_initialization_mode().unwrap();
    s
}

fn get(s: &mut TractorSlave, v: u32) -> f64 {
    let mut out = [0.0];
    s.get_real(&[v], &mut out).unwrap();
    out[0]
}

/// Steps `s` to `t_end` with step `h`, calling `each` before every step with the time.
fn run(s: &mut TractorSlave, h: f64, t_end: f64, mut each: impl FnMut(&mut TractorSlave, f64)) {
    let n = (t_end / h).round() as usize;
    for i in 0..n {
        let t = i as f64 * h;
        each(s, t);
        s.do_step(t, h).unwrap();
    }
}

/// Default parameters, written out here independently of the model code.
struct Reference {
    m_f: f64,
    m_d: f64,
    j0: f64,
    x_f: f64,
    a: f64,
    b: f64,
    d: f64,
    c1: f64,
    c2: f64,
    c_d: f64,
}

fn reference() -> Reference {
    let (m_tr, m_d, l, m1, d) = (3900.0, 430.0, 2.45, 1560.0, 1.0);
    let a = l * m1 / m_tr;
    Reference { m_f: m_tr - m_d, m_d, j0: 3500.0, x_f: -m_d * d / (m_tr - m_d), a, b: l - a, d, c1: 400e3, c2: 800e3, c_d: 300e3 }
}

/// Stiffness matrix from the potential energy, by hand: V = ½c1(y_c + bφ)² + ½c2(y_c − aφ)²
/// + ½c_d(y_d − y_c − dφ)².
fn reference_stiffness(r: &Reference) -> Matrix3<f64> {
    let (a, b, d) = (r.a, r.b, r.d);
    Matrix3::new(
        r.c1 + r.c2 + r.c_d,
        r.c1 * b - r.c2 * a + r.c_d * d,
        -r.c_d,
        r.c1 * b - r.c2 * a + r.c_d * d,
        r.c1 * b * b + r.c2 * a * a + r.c_d * d * d,
        -r.c_d * d,
        -r.c_d,
        -r.c_d * d,
        r.c_d,
    )
}

#[test]
fn stiffness_matches_the_potential_energy_by_hand() {
    let s = slave(&[], Integrator::Automatic, None);
    let _ = s;
    let store = fmu_runtime::Store::with_start_values(&tractor_engine::interface::INFO);
    let k = Tractor::from_store(&store).stiffness();
    let k_ref = reference_stiffness(&reference());
    assert!((k - k_ref).norm() < 1e-9 * k_ref.norm(), "{k} vs {k_ref}");
}

fn tractor_with(m1: f64, j0: f64, c1: f64, c2: f64, c_d: f64, alpha: f64, ratio: f64) -> Tractor {
    let mut store = fmu_runtime::Store::with_start_values(&tractor_engine::interface::INFO);
    let r = &mut store.reals;
    r[vr::M1 as usize] = m1;
    r[vr::J0 as usize] = j0;
    r[vr::C1 as usize] = c1;
    r[vr::C2 as usize] = c2;
    r[vr::C_D as usize] = c_d;
    r[vr::ALPHA_D as usize] = alpha;
    r[vr::L_S as usize] = ratio * r[vr::L_G as usize];
    Tractor::from_store(&store)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn matrices_symmetric_and_stiffness_positive_definite(
        m1 in 500.0..3000.0f64, j0 in 1000.0..8000.0f64, c1 in 1e5..2e6f64, c2 in 1e5..2e6f64,
        c_d in 1e4..2e6f64, alpha in 0.0..2e4f64, ratio in 0.5..2.5f64,
    ) {
        let t = tractor_with(m1, j0, c1, c2, c_d, alpha, ratio);
        for m in [t.mass(), t.stiffness(), t.damping()] {
            prop_assert!((m - m.transpose()).norm() <= 1e-12 * m.norm());
        }
        let eig = SymmetricEigen::new(t.stiffness()).eigenvalues;
        prop_assert!(eig.iter().all(|&l| l > 0.0), "eigenvalues {}", eig);
        let eig_m = SymmetricEigen::new(t.mass()).eigenvalues;
        prop_assert!(eig_m.iter().all(|&l| l > 0.0));
        let eig_c = SymmetricEigen::new(t.damping()).eigenvalues;
        prop_assert!(eig_c.iter().all(|&l| l >= -1e-9 * t.damping().norm()));
    }
}

/// Mechanical energy T + V from the FMU's own variables, with the mass matrix written out here.
fn energy(s: &mut TractorSlave) -> f64 {
    let r = reference();
    let q = Vector3::new(get(s, vr::Y_C), get(s, vr::PHI), get(s, vr::Y_D));
    let v = Vector3::new(get(s, vr::Y_C_DOT), get(s, vr::PHI_DOT), get(s, vr::Y_D_DOT));
    let coupling = r.m_f * r.x_f;
    let m = Matrix3::new(r.m_f, coupling, 0.0, coupling, r.j0, 0.0, 0.0, 0.0, r.m_d);
    0.5 * v.dot(&(m * v)) + 0.5 * q.dot(&(reference_stiffness(&r) * q))
}

/// Undamped, unforced: release the tractor from the equilibrium of a 20 mm bump under the
/// front wheels and check T + V over 10 s.
fn energy_drift(integrator: Integrator, tolerance: Option<f64>) -> f64 {
    let undamped = [(vr::ALPHA1, 0.0), (vr::ALPHA2, 0.0), (vr::ALPHA_D, 0.0), (vr::U, 0.0), (vr::Z1, 0.02)];
    let mut s = slave(&undamped, integrator, tolerance);
    s.set_real(&[vr::Z1], &[0.0]).unwrap();
    let e0 = energy(&mut s);
    assert!(e0 > 1.0, "the released tractor must carry energy, got {e0} J");
    let mut worst: f64 = 0.0;
    run(&mut s, 0.01, 10.0, |s, _| worst = worst.max((energy(s) - e0).abs() / e0));
    worst.max((energy(&mut s) - e0).abs() / e0)
}

#[test]
fn energy_is_conserved_without_damping_and_forcing_exact() {
    let drift = energy_drift(Integrator::Automatic, None);
    assert!(drift < 1e-9, "relative energy drift {drift:e}");
}

#[test]
fn energy_is_conserved_without_damping_and_forcing_runge_kutta() {
    let drift = energy_drift(Integrator::RungeKutta, Some(1e-12));
    assert!(drift < 1e-9, "relative energy drift {drift:e}");
}

/// K⁻¹F for a pitch moment, with K written out by hand.
fn reference_deflection(m_res: f64) -> Vector3<f64> {
    reference_stiffness(&reference()).lu().solve(&Vector3::new(0.0, m_res, 0.0)).unwrap()
}

fn coordinates(s: &mut TractorSlave) -> Vector3<f64> {
    Vector3::new(get(s, vr::Y_C), get(s, vr::PHI), get(s, vr::Y_D))
}

#[test]
fn constant_resistance_moment_gives_static_deflection_without_drift() {
    for integrator in [Integrator::Automatic, Integrator::RungeKutta] {
        let expected = reference_deflection(8000.0);
        // Applied after initialization: the tractor settles onto K⁻¹F ...
        let mut s = slave(&[(vr::U, 0.0)], integrator, Some(1e-10));
        s.set_real(&[vr::M_RES], &[8000.0]).unwrap();
        run(&mut s, 0.05, 60.0, |_, _| {});
        let settled = coordinates(&mut s);
        assert!((settled - expected).norm() < 1e-9 * expected.norm(), "{integrator:?}: {settled} vs {expected}");
        // ... and stays there.
        let t = s.time();
        for i in 0..200 {
            s.do_step(t + i as f64 * 0.5, 0.5).unwrap();
        }
        let later = coordinates(&mut s);
        let drift = (later - settled).norm() / expected.norm();
        assert!(drift < 1e-10, "{integrator:?} drifts by {drift:e}");
        // Applied before initialization: the FMU starts in that equilibrium.
        let mut s = slave(&[(vr::U, 0.0), (vr::M_RES, 8000.0)], integrator, Some(1e-10));
        let start = coordinates(&mut s);
        assert!((start - expected).norm() < 1e-12 * expected.norm(), "{integrator:?}: start {start}");
        run(&mut s, 0.1, 100.0, |_, _| {});
        let drift = (coordinates(&mut s) - expected).norm() / expected.norm();
        assert!(drift < 1e-10, "{integrator:?}: drift {drift:e} from the start");
    }
}

/// A run with time-varying inputs: speed ramp 50 → 200 rad/s, a road bump, a load surge.
fn varied_run(integrator: Integrator, tolerance: Option<f64>, h: f64) -> Vec<[f64; 4]> {
    let mut s = slave(&[(vr::OMEGA, 50.0)], integrator, tolerance);
    let mut out = Vec::new();
    run(&mut s, h, 6.0, |s, t| {
        let omega = 50.0 + 150.0 * (t / 5.0).min(1.0);
        let z1 = if (1.0..1.3).contains(&t) { 0.015 } else { 0.0 };
        let m_res = if t > 3.0 { 6000.0 } else { 0.0 };
        let c_d = if t > 4.0 { 250e3 } else { 300e3 };
        s.set_real(&[vr::OMEGA, vr::Z1, vr::M_RES, vr::C_D], &[omega, z1, m_res, c_d]).unwrap();
        out.push([get(s, vr::Y_D), get(s, vr::PHI), get(s, vr::Y1), get(s, vr::F_D)]);
    });
    out
}

fn max_relative_difference(a: &[[f64; 4]], b: &[[f64; 4]]) -> f64 {
    assert_eq!(a.len(), b.len());
    (0..4)
        .map(|k| {
            let scale = a.iter().map(|r| r[k].abs()).fold(0.0, f64::max);
            a.iter().zip(b).map(|(x, y)| (x[k] - y[k]).abs()).fold(0.0, f64::max) / scale
        })
        .fold(0.0, f64::max)
}

#[test]
fn exact_and_runge_kutta_paths_agree() {
    let exact = varied_run(Integrator::Automatic, None, 1e-3);
    let rk = varied_run(Integrator::RungeKutta, Some(1e-11), 1e-3);
    let diff = max_relative_difference(&exact, &rk);
    assert!(diff < 1e-8, "max relative difference {diff:e}");
}

/// Constant inputs: the state at 10 s does not depend on the communication step.
fn state_at_10s(integrator: Integrator, h: f64) -> Vector3<f64> {
    let mut s = slave(&[(vr::OMEGA, 120.0), (vr::Z2, 0.01)], integrator, Some(1e-11));
    s.set_real(&[vr::Z2], &[0.0]).unwrap();
    run(&mut s, h, 10.0, |_, _| {});
    Vector3::new(get(&mut s, vr::Y_D), get(&mut s, vr::PHI), get(&mut s, vr::Y_D_DOT))
}

#[test]
fn large_and_small_communication_steps_agree() {
    for integrator in [Integrator::Automatic, Integrator::RungeKutta] {
        let small = state_at_10s(integrator, 1e-3);
        for h in [0.01, 0.25, 2.5] {
            let large = state_at_10s(integrator, h);
            for k in 0..3 {
                let diff = (large[k] - small[k]).abs() / small[k].abs();
                assert!(diff < 1e-8, "{integrator:?} h = {h}: component {k}: {} vs {} ({diff:e})", large[k], small[k]);
            }
        }
    }
}

#[test]
fn exponentials_are_formed_only_for_forms_that_last() {
    let mut s = slave(&[], Integrator::Automatic, None);
    run(&mut s, 1e-3, 1.0, |s, t| s.set_real(&[vr::OMEGA], &[100.0 + 50.0 * t]).unwrap());
    assert_eq!(s.exponentials_computed(), 0, "a new speed at every step: the action of e^(Ah), no e^(Ah)");
    let t = s.time();
    s.set_real(&[vr::C_D], &[250e3]).unwrap();
    s.do_step(t, 1e-3).unwrap();
    assert_eq!(s.exponentials_computed(), 0);
    for k in 0..100 {
        if k == 50 {
            s.set_real(&[vr::M_RES], &[900.0]).unwrap(); // b alone: Φ and Γ stay
        }
        let t = s.time();
        s.do_step(t, 1e-3).unwrap();
    }
    assert_eq!(s.exponentials_computed(), 1, "the same supports and speed for 100 steps: one e^(Ah), reused");
}

/// The field-work situation: support stiffness, damping and engine speed change at every step.
/// The tractor's linear form, stepped by the exact stepper through the action of the
/// exponential (what it does when the form changed) and through the cached-matrix path with
/// `e^{A·h}` and the harmonic solution recomputed at every step: the same to 1e-12 of each
/// signal's range.
#[test]
fn action_and_matrix_paths_agree_when_supports_and_speed_change_every_step() {
    use fmu_runtime::solver::exact::ExactStepper;
    use fmu_runtime::{LinearForm, Model, Store};
    let model = TractorEngine::default();
    let mut store = Store::with_start_values(model.info());
    store.reals[vr::OMEGA as usize] = 150.0;
    let n = model.info().states.len();
    let mut x0 = vec![0.0; n];
    model.initial_state(&store, &mut x0).unwrap();
    let mut form = LinearForm::zeros(n);
    let (mut by_action, mut by_matrix) = (ExactStepper::new(), ExactStepper::new());
    let (mut xa, mut xm) = (x0.clone(), x0);
    let h = 1e-3;
    let (mut range, mut difference) = (vec![0.0f64; 6], vec![0.0f64; 6]);
    for k in 0..5000 {
        let t = k as f64 * h;
        let s = (2.0 * t).sin();
        store.reals[vr::C_D as usize] = 300e3 + 50e3 * s;
        store.reals[vr::ALPHA_D as usize] = 3000.0 - 500.0 * s;
        store.reals[vr::OMEGA as usize] = 150.0 + 40.0 * (1.3 * t).sin();
        assert!(model.linear_form(&store, &mut form));
        by_action.form_changed();
        by_action.step(&form, &mut xa, h, t).unwrap();
        by_matrix.set_last_form(&form);
        by_matrix.step(&form, &mut xm, h, t).unwrap();
        for i in 0..6 {
            range[i] = range[i].max(xm[i].abs());
            difference[i] = difference[i].max((xa[i] - xm[i]).abs());
        }
    }
    assert_eq!((by_action.actions, by_action.exponentials), (5000, 0));
    assert_eq!((by_matrix.actions, by_matrix.exponentials), (0, 5000));
    for i in 0..6 {
        let relative = difference[i] / range[i];
        eprintln!("state {i}: action vs matrix path {relative:.1e} of its range");
        assert!(relative <= 1e-12, "state {i}: largest difference {:e} of {:e} ({relative:e})", difference[i], range[i]);
    }
}

/// The same situation through the runtime (the action of the exponential at every step),
/// against an independent reference: the model's right-hand side integrated by
/// Dormand–Prince at rtol 1e-12.
#[test]
fn changing_supports_and_speed_match_a_tight_runge_kutta_run() {
    let changing = |integrator: Integrator, tolerance: Option<f64>| {
        let mut s = slave(&[(vr::OMEGA, 150.0)], integrator, tolerance);
        let mut out = Vec::new();
        run(&mut s, 1e-3, 3.0, |s, t| {
            let w = (2.0 * t).sin();
            let values = [300e3 + 50e3 * w, 3000.0 - 500.0 * w, 150.0 + 40.0 * (1.3 * t).sin()];
            s.set_real(&[vr::C_D, vr::ALPHA_D, vr::OMEGA], &values).unwrap();
            out.push([get(s, vr::Y_D), get(s, vr::PHI), get(s, vr::Y1), get(s, vr::F_D)]);
        });
        (out, s.exponentials_computed())
    };
    let (exact, exponentials) = changing(Integrator::Automatic, None);
    assert_eq!(exponentials, 0, "every step by the action of the exponential");
    let (reference, _) = changing(Integrator::RungeKutta, Some(1e-12));
    let diff = max_relative_difference(&exact, &reference);
    eprintln!("action steps vs Dormand-Prince at rtol 1e-12: {diff:.1e} of the range");
    assert!(diff < 1e-9, "max relative difference {diff:e}");
}

/// 60 s of 1 ms steps as masters on a clock make them — `h = t_{k+1} − t_k` from a nanosecond
/// clock (libcosim, `cosim`) and from a float grid `t_k = k·10⁻³` (fmpy) — against a run with a
/// constant `h = 10⁻³`: the FMU's time after each step is the host's `t_k + h` to the bit, the
/// exponential is computed once, and y_d and F_d agree with the constant-`h` run to 1e-12 of
/// their amplitude (the exact stepper reuses `e^{A·h}` for steps within rounding of its
/// reference, `solver::step_clock`).
#[test]
fn steps_on_a_host_clock_reuse_the_exponential() {
    let values = [(vr::OMEGA, 200.0)];
    let mut constant = slave(&values, Integrator::Automatic, None);
    let mut expected = Vec::with_capacity(60_000);
    for _ in 0..60_000 {
        let t = constant.time();
        constant.do_step(t, 1e-3).unwrap();
        expected.push([get(&mut constant, vr::Y_D), get(&mut constant, vr::F_D)]);
    }
    assert_eq!(constant.exponentials_computed(), 1);
    let amplitude = |i: usize| expected.iter().map(|v| v[i].abs()).fold(0.0, f64::max);
    let (y_max, f_max) = (amplitude(0), amplitude(1));
    let nanoseconds = |k: u64| (k * 1_000_000) as f64 / 1e9;
    let float_grid = |k: u64| k as f64 * 1e-3;
    for (name, clock) in [("nanosecond clock", &nanoseconds as &dyn Fn(u64) -> f64), ("float grid", &float_grid)] {
        let mut s = slave(&values, Integrator::Automatic, None);
        let mut off_nominal = 0;
        let (mut dy, mut df): (f64, f64) = (0.0, 0.0);
        for (k, reference) in expected.iter().enumerate() {
            let (t0, t1) = (clock(k as u64), clock(k as u64 + 1));
            let h = t1 - t0;
            off_nominal += usize::from(h != 1e-3);
            s.do_step(t0, h).unwrap();
            assert_eq!(s.time().to_bits(), (t0 + h).to_bits(), "{name}: step {k}");
            assert_eq!(s.last_successful_time().unwrap().to_bits(), (t0 + h).to_bits());
            dy = dy.max((get(&mut s, vr::Y_D) - reference[0]).abs());
            df = df.max((get(&mut s, vr::F_D) - reference[1]).abs());
        }
        assert!(off_nominal > 20_000, "{name}: only {off_nominal} steps differ from 1e-3");
        assert_eq!(s.exponentials_computed(), 1, "{name}: {off_nominal} steps off 1e-3 must reuse e^(Ah)");
        assert!(dy <= 1e-12 * y_max && df <= 1e-12 * f_max, "{name}: y_d off by {dy:e} of {y_max:e}, F_d by {df:e} of {f_max:e}");
    }
}

/// Steady-state amplitude of y_d at `omega` over the last 2 s of a 25 s run.
fn amplitude(values: &[(u32, f64)], omega: f64) -> (f64, TractorSlave) {
    let mut all = values.to_vec();
    all.push((vr::OMEGA, omega));
    let mut s = slave(&all, Integrator::Automatic, None);
    let mut peak: f64 = 0.0;
    run(&mut s, 1e-3, 25.0, |s, t| {
        if t > 23.0 {
            peak = peak.max(get(s, vr::Y_D).abs());
        }
    });
    (peak, s)
}

#[test]
fn nonlinear_support_runs_on_runge_kutta_and_hardens() {
    let (linear, s) = amplitude(&[], 50.0);
    assert_eq!(s.exponentials_computed(), 1);
    // A strong cubic term (c_d3·δ³ comparable to c_d·δ at δ ≈ 0.7 mm) changes the response;
    // its correctness is checked by energy conservation below.
    let (hard, s) = amplitude(&[(vr::C_D3, 1e12)], 50.0);
    assert_eq!(s.exponentials_computed(), 0, "a non-linear support must not use the exact path");
    assert!((hard - linear).abs() > 0.03 * linear, "linear {linear}, hardening {hard}");
    // A negligible cubic term gives the linear answer.
    let (weak, _) = amplitude(&[(vr::C_D3, 1e3)], 50.0);
    assert!((weak - linear).abs() < 1e-6 * linear, "linear {linear}, weak cubic {weak}");
}

#[test]
fn energy_is_conserved_with_a_nonlinear_support() {
    let c3 = 1e13;
    let undamped = [(vr::ALPHA1, 0.0), (vr::ALPHA2, 0.0), (vr::ALPHA_D, 0.0), (vr::U, 0.0), (vr::Z1, 0.03), (vr::C_D3, c3)];
    let mut s = slave(&undamped, Integrator::Automatic, Some(1e-12));
    s.set_real(&[vr::Z1], &[0.0]).unwrap();
    let total = |s: &mut TractorSlave| {
        let delta = get(s, vr::Y_D) - get(s, vr::Y_C) - reference().d * get(s, vr::PHI);
        energy(s) + 0.25 * c3 * delta.powi(4)
    };
    let e0 = total(&mut s);
    let mut worst: f64 = 0.0;
    let mut quartic: f64 = 0.0;
    run(&mut s, 0.01, 10.0, |s, _| {
        let delta = get(s, vr::Y_D) - get(s, vr::Y_C) - reference().d * get(s, vr::PHI);
        quartic = quartic.max(0.25 * c3 * delta.powi(4) / e0);
        worst = worst.max((total(s) - e0).abs() / e0);
    });
    assert!(quartic > 1e-3, "the cubic term must matter in this test ({quartic:e} of the energy)");
    assert!(worst < 1e-9, "relative energy drift {worst:e}");
}

#[test]
fn impossible_step_is_discarded_with_last_successful_time() {
    // A support so stiff that Dormand–Prince needs millions of steps for one communication step.
    let mut s = slave(&[(vr::C_D, 1e15)], Integrator::RungeKutta, Some(1e-8));
    let err = s.do_step(0.0, 10.0).unwrap_err();
    assert_eq!(err.status, Status::Discard, "{err}");
    assert!(err.message.contains("last successful time"), "{}", err.message);
    let t = s.last_successful_time().unwrap();
    assert!(t > 0.0 && t < 10.0, "last successful time {t}");
    assert_eq!(s.time(), t);
    assert!(get(&mut s, vr::Y_D).is_finite());
    assert!(s.do_step(t, 0.1).is_err(), "no step after a discarded one");
    s.terminate().unwrap();
}
