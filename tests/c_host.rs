//! TractorEngine.fmu driven by a plain C host (`c/host.c` with the project's own FMI 2.0
//! declarations in `fmi2-sys/include/fmi2_api.h`), compiled here with the C compiler the `cc` crate finds:
//! the packaged binary, loaded with `dlopen` by a separate C process, reaches the steady-state
//! amplitude of the paper and rejects a step at the wrong time. A missing C compiler fails the
//! test.

use std::path::{Path, PathBuf};
use std::process::Command;

use tractor_engine::interface::{vr, INFO};

/// The paper's steady-state amplitude of `y_d` at 200 rad/s with the default parameters, m.
const EXPECTED_AMPLITUDE: f64 = 0.5500e-3;

/// The Rust target this test was built for, as the `cc` crate names it (there is no `TARGET`
/// variable outside build scripts). The FMU is built for linux64 only, so the test is too.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn target_triple() -> String {
    format!("{}-unknown-linux-gnu", std::env::consts::ARCH)
}

/// Compiles `c/host.c` into an executable of its own under the target directory.
fn compile_host() -> PathBuf {
    let sources = Path::new(env!("CARGO_MANIFEST_DIR")).join("c");
    let out = fmu_build::target_dir().join("fmu-tests").join(format!("c-host-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let exe = out.join("host");
    let triple = target_triple();
    let compiler = cc::Build::new()
        .cargo_metadata(false)
        .target(&triple)
        .host(&triple)
        .opt_level(2)
        .debug(false)
        .warnings(true)
        .extra_warnings(true)
        .std("c11")
        .include(&sources)
        .include(fmi2_sys::C_INCLUDE_DIR)
        .try_get_compiler()
        .unwrap_or_else(|e| panic!("no C compiler for {triple}: {e}"));
    let mut command = compiler.to_command();
    command.arg(sources.join("host.c")).arg("-o").arg(&exe).args(["-ldl", "-lm"]);
    let output = command.output().unwrap_or_else(|e| panic!("cannot run the C compiler {:?}: {e}", compiler.path()));
    assert!(
        output.status.success(),
        "compiling c/host.c failed ({}): {command:?}\n{}",
        output.status,
        String::from_utf8_lossy(&output.stderr)
    );
    exe
}

/// A `file://` URI of an absolute path, percent-encoding every byte outside the unreserved set.
fn file_uri(path: &Path) -> String {
    let mut uri = String::from("file://");
    for &byte in path.as_os_str().as_encoded_bytes() {
        match byte {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'.' | b'_' | b'~' | b'/' => uri.push(byte as char),
            _ => uri.push_str(&format!("%{byte:02X}")),
        }
    }
    uri
}

#[test]
fn c_host_runs_the_fmu_to_the_papers_amplitude_and_sees_a_rejected_step() {
    let host = compile_host();
    let fmu = fmu_tests::unpacked_tractor_fmu();
    let library = fmu.join("binaries/linux64/TractorEngine.so");
    assert!(library.is_file(), "{} missing", library.display());

    let output = Command::new(&host)
        .arg(&library)
        .arg(INFO.guid)
        .arg(file_uri(&fmu.join("resources")))
        .arg(vr::OMEGA.to_string())
        .arg(vr::Y_D.to_string())
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", host.display()));
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "the C host failed ({})\nstdout:\n{stdout}\nstderr:\n{stderr}", output.status);

    // The one message the FMU logged is the rejection of the step at the wrong time.
    assert!(
        stderr.contains("[c-host] Error logStatusError: fmi2DoStep: currentCommunicationPoint"),
        "the rejected step's message did not reach the C logger:\n{stderr}"
    );

    let amplitude: f64 = stdout
        .lines()
        .find_map(|line| line.strip_prefix("amplitude_y_d="))
        .unwrap_or_else(|| panic!("no amplitude_y_d= line in the host's output:\n{stdout}"))
        .trim()
        .parse()
        .expect("amplitude_y_d is a number");
    let relative = (amplitude - EXPECTED_AMPLITUDE).abs() / EXPECTED_AMPLITUDE;
    assert!(
        relative < 0.01,
        "amplitude of y_d {amplitude:e} m is {:.2} % off the expected {EXPECTED_AMPLITUDE:e} m",
        100.0 * relative
    );

    let _ = std::fs::remove_dir_all(host.parent().unwrap());
}
