//! Shared set-up of the benchmarks: the FMUs they run, built once.

use std::path::PathBuf;

/// Builds `TractorEngine.fmu` (release) into the target directory and returns its path.
pub fn tractor_fmu() -> PathBuf {
    fmu_build::build_tractor_engine(&fmu_build::target_dir().join("fmu"), &fmu_build::Options::release()).expect("building TractorEngine.fmu")
}

/// The four inputs a coupled system feeds TractorEngine (omega, c_d, alpha_d, M_res) and the
/// four outputs it reads (y_d, phi, F_d, y1): value references of the set + step + get loop.
pub fn tractor_references(fmu: &fmi_import::Fmu) -> ([u32; 4], [u32; 4]) {
    let reference = |name: &str| fmu.variable(name).expect("a TractorEngine variable").value_reference;
    (["omega", "c_d", "alpha_d", "M_res"].map(reference), ["y_d", "phi", "F_d", "y1"].map(reference))
}

/// An instance of `fmu` initialized at t = 0 with its start values, ready to step.
pub fn stepping_instance(fmu: &fmi_import::Fmu, name: &str) -> fmi_import::Instance {
    stepping_instance_with(fmu, name, &[])
}

/// [`stepping_instance`] with the Real parameters `parameters` (name, value) set before
/// initialization.
pub fn stepping_instance_with(fmu: &fmi_import::Fmu, name: &str, parameters: &[(&str, f64)]) -> fmi_import::Instance {
    let mut instance = fmu.instantiate(name, false).expect("instantiating");
    for &(parameter, value) in parameters {
        let vr = fmu.variable(parameter).unwrap_or_else(|e| panic!("{parameter}: {e}")).value_reference;
        instance.set_real(&[vr], &[value]).unwrap_or_else(|e| panic!("setting {parameter}: {e}"));
    }
    instance.setup_experiment(None, 0.0, None).expect("fmi2SetupExperiment");
    instance.enter_initialization_mode().expect("fmi2EnterInitializationMode");
    instance.exit_initialization_mode().expect("fmi2ExitInitializationMode");
    instance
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
