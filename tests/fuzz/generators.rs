//! The call generators: one function per FMI 2.0 call, each drawing its arguments from the
//! [`Fuzzer`]. To cover a new function, add its symbol to `symbols.rs`, a generator here and
//! its entry in [`GENERATORS`].
//!
//! Memory safety of the calls: every array passed is allocated with at least as many elements
//! as the count passed with it (wrong counts are tested by passing a longer or shorter array,
//! never by lying about a buffer), and NULL is passed only where FMI 2.0 says a pointer is
//! expected (the FMU must reject it). FMU states passed back are ones the FMU returned for the
//! live instance and has not freed.

use std::ffi::{c_char, c_int, c_void, CString};
use std::ptr::{null, null_mut};

use super::{call, nothing, Call, EventInfo, Fuzzer, Generator, DISCARD, OK};

/// Every generator; [`super::run`] picks among them uniformly.
pub const GENERATORS: &[Generator] = &[
    instantiate, free_instance, setup_experiment, enter_initialization_mode, exit_initialization_mode,
    terminate, reset, get_real, get_integer, get_boolean, get_string, set_real, set_real, set_real,
    set_integer, set_boolean, set_string, do_step, do_step, do_step, do_step, do_step, do_step,
    do_step, do_step, get_real, set_real, cancel_step,
    get_status, get_real_status, get_integer_status, get_boolean_status, get_string_status,
    set_debug_logging, get_fmu_state, set_fmu_state, free_fmu_state, serialize_fmu_state,
    deserialize_fmu_state, get_directional_derivative, set_real_input_derivatives,
    get_real_output_derivatives, enter_event_mode, new_discrete_states, enter_continuous_time_mode,
    completed_integrator_step, set_time, set_continuous_states, get_derivatives,
    get_event_indicators, get_continuous_states, get_nominals_of_continuous_states,
];

/// `p` to an array of `n` elements, or rarely NULL.
fn or_null<T>(fz: &mut Fuzzer, v: &[T]) -> *const T {
    if fz.rng.chance(0.02) { null() } else { v.as_ptr() }
}

fn or_null_mut<T>(fz: &mut Fuzzer, v: &mut [T]) -> *mut T {
    if fz.rng.chance(0.02) { null_mut() } else { v.as_mut_ptr() }
}

/// Marks a call made on NULL.
fn on(component: (*mut c_void, bool), c: Option<Call>) -> Option<Call> {
    c.map(|mut c| {
        c.without_instance = component.1;
        c
    })
}

fn instantiate(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2Instantiate?;
    if !fz.c.is_null() {
        return None;
    }
    let callbacks = fz.log.callbacks();
    let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let variant = fz.rng.below(20);
    let (name, kind, guid) = match variant {
        0 => (null(), 1, fz.guid.as_ptr()),
        1 => (fz.name.as_ptr(), 1, wrong.as_ptr()),
        2 => (fz.name.as_ptr(), 0, fz.guid.as_ptr()), // Model Exchange
        3 => (fz.name.as_ptr(), 7, fz.guid.as_ptr()),
        _ => (fz.name.as_ptr(), 1, fz.guid.as_ptr()),
    };
    let logging_on = fz.rng.below(2) as c_int;
    // SAFETY: C strings and callbacks that outlive the call; the callbacks' environment (the
    // boxed log) lives as long as the fuzzer, so longer than any instance.
    let c = unsafe { f(name, kind, guid, null(), &callbacks, 0, logging_on) };
    fz.c = c;
    fz.time = 0.0;
    Some(Call {
        function: "fmi2Instantiate",
        text: format!("fmi2Instantiate(variant {variant}, type {kind}) = {}", if c.is_null() { "NULL" } else { "instance" }),
        status: None,
        without_instance: true,
        changes_when_rejected: false,
    })
}

fn free_instance(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2FreeInstance?;
    if !fz.rng.chance(0.1) {
        return None;
    }
    let c = fz.c;
    // SAFETY: the live instance (or NULL), freed once: it is forgotten right after.
    unsafe { f(c) };
    fz.forget_instance();
    Some(Call { function: "fmi2FreeInstance", text: "fmi2FreeInstance".into(), status: None, without_instance: true, changes_when_rejected: false })
}

fn setup_experiment(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2SetupExperiment?;
    let comp = fz.component();
    let (tol_on, tol) = (fz.rng.below(2) as c_int, if fz.rng.chance(0.5) { 1e-6 } else { fz.real() });
    let start = if fz.rng.chance(0.7) { 0.0 } else { fz.real() };
    let (stop_on, stop) = (fz.rng.below(2) as c_int, if fz.rng.chance(0.5) { 10.0 } else { fz.real() });
    // SAFETY: a live instance or NULL; plain values.
    let s = unsafe { f(comp.0, tol_on, tol, start, stop_on, stop) };
    if s == OK {
        fz.time = start;
    }
    on(comp, call("fmi2SetupExperiment", format!("fmi2SetupExperiment({tol_on}, {tol:e}, {start:e}, {stop_on}, {stop:e})"), s))
}

macro_rules! simple {
    ($name:ident, $symbol:ident, $chance:expr) => {
        fn $name(fz: &mut Fuzzer) -> Option<Call> {
            let f = fz.sym.$symbol?;
            if !fz.rng.chance($chance) {
                return None;
            }
            let comp = fz.component();
            // SAFETY: a live instance or NULL.
            let s = unsafe { f(comp.0) };
            on(comp, call(stringify!($symbol), stringify!($symbol).into(), s))
        }
    };
}

simple!(enter_initialization_mode, fmi2EnterInitializationMode, 1.0);
simple!(exit_initialization_mode, fmi2ExitInitializationMode, 1.0);
simple!(terminate, fmi2Terminate, 0.2);
simple!(cancel_step, fmi2CancelStep, 1.0);
simple!(enter_event_mode, fmi2EnterEventMode, 1.0);
simple!(enter_continuous_time_mode, fmi2EnterContinuousTimeMode, 1.0);

fn reset(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2Reset?;
    if !fz.rng.chance(0.3) {
        return None;
    }
    let comp = fz.component();
    // SAFETY: a live instance or NULL.
    let s = unsafe { f(comp.0) };
    if s == OK {
        fz.time = 0.0;
    }
    on(comp, call("fmi2Reset", "fmi2Reset".into(), s))
}

fn vrs(fz: &mut Fuzzer, store: usize) -> Vec<u32> {
    let n = fz.count();
    (0..n).map(|_| fz.vr(store)).collect()
}

fn get_real(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2GetReal?;
    let comp = fz.component();
    let refs = vrs(fz, fz.n_reals);
    let mut values = vec![0.0; refs.len()];
    let (p, v) = (or_null(fz, &refs), or_null_mut(fz, &mut values));
    // SAFETY: both arrays hold `len` elements (or are NULL, which the FMU must refuse).
    let s = unsafe { f(comp.0, p, refs.len(), v) };
    on(comp, call("fmi2GetReal", format!("fmi2GetReal({refs:?})"), s))
}

fn get_integer(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2GetInteger?;
    let comp = fz.component();
    let refs = vrs(fz, fz.n_integers);
    let mut values = vec![0; refs.len()];
    let (p, v) = (or_null(fz, &refs), or_null_mut(fz, &mut values));
    // SAFETY: as in get_real.
    let s = unsafe { f(comp.0, p, refs.len(), v) };
    on(comp, call("fmi2GetInteger", format!("fmi2GetInteger({refs:?})"), s))
}

fn get_boolean(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2GetBoolean?;
    let comp = fz.component();
    let refs = vrs(fz, 1);
    let mut values = vec![0; refs.len()];
    let (p, v) = (or_null(fz, &refs), or_null_mut(fz, &mut values));
    // SAFETY: as in get_real.
    let s = unsafe { f(comp.0, p, refs.len(), v) };
    on(comp, call("fmi2GetBoolean", format!("fmi2GetBoolean({refs:?})"), s))
}

fn get_string(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2GetString?;
    let comp = fz.component();
    let refs = vrs(fz, 1);
    let mut values: Vec<*const c_char> = vec![null(); refs.len()];
    let (p, v) = (or_null(fz, &refs), or_null_mut(fz, &mut values));
    // SAFETY: as in get_real.
    let s = unsafe { f(comp.0, p, refs.len(), v) };
    on(comp, call("fmi2GetString", format!("fmi2GetString({refs:?})"), s))
}

fn set_real(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2SetReal?;
    let comp = fz.component();
    let n = fz.count();
    let refs: Vec<u32> = (0..n).map(|_| fz.settable_real_vr()).collect();
    let values: Vec<f64> = (0..n).map(|_| fz.real()).collect();
    let (p, v) = (or_null(fz, &refs), or_null(fz, &values));
    // SAFETY: both arrays hold `len` elements (or are NULL).
    let s = unsafe { f(comp.0, p, n, v) };
    on(comp, call("fmi2SetReal", format!("fmi2SetReal({refs:?}, {values:?})"), s))
}

fn set_integer(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2SetInteger?;
    let comp = fz.component();
    let refs = vrs(fz, fz.n_integers);
    let values: Vec<c_int> = refs.iter().map(|_| fz.rng.pick(&[0, 1, 2, 12, 13, -1, c_int::MIN, c_int::MAX, 5])).collect();
    let (p, v) = (or_null(fz, &refs), or_null(fz, &values));
    // SAFETY: as in set_real.
    let s = unsafe { f(comp.0, p, refs.len(), v) };
    on(comp, call("fmi2SetInteger", format!("fmi2SetInteger({refs:?}, {values:?})"), s))
}

fn set_boolean(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2SetBoolean?;
    let comp = fz.component();
    let refs = vrs(fz, 1);
    let values: Vec<c_int> = refs.iter().map(|_| fz.rng.pick(&[0, 1, 2, -1])).collect();
    let (p, v) = (or_null(fz, &refs), or_null(fz, &values));
    // SAFETY: as in set_real.
    let s = unsafe { f(comp.0, p, refs.len(), v) };
    on(comp, call("fmi2SetBoolean", format!("fmi2SetBoolean({refs:?}, {values:?})"), s))
}

fn set_string(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2SetString?;
    let comp = fz.component();
    let refs = vrs(fz, 1);
    let text = CString::new("x").unwrap();
    let values: Vec<*const c_char> = refs.iter().map(|_| if fz.rng.chance(0.5) { text.as_ptr() } else { null() }).collect();
    let (p, v) = (or_null(fz, &refs), or_null(fz, &values));
    // SAFETY: as in set_real; the strings live over the call.
    let s = unsafe { f(comp.0, p, refs.len(), v) };
    on(comp, call("fmi2SetString", format!("fmi2SetString({refs:?})"), s))
}

fn do_step(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2DoStep?;
    let comp = fz.component();
    let (t, h) = (fz.communication_point(), fz.step());
    let no_prior = fz.rng.below(2) as c_int;
    // SAFETY: a live instance or NULL; plain values.
    let s = unsafe { f(comp.0, t, h, no_prior) };
    if s == OK {
        fz.time = t + h;
    } else if s == DISCARD {
        if let (Some(g), false) = (fz.sym.fmi2GetRealStatus, comp.1) {
            let mut last = fz.time;
            // SAFETY: a live instance, one output value.
            if unsafe { g(comp.0, 2, &mut last) } == OK {
                fz.time = last;
            }
        }
    }
    let mut c = on(comp, call("fmi2DoStep", format!("fmi2DoStep({t:e}, {h:e})"), s))?;
    c.changes_when_rejected = true; // a discarded step leaves the state where it stopped
    Some(c)
}

macro_rules! status_query {
    ($name:ident, $symbol:ident, $ty:ty, $init:expr) => {
        fn $name(fz: &mut Fuzzer) -> Option<Call> {
            let f = fz.sym.$symbol?;
            let comp = fz.component();
            let kind = fz.rng.pick(&[0, 1, 2, 3, 4, -1, 99]);
            let mut value: $ty = $init;
            let p: *mut $ty = if fz.rng.chance(0.05) { null_mut() } else { &mut value };
            // SAFETY: a live instance or NULL; one output value or NULL.
            let s = unsafe { f(comp.0, kind, p) };
            on(comp, call(stringify!($symbol), format!("{}(kind {kind})", stringify!($symbol)), s))
        }
    };
}

status_query!(get_status, fmi2GetStatus, c_int, 0);
status_query!(get_real_status, fmi2GetRealStatus, f64, 0.0);
status_query!(get_integer_status, fmi2GetIntegerStatus, c_int, 0);
status_query!(get_boolean_status, fmi2GetBooleanStatus, c_int, 0);
status_query!(get_string_status, fmi2GetStringStatus, *const c_char, null());

fn set_debug_logging(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2SetDebugLogging?;
    let comp = fz.component();
    let on_off = fz.rng.below(2) as c_int;
    let names: Vec<CString> = ["logCalls", "logSolver", "noSuchCategory", "logStatusError"]
        .iter()
        .map(|n| CString::new(*n).unwrap())
        .collect();
    // Status categories are named only to switch them on: the fuzzer expects every message.
    let mut chosen: Vec<*const c_char> = Vec::new();
    for _ in 0..fz.rng.below(3) {
        let i = fz.rng.below(if on_off == 1 { 4 } else { 3 });
        chosen.push(if fz.rng.chance(0.05) { null() } else { names[i].as_ptr() });
    }
    let p = if chosen.is_empty() && fz.rng.chance(0.5) { nothing() } else { chosen.as_ptr() };
    // SAFETY: `chosen.len()` pointers to C strings (or NULL entries, which the FMU refuses).
    let s = unsafe { f(comp.0, on_off, chosen.len(), p) };
    on(comp, call("fmi2SetDebugLogging", format!("fmi2SetDebugLogging({on_off}, {} names)", chosen.len()), s))
}

fn get_fmu_state(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2GetFMUstate?;
    if fz.fmu_states.len() >= 8 || fz.c.is_null() {
        return None;
    }
    let mut state: *mut c_void = null_mut();
    // SAFETY: the live instance, one output pointer.
    let s = unsafe { f(fz.c, &mut state) };
    if s == OK && !state.is_null() {
        fz.fmu_states.push(state);
    }
    call("fmi2GetFMUstate", "fmi2GetFMUstate".into(), s)
}

fn set_fmu_state(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2SetFMUstate?;
    if fz.c.is_null() {
        return None;
    }
    let state = if fz.fmu_states.is_empty() || fz.rng.chance(0.1) { null_mut() } else { fz.fmu_states[fz.rng.below(fz.fmu_states.len())] };
    // SAFETY: a state this instance returned and has not freed, or NULL.
    let s = unsafe { f(fz.c, state) };
    if s == OK {
        // The restored time: fmi2LastSuccessfulTime, where the instance can tell it.
        let mut last = f64::NAN;
        if let Some(g) = fz.sym.fmi2GetRealStatus {
            // SAFETY: the live instance, one output value.
            unsafe { g(fz.c, 2, &mut last) };
        }
        fz.time = last;
    }
    call("fmi2SetFMUstate", "fmi2SetFMUstate".into(), s)
}

fn free_fmu_state(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2FreeFMUstate?;
    if fz.c.is_null() {
        return None;
    }
    let mut state = if fz.fmu_states.is_empty() || fz.rng.chance(0.1) {
        null_mut()
    } else {
        let i = fz.rng.below(fz.fmu_states.len());
        fz.fmu_states.swap_remove(i)
    };
    // SAFETY: a state of this instance, forgotten by the fuzzer now, or NULL.
    let s = unsafe { f(fz.c, &mut state) };
    call("fmi2FreeFMUstate", "fmi2FreeFMUstate".into(), s)
}

fn serialize_fmu_state(fz: &mut Fuzzer) -> Option<Call> {
    let (size_of, serialize) = (fz.sym.fmi2SerializedFMUstateSize?, fz.sym.fmi2SerializeFMUstate?);
    if fz.c.is_null() || fz.fmu_states.is_empty() {
        return None;
    }
    let state = fz.fmu_states[fz.rng.below(fz.fmu_states.len())];
    let mut size = 0usize;
    // SAFETY: a live state of this instance; one output value.
    let s = unsafe { size_of(fz.c, state, &mut size) };
    if s != OK {
        return call("fmi2SerializedFMUstateSize", "fmi2SerializedFMUstateSize".into(), s);
    }
    let size = size.min(1 << 20);
    let given = if fz.rng.chance(0.1) { size / 2 } else { size };
    let mut bytes = vec![0u8; given];
    // SAFETY: a buffer of `given` bytes.
    let s = unsafe { serialize(fz.c, state, bytes.as_mut_ptr() as *mut c_char, given) };
    if s == OK {
        fz.serialized = bytes;
    }
    call("fmi2SerializeFMUstate", format!("fmi2SerializeFMUstate({given} of {size} bytes)"), s)
}

fn deserialize_fmu_state(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2DeSerializeFMUstate?;
    if fz.c.is_null() || fz.fmu_states.len() >= 8 {
        return None;
    }
    let mut bytes = fz.serialized.clone();
    match fz.rng.below(4) {
        0 if !bytes.is_empty() => {
            let i = fz.rng.below(bytes.len());
            bytes[i] ^= 1 << fz.rng.below(8);
        }
        1 => bytes.truncate(fz.rng.below(bytes.len() + 1)),
        2 => bytes = (0..fz.rng.below(256)).map(|_| fz.rng.next_u64() as u8).collect(),
        _ => {}
    }
    let mut state: *mut c_void = null_mut();
    // SAFETY: `len` bytes; one output pointer.
    let s = unsafe { f(fz.c, bytes.as_ptr() as *const c_char, bytes.len(), &mut state) };
    if s == OK && !state.is_null() {
        fz.fmu_states.push(state);
    }
    call("fmi2DeSerializeFMUstate", format!("fmi2DeSerializeFMUstate({} bytes)", bytes.len()), s)
}

fn get_directional_derivative(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2GetDirectionalDerivative?;
    let comp = fz.component();
    let unknowns = vrs(fz, fz.n_reals);
    let knowns = vrs(fz, fz.n_reals);
    let seed: Vec<f64> = knowns.iter().map(|_| fz.real()).collect();
    let mut out = vec![0.0; unknowns.len()];
    let (pu, pk, ps, po) = (or_null(fz, &unknowns), or_null(fz, &knowns), or_null(fz, &seed), or_null_mut(fz, &mut out));
    // SAFETY: every array holds as many elements as its count (or is NULL).
    let s = unsafe { f(comp.0, pu, unknowns.len(), pk, knowns.len(), ps, po) };
    on(comp, call("fmi2GetDirectionalDerivative", format!("fmi2GetDirectionalDerivative({unknowns:?}, {knowns:?}, {seed:?})"), s))
}

fn set_real_input_derivatives(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2SetRealInputDerivatives?;
    let comp = fz.component();
    let refs = vrs(fz, fz.n_reals);
    let orders: Vec<c_int> = refs.iter().map(|_| fz.rng.pick(&[1, 1, 2, 0, -1, 100])).collect();
    let values: Vec<f64> = refs.iter().map(|_| fz.real()).collect();
    let (p, o, v) = (or_null(fz, &refs), or_null(fz, &orders), or_null(fz, &values));
    // SAFETY: every array holds `len` elements (or is NULL).
    let s = unsafe { f(comp.0, p, refs.len(), o, v) };
    on(comp, call("fmi2SetRealInputDerivatives", format!("fmi2SetRealInputDerivatives({refs:?}, {orders:?}, {values:?})"), s))
}

fn get_real_output_derivatives(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2GetRealOutputDerivatives?;
    let comp = fz.component();
    let refs = vrs(fz, fz.n_reals);
    let orders: Vec<c_int> = refs.iter().map(|_| fz.rng.pick(&[1, 1, 2, 0, -1, 100])).collect();
    let mut values = vec![0.0; refs.len()];
    let (p, o, v) = (or_null(fz, &refs), or_null(fz, &orders), or_null_mut(fz, &mut values));
    // SAFETY: every array holds `len` elements (or is NULL).
    let s = unsafe { f(comp.0, p, refs.len(), o, v) };
    on(comp, call("fmi2GetRealOutputDerivatives", format!("fmi2GetRealOutputDerivatives({refs:?}, {orders:?})"), s))
}

fn new_discrete_states(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2NewDiscreteStates?;
    let comp = fz.component();
    let mut info = EventInfo::default();
    let p: *mut EventInfo = if fz.rng.chance(0.05) { null_mut() } else { &mut info };
    // SAFETY: one output struct or NULL.
    let s = unsafe { f(comp.0, p) };
    on(comp, call("fmi2NewDiscreteStates", "fmi2NewDiscreteStates".into(), s))
}

fn completed_integrator_step(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2CompletedIntegratorStep?;
    let comp = fz.component();
    let (mut enter, mut terminate) = (0, 0);
    let pe: *mut c_int = if fz.rng.chance(0.05) { null_mut() } else { &mut enter };
    let pt: *mut c_int = if fz.rng.chance(0.05) { null_mut() } else { &mut terminate };
    // SAFETY: two output values or NULL.
    let s = unsafe { f(comp.0, fz.rng.below(2) as c_int, pe, pt) };
    on(comp, call("fmi2CompletedIntegratorStep", "fmi2CompletedIntegratorStep".into(), s))
}

fn set_time(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2SetTime?;
    let comp = fz.component();
    let t = if fz.rng.chance(0.5) { fz.time + fz.step() } else { fz.real() };
    // SAFETY: a live instance or NULL; a plain value.
    let s = unsafe { f(comp.0, t) };
    on(comp, call("fmi2SetTime", format!("fmi2SetTime({t:e})"), s))
}

/// A length for a state or indicator vector: the right one mostly.
fn vector_length(fz: &mut Fuzzer, right: usize) -> usize {
    match fz.rng.below(6) {
        0 => 0,
        1 => right + 1,
        2 => right.saturating_sub(1),
        _ => right,
    }
}

fn set_continuous_states(fz: &mut Fuzzer) -> Option<Call> {
    let f = fz.sym.fmi2SetContinuousStates?;
    let comp = fz.component();
    let n = vector_length(fz, fz.info.states.len());
    let x: Vec<f64> = (0..n).map(|_| fz.real()).collect();
    let p = or_null(fz, &x);
    // SAFETY: `n` values (or NULL).
    let s = unsafe { f(comp.0, p, n) };
    on(comp, call("fmi2SetContinuousStates", format!("fmi2SetContinuousStates({x:?})"), s))
}

macro_rules! vector_query {
    ($name:ident, $symbol:ident, $right:expr) => {
        fn $name(fz: &mut Fuzzer) -> Option<Call> {
            let f = fz.sym.$symbol?;
            let comp = fz.component();
            let right: fn(&Fuzzer) -> usize = $right;
            let n = vector_length(fz, right(fz));
            let mut out = vec![0.0; n];
            let p = or_null_mut(fz, &mut out);
            // SAFETY: room for `n` values (or NULL).
            let s = unsafe { f(comp.0, p, n) };
            on(comp, call(stringify!($symbol), format!("{}(n = {n})", stringify!($symbol)), s))
        }
    };
}

vector_query!(get_derivatives, fmi2GetDerivatives, |fz| fz.info.states.len());
vector_query!(get_event_indicators, fmi2GetEventIndicators, |fz| fz.info.event_indicators);
vector_query!(get_continuous_states, fmi2GetContinuousStates, |fz| fz.info.states.len());
vector_query!(get_nominals_of_continuous_states, fmi2GetNominalsOfContinuousStates, |fz| fz.info.states.len());
