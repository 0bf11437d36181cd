//! Studies beyond one machine: the same study of TractorEngine.fmu run locally through
//! `studies::doe` (the importer, rayon) and on Dask (`examples/dask-study/study.py`: a
//! LocalCluster of worker processes, fmpy) gives the same results — the same FMU binary gets the
//! same calls with the same numbers — and bad input fails on both sides with the same message,
//! writing nothing. Python, fmpy or Dask missing fails the test (`fmu_tests::python_env`).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use studies::doe;
use studies::SteadyState;

/// omega × c_d × alpha_d, 2 × 2 × 2 points, in an order that is not sorted.
const POINTS: &str = "\
# The dask_study test: omega x c_d x alpha_d
omega,c_d,alpha_d
160,250e3,2000
90,250e3,2000
160,350e3,2000
90,350e3,2000
# the damped half
160,250e3,4000
90,250e3,4000
160,350e3,4000
90,350e3,4000
";

const SETTINGS: SteadyState = SteadyState { settle_time: 4.0, step: 1e-3 };

fn work_dir(name: &str) -> PathBuf {
    let dir = fmu_build::target_dir().join("fmu-tests").join(format!("dask-study-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn script() -> PathBuf {
    fmu_build::workspace_root().join("examples/dask-study/study.py")
}

/// Runs study.py with a LocalCluster; returns (success, stdout, stderr). Its temporary files
/// (the workers' unpacked FMU, Dask's scratch space) go to the folder of `out`.
fn dask(python: &Path, points: &Path, out: &Path, fmu: &Path) -> (bool, String, String) {
    let output = Command::new(python)
        .env("TMPDIR", out.parent().expect("a folder"))
        .arg(script())
        .args(["--points".as_ref(), points.as_os_str()])
        .args(["--out".as_ref(), out.as_os_str()])
        .args(["--fmu".as_ref(), fmu.as_os_str()])
        .args(["--settle", &SETTINGS.settle_time.to_string(), "--step", &SETTINGS.step.to_string()])
        .output()
        .expect("running examples/dask-study/study.py");
    (
        output.status.success(),
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

fn rows(csv: &str) -> (String, Vec<Vec<f64>>) {
    let mut lines = csv.lines();
    let header = lines.next().expect("a header").to_owned();
    let rows = lines.map(|l| l.split(',').map(|c| c.parse().unwrap_or_else(|_| panic!("{c:?} in {l:?}"))).collect()).collect();
    (header, rows)
}

#[test]
fn dask_study_agrees_with_the_local_run() {
    let python = fmu_tests::python_env();
    let fmu = fmu_tests::tractor_fmu();
    let dir = work_dir("agree");
    let points = dir.join("points.csv");
    std::fs::write(&points, POINTS).unwrap();

    let local_csv = dir.join("local.csv");
    let start = Instant::now();
    let summary = doe::run_file(&points, &local_csv, fmu, SETTINGS, false).unwrap_or_else(|e| panic!("local study: {e}"));
    let local_seconds = start.elapsed().as_secs_f64();
    assert_eq!(summary.points, 8);
    assert_eq!(summary.steps_per_point, 4000);

    let dask_csv = dir.join("dask.csv");
    let start = Instant::now();
    let (ok, stdout, stderr) = dask(&python, &points, &dask_csv, fmu);
    let dask_seconds = start.elapsed().as_secs_f64();
    println!("{stdout}{stderr}");
    assert!(ok, "the Dask study failed:\n{stdout}\n{stderr}");

    let local = std::fs::read_to_string(&local_csv).unwrap();
    let remote = std::fs::read_to_string(&dask_csv).unwrap();
    let (local_header, local_rows) = rows(&local);
    let (dask_header, dask_rows) = rows(&remote);
    assert_eq!(local_header, "omega,c_d,alpha_d,amplitude_y_d,phase_y_d,amplitude_F_d,phase_F_d");
    assert_eq!(dask_header, local_header);
    assert_eq!(local_rows.len(), 8);
    assert_eq!(dask_rows.len(), 8);
    let (mut worst, mut bitwise, mut total) = (0.0_f64, 0, 0);
    for (i, (a, b)) in local_rows.iter().zip(&dask_rows).enumerate() {
        assert_eq!(a.len(), 7);
        assert_eq!(b.len(), 7);
        // Results in input order: the input columns come back as given.
        assert_eq!(a[..3], b[..3], "row {i}");
        for (x, y) in a.iter().zip(b) {
            let scale = x.abs().max(y.abs());
            let difference = if x == y { 0.0 } else { (x - y).abs() / scale };
            worst = worst.max(difference);
            bitwise += usize::from(x.to_bits() == y.to_bits());
            total += 1;
        }
        // Physically sensible: the power unit moves about half a millimetre.
        assert!(a[3] > 1e-4 && a[3] < 2e-3 && a[5] > 10.0, "row {i}: {a:?}");
    }
    println!(
        "8 points, {} s settle, {} s step: local (studies::doe) {local_seconds:.3} s, Dask LocalCluster {dask_seconds:.3} s \
         (script, cluster start included); max relative difference local vs Dask {worst:e}, {bitwise} of {total} values bit for bit",
        SETTINGS.settle_time, SETTINGS.step
    );
    assert!(worst <= 1e-12, "local and Dask results differ by {worst:e} relative");
    // Both write numbers as Rust's `{}` does: the files are the same text.
    assert_eq!(remote, local, "the two result files differ as text");
}

#[test]
fn bad_points_fail_on_both_sides_with_the_same_message_and_write_nothing() {
    let python = fmu_tests::python_env();
    let fmu = fmu_tests::tractor_fmu();
    let dir = work_dir("bad");
    let cases: [(&str, &str, &str); 5] = [
        ("unknown", "omega,c_dd\n100,3e5\n", ":1: column 2: unknown variable c_dd: TractorEngine has no variable of that name"),
        ("output", "# outputs cannot be set\nomega,y_d\n100,0\n", ":2: column 2: y_d cannot be set (causality output, variability continuous)"),
        ("number", "omega,c_d\n100,3e5\n120,3e5x\n", ":3: column 2 (c_d): \"3e5x\" is not a number"),
        ("empty", "# nothing\nomega,c_d\n", ":2: the study has no points: a header and no rows"),
        ("count", "omega,c_d\n100\n", ":2: expected 2 values (omega, c_d), found 1"),
    ];
    for (name, text, expected) in cases {
        let points = dir.join(format!("{name}.csv"));
        std::fs::write(&points, text).unwrap();
        let local_out = dir.join(format!("{name}-local.csv"));
        let error = doe::run_file(&points, &local_out, fmu, SETTINGS, false).expect_err(name).to_string();
        assert!(error.starts_with(&format!("{}{expected}", points.display())), "{name}: {error}");
        assert!(!local_out.exists(), "{name}: the local run wrote {}", local_out.display());

        let dask_out = dir.join(format!("{name}-dask.csv"));
        let (ok, stdout, stderr) = dask(&python, &points, &dask_out, fmu);
        assert!(!ok, "{name}: study.py accepted it:\n{stdout}");
        assert_eq!(stderr.trim_end(), format!("study.py: {error}"), "{name}");
        assert!(!dask_out.exists(), "{name}: study.py wrote {}", dask_out.display());
    }
    // Settings: the same check on both sides.
    let points = dir.join("good.csv");
    std::fs::write(&points, "omega\n100\n").unwrap();
    let bad = SteadyState { settle_time: 4.0, step: 0.0 };
    let error = doe::run_file(&points, &dir.join("out.csv"), fmu, bad, false).expect_err("step 0").to_string();
    assert_eq!(error, "the step must be a positive number of seconds, not 0");
    let output = Command::new(&python)
        .arg(script())
        .args(["--points".as_ref(), points.as_os_str(), "--out".as_ref(), dir.join("out.csv").as_os_str()])
        .args(["--fmu".as_ref(), fmu.as_os_str(), "--step".as_ref(), "0".as_ref()])
        .output()
        .unwrap();
    assert!(!output.status.success());
    assert_eq!(String::from_utf8_lossy(&output.stderr).trim_end(), format!("study.py: {error}"));
    assert!(!dir.join("out.csv").exists());
}
