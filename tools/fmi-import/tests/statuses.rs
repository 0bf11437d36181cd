//! Every FMI status through the C test FMU Probe (`c/probe.c`): which become
//! `Ok` and which `Err`, the messages the logger shim formats (arguments,
//! messages longer than its stack buffer), warnings in the `log` crate, the
//! four base types, and what `fmi2Fatal` stops.

mod common;

use fmi_import::{Error, Fmu, Instance, Status};

/// Probe, opened, with an instance initialized and the input `u` set.
fn probe(dir: &tempfile::TempDir, name: &str, u: f64) -> (Fmu, Instance) {
    let fmu = Fmu::open(common::probe_fmu(dir.path(), common::PROBE_GUID, &[])).unwrap();
    let mut instance = fmu.instantiate(name, false).unwrap();
    instance.setup_experiment(Some(1e-6), 0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    instance.set_real_by_name("u", u).unwrap();
    (fmu, instance)
}

/// How many Probe instances its library has not freed.
fn live_instances(fmu: &Fmu) -> i32 {
    // Loading the same path again gives the library already loaded.
    // SAFETY: the probe's library is loaded already, so no initialiser runs again.
    let library = unsafe { libloading::Library::new(fmu.library_path()) }.unwrap();
    // SAFETY: probe.c defines `int probe_live_instances(void)`.
    let count: libloading::Symbol<unsafe extern "C" fn() -> i32> = unsafe { library.get(b"probe_live_instances\0") }.unwrap();
    // SAFETY: no arguments; it reads one static counter of the probe.
    unsafe { count() }
}

#[test]
fn ok_steps_integrate() {
    let dir = tempfile::tempdir().unwrap();
    let (_fmu, mut instance) = probe(&dir, "ok", 2.0);
    for n in 0..10 {
        instance.do_step(n as f64 * 0.1, 0.1).unwrap();
    }
    assert!((instance.get_real_by_name("x").unwrap() - 2.0).abs() < 1e-12);
    assert!((instance.last_successful_time().unwrap() - 1.0).abs() < 1e-12);
}

#[test]
fn a_warning_is_ok_and_its_messages_go_to_log_as_warnings() {
    common::captured::install();
    let dir = tempfile::tempdir().unwrap();
    let (_fmu, mut instance) = probe(&dir, "warned", 250.0);
    instance.do_step(0.0, 0.5).unwrap();
    assert_eq!(instance.get_real_by_name("x").unwrap(), 125.0);
    let records = common::captured::containing("warned (fmi2DoStep)");
    assert_eq!(records.len(), 1, "{records:?}");
    assert_eq!(records[0].0, log::Level::Warn);
    assert!(records[0].1.ends_with("[logStatusWarning] u = 250 is large"), "{records:?}");
}

#[test]
fn an_error_carries_the_formatted_message() {
    let dir = tempfile::tempdir().unwrap();
    let (_fmu, mut instance) = probe(&dir, "negative", -1.5);
    instance.do_step(0.0, 0.1).unwrap_err();
    let error = instance.do_step(0.0, 0.1).unwrap_err();
    assert_eq!(error.status(), Some(Status::Error));
    assert_eq!(
        error.to_string(),
        "fmi2DoStep on instance \"negative\" returned fmi2Error: [logStatusError] u = -1.5 is negative (step at t = 0)"
    );
    assert_eq!(error.messages().len(), 1, "only the failing call's messages");
}

#[test]
fn a_discard_carries_a_message_longer_than_the_shims_buffer() {
    let dir = tempfile::tempdir().unwrap();
    let (_fmu, mut instance) = probe(&dir, "discarded", 7.0);
    let error = instance.do_step(0.0, 0.1).unwrap_err();
    assert_eq!(error.status(), Some(Status::Discard));
    let text = &error.messages()[0].text;
    assert_eq!(text.len(), 5005);
    assert!(text.starts_with("zzzz") && text.ends_with("z|5000"));
    assert_eq!(error.messages()[0].status, Status::Discard);
    // After a discard the instance can still be asked how far it got.
    assert_eq!(instance.last_successful_time().unwrap(), 0.0);
}

#[test]
fn a_status_outside_the_standard_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let (_fmu, mut instance) = probe(&dir, "odd", 13.0);
    let error = instance.do_step(0.0, 0.1).unwrap_err();
    assert_eq!(error.status(), Some(Status::Invalid(42)));
    assert_eq!(error.to_string(), "fmi2DoStep on instance \"odd\" returned status 42 (not an fmi2Status)");
}

#[test]
fn after_fatal_no_call_is_made_on_any_instance() {
    let dir = tempfile::tempdir().unwrap();
    let (fmu, mut doomed) = probe(&dir, "doomed", 666.0);
    let mut other = fmu.instantiate("bystander", false).unwrap();
    assert_eq!(live_instances(&fmu), 2);
    assert_eq!(doomed.do_step(0.0, 0.1).unwrap_err().status(), Some(Status::Fatal));
    let error = other.setup_experiment(None, 0.0, None).unwrap_err();
    assert!(matches!(error, Error::AfterFatal { function: "fmi2SetupExperiment", .. }), "{error:?}");
    assert!(matches!(fmu.instantiate("late", false), Err(Error::AfterFatal { .. })));
    drop(doomed);
    drop(other);
    // FMI 2.0 forbids even fmi2FreeInstance after fmi2Fatal.
    assert_eq!(live_instances(&fmu), 2);
}

#[test]
fn all_four_base_types_round_trip_and_instances_are_freed() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = Fmu::open(common::probe_fmu(dir.path(), common::PROBE_GUID, &[])).unwrap();
    {
        let mut instance = fmu.instantiate("typed", false).unwrap();
        assert_eq!(live_instances(&fmu), 1);
        // Before initialization: parameters and the output with initial="exact".
        instance.set_integer_by_name("n", 42).unwrap();
        instance.set_boolean_by_name("flag", true).unwrap();
        instance.set_string_by_name("label", "tractor ß").unwrap();
        instance.set_real_by_name("x", 0.25).unwrap();
        instance.setup_experiment(None, 0.0, None).unwrap();
        instance.enter_initialization_mode().unwrap();
        instance.exit_initialization_mode().unwrap();
        assert_eq!(instance.get_integer_by_name("n").unwrap(), 42);
        assert!(instance.get_boolean_by_name("flag").unwrap());
        assert_eq!(instance.get_string_by_name("label").unwrap(), "tractor ß");
        assert_eq!(instance.get_real_by_name("x").unwrap(), 0.25);
        // While stepping: the tunable Boolean yes, the fixed Integer and String no.
        instance.set_boolean_by_name("flag", false).unwrap();
        assert!(!instance.get_boolean_by_name("flag").unwrap());
        assert!(matches!(instance.set_integer_by_name("n", 1), Err(Error::NotSettable { .. })));
        assert!(matches!(instance.set_string_by_name("label", "x"), Err(Error::NotSettable { .. })));
        assert!(matches!(instance.set_real_by_name("x", 1.0), Err(Error::NotSettable { .. })));
        assert!(matches!(instance.set_string(&[4], &["a\0b"]), Err(Error::NulInString { .. })));
        let mut flags = [true, true];
        instance.get_boolean(&[3, 3], &mut flags).unwrap();
        assert_eq!(flags, [false, false]);
        assert_eq!(instance.get_string(&[4, 4]).unwrap(), ["tractor ß", "tractor ß"]);
        // An unknown value reference is the FMU's to refuse.
        let error = instance.get_real(&[99], &mut [0.0]).unwrap_err();
        assert_eq!(error.messages()[0].text, "no Real with value reference 99");
    }
    // Dropped while stepping: terminated and freed (Probe frees with the importer's free()).
    assert_eq!(live_instances(&fmu), 0);
}
