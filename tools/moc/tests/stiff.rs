//! A stiff model compiled by moc: Robertson's kinetics. The runtime starts with Dormand–Prince,
//! detects the stiffness, switches to its implicit method, which uses the Jacobian moc
//! generated symbolically, and meets the tolerance at t = 40 against the literature values.

use std::sync::Mutex;

static MESSAGES: Mutex<Vec<String>> = Mutex::new(Vec::new());

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, record: &log::Record) {
        MESSAGES.lock().unwrap().push(record.args().to_string());
    }
    fn flush(&self) {}
}

#[test]
fn robertson_switches_to_the_implicit_method_with_the_generated_jacobian() {
    log::set_logger(&Capture).unwrap();
    log::set_max_level(log::LevelFilter::Trace);
    let text = std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/Robertson.mo")).unwrap();
    let file = moc::syntax::SourceFile::new("Robertson.mo", text);
    let out = tempfile::tempdir().unwrap();
    let fmu = fmi_import::Fmu::open(moc::build_fmu(&file, None, out.path()).unwrap()).unwrap();
    let mut instance = fmu.instantiate("robertson", true).unwrap();
    instance.set_debug_logging(true, &["logSolver"]).unwrap();
    instance.setup_experiment(Some(1e-6), 0.0, Some(40.0)).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    for n in 0..40 {
        instance.do_step(n as f64, 1.0).unwrap();
    }
    let y = ["y1", "y2", "y3"].map(|v| instance.get_real_by_name(v).unwrap());
    let reference = [0.7158270687, 9.185534764e-6, 0.2841637457];
    for (value, expected) in y.iter().zip(reference) {
        assert!((value - expected).abs() < 1e-4 * expected, "{value} vs {expected}");
    }
    let messages = MESSAGES.lock().unwrap().clone();
    assert!(messages.iter().any(|m| m.contains("stiffness detected")), "{messages:#?}");
    assert!(messages.iter().any(|m| m.contains("Rodas") && m.contains("the model's")), "the generated Jacobian must be used: {messages:#?}");
}
