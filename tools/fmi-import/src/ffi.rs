//! The FMI 2.0 C interface as the importer names it: short aliases of the workspace's one
//! declaration of the API (the crate `fmi2-sys`), for the types, constants and the signature of
//! each function of the common and Co-Simulation API that the importer calls, plus the C
//! functions the importer hands to FMUs (its logger shim and the C allocator).
//!
//! Nothing here is safe to call directly, see [`crate::library`].

use std::ffi::c_void;

use fmi2_sys as sys;

pub type Component = sys::fmi2Component;
pub type ComponentEnvironment = sys::fmi2ComponentEnvironment;
/// `fmi2Boolean` is an `int`: 0 is false, 1 is true.
pub type Boolean = sys::fmi2Boolean;
pub type FmiString = sys::fmi2String;
/// The status code every function returns (see [`crate::Status`]); an `int`, since a foreign
/// FMU may return any.
pub type Status = sys::fmi2Status;

pub const TRUE: Boolean = sys::fmi2True;
pub const OK: Status = sys::fmi2OK;

/// `fmi2Type` `fmi2CoSimulation`.
pub const CO_SIMULATION: sys::fmi2Type = sys::fmi2CoSimulation;

/// The `fmi2StatusKind`s the importer asks for (the argument `s` of `fmi2Get*Status`);
/// `fmi2DoStepStatus` and `fmi2PendingStatus` concern asynchronous steps, which the importer
/// does not use.
pub const LAST_SUCCESSFUL_TIME: sys::fmi2StatusKind = sys::fmi2LastSuccessfulTime;
pub const TERMINATED: sys::fmi2StatusKind = sys::fmi2Terminated;

/// `fmi2CallbackFunctions`. The FMU may keep the pointer to this struct until
/// `fmi2FreeInstance`, so the importer keeps it at a fixed address for the instance's whole life.
pub type CallbackFunctions = sys::fmi2CallbackFunctions;

// The functions the importer resolves, named after the standard's `fmi2...TYPE` typedefs.
pub type GetTypesPlatform = sys::fmi2GetTypesPlatformTYPE;
pub type GetVersion = sys::fmi2GetVersionTYPE;
pub type SetDebugLogging = sys::fmi2SetDebugLoggingTYPE;
pub type Instantiate = sys::fmi2InstantiateTYPE;
pub type FreeInstance = sys::fmi2FreeInstanceTYPE;
pub type SetupExperiment = sys::fmi2SetupExperimentTYPE;
pub type EnterInitializationMode = sys::fmi2EnterInitializationModeTYPE;
pub type ExitInitializationMode = sys::fmi2ExitInitializationModeTYPE;
pub type Terminate = sys::fmi2TerminateTYPE;
pub type Reset = sys::fmi2ResetTYPE;
pub type GetReal = sys::fmi2GetRealTYPE;
pub type GetInteger = sys::fmi2GetIntegerTYPE;
pub type GetBoolean = sys::fmi2GetBooleanTYPE;
pub type GetString = sys::fmi2GetStringTYPE;
pub type SetReal = sys::fmi2SetRealTYPE;
pub type SetInteger = sys::fmi2SetIntegerTYPE;
pub type SetBoolean = sys::fmi2SetBooleanTYPE;
pub type SetString = sys::fmi2SetStringTYPE;
pub type SetRealInputDerivatives = sys::fmi2SetRealInputDerivativesTYPE;
pub type GetRealOutputDerivatives = sys::fmi2GetRealOutputDerivativesTYPE;
pub type DoStep = sys::fmi2DoStepTYPE;
pub type GetRealStatus = sys::fmi2GetRealStatusTYPE;
pub type GetBooleanStatus = sys::fmi2GetBooleanStatusTYPE;

extern "C" {
    /// The variadic logger of `c/logger.c`; its `componentEnvironment` must
    /// be NULL or point at a [`crate::logging::Route`].
    pub fn fmi_import_logger(env: ComponentEnvironment, instance: FmiString, status: Status, category: FmiString, message: FmiString, ...);

    /// The C library's allocator, handed to FMUs as `allocateMemory` and `freeMemory`.
    pub fn calloc(count: usize, size: usize) -> *mut c_void;
    pub fn free(pointer: *mut c_void);
}
