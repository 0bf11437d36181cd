//! The FMI 2.0 C API, declared once for the whole workspace: the platform types of the
//! "default" types platform, the enumerations and their values, the callback table handed to
//! `fmi2Instantiate`, `fmi2EventInfo`, and the function-pointer type of every FMI 2.0 function —
//! those common to both FMU kinds, those of Model Exchange and those of Co-Simulation.
//!
//! Declared for this project from the standard's type and function list (FMI 2.0.4, sections
//! 2.1.2–2.1.9, 3.2 and 4.2). The names and enumeration values are the standard's because the
//! binary interface depends on them; the Rust spelling (snake_case struct fields, `Option` for
//! nullable callbacks, the [`Status`] enum) is ours. The same declarations in C are
//! `include/fmi2_api.h`, used by the project's C hosts and C test FMU.
//!
//! This crate holds types only: no functions are linked, nothing here can be called without a
//! library that exports the functions. The FMU runtime re-exports it as `fmu_runtime::ffi`, the
//! importer and the tests resolve symbols with its function-pointer types.

#![no_std]
#![allow(non_camel_case_types, non_upper_case_globals)]

use core::ffi::{c_char, c_int, c_uint, c_void};

/// The folder holding `fmi2_api.h`, the same declarations in C, for builds that compile C hosts
/// or C FMUs (`-I` this folder).
pub const C_INCLUDE_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/include");

// ----- Platform types ---------------------------------------------------------------------

/// An instance of an FMU, as `fmi2Instantiate` returns it; opaque to the host.
pub type fmi2Component = *mut c_void;
/// The host's own pointer, handed back to it in every callback; opaque to the FMU.
pub type fmi2ComponentEnvironment = *mut c_void;
/// A saved state of an instance (`fmi2GetFMUstate` and the functions after it).
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
/// An `int`: [`fmi2False`] is 0, [`fmi2True`] 1.
pub type fmi2Boolean = c_int;
pub type fmi2Char = c_char;
pub type fmi2String = *const fmi2Char;
pub type fmi2Byte = c_char;

pub const fmi2True: fmi2Boolean = 1;
pub const fmi2False: fmi2Boolean = 0;

/// The types platform this crate declares; `fmi2GetTypesPlatform` of a matching FMU returns it.
pub const fmi2TypesPlatform: &str = "default";
/// The version `fmi2GetVersion` returns for FMI 2.0.
pub const fmi2Version: &str = "2.0";

// ----- Enumerations -----------------------------------------------------------------------
//
// C enumerations are `int`s on every platform FMI 2.0 targets. They are declared as `c_int`
// aliases with constants, not as Rust enums, because a foreign FMU may return any `int` (a
// Rust enum holding an undeclared value would be undefined behaviour).

/// The result of every function but `fmi2Instantiate`, `fmi2FreeInstance` and the inquiries.
pub type fmi2Status = c_int;
pub const fmi2OK: fmi2Status = 0;
pub const fmi2Warning: fmi2Status = 1;
pub const fmi2Discard: fmi2Status = 2;
pub const fmi2Error: fmi2Status = 3;
pub const fmi2Fatal: fmi2Status = 4;
pub const fmi2Pending: fmi2Status = 5;

/// Which interface `fmi2Instantiate` is asked for.
pub type fmi2Type = c_int;
pub const fmi2ModelExchange: fmi2Type = 0;
pub const fmi2CoSimulation: fmi2Type = 1;

/// What an `fmi2Get*Status` call asks about (Co-Simulation).
pub type fmi2StatusKind = c_int;
pub const fmi2DoStepStatus: fmi2StatusKind = 0;
pub const fmi2PendingStatus: fmi2StatusKind = 1;
pub const fmi2LastSuccessfulTime: fmi2StatusKind = 2;
pub const fmi2Terminated: fmi2StatusKind = 3;

/// `fmi2Status` as a Rust enum, for code that produces statuses; `as fmi2Status` gives the C
/// value. Code that receives statuses from a foreign FMU keeps the `int` ([`fmi2Status`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

impl Status {
    /// The standard's name of the status, `"fmi2OK"` to `"fmi2Pending"`.
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "fmi2OK",
            Status::Warning => "fmi2Warning",
            Status::Discard => "fmi2Discard",
            Status::Error => "fmi2Error",
            Status::Fatal => "fmi2Fatal",
            Status::Pending => "fmi2Pending",
        }
    }

    /// The status of a C value, `None` for an `int` that is no `fmi2Status`.
    pub fn from_c(status: fmi2Status) -> Option<Status> {
        Some(match status {
            fmi2OK => Status::Ok,
            fmi2Warning => Status::Warning,
            fmi2Discard => Status::Discard,
            fmi2Error => Status::Error,
            fmi2Fatal => Status::Fatal,
            fmi2Pending => Status::Pending,
            _ => return None,
        })
    }
}

// ----- Callbacks from the FMU to the host -------------------------------------------------

/// The host's logger: `message` is a printf format whose arguments follow it.
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        env: fmi2ComponentEnvironment,
        instance_name: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    ),
>;
/// calloc-like: `nobj` zero-initialised objects of `size` bytes each.
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void>;
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(obj: *mut c_void)>;
/// Called when an asynchronous `fmi2DoStep` ends; NULL when the host steps synchronously.
pub type fmi2StepFinished = Option<unsafe extern "C" fn(env: fmi2ComponentEnvironment, status: fmi2Status)>;

/// `fmi2CallbackFunctions`, handed to `fmi2Instantiate` by address. The FMU may keep the
/// pointer, so the host keeps the table alive (and in place) until `fmi2FreeInstance`. The
/// member order is part of the binary interface.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct fmi2CallbackFunctions {
    pub logger: fmi2CallbackLogger,
    pub allocate_memory: fmi2CallbackAllocateMemory,
    pub free_memory: fmi2CallbackFreeMemory,
    pub step_finished: fmi2StepFinished,
    pub component_environment: fmi2ComponentEnvironment,
}

/// `fmi2EventInfo`, filled by `fmi2NewDiscreteStates` (Model Exchange). The member order is
/// part of the binary interface.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct fmi2EventInfo {
    /// Another event iteration is needed (call `fmi2NewDiscreteStates` again).
    pub new_discrete_states_needed: fmi2Boolean,
    pub terminate_simulation: fmi2Boolean,
    pub nominals_of_continuous_states_changed: fmi2Boolean,
    /// The host must read the continuous states again (`fmi2GetContinuousStates`).
    pub values_of_continuous_states_changed: fmi2Boolean,
    /// `next_event_time` is the time of the next time event.
    pub next_event_time_defined: fmi2Boolean,
    pub next_event_time: fmi2Real,
}

// ----- Functions common to Model Exchange and Co-Simulation -------------------------------
//
// One type per function, named after the function with the standard's `TYPE` suffix. Size
// arguments are `size_t`, which is `usize` on every platform Rust supports.

pub type fmi2GetTypesPlatformTYPE = unsafe extern "C" fn() -> *const c_char;
pub type fmi2GetVersionTYPE = unsafe extern "C" fn() -> *const c_char;
pub type fmi2SetDebugLoggingTYPE =
    unsafe extern "C" fn(c: fmi2Component, logging_on: fmi2Boolean, n_categories: usize, categories: *const fmi2String) -> fmi2Status;

pub type fmi2InstantiateTYPE = unsafe extern "C" fn(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component;
pub type fmi2FreeInstanceTYPE = unsafe extern "C" fn(c: fmi2Component);

pub type fmi2SetupExperimentTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status;
pub type fmi2EnterInitializationModeTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
pub type fmi2ExitInitializationModeTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
pub type fmi2TerminateTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
pub type fmi2ResetTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;

pub type fmi2GetRealTYPE =
    unsafe extern "C" fn(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real) -> fmi2Status;
pub type fmi2GetIntegerTYPE =
    unsafe extern "C" fn(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Integer) -> fmi2Status;
pub type fmi2GetBooleanTYPE =
    unsafe extern "C" fn(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Boolean) -> fmi2Status;
pub type fmi2GetStringTYPE =
    unsafe extern "C" fn(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) -> fmi2Status;

pub type fmi2SetRealTYPE =
    unsafe extern "C" fn(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) -> fmi2Status;
pub type fmi2SetIntegerTYPE =
    unsafe extern "C" fn(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Integer) -> fmi2Status;
pub type fmi2SetBooleanTYPE =
    unsafe extern "C" fn(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Boolean) -> fmi2Status;
pub type fmi2SetStringTYPE =
    unsafe extern "C" fn(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2String) -> fmi2Status;

pub type fmi2GetFMUstateTYPE = unsafe extern "C" fn(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status;
pub type fmi2SetFMUstateTYPE = unsafe extern "C" fn(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status;
pub type fmi2FreeFMUstateTYPE = unsafe extern "C" fn(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status;
pub type fmi2SerializedFMUstateSizeTYPE =
    unsafe extern "C" fn(c: fmi2Component, state: fmi2FMUstate, size: *mut usize) -> fmi2Status;
pub type fmi2SerializeFMUstateTYPE =
    unsafe extern "C" fn(c: fmi2Component, state: fmi2FMUstate, bytes: *mut fmi2Byte, size: usize) -> fmi2Status;
pub type fmi2DeSerializeFMUstateTYPE =
    unsafe extern "C" fn(c: fmi2Component, bytes: *const fmi2Byte, size: usize, state: *mut fmi2FMUstate) -> fmi2Status;

pub type fmi2GetDirectionalDerivativeTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    v_unknown_ref: *const fmi2ValueReference,
    n_unknown: usize,
    v_known_ref: *const fmi2ValueReference,
    n_known: usize,
    dv_known: *const fmi2Real,
    dv_unknown: *mut fmi2Real,
) -> fmi2Status;

// ----- Functions of Model Exchange --------------------------------------------------------

pub type fmi2EnterEventModeTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
pub type fmi2NewDiscreteStatesTYPE = unsafe extern "C" fn(c: fmi2Component, event_info: *mut fmi2EventInfo) -> fmi2Status;
pub type fmi2EnterContinuousTimeModeTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
pub type fmi2CompletedIntegratorStepTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    no_set_fmu_state_prior_to_current_point: fmi2Boolean,
    enter_event_mode: *mut fmi2Boolean,
    terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status;
pub type fmi2SetTimeTYPE = unsafe extern "C" fn(c: fmi2Component, time: fmi2Real) -> fmi2Status;
pub type fmi2SetContinuousStatesTYPE = unsafe extern "C" fn(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status;
pub type fmi2GetDerivativesTYPE = unsafe extern "C" fn(c: fmi2Component, derivatives: *mut fmi2Real, nx: usize) -> fmi2Status;
pub type fmi2GetEventIndicatorsTYPE =
    unsafe extern "C" fn(c: fmi2Component, event_indicators: *mut fmi2Real, ni: usize) -> fmi2Status;
pub type fmi2GetContinuousStatesTYPE = unsafe extern "C" fn(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status;
pub type fmi2GetNominalsOfContinuousStatesTYPE =
    unsafe extern "C" fn(c: fmi2Component, x_nominal: *mut fmi2Real, nx: usize) -> fmi2Status;

// ----- Functions of Co-Simulation ---------------------------------------------------------

pub type fmi2SetRealInputDerivativesTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status;
pub type fmi2GetRealOutputDerivativesTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status;
pub type fmi2DoStepTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status;
pub type fmi2CancelStepTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
pub type fmi2GetStatusTYPE = unsafe extern "C" fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status;
pub type fmi2GetRealStatusTYPE = unsafe extern "C" fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status;
pub type fmi2GetIntegerStatusTYPE =
    unsafe extern "C" fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status;
pub type fmi2GetBooleanStatusTYPE =
    unsafe extern "C" fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status;
pub type fmi2GetStringStatusTYPE =
    unsafe extern "C" fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status;

// ----- The function lists -----------------------------------------------------------------

/// The functions every FMI 2.0 FMU exports, whatever its kind.
pub const COMMON_FUNCTIONS: &[&str] = &[
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate", "fmi2FreeInstance",
    "fmi2SetupExperiment", "fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate",
    "fmi2Reset", "fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal",
    "fmi2SetInteger", "fmi2SetBoolean", "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate",
    "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
];

/// The functions an FMU for Model Exchange exports besides [`COMMON_FUNCTIONS`].
pub const MODEL_EXCHANGE_FUNCTIONS: &[&str] = &[
    "fmi2EnterEventMode", "fmi2NewDiscreteStates", "fmi2EnterContinuousTimeMode", "fmi2CompletedIntegratorStep",
    "fmi2SetTime", "fmi2SetContinuousStates", "fmi2GetDerivatives", "fmi2GetEventIndicators",
    "fmi2GetContinuousStates", "fmi2GetNominalsOfContinuousStates",
];

/// The functions an FMU for Co-Simulation exports besides [`COMMON_FUNCTIONS`].
pub const CO_SIMULATION_FUNCTIONS: &[&str] = &[
    "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives", "fmi2DoStep", "fmi2CancelStep",
    "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

#[cfg(test)]
mod tests {
    use super::*;

    /// The C layouts on a 64-bit platform: what a C compiler gives the header's structs.
    #[test]
    #[cfg(target_pointer_width = "64")]
    fn struct_layouts_match_c() {
        assert_eq!(core::mem::size_of::<fmi2CallbackFunctions>(), 5 * 8);
        assert_eq!(core::mem::offset_of!(fmi2CallbackFunctions, component_environment), 32);
        assert_eq!(core::mem::size_of::<fmi2EventInfo>(), 5 * 4 + 4 + 8);
        assert_eq!(core::mem::offset_of!(fmi2EventInfo, next_event_time), 24);
    }

    #[test]
    fn statuses_round_trip_through_c() {
        for s in [Status::Ok, Status::Warning, Status::Discard, Status::Error, Status::Fatal, Status::Pending] {
            assert_eq!(Status::from_c(s as fmi2Status), Some(s));
        }
        assert_eq!(Status::from_c(42), None);
        assert_eq!(Status::Discard.name(), "fmi2Discard");
    }

    #[test]
    fn function_lists_are_the_standards_counts() {
        // FMI 2.0: 25 common functions, 10 for Model Exchange, 9 for Co-Simulation.
        assert_eq!((COMMON_FUNCTIONS.len(), MODEL_EXCHANGE_FUNCTIONS.len(), CO_SIMULATION_FUNCTIONS.len()), (25, 10, 9));
    }
}
