//! The FMI 2.0 C interface as Rust declarations: the platform types of
//! `fmi2TypesPlatform.h` ("default" platform), the callback struct, the
//! enumerations the importer passes, and the signature of each function of
//! the common and Co-Simulation API that the importer calls.
//!
//! Written from the standard's text (FMI 2.0.4, sections 2.1.2–2.1.5 and
//! 4.2); nothing here is safe to call directly, see [`crate::library`].

use std::ffi::{c_char, c_int, c_uint, c_void};

pub type Component = *mut c_void;
pub type ComponentEnvironment = *mut c_void;
pub type ValueReference = c_uint;
pub type Real = f64;
pub type Integer = c_int;
/// `fmi2Boolean` is an `int`: 0 is false, 1 is true.
pub type Boolean = c_int;
pub type Char = c_char;
pub type FmiString = *const Char;
/// The status code every function returns (see [`crate::Status`]).
pub type Status = c_int;

pub const TRUE: Boolean = 1;

/// `fmi2Type` `fmi2CoSimulation` (`fmi2ModelExchange` is 0).
pub const CO_SIMULATION: c_int = 1;

/// The `fmi2StatusKind`s the importer asks for (the argument `s` of
/// `fmi2Get*Status`); `fmi2DoStepStatus` (0) and `fmi2PendingStatus` (1)
/// concern asynchronous steps, which the importer does not use.
pub const LAST_SUCCESSFUL_TIME: c_int = 2;
pub const TERMINATED: c_int = 3;

/// `fmi2CallbackLogger`: `(componentEnvironment, instanceName, status, category, message, ...)`.
pub type Logger = unsafe extern "C" fn(ComponentEnvironment, FmiString, Status, FmiString, FmiString, ...);
pub type AllocateMemory = unsafe extern "C" fn(usize, usize) -> *mut c_void;
pub type FreeMemory = unsafe extern "C" fn(*mut c_void);
pub type StepFinished = unsafe extern "C" fn(ComponentEnvironment, Status);

/// `fmi2CallbackFunctions`. The FMU may keep the pointer to this struct
/// until `fmi2FreeInstance`, so the importer keeps it at a fixed address
/// for the instance's whole life.
#[repr(C)]
pub struct CallbackFunctions {
    pub logger: Option<Logger>,
    pub allocate_memory: Option<AllocateMemory>,
    pub free_memory: Option<FreeMemory>,
    pub step_finished: Option<StepFinished>,
    pub component_environment: ComponentEnvironment,
}

// Function signatures, named after the standard's `fmi2...TYPE` typedefs.
pub type GetTypesPlatform = unsafe extern "C" fn() -> *const c_char;
pub type GetVersion = unsafe extern "C" fn() -> *const c_char;
pub type SetDebugLogging = unsafe extern "C" fn(Component, Boolean, usize, *const FmiString) -> Status;
pub type Instantiate =
    unsafe extern "C" fn(FmiString, c_int, FmiString, FmiString, *const CallbackFunctions, Boolean, Boolean) -> Component;
pub type FreeInstance = unsafe extern "C" fn(Component);
pub type SetupExperiment = unsafe extern "C" fn(Component, Boolean, Real, Real, Boolean, Real) -> Status;
pub type EnterInitializationMode = unsafe extern "C" fn(Component) -> Status;
pub type ExitInitializationMode = unsafe extern "C" fn(Component) -> Status;
pub type Terminate = unsafe extern "C" fn(Component) -> Status;
pub type Reset = unsafe extern "C" fn(Component) -> Status;
pub type GetReal = unsafe extern "C" fn(Component, *const ValueReference, usize, *mut Real) -> Status;
pub type GetInteger = unsafe extern "C" fn(Component, *const ValueReference, usize, *mut Integer) -> Status;
pub type GetBoolean = unsafe extern "C" fn(Component, *const ValueReference, usize, *mut Boolean) -> Status;
pub type GetString = unsafe extern "C" fn(Component, *const ValueReference, usize, *mut FmiString) -> Status;
pub type SetReal = unsafe extern "C" fn(Component, *const ValueReference, usize, *const Real) -> Status;
pub type SetInteger = unsafe extern "C" fn(Component, *const ValueReference, usize, *const Integer) -> Status;
pub type SetBoolean = unsafe extern "C" fn(Component, *const ValueReference, usize, *const Boolean) -> Status;
pub type SetString = unsafe extern "C" fn(Component, *const ValueReference, usize, *const FmiString) -> Status;
pub type SetRealInputDerivatives = unsafe extern "C" fn(Component, *const ValueReference, usize, *const Integer, *const Real) -> Status;
pub type GetRealOutputDerivatives = unsafe extern "C" fn(Component, *const ValueReference, usize, *const Integer, *mut Real) -> Status;
pub type DoStep = unsafe extern "C" fn(Component, Real, Real, Boolean) -> Status;
pub type GetRealStatus = unsafe extern "C" fn(Component, c_int, *mut Real) -> Status;
pub type GetBooleanStatus = unsafe extern "C" fn(Component, c_int, *mut Boolean) -> Status;

extern "C" {
    /// The variadic logger of `c/logger.c`; its `componentEnvironment` must
    /// be NULL or point at a [`crate::logging::Route`].
    pub fn fmi_import_logger(env: ComponentEnvironment, instance: FmiString, status: Status, category: FmiString, message: FmiString, ...);

    /// The C library's allocator, handed to FMUs as `allocateMemory` and `freeMemory`.
    pub fn calloc(count: usize, size: usize) -> *mut c_void;
    pub fn free(pointer: *mut c_void);
}
