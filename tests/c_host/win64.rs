//! Windows binaries: TractorEngine.fmu and a moc-compiled FMU built with `binaries/win64`
//! beside `binaries/linux64`, and the DLL run in the project's Windows C host (`c/host.c`
//! compiled with mingw-w64) under wine. The DLL exports exactly the FMI 2.0 functions, imports
//! only Windows' own DLLs, holds no XML, zip or importer code, and gives the Linux binary's
//! steady-state amplitude (both are the same Rust code compiled for two targets; what may differ
//! is the C library's `sin` and `cos`): to 1e-12 for TractorEngine, 1e-9 for the moc FMU,
//! whose integrator's step-size control reacts to those differences. The tools (a Rust toolchain for win64,
//! mingw-w64, wine) are installed from Debian's packages where missing; a machine without them
//! fails this test.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

use fmu_build::{Options, Platform};
use fmu_tests::c_hosts::{compiled_host, prepare_wine, run_host, windows_tools, Scenario};

/// The paper's steady-state amplitude of `y_d` at 200 rad/s with the default parameters, m.
const EXPECTED_AMPLITUDE: f64 = 0.5500e-3;

/// The DLLs of Windows itself that the Rust standard library's Windows code imports; anything
/// else (a mingw runtime such as `libgcc_s_seh-1.dll` or `libwinpthread-1.dll`) would have to
/// be shipped beside the FMU's binary, which FMI 2.0 does not provide for.
const SYSTEM_DLLS: &[&str] = &[
    "api-ms-win-core-synch-l1-2-0.dll",
    "advapi32.dll",
    "bcrypt.dll",
    "bcryptprimitives.dll",
    "kernel32.dll",
    "msvcrt.dll",
    "ntdll.dll",
    "ucrtbase.dll",
    "userenv.dll",
    "ws2_32.dll",
];

fn both_platforms() -> Options {
    Options {
        release: true,
        platforms: vec![Platform::Linux64, Platform::Win64],
    }
}

/// Unpacks `fmu` into a fresh folder `dir` and returns it.
fn unpack(fmu: &Path, dir: PathBuf) -> PathBuf {
    let _ = std::fs::remove_dir_all(&dir);
    let file = std::fs::File::open(fmu).unwrap_or_else(|e| panic!("{}: {e}", fmu.display()));
    zip::ZipArchive::new(file)
        .expect("the FMU is a zip archive")
        .extract(&dir)
        .expect("unpacking the FMU");
    dir
}

/// The files under `binaries/` of an unpacked FMU, as paths relative to it.
fn binaries(fmu: &Path) -> BTreeSet<String> {
    let mut found = BTreeSet::new();
    for platform in std::fs::read_dir(fmu.join("binaries")).unwrap() {
        let platform = platform.unwrap();
        for file in std::fs::read_dir(platform.path()).unwrap() {
            let name = file.unwrap().file_name();
            found.insert(format!(
                "binaries/{}/{}",
                platform.file_name().to_string_lossy(),
                name.to_string_lossy()
            ));
        }
    }
    found
}

/// The text of an FMU's `modelDescription.xml` without its `generationDateAndTime`.
fn model_description_of(fmu_file: &Path) -> String {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu_file).unwrap()).unwrap();
    let text = std::io::read_to_string(archive.by_name("modelDescription.xml").unwrap()).unwrap();
    let start = text
        .find("generationDateAndTime=\"")
        .expect("a generationDateAndTime");
    let end = start + text[start..].find("\" ").unwrap();
    format!("{}{}", &text[..start], &text[end + 2..])
}

/// `x86_64-w64-mingw32-objdump -p` of a DLL: its exported names and its imported DLLs.
fn exports_and_imports(dll: &Path) -> (BTreeSet<String>, BTreeSet<String>) {
    let output = Command::new("x86_64-w64-mingw32-objdump")
        .arg("-p")
        .arg(dll)
        .output()
        .expect("running objdump");
    assert!(
        output.status.success(),
        "objdump -p {} failed: {}",
        dll.display(),
        String::from_utf8_lossy(&output.stderr)
    );
    let text = String::from_utf8_lossy(&output.stdout);
    let imports = text
        .lines()
        .filter_map(|l| l.trim().strip_prefix("DLL Name: "))
        .map(|n| n.to_ascii_lowercase())
        .collect();
    // The export name table: lines "\t[   3] fmi2DoStep" after its heading, up to a blank line.
    let table = text
        .split("[Ordinal/Name Pointer] Table")
        .nth(1)
        .expect("an export name table");
    let exports = table
        .lines()
        .skip(1)
        .take_while(|l| !l.trim().is_empty())
        .map(|l| l.rsplit(']').next().unwrap().trim().to_owned())
        .collect();
    (exports, imports)
}

/// The DLL exports the FMI 2.0 functions of both interfaces and nothing else, imports only
/// Windows' own DLLs, and holds none of the XML, zip or importer crates.
fn check_dll(dll: &Path) {
    let (exports, imports) = exports_and_imports(dll);
    let fmi: BTreeSet<String> = [
        fmi2_sys::COMMON_FUNCTIONS,
        fmi2_sys::MODEL_EXCHANGE_FUNCTIONS,
        fmi2_sys::CO_SIMULATION_FUNCTIONS,
    ]
    .concat()
    .into_iter()
    .map(str::to_owned)
    .collect();
    assert_eq!(fmi.len(), 44);
    assert_eq!(
        exports,
        fmi,
        "{} exports other than the FMI 2.0 functions",
        dll.display()
    );
    let foreign: Vec<_> = imports
        .iter()
        .filter(|name| !SYSTEM_DLLS.contains(&name.as_str()))
        .collect();
    assert!(
        foreign.is_empty(),
        "{} imports DLLs that are not Windows' own: {foreign:?}",
        dll.display()
    );

    let foreign = fmu_tests::foreign_crates_in(dll);
    assert!(
        foreign.is_empty(),
        "{} contains code of {foreign:?}",
        dll.display()
    );
}

/// Runs the C host's scenario on both binaries of an unpacked FMU and checks the Windows run
/// against the paper's amplitude and, to `agreement` relative, the Linux run; `label` names the
/// FMU in the printed amplitudes.
fn run_on_both(label: &str, fmu: &Path, model_identifier: &str, scenario: &Scenario, agreement: f64) {
    let linux = run_host(
        compiled_host(Platform::Linux64),
        Platform::Linux64,
        &fmu.join(format!("binaries/linux64/{model_identifier}.so")),
        scenario,
    );
    let windows = run_host(
        compiled_host(Platform::Win64),
        Platform::Win64,
        &fmu.join(format!("binaries/win64/{model_identifier}.dll")),
        scenario,
    );

    assert!(
        windows
            .stderr
            .contains("[c-host] Error logStatusError: fmi2DoStep: currentCommunicationPoint"),
        "the rejected step's message did not reach the Windows host's logger:\n{}",
        windows.stderr
    );
    let off_paper = (windows.amplitude - EXPECTED_AMPLITUDE).abs() / EXPECTED_AMPLITUDE;
    assert!(
        off_paper < 0.01,
        "win64 amplitude {:e} m is {:.2} % off {EXPECTED_AMPLITUDE:e} m",
        windows.amplitude,
        100.0 * off_paper
    );
    let off_linux = (windows.amplitude - linux.amplitude).abs() / linux.amplitude;
    assert!(
        off_linux <= agreement,
        "win64 amplitude {:.17e} m differs from linux64's {:.17e} m by {off_linux:e} relative",
        windows.amplitude,
        linux.amplitude
    );
    eprintln!("{label}: amplitude linux64 {:.17e} m, win64 {:.17e} m ({off_linux:.1e} relative)", linux.amplitude, windows.amplitude);
}

/// One test for both FMUs: the first Windows build compiles the standard library (and
/// nalgebra) for the target, which the second reuses, and the two would wait for each other on
/// the cross target folder's lock anyway; as one test they occupy one test thread, and the
/// other tests of the program run beside them.
#[test]
fn windows_binaries_run_in_a_windows_host_as_the_linux_ones_do() {
    windows_tools();
    prepare_wine();
    a_moc_fmu_gets_a_windows_binary_the_same_way();
    tractor_engine_fmu_with_a_windows_binary_runs_in_a_windows_host_as_on_linux();
}

fn tractor_engine_fmu_with_a_windows_binary_runs_in_a_windows_host_as_on_linux() {
    let out = fmu_build::target_dir().join("fmu-tests/win64");
    let fmu_file =
        fmu_build::build_tractor_engine(&out, &both_platforms()).unwrap_or_else(|e| panic!("{e}"));
    let fmu = unpack(
        &fmu_file,
        out.join(format!("TractorEngine-{}", std::process::id())),
    );

    let expected: BTreeSet<String> = [
        "binaries/linux64/TractorEngine.so",
        "binaries/win64/TractorEngine.dll",
    ]
    .into_iter()
    .map(str::to_owned)
    .collect();
    assert_eq!(binaries(&fmu), expected);
    assert_eq!(
        model_description_of(&fmu_file),
        model_description_of(fmu_tests::tractor_fmu()),
        "the Windows binary changed modelDescription.xml"
    );
    check_dll(&fmu.join("binaries/win64/TractorEngine.dll"));

    use tractor_engine::interface::{vr, INFO};
    let scenario = Scenario {
        guid: INFO.guid,
        resources: None,
        omega: vr::OMEGA,
        y_d: vr::Y_D,
    };
    // The solution is a matrix exponential applied step by step: the two binaries differ only in
    // the last bits of the C library's sin and cos (measured: 7.9e-16).
    run_on_both("fmu-build TractorEngine.fmu", &fmu, "TractorEngine", &scenario, 1e-12);
    let _ = std::fs::remove_dir_all(&fmu);
}

fn a_moc_fmu_gets_a_windows_binary_the_same_way() {
    let root = fmu_build::workspace_root();
    let out = fmu_build::target_dir().join("fmu-tests/win64-moc");
    let text = std::fs::read_to_string(root.join("examples/TractorEngine.mo")).unwrap();
    let file = moc::syntax::SourceFile::new("TractorEngine.mo", text);
    let both = both_platforms().platforms;
    let fmu_file = moc::build_fmu_for(&file, None, &out, &both).unwrap_or_else(|e| panic!("{e}"));
    let fmu = unpack(
        &fmu_file,
        out.join(format!("TractorEngine-{}", std::process::id())),
    );

    let description = std::fs::read_to_string(fmu.join("modelDescription.xml")).unwrap();
    let description = modeldesc::read(&description).unwrap_or_else(|e| panic!("{e}"));
    let identifier = &description
        .co_simulation
        .as_ref()
        .expect("a Co-Simulation FMU")
        .model_identifier;
    let expected: BTreeSet<String> = [
        format!("binaries/linux64/{identifier}.so"),
        format!("binaries/win64/{identifier}.dll"),
    ]
    .into_iter()
    .collect();
    assert_eq!(binaries(&fmu), expected);
    check_dll(&fmu.join(format!("binaries/win64/{identifier}.dll")));

    let reference = |name: &str| {
        let variable = description.model_variables.iter().find(|v| v.name == name);
        variable
            .unwrap_or_else(|| panic!("the moc FMU has no {name}"))
            .value_reference
    };
    let scenario = Scenario {
        guid: &description.guid,
        resources: None,
        omega: reference("omega"),
        y_d: reference("y_d"),
    };
    // The compiled model is integrated with error control at the runtime's default tolerance
    // (1e-8; the host sets none): last-bit differences of sin and cos move its step sizes a
    // little, and the result by far less than the tolerance (measured: 2.5e-11).
    run_on_both("moc examples/TractorEngine.mo", &fmu, identifier, &scenario, 1e-9);
    let _ = std::fs::remove_dir_all(&fmu);
}
