//! TractorEngine.fmu driven by a plain C host (`c/host.c` with the project's own FMI 2.0
//! declarations in `fmi2-sys/include/fmi2_api.h`), compiled here with the C compiler the `cc`
//! crate finds: the packaged binary, loaded with `dlopen` by a separate C process, reaches the
//! steady-state amplitude of the paper and rejects a step at the wrong time. A missing C
//! compiler fails the test. The same host under wine loads the Windows binary ([`win64`]).

mod win64;

use fmu_build::Platform;
use fmu_tests::c_hosts::{compiled_host, run_host, Scenario};
use tractor_engine::interface::{vr, INFO};

/// The paper's steady-state amplitude of `y_d` at 200 rad/s with the default parameters, m.
const EXPECTED_AMPLITUDE: f64 = 0.5500e-3;

#[test]
fn c_host_runs_the_fmu_to_the_papers_amplitude_and_sees_a_rejected_step() {
    let fmu = fmu_tests::unpacked_tractor_fmu();
    let library = fmu.join("binaries/linux64/TractorEngine.so");
    assert!(library.is_file(), "{} missing", library.display());

    let scenario = Scenario {
        guid: INFO.guid,
        resources: Some(&fmu.join("resources")),
        omega: vr::OMEGA,
        y_d: vr::Y_D,
    };
    let run = run_host(
        compiled_host(Platform::Linux64),
        Platform::Linux64,
        &library,
        &scenario,
    );

    // The one message the FMU logged is the rejection of the step at the wrong time.
    assert!(
        run.stderr
            .contains("[c-host] Error logStatusError: fmi2DoStep: currentCommunicationPoint"),
        "the rejected step's message did not reach the C logger:\n{}",
        run.stderr
    );
    let relative = (run.amplitude - EXPECTED_AMPLITUDE).abs() / EXPECTED_AMPLITUDE;
    assert!(
        relative < 0.01,
        "amplitude of y_d {:e} m is {:.2} % off the expected {EXPECTED_AMPLITUDE:e} m",
        run.amplitude,
        100.0 * relative
    );
}
