//! Studies with the tractor model on the FMU runtime.
//!
//! The model runs in-process through [`fmu_runtime::Slave`], the same code that
//! `TractorEngine.so` exports through the FMI C ABI.
//!
//! Steady-state amplitude and phase: once the free vibration has died out, the power unit moves
//! as `y_d = A·sin(Ω·t + ψ₀ + φ)` with `Ω = k·ω`, so at any instant
//! `A = √(y_d² + (ẏ_d/Ω)²)` and `k·θ + φ = atan2(y_d, ẏ_d/Ω)`. This reads the amplitude from
//! the state instead of from sampled peaks, which would underestimate it by up to
//! `1 − cos(Ω·h/2)`.

pub mod doe;
pub mod chart;
pub mod comparison;
pub mod design;
pub mod extrapolation;
pub mod figures;
pub mod schedule;
pub mod frequency;
pub mod field_work;

use fmu_runtime::{FmiError, Slave};
use tractor_engine::interface::vr;
use tractor_engine::TractorEngine;

/// Settings of a steady-state run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyState {
    /// Time simulated before the amplitude is read (s); the free vibration must have died out.
    pub settle_time: f64,
    /// Communication step (s).
    pub step: f64,
}

impl Default for SteadyState {
    fn default() -> Self {
        // The slowest free mode (frame bounce) decays as e^(−1.1 t): 30 s leaves 1e-14 of it.
        SteadyState { settle_time: 30.0, step: 1e-3 }
    }
}

/// Amplitude (m) and phase (rad, response relative to the imbalance force) of the power unit's
/// vertical vibration at one operating point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Response {
    pub omega: f64,
    pub c_d: f64,
    pub alpha_d: f64,
    pub amplitude: f64,
    pub phase: f64,
}

/// Runs the tractor at constant speed `omega` with support stiffness `c_d` and damping
/// `alpha_d` until steady state and reads the power unit's amplitude and phase.
pub fn steady_state_response(omega: f64, c_d: f64, alpha_d: f64, settings: SteadyState) -> Result<Response, FmiError> {
    let mut slave = Slave::<TractorEngine>::new("steady-state", None, false);
    slave.setup_experiment(None, 0.0, None)?;
    slave.enter_initialization_mode()?;
    slave.set_real(&[vr::OMEGA, vr::C_D, vr::ALPHA_D], &[omega, c_d, alpha_d])?;
    slave.exit_initialization_mode()?;
    let steps = (settings.settle_time / settings.step).round() as usize;
    for i in 0..steps {
        slave.do_step(i as f64 * settings.step, settings.step)?;
    }
    let mut y = [0.0; 3];
    slave.get_real(&[vr::Y_D, vr::Y_D_DOT, vr::THETA], &mut y)?;
    let mut k = [0];
    slave.get_integer(&[vr::K], &mut k)?;
    let frequency = k[0] as f64 * omega;
    let [y_d, y_d_dot, theta] = y;
    let amplitude = (y_d * y_d + (y_d_dot / frequency).powi(2)).sqrt();
    let phase = wrap(y_d.atan2(y_d_dot / frequency) - k[0] as f64 * theta);
    Ok(Response { omega, c_d, alpha_d, amplitude, phase })
}

/// The angle in (−π, π].
fn wrap(angle: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let a = angle.rem_euclid(tau);
    if a > std::f64::consts::PI { a - tau } else { a }
}

/// The paper's scenario: speeds 50, 60, …, 200 rad/s, supports of 250, 300 and 350 kN/m with
/// 3000 N·s/m damping; amplitude and phase of y_d from the frequency response
/// ([`frequency::frequency_response`], which a test checks against the FMU's time-domain steady
/// state).
pub fn paper_sweep() -> Result<Vec<Response>, frequency::FrequencyError> {
    let omegas: Vec<f64> = (5..=20).map(|i| 10.0 * i as f64).collect();
    let mut responses = Vec::new();
    for case in figures::stiffness_cases() {
        let r = frequency::frequency_response(&TractorEngine::default(), &[("c_d", case.c_d), ("alpha_d", case.alpha_d)], "omega", &omegas)?;
        let y_d = r.output("y_d").expect("TractorEngine has y_d");
        for p in &r.points {
            responses.push(Response { omega: p.speed, c_d: case.c_d, alpha_d: case.alpha_d, amplitude: p.amplitude[y_d], phase: p.phase[y_d] });
        }
    }
    Ok(responses)
}

/// The sweep as CSV: one row per operating point, SI units.
pub fn to_csv(responses: &[Response]) -> String {
    let mut csv = String::from("omega_rad_per_s,c_d_N_per_m,alpha_d_N_s_per_m,amplitude_y_d_m,phase_y_d_rad\n");
    for r in responses {
        csv.push_str(&format!("{},{},{},{:.9e},{:.6}\n", r.omega, r.c_d, r.alpha_d, r.amplitude, r.phase));
    }
    csv
}

/// The sweep as a text table: speed down, support stiffness across, amplitude in mm.
pub fn to_table(responses: &[Response]) -> String {
    let mut stiffnesses: Vec<f64> = Vec::new();
    let mut speeds: Vec<f64> = Vec::new();
    for r in responses {
        if !stiffnesses.contains(&r.c_d) {
            stiffnesses.push(r.c_d);
        }
        if !speeds.contains(&r.omega) {
            speeds.push(r.omega);
        }
    }
    let mut table = format!("{:>14}", "omega [rad/s]");
    for c in &stiffnesses {
        table.push_str(&format!("{:>18}", format!("c_d={} kN/m", c / 1e3)));
    }
    table.push('\n');
    for omega in &speeds {
        table.push_str(&format!("{omega:>14}"));
        for c in &stiffnesses {
            match responses.iter().find(|r| r.omega == *omega && r.c_d == *c) {
                Some(r) => table.push_str(&format!("{:>15.4} mm", r.amplitude * 1e3)),
                None => table.push_str(&format!("{:>18}", "-")),
            }
        }
        table.push('\n');
    }
    table
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Single-mass check of the amplitude formula: a mount resonance far from the frame modes
    /// is not needed — the reading must agree with sampled peaks of a finely stepped run.
    #[test]
    fn amplitude_from_state_matches_sampled_peaks() {
        let settings = SteadyState { settle_time: 25.0, step: 1e-4 };
        let r = steady_state_response(120.0, 300e3, 3000.0, settings).unwrap();
        let mut slave = Slave::<TractorEngine>::new("peaks", None, false);
        slave.setup_experiment(None, 0.0, None).unwrap();
        slave.enter_initialization_mode().unwrap();
        slave.set_real(&[vr::OMEGA], &[120.0]).unwrap();
        slave.exit_initialization_mode().unwrap();
        let mut peak: f64 = 0.0;
        for i in 0..250_000 {
            let t = i as f64 * 1e-4;
            slave.do_step(t, 1e-4).unwrap();
            if t > 24.0 {
                let mut y = [0.0];
                slave.get_real(&[vr::Y_D], &mut y).unwrap();
                peak = peak.max(y[0].abs());
            }
        }
        // Peaks sampled every 1e-4 s fall short by at most 1 − cos(120·1e-4/2) ≈ 2e-5.
        assert!((peak - r.amplitude).abs() < 3e-5 * r.amplitude, "{peak} vs {}", r.amplitude);
        assert!(peak <= r.amplitude * (1.0 + 1e-9));
    }

    #[test]
    fn wrap_keeps_angles_in_range() {
        assert!((wrap(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
        assert!((wrap(-0.5) + 0.5).abs() < 1e-15);
    }
}
