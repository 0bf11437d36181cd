//! An FMU made by another tool through our importer and master: a pythonfmu speed sensor
//! (built here from `interop/speed_sensor.py`) between the load profile and the support
//! controller of the field-work system.
//!
//! A pythonfmu binary needs the Python runtime's symbols in the process: the test loads the
//! interpreter library of the interop environment with `RTLD_GLOBAL` and points `PYTHONHOME`
//! at its installation, as a host embedding such FMUs must. This test binary has one test,
//! so setting the environment cannot race with another test.

use std::path::{Path, PathBuf};
use std::process::Command;

use cosim::{Algorithm, Options, System};

/// The shared Python library and home of the interop environment's interpreter.
fn python_runtime(python: &Path) -> (PathBuf, PathBuf) {
    let output = Command::new(python)
        .args([
            "-c",
            "import os, sys, sysconfig; \
             print(os.path.join(sysconfig.get_config_var('LIBDIR'), sysconfig.get_config_var('INSTSONAME'))); \
             print(sys.base_prefix)",
        ])
        .output()
        .expect("running the interop python");
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let text = String::from_utf8(output.stdout).unwrap();
    let mut lines = text.lines();
    let library = PathBuf::from(lines.next().unwrap());
    let home = PathBuf::from(lines.next().unwrap());
    assert!(library.is_file(), "the interpreter's shared library {} is missing: pythonfmu FMUs cannot be hosted", library.display());
    (library, home)
}

#[test]
fn a_pythonfmu_fmu_runs_through_our_master() {
    let python = fmu_tests::python_env();
    let out = fmu_build::target_dir().join("fmu-tests").join(format!("foreign-{}", std::process::id()));
    let field_work = studies::field_work::assemble(&out).unwrap();
    let system_dir = out.join("foreign");
    let resources = system_dir.join("resources");
    std::fs::create_dir_all(&resources).unwrap();
    for name in ["LoadProfile.fmu", "SupportController.fmu", "TractorEngine.fmu"] {
        std::fs::copy(field_work.folder.join("resources").join(name), resources.join(name)).unwrap();
    }
    let root = fmu_build::workspace_root();
    std::fs::copy(root.join("tests/interop/foreign-system.ssd"), system_dir.join("SystemStructure.ssd")).unwrap();
    let pythonfmu = python.parent().unwrap().join("pythonfmu");
    let status = Command::new(&pythonfmu)
        .args(["build", "-f"])
        .arg(root.join("tests/interop/speed_sensor.py"))
        .arg("-d")
        .arg(&resources)
        .status()
        .expect("running pythonfmu");
    assert!(status.success(), "pythonfmu build failed: {status}");
    assert!(resources.join("SpeedSensor.fmu").is_file());

    let (library, home) = python_runtime(&python);
    // SAFETY: loading the Python runtime runs its initialisers, which have no preconditions.
    let runtime = unsafe {
        libloading::os::unix::Library::open(Some(&library), libloading::os::unix::RTLD_NOW | libloading::os::unix::RTLD_GLOBAL)
    }
    .unwrap_or_else(|e| panic!("loading {}: {e}", library.display()));
    std::mem::forget(runtime); // the FMU's interpreter lives as long as the process
    std::env::set_var("PYTHONHOME", &home);

    let system = System::load(&system_dir).unwrap();
    let options = Options {
        start: Some(0.0),
        stop: Some(10.0),
        step: 1e-3,
        algorithm: Algorithm::Jacobi,
        record: ["LoadProfile.omega", "SpeedSensor.omega_measured", "SupportController.c_d", "TractorEngine.y_d"]
            .map(String::from)
            .to_vec(),
        progress: false,
        extrapolate_inputs: false,
    };
    let results = cosim::run(&system, &options).unwrap();
    let omega = results.column("LoadProfile.omega").unwrap();
    let measured = results.column("SpeedSensor.omega_measured").unwrap();
    let c_d = results.column("SupportController.c_d").unwrap();
    // The sensor's own law, recomputed: over each Jacobi step it sees the speed at the step's start.
    let decay = (-1e-3f64 / 0.05).exp();
    let mut expected = measured[0];
    assert_eq!(expected, omega[0], "the sensor starts at the speed");
    for k in 1..omega.len() {
        expected = omega[k - 1] + (expected - omega[k - 1]) * decay;
        assert!((measured[k] - expected).abs() <= 1e-9 * expected.abs(), "step {k}: {} vs {expected}", measured[k]);
    }
    // Its output reached the controller (the schedule read at the measured, lagging speed).
    let schedule = |w: f64| -> f64 {
        let points = [(0.0, 250e3), (100.0, 250e3), (150.0, 300e3), (200.0, 350e3), (260.0, 350e3)];
        let i = points.iter().rposition(|p| p.0 <= w).unwrap().min(points.len() - 2);
        let ((x0, y0), (x1, y1)) = (points[i], points[i + 1]);
        y0 + (y1 - y0) * ((w - x0) / (x1 - x0)).clamp(0.0, 1.0)
    };
    for k in 2..c_d.len() {
        assert!((c_d[k] - schedule(measured[k - 1])).abs() <= 1e-6 * c_d[k], "step {k}");
    }
    assert!(results.column("TractorEngine.y_d").unwrap().iter().all(|v| v.is_finite()));
    std::fs::remove_dir_all(&out).ok();
}
