//! The C boundary under bad input: every exported function called at least once in a wrong
//! state or with a bad argument, through the packaged binary loaded with `dlopen`. Each call
//! must return the documented status and log a message saying what was wrong, and the process
//! must survive all of it.

use std::collections::BTreeSet;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::ptr::{null, null_mut};

use fmu_tests::host::{Api, Component, EventInfo, Log};
use tractor_engine::interface::{vr, INFO};

const OK: c_int = 0;
const DISCARD: c_int = 2;
const ERROR: c_int = 3;
const MODEL_EXCHANGE: c_int = 0;
const CO_SIMULATION: c_int = 1;

struct Host {
    api: Api,
    log: Box<Log>,
    covered: BTreeSet<&'static str>,
    name: CString,
    guid: CString,
}

/// Calls `$host.api.$f(args)` and records `$f` as covered.
macro_rules! call {
    ($host:expr, $f:ident($($arg:expr),*)) => {{
        $host.covered.insert(stringify!($f));
        // SAFETY: what these tests exercise: the FMU's functions with the standard's
        // signatures, resolved from a library `Host` keeps loaded. Every pointer a test passes
        // is NULL, a live local of the length it states, or a component the test means to be
        // bad (NULL, foreign, freed) — which the FMU must recognise without reading it.
        #[allow(unused_unsafe)]
        unsafe { ($host.api.$f)($($arg),*) }
    }};
}

impl Host {
    fn new() -> Host {
        let binary = fmu_tests::unpacked_tractor_fmu().join("binaries/linux64/TractorEngine.so");
        Host {
            api: Api::load(&binary).unwrap(),
            log: Log::new(),
            covered: BTreeSet::new(),
            name: CString::new("bad-input").unwrap(),
            guid: CString::new(INFO.guid).unwrap(),
        }
    }

    fn instantiate(&mut self) -> Component {
        self.instantiate_as(CO_SIMULATION)
    }

    fn instantiate_as(&mut self, fmu_type: c_int) -> Component {
        let callbacks = self.log.callbacks();
        let c = call!(self, fmi2Instantiate(self.name.as_ptr(), fmu_type, self.guid.as_ptr(), null(), &callbacks, 0, 0));
        assert!(!c.is_null());
        c
    }

    /// An instance in state StepComplete at t = 0.
    fn initialized(&mut self) -> Component {
        let c = self.instantiate();
        assert_eq!(call!(self, fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 10.0)), OK);
        assert_eq!(call!(self, fmi2EnterInitializationMode(c)), OK);
        assert_eq!(call!(self, fmi2ExitInitializationMode(c)), OK);
        self.log.take();
        c
    }

    /// Checks a status and that exactly one message was logged, with that status, under the
    /// category of the status, containing every fragment.
    #[track_caller]
    fn expect(&mut self, status: c_int, expected: c_int, fragments: &[&str]) {
        assert_eq!(status, expected, "status; log: {:?}", self.log.take());
        let entries = self.log.take();
        assert_eq!(entries.len(), 1, "one message expected, got {entries:?}");
        let entry = &entries[0];
        assert_eq!(entry.status, expected, "{entry:?}");
        let category = match expected {
            DISCARD => "logStatusDiscard",
            ERROR => "logStatusError",
            _ => "logStatusFatal",
        };
        assert_eq!(entry.category, category, "{entry:?}");
        assert_eq!(entry.instance, "bad-input");
        for fragment in fragments {
            assert!(entry.message.contains(fragment), "message {:?} lacks {fragment:?}", entry.message);
        }
    }

    fn real(&mut self, c: Component, v: u32) -> f64 {
        let mut value = 0.0;
        assert_eq!(call!(self, fmi2GetReal(c, &v, 1, &mut value)), OK);
        value
    }
}

#[test]
fn every_exported_function_rejects_bad_input_and_the_process_survives() {
    let mut h = Host::new();

    // fmi2GetTypesPlatform, fmi2GetVersion: no arguments to get wrong; their answers.
    // SAFETY: both functions return a static NUL-terminated string (asserted non-NULL by use).
    let platform = unsafe { CStr::from_ptr(call!(h, fmi2GetTypesPlatform())) };
    assert_eq!(platform.to_str().unwrap(), "default");
    // SAFETY: as above.
    let version = unsafe { CStr::from_ptr(call!(h, fmi2GetVersion())) };
    assert_eq!(version.to_str().unwrap(), "2.0");

    // fmi2Instantiate: no callbacks, wrong GUID, an unknown fmuType, no name.
    let callbacks = h.log.callbacks();
    let c = call!(h, fmi2Instantiate(h.name.as_ptr(), CO_SIMULATION, h.guid.as_ptr(), null(), null(), 0, 0));
    assert!(c.is_null());
    let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let c = call!(h, fmi2Instantiate(h.name.as_ptr(), CO_SIMULATION, wrong.as_ptr(), null(), &callbacks, 0, 0));
    assert!(c.is_null());
    h.expect(ERROR, ERROR, &["fmi2Instantiate", "fmuGUID", "does not match"]);
    let c = call!(h, fmi2Instantiate(h.name.as_ptr(), 2, h.guid.as_ptr(), null(), &callbacks, 0, 0));
    assert!(c.is_null());
    h.expect(ERROR, ERROR, &["fmi2Instantiate", "fmuType 2 is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"]);
    let c = call!(h, fmi2Instantiate(null(), CO_SIMULATION, h.guid.as_ptr(), null(), &callbacks, 0, 0));
    assert!(c.is_null());
    let entries = h.log.take();
    assert!(entries.len() == 1 && entries[0].message.contains("instanceName"), "{entries:?}");
    let c = call!(h, fmi2Instantiate(h.name.as_ptr(), CO_SIMULATION, null(), null(), &callbacks, 0, 0));
    assert!(c.is_null());
    h.expect(ERROR, ERROR, &["fmuGUID is NULL"]);

    // Calls on NULL, dangling and foreign component pointers.
    let mut not_an_instance = [0u8; 64];
    let foreign = not_an_instance.as_mut_ptr() as *mut c_void;
    for bogus in [null_mut(), foreign] {
        assert_eq!(call!(h, fmi2DoStep(bogus, 0.0, 1e-3, 1)), ERROR);
        assert_eq!(call!(h, fmi2Reset(bogus)), ERROR);
        call!(h, fmi2FreeInstance(bogus));
    }
    let freed = h.instantiate();
    call!(h, fmi2FreeInstance(freed));
    call!(h, fmi2FreeInstance(freed)); // a second free of the same pointer is ignored
    assert_eq!(call!(h, fmi2EnterInitializationMode(freed)), ERROR);
    assert!(h.log.take().is_empty(), "nothing may be logged through a freed instance");

    // ----- Instantiated -----
    let c = h.instantiate();
    let unknown = CString::new("logEverything").unwrap();
    let categories = [unknown.as_ptr()];
    let s = call!(h, fmi2SetDebugLogging(c, 1, 1, categories.as_ptr()));
    h.expect(s, ERROR, &["fmi2SetDebugLogging", "unknown log category \"logEverything\""]);
    let s = call!(h, fmi2SetDebugLogging(c, 1, 2, null()));
    h.expect(s, ERROR, &["categories is NULL"]);
    let s = call!(h, fmi2SetupExperiment(c, 1, f64::NAN, 0.0, 0, 0.0));
    h.expect(s, ERROR, &["fmi2SetupExperiment", "tolerance NaN"]);
    let s = call!(h, fmi2SetupExperiment(c, 0, 0.0, 5.0, 1, 1.0));
    h.expect(s, ERROR, &["stopTime 1", "startTime 5"]);
    let s = call!(h, fmi2ExitInitializationMode(c));
    h.expect(s, ERROR, &["fmi2ExitInitializationMode", "not allowed in state Instantiated"]);
    let s = call!(h, fmi2Terminate(c));
    h.expect(s, ERROR, &["fmi2Terminate", "not allowed in state Instantiated"]);
    let mut value = 0.0;
    let s = call!(h, fmi2GetReal(c, &vr::Y_D, 1, &mut value));
    h.expect(s, ERROR, &["fmi2GetReal", "not allowed in state Instantiated"]);
    let mut derivative = 0.0;
    let s = call!(h, fmi2GetDirectionalDerivative(c, &vr::Y_D, 1, &vr::OMEGA, 1, &1.0, &mut derivative));
    h.expect(s, ERROR, &["fmi2GetDirectionalDerivative", "not allowed in state Instantiated"]);
    let s = call!(h, fmi2DoStep(c, 0.0, 1e-3, 1));
    h.expect(s, ERROR, &["fmi2DoStep", "not allowed in state Instantiated"]);
    let s = call!(h, fmi2SetReal(c, &vr::Y_D, 1, &1.0));
    h.expect(s, ERROR, &["\"y_d\"", "cannot be set"]);
    let s = call!(h, fmi2SetReal(c, &vr::C_D, 1, &f64::INFINITY));
    h.expect(s, ERROR, &["\"c_d\"", "not a finite number"]);
    let s = call!(h, fmi2SetReal(c, &vr::OMEGA, 1, &-5.0));
    h.expect(s, ERROR, &["\"omega\"", "outside its range"]);
    let s = call!(h, fmi2SetInteger(c, &vr::K, 1, &0));
    h.expect(s, ERROR, &["\"k\"", "outside its range [1, 12]"]);
    let s = call!(h, fmi2SetBoolean(c, &1, 1, &1));
    h.expect(s, ERROR, &["no Boolean variable has value reference 1"]);
    let text = CString::new("x").unwrap();
    let s = call!(h, fmi2SetString(c, &0, 1, &text.as_ptr()));
    h.expect(s, ERROR, &["no String variable has value reference 0"]);
    let s = call!(h, fmi2SetRealInputDerivatives(c, &vr::Y_D, 1, &1, &1.0));
    h.expect(s, ERROR, &["fmi2SetRealInputDerivatives", "\"y_d\"", "not a continuous input"]);
    let s = call!(h, fmi2SetRealInputDerivatives(c, &vr::OMEGA, 1, null(), &1.0));
    h.expect(s, ERROR, &["fmi2SetRealInputDerivatives", "order is NULL"]);
    // FMU state: NULL pointers and handles, a pointer that is no state, bad bytes.
    let s = call!(h, fmi2GetFMUstate(c, null_mut()));
    h.expect(s, ERROR, &["fmi2GetFMUstate", "pointer to the state handle) is NULL"]);
    let mut state: *mut c_void = foreign;
    let s = call!(h, fmi2GetFMUstate(c, &mut state));
    h.expect(s, ERROR, &["fmi2GetFMUstate", "neither NULL nor a live FMU state"]);
    let s = call!(h, fmi2SetFMUstate(c, null_mut()));
    h.expect(s, ERROR, &["fmi2SetFMUstate", "FMUstate is NULL"]);
    let s = call!(h, fmi2SetFMUstate(c, foreign));
    h.expect(s, ERROR, &["fmi2SetFMUstate", "not a live FMU state"]);
    let s = call!(h, fmi2FreeFMUstate(c, null_mut()));
    h.expect(s, ERROR, &["fmi2FreeFMUstate", "pointer to the state handle) is NULL"]);
    let s = call!(h, fmi2FreeFMUstate(c, &mut state));
    h.expect(s, ERROR, &["fmi2FreeFMUstate", "not a live FMU state"]);
    assert_eq!(state, foreign, "a refused free leaves the handle");
    let mut size = 0usize;
    let s = call!(h, fmi2SerializedFMUstateSize(c, null_mut(), &mut size));
    h.expect(s, ERROR, &["fmi2SerializedFMUstateSize", "FMUstate is NULL"]);
    let mut bytes = [0 as c_char; 16];
    let s = call!(h, fmi2SerializeFMUstate(c, foreign, bytes.as_mut_ptr(), bytes.len()));
    h.expect(s, ERROR, &["fmi2SerializeFMUstate", "not a live FMU state"]);
    let mut state: *mut c_void = null_mut();
    let s = call!(h, fmi2DeSerializeFMUstate(c, bytes.as_ptr(), bytes.len(), &mut state));
    h.expect(s, ERROR, &["fmi2DeSerializeFMUstate", "magic bytes"]);
    let s = call!(h, fmi2DeSerializeFMUstate(c, null(), 16, &mut state));
    h.expect(s, ERROR, &["fmi2DeSerializeFMUstate", "serializedState is NULL"]);
    let s = call!(h, fmi2DeSerializeFMUstate(c, bytes.as_ptr(), bytes.len(), null_mut()));
    h.expect(s, ERROR, &["fmi2DeSerializeFMUstate", "pointer to the state handle) is NULL"]);
    assert!(state.is_null());
    // A good state in Instantiated, with NULL outputs for its size and bytes.
    let s = call!(h, fmi2GetFMUstate(c, &mut state));
    assert_eq!(s, OK);
    let s = call!(h, fmi2SerializedFMUstateSize(c, state, null_mut()));
    h.expect(s, ERROR, &["fmi2SerializedFMUstateSize", "size is NULL"]);
    let s = call!(h, fmi2SerializeFMUstate(c, state, null_mut(), 100));
    h.expect(s, ERROR, &["fmi2SerializeFMUstate", "serializedState is NULL"]);
    assert_eq!(call!(h, fmi2FreeFMUstate(c, &mut state)), OK);
    assert!(state.is_null());

    // The rejected calls changed nothing: the parameter still has its start value and the
    // lifecycle goes on.
    assert_eq!(call!(h, fmi2SetupExperiment(c, 1, 1e-9, 0.0, 1, 1.0)), OK);
    assert_eq!(call!(h, fmi2EnterInitializationMode(c)), OK);
    let s = call!(h, fmi2EnterInitializationMode(c));
    h.expect(s, ERROR, &["fmi2EnterInitializationMode", "not allowed in state InitializationMode"]);
    assert_eq!(h.real(c, vr::C_D), 300e3);
    // A parameter that makes the model impossible: exit refuses, with the reason.
    assert_eq!(call!(h, fmi2SetReal(c, &vr::J0, 1, &10.0)), OK);
    let s = call!(h, fmi2ExitInitializationMode(c));
    h.expect(s, ERROR, &["fmi2ExitInitializationMode", "J0 = 10 kg.m2 is too small"]);
    assert_eq!(call!(h, fmi2SetReal(c, &vr::J0, 1, &3500.0)), OK);
    assert_eq!(call!(h, fmi2ExitInitializationMode(c)), OK);

    // ----- StepComplete -----
    let s = call!(h, fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0));
    h.expect(s, ERROR, &["fmi2SetupExperiment", "not allowed in state StepComplete"]);
    let s = call!(h, fmi2SetReal(c, &vr::M_D, 1, &400.0));
    h.expect(s, ERROR, &["\"m_d\"", "cannot be set in state StepComplete"]);
    let bad = [vr::OMEGA, 999];
    let mut values = [0.0; 2];
    let s = call!(h, fmi2GetReal(c, bad.as_ptr(), 2, values.as_mut_ptr()));
    h.expect(s, ERROR, &["fmi2GetReal", "no Real variable has value reference 999"]);
    let s = call!(h, fmi2GetReal(c, bad.as_ptr(), 2, null_mut()));
    h.expect(s, ERROR, &["value is NULL"]);
    let s = call!(h, fmi2SetReal(c, null(), 1, &1.0));
    h.expect(s, ERROR, &["vr is NULL"]);
    let nan_and_good = [f64::NAN, 250e3];
    let pair = [vr::OMEGA, vr::C_D];
    let s = call!(h, fmi2SetReal(c, pair.as_ptr(), 2, nan_and_good.as_ptr()));
    h.expect(s, ERROR, &["\"omega\"", "NaN"]);
    assert_eq!(h.real(c, vr::C_D), 300e3, "a rejected SetReal must set none of its values");
    let mut integer: c_int = 0;
    let s = call!(h, fmi2GetInteger(c, &7, 1, &mut integer));
    h.expect(s, ERROR, &["no Integer variable has value reference 7"]);
    let mut flag: c_int = 0;
    let s = call!(h, fmi2GetBoolean(c, &1, 1, &mut flag));
    h.expect(s, ERROR, &["no Boolean variable has value reference 1"]);
    let mut string: *const c_char = null();
    let s = call!(h, fmi2GetString(c, &0, 1, &mut string));
    h.expect(s, ERROR, &["no String variable has value reference 0"]);
    let mut derivative = -7.0;
    let s = call!(h, fmi2GetDirectionalDerivative(c, null(), 1, &vr::OMEGA, 1, &1.0, &mut derivative));
    h.expect(s, ERROR, &["fmi2GetDirectionalDerivative", "vUnknown_ref is NULL"]);
    let s = call!(h, fmi2GetDirectionalDerivative(c, &vr::F_U, 1, &vr::OMEGA, 1, null(), &mut derivative));
    h.expect(s, ERROR, &["fmi2GetDirectionalDerivative", "dvKnown is NULL"]);
    let s = call!(h, fmi2GetDirectionalDerivative(c, &vr::F_U, 1, &vr::OMEGA, 1, &1.0, null_mut()));
    h.expect(s, ERROR, &["fmi2GetDirectionalDerivative", "dvUnknown is NULL"]);
    let s = call!(h, fmi2GetDirectionalDerivative(c, &999, 1, &vr::OMEGA, 1, &1.0, &mut derivative));
    h.expect(s, ERROR, &["fmi2GetDirectionalDerivative", "no Real variable has value reference 999"]);
    let s = call!(h, fmi2GetDirectionalDerivative(c, &vr::F_U, 1, &999, 1, &1.0, &mut derivative));
    h.expect(s, ERROR, &["fmi2GetDirectionalDerivative", "known: no Real variable has value reference 999"]);
    let s = call!(h, fmi2GetDirectionalDerivative(c, &vr::F_U, 1, &vr::Y1, 1, &1.0, &mut derivative));
    h.expect(s, ERROR, &["fmi2GetDirectionalDerivative", "\"y1\"", "is an output"]);
    let s = call!(h, fmi2GetDirectionalDerivative(c, &vr::F_U, 1, &vr::M_D, 1, &1.0, &mut derivative));
    h.expect(s, ERROR, &["fmi2GetDirectionalDerivative", "\"m_d\"", "parameter"]);
    let s = call!(h, fmi2GetDirectionalDerivative(c, &vr::OMEGA, 1, &vr::C_D, 1, &1.0, &mut derivative));
    h.expect(s, ERROR, &["fmi2GetDirectionalDerivative", "\"omega\"", "is an input"]);
    let s = call!(h, fmi2GetDirectionalDerivative(c, &vr::F_U, 1, &vr::OMEGA, 1, &f64::NAN, &mut derivative));
    h.expect(s, ERROR, &["fmi2GetDirectionalDerivative", "seed NaN", "\"omega\""]);
    assert_eq!(derivative, -7.0, "a rejected fmi2GetDirectionalDerivative must write nothing");
    // The derivative of a state's output with respect to that state is 1.
    assert_eq!(call!(h, fmi2GetDirectionalDerivative(c, &vr::Y_D, 1, &vr::Y_D, 1, &1.0, &mut derivative)), OK);
    assert_eq!(derivative, 1.0);
    derivative = 7.0;
    let s = call!(h, fmi2GetRealOutputDerivatives(c, &vr::OMEGA, 1, &1, &mut derivative));
    h.expect(s, ERROR, &["fmi2GetRealOutputDerivatives", "\"omega\"", "not an output"]);
    let s = call!(h, fmi2GetRealOutputDerivatives(c, &vr::Y_D, 1, &0, &mut derivative));
    h.expect(s, ERROR, &["fmi2GetRealOutputDerivatives", "order 0 is not allowed"]);
    let s = call!(h, fmi2GetRealOutputDerivatives(c, &vr::Y_D, 1, &2, &mut derivative));
    h.expect(s, ERROR, &["fmi2GetRealOutputDerivatives", "order 2 is not supported"]);
    let s = call!(h, fmi2GetRealOutputDerivatives(c, &999, 1, &1, &mut derivative));
    h.expect(s, ERROR, &["fmi2GetRealOutputDerivatives", "no Real variable has value reference 999"]);
    let s = call!(h, fmi2GetRealOutputDerivatives(c, &vr::Y_D, 1, &1, null_mut()));
    h.expect(s, ERROR, &["fmi2GetRealOutputDerivatives", "value is NULL"]);
    assert_eq!(derivative, 7.0, "a rejected call writes nothing");
    let s = call!(h, fmi2SetRealInputDerivatives(c, &vr::M_RES, 1, &1, &f64::NAN));
    h.expect(s, ERROR, &["fmi2SetRealInputDerivatives", "\"M_res\"", "not a finite number"]);
    let s = call!(h, fmi2SetRealInputDerivatives(c, &vr::M_RES, 1, &2, &1.0));
    h.expect(s, ERROR, &["fmi2SetRealInputDerivatives", "order 2 is not supported"]);
    let s = call!(h, fmi2SetRealInputDerivatives(c, &vr::M_RES, 1, &0, &1.0));
    h.expect(s, ERROR, &["fmi2SetRealInputDerivatives", "order 0 is not allowed"]);
    let s = call!(h, fmi2SetRealInputDerivatives(c, &999, 1, &1, &1.0));
    h.expect(s, ERROR, &["fmi2SetRealInputDerivatives", "no Real variable has value reference 999"]);
    let s = call!(h, fmi2SetRealInputDerivatives(c, null(), 1, &1, &1.0));
    h.expect(s, ERROR, &["fmi2SetRealInputDerivatives", "vr is NULL"]);
    let s = call!(h, fmi2SetRealInputDerivatives(c, &vr::C_D, 1, &1, &-1e9));
    assert_eq!(s, OK, "a derivative is checked against the range when the step uses it");
    let s = call!(h, fmi2DoStep(c, 0.0, 1e-3, 1));
    h.expect(s, ERROR, &["fmi2DoStep", "\"c_d\"", "outside its range"]);
    assert_eq!(call!(h, fmi2SetRealInputDerivatives(c, &vr::C_D, 1, &1, &0.0)), OK);
    let s = call!(h, fmi2CancelStep(c));
    h.expect(s, ERROR, &["fmi2CancelStep", "not allowed in state StepComplete"]);
    let s = call!(h, fmi2DoStep(c, 0.5, 1e-3, 1));
    h.expect(s, ERROR, &["currentCommunicationPoint 0.5 is not the FMU's time 0"]);
    let s = call!(h, fmi2DoStep(c, 0.0, 0.0, 1));
    h.expect(s, ERROR, &["communicationStepSize 0 must be positive"]);
    let s = call!(h, fmi2DoStep(c, 0.0, -1e-3, 1));
    h.expect(s, ERROR, &["communicationStepSize -0.001 must be positive"]);
    let s = call!(h, fmi2DoStep(c, f64::NAN, 1e-3, 1));
    h.expect(s, ERROR, &["must be finite numbers"]);
    let s = call!(h, fmi2DoStep(c, 0.0, 2.0, 1));
    h.expect(s, ERROR, &["goes past the stopTime 1"]);
    let mut status: c_int = 0;
    let s = call!(h, fmi2GetStatus(c, 0, &mut status));
    h.expect(s, DISCARD, &["fmi2DoStepStatus is not available"]);
    let s = call!(h, fmi2GetIntegerStatus(c, 2, &mut integer));
    h.expect(s, DISCARD, &["fmi2LastSuccessfulTime as an Integer is not available"]);
    let s = call!(h, fmi2GetStringStatus(c, 1, &mut string));
    h.expect(s, DISCARD, &["fmi2PendingStatus as a String is not available"]);
    let s = call!(h, fmi2GetRealStatus(c, 2, null_mut()));
    h.expect(s, ERROR, &["value is NULL"]);
    let s = call!(h, fmi2GetBooleanStatus(c, 2, &mut flag));
    h.expect(s, DISCARD, &["fmi2LastSuccessfulTime as a Boolean is not available"]);

    // After all that the instance steps normally and reports its state.
    assert_eq!(call!(h, fmi2DoStep(c, 0.0, 0.5, 1)), OK);
    let mut t = 0.0;
    assert_eq!(call!(h, fmi2GetRealStatus(c, 2, &mut t)), OK);
    assert_eq!(t, 0.5);
    assert_eq!(call!(h, fmi2GetBooleanStatus(c, 3, &mut flag)), OK);
    assert_eq!(flag, 0);
    assert!(h.real(c, vr::Y_D).abs() > 0.0);
    // The first derivative of an output that is a state is that state's derivative, here
    // itself an output: dy_d/dt = y_d_dot.
    let mut rates = [0.0; 2];
    let pair = [vr::Y_D, vr::PHI];
    assert_eq!(call!(h, fmi2GetRealOutputDerivatives(c, pair.as_ptr(), 2, [1, 1].as_ptr(), rates.as_mut_ptr())), OK);
    let (y_d_dot, phi_dot) = (h.real(c, vr::Y_D_DOT), h.real(c, vr::PHI_DOT));
    assert!((rates[0] - y_d_dot).abs() <= 1e-6 * y_d_dot.abs(), "{} vs {y_d_dot}", rates[0]);
    assert!((rates[1] - phi_dot).abs() <= 1e-6 * phi_dot.abs(), "{} vs {phi_dot}", rates[1]);
    assert!(h.log.take().is_empty());

    // ----- Terminated -----
    assert_eq!(call!(h, fmi2Terminate(c)), OK);
    let s = call!(h, fmi2DoStep(c, 0.5, 1e-3, 1));
    h.expect(s, ERROR, &["fmi2DoStep", "not allowed in state Terminated"]);
    let s = call!(h, fmi2SetReal(c, &vr::OMEGA, 1, &100.0));
    h.expect(s, ERROR, &["not allowed in state Terminated"]);
    // Reset brings back the start values and the whole lifecycle.
    assert_eq!(call!(h, fmi2Reset(c)), OK);
    assert_eq!(call!(h, fmi2EnterInitializationMode(c)), OK);
    assert_eq!(call!(h, fmi2ExitInitializationMode(c)), OK);
    assert_eq!(call!(h, fmi2DoStep(c, 0.0, 1.0, 1)), OK);
    call!(h, fmi2FreeInstance(c));

    // Debug logging on: calls and solver work are reported under their categories.
    let c = h.initialized();
    assert_eq!(call!(h, fmi2SetDebugLogging(c, 1, 0, null())), OK);
    assert_eq!(call!(h, fmi2DoStep(c, 0.0, 0.1, 1)), OK);
    let entries = h.log.take();
    assert!(entries.iter().any(|e| e.category == "logSolver" && e.message.contains("exact discretization")), "{entries:?}");
    call!(h, fmi2FreeInstance(c));

    model_exchange_rejects_bad_input(&mut h);

    let missing: Vec<&str> = fmu_runtime::exported_functions().filter(|f| !h.covered.contains(f)).collect();
    assert!(missing.is_empty(), "functions never called: {missing:?}");
}

/// The Model Exchange functions under bad input: wrong states, NULL pointers, wrong sizes, NaN;
/// each rejected call logs one message and changes nothing. And the interface functions of one
/// type on an instance of the other.
fn model_exchange_rejects_bad_input(h: &mut Host) {
    let nx = INFO.states.len();
    let c = h.instantiate_as(MODEL_EXCHANGE);
    let mut buffer = vec![0.0; nx + 1];
    let b = buffer.as_mut_ptr();

    // ----- Instantiated -----
    let s = call!(h, fmi2GetDerivatives(c, b, nx));
    h.expect(s, ERROR, &["fmi2GetDerivatives", "not allowed in state Instantiated"]);
    let s = call!(h, fmi2SetTime(c, 0.0));
    h.expect(s, ERROR, &["fmi2SetTime", "not allowed in state Instantiated"]);
    let s = call!(h, fmi2GetNominalsOfContinuousStates(c, null_mut(), nx));
    h.expect(s, ERROR, &["fmi2GetNominalsOfContinuousStates", "x_nominal is NULL"]);
    let s = call!(h, fmi2GetNominalsOfContinuousStates(c, b, nx + 1));
    h.expect(s, ERROR, &[&format!("nx = {}, but the model has {nx} continuous states", nx + 1)]);
    assert_eq!(call!(h, fmi2GetNominalsOfContinuousStates(c, b, nx)), OK);
    assert!(buffer[..nx].iter().all(|&n| n > 0.0), "{buffer:?}");
    let s = call!(h, fmi2DoStep(c, 0.0, 1e-3, 1));
    h.expect(s, ERROR, &["fmi2DoStep", "a Co-Simulation function", "instantiated for Model Exchange"]);

    // ----- InitializationMode -----
    assert_eq!(call!(h, fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)), OK);
    assert_eq!(call!(h, fmi2EnterInitializationMode(c)), OK);
    let s = call!(h, fmi2GetContinuousStates(c, null_mut(), nx));
    h.expect(s, ERROR, &["fmi2GetContinuousStates", "x is NULL"]);
    let mut z = [0.0];
    let s = call!(h, fmi2GetEventIndicators(c, z.as_mut_ptr(), 1));
    h.expect(s, ERROR, &["fmi2GetEventIndicators", "ni = 1, but the model has 0 event indicators"]);
    assert_eq!(call!(h, fmi2GetEventIndicators(c, null_mut(), 0)), OK);
    let s = call!(h, fmi2EnterEventMode(c));
    h.expect(s, ERROR, &["fmi2EnterEventMode", "not allowed in state InitializationMode"]);
    assert_eq!(call!(h, fmi2ExitInitializationMode(c)), OK);

    // ----- EventMode -----
    let s = call!(h, fmi2SetContinuousStates(c, b, nx));
    h.expect(s, ERROR, &["fmi2SetContinuousStates", "not allowed in state EventMode"]);
    let (mut enter, mut terminate) = (7, 7);
    let s = call!(h, fmi2CompletedIntegratorStep(c, 1, &mut enter, &mut terminate));
    h.expect(s, ERROR, &["fmi2CompletedIntegratorStep", "not allowed in state EventMode"]);
    let s = call!(h, fmi2NewDiscreteStates(c, null_mut()));
    h.expect(s, ERROR, &["fmi2NewDiscreteStates", "fmi2EventInfo is NULL"]);
    let mut info = EventInfo { new_discrete_states_needed: 7, next_event_time_defined: 7, ..Default::default() };
    assert_eq!(call!(h, fmi2NewDiscreteStates(c, &mut info)), OK);
    assert_eq!(info, EventInfo::default(), "no events: nothing needed, no time event");
    let s = call!(h, fmi2SetReal(c, &vr::M_D, 1, &400.0));
    h.expect(s, ERROR, &["\"m_d\"", "cannot be set in state EventMode"]);
    assert_eq!(call!(h, fmi2EnterContinuousTimeMode(c)), OK);

    // ----- ContinuousTimeMode -----
    let s = call!(h, fmi2EnterContinuousTimeMode(c));
    h.expect(s, ERROR, &["fmi2EnterContinuousTimeMode", "not allowed in state ContinuousTimeMode"]);
    let s = call!(h, fmi2NewDiscreteStates(c, &mut info));
    h.expect(s, ERROR, &["fmi2NewDiscreteStates", "not allowed in state ContinuousTimeMode"]);
    let mut x0 = vec![0.0; nx];
    assert_eq!(call!(h, fmi2GetContinuousStates(c, x0.as_mut_ptr(), nx)), OK);
    let mut dx0 = vec![0.0; nx];
    assert_eq!(call!(h, fmi2GetDerivatives(c, dx0.as_mut_ptr(), nx)), OK);
    let s = call!(h, fmi2SetTime(c, f64::NAN));
    h.expect(s, ERROR, &["fmi2SetTime", "time NaN is not a finite number"]);
    let mut bad = x0.clone();
    bad[2] = f64::NAN;
    let s = call!(h, fmi2SetContinuousStates(c, bad.as_ptr(), nx));
    h.expect(s, ERROR, &["fmi2SetContinuousStates", "x[2] = NaN", "\"y_d\""]);
    let s = call!(h, fmi2SetContinuousStates(c, x0.as_ptr(), nx - 1));
    h.expect(s, ERROR, &["fmi2SetContinuousStates", &format!("nx = {}", nx - 1)]);
    let s = call!(h, fmi2SetContinuousStates(c, null(), nx));
    h.expect(s, ERROR, &["fmi2SetContinuousStates", "x is NULL"]);
    buffer.fill(7.0);
    let s = call!(h, fmi2GetDerivatives(c, buffer.as_mut_ptr(), nx + 1));
    h.expect(s, ERROR, &["fmi2GetDerivatives", &format!("nx = {}", nx + 1)]);
    assert!(buffer.iter().all(|&v| v == 7.0), "a rejected call writes nothing");
    let s = call!(h, fmi2GetDerivatives(c, null_mut(), nx));
    h.expect(s, ERROR, &["fmi2GetDerivatives", "derivatives is NULL"]);
    let s = call!(h, fmi2CompletedIntegratorStep(c, 1, null_mut(), &mut terminate));
    h.expect(s, ERROR, &["fmi2CompletedIntegratorStep", "enterEventMode is NULL"]);
    let s = call!(h, fmi2CompletedIntegratorStep(c, 1, &mut enter, null_mut()));
    h.expect(s, ERROR, &["fmi2CompletedIntegratorStep", "terminateSimulation is NULL"]);
    let s = call!(h, fmi2SetReal(c, &vr::M_D, 1, &400.0));
    h.expect(s, ERROR, &["\"m_d\"", "cannot be set in state ContinuousTimeMode"]);
    let s = call!(h, fmi2GetRealStatus(c, 2, &mut 0.0));
    h.expect(s, ERROR, &["fmi2GetRealStatus", "a Co-Simulation function"]);
    // Nothing changed: the same state and the same derivatives.
    let mut x = vec![0.0; nx];
    assert_eq!(call!(h, fmi2GetContinuousStates(c, x.as_mut_ptr(), nx)), OK);
    assert_eq!(x, x0);
    let mut dx = vec![0.0; nx];
    assert_eq!(call!(h, fmi2GetDerivatives(c, dx.as_mut_ptr(), nx)), OK);
    assert_eq!(dx, dx0);
    assert_eq!(call!(h, fmi2CompletedIntegratorStep(c, 1, &mut enter, &mut terminate)), OK);
    assert_eq!((enter, terminate), (0, 0));
    // A state the host sets is what fmi2GetReal reports on.
    let mut moved = x0.clone();
    moved[2] += 1e-3;
    assert_eq!(call!(h, fmi2SetTime(c, 0.01)), OK);
    assert_eq!(call!(h, fmi2SetContinuousStates(c, moved.as_ptr(), nx)), OK);
    assert_eq!(h.real(c, vr::Y_D), moved[2]);
    // A state so large the derivatives overflow: fmi2Discard naming the derivative.
    let mut huge = x0.clone();
    huge[2] = 1e308;
    assert_eq!(call!(h, fmi2SetContinuousStates(c, huge.as_ptr(), nx)), OK);
    buffer.fill(7.0);
    let s = call!(h, fmi2GetDerivatives(c, buffer.as_mut_ptr(), nx));
    h.expect(s, DISCARD, &["fmi2GetDerivatives", "the derivative \"der("]);
    assert!(buffer.iter().all(|&v| v == 7.0), "a discarded call writes nothing");
    assert_eq!(call!(h, fmi2EnterEventMode(c)), OK);

    // ----- Terminated -----
    assert_eq!(call!(h, fmi2Terminate(c)), OK);
    let s = call!(h, fmi2SetTime(c, 1.0));
    h.expect(s, ERROR, &["fmi2SetTime", "not allowed in state Terminated"]);
    assert_eq!(call!(h, fmi2Reset(c)), OK);
    let s = call!(h, fmi2GetContinuousStates(c, x.as_mut_ptr(), nx));
    h.expect(s, ERROR, &["fmi2GetContinuousStates", "not allowed in state Instantiated"]);
    call!(h, fmi2FreeInstance(c));

    // A Model Exchange function on a Co-Simulation instance.
    let c = h.initialized();
    let s = call!(h, fmi2SetTime(c, 1.0));
    h.expect(s, ERROR, &["fmi2SetTime", "a Model Exchange function", "instantiated for Co-Simulation"]);
    call!(h, fmi2FreeInstance(c));
    assert!(h.log.take().is_empty());
}

#[test]
fn instances_in_one_process_are_independent() {
    let mut h = Host::new();
    let run = |h: &mut Host, c: Component, c_d: f64| -> f64 {
        assert_eq!(call!(h, fmi2SetReal(c, &vr::C_D, 1, &c_d)), OK);
        for i in 0..200 {
            assert_eq!(call!(h, fmi2DoStep(c, i as f64 * 0.005, 0.005, 1)), OK);
        }
        h.real(c, vr::Y_D)
    };
    let alone = {
        let c = h.initialized();
        let y = run(&mut h, c, 250e3);
        call!(h, fmi2FreeInstance(c));
        y
    };
    let (a, b) = (h.initialized(), h.initialized());
    // Interleaved steps of two instances with different supports.
    assert_eq!(call!(h, fmi2SetReal(a, &vr::C_D, 1, &250e3)), OK);
    assert_eq!(call!(h, fmi2SetReal(b, &vr::C_D, 1, &350e3)), OK);
    for i in 0..200 {
        let t = i as f64 * 0.005;
        assert_eq!(call!(h, fmi2DoStep(a, t, 0.005, 1)), OK);
        assert_eq!(call!(h, fmi2DoStep(b, t, 0.005, 1)), OK);
    }
    let (ya, yb) = (h.real(a, vr::Y_D), h.real(b, vr::Y_D));
    assert_eq!(ya, alone, "instance a must not see instance b");
    assert_ne!(ya, yb);
    call!(h, fmi2FreeInstance(a));
    // b lives on after a is freed.
    assert_eq!(call!(h, fmi2DoStep(b, 1.0, 0.005, 1)), OK);
    call!(h, fmi2FreeInstance(b));
}

#[test]
fn the_fmu_binary_links_no_xml_zip_or_importer_code() {
    let binary = fmu_tests::unpacked_tractor_fmu().join("binaries/linux64/TractorEngine.so");
    let foreign = fmu_tests::foreign_crates_in(&binary);
    assert!(foreign.is_empty(), "{} contains code of {foreign:?}", binary.display());
}
