//! The built `fmu` binary on TractorEngine.fmu: `info` and `simulate` as a
//! user runs them, their files, and their failures (file and variable named,
//! non-zero exit status).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

fn tractor_engine() -> &'static Path {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    FMU.get_or_init(|| {
        fmu_build::build_tractor_engine(&fmu_build::target_dir().join("fmu"), &fmu_build::Options::release())
            .unwrap_or_else(|e| panic!("building TractorEngine.fmu: {e}"))
    })
}

/// Runs `fmu` with `args` in `dir`.
fn fmu(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fmu")).current_dir(dir).args(args).output().expect("fmu runs")
}

fn stdout(output: &Output) -> String {
    String::from_utf8(output.stdout.clone()).unwrap()
}

fn stderr(output: &Output) -> String {
    String::from_utf8(output.stderr.clone()).unwrap()
}

fn succeeds(output: Output) -> Output {
    assert!(output.status.success(), "fmu failed: {}", stderr(&output));
    output
}

/// Fails with status 1, printing one error line that contains every one of `needles`.
fn fails_saying(output: Output, needles: &[&str]) {
    assert_eq!(output.status.code(), Some(1), "stdout: {}\nstderr: {}", stdout(&output), stderr(&output));
    let text = stderr(&output);
    assert!(text.starts_with("error: "), "{text}");
    for needle in needles {
        assert!(text.contains(needle), "{needle:?} missing from: {text}");
    }
}

/// A result file: the header names and the rows of numbers.
fn read_results(path: &Path) -> (String, Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_owned();
    let names = header.split(',').map(|n| n.trim_matches('"').to_owned()).collect();
    let rows = lines.map(|line| line.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    (header, names, rows)
}

fn fmu_path() -> &'static str {
    tractor_engine().to_str().unwrap()
}

#[test]
fn info_lists_inputs_and_outputs_with_units() {
    let dir = tempfile::tempdir().unwrap();
    let out = stdout(&succeeds(fmu(dir.path(), &["info", fmu_path()])));
    assert!(out.contains("\nModel Info\n"), "{out}");
    assert!(out.contains("  FMI Version        2.0\n"), "{out}");
    assert!(out.contains("  FMI Type           Model Exchange, Co-Simulation\n"), "{out}");
    assert!(out.contains("  Model Name         TractorEngine\n"), "{out}");
    assert!(out.contains("  Platforms          linux64\n"), "{out}");
    assert!(out.contains("  Stop Time          10\n"), "{out}");
    let row = |name: &str| {
        out.lines()
            .find(|line| line.split_whitespace().next() == Some(name))
            .unwrap_or_else(|| panic!("no row for {name} in:\n{out}"))
            .split_whitespace()
            .map(str::to_owned)
            .collect::<Vec<_>>()
    };
    assert_eq!(row("omega")[..5], ["omega", "input", "continuous", "200", "rad/s"]);
    assert_eq!(row("y_d")[..4], ["y_d", "output", "continuous", "m"]);
    assert_eq!(row("delta")[..4], ["delta", "output", "continuous", "m"]);
    assert_eq!(row("c_d")[..5], ["c_d", "input", "continuous", "300000", "N/m"]);
    assert_eq!(row("m_d")[..5], ["m_d", "parameter", "fixed", "430", "kg"]);
    // Locals only with --all (a row of its own: descriptions may name them).
    assert!(!out.lines().any(|line| line.trim_start().starts_with("y_c ")), "{out}");
    let all = stdout(&succeeds(fmu(dir.path(), &["info", "--all", fmu_path()])));
    assert!(all.lines().any(|line| line.trim_start().starts_with("y_c ") && line.contains("local")), "{all}");
}

#[test]
fn simulate_follows_a_ramp_input_and_writes_csv_and_png() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.csv"), "\"time\",\"omega\"\n0,50\n2,250\n").unwrap();
    succeeds(fmu(
        dir.path(),
        &[
            "simulate", fmu_path(), "--stop", "2", "--step", "0.01", "--input", "in.csv", "--output", "out.csv",
            "--variables", "omega,y_d,F_d", "--plot", "out.png", "--plot-variables", "omega,y_d",
        ],
    ));
    let (header, names, rows) = read_results(&dir.path().join("out.csv"));
    assert_eq!(header, "\"time\",\"omega\",\"y_d\",\"F_d\"");
    assert_eq!(names, ["time", "omega", "y_d", "F_d"]);
    assert_eq!(rows.len(), 201);
    for row in &rows {
        let expected = 50.0 + 100.0 * row[0];
        assert!((row[1] - expected).abs() < 1e-9, "omega {} at t = {} is not the ramp's {expected}", row[1], row[0]);
    }
    assert!((rows[200][0] - 2.0).abs() < 1e-12);
    assert!(rows.iter().any(|row| row[2].abs() > 1e-6), "the power unit moves");
    let png = std::fs::read(dir.path().join("out.png")).unwrap();
    assert!(png.len() > 1000 && png.starts_with(b"\x89PNG\r\n\x1a\n"), "{} bytes", png.len());
}

#[test]
fn simulate_writes_all_outputs_by_default_and_applies_start_values() {
    let dir = tempfile::tempdir().unwrap();
    succeeds(fmu(dir.path(), &["simulate", fmu_path(), "--stop", "0.05", "--set", "omega=120"]));
    // fmpy's default file name.
    let (header, names, rows) = read_results(&dir.path().join("TractorEngine_out.csv"));
    assert_eq!(header, "\"time\",\"y1\",\"y2\",\"phi\",\"y_d\",\"y1_dot\",\"y2_dot\",\"phi_dot\",\"y_d_dot\",\"F_d\",\"F_u\",\"delta\"");
    assert_eq!(names.len(), 12);
    // The default experiment's step of 1 ms.
    assert_eq!(rows.len(), 51);
    assert!((rows[1][0] - 0.001).abs() < 1e-15);

    let out = succeeds(fmu(
        dir.path(),
        &["simulate", fmu_path(), "--stop", "0.01", "--set", "c_d=250000", "--variables", "c_d,omega", "--output", "-"],
    ));
    let text = stdout(&out);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("\"time\",\"c_d\",\"omega\""));
    assert!(lines.all(|line| line.ends_with(",250000,200")), "{text}");
}

#[test]
fn a_plot_without_a_font_still_has_its_curves() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_fmu"))
        .current_dir(dir.path())
        .env("FMU_PLOT_FONT", "")
        .args(["simulate", fmu_path(), "--stop", "0.2", "--plot", "plain.png"])
        .output()
        .unwrap();
    let out = succeeds(out);
    assert!(stderr(&out).contains("plain.png has no text: no font found"), "{}", stderr(&out));
    let png = std::fs::read(dir.path().join("plain.png")).unwrap();
    assert!(png.len() > 1000 && png.starts_with(b"\x89PNG"));
}

#[test]
fn a_misspelled_input_column_names_the_file_the_column_and_the_inputs() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.csv"), "time,omgea\n0,100\n").unwrap();
    fails_saying(
        fmu(dir.path(), &["simulate", fmu_path(), "--input", "in.csv"]),
        &["in.csv: column \"omgea\" is not an input of ", "TractorEngine.fmu (inputs: omega, c_d, alpha_d, M_res, z1, z2)"],
    );
    std::fs::write(dir.path().join("out.csv"), "time,y_d\n0,1\n").unwrap();
    fails_saying(
        fmu(dir.path(), &["simulate", fmu_path(), "--input", "out.csv"]),
        &["out.csv: column \"y_d\" is not an input of ", ": it is an output (inputs: omega"],
    );
    std::fs::write(dir.path().join("bad.csv"), "time,omega\n0,100\n1,fast\n").unwrap();
    fails_saying(
        fmu(dir.path(), &["simulate", fmu_path(), "--input", "bad.csv"]),
        &["bad.csv, line 3, column \"omega\": \"fast\" is not a finite number"],
    );
    fails_saying(fmu(dir.path(), &["simulate", fmu_path(), "--input", "none.csv"]), &["none.csv: cannot read the input file"]);
}

#[test]
fn unknown_variables_and_bad_values_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let file = fmu_path();
    fails_saying(fmu(dir.path(), &["simulate", file, "--variables", "y_d,yd"]), &["--variables: ", "has no variable \"yd\""]);
    fails_saying(fmu(dir.path(), &["simulate", file, "--set", "omgea=1"]), &["--set omgea=1: ", "has no variable \"omgea\""]);
    fails_saying(fmu(dir.path(), &["simulate", file, "--set", "omega=fast"]), &["--set omega=fast: \"fast\" is not a Real number"]);
    fails_saying(fmu(dir.path(), &["simulate", file, "--set", "y_d=1"]), &["--set y_d=1: \"y_d\" of component \"TractorEngine\" is a continuous output: only parameters and inputs can be bound"]);
    fails_saying(
        fmu(dir.path(), &["simulate", file, "--plot", "p.png", "--plot-variables", "F_x"]),
        &["--plot-variables: ", "has no variable \"F_x\""],
    );
    fails_saying(fmu(dir.path(), &["simulate", file, "--stop", "-1"]), &["the stop time -1 must be after the start time 0"]);
}

#[test]
fn an_fmu_error_during_the_run_names_the_time_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    // omega jumps to a negative speed at t = 0.5, which the FMU refuses.
    std::fs::write(dir.path().join("in.csv"), "time,omega\n0,100\n0.5,100\n0.5,-3\n").unwrap();
    fails_saying(
        fmu(dir.path(), &["simulate", fmu_path(), "--stop", "1", "--step", "0.1", "--input", "in.csv", "--output", "r.csv", "--plot", "r.png"]),
        &["TractorEngine.fmu: component \"TractorEngine\" at t = 0.5 s: fmi2SetReal on instance \"TractorEngine\" returned fmi2Error", "\"omega\""],
    );
    let mut left: Vec<String> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    left.sort();
    assert_eq!(left, ["in.csv"], "neither results nor plot of a failed run");
}

#[test]
fn files_that_are_not_fmus_are_named() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("notes.fmu"), "hello").unwrap();
    fails_saying(fmu(dir.path(), &["info", "notes.fmu"]), &["notes.fmu is not an FMU: not a readable zip archive"]);
    fails_saying(fmu(dir.path(), &["simulate", "notes.fmu"]), &["notes.fmu is not an FMU"]);
    fails_saying(fmu(dir.path(), &["info", "absent.fmu"]), &["absent.fmu: "]);
}

#[test]
fn the_projects_own_csv_style_feeds_inputs_with_units_checked_and_converted() {
    let dir = tempfile::tempdir().unwrap();
    let ploughing = fmu_build::workspace_root().join("examples/field-work/ploughing.csv");
    let out = succeeds(fmu(
        dir.path(),
        &["simulate", fmu_path(), "--stop", "3", "--step", "0.01", "--input", ploughing.to_str().unwrap(), "--variables", "omega,M_res,y_d", "--output", "-"],
    ));
    let text = stdout(&out);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("\"time\",\"omega\",\"M_res\",\"y_d\""));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 301);
    // The table's rows, read independently of the CLI: omega [rad/s] and M_res [N.m].
    let table = std::fs::read_to_string(&ploughing).unwrap();
    let data: Vec<Vec<f64>> = table
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("time"))
        .map(|l| l.split(',').map(|v| v.trim().parse().unwrap()).collect())
        .collect();
    let at = |t: f64, c: usize| {
        let k = data.iter().rposition(|r| r[0] <= t).unwrap();
        let (a, b) = (&data[k], &data[(k + 1).min(data.len() - 1)]);
        if b[0] == a[0] { a[c] } else { a[c] + (b[c] - a[c]) * (t - a[0]) / (b[0] - a[0]) }
    };
    for row in &rows {
        assert!((row[1] - at(row[0], 1)).abs() <= 1e-9 * at(row[0], 1).abs().max(1.0), "omega at {}", row[0]);
        assert!((row[2] - at(row[0], 2)).abs() <= 1e-9 * at(row[0], 2).abs().max(1.0), "M_res at {}", row[0]);
    }

    // A display unit of the variable (rpm for omega) is converted; 955 rpm is 100 rad/s.
    std::fs::write(dir.path().join("rpm.csv"), "time [s], omega [rpm]\n0, 954.9296585513721\n").unwrap();
    let out = succeeds(fmu(dir.path(), &["simulate", fmu_path(), "--stop", "0.01", "--input", "rpm.csv", "--variables", "omega", "--output", "-"]));
    let last: f64 = stdout(&out).lines().last().unwrap().split(',').nth(1).unwrap().parse().unwrap();
    assert!((last - 100.0).abs() < 1e-12, "{last}");

    // A unit that is neither the variable's nor one of its display units, and nothing is written.
    std::fs::write(dir.path().join("hz.csv"), "time [s], omega [Hz]\n0, 10\n").unwrap();
    fails_saying(
        fmu(dir.path(), &["simulate", fmu_path(), "--input", "hz.csv", "--output", "never.csv"]),
        &["hz.csv: column \"omega [Hz]\": the unit Hz is not the unit rad/s of \"omega\" or its display units rpm"],
    );
    assert!(!dir.path().join("never.csv").exists());
}

#[test]
fn info_says_when_an_optional_attribute_is_absent() {
    let dir = tempfile::tempdir().unwrap();
    let out = stdout(&succeeds(fmu(dir.path(), &["info", fmu_path()])));
    let date = out.lines().find(|l| l.trim_start().starts_with("Generation Date")).unwrap();
    let value = date.trim_start().trim_start_matches("Generation Date").trim();
    assert!(!value.is_empty(), "{out}");
    let description = fmi_import::Contents::read(tractor_engine()).unwrap();
    if description.model_description.generation_date_and_time.is_none() {
        assert_eq!(value, "(not given)");
    } else {
        assert_ne!(value, "(not given)");
    }
}
