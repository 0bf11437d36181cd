//! Shared set-up of the benchmarks: the FMUs they run, built once.

use std::path::PathBuf;

/// Builds `TractorEngine.fmu` (release) into the target directory and returns its path.
pub fn tractor_fmu() -> PathBuf {
    fmu_build::build_tractor_engine(&fmu_build::target_dir().join("fmu"), true).expect("building TractorEngine.fmu")
}

/// Assembles the field-work system and returns its SSP folder.
pub fn field_work() -> PathBuf {
    studies::field_work::assemble(&fmu_build::target_dir().join("benchmarks")).expect("assembling field-work").folder
}

/// The field-work run every benchmark times: 10 s in 1 ms Jacobi steps, the variables of the
/// field-work plot recorded.
pub fn field_work_options() -> cosim::Options {
    cosim::Options {
        start: Some(0.0),
        stop: Some(10.0),
        step: 1e-3,
        algorithm: cosim::Algorithm::Jacobi,
        record: studies::field_work::RECORDED.iter().map(|s| s.to_string()).collect(),
        progress: false,
        extrapolate_inputs: false,
    }
}
