//! Shared helpers of the integration tests: the packaged FMU, a raw FMI 2.0 host that loads
//! its binary with `dlopen` and records what the FMU logs, and a call-sequence fuzzer of the
//! C API ([`fuzz`]; run it with `cargo run --release -p fmu-tests --bin fmi2-fuzz`).

pub mod fuzz;
pub mod host;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// `TractorEngine.fmu`, built (release) and packaged once per test process by the same code as
/// the `fmu-build` command.
pub fn tractor_fmu() -> &'static Path {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    FMU.get_or_init(|| {
        let out = fmu_build::target_dir().join("fmu");
        fmu_build::build_tractor_engine(&out, &fmu_build::Options::release()).unwrap_or_else(|e| panic!("building TractorEngine.fmu: {e}"))
    })
}

/// The FMU unpacked into a folder of its own under the target directory; returns the folder.
pub fn unpacked_tractor_fmu() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = fmu_build::target_dir().join("fmu-tests").join(format!("TractorEngine-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let file = std::fs::File::open(tractor_fmu()).expect("the FMU exists");
        zip::ZipArchive::new(file).expect("the FMU is a zip archive").extract(&dir).expect("unpacking the FMU");
        dir
    })
}

/// `BouncingMass.fmu` (the event model), built and unpacked once per test process; returns the
/// folder.
pub fn unpacked_bouncing_mass_fmu() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let fmu = fmu_build::build_bouncing_mass(&fmu_build::target_dir().join("fmu"), &fmu_build::Options::release())
            .unwrap_or_else(|e| panic!("building BouncingMass.fmu: {e}"));
        let dir = fmu_build::target_dir().join("fmu-tests").join(format!("BouncingMass-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let file = std::fs::File::open(fmu).expect("the FMU exists");
        zip::ZipArchive::new(file).expect("the FMU is a zip archive").extract(&dir).expect("unpacking the FMU");
        dir
    })
}

/// The Python environment of the interop tests (fmpy, numpy, lxml, pytest from PyPI), created
/// in `<workspace>/.venv-interop` on first use and refreshed when `interop/requirements.txt`
/// changes. Returns the environment's `python`. A missing `python3` or a failed install fails
/// the calling test: interop tests are never skipped.
pub fn python_env() -> PathBuf {
    static PYTHON: OnceLock<PathBuf> = OnceLock::new();
    PYTHON
        .get_or_init(|| {
            let root = fmu_build::workspace_root();
            let venv = root.join(".venv-interop");
            let requirements = root.join("tests/interop/requirements.txt");
            let wanted = std::fs::read_to_string(&requirements).expect("tests/interop/requirements.txt");
            let stamp = venv.join("installed-requirements.txt");
            let python = venv.join("bin/python");
            if std::fs::read_to_string(&stamp).ok().as_deref() == Some(wanted.as_str()) && python.is_file() {
                return python;
            }
            let run = |program: &Path, args: &[&str]| {
                let status = std::process::Command::new(program)
                    .args(args)
                    .status()
                    .unwrap_or_else(|e| panic!("cannot run {}: {e}", program.display()));
                assert!(status.success(), "{} {} failed: {status}", program.display(), args.join(" "));
            };
            run(Path::new("python3"), &["-m", "venv", venv.to_str().unwrap()]);
            run(&python, &["-m", "pip", "install", "--quiet", "--disable-pip-version-check", "-r", requirements.to_str().unwrap()]);
            std::fs::write(&stamp, wanted).expect("writing the requirements stamp");
            python
        })
        .clone()
}
