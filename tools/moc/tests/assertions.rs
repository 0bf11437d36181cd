//! `assert(condition, message, level)` in a compiled model: a violated error-level assertion
//! fails the call that computed the values (`fmi2ExitInitializationMode`, `fmi2DoStep`) with
//! `fmi2Error` and a message naming the assertion's place and text; a warning-level one is
//! logged and the simulation goes on.

use moc::syntax::SourceFile;

const MODEL: &str = "model Asserted\n  parameter Real limit = 1.5;\n  Real x(start = 1, fixed = true);\nequation\n  der(x) = 1;\n  assert(x < limit, \"x has passed its limit\");\n  assert(x < 1.2, \"x above 1.2\", AssertionLevel.warning);\nend Asserted;\n";

fn fmu() -> (tempfile::TempDir, fmi_import::Fmu) {
    let file = SourceFile::new("Asserted.mo", MODEL.to_owned());
    let out = tempfile::tempdir().unwrap();
    let path = moc::build_fmu(&file, None, out.path()).unwrap_or_else(|e| panic!("{e}"));
    let fmu = fmi_import::Fmu::open(&path).unwrap();
    (out, fmu)
}

#[test]
fn a_violated_assertion_fails_the_step_with_fmi2error() {
    let (_dir, fmu) = fmu();
    let mut instance = fmu.instantiate("asserted", true).unwrap();
    instance.setup_experiment(None, 0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    let h = 0.05;
    let mut failed_at = None;
    for k in 0..20 {
        let t = k as f64 * h;
        match instance.do_step(t, h) {
            Ok(()) => {}
            Err(e) => {
                assert_eq!(e.status(), Some(fmi_import::Status::Error), "{e}");
                assert!(e.to_string().contains("the assertion at Asserted.mo:6:3 is violated: x has passed its limit"), "{e}");
                failed_at = Some(t + h);
                break;
            }
        }
    }
    // x = 1 + t passes 1.5 at t = 0.5: the first step whose end has x ≥ 1.5 fails, the warning
    // (x above 1.2 from t = 0.2 on) fails none.
    let end = failed_at.expect("a step fails");
    assert!((end - 0.5).abs() < 1e-9, "failed at {end}");
}

#[test]
fn a_violated_assertion_fails_initialization() {
    let (_dir, fmu) = fmu();
    let limit = fmu.variable("limit").unwrap().value_reference;
    let mut instance = fmu.instantiate("asserted", true).unwrap();
    instance.setup_experiment(None, 0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.set_real(&[limit], &[0.5]).unwrap();
    let e = instance.exit_initialization_mode().unwrap_err();
    assert_eq!(e.status(), Some(fmi_import::Status::Error), "{e}");
    assert!(e.to_string().contains("at the initial state, the assertion at Asserted.mo:6:3 is violated: x has passed its limit (t = 0)"), "{e}");
}

#[test]
fn an_assertion_in_an_if_equation_holds_where_its_branch_is_taken() {
    // x = 2·t: the assertion x < 0.5 is checked only while t > 0.5 holds, i.e. it fails at
    // once there (x = 1), not before.
    let text = "model Guarded\n  Real x = 2 * time;\nequation\n  if time > 0.5 then\n    assert(x < 0.5, \"x too large late\");\n  else\n    assert(x < 1.5, \"x too large early\");\n  end if;\nend Guarded;\n";
    let file = SourceFile::new("Guarded.mo", text.to_owned());
    let out = tempfile::tempdir().unwrap();
    let fmu = fmi_import::Fmu::open(moc::build_fmu(&file, None, out.path()).unwrap_or_else(|e| panic!("{e}"))).unwrap();
    let mut instance = fmu.instantiate("guarded", false).unwrap();
    instance.setup_experiment(None, 0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    let h = 0.1;
    let mut failed = None;
    for k in 0..10 {
        if let Err(e) = instance.do_step(k as f64 * h, h) {
            assert!(e.to_string().contains("x too large late"), "{e}");
            failed = Some((k + 1) as f64 * h);
            break;
        }
    }
    let at = failed.expect("the late branch's assertion fails");
    assert!((at - 0.6).abs() < 1e-9, "failed at {at}");
}
