#![allow(non_snake_case)]

//! A raw FMI 2.0 host for tests: every function of the FMU's C API resolved by name from the
//! shared library, and a logger that records each message with its status and category.

use std::ffi::{c_char, c_int, c_uint, c_void, CStr};
use std::path::Path;
use std::sync::Mutex;

pub type Component = *mut c_void;
pub type Str = *const c_char;

#[repr(C)]
pub struct CallbackFunctions {
    pub logger: Option<unsafe extern "C" fn(*mut c_void, Str, c_int, Str, Str, ...)>,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    pub component_environment: *mut c_void,
}

extern "C" {
    /// The C logger of `c/logger.c`.
    fn fmu_tests_logger(env: *mut c_void, instance: Str, status: c_int, category: Str, message: Str, ...);
}

/// `fmi2EventInfo` of Model Exchange.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EventInfo {
    pub new_discrete_states_needed: c_int,
    pub terminate_simulation: c_int,
    pub nominals_of_continuous_states_changed: c_int,
    pub values_of_continuous_states_changed: c_int,
    pub next_event_time_defined: c_int,
    pub next_event_time: f64,
}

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
    ($($name:ident: fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// The FMI 2.0 functions of one shared library.
        #[allow(non_snake_case)]
        pub struct Api {
            _library: libloading::Library,
            $(pub $name: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)*
        }

        impl Api {
            /// Loads the library and resolves every function; a missing one is an error naming it.
            pub fn load(path: &Path) -> Result<Api, String> {
                unsafe {
                    let library = libloading::Library::new(path).map_err(|e| format!("{}: {e}", path.display()))?;
                    $(let $name = *library
                        .get::<unsafe extern "C" fn($($arg),*) $(-> $ret)?>(concat!(stringify!($name), "\0").as_bytes())
                        .map_err(|e| format!("{}: {e}", stringify!($name)))?;)*
                    Ok(Api { _library: library, $($name,)* })
                }
            }
        }
    };
}

type Vr = *const c_uint;

fmi2_api! {
    fmi2GetTypesPlatform: fn() -> Str;
    fmi2GetVersion: fn() -> Str;
    fmi2SetDebugLogging: fn(Component, c_int, usize, *const Str) -> c_int;
    fmi2Instantiate: fn(Str, c_int, Str, Str, *const CallbackFunctions, c_int, c_int) -> Component;
    fmi2FreeInstance: fn(Component);
    fmi2SetupExperiment: fn(Component, c_int, f64, f64, c_int, f64) -> c_int;
    fmi2EnterInitializationMode: fn(Component) -> c_int;
    fmi2ExitInitializationMode: fn(Component) -> c_int;
    fmi2Terminate: fn(Component) -> c_int;
    fmi2Reset: fn(Component) -> c_int;
    fmi2GetReal: fn(Component, Vr, usize, *mut f64) -> c_int;
    fmi2GetInteger: fn(Component, Vr, usize, *mut c_int) -> c_int;
    fmi2GetBoolean: fn(Component, Vr, usize, *mut c_int) -> c_int;
    fmi2GetString: fn(Component, Vr, usize, *mut Str) -> c_int;
    fmi2SetReal: fn(Component, Vr, usize, *const f64) -> c_int;
    fmi2SetInteger: fn(Component, Vr, usize, *const c_int) -> c_int;
    fmi2SetBoolean: fn(Component, Vr, usize, *const c_int) -> c_int;
    fmi2SetString: fn(Component, Vr, usize, *const Str) -> c_int;
    fmi2GetFMUstate: fn(Component, *mut *mut c_void) -> c_int;
    fmi2SetFMUstate: fn(Component, *mut c_void) -> c_int;
    fmi2FreeFMUstate: fn(Component, *mut *mut c_void) -> c_int;
    fmi2SerializedFMUstateSize: fn(Component, *mut c_void, *mut usize) -> c_int;
    fmi2SerializeFMUstate: fn(Component, *mut c_void, *mut c_char, usize) -> c_int;
    fmi2DeSerializeFMUstate: fn(Component, *const c_char, usize, *mut *mut c_void) -> c_int;
    fmi2GetDirectionalDerivative: fn(Component, Vr, usize, Vr, usize, *const f64, *mut f64) -> c_int;
    fmi2SetRealInputDerivatives: fn(Component, Vr, usize, *const c_int, *const f64) -> c_int;
    fmi2GetRealOutputDerivatives: fn(Component, Vr, usize, *const c_int, *mut f64) -> c_int;
    fmi2DoStep: fn(Component, f64, f64, c_int) -> c_int;
    fmi2CancelStep: fn(Component) -> c_int;
    fmi2GetStatus: fn(Component, c_int, *mut c_int) -> c_int;
    fmi2GetRealStatus: fn(Component, c_int, *mut f64) -> c_int;
    fmi2GetIntegerStatus: fn(Component, c_int, *mut c_int) -> c_int;
    fmi2GetBooleanStatus: fn(Component, c_int, *mut c_int) -> c_int;
    fmi2GetStringStatus: fn(Component, c_int, *mut Str) -> c_int;
    fmi2EnterEventMode: fn(Component) -> c_int;
    fmi2NewDiscreteStates: fn(Component, *mut EventInfo) -> c_int;
    fmi2EnterContinuousTimeMode: fn(Component) -> c_int;
    fmi2CompletedIntegratorStep: fn(Component, c_int, *mut c_int, *mut c_int) -> c_int;
    fmi2SetTime: fn(Component, f64) -> c_int;
    fmi2SetContinuousStates: fn(Component, *const f64, usize) -> c_int;
    fmi2GetDerivatives: fn(Component, *mut f64, usize) -> c_int;
    fmi2GetEventIndicators: fn(Component, *mut f64, usize) -> c_int;
    fmi2GetContinuousStates: fn(Component, *mut f64, usize) -> c_int;
    fmi2GetNominalsOfContinuousStates: fn(Component, *mut f64, usize) -> c_int;
}
