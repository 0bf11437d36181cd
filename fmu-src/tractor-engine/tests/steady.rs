//! `start_steady`: the tractor starts on the periodic steady state of its initial inputs.
//! Checked against what defines that state — it repeats after one period of the excitation,
//! and without excitation it is the static equilibrium — and its refusals (a non-linear or an
//! undamped support).

use fmu_runtime::Slave;
use tractor_engine::interface::vr;
use tractor_engine::TractorEngine;

fn initialized(start_time: f64, reals: &[(u32, f64)], steady: bool) -> Result<Slave<TractorEngine>, String> {
    let mut s: Slave<TractorEngine> = Slave::new("steady", None, false);
    s.setup_experiment(None, start_time, None).unwrap();
    s.enter_initialization_mode().unwrap();
    let (vrs, values): (Vec<u32>, Vec<f64>) = reals.iter().copied().unzip();
    s.set_real(&vrs, &values).unwrap();
    s.set_boolean(&[vr::START_STEADY], &[steady]).unwrap();
    s.exit_initialization_mode().map_err(|e| e.message)?;
    Ok(s)
}

#[test]
fn the_steady_state_repeats_after_one_period() {
    for (omega, theta_0) in [(200.0, 0.0), (120.0, 1.3), (35.0, 4000.0)] {
        let reals = [(vr::OMEGA, omega), (vr::THETA_0, theta_0), (vr::M_RES, 2000.0), (vr::Z1, 0.01)];
        let mut s = initialized(0.0, &reals, true).unwrap();
        let start = s.continuous_state().to_vec();
        let period = 2.0 * std::f64::consts::PI / omega;
        s.do_step(0.0, period).unwrap();
        let end = s.continuous_state();
        assert!((end[6] - start[6] - 2.0 * std::f64::consts::PI).abs() < 1e-9 * start[6].abs().max(1.0));
        for i in 0..6 {
            // Against the size of the oscillation of that coordinate (velocities are larger).
            let scale = if i < 3 { 1e-3 } else { 1e-3 * omega };
            assert!((end[i] - start[i]).abs() <= 1e-9 * scale, "ω = {omega}: state {i}: {} after a period, {} before", end[i], start[i]);
        }
        // And it is not the start from rest: the power unit moves at the start.
        assert!(start[5].abs() > 1e-6, "ẏ_d = {} at the start", start[5]);
    }
}

#[test]
fn without_excitation_the_steady_state_is_the_static_equilibrium() {
    let reals = [(vr::U, 0.0), (vr::M_RES, -3000.0), (vr::Z1, 0.02), (vr::Z2, -0.01)];
    let rest = initialized(0.0, &reals, false).unwrap();
    let steady = initialized(0.0, &reals, true).unwrap();
    for (i, (a, b)) in rest.continuous_state().iter().zip(steady.continuous_state()).enumerate() {
        assert!((a - b).abs() <= 1e-15 + 1e-12 * a.abs(), "state {i}: {a} at rest, {b} steady");
    }
}

#[test]
fn a_non_linear_or_undamped_support_is_refused() {
    let why = initialized(0.0, &[(vr::C_D3, 1e12)], true).err().expect("refused");
    assert!(why.contains("start_steady") && why.contains("c_d3"), "{why}");
    // Without it the same parameters start from rest.
    assert!(initialized(0.0, &[(vr::C_D3, 1e12)], false).is_ok());
    let undamped = [(vr::ALPHA1, 0.0), (vr::ALPHA2, 0.0), (vr::ALPHA_D, 0.0)];
    let why = initialized(0.0, &undamped, true).err().expect("refused");
    assert!(why.contains("not asymptotically stable"), "{why}");
}
