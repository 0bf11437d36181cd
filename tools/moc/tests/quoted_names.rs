//! Quoted identifiers (`'Engine mount #2'`, `'c"x'`, `'ü'`) build: the model's
//! `modelIdentifier` is a C identifier made of its name, and every variable keeps the Modelica
//! spelling in modelDescription.xml (the naming convention flat where a name is not a legal
//! FMI structured name).

use moc::syntax::SourceFile;

const MODEL: &str = r#"
model 'Engine mount #2' "a model and variables with quoted names"
  parameter Real 'c"x' = 2;
  parameter Real 'k 1' = 0.5;
  Real 'ü'(start = 1, fixed = true);
  output Real 'y.out';
equation
  der('ü') = -'c"x' * 'ü';
  'y.out' = 'k 1' * 'ü';
end 'Engine mount #2';
"#;

#[test]
fn quoted_names_build_and_keep_their_spelling() {
    let file = SourceFile::new("Quoted.mo", MODEL.to_owned());
    let out = tempfile::tempdir().unwrap();
    let path = moc::build_fmu(&file, None, out.path()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(path.file_name().unwrap(), "Engine_mount__2.fmu");
    let fmu = fmi_import::Fmu::open(&path).unwrap();
    let md = fmu.description();
    assert_eq!(md.model_name, "'Engine mount #2'");
    assert_eq!(md.variable_naming_convention(), modeldesc::VariableNamingConvention::Flat);
    for name in ["'c\"x'", "'k 1'", "'ü'", "der('ü')", "'y.out'"] {
        assert!(md.model_variables.iter().any(|v| v.name == name), "{name} in modelDescription.xml");
    }
    let reference = |name: &str| fmu.variable(name).unwrap().value_reference;
    let mut instance = fmu.instantiate("quoted", false).unwrap();
    instance.setup_experiment(None, 0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    for k in 0..100 {
        instance.do_step(k as f64 * 0.01, 0.01).unwrap();
    }
    let mut y = [0.0; 2];
    instance.get_real(&[reference("'ü'"), reference("'y.out'")], &mut y).unwrap();
    // ü' = −2·ü from 1: e^(−2) at t = 1, integrated by the exact stepper.
    let exact = (-2.0f64).exp();
    assert!((y[0] - exact).abs() < 1e-12, "{} vs {exact}", y[0]);
    assert!((y[1] - 0.5 * exact).abs() < 1e-12);
}

/// A model whose names are all structured keeps the structured convention.
#[test]
fn plain_names_stay_structured() {
    let file = SourceFile::new("Plain.mo", "model Plain\n  Real x(start = 1, fixed = true);\nequation\n  der(x) = -x;\nend Plain;\n".to_owned());
    let compiled = moc::compile(&file, None).unwrap_or_else(|d| panic!("{}", d.render(&file)));
    let md = fmu_package::description::model_description(&compiled.info);
    assert_eq!(md.variable_naming_convention(), modeldesc::VariableNamingConvention::Structured);
    assert_eq!(compiled.info.model_identifier, "Plain");
}
