//! A compiled model whose variable has no finite value at run time: the step that would make it
//! NaN is refused (`fmi2Discard`), and the message names the variable and the equation that
//! computes it, with its place in the .mo file.

use moc::syntax::SourceFile;

const MODEL: &str = "model Draining \"an output that becomes NaN after 0.015 s\"\n  output Real y;\nequation\n  y = 1000*sqrt(0.015 - time);\nend Draining;\n";

#[test]
fn a_nan_output_is_refused_naming_its_equation() {
    let file = SourceFile::new("Draining.mo", MODEL.to_owned());
    let out = tempfile::tempdir().unwrap();
    let path = moc::build_fmu(&file, None, out.path()).unwrap_or_else(|e| panic!("{e}"));
    let fmu = fmi_import::Fmu::open(&path).unwrap();
    let y = fmu.variable("y").unwrap().value_reference;
    let mut instance = fmu.instantiate("draining", true).unwrap();
    instance.setup_experiment(None, 0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    instance.do_step(0.0, 0.01).unwrap();
    let mut value = [0.0];
    instance.get_real(&[y], &mut value).unwrap();
    assert!((value[0] - 1000.0 * 0.005f64.sqrt()).abs() < 1e-9);
    let refused = instance.do_step(0.01, 0.01).unwrap_err();
    assert_eq!(refused.status(), Some(fmi_import::Status::Discard), "{refused}");
    let text = refused.to_string();
    assert!(
        text.contains("the variable \"y\" (computed by the equation at Draining.mo:4:3: y = 1000*sqrt(0.015 - time)) would be NaN"),
        "{text}"
    );
    // The FMU stays at the last good time, with its last good value.
    instance.get_real(&[y], &mut value).unwrap();
    assert!((value[0] - 1000.0 * 0.005f64.sqrt()).abs() < 1e-9);
}

/// A linear loop without a solution (two parallel lines) fails `fmi2ExitInitializationMode`,
/// and the message names the loop's equations.
#[test]
fn an_unsolvable_loop_fails_initialization_naming_its_equations() {
    let text = "model Parallel\n  Real a;\n  Real b;\n  output Real y;\nequation\n  a + b = 1;\n  2*a + 2*b = 3;\n  y = a;\nend Parallel;\n";
    let file = SourceFile::new("Parallel.mo", text.to_owned());
    let out = tempfile::tempdir().unwrap();
    let path = moc::build_fmu(&file, None, out.path()).unwrap_or_else(|e| panic!("{e}"));
    let fmu = fmi_import::Fmu::open(&path).unwrap();
    let mut instance = fmu.instantiate("parallel", true).unwrap();
    instance.setup_experiment(None, 0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    let refused = instance.exit_initialization_mode().unwrap_err();
    assert_eq!(refused.status(), Some(fmi_import::Status::Error), "{refused}");
    let message = refused.to_string();
    assert!(message.contains("the 2 equations of one algebraic loop, at Parallel.mo:6:3: a + b = 1; Parallel.mo:7:3: 2*a + 2*b = 3"), "{message}");
}
