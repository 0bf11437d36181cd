//! Loading an FMU's shared library and resolving its FMI 2.0 functions.
//!
//! [`Api`] owns the loaded library and one function pointer per FMI
//! function the importer calls; it is built whole or not at all, so the rest
//! of the crate never meets a missing symbol at call time.

use std::ffi::CStr;
use std::path::Path;

use crate::error::Error;
use crate::ffi;

macro_rules! api {
    ($($field:ident: $ty:ident = $symbol:literal,)*) => {
        /// The FMI 2.0 common and Co-Simulation functions of one loaded library.
        pub(crate) struct Api {
            $(pub $field: ffi::$ty,)*
            /// Last, so it is unloaded after the pointers into it are gone.
            _library: libloading::Library,
        }

        impl Api {
            /// Resolves every function; `Err(symbol)` names the first missing one.
            ///
            /// # Safety
            /// The library must export these symbols with the FMI 2.0 signatures.
            unsafe fn resolve(library: libloading::Library) -> Result<Api, &'static str> {
                $(
                    let $field: ffi::$ty = *library
                        .get::<ffi::$ty>(concat!($symbol, "\0").as_bytes())
                        .map_err(|_| $symbol)?;
                )*
                Ok(Api { $($field,)* _library: library })
            }
        }
    };
}

api! {
    get_types_platform: GetTypesPlatform = "fmi2GetTypesPlatform",
    get_version: GetVersion = "fmi2GetVersion",
    set_debug_logging: SetDebugLogging = "fmi2SetDebugLogging",
    instantiate: Instantiate = "fmi2Instantiate",
    free_instance: FreeInstance = "fmi2FreeInstance",
    setup_experiment: SetupExperiment = "fmi2SetupExperiment",
    enter_initialization_mode: EnterInitializationMode = "fmi2EnterInitializationMode",
    exit_initialization_mode: ExitInitializationMode = "fmi2ExitInitializationMode",
    terminate: Terminate = "fmi2Terminate",
    reset: Reset = "fmi2Reset",
    get_real: GetReal = "fmi2GetReal",
    get_integer: GetInteger = "fmi2GetInteger",
    get_boolean: GetBoolean = "fmi2GetBoolean",
    get_string: GetString = "fmi2GetString",
    set_real: SetReal = "fmi2SetReal",
    set_integer: SetInteger = "fmi2SetInteger",
    set_boolean: SetBoolean = "fmi2SetBoolean",
    set_string: SetString = "fmi2SetString",
    set_real_input_derivatives: SetRealInputDerivatives = "fmi2SetRealInputDerivatives",
    get_real_output_derivatives: GetRealOutputDerivatives = "fmi2GetRealOutputDerivatives",
    do_step: DoStep = "fmi2DoStep",
    get_real_status: GetRealStatus = "fmi2GetRealStatus",
    get_boolean_status: GetBooleanStatus = "fmi2GetBooleanStatus",
}

impl Api {
    /// Loads `root/library` and checks that it is an FMI 2.0 binary for
    /// the "default" types platform. `fmu` names the FMU in errors.
    pub(crate) fn load(fmu: &Path, root: &Path, library: &Path) -> Result<Api, Error> {
        let full = root.join(library);
        // SAFETY: loading runs the library's initialisers; that is what
        // opening an FMU means, and the caller chose to trust this one.
        let loaded = unsafe { libloading::Library::new(&full) }.map_err(|source| Error::LoadLibrary {
            path: fmu.to_owned(),
            library: library.to_owned(),
            source,
        })?;
        // SAFETY: FMI 2.0 fixes the signature of every symbol of these names.
        let api = unsafe { Api::resolve(loaded) }.map_err(|symbol| Error::MissingSymbol {
            path: fmu.to_owned(),
            library: library.to_owned(),
            symbol,
        })?;
        let incompatible = |what: String| Error::Incompatible { path: fmu.to_owned(), library: library.to_owned(), what };
        // SAFETY: both functions take no arguments and return a static C string (or, if broken, NULL).
        let (platform, version) = unsafe { (c_text((api.get_types_platform)()), c_text((api.get_version)())) };
        if platform.as_deref() != Some("default") {
            return Err(incompatible(format!(
                "fmi2GetTypesPlatform returned {}, but this importer uses the \"default\" platform types",
                quoted(&platform)
            )));
        }
        if !version.as_deref().is_some_and(|v| v.starts_with("2.")) {
            return Err(incompatible(format!("fmi2GetVersion returned {}, not an FMI 2.x version", quoted(&version))));
        }
        Ok(api)
    }
}

/// A C string returned by the FMU, or `None` for NULL.
///
/// # Safety
/// `text` is NULL or points at a NUL-terminated string.
pub(crate) unsafe fn c_text(text: *const std::ffi::c_char) -> Option<String> {
    (!text.is_null()).then(|| CStr::from_ptr(text).to_string_lossy().into_owned())
}

fn quoted(text: &Option<String>) -> String {
    match text {
        Some(text) => format!("\"{text}\""),
        None => "NULL".to_owned(),
    }
}
