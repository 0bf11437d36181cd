//! The importer on the project's own FMU: open, set inputs by name, step,
//! read outputs; the FMU's errors as `Err` with its messages; the typed
//! `Var` handles and the value-reference API agree with the by-name API.

mod common;

use fmi_import::modeldesc::Causality;
use fmi_import::{BaseType, Error, Fmu, Phase, Status};

fn open() -> Fmu {
    Fmu::open(common::tractor_engine()).expect("TractorEngine.fmu opens")
}

/// An instance initialized at `omega`, ready to step from 0.
fn initialized(fmu: &Fmu, name: &str, omega: f64) -> fmi_import::Instance {
    let mut instance = fmu.instantiate(name, false).unwrap();
    instance.setup_experiment(None, 0.0, Some(10.0)).unwrap();
    instance.set_real_by_name("omega", omega).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    instance
}

#[test]
fn opens_with_the_model_description_and_a_file_uri() {
    let fmu = open();
    assert_eq!(fmu.description().model_name, "TractorEngine");
    assert_eq!(fmu.model_identifier(), "TractorEngine");
    assert!(fmu.library_path().ends_with("binaries/linux64/TractorEngine.so"));
    assert!(fmu.resource_uri().starts_with("file:///"), "{}", fmu.resource_uri());
    assert!(fmu.resource_uri().ends_with("/resources"));
    let inputs: Vec<&str> = fmu.variables_with(Causality::Input).map(|v| v.name.as_str()).collect();
    assert_eq!(inputs, ["omega", "c_d", "alpha_d", "M_res", "z1", "z2"]);
    assert_eq!(fmu.variable("y_d").unwrap().value_reference, 9);
}

#[test]
fn runs_with_inputs_set_by_name_and_outputs_read_by_name() {
    let fmu = open();
    let mut instance = initialized(&fmu, "engine", 150.0);
    assert_eq!(instance.phase(), Phase::Stepping);
    // The FMU starts at the static equilibrium: no imbalance motion yet.
    let y_d_0 = instance.get_real_by_name("y_d").unwrap();
    let h = 1e-3;
    let mut largest: f64 = 0.0;
    for n in 0..500 {
        instance.do_step(n as f64 * h, h).unwrap();
        largest = largest.max((instance.get_real_by_name("y_d").unwrap() - y_d_0).abs());
    }
    assert!(largest > 1e-6 && largest < 1e-2, "power unit moves by {largest} m");
    assert_eq!(instance.get_real_by_name("omega").unwrap(), 150.0);
    assert!((instance.last_successful_time().unwrap() - 0.5).abs() < 1e-12);
    assert!(!instance.terminate_requested().unwrap());
    instance.terminate().unwrap();
    assert_eq!(instance.phase(), Phase::Terminated);
}

#[test]
fn a_step_at_the_wrong_time_is_an_error_with_the_fmus_message() {
    let fmu = open();
    let mut instance = initialized(&fmu, "late", 100.0);
    instance.do_step(0.0, 0.01).unwrap();
    let error = instance.do_step(0.5, 0.01).unwrap_err();
    match &error {
        Error::Fmu { function, status, instance, messages } => {
            assert_eq!(*function, "fmi2DoStep");
            assert_eq!(*status, Status::Error);
            assert_eq!(instance, "late");
            assert!(messages.iter().any(|m| m.text.contains("is not the FMU's time")), "{messages:?}");
            assert!(messages.iter().all(|m| m.status == Status::Error));
        }
        other => panic!("expected an FMU error, got {other:?}"),
    }
    let text = error.to_string();
    assert!(text.starts_with("fmi2DoStep on instance \"late\" returned fmi2Error: "), "{text}");
    assert!(text.contains("is not the FMU's time"), "{text}");
    // The messages belong to the failing call only.
    assert!(instance.get_real_by_name("y_d").is_ok());
}

#[test]
fn setting_an_output_names_the_variable_and_the_rule() {
    let fmu = open();
    let mut instance = fmu.instantiate("outputs", false).unwrap();
    let error = instance.set_real_by_name("y_d", 1.0).unwrap_err();
    assert!(matches!(&error, Error::NotSettable { name, causality: Causality::Output, .. } if name == "y_d"));
    assert_eq!(
        error.to_string(),
        "cannot set \"y_d\": it is a continuous output variable, and before initialization only inputs \
         and variables with initial=\"exact\" or \"approx\" can be set"
    );
}

#[test]
fn fixed_parameters_can_be_set_before_but_not_after_initialization() {
    let fmu = open();
    let parameter = fmu
        .variables_with(Causality::Parameter)
        .find(|v| v.variability() == fmi_import::modeldesc::Variability::Fixed && v.as_real().is_some())
        .expect("TractorEngine has fixed Real parameters")
        .name
        .clone();
    let mut instance = fmu.instantiate("parameters", false).unwrap();
    let value = instance.get_real_by_name(&parameter);
    // FMI 2.0 allows fmi2GetReal only after fmi2EnterInitializationMode; the FMU may refuse.
    let start = fmu.variable(&parameter).unwrap().as_real().unwrap().start.unwrap();
    if let Ok(value) = value {
        assert_eq!(value, start);
    }
    instance.set_real_by_name(&parameter, start * 1.01).unwrap();
    instance.setup_experiment(None, 0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    assert_eq!(instance.get_real_by_name(&parameter).unwrap(), start * 1.01);
    let error = instance.set_real_by_name(&parameter, start).unwrap_err();
    assert!(error.to_string().contains("while stepping only inputs and tunable parameters can be set"), "{error}");
    assert!(error.to_string().contains(&format!("\"{parameter}\"")), "{error}");
}

#[test]
fn unknown_names_and_wrong_types_are_errors_naming_the_variable() {
    let fmu = open();
    let mut instance = fmu.instantiate("names", false).unwrap();
    let error = instance.set_real_by_name("omgea", 1.0).unwrap_err();
    assert!(matches!(&error, Error::UnknownVariable { name, .. } if name == "omgea"));
    assert_eq!(error.to_string(), "TractorEngine has no variable \"omgea\"");
    let error = instance.set_integer_by_name("omega", 1).unwrap_err();
    assert!(matches!(&error, Error::WrongType { name, expected: BaseType::Integer, found: "Real" } if name == "omega"));
    assert_eq!(error.to_string(), "\"omega\" is a Real variable, not Integer");
    assert!(matches!(fmu.var::<bool>("c_d"), Err(Error::WrongType { .. })));
    assert!(matches!(fmu.variable("nothing"), Err(Error::UnknownVariable { .. })));
}

#[test]
fn resolved_vars_and_value_references_agree_with_names() {
    let fmu = open();
    let omega = fmu.var::<f64>("omega").unwrap();
    let outputs: Vec<u32> = fmu.variables_with(Causality::Output).map(|v| v.value_reference).collect();
    let y_d = fmu.var::<f64>("y_d").unwrap();
    assert_eq!(y_d.value_reference(), 9);
    assert_eq!(y_d.causality(), Causality::Output);
    let mut a = initialized(&fmu, "by-name", 120.0);
    let mut b = fmu.instantiate("by-reference", false).unwrap();
    b.setup_experiment(None, 0.0, Some(10.0)).unwrap();
    b.set(omega, 120.0).unwrap();
    b.enter_initialization_mode().unwrap();
    b.exit_initialization_mode().unwrap();
    let mut values = vec![0.0; outputs.len()];
    for n in 0..100 {
        let t = n as f64 * 2e-3;
        a.set_real_by_name("omega", 120.0 + t).unwrap();
        b.set(omega, 120.0 + t).unwrap();
        a.do_step(t, 2e-3).unwrap();
        b.do_step(t, 2e-3).unwrap();
        b.get_real(&outputs, &mut values).unwrap();
        assert_eq!(values[3], b.get(y_d).unwrap());
        assert_eq!(a.get_real_by_name("y_d").unwrap(), values[3], "instances side by side agree at step {n}");
    }
    assert!(matches!(
        b.get_real(&outputs, &mut [0.0]),
        Err(Error::LengthMismatch { function: "fmi2GetReal", values: 1, .. })
    ));
    // Setting an output through a resolved handle is checked too.
    assert!(matches!(b.set(y_d, 0.0), Err(Error::NotSettable { .. })));
}

#[test]
fn reset_returns_to_instantiated_and_runs_again() {
    let fmu = open();
    let mut instance = initialized(&fmu, "again", 100.0);
    instance.do_step(0.0, 0.1).unwrap();
    let first = instance.get_real_by_name("y_d").unwrap();
    instance.reset().unwrap();
    assert_eq!(instance.phase(), Phase::Instantiated);
    instance.setup_experiment(None, 0.0, Some(10.0)).unwrap();
    instance.set_real_by_name("omega", 100.0).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    instance.do_step(0.0, 0.1).unwrap();
    assert_eq!(instance.get_real_by_name("y_d").unwrap(), first);
}

#[test]
fn bad_input_is_refused_with_the_fmus_reason_and_debug_logging_reaches_log() {
    common::captured::install();
    let fmu = open();
    let mut instance = fmu.instantiate("chatty", true).unwrap();
    instance.setup_experiment(None, 0.0, None).unwrap();
    let error = instance.set_real_by_name("omega", f64::NAN).unwrap_err();
    assert_eq!(error.status(), Some(Status::Error));
    assert!(!error.messages().is_empty(), "the FMU says why: {error}");
    assert!(error.messages().iter().all(|m| m.category == "logStatusError"));
    // With logging on, the FMU's debug categories arrive in the `log` crate, by instance.
    assert!(!common::captured::containing("chatty (fmi2SetupExperiment)").is_empty());
    let errors = common::captured::containing("chatty (fmi2SetReal)");
    assert!(errors.iter().any(|(level, _)| *level == log::Level::Error), "{errors:?}");
    instance.set_debug_logging(false, &[]).unwrap();
}

#[test]
fn instances_and_handles_move_to_other_threads() {
    let fmu = open();
    let handles: Vec<_> = (0..2)
        .map(|k| {
            let fmu = fmu.clone();
            std::thread::spawn(move || {
                let mut instance = initialized(&fmu, &format!("thread-{k}"), 100.0 + 50.0 * k as f64);
                for n in 0..200 {
                    instance.do_step(n as f64 * 1e-3, 1e-3).unwrap();
                }
                instance.get_real_by_name("y_d").unwrap()
            })
        })
        .collect();
    let results: Vec<f64> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    assert_ne!(results[0], results[1]);
}
