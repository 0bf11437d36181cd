//! Shared helpers of the integration tests: the packaged FMU, a raw FMI 2.0 host that loads
//! its binary with `dlopen` and records what the FMU logs ([`host`]), the plain C host run as a
//! process on Linux or under wine ([`c_hosts`]), and a call-sequence fuzzer of the C API
//! ([`fuzz`]; run it with `cargo run --release -p fmu-tests --bin fmi2-fuzz`).

pub mod c_hosts;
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
            // No byte-compiling of every installed module (a third of the install): Python compiles
            // what the suites import when they import it.
            run(&python, &["-m", "pip", "install", "--quiet", "--no-compile", "--disable-pip-version-check", "-r", requirements.to_str().unwrap()]);
            std::fs::write(&stamp, wanted).expect("writing the requirements stamp");
            python
        })
        .clone()
}

/// The crates an FMU binary must not link (XML, zip and importer code). Symbol names carry their
/// crate's name, so each is recognised by its name anywhere in the binary; but for `zip`, also a
/// module of the standard library (`core::iter::adapters::zip`), which is recognised by its
/// types and by its name as the root of a symbol path ([`crate_root_in`]).
const FOREIGN_CRATES: &[(&str, &[&str])] = &[
    ("quick_xml", &["quick_xml"]),
    ("serde", &["serde"]),
    ("modeldesc", &["modeldesc"]),
    ("zip", &["ZipArchive", "ZipWriter"]),
    ("libloading", &["libloading"]),
    ("fmu_build", &["fmu_build"]),
    ("fmu_package", &["fmu_package"]),
];

/// Whether a mangled symbol in `bytes` has crate `name` as its root: `_ZN<len><name>` in the
/// legacy mangling, `C<len><name>` or `Cs<base-62>_<len><name>` in v0 (RFC 2603), where a
/// module of the same name inside another crate follows `N<namespace>` instead.
fn crate_root_in(bytes: &[u8], name: &str) -> bool {
    let ident = format!("{}{name}", name.len());
    let legacy = format!("ZN{ident}");
    let found = |needle: &[u8]| bytes.windows(needle.len()).any(|w| w == needle);
    if found(legacy.as_bytes()) {
        return true;
    }
    let mut at = 0;
    while let Some(offset) = bytes[at..]
        .windows(ident.len())
        .position(|w| w == ident.as_bytes())
    {
        let before = &bytes[..at + offset];
        let v0_root = match before.last() {
            Some(b'C') => true,
            Some(b'_') => {
                // `Cs<base-62>_` ends the letters and digits before the underscore.
                let run = before[..before.len() - 1]
                    .iter()
                    .rev()
                    .take_while(|b| b.is_ascii_alphanumeric())
                    .count();
                before[before.len() - 1 - run..]
                    .windows(2)
                    .any(|w| w == b"Cs")
            }
            _ => false,
        };
        if v0_root {
            return true;
        }
        at += offset + 1;
    }
    false
}

/// Which of the crates an FMU binary must not link left marks in `binary` (see
/// [`FOREIGN_CRATES`]); panics unless the runtime's and nalgebra's names are there, so that an
/// empty answer means something.
pub fn foreign_crates_in(binary: &Path) -> Vec<&'static str> {
    let bytes = std::fs::read(binary).unwrap_or_else(|e| panic!("{}: {e}", binary.display()));
    let contains = |needle: &str| bytes.windows(needle.len()).any(|w| w == needle.as_bytes());
    assert!(
        contains("fmu_runtime") && contains("nalgebra"),
        "symbol names expected in {}",
        binary.display()
    );
    FOREIGN_CRATES
        .iter()
        .filter(|(name, marks)| marks.iter().any(|m| contains(m)) || crate_root_in(&bytes, name))
        .map(|(name, _)| *name)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::crate_root_in;

    #[test]
    fn crate_roots_are_told_from_modules_of_the_same_name() {
        let std_zip =
            b"_RNvXNtNtCs88cxgSxCawn_5alloc3vec14spec_fromINtNtB1m_3zip3ZipINtNtNtB1q_5slice";
        assert!(!crate_root_in(std_zip, "zip"));
        assert!(crate_root_in(
            b"_RNvMNtCs1a2B_3zip4read10ZipArchive3new",
            "zip"
        ));
        assert!(crate_root_in(b"_RNvNtC3zip4read3new", "zip"));
        assert!(crate_root_in(
            b"_ZN3zip4read10ZipArchive3new17h0123456789abcdefE",
            "zip"
        ));
        assert!(!crate_root_in(
            b"_ZN4core4iter8adapters3zip3Zip4next17h0123456789abcdefE",
            "zip"
        ));
    }
}
