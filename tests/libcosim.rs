//! The field-work system (LoadProfile → TractorEngine ← SupportController) in two masters:
//! libcosim (through libcosimpy) and the project's own `cosim`. Same system, same 1 ms step,
//! same (Jacobi) order, same nanosecond clock and initialization: the recorded outputs must be
//! identical to the last bit (libcosim's CSV is written with Python's `repr`, which reads back
//! exactly).

use std::path::Path;

use cosim::{Algorithm, Options, Results, System};
use studies::field_work;

const STOP_S: f64 = 20.0;
const STEP_NS: i64 = 1_000_000;

fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(|h| h.trim_matches('"').to_owned()).collect();
    let rows = lines.map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect()).collect();
    (header, rows)
}

fn ours(system: &Path, algorithm: Algorithm) -> Results {
    let system = System::load(system).unwrap();
    let options = Options {
        start: Some(0.0),
        stop: Some(STOP_S),
        step: STEP_NS as f64 * 1e-9,
        algorithm,
        record: field_work::RECORDED.iter().map(|s| s.to_string()).collect(),
        progress: false,
        extrapolate_inputs: false,
    };
    cosim::run(&system, &options).unwrap()
}

/// Largest difference over the run, relative to the column's largest magnitude.
fn worst_difference<A: AsRef<[f64]>, B: AsRef<[f64]>>(a: &[A], b: &[B], column: usize) -> f64 {
    let scale = a.iter().map(|r| r.as_ref()[column].abs()).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
    a.iter().zip(b).map(|(x, y)| (x.as_ref()[column] - y.as_ref()[column]).abs()).fold(0.0, f64::max) / scale
}

#[test]
fn libcosim_and_our_master_agree_on_the_field_work_system() {
    let out = fmu_build::target_dir().join("fmu-tests").join(format!("cosim-{}", std::process::id()));
    let assembled = field_work::assemble(&out).unwrap();
    let python = fmu_tests::python_env();

    // libcosim, on the SSP folder.
    let libcosim_csv = out.join("libcosim.csv");
    let script = fmu_build::workspace_root().join("tests/interop/libcosim_run.py");
    let stop_ns = (STOP_S * 1e9) as i64;
    let status = std::process::Command::new(&python)
        .arg(&script)
        .arg(&assembled.folder)
        .args([STEP_NS.to_string(), stop_ns.to_string()])
        .arg(&libcosim_csv)
        .args(field_work::RECORDED)
        .status()
        .unwrap();
    assert!(status.success(), "libcosim run failed: {status}");
    let (header, theirs) = read_csv(&libcosim_csv);

    // Ours, on the .ssp archive (and the folder gives the same).
    let results = ours(&assembled.archive, Algorithm::Jacobi);
    assert_eq!(results, ours(&assembled.folder, Algorithm::Jacobi));
    let mut expected_header = vec!["time".to_owned()];
    expected_header.extend(results.names.iter().cloned());
    assert_eq!(header, expected_header);
    // libcosim records after each step; our first row is the initial point.
    let rows: Vec<&[f64]> = results.rows().collect();
    let mine = &rows[1..];
    assert_eq!(mine.len(), theirs.len());
    for (m, t) in mine.iter().zip(&theirs) {
        assert_eq!(m[0], t[0], "communication points differ");
    }
    for (k, name) in results.names.iter().enumerate() {
        let diff = worst_difference(mine, &theirs, k + 1);
        println!("{name}: largest relative difference {diff:e}");
        let differing = mine.iter().zip(&theirs).filter(|(m, t)| m[k + 1].to_bits() != t[k + 1].to_bits()).count();
        assert_eq!(differing, 0, "{name}: {differing} of {} values differ, by up to {diff:e} relative", mine.len());
    }
    // The system does something: the load surges reach the supports and the power unit.
    let c_d = results.column("SupportController.c_d").unwrap();
    assert!(c_d.iter().cloned().fold(f64::INFINITY, f64::min) < 3.3e5 && c_d.iter().cloned().fold(0.0, f64::max) > 3.4e5);
    let y_d = results.column("TractorEngine.y_d").unwrap();
    assert!(y_d.iter().map(|v| v.abs()).fold(0.0, f64::max) > 1e-4);

    // Gauss–Seidel: a different order, so not the same numbers, but the same motion.
    let gs = ours(&assembled.folder, Algorithm::GaussSeidel);
    let y = results.names.iter().position(|n| n == "TractorEngine.y_d").unwrap() + 1;
    let gs_rows: Vec<&[f64]> = gs.rows().collect();
    let diff = worst_difference(&rows, &gs_rows, y);
    assert!(diff > 0.0 && diff < 0.05, "Gauss-Seidel vs Jacobi on y_d: {diff:e}");
    std::fs::remove_dir_all(&out).ok();
}
