//! The built `fmu` binary's `cosim` subcommand on a two-FMU system made here: a speed table
//! (a table FMU) driving TractorEngine.fmu. The results, the plot, and the failures (file,
//! component or variable named, non-zero exit status).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SSD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" name="Ramp" version="1.0">
  <ssd:System name="RampSystem">
    <ssd:Elements>
      <ssd:Component name="Speed" source="resources/Speed.fmu">
        <ssd:Connectors><ssd:Connector name="omega" kind="output"><ssc:Real/></ssd:Connector></ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="Tractor" source="resources/TractorEngine.fmu">
        <ssd:Connectors><ssd:Connector name="omega" kind="input"><ssc:Real/></ssd:Connector></ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="Speed" startConnector="omega" endElement="Tractor" endConnector="omega"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="2"/>
</ssd:SystemStructureDescription>"#;

/// The system folder, built once per test process.
fn system(dir: &Path) -> PathBuf {
    let folder = dir.join("ramp");
    let resources = folder.join("resources");
    std::fs::create_dir_all(&resources).unwrap();
    let table = dir.join("speed.csv");
    std::fs::write(&table, "time [s], omega [rad/s]\n0, 50\n2, 150\n").unwrap();
    fmu_build::build_table_fmu(&table, "Speed", "speed ramp", &resources, &fmu_build::Options::release()).unwrap();
    fmu_build::build_tractor_engine(&resources, &fmu_build::Options::release()).unwrap();
    std::fs::write(folder.join("SystemStructure.ssd"), SSD).unwrap();
    folder
}

fn fmu(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fmu")).current_dir(dir).args(args).output().expect("fmu runs")
}

#[test]
fn cosim_writes_results_and_a_plot_and_names_what_is_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let folder = system(dir.path());
    let folder_arg = folder.to_str().unwrap();

    let out = fmu(dir.path(), &[
        "cosim", folder_arg, "--step", "0.01", "--output", "ramp.csv",
        "--variables", "Speed.omega,Tractor.omega,Tractor.y_d", "--plot", "ramp.png",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(dir.path().join("ramp.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), r#""time","Speed.omega","Tractor.omega","Tractor.y_d""#);
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 201, "2 s in 0.01 s steps and the start");
    // The speed table is read at each communication point; the tractor sees it (Jacobi: one
    // step late after the start).
    for (k, row) in rows.iter().enumerate() {
        let t = k as f64 * 0.01;
        assert!((row[0] - t).abs() < 1e-12);
        assert!((row[1] - (50.0 + 50.0 * t)).abs() < 1e-9, "row {k}: {row:?}");
        let fed = if k == 0 { 50.0 } else { 50.0 + 50.0 * (t - 0.01) };
        assert!((row[2] - fed).abs() < 1e-9, "row {k}: {row:?}");
    }
    assert!(rows.iter().any(|r| r[3].abs() > 1e-5));
    let png = std::fs::read(dir.path().join("ramp.png")).unwrap();
    assert!(png.len() > 1000 && png.starts_with(b"\x89PNG"));

    let fails = |args: &[&str], needles: &[&str]| {
        let out = fmu(dir.path(), args);
        assert_eq!(out.status.code(), Some(1));
        let err = String::from_utf8_lossy(&out.stderr);
        for needle in needles {
            assert!(err.contains(needle), "{needle:?} missing from: {err}");
        }
    };
    fails(&["cosim", folder_arg, "--variables", "Tractor.nope"], &["Tractor.nope"]);
    fails(&["cosim", "missing.ssd"], &["missing.ssd", "cannot read"]);
    fails(&["cosim", folder_arg, "--step", "0"], &["step must be at least 1 ns"]);
    let broken = dir.path().join("broken");
    std::fs::create_dir_all(broken.join("resources")).unwrap();
    std::fs::write(broken.join("SystemStructure.ssd"), SSD.replace("endConnector=\"omega\"", "endConnector=\"speed\"")).unwrap();
    std::fs::copy(folder.join("resources/Speed.fmu"), broken.join("resources/Speed.fmu")).unwrap();
    std::fs::copy(folder.join("resources/TractorEngine.fmu"), broken.join("resources/TractorEngine.fmu")).unwrap();
    fails(&["cosim", broken.to_str().unwrap()], &["SystemStructure.ssd", "component \"Tractor\"", "has no variable \"speed\""]);
    // A run the FMU fails (a negative speed, which TractorEngine refuses) writes neither results
    // nor plot.
    std::fs::write(dir.path().join("speed.csv"), "time [s], omega [rad/s]\n0, 50\n1, 50\n1.5, -50\n").unwrap();
    let table = dir.path().join("speed.csv");
    fmu_build::build_table_fmu(&table, "Speed", "speed ramp", &folder.join("resources"), &fmu_build::Options::release()).unwrap();
    fails(
        &["cosim", folder_arg, "--step", "0.1", "--output", "failed.csv", "--plot", "failed.png"],
        &["component \"Tractor\" at t = 1", "fmi2SetReal", "\"omega\""],
    );
    assert!(!dir.path().join("failed.csv").exists() && !dir.path().join("failed.png").exists());
    let strays: Vec<_> = std::fs::read_dir(dir.path()).unwrap().filter_map(|e| e.unwrap().file_name().into_string().ok()).filter(|n| n.starts_with(".fmu-")).collect();
    assert!(strays.is_empty(), "temporary files left: {strays:?}");
}
