#![allow(non_snake_case)]

//! The FMI 2.0 functions the fuzzer drives, each resolved by name from the shared library if
//! present: the common and co-simulation functions every FMU of the project exports, and the
//! Model Exchange, FMU-state and derivative functions that it may or may not export. A missing
//! function is simply not called; [`Symbols::missing`] lists them for the report.

use std::ffi::{c_char, c_int, c_uint, c_void};
use std::path::Path;

use crate::host::{CallbackFunctions, Component, Str};

type Vr = *const c_uint;

/// `fmi2EventInfo` (FMI 2.0, section 3.2.2).
#[repr(C)]
#[derive(Debug, Default, Clone, Copy)]
pub struct EventInfo {
    pub new_discrete_states_needed: c_int,
    pub terminate_simulation: c_int,
    pub nominals_of_continuous_states_changed: c_int,
    pub values_of_continuous_states_changed: c_int,
    pub next_event_time_defined: c_int,
    pub next_event_time: f64,
}

macro_rules! symbols {
    ($($name:ident: fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// Every function the fuzzer knows, `None` where the library lacks it.
        pub struct Symbols {
            _library: libloading::Library,
            $(pub $name: Option<unsafe extern "C" fn($($arg),*) $(-> $ret)?>,)*
        }

        impl Symbols {
            pub fn load(path: &Path) -> Result<Symbols, String> {
                // SAFETY: loading a library runs its initializers; the project's FMUs have
                // none beyond Rust's. Each symbol is read with the signature FMI 2.0 gives it.
                unsafe {
                    let library = libloading::Library::new(path).map_err(|e| format!("{}: {e}", path.display()))?;
                    $(let $name = library
                        .get::<unsafe extern "C" fn($($arg),*) $(-> $ret)?>(concat!(stringify!($name), "\0").as_bytes())
                        .ok()
                        .map(|s| *s);)*
                    Ok(Symbols { _library: library, $($name,)* })
                }
            }

            /// The names of the functions the library does not export.
            pub fn missing(&self) -> Vec<&'static str> {
                let mut names = Vec::new();
                $(if self.$name.is_none() { names.push(stringify!($name)); })*
                names
            }
        }
    };
}

symbols! {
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
