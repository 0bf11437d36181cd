//! An FMU that ends its own run (the C test FMU StopAt, `tests/c/stop_at.c`: fmi2Discard with
//! fmi2Terminated = true once its `stop_time` is reached) in `fmu simulate`, in `fmu cosim` and
//! through the `cosim` API: the run ends normally with a last row at the time the FMU reached.
//! A Discard without Terminated stays an error, and then no file is written. Also: discrete
//! inputs from a CSV file are held, continuous ones interpolated.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

use cosim::ssp::Value;

const DESCRIPTION: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="StopAt" guid="{stop-at-0001}" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="StopAt" canHandleVariableCommunicationStepSize="true"/>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="1"/>
  <ModelVariables>
    <ScalarVariable name="stop_time" valueReference="0" causality="parameter" variability="fixed"><Real start="1e300"/></ScalarVariable>
    <ScalarVariable name="time_reached" valueReference="1" causality="output" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="u" valueReference="2" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="d" valueReference="3" causality="input" variability="discrete"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="u_out" valueReference="4" causality="output" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="d_out" valueReference="5" causality="output" variability="discrete"><Real/></ScalarVariable>
    <ScalarVariable name="steps" valueReference="6" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <ScalarVariable name="discard_time" valueReference="7" causality="parameter" variability="fixed"><Real start="1e300"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies=""/><Unknown index="5" dependencies="3"/><Unknown index="6" dependencies="4"/><Unknown index="7" dependencies=""/></Outputs>
    <InitialUnknowns><Unknown index="2" dependencies=""/><Unknown index="5" dependencies="3"/><Unknown index="6" dependencies="4"/><Unknown index="7" dependencies=""/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#;

/// StopAt.fmu, compiled and packaged once per test binary.
fn stop_at() -> &'static Path {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    FMU.get_or_init(|| {
        let dir = fmu_build::target_dir().join("fmu-cli-tests");
        std::fs::create_dir_all(&dir).unwrap();
        let source = fmu_build::workspace_root().join("tests/c/stop_at.c");
        let library = dir.join(format!("libstop_at-{}.so", std::process::id()));
        let compiler = std::env::var("CC").unwrap_or_else(|_| "cc".into());
        let status = Command::new(compiler)
            .args(["-shared", "-fPIC", "-Wall", "-Werror", "-o"])
            .arg(&library)
            .arg(&source)
            .arg(format!("-I{}", fmi2_sys::C_INCLUDE_DIR))
            .status()
            .expect("a C compiler (cc)");
        assert!(status.success(), "compiling {}", source.display());
        let path = dir.join(format!("StopAt-{}.fmu", std::process::id()));
        let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
        let options = zip::write::SimpleFileOptions::default();
        use std::io::Write;
        zip.start_file("modelDescription.xml", options).unwrap();
        zip.write_all(DESCRIPTION.as_bytes()).unwrap();
        zip.start_file("binaries/linux64/StopAt.so", options).unwrap();
        zip.write_all(&std::fs::read(&library).unwrap()).unwrap();
        zip.finish().unwrap();
        std::fs::remove_file(&library).ok();
        path
    })
}

fn fmu(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fmu")).current_dir(dir).args(args).output().expect("fmu runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn rows(csv: &str) -> (String, Vec<Vec<f64>>) {
    let mut lines = csv.lines();
    let header = lines.next().unwrap().to_owned();
    (header, lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect())
}

#[test]
fn simulate_ends_normally_with_the_last_row_when_the_fmu_asks_to_terminate() {
    let dir = tempfile::tempdir().unwrap();
    let path = stop_at().to_str().unwrap();
    let out = fmu(dir.path(), &["simulate", path, "--set", "stop_time=6.5", "--variables", "time_reached,steps", "--output", "r.csv"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("the FMU ended the simulation at t = 6.5 s"), "{}", text(&out.stderr));
    let (header, rows) = rows(&std::fs::read_to_string(dir.path().join("r.csv")).unwrap());
    assert_eq!(header, r#""time","time_reached","steps""#);
    // 0, 1, ..., 6 in steps of 1 s (the default experiment), then the time the FMU reached.
    let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(times, [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 6.5]);
    for row in &rows {
        assert_eq!(row[1], row[0], "the FMU's own time is the row's time");
    }
    assert_eq!(rows.last().unwrap()[2], 6.0, "six complete steps");
}

#[test]
fn a_discard_without_terminated_is_an_error_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let path = stop_at().to_str().unwrap();
    let out = fmu(dir.path(), &["simulate", path, "--set", "discard_time=3.5", "--output", "r.csv", "--plot", "r.png"]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    let err = text(&out.stderr);
    for needle in ["StopAt", "at t = 3 s", "fmi2DoStep", "fmi2Discard", "cannot step past discard_time = 3.5"] {
        assert!(err.contains(needle), "{needle:?} missing from {err}");
    }
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert!(left.is_empty(), "a failed run leaves no file: {left:?}");
}

#[test]
fn the_cosim_api_ends_a_one_component_system_when_its_fmu_asks() {
    let mut system = cosim::System::single(fmi_import::Fmu::open(stop_at()).unwrap());
    system.bind(0, "stop_time", Value::Real(2.25)).unwrap();
    let options = cosim::Options {
        start: None,
        stop: None,
        step: 0.5,
        algorithm: cosim::Algorithm::Jacobi,
        record: vec!["StopAt.time_reached".into()],
        progress: false,
        extrapolate_inputs: false,
    };
    let results = cosim::run(&system, &options).unwrap();
    assert_eq!(results.ended, Some(cosim::Ending { component: "StopAt".into(), time: 2.25 }));
    assert_eq!(results.times(), [0.0, 0.5, 1.0, 1.5, 2.0, 2.25]);
    assert_eq!(results.column("StopAt.time_reached").unwrap(), results.times());

    // Without a stop time the run goes to the end.
    let system = cosim::System::single(fmi_import::Fmu::open(stop_at()).unwrap());
    let results = cosim::run(&system, &options).unwrap();
    assert_eq!(results.ended, None);
    assert_eq!(results.len(), 21);
    assert_eq!(results.row(20)[0], 10.0);

    // A Discard without Terminated is the error it is.
    let mut system = cosim::System::single(fmi_import::Fmu::open(stop_at()).unwrap());
    system.bind(0, "discard_time", Value::Real(1.2)).unwrap();
    let error = cosim::run(&system, &options).unwrap_err().to_string();
    assert!(error.contains("component \"StopAt\" at t = 1 s") && error.contains("fmi2Discard"), "{error}");
}

#[test]
fn fmu_cosim_ends_a_system_when_a_component_asks_and_writes_to_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().join("sys");
    std::fs::create_dir_all(folder.join("resources")).unwrap();
    std::fs::copy(stop_at(), folder.join("resources/StopAt.fmu")).unwrap();
    let table = dir.path().join("drive.csv");
    std::fs::write(&table, "time [s], u [m]\n0, 0\n10, 10\n").unwrap();
    fmu_build::build_table_fmu(&table, "Drive", "a ramp", &folder.join("resources"), &fmu_build::Options::release()).unwrap();
    let ssd = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" name="Ends" version="1.0">
  <ssd:System name="EndsSystem">
    <ssd:Elements>
      <ssd:Component name="Drive" source="resources/Drive.fmu"/>
      <ssd:Component name="Stop" source="resources/StopAt.fmu">
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
          <ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
            <ssv:Parameter name="stop_time"><ssv:Real value="0.35"/></ssv:Parameter>
          </ssv:Parameters></ssv:ParameterSet>
        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="Drive" startConnector="u" endElement="Stop" endConnector="u"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1"/>
</ssd:SystemStructureDescription>"#;
    std::fs::write(folder.join("SystemStructure.ssd"), ssd).unwrap();
    let out = fmu(dir.path(), &["cosim", folder.to_str().unwrap(), "--step", "0.1", "--variables", "Drive.u,Stop.u_out,Stop.time_reached", "--output", "-"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("component \"Stop\" ended the simulation at t = 0.35 s"), "{}", text(&out.stderr));
    let (header, rows) = rows(&text(&out.stdout));
    assert_eq!(header, r#""time","Drive.u","Stop.u_out","Stop.time_reached""#);
    let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(times, [0.0, 0.1, 0.2, 0.3, 0.35]);
    assert_eq!(rows.last().unwrap()[3], 0.35);
    assert!(!dir.path().join("-").exists(), "no file named -");
    assert!(!dir.path().join("Ends_out.csv").exists() && !dir.path().join("EndsSystem_out.csv").exists());
}

#[test]
fn discrete_inputs_are_held_and_continuous_ones_interpolated() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.csv"), "# a ramp on both inputs\ntime [s], u, d\n0, 0, 0\n2, 2, 2\n4, 4, 4\n").unwrap();
    let path = stop_at().to_str().unwrap();
    let out = fmu(dir.path(), &["simulate", path, "--stop", "4", "--step", "0.5", "--input", "in.csv", "--variables", "u_out,d_out", "--output", "-"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let (_, rows) = rows(&text(&out.stdout));
    assert_eq!(rows.len(), 9);
    for row in &rows {
        let t = row[0];
        assert_eq!(row[1], t, "u interpolated at t = {t}");
        let held = if t < 2.0 { 0.0 } else if t < 4.0 { 2.0 } else { 4.0 };
        assert_eq!(row[2], held, "d held at t = {t}");
    }
}
