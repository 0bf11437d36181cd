//! examples/TractorEngine.mo compiled by moc against the hand-written TractorEngine.fmu: the
//! same interface names, and for the same inputs and parameters the same outputs to 1e-10
//! relative (the compiled model is integrated by Dormand–Prince at tolerance 1e-12, the
//! hand-written one exactly; measured: 4.4e-11 for F_u, the largest, about 1e-12 for the
//! displacements).

use fmi_import::Fmu;

const OUTPUTS: [&str; 11] = ["y1", "y2", "phi", "y_d", "y1_dot", "y2_dot", "phi_dot", "y_d_dot", "F_d", "F_u", "delta"];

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

#[test]
fn the_compiled_tractor_matches_the_hand_written_fmu() {
    let root = fmu_build::workspace_root();
    let out = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root.join("examples/TractorEngine.mo")).unwrap();
    let file = moc::syntax::SourceFile::new("TractorEngine.mo", text);
    let compiled = moc::build_fmu(&file, None, out.path()).unwrap();
    let hand = fmu_build::build_tractor_engine(&fmu_build::target_dir().join("fmu"), true).unwrap();
    let (compiled, hand) = (Fmu::open(&compiled).unwrap(), Fmu::open(&hand).unwrap());
    // The interface users script against is the same, but for the hand-written FMU's option of
    // starting on the periodic steady state (`start_steady`), which is not part of the equations.
    let scripted = |v: &&fmi_import::modeldesc::ScalarVariable| {
        v.name != "start_steady"
            && matches!(v.causality(), fmi_import::modeldesc::Causality::Input | fmi_import::modeldesc::Causality::Output | fmi_import::modeldesc::Causality::Parameter)
    };
    for v in hand.description().model_variables.iter().filter(scripted) {
        let other = compiled.variable(&v.name).unwrap_or_else(|_| panic!("the compiled FMU lacks {}", v.name));
        assert_eq!(other.causality(), v.causality(), "{}", v.name);
    }
    let (a, b) = (run(&hand, None), run(&compiled, Some(1e-12)));
    for (k, name) in OUTPUTS.iter().enumerate() {
        let scale = a.iter().map(|r| r[k].abs()).fold(0.0, f64::max);
        let diff = a.iter().zip(&b).map(|(x, y)| (x[k] - y[k]).abs()).fold(0.0, f64::max) / scale;
        println!("{name}: largest relative difference {diff:e}");
        assert!(diff < 1e-10, "{name}: {diff:e}");
    }
}
