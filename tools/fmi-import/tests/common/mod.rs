//! What the importer's tests share: the built TractorEngine.fmu, the C test FMU Probe
//! (`c/probe.c`) compiled and packaged on the fly, and writing `.fmu` archives.

#![allow(dead_code)] // each test binary uses a part

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// TractorEngine.fmu, built once per test binary into `target/fmu`.
pub fn tractor_engine() -> &'static Path {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    FMU.get_or_init(|| {
        fmu_build::build_tractor_engine(&fmu_build::target_dir().join("fmu"), &fmu_build::Options::release())
            .unwrap_or_else(|e| panic!("building TractorEngine.fmu: {e}"))
    })
}

/// The model description of Probe, with `guid` as its GUID.
pub fn probe_description(guid: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Probe" guid="{guid}" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Probe" canHandleVariableCommunicationStepSize="true"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="0" causality="output" variability="continuous" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="1" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="2" causality="parameter" variability="fixed"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="flag" valueReference="3" causality="parameter" variability="tunable"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="label" valueReference="4" causality="parameter" variability="fixed"><String start="start"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="1" dependencies=""/></Outputs>
  </ModelStructure>
</fmiModelDescription>
"#
    )
}

pub const PROBE_GUID: &str = "{probe-0001}";

/// Compiles `c/probe.c` into a shared library in `dir` with the given `-D` definitions.
pub fn compile_probe(dir: &Path, defines: &[&str]) -> PathBuf {
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/c/probe.c");
    let output = dir.join(format!("libprobe-{}.so", defines.join("-").replace(['=', '"'], "_")));
    let target = env!("FMI_IMPORT_TARGET");
    let compiler = cc::Build::new()
        .cargo_metadata(false)
        .target(target)
        .host(target)
        .opt_level(0)
        .try_get_compiler()
        .expect("a C compiler");
    let mut command = compiler.to_command();
    command.args(["-shared", "-fPIC", "-Wall", "-o"]).arg(&output).arg(&source);
    command.arg(format!("-I{}", fmi2_sys::C_INCLUDE_DIR));
    for define in defines {
        command.arg(format!("-D{define}"));
    }
    let status = command.status().expect("running the C compiler");
    assert!(status.success(), "compiling {} failed", source.display());
    output
}

/// Writes a zip archive at `path` with the given entries.
pub fn write_zip(path: &Path, entries: &[(&str, &[u8])]) {
    let mut zip = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    for (name, bytes) in entries {
        zip.start_file(*name, zip::write::SimpleFileOptions::default()).unwrap();
        zip.write_all(bytes).unwrap();
    }
    zip.finish().unwrap();
}

/// Probe.fmu in `dir`: the model description with `guid`, and a binary compiled with `defines`.
pub fn probe_fmu(dir: &Path, guid: &str, defines: &[&str]) -> PathBuf {
    let library = std::fs::read(compile_probe(dir, defines)).unwrap();
    let path = dir.join(format!("Probe{}.fmu", defines.len()));
    write_zip(
        &path,
        &[("modelDescription.xml", probe_description(guid).as_bytes()), ("binaries/linux64/Probe.so", &library)],
    );
    path
}

/// The entries of a zip archive, to repack an FMU with changes.
pub fn read_zip(path: &Path) -> Vec<(String, Vec<u8>)> {
    use std::io::Read;
    let mut archive = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    (0..archive.len())
        .map(|i| {
            let mut entry = archive.by_index(i).unwrap();
            let mut bytes = Vec::new();
            entry.read_to_end(&mut bytes).unwrap();
            (entry.name().to_owned(), bytes)
        })
        .collect()
}

/// Messages sent to the `log` crate, collected by a logger installed once per test binary.
pub mod captured {
    use std::sync::Mutex;

    static RECORDS: Mutex<Vec<(log::Level, String)>> = Mutex::new(Vec::new());

    struct Capture;
    impl log::Log for Capture {
        fn enabled(&self, _: &log::Metadata) -> bool {
            true
        }
        fn log(&self, record: &log::Record) {
            RECORDS.lock().unwrap().push((record.level(), record.args().to_string()));
        }
        fn flush(&self) {}
    }

    pub fn install() {
        static LOGGER: Capture = Capture;
        if log::set_logger(&LOGGER).is_ok() {
            log::set_max_level(log::LevelFilter::Trace);
        }
    }

    /// The records so far whose text contains `needle`.
    pub fn containing(needle: &str) -> Vec<(log::Level, String)> {
        RECORDS.lock().unwrap().iter().filter(|(_, text)| text.contains(needle)).cloned().collect()
    }
}
