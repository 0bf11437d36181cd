//! The tractor written in Modelica, compiled by moc, against the hand-written TractorEngine.fmu:
//! the same interface (names, causality and units of the inputs, outputs and parameters), and
//! for the same time-varying inputs and parameters the same outputs. Two models:
//!
//! - examples/TractorEngine.mo, the flat equations: to 1e-10 relative (the compiled model is
//!   integrated by Dormand–Prince at tolerance 1e-12, the hand-written one exactly; measured:
//!   4.4e-11 for F_u, the largest, about 1e-12 for the displacements);
//! - examples/TractorEngineComponents.mo, the same physics assembled from components (planar
//!   frame, library spring-dampers, masses and sources, the support, the imbalance block): to
//!   1e-9 relative (measured: 4.4e-11 for F_u, the largest).

use fmi_import::modeldesc::{Causality, ScalarVariable, VariableKind};
use fmi_import::Fmu;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

const OUTPUTS: [&str; 11] = ["y1", "y2", "phi", "y_d", "y1_dot", "y2_dot", "phi_dot", "y_d_dot", "F_d", "F_u", "delta"];

/// The outputs at each of 4000 steps of 1 ms, with omega, c_d, M_res ramping or oscillating, a
/// 10 mm road bump under the front wheels at 1.0–1.2 s, and m_d off its default.
fn run(fmu: &Fmu, tolerance: Option<f64>) -> Vec<[f64; 11]> {
    let mut instance = fmu.instantiate("compare", false).unwrap();
    instance.setup_experiment(tolerance, 0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.set_real_by_name("omega", 50.0).unwrap();
    instance.set_real_by_name("m_d", 450.0).unwrap(); // a parameter off its default
    instance.exit_initialization_mode().unwrap();
    let h = 1e-3;
    let mut rows = Vec::new();
    for n in 0..4000 {
        let t = n as f64 * h;
        instance.set_real_by_name("omega", 50.0 + 30.0 * t).unwrap();
        instance.set_real_by_name("c_d", 300e3 - 10e3 * t).unwrap();
        instance.set_real_by_name("M_res", 2000.0 * t.sin()).unwrap();
        instance.set_real_by_name("z1", if (1.0..1.2).contains(&t) { 0.01 } else { 0.0 }).unwrap();
        instance.do_step(t, h).unwrap();
        let mut row = [0.0; OUTPUTS.len()];
        for (k, name) in OUTPUTS.iter().enumerate() {
            row[k] = instance.get_real_by_name(name).unwrap();
        }
        rows.push(row);
    }
    rows
}

/// The hand-written TractorEngine.fmu, built once for the tests of this file (which run in
/// parallel, and would otherwise write the same archive at once).
fn hand_written() -> &'static Path {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    FMU.get_or_init(|| fmu_build::build_tractor_engine(&fmu_build::target_dir().join("fmu"), &fmu_build::Options::release()).unwrap())
}

fn unit(v: &ScalarVariable) -> Option<&str> {
    match &v.kind {
        VariableKind::Real(r) => r.unit.as_deref(),
        _ => None,
    }
}

/// Compiles examples/`example` with moc, checks that it has the hand-written FMU's interface
/// (but for its option of starting on the periodic steady state, `start_steady`, which is not
/// part of the equations), runs both, and returns per output the largest difference relative to
/// the output's largest magnitude.
fn compare_with_hand_written(example: &str) -> Vec<(&'static str, f64)> {
    let root = fmu_build::workspace_root();
    let out = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root.join("examples").join(example)).unwrap();
    let file = moc::syntax::SourceFile::new(example, text);
    let compiled = moc::build_fmu(&file, None, out.path()).unwrap_or_else(|e| panic!("{e}"));
    let (compiled, hand) = (Fmu::open(&compiled).unwrap(), Fmu::open(hand_written()).unwrap());
    let scripted = |v: &&ScalarVariable| {
        v.name != "start_steady" && matches!(v.causality(), Causality::Input | Causality::Output | Causality::Parameter)
    };
    for v in hand.description().model_variables.iter().filter(scripted) {
        let other = compiled.variable(&v.name).unwrap_or_else(|_| panic!("{example} lacks {}", v.name));
        assert_eq!(other.causality(), v.causality(), "{example}: {}", v.name);
        assert_eq!(unit(other), unit(v), "{example}: {}", v.name);
    }
    let (a, b) = (run(&hand, None), run(&compiled, Some(1e-12)));
    let differences = OUTPUTS.iter().enumerate().map(|(k, &name)| {
        let scale = a.iter().map(|r| r[k].abs()).fold(0.0, f64::max);
        let diff = a.iter().zip(&b).map(|(x, y)| (x[k] - y[k]).abs()).fold(0.0, f64::max) / scale;
        println!("{example} {name}: largest relative difference {diff:e}");
        (name, diff)
    });
    differences.collect()
}

#[test]
fn the_compiled_tractor_matches_the_hand_written_fmu() {
    for (name, diff) in compare_with_hand_written("TractorEngine.mo") {
        assert!(diff < 1e-10, "{name}: {diff:e}");
    }
}

#[test]
fn the_component_tractor_matches_the_hand_written_fmu() {
    for (name, diff) in compare_with_hand_written("TractorEngineComponents.mo") {
        assert!(diff <= 1e-9, "{name}: {diff:e}");
    }
}
