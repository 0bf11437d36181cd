#![allow(non_snake_case)]

//! A raw FMI 2.0 host for tests: every function of the FMU's C API resolved by name from the
//! shared library (with the function-pointer types of `fmi2-sys`, the workspace's one
//! declaration of the API), and a logger that records each message with its status and category.

use std::ffi::{c_int, c_void, CStr};
use std::path::Path;
use std::sync::Mutex;

use fmi2_sys::*;

pub type Component = fmi2Component;
pub type Str = fmi2String;
pub type CallbackFunctions = fmi2CallbackFunctions;

extern "C" {
    /// The C logger of `c/logger.c`.
    fn fmu_tests_logger(env: *mut c_void, instance: Str, status: c_int, category: Str, message: Str, ...);
}

/// `fmi2EventInfo` of Model Exchange.
pub type EventInfo = fmi2EventInfo;

/// One message the FMU logged.
#[derive(Debug, Clone, PartialEq)]
pub struct LogEntry {
    pub instance: String,
    pub status: i32,
    pub category: String,
    pub message: String,
}

#[repr(C)]
struct LogEnvironment {
    record: unsafe extern "C" fn(*mut c_void, Str, c_int, Str, Str),
    context: *mut c_void,
}

/// Collects log messages; hand [`Log::callbacks`] to `fmi2Instantiate`.
pub struct Log {
    entries: Mutex<Vec<LogEntry>>,
    environment: LogEnvironment,
}

unsafe fn text(s: Str) -> String {
    if s.is_null() {
        String::new()
    } else {
        CStr::from_ptr(s).to_string_lossy().into_owned()
    }
}

unsafe extern "C" fn record(context: *mut c_void, instance: Str, status: c_int, category: Str, message: Str) {
    let log = &*(context as *const Log);
    log.entries.lock().unwrap().push(LogEntry {
        instance: text(instance),
        status,
        category: text(category),
        message: text(message),
    });
}

impl Log {
    pub fn new() -> Box<Log> {
        let mut log = Box::new(Log {
            entries: Mutex::new(Vec::new()),
            environment: LogEnvironment { record, context: std::ptr::null_mut() },
        });
        log.environment.context = &*log as *const Log as *mut c_void;
        log
    }

    pub fn callbacks(&self) -> CallbackFunctions {
        CallbackFunctions {
            logger: Some(fmu_tests_logger),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: &self.environment as *const LogEnvironment as *mut c_void,
        }
    }

    /// Removes and returns what was logged so far.
    pub fn take(&self) -> Vec<LogEntry> {
        std::mem::take(&mut *self.entries.lock().unwrap())
    }
}

macro_rules! fmi2_api {
    ($($name:ident: $ty:ident;)*) => {
        /// The FMI 2.0 functions of one shared library.
        #[allow(non_snake_case)]
        pub struct Api {
            _library: libloading::Library,
            $(pub $name: $ty,)*
        }

        impl Api {
            /// Loads the library and resolves every function; a missing one is an error naming it.
            pub fn load(path: &Path) -> Result<Api, String> {
                // SAFETY: loading runs the library's initialisers, which is what testing an FMU
                // binary means; each symbol is resolved with the standard's signature of its
                // name (the `fmi2...TYPE` of fmi2-sys), and the pointers live no longer than
                // the library, which the struct keeps.
                unsafe {
                    let library = libloading::Library::new(path).map_err(|e| format!("{}: {e}", path.display()))?;
                    $(let $name = *library
                        .get::<$ty>(concat!(stringify!($name), "\0").as_bytes())
                        .map_err(|e| format!("{}: {e}", stringify!($name)))?;)*
                    Ok(Api { _library: library, $($name,)* })
                }
            }
        }
    };
}

fmi2_api! {
    fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE;
    fmi2GetVersion: fmi2GetVersionTYPE;
    fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE;
    fmi2Instantiate: fmi2InstantiateTYPE;
    fmi2FreeInstance: fmi2FreeInstanceTYPE;
    fmi2SetupExperiment: fmi2SetupExperimentTYPE;
    fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE;
    fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE;
    fmi2Terminate: fmi2TerminateTYPE;
    fmi2Reset: fmi2ResetTYPE;
    fmi2GetReal: fmi2GetRealTYPE;
    fmi2GetInteger: fmi2GetIntegerTYPE;
    fmi2GetBoolean: fmi2GetBooleanTYPE;
    fmi2GetString: fmi2GetStringTYPE;
    fmi2SetReal: fmi2SetRealTYPE;
    fmi2SetInteger: fmi2SetIntegerTYPE;
    fmi2SetBoolean: fmi2SetBooleanTYPE;
    fmi2SetString: fmi2SetStringTYPE;
    fmi2GetFMUstate: fmi2GetFMUstateTYPE;
    fmi2SetFMUstate: fmi2SetFMUstateTYPE;
    fmi2FreeFMUstate: fmi2FreeFMUstateTYPE;
    fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE;
    fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE;
    fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE;
    fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE;
    fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE;
    fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE;
    fmi2DoStep: fmi2DoStepTYPE;
    fmi2CancelStep: fmi2CancelStepTYPE;
    fmi2GetStatus: fmi2GetStatusTYPE;
    fmi2GetRealStatus: fmi2GetRealStatusTYPE;
    fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE;
    fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE;
    fmi2GetStringStatus: fmi2GetStringStatusTYPE;
    fmi2EnterEventMode: fmi2EnterEventModeTYPE;
    fmi2NewDiscreteStates: fmi2NewDiscreteStatesTYPE;
    fmi2EnterContinuousTimeMode: fmi2EnterContinuousTimeModeTYPE;
    fmi2CompletedIntegratorStep: fmi2CompletedIntegratorStepTYPE;
    fmi2SetTime: fmi2SetTimeTYPE;
    fmi2SetContinuousStates: fmi2SetContinuousStatesTYPE;
    fmi2GetDerivatives: fmi2GetDerivativesTYPE;
    fmi2GetEventIndicators: fmi2GetEventIndicatorsTYPE;
    fmi2GetContinuousStates: fmi2GetContinuousStatesTYPE;
    fmi2GetNominalsOfContinuousStates: fmi2GetNominalsOfContinuousStatesTYPE;
}
