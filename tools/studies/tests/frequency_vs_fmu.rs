//! The frequency response (one complex solve per speed, in-process model) against the steady
//! state of TractorEngine.fmu run in the time domain through `fmi-import` — the packaged
//! product, its exact stepper — from rest until the start transient has died out.
//!
//! From the time-domain run, each output's amplitude and phase come from a least-squares fit
//! of `y = P·sin ψ + Q·cos ψ + c` to one second of samples (ψ = K·θ read from the FMU, `c` the
//! static part of the reaction moment): amplitude `√(P² + Q²)`, phase `atan2(Q, P)`, which is
//! what the frequency response means by `y = |Y|·sin(ψ + arg Y)`.

use fmu_runtime::nalgebra::{Matrix3, Vector3};
use studies::frequency::{frequency_response, FrequencyError};
use tractor_engine::TractorEngine;

/// TractorEngine.fmu, built once for the tests of this file (which run in parallel).
fn tractor_fmu() -> std::path::PathBuf {
    static FMU: std::sync::OnceLock<std::path::PathBuf> = std::sync::OnceLock::new();
    FMU.get_or_init(|| fmu_build::build_tractor_engine(&fmu_build::target_dir().join("fmu"), &fmu_build::Options::release()).unwrap()).clone()
}

const OUTPUTS: [&str; 6] = ["y_d", "phi", "y1", "y2", "F_d", "delta"];

/// Amplitude and phase of each of [`OUTPUTS`] in the FMU's steady state at `omega`.
fn time_domain(fmu: &fmi_import::Fmu, parameters: &[(&str, f64)], omega: f64) -> Vec<(f64, f64)> {
    let reference = |name: &str| fmu.variable(name).unwrap_or_else(|e| panic!("{name}: {e}")).value_reference;
    let mut instance = fmu.instantiate("time-domain", false).unwrap();
    instance.setup_experiment(None, 0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    for &(name, value) in parameters.iter().chain(&[("omega", omega)]) {
        instance.set_real(&[reference(name)], &[value]).unwrap();
    }
    instance.exit_initialization_mode().unwrap();
    let mut k = [0];
    instance.get_integer(&[reference("k")], &mut k).unwrap();
    let k = k[0] as f64;
    let h = 1e-3;
    // The slowest free mode decays as e^(−1.1 t): after 30 s, 5e-15 of the start transient is left.
    let (settle, sampled) = (30_000, 1_000);
    let outputs: Vec<u32> = OUTPUTS.iter().map(|n| reference(n)).collect();
    let theta = reference("theta");
    let mut samples = Vec::with_capacity(sampled);
    for i in 0..settle + sampled {
        instance.do_step(i as f64 * h, h).unwrap();
        if i >= settle {
            let mut y = vec![0.0; outputs.len()];
            instance.get_real(&outputs, &mut y).unwrap();
            let mut t = [0.0];
            instance.get_real(&[theta], &mut t).unwrap();
            samples.push((k * t[0], y));
        }
    }
    (0..OUTPUTS.len())
        .map(|j| {
            let (mut normal, mut rhs) = (Matrix3::zeros(), Vector3::zeros());
            for (psi, y) in &samples {
                let row = Vector3::new(psi.sin(), psi.cos(), 1.0);
                normal += row * row.transpose();
                rhs += row * y[j];
            }
            let fit = normal.lu().solve(&rhs).expect("a well-posed fit");
            (fit[0].hypot(fit[1]), fit[1].atan2(fit[0]))
        })
        .collect()
}

#[test]
fn amplitudes_and_phases_equal_the_fmus_steady_state() {
    let fmu = fmi_import::Fmu::open(tractor_fmu()).unwrap();
    type Case<'a> = (&'a [(&'a str, f64)], &'a [f64]);
    let cases: [Case; 2] = [
        (&[("c_d", 300e3), ("alpha_d", 3000.0)], &[50.0, 80.0, 110.0, 140.0, 170.0, 200.0]),
        (&[("c_d", 250e3), ("alpha_d", 6000.0), ("M_res", 2000.0)], &[60.0, 125.0, 190.0]),
    ];
    let (mut worst_amplitude, mut worst_phase) = (0.0f64, 0.0f64);
    for (parameters, speeds) in cases {
        let response = frequency_response(&TractorEngine::default(), parameters, "omega", speeds).unwrap();
        for (point, &omega) in response.points.iter().zip(speeds) {
            let measured = time_domain(&fmu, parameters, omega);
            for (name, (amplitude, phase)) in OUTPUTS.iter().zip(measured) {
                let i = response.output(name).unwrap();
                let relative = (point.amplitude[i] - amplitude).abs() / amplitude;
                let turned = (point.phase[i] - phase + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
                assert!(relative <= 1e-6, "{name} at {omega} rad/s, {parameters:?}: amplitude {} vs {amplitude} ({relative:e})", point.amplitude[i]);
                assert!(turned.abs() <= 1e-6, "{name} at {omega} rad/s, {parameters:?}: phase {} vs {phase}", point.phase[i]);
                worst_amplitude = worst_amplitude.max(relative);
                worst_phase = worst_phase.max(turned.abs());
            }
        }
    }
    println!("largest difference: amplitude {worst_amplitude:e} relative, phase {worst_phase:e} rad");
}

/// A support with a cubic term has no linear form, so no frequency response.
#[test]
fn a_non_linear_support_is_refused() {
    let e = frequency_response(&TractorEngine::default(), &[("c_d3", 1e10)], "omega", &[100.0]).unwrap_err();
    assert_eq!(e, FrequencyError::NotLinear);
}

/// The study runner (`studies doe`: the FMU through `fmi-import`, the response read from the
/// state at the end of the run) gives the frequency response's amplitudes and phases, also
/// under a constant reaction moment, whose static deflection is no part of the vibration.
#[test]
fn the_study_runner_reads_the_frequency_response() {
    let fmu = fmi_import::Fmu::open(tractor_fmu()).unwrap();
    let points = "omega, c_d, alpha_d, M_res\n60, 250e3, 3000, 0\n150, 300e3, 3000, 2000\n190, 350e3, 6000, 5000\n";
    let study = studies::doe::parse_points(points, std::path::Path::new("points.csv")).unwrap();
    let outcomes = studies::doe::run(&fmu, &study, studies::SteadyState::default(), false).unwrap();
    for (row, outcome) in points.lines().skip(1).zip(&outcomes) {
        let v: Vec<f64> = row.split(',').map(|x| x.trim().parse().unwrap()).collect();
        let parameters = [("c_d", v[1]), ("alpha_d", v[2]), ("M_res", v[3])];
        let r = frequency_response(&TractorEngine::default(), &parameters, "omega", &[v[0]]).unwrap();
        let (y_d, f_d) = (r.output("y_d").unwrap(), r.output("F_d").unwrap());
        let p = &r.points[0];
        for (what, measured, expected) in [
            ("y_d amplitude", outcome.amplitude_y_d, p.amplitude[y_d]),
            ("F_d amplitude", outcome.amplitude_f_d, p.amplitude[f_d]),
        ] {
            assert!((measured - expected).abs() <= 1e-6 * expected, "{row}: {what} {measured} vs {expected}");
        }
        for (what, measured, expected) in [("y_d phase", outcome.phase_y_d, p.phase[y_d]), ("F_d phase", outcome.phase_f_d, p.phase[f_d])] {
            let turned = (measured - expected + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
            assert!(turned.abs() <= 1e-6, "{row}: {what} {measured} vs {expected}");
        }
    }
}
