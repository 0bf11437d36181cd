//! What the FMU-building tests of moc share: compiling a model into an FMU of its own folder,
//! starting an instance, and the exact solution of a linear system to compare with.
#![allow(dead_code)] // each test binary uses its part

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use fmi_import::{Fmu, Instance};
use fmu_runtime::nalgebra::{DMatrix, DVector};
use moc::syntax::SourceFile;

/// A test fixture under tests/fixtures.
pub fn fixture(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(path)
}

/// Compiles model `model` (the file's default one when `None`) of `file` into an FMU in a
/// folder of its own under target/fmu-tests/`suite` — tests run in parallel, and two of them
/// may build the same model — and opens it.
pub fn compile(file: &SourceFile, model: Option<&str>, suite: &str) -> Fmu {
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, Ordering::Relaxed);
    let out = fmu_build::target_dir().join("fmu-tests").join(suite).join(n.to_string());
    Fmu::open(moc::build_fmu(file, model, &out).unwrap_or_else(|e| panic!("{e}"))).unwrap()
}

/// An instance through initialization at t = 0, with the relative tolerance given.
pub fn start(fmu: &Fmu, tolerance: f64) -> Instance {
    let mut instance = fmu.instantiate("moc-test", false).unwrap();
    instance.setup_experiment(Some(tolerance), 0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    instance
}

/// `exp(A·t)·x0`, the solution of the linear system `ẋ = A·x` from `x0`.
pub fn linear(a: &DMatrix<f64>, x0: &DVector<f64>, t: f64) -> DVector<f64> {
    (a * t).exp() * x0
}
