//! [`Instance`]: one Co-Simulation instance of an FMU, with the FMI 2.0
//! functions as typed methods that return `Result`.
//!
//! Every call goes through `Instance::call`, which makes the C call, drains
//! what the FMU logged meanwhile (see [`crate::logging`]) and turns the
//! status into `Ok` (`fmi2OK`, `fmi2Warning`) or [`Error::Fmu`] carrying the
//! messages. The instance keeps track of its phase in the state machine, so
//! that setting by name can be checked against the standard's rules and
//! `Drop` can terminate and free it correctly.

use std::ffi::{c_char, c_int, CString};
use std::ptr::NonNull;
use std::sync::atomic::Ordering;
use std::sync::Arc;

use crate::error::{Error, Status};
use crate::ffi;
use crate::fmu::{Fmu, Shared};
use crate::library::{c_text, Api};
use crate::logging::{Log, Route};
use crate::variable::{sealed::Sealed, Phase, Value, Var};

/// What the FMU holds pointers to for the instance's whole life: the
/// callbacks, the logger's route and the log it fills, the instance name.
struct Host {
    log: Log,
    route: Route,
    callbacks: ffi::CallbackFunctions,
    name: CString,
}

/// A Co-Simulation instance. Dropping it calls `fmi2Terminate` (if it is
/// initialized, not yet terminated and not failed) and `fmi2FreeInstance`.
pub struct Instance {
    component: ffi::Component,
    /// A `Box<Host>` turned into a pointer, so nothing Rust does to the
    /// instance moves or re-borrows it while the FMU holds pointers into it.
    host: NonNull<Host>,
    phase: Phase,
    /// The last call returned `fmi2Error`: only free or reset it then.
    failed: bool,
    shared: Arc<Shared>,
}

// SAFETY: FMI 2.0 lets an instance be used from any thread as long as calls
// on it do not overlap, which `&mut self` on every call guarantees; the log
// behind `host` is a mutex.
unsafe impl Send for Instance {}

impl std::fmt::Debug for Instance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance")
            .field("name", &self.name())
            .field("model", &self.shared.description.model_name)
            .field("phase", &self.phase)
            .field("failed", &self.failed)
            .finish()
    }
}

impl Instance {
    pub(crate) fn new(shared: Arc<Shared>, name: &str, logging_on: bool) -> Result<Instance, Error> {
        if shared.fatal.load(Ordering::SeqCst) {
            return Err(Error::AfterFatal { function: "fmi2Instantiate", instance: name.to_owned() });
        }
        let c_name = CString::new(name).map_err(|_| Error::NulInString { what: format!("instance name {name:?}") })?;
        let host = NonNull::from(Box::leak(Box::new(Host {
            log: Log::new(name),
            route: Log::route_to(std::ptr::null()),
            callbacks: ffi::CallbackFunctions {
                logger: Some(ffi::fmi_import_logger),
                allocate_memory: Some(ffi::calloc),
                free_memory: Some(ffi::free),
                step_finished: None,
                component_environment: std::ptr::null_mut(),
            },
            name: c_name,
        })));
        // SAFETY: `host` is a fresh allocation no one else points into yet.
        // The route and callbacks point into it; it stays put until `Drop`.
        let component = unsafe {
            let h = host.as_ptr();
            (*h).route = Log::route_to(std::ptr::addr_of!((*h).log));
            (*h).callbacks.component_environment = std::ptr::addr_of_mut!((*h).route).cast();
            (shared.api.instantiate)(
                (*h).name.as_ptr(),
                ffi::CO_SIMULATION,
                shared.guid.as_ptr(),
                shared.resource_uri.as_ptr(),
                std::ptr::addr_of!((*h).callbacks),
                0, // not visible: no user interaction
                c_int::from(logging_on),
            )
        };
        // SAFETY: still ours; the FMU calls the logger only inside calls.
        let log = unsafe { &host.as_ref().log };
        if component.is_null() {
            let messages = log.drain("fmi2Instantiate", Status::Error);
            // SAFETY: instantiation failed, so the FMU keeps no pointer into `host`.
            drop(unsafe { Box::from_raw(host.as_ptr()) });
            return Err(Error::Instantiation {
                instance: name.to_owned(),
                model: shared.description.model_name.clone(),
                messages,
            });
        }
        log.drain("fmi2Instantiate", Status::Ok);
        Ok(Instance { component, host, phase: Phase::Instantiated, failed: false, shared })
    }

    /// The instance name given to `fmi2Instantiate`.
    pub fn name(&self) -> &str {
        &self.log().instance
    }

    /// The FMU this is an instance of.
    pub fn fmu(&self) -> Fmu {
        Fmu { shared: self.shared.clone() }
    }

    /// Where the instance is in the Co-Simulation state machine.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    fn log(&self) -> &Log {
        // SAFETY: `host` lives as long as `self`; only shared access.
        unsafe { &self.host.as_ref().log }
    }

    /// Makes one FMI call and maps its status. The common case — no earlier fatal status,
    /// nothing logged before or during the call, `fmi2OK` — is three loads and a comparison
    /// around the call; everything else goes through [`Instance::finish_call`].
    #[inline(always)] // the hot path of every host loop
    fn call(&mut self, function: &'static str, c_call: impl FnOnce(&Api, ffi::Component) -> c_int) -> Result<Status, Error> {
        if self.shared.fatal.load(Ordering::SeqCst) {
            return Err(Error::AfterFatal { function, instance: self.name().to_owned() });
        }
        // Anything logged outside a call (by a thread of the FMU) goes out first.
        if self.log().pending() {
            self.log().drain("between calls", Status::Ok);
        }
        let code = c_call(&self.shared.api, self.component);
        if code == ffi::OK && !self.log().pending() {
            return Ok(Status::Ok);
        }
        self.finish_call(function, code)
    }

    /// The status of a call that logged something or did not return `fmi2OK`: its messages
    /// drained, an error made of them.
    #[cold]
    fn finish_call(&mut self, function: &'static str, code: c_int) -> Result<Status, Error> {
        let status = Status::from_code(code);
        let messages = self.log().drain(function, status);
        match status {
            Status::Ok | Status::Warning => Ok(status),
            Status::Discard | Status::Pending => Err(self.fmu_error(function, status, messages)),
            Status::Error | Status::Invalid(_) => {
                self.failed = true;
                Err(self.fmu_error(function, status, messages))
            }
            Status::Fatal => {
                self.shared.fatal.store(true, Ordering::SeqCst);
                Err(self.fmu_error(function, status, messages))
            }
        }
    }

    fn fmu_error(&self, function: &'static str, status: Status, messages: Vec<crate::Message>) -> Error {
        Error::Fmu { function, status, instance: self.name().to_owned(), messages }
    }

    /// `fmi2SetDebugLogging`: turns debug logging on or off, for the given
    /// categories or (empty slice) for all.
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> Result<(), Error> {
        let categories = c_strings(categories, "a log category")?;
        let pointers: Vec<*const c_char> = categories.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: the live component of this instance and `pointers.len()` NUL-terminated strings, kept alive by `categories` across the call.
        self.call("fmi2SetDebugLogging", |api, c| unsafe {
            (api.set_debug_logging)(c, c_int::from(logging_on), pointers.len(), pointers.as_ptr())
        })?;
        Ok(())
    }

    /// `fmi2SetupExperiment`. `None` leaves the tolerance or stop time undefined.
    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Result<(), Error> {
        // SAFETY: the live component of this instance; the other arguments are plain values.
        self.call("fmi2SetupExperiment", |api, c| unsafe {
            (api.setup_experiment)(
                c,
                c_int::from(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                c_int::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        })?;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), Error> {
        // SAFETY: the live component of this instance; the other arguments are plain values.
        self.call("fmi2EnterInitializationMode", |api, c| unsafe { (api.enter_initialization_mode)(c) })?;
        self.phase = Phase::Initialization;
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), Error> {
        // SAFETY: the live component of this instance; the other arguments are plain values.
        self.call("fmi2ExitInitializationMode", |api, c| unsafe { (api.exit_initialization_mode)(c) })?;
        self.phase = Phase::Stepping;
        Ok(())
    }

    pub fn terminate(&mut self) -> Result<(), Error> {
        // SAFETY: the live component of this instance; the other arguments are plain values.
        self.call("fmi2Terminate", |api, c| unsafe { (api.terminate)(c) })?;
        self.phase = Phase::Terminated;
        Ok(())
    }

    /// `fmi2Reset`: back to the state right after instantiation.
    pub fn reset(&mut self) -> Result<(), Error> {
        // SAFETY: the live component of this instance; the other arguments are plain values.
        self.call("fmi2Reset", |api, c| unsafe { (api.reset)(c) })?;
        self.phase = Phase::Instantiated;
        self.failed = false;
        Ok(())
    }

    /// `fmi2DoStep` from `current_communication_point` over `step`. The
    /// importer never rolls back, so `noSetFMUStatePriorToCurrentPoint` is
    /// true. An `fmi2Discard` is an [`Error::Fmu`] whose status says so;
    /// [`Instance::last_successful_time`] then says how far the FMU got.
    #[inline(always)]
    pub fn do_step(&mut self, current_communication_point: f64, step: f64) -> Result<(), Error> {
        // SAFETY: the live component of this instance; the other arguments are plain values.
        self.call("fmi2DoStep", |api, c| unsafe { (api.do_step)(c, current_communication_point, step, ffi::TRUE) })?;
        Ok(())
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
    pub fn last_successful_time(&mut self) -> Result<f64, Error> {
        let mut time = f64::NAN;
        // SAFETY: the live component of this instance and a pointer to a local the FMU writes one value to.
        self.call("fmi2GetRealStatus", |api, c| unsafe { (api.get_real_status)(c, ffi::LAST_SUCCESSFUL_TIME, &mut time) })?;
        Ok(time)
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`: whether the FMU asks to end
    /// the simulation (after a step returned `fmi2Discard`).
    pub fn terminate_requested(&mut self) -> Result<bool, Error> {
        let mut terminated = 0;
        // SAFETY: the live component of this instance and a pointer to a local the FMU writes one value to.
        self.call("fmi2GetBooleanStatus", |api, c| unsafe { (api.get_boolean_status)(c, ffi::TERMINATED, &mut terminated) })?;
        Ok(terminated != 0)
    }

    // Access by value reference: the C API, one slice of references and one of values.

    #[inline(always)]
    pub fn get_real(&mut self, value_references: &[u32], values: &mut [f64]) -> Result<(), Error> {
        same_length("fmi2GetReal", value_references, values.len())?;
        // SAFETY: the live component of this instance; both arrays hold `value_references.len()` elements (checked above or allocated so), as FMI 2.0 requires of `nvr`.
        self.call("fmi2GetReal", |api, c| unsafe {
            (api.get_real)(c, value_references.as_ptr(), value_references.len(), values.as_mut_ptr())
        })?;
        Ok(())
    }

    #[inline(always)]
    pub fn set_real(&mut self, value_references: &[u32], values: &[f64]) -> Result<(), Error> {
        same_length("fmi2SetReal", value_references, values.len())?;
        // SAFETY: the live component of this instance; both arrays hold `value_references.len()` elements (checked above or allocated so), as FMI 2.0 requires of `nvr`.
        self.call("fmi2SetReal", |api, c| unsafe {
            (api.set_real)(c, value_references.as_ptr(), value_references.len(), values.as_ptr())
        })?;
        Ok(())
    }

    /// `fmi2SetRealInputDerivatives`: the `orders[i]`-th time derivatives of Real inputs at
    /// the current communication point, for the coming step (the FMU declares
    /// `canInterpolateInputs="true"` when it uses them).
    pub fn set_real_input_derivatives(&mut self, value_references: &[u32], orders: &[i32], values: &[f64]) -> Result<(), Error> {
        same_length("fmi2SetRealInputDerivatives", value_references, values.len())?;
        same_length("fmi2SetRealInputDerivatives", value_references, orders.len())?;
        self.call("fmi2SetRealInputDerivatives", |api, c| {
            // SAFETY: three arrays of the length passed, alive for the call.
            unsafe {
                (api.set_real_input_derivatives)(c, value_references.as_ptr(), value_references.len(), orders.as_ptr(), values.as_ptr())
            }
        })?;
        Ok(())
    }

    /// `fmi2GetRealOutputDerivatives`: the `orders[i]`-th time derivatives of Real outputs at
    /// the FMU's current time (up to the FMU's `maxOutputDerivativeOrder`).
    pub fn get_real_output_derivatives(&mut self, value_references: &[u32], orders: &[i32], values: &mut [f64]) -> Result<(), Error> {
        same_length("fmi2GetRealOutputDerivatives", value_references, values.len())?;
        same_length("fmi2GetRealOutputDerivatives", value_references, orders.len())?;
        self.call("fmi2GetRealOutputDerivatives", |api, c| {
            // SAFETY: three arrays of the length passed, alive for the call; the FMU writes only
            // `values`.
            unsafe {
                (api.get_real_output_derivatives)(c, value_references.as_ptr(), value_references.len(), orders.as_ptr(), values.as_mut_ptr())
            }
        })?;
        Ok(())
    }

    /// Integer and Enumeration variables.
    pub fn get_integer(&mut self, value_references: &[u32], values: &mut [i32]) -> Result<(), Error> {
        same_length("fmi2GetInteger", value_references, values.len())?;
        // SAFETY: the live component of this instance; both arrays hold `value_references.len()` elements (checked above or allocated so), as FMI 2.0 requires of `nvr`.
        self.call("fmi2GetInteger", |api, c| unsafe {
            (api.get_integer)(c, value_references.as_ptr(), value_references.len(), values.as_mut_ptr())
        })?;
        Ok(())
    }

    pub fn set_integer(&mut self, value_references: &[u32], values: &[i32]) -> Result<(), Error> {
        same_length("fmi2SetInteger", value_references, values.len())?;
        // SAFETY: the live component of this instance; both arrays hold `value_references.len()` elements (checked above or allocated so), as FMI 2.0 requires of `nvr`.
        self.call("fmi2SetInteger", |api, c| unsafe {
            (api.set_integer)(c, value_references.as_ptr(), value_references.len(), values.as_ptr())
        })?;
        Ok(())
    }

    pub fn get_boolean(&mut self, value_references: &[u32], values: &mut [bool]) -> Result<(), Error> {
        same_length("fmi2GetBoolean", value_references, values.len())?;
        let mut raw = vec![0 as ffi::Boolean; values.len()];
        // SAFETY: the live component of this instance; both arrays hold `value_references.len()` elements (checked above or allocated so), as FMI 2.0 requires of `nvr`.
        self.call("fmi2GetBoolean", |api, c| unsafe {
            (api.get_boolean)(c, value_references.as_ptr(), value_references.len(), raw.as_mut_ptr())
        })?;
        for (value, raw) in values.iter_mut().zip(raw) {
            *value = raw != 0;
        }
        Ok(())
    }

    pub fn set_boolean(&mut self, value_references: &[u32], values: &[bool]) -> Result<(), Error> {
        same_length("fmi2SetBoolean", value_references, values.len())?;
        let raw: Vec<ffi::Boolean> = values.iter().map(|&v| ffi::Boolean::from(v)).collect();
        // SAFETY: the live component of this instance; both arrays hold `value_references.len()` elements (checked above or allocated so), as FMI 2.0 requires of `nvr`.
        self.call("fmi2SetBoolean", |api, c| unsafe {
            (api.set_boolean)(c, value_references.as_ptr(), value_references.len(), raw.as_ptr())
        })?;
        Ok(())
    }

    /// The strings are copied out at once (the FMU's pointers are valid only
    /// until its next call); a NULL from the FMU becomes an empty string.
    pub fn get_string(&mut self, value_references: &[u32]) -> Result<Vec<String>, Error> {
        let mut raw: Vec<ffi::FmiString> = vec![std::ptr::null(); value_references.len()];
        // SAFETY: the live component of this instance; both arrays hold `value_references.len()` elements (checked above or allocated so), as FMI 2.0 requires of `nvr`.
        self.call("fmi2GetString", |api, c| unsafe {
            (api.get_string)(c, value_references.as_ptr(), value_references.len(), raw.as_mut_ptr())
        })?;
        // SAFETY: the FMU returned NUL-terminated strings (or NULL), valid until its next call.
        Ok(raw.into_iter().map(|s| unsafe { c_text(s) }.unwrap_or_default()).collect())
    }

    pub fn set_string(&mut self, value_references: &[u32], values: &[&str]) -> Result<(), Error> {
        same_length("fmi2SetString", value_references, values.len())?;
        let strings = c_strings(values, "a string value")?;
        let pointers: Vec<ffi::FmiString> = strings.iter().map(|s| s.as_ptr()).collect();
        // SAFETY: the live component of this instance; both arrays hold `value_references.len()` elements (checked above or allocated so), as FMI 2.0 requires of `nvr`.
        self.call("fmi2SetString", |api, c| unsafe {
            (api.set_string)(c, value_references.as_ptr(), value_references.len(), pointers.as_ptr())
        })?;
        Ok(())
    }

    // Access through variables resolved once with `Fmu::var`.

    /// The value of a variable resolved with [`Fmu::var`].
    pub fn get<T: Value>(&mut self, var: Var<T>) -> Result<T, Error> {
        T::get_one(self, var.value_reference())
    }

    /// Sets a variable resolved with [`Fmu::var`], after checking that its
    /// causality, variability and `initial` allow it in the instance's phase.
    pub fn set<T: Value>(&mut self, var: Var<T>, value: T) -> Result<(), Error> {
        if let Err(allowed) = var.check_settable(self.phase) {
            return Err(Error::NotSettable {
                name: self.shared.name_at(var.index(), var.value_reference()),
                causality: var.causality(),
                variability: var.variability(),
                allowed,
            });
        }
        T::set_one(self, var.value_reference(), value)
    }

    // Access by name: looks the variable up, checks its type (and for setting, causality).

    pub fn get_by_name<T: Value>(&mut self, name: &str) -> Result<T, Error> {
        let var = self.shared.var::<T>(name)?;
        self.get(var)
    }

    pub fn set_by_name<T: Value>(&mut self, name: &str, value: T) -> Result<(), Error> {
        let var = self.shared.var::<T>(name)?;
        self.set(var, value)
    }

    pub fn get_real_by_name(&mut self, name: &str) -> Result<f64, Error> {
        self.get_by_name(name)
    }
    pub fn set_real_by_name(&mut self, name: &str, value: f64) -> Result<(), Error> {
        self.set_by_name(name, value)
    }
    pub fn get_integer_by_name(&mut self, name: &str) -> Result<i32, Error> {
        self.get_by_name(name)
    }
    pub fn set_integer_by_name(&mut self, name: &str, value: i32) -> Result<(), Error> {
        self.set_by_name(name, value)
    }
    pub fn get_boolean_by_name(&mut self, name: &str) -> Result<bool, Error> {
        self.get_by_name(name)
    }
    pub fn set_boolean_by_name(&mut self, name: &str, value: bool) -> Result<(), Error> {
        self.set_by_name(name, value)
    }
    pub fn get_string_by_name(&mut self, name: &str) -> Result<String, Error> {
        self.get_by_name(name)
    }
    pub fn set_string_by_name(&mut self, name: &str, value: &str) -> Result<(), Error> {
        self.set_by_name(name, value.to_owned())
    }
}

impl Sealed for f64 {
    fn get_one(instance: &mut Instance, value_reference: u32) -> Result<f64, Error> {
        let mut value = [0.0];
        instance.get_real(&[value_reference], &mut value)?;
        Ok(value[0])
    }
    fn set_one(instance: &mut Instance, value_reference: u32, value: f64) -> Result<(), Error> {
        instance.set_real(&[value_reference], &[value])
    }
}

impl Sealed for i32 {
    fn get_one(instance: &mut Instance, value_reference: u32) -> Result<i32, Error> {
        let mut value = [0];
        instance.get_integer(&[value_reference], &mut value)?;
        Ok(value[0])
    }
    fn set_one(instance: &mut Instance, value_reference: u32, value: i32) -> Result<(), Error> {
        instance.set_integer(&[value_reference], &[value])
    }
}

impl Sealed for bool {
    fn get_one(instance: &mut Instance, value_reference: u32) -> Result<bool, Error> {
        let mut value = [false];
        instance.get_boolean(&[value_reference], &mut value)?;
        Ok(value[0])
    }
    fn set_one(instance: &mut Instance, value_reference: u32, value: bool) -> Result<(), Error> {
        instance.set_boolean(&[value_reference], &[value])
    }
}

impl Sealed for String {
    fn get_one(instance: &mut Instance, value_reference: u32) -> Result<String, Error> {
        Ok(instance.get_string(&[value_reference])?.pop().unwrap_or_default())
    }
    fn set_one(instance: &mut Instance, value_reference: u32, value: String) -> Result<(), Error> {
        instance.set_string(&[value_reference], &[&value])
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        if self.shared.fatal.load(Ordering::SeqCst) {
            // FMI 2.0 allows no call after fmi2Fatal, not even fmi2FreeInstance. The host
            // data stays allocated too: the FMU may still hold pointers into it.
            log::warn!("{}: not freed, because a call on its FMU returned fmi2Fatal", self.name());
            return;
        }
        if self.phase == Phase::Stepping && !self.failed {
            // Errors are logged by `call`; the instance is freed regardless.
            let _ = self.terminate();
        }
        // SAFETY: a live component of this library, freed once.
        unsafe { (self.shared.api.free_instance)(self.component) };
        self.log().drain("fmi2FreeInstance", Status::Ok);
        // SAFETY: the FMU has let go of every pointer into `host`.
        drop(unsafe { Box::from_raw(self.host.as_ptr()) });
    }
}

fn same_length(function: &'static str, value_references: &[u32], values: usize) -> Result<(), Error> {
    if value_references.len() == values {
        Ok(())
    } else {
        Err(Error::LengthMismatch { function, value_references: value_references.len(), values })
    }
}

fn c_strings(texts: &[&str], what: &str) -> Result<Vec<CString>, Error> {
    texts
        .iter()
        .map(|t| CString::new(*t).map_err(|_| Error::NulInString { what: format!("{what} {t:?}") }))
        .collect()
}
