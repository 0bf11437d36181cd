//! moc as an installed tool: the moc program, alone in a temporary `<root>/bin` as
//! `cargo install --path tools/moc --root <root>` leaves it, run in a folder outside the
//! checkout with a fresh cache folder — the runtime's sources come from the binary — gives an
//! FMU that solves `der(x) = -x`, `x(0) = 1`: `x(1) = e^-1`.
//!
//! The program is the one cargo built for this test (`cargo install` builds the same binary
//! and copies it; building it a second time with `moc`'s own feature set would recompile moc
//! and nalgebra, a minute of the test run, for nothing this test checks). The installed moc
//! compiles into the workspace's target folder (`MOC_TARGET_DIR`), reusing the compiled
//! nalgebra; what is checked — that the binary needs no checkout: the runtime's sources it
//! compiles are the ones it writes into the fresh cache — depends on neither.

mod common;

use std::process::Command;
use std::time::Instant;

const DECAY: &str = "model Decay\n  Real x(start = 1, fixed = true);\nequation\n  der(x) = -x;\nend Decay;\n";

#[test]
fn the_installed_moc_builds_an_fmu_outside_the_checkout() {
    let root = fmu_build::workspace_root();
    let installed = tempfile::tempdir().unwrap();
    let program = installed.path().join("bin").join(format!("moc{}", std::env::consts::EXE_SUFFIX));
    std::fs::create_dir_all(program.parent().unwrap()).unwrap();
    std::fs::copy(env!("CARGO_BIN_EXE_moc"), &program).unwrap();

    let work = tempfile::tempdir().unwrap();
    assert!(!work.path().starts_with(&root), "the model's folder is outside the checkout");
    std::fs::write(work.path().join("Decay.mo"), DECAY).unwrap();
    let started = Instant::now();
    let build = Command::new(&program)
        .current_dir(work.path())
        .args(["build", "Decay.mo"])
        .env("MOC_CACHE_DIR", work.path().join("cache"))
        .env("MOC_TARGET_DIR", fmu_build::target_dir())
        .env_remove("CARGO_TARGET_DIR")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&build.stderr);
    assert!(build.status.success(), "moc build failed:\n{stderr}");
    eprintln!("built Decay.fmu with a cold cache in {:.1} s", started.elapsed().as_secs_f64());
    assert!(stderr.contains("first build"), "a cold build says what it does: {stderr}");
    assert_eq!(String::from_utf8_lossy(&build.stdout).trim(), "Decay.fmu");

    let fmu = fmi_import::Fmu::open(work.path().join("Decay.fmu")).unwrap();
    let mut instance = common::start(&fmu, 1e-10);
    for n in 0..10 {
        instance.do_step(n as f64 * 0.1, 0.1).unwrap();
    }
    let x = instance.get_real_by_name("x").unwrap();
    assert!((x - (-1.0f64).exp()).abs() < 1e-6, "x(1) = {x}, e^-1 = {}", (-1.0f64).exp());
}
