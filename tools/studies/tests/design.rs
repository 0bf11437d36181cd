//! The support design path end to end: optimise a schedule, turn it into a table FMU, run the
//! field-work cycle with it through `cosim`; and the command line's refusals.

use std::path::{Path, PathBuf};
use std::process::Command;

use studies::comparison::{compare, passive_schedule, Variant};
use studies::schedule::{Bounds, Objective, Request};

fn scratch(name: &str) -> PathBuf {
    let dir = fmu_build::target_dir().join(format!("studies-tests/{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The schedule CSV as a SupportController.fmu gives, at the schedule's speeds, the schedule's
/// stiffness and damping; in the field-work cycle it beats the passive support on the
/// objective it was optimised for.
#[test]
fn an_optimised_schedule_becomes_a_table_fmu_and_beats_the_passive_support() {
    let dir = scratch("design");
    let request = Request::over(50.0, 220.0, 18, Bounds::default(), Objective::default()).unwrap();
    let written = studies::design::write_schedule(&request, &dir).unwrap();
    for name in ["support-schedule-optimal.csv", "tradeoff.png", "tradeoff.svg", "schedule-stiffness.png", "schedule-damping.png"] {
        assert!(dir.join(name).metadata().map(|m| m.len() > 0).unwrap_or(false), "{name} written");
    }
    let fmu_dir = dir.join("fmu");
    let controller = fmu_build::build_table_fmu(&written.schedule_csv, "SupportController", "optimised schedule", &fmu_dir, &fmu_build::Options::release()).unwrap();
    let fmu = fmi_import::Fmu::open(&controller).unwrap();
    let reference = |name: &str| fmu.variable(name).unwrap().value_reference;
    let (omega, c_d, alpha_d) = (reference("omega"), reference("c_d"), reference("alpha_d"));
    for s in written.settings.iter().step_by(5) {
        let mut instance = fmu.instantiate("schedule", false).unwrap();
        instance.setup_experiment(None, 0.0, None).unwrap();
        instance.enter_initialization_mode().unwrap();
        instance.set_real(&[omega], &[s.omega]).unwrap();
        instance.exit_initialization_mode().unwrap();
        let mut values = [0.0; 2];
        instance.get_real(&[c_d, alpha_d], &mut values).unwrap();
        // The CSV prints the values in full (shortest round trip), so the table returns them.
        assert_eq!(values, [s.c_d, s.alpha_d], "at {} rad/s", s.omega);
    }
    let passive = dir.join("passive.csv");
    std::fs::write(&passive, passive_schedule(300e3, 3000.0)).unwrap();
    let variants = [
        Variant { name: "passive".into(), schedule: passive },
        Variant { name: "optimised".into(), schedule: written.schedule_csv.clone() },
    ];
    let comparison = compare(&variants, 0.5, &dir).unwrap();
    let (p, o) = (&comparison.outcomes[0], &comparison.outcomes[1]);
    assert_eq!(p.objective, 1.0);
    assert!(o.objective < 0.9, "the optimised schedule's objective {} against the passive support's 1", o.objective);
    // The support passes less vibrating force to the frame, over the cycle and in the surges.
    assert!(o.f_d.vibration_rms < p.f_d.vibration_rms && o.surge_f_d.vibration_rms < p.surge_f_d.vibration_rms);
    for name in ["comparison.csv", "comparison-y_d.png", "comparison-F_d.svg", "field-work-optimised.csv"] {
        assert!(dir.join(name).is_file(), "{name} written");
    }
}

fn studies(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_studies")).args(args).output().expect("running studies")
}

fn refused(args: &[&str], out: &Path, option: &str) {
    let run = studies(args);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{args:?}: {stderr}");
    assert!(stderr.contains(option), "{args:?}: the message {stderr:?} names {option}");
    assert!(!out.exists(), "{args:?}: {} was written", out.display());
}

#[test]
fn bad_options_are_refused_by_name_and_nothing_is_written() {
    let out = scratch("refused");
    let o = out.to_str().unwrap();
    refused(&["schedule", "--out", o, "--c-d-min", "500000", "--c-d-max", "400000"], &out, "--c-d-min/--c-d-max");
    refused(&["schedule", "--out", o, "--alpha-d-min", "9000"], &out, "--alpha-d-min/--alpha-d-max");
    refused(&["schedule", "--out", o, "--weight", "1.2"], &out, "--weight");
    refused(&["schedule", "--out", o, "--weight=-0.1"], &out, "--weight");
    refused(&["schedule", "--out", o, "--from", "220", "--to", "50"], &out, "--from/--to");
    refused(&["schedule", "--out", o, "--speeds", "0"], &out, "--speeds");
    refused(&["schedule", "--out", o, "--c-d-min", "0"], &out, "must be positive");
    refused(&["schedule", "--out", o, "--c-d-min=-1e5"], &out, "must be positive");
    refused(&["schedule", "--out", o, "--stroke-limit", "0"], &out, "--stroke-limit");
    refused(&["compare", "--out", o, "--weight", "2"], &out, "--weight");
    refused(&["compare", "--out", o, "--schedule", "/nonexistent/schedule.csv"], &out, "--schedule");
}

/// The README's main job writes the table's CSV and every figure as PNG, SVG and CSV.
#[test]
fn paper_sweep_writes_the_figures() {
    let out = scratch("paper-sweep");
    let (csv, figures) = (out.join("sweep.csv"), out.join("figures"));
    let run = studies(&["paper-sweep", "--csv", csv.to_str().unwrap(), "--figures", figures.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(stdout.contains("c_d=250 kN/m") && stdout.contains("c_d=350 kN/m"), "the table: {stdout}");
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 1 + 48);
    for name in ["fig2-amplitude-stiffness", "fig3-amplitude-damping", "fig4-phase-stiffness", "transmissibility-stiffness", "transmissibility-damping"] {
        for ext in ["png", "svg", "csv"] {
            let file = figures.join(format!("{name}.{ext}"));
            assert!(file.metadata().map(|m| m.len() > 1000).unwrap_or(false), "{} written", file.display());
        }
        let data = std::fs::read_to_string(figures.join(format!("{name}.csv"))).unwrap();
        assert_eq!(data.lines().count(), 1 + 601, "{name}.csv: a header and 601 speeds");
    }
}

/// `studies frequency` writes the library's response for the values set, and refuses a
/// variable the model does not have.
#[test]
fn the_frequency_command_writes_every_output() {
    let out = scratch("frequency");
    let csv = out.join("response.csv");
    let run = studies(&["frequency", "--set", "c_d=250e3", "--set", "alpha_d=1500", "--from", "60", "--to", "180", "--speeds", "5", "--out", csv.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let expected = studies::frequency::frequency_response(&tractor_engine::TractorEngine::default(), &[("c_d", 250e3), ("alpha_d", 1500.0)], "omega", &[60.0, 90.0, 120.0, 150.0, 180.0]).unwrap();
    assert_eq!(header.len(), 2 + 2 * expected.outputs.len());
    let delta = header.iter().position(|h| *h == "amplitude delta [m]").expect("the stroke's column");
    let i = expected.output("delta").unwrap();
    for (line, point) in text.lines().skip(1).zip(&expected.points) {
        let value: f64 = line.split(',').nth(delta).unwrap().parse().unwrap();
        assert_eq!(value, point.amplitude[i]);
    }
    refused(&["frequency", "--set", "c_x=1", "--out", out.join("x.csv").to_str().unwrap()], &out.join("x.csv"), "\"c_x\" is not a variable");
}
