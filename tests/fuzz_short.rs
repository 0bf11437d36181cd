//! A short run of the call-sequence fuzzer ([`fmu_tests::fuzz`]) against the packaged
//! TractorEngine binary: 200,000 calls from a fixed seed, every invariant held. Longer runs:
//! `cargo run --release -p fmu-tests --bin fmi2-fuzz -- --calls 10000000 --seed 7`
//! (docs/robustness.md).

use fmu_tests::fuzz;

#[test]
fn two_hundred_thousand_random_calls_break_no_invariant() {
    let binary = fmu_tests::unpacked_tractor_fmu().join("binaries/linux64/TractorEngine.so");
    let symbols = fuzz::symbols::Symbols::load(&binary).unwrap();
    let report = fuzz::run(&symbols, &tractor_engine::interface::INFO, 200_000, 20240611);
    let text = fuzz::render(&report);
    eprintln!("{text}");
    assert_eq!(report.calls, 200_000);
    assert!(report.missing_functions.is_empty(), "every FMI 2.0 function is fuzzed: {text}");
    assert!(report.findings.is_empty(), "{text}");
    // The run reached the interesting places: steps that succeeded and steps refused.
    let steps = report.statuses.get("fmi2DoStep").copied().unwrap_or_default();
    assert!(steps[0] > 1000 && steps[2] > 0 && steps[3] > 1000, "fmi2DoStep statuses {steps:?}");
}

/// The event model: state events inside `fmi2DoStep`, event iteration in Model Exchange.
#[test]
fn random_calls_into_the_event_model_break_no_invariant() {
    let binary = fmu_tests::unpacked_bouncing_mass_fmu().join("binaries/linux64/BouncingMass.so");
    let symbols = fuzz::symbols::Symbols::load(&binary).unwrap();
    let report = fuzz::run(&symbols, &bouncing_mass::interface::INFO, 50_000, 7);
    let text = fuzz::render(&report);
    eprintln!("{text}");
    assert!(report.missing_functions.is_empty(), "{text}");
    assert!(report.findings.is_empty(), "{text}");
}
