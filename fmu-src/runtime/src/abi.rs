//! The FMI 2.0 C ABI over [`Slave`], for any model: an instance is a [`Slave`] of a
//! [`BoxedModel`], so this module, and all it calls, is compiled once, here, whatever the model.
//!
//! [`export_fmi2!`](crate::export_fmi2) expands, in a model's `cdylib`, to one
//! `#[no_mangle] extern "C"` function per FMI 2.0 common, co-simulation and model-exchange
//! function, each calling the function of the same name here; `fmi2Instantiate` passes the
//! model type's [`Factory`], and the model's equations are reached through the box's vtable.
//! These functions own the C side of every call: the component pointer is checked against the
//! registry of live instances (so a NULL, freed or foreign pointer gets `fmi2Error` instead of
//! undefined behaviour), NULL arrays and strings are rejected, and the body runs under
//! `catch_unwind`, so no panic ever crosses into the host.
//!
//! An `fmi2Component` is the address of the instance's slot in `registry`, not of the
//! instance: the check reads one slot of a static table with one atomic load and takes no lock,
//! so calls on different instances from different threads never contend. Only `instantiate`
//! and `free_instance` write the registry. The design and its limits are in `registry`'s
//! documentation. Code here reaches an instance only through `with_slave` (never by casting
//! the component).
//!
//! # Safety
//! Every function here is `unsafe`: the host must pass arrays at least `n` elements long where
//! it passes `n`, and strings that are NUL-terminated. That is the FMI 2.0 contract, and it is
//! the one thing a C callee cannot check.

// The contract of every function is the one in the module doc above ("Safety").
#![allow(clippy::missing_safety_doc)]

use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::ffi::*;
use crate::fmu_state;
use crate::logging::LogSink;
use crate::model::{BoxedModel, Factory, Model};
use crate::registry;
use crate::slave::{FmiResult, Slave};
use crate::state_machine::{Call, Interface};

mod model_exchange;
pub use model_exchange::*;

/// An FMU instance as the C ABI holds it.
pub type Instance = Slave<BoxedModel>;

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "panic".to_owned()
    }
}

#[inline]
fn status_of(result: FmiResult) -> fmi2Status {
    match result {
        Ok(()) => Status::Ok as fmi2Status,
        Err(e) => e.status as fmi2Status,
    }
}

/// Runs `body` on the instance behind `c`, with every C-side check and no unwinding out.
unsafe fn with_slave(c: fmi2Component, call: Call, body: impl FnOnce(&mut Instance) -> FmiResult) -> fmi2Status {
    let Some(slave) = registry::lookup::<Instance>(c) else {
        // No instance, so no logger to tell: the status is all the host gets.
        return Status::Error as fmi2Status;
    };
    // SAFETY: the registry vouches that `slave` is a live instance of this model, and FMI 2.0
    // makes the host serialise calls on one instance, so this is the only reference to it.
    let slave = &mut *slave;
    if slave.state() == crate::state_machine::State::Fatal {
        let _ = catch_unwind(AssertUnwindSafe(|| slave.still_fatal(call)));
        return Status::Fatal as fmi2Status;
    }
    match catch_unwind(AssertUnwindSafe(|| body(&mut *slave))) {
        Ok(result) => status_of(result),
        Err(payload) => {
            let text = panic_text(payload.as_ref());
            let _ = catch_unwind(AssertUnwindSafe(|| slave.enter_fatal(call, &text)));
            Status::Fatal as fmi2Status
        }
    }
}

/// A slice from a C array, or an error naming the NULL argument.
unsafe fn slice<'a, T>(slave: &mut Instance, call: Call, what: &str, ptr: *const T, n: usize) -> FmiResult<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if ptr.is_null() {
        Err(slave.reject(call, format!("{what} is NULL but {n} elements were passed")))
    } else {
        Ok(std::slice::from_raw_parts(ptr, n))
    }
}

unsafe fn slice_mut<'a, T>(slave: &mut Instance, call: Call, what: &str, ptr: *mut T, n: usize) -> FmiResult<&'a mut [T]> {
    if n == 0 {
        Ok(&mut [])
    } else if ptr.is_null() {
        Err(slave.reject(call, format!("{what} is NULL but {n} elements were requested")))
    } else {
        Ok(std::slice::from_raw_parts_mut(ptr, n))
    }
}

/// The host's logger as a [`LogSink`].
struct HostLogger {
    logger: unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...),
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
}

// SAFETY: the logger is a plain C function, and the host's environment pointer is only ever
// handed back to that logger, never dereferenced here; FMI 2.0 lets the FMU call the logger
// from the thread of whichever call it is serving.
unsafe impl Send for HostLogger {}

impl HostLogger {
    fn send(&self, status: Status, category: &str, message: &str) {
        let category = CString::new(category).unwrap_or_default();
        let message = CString::new(message.replace('\0', " ")).unwrap_or_default();
        // SAFETY: a logger the host gave us, called with NUL-terminated strings and a "%s"
        // format that consumes exactly the one argument passed.
        unsafe {
            (self.logger)(
                self.environment,
                self.instance_name.as_ptr(),
                status as fmi2Status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            )
        }
    }
}

pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`, making the model with `factory`.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate(
    factory: Factory,
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        let functions = *functions;
        let name = if instance_name.is_null() {
            None
        } else {
            Some(CStr::from_ptr(instance_name).to_string_lossy().into_owned())
        };
        let host = functions.logger.map(|logger| HostLogger {
            logger,
            environment: functions.component_environment,
            instance_name: CString::new(name.clone().unwrap_or_default()).unwrap_or_default(),
        });
        let refuse = |message: String| {
            if let Some(h) = &host {
                h.send(Status::Error, "logStatusError", &format!("fmi2Instantiate: {message}"));
            }
            std::ptr::null_mut()
        };
        let Some(name) = name.filter(|n| !n.is_empty()) else {
            return refuse("instanceName is NULL or empty".into());
        };
        let resources = if resource_location.is_null() {
            None
        } else {
            let uri = CStr::from_ptr(resource_location).to_string_lossy();
            match resource_dir(&uri) {
                Ok(dir) => dir,
                Err(why) => return refuse(why),
            }
        };
        let model = match factory(resources.as_deref()) {
            Ok(model) => model,
            Err(why) => return refuse(why),
        };
        let info = model.info();
        let interface = if fmu_type == fmi2CoSimulation {
            Interface::CoSimulation
        } else if fmu_type == fmi2ModelExchange {
            Interface::ModelExchange
        } else {
            return refuse(format!(
                "fmuType {fmu_type} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1), the interfaces {} supports",
                info.model_identifier
            ));
        };
        if guid.is_null() {
            return refuse("fmuGUID is NULL".into());
        }
        let given = CStr::from_ptr(guid).to_string_lossy();
        if given != info.guid {
            return refuse(format!("fmuGUID \"{given}\" does not match this binary's \"{}\"; the modelDescription.xml belongs to another build", info.guid));
        }
        let sink: Option<LogSink> = host.map(|h| Box::new(move |s: Status, c: &str, m: &str| h.send(s, c, m)) as LogSink);
        let slave = Slave::with_interface(model, interface, &name, sink, logging_on != fmi2False);
        match registry::register(slave) {
            Ok(c) => c,
            Err(mut slave) => {
                let message = format!("fmi2Instantiate: {} instances of this FMU are alive, as many as it can hold", registry::CAPACITY);
                slave.logger.log(Status::Error, crate::logging::Category::for_status(Status::Error), &message);
                std::ptr::null_mut()
            }
        }
    }));
    outcome.unwrap_or(std::ptr::null_mut())
}

/// The folder of a `fmuResourceLocation` URI: `file:///abs/path`, `file:/abs/path` or
/// `file://localhost/abs/path`, with `%XX` escapes decoded. Other schemes give `None` (the model
/// then gets no resources), a malformed `file:` URI an error. On Windows the path may start
/// with a drive (`file:///C:/fmu/resources`) or name a share (`file://server/share/fmu`).
pub fn resource_dir(uri: &str) -> Result<Option<std::path::PathBuf>, String> {
    resource_dir_on(uri, cfg!(windows)).map(|path| path.map(std::path::PathBuf::from))
}

/// [`resource_dir`] as text, for Windows (`windows`) or POSIX paths.
fn resource_dir_on(uri: &str, windows: bool) -> Result<Option<String>, String> {
    let Some(rest) = uri.strip_prefix("file:") else {
        return Ok(None);
    };
    let (share, path) = if let Some(authority) = rest.strip_prefix("//") {
        match authority.find('/') {
            Some(0) => (None, authority),
            Some(i) if &authority[..i] == "localhost" => (None, &authority[i..]),
            Some(i) if windows => (Some(&authority[..i]), &authority[i..]),
            _ => return Err(format!("fmuResourceLocation \"{uri}\" names a remote host; only local file: URIs are supported")),
        }
    } else {
        (None, rest)
    };
    let bytes = path.as_bytes();
    let mut decoded = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = path.get(i + 1..i + 3).and_then(|h| u8::from_str_radix(h, 16).ok());
            match hex {
                Some(byte) => {
                    decoded.push(byte);
                    i += 3;
                    continue;
                }
                None => return Err(format!("fmuResourceLocation \"{uri}\" has a malformed %-escape")),
            }
        }
        decoded.push(bytes[i]);
        i += 1;
    }
    let text = String::from_utf8(decoded).map_err(|_| format!("fmuResourceLocation \"{uri}\" is not UTF-8 after decoding"))?;
    if !windows {
        return Ok(Some(text));
    }
    let text = text.replace('/', "\\");
    Ok(Some(match share {
        Some(host) => format!("\\\\{host}{text}"),
        // `\C:\fmu` → `C:\fmu`.
        None if text.as_bytes().get(2) == Some(&b':') && text.as_bytes()[1].is_ascii_alphabetic() => text[1..].to_owned(),
        None => text,
    }))
}

/// `fmi2FreeInstance`: always frees a live instance, whatever its state, so nothing leaks.
pub unsafe fn free_instance(c: fmi2Component) {
    if let Some(slave) = registry::unregister::<Instance>(c) {
        let _ = catch_unwind(AssertUnwindSafe(|| drop(slave)));
    }
}

pub unsafe fn set_debug_logging(c: fmi2Component, on: fmi2Boolean, n: usize, categories: *const fmi2String) -> fmi2Status {
    let call = Call::SetDebugLogging;
    with_slave(c, call, |s| {
        let pointers = slice(s, call, "categories", categories, n)?;
        let mut names = Vec::with_capacity(n);
        for &p in pointers {
            if p.is_null() {
                return Err(s.reject(call, "a category name is NULL"));
            }
            names.push(CStr::from_ptr(p).to_str().unwrap_or("<not UTF-8>"));
        }
        s.set_debug_logging(on != fmi2False, &names)
    })
}

pub unsafe fn setup_experiment(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    with_slave(c, Call::SetupExperiment, |s| {
        s.setup_experiment(
            (tolerance_defined != fmi2False).then_some(tolerance),
            start_time,
            (stop_time_defined != fmi2False).then_some(stop_time),
        )
    })
}

pub unsafe fn enter_initialization_mode(c: fmi2Component) -> fmi2Status {
    with_slave(c, Call::EnterInitializationMode, |s| s.enter_initialization_mode())
}

pub unsafe fn exit_initialization_mode(c: fmi2Component) -> fmi2Status {
    with_slave(c, Call::ExitInitializationMode, |s| s.exit_initialization_mode())
}

pub unsafe fn terminate(c: fmi2Component) -> fmi2Status {
    with_slave(c, Call::Terminate, |s| s.terminate())
}

pub unsafe fn reset(c: fmi2Component) -> fmi2Status {
    with_slave(c, Call::Reset, |s| s.reset())
}

/// The instance behind `c` for a call whose usual case is answered without [`with_slave`]
/// (by code that cannot panic), when `c` is one and the arrays are there.
unsafe fn usual<'a>(c: fmi2Component, n: usize, vr: *const fmi2ValueReference, value: *const f64) -> Option<(&'a mut Instance, &'a [u32])> {
    let slave = registry::lookup::<Instance>(c)?;
    if n == 0 || vr.is_null() || value.is_null() {
        return None;
    }
    // SAFETY: as in `with_slave`: a live instance, calls on it serialised by the host; `vr`
    // holds `n` references, as FMI 2.0 requires of `nvr`.
    Some((&mut *slave, std::slice::from_raw_parts(vr, n)))
}

pub unsafe fn get_real(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *mut fmi2Real) -> fmi2Status {
    if let Some((slave, vrs)) = usual(c, n, vr, value) {
        // SAFETY: `value` is not NULL and holds `n` values (FMI 2.0).
        if slave.read_reals(vrs, std::slice::from_raw_parts_mut(value, n)) {
            return Status::Ok as fmi2Status;
        }
    }
    get_real_any(c, vr, n, value)
}

/// `fmi2GetReal` through the general entry: everything [`get_real`]'s usual case does not
/// answer. A function of its own, so that the usual case saves no registers for it.
#[inline(never)]
unsafe fn get_real_any(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *mut fmi2Real) -> fmi2Status {
    let call = Call::GetReal;
    with_slave(c, call, |s| {
        let vr = slice(s, call, "vr", vr, n)?;
        let value = slice_mut(s, call, "value", value, n)?;
        s.get_real(vr, value)
    })
}

pub unsafe fn set_real(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *const fmi2Real) -> fmi2Status {
    if let Some((slave, vrs)) = usual(c, n, vr, value) {
        // SAFETY: `value` is not NULL and holds `n` values (FMI 2.0).
        if slave.reals_unchanged(vrs, std::slice::from_raw_parts(value, n)) {
            return Status::Ok as fmi2Status;
        }
    }
    set_real_any(c, vr, n, value)
}

/// `fmi2SetReal` through the general entry (see [`get_real_any`]).
#[inline(never)]
unsafe fn set_real_any(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *const fmi2Real) -> fmi2Status {
    let call = Call::SetReal;
    with_slave(c, call, |s| {
        let vr = slice(s, call, "vr", vr, n)?;
        let value = slice(s, call, "value", value, n)?;
        s.set_real(vr, value)
    })
}

pub unsafe fn get_integer(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *mut fmi2Integer) -> fmi2Status {
    let call = Call::GetInteger;
    with_slave(c, call, |s| {
        let vr = slice(s, call, "vr", vr, n)?;
        let value = slice_mut(s, call, "value", value, n)?;
        s.get_integer(vr, value)
    })
}

pub unsafe fn set_integer(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *const fmi2Integer) -> fmi2Status {
    let call = Call::SetInteger;
    with_slave(c, call, |s| {
        let vr = slice(s, call, "vr", vr, n)?;
        let value = slice(s, call, "value", value, n)?;
        s.set_integer(vr, value)
    })
}

pub unsafe fn get_boolean(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *mut fmi2Boolean) -> fmi2Status {
    let call = Call::GetBoolean;
    with_slave(c, call, |s| {
        let vr = slice(s, call, "vr", vr, n)?;
        let value = slice_mut(s, call, "value", value, n)?;
        let mut flags = vec![false; n];
        s.get_boolean(vr, &mut flags)?;
        for (v, f) in value.iter_mut().zip(flags) {
            *v = if f { fmi2True } else { fmi2False };
        }
        Ok(())
    })
}

pub unsafe fn set_boolean(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *const fmi2Boolean) -> fmi2Status {
    let call = Call::SetBoolean;
    with_slave(c, call, |s| {
        let vr = slice(s, call, "vr", vr, n)?;
        let value = slice(s, call, "value", value, n)?;
        let flags: Vec<bool> = value.iter().map(|&v| v != fmi2False).collect();
        s.set_boolean(vr, &flags)
    })
}

pub unsafe fn get_string(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *mut fmi2String) -> fmi2Status {
    let call = Call::GetString;
    with_slave(c, call, |s| {
        let vr = slice(s, call, "vr", vr, n)?;
        slice_mut(s, call, "value", value, n)?;
        s.check_strings(call, vr)
    })
}

pub unsafe fn set_string(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *const fmi2String) -> fmi2Status {
    let call = Call::SetString;
    with_slave(c, call, |s| {
        let vr = slice(s, call, "vr", vr, n)?;
        slice(s, call, "value", value, n)?;
        s.check_strings(call, vr)
    })
}

pub unsafe fn get_fmu_state(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    with_slave(c, Call::GetFmuState, |s| fmu_state::get_c(s, state))
}

pub unsafe fn set_fmu_state(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    with_slave(c, Call::SetFmuState, |s| fmu_state::set_c(s, state))
}

pub unsafe fn free_fmu_state(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    with_slave(c, Call::FreeFmuState, |s| fmu_state::free_c(s, state))
}

pub unsafe fn serialized_fmu_state_size(c: fmi2Component, state: fmi2FMUstate, size: *mut usize) -> fmi2Status {
    with_slave(c, Call::SerializedFmuStateSize, |s| fmu_state::size_c(s, state, size))
}

pub unsafe fn serialize_fmu_state(c: fmi2Component, state: fmi2FMUstate, bytes: *mut fmi2Byte, size: usize) -> fmi2Status {
    with_slave(c, Call::SerializeFmuState, |s| fmu_state::serialize_c(s, state, bytes, size))
}

pub unsafe fn deserialize_fmu_state(c: fmi2Component, bytes: *const fmi2Byte, size: usize, state: *mut fmi2FMUstate) -> fmi2Status {
    with_slave(c, Call::DeSerializeFmuState, |s| fmu_state::deserialize_c(s, bytes, size, state))
}

pub unsafe fn get_directional_derivative(
    c: fmi2Component,
    unknowns: *const fmi2ValueReference,
    n_unknowns: usize,
    knowns: *const fmi2ValueReference,
    n_knowns: usize,
    dv_known: *const fmi2Real,
    dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    let call = Call::GetDirectionalDerivative;
    with_slave(c, call, |s| {
        s.check_call(call)?;
        let unknowns = slice(s, call, "vUnknown_ref", unknowns, n_unknowns)?;
        let knowns = slice(s, call, "vKnown_ref", knowns, n_knowns)?;
        let dv_known = slice(s, call, "dvKnown", dv_known, n_knowns)?;
        let dv_unknown = slice_mut(s, call, "dvUnknown", dv_unknown, n_unknowns)?;
        s.get_directional_derivative(unknowns, knowns, dv_known, dv_unknown)
    })
}

pub unsafe fn set_real_input_derivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    let call = Call::SetRealInputDerivatives;
    with_slave(c, call, |s| {
        let vr = slice(s, call, "vr", vr, n)?;
        let order = slice(s, call, "order", order, n)?;
        let value = slice(s, call, "value", value, n)?;
        s.set_real_input_derivatives(vr, order, value)
    })
}

pub unsafe fn get_real_output_derivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    let call = Call::GetRealOutputDerivatives;
    with_slave(c, call, |s| {
        let vr = slice(s, call, "vr", vr, n)?;
        let order = slice(s, call, "order", order, n)?;
        let value = slice_mut(s, call, "value", value, n)?;
        s.get_real_output_derivatives(vr, order, value)
    })
}

pub unsafe fn do_step(c: fmi2Component, point: fmi2Real, step: fmi2Real, _no_set_prior: fmi2Boolean) -> fmi2Status {
    with_slave(c, Call::DoStep, |s| s.do_step(point, step))
}

pub unsafe fn cancel_step(c: fmi2Component) -> fmi2Status {
    with_slave(c, Call::CancelStep, |s| {
        s.check_call(Call::CancelStep)?;
        Err(s.unsupported(Call::CancelStep, "asynchronous steps are never started"))
    })
}

/// Writes through an output pointer, or rejects a NULL one.
unsafe fn put<T>(s: &mut Instance, call: Call, what: &str, ptr: *mut T, value: T) -> FmiResult {
    if ptr.is_null() {
        return Err(s.reject(call, format!("{what} is NULL")));
    }
    *ptr = value;
    Ok(())
}

#[allow(non_upper_case_globals)]
fn kind_name(kind: fmi2StatusKind) -> String {
    match kind {
        fmi2DoStepStatus => "fmi2DoStepStatus".into(),
        fmi2PendingStatus => "fmi2PendingStatus".into(),
        fmi2LastSuccessfulTime => "fmi2LastSuccessfulTime".into(),
        fmi2Terminated => "fmi2Terminated".into(),
        other => format!("status kind {other}"),
    }
}

pub unsafe fn get_status(c: fmi2Component, kind: fmi2StatusKind, _value: *mut fmi2Status) -> fmi2Status {
    with_slave(c, Call::GetStatus, |s| Err(s.status_not_available(Call::GetStatus, &kind_name(kind))))
}

pub unsafe fn get_real_status(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    let call = Call::GetRealStatus;
    with_slave(c, call, |s| {
        if kind != fmi2LastSuccessfulTime {
            return Err(s.status_not_available(call, &format!("{} as a Real", kind_name(kind))));
        }
        let t = s.last_successful_time()?;
        put(s, call, "value", value, t)
    })
}

pub unsafe fn get_integer_status(c: fmi2Component, kind: fmi2StatusKind, _value: *mut fmi2Integer) -> fmi2Status {
    let call = Call::GetIntegerStatus;
    with_slave(c, call, |s| Err(s.status_not_available(call, &format!("{} as an Integer", kind_name(kind)))))
}

pub unsafe fn get_boolean_status(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
    let call = Call::GetBooleanStatus;
    with_slave(c, call, |s| {
        if kind != fmi2Terminated {
            return Err(s.status_not_available(call, &format!("{} as a Boolean", kind_name(kind))));
        }
        let terminated = s.terminated()?;
        put(s, call, "value", value, if terminated { fmi2True } else { fmi2False })
    })
}

pub unsafe fn get_string_status(c: fmi2Component, kind: fmi2StatusKind, _value: *mut fmi2String) -> fmi2Status {
    let call = Call::GetStringStatus;
    with_slave(c, call, |s| Err(s.status_not_available(call, &format!("{} as a String", kind_name(kind)))))
}

#[cfg(test)]
mod tests {
    use super::{resource_dir, resource_dir_on};
    use std::path::PathBuf;

    #[test]
    fn resource_uris() {
        let dir = |u: &str| resource_dir(u).unwrap();
        assert_eq!(dir("file:///tmp/a%20b/resources"), Some(PathBuf::from("/tmp/a b/resources")));
        assert_eq!(dir("file:/tmp/x"), Some(PathBuf::from("/tmp/x")));
        assert_eq!(dir("file://localhost/tmp/x"), Some(PathBuf::from("/tmp/x")));
        assert_eq!(dir("http://example.com/x"), None);
        assert!(resource_dir("file://server/share").is_err());
        assert!(resource_dir("file:///tmp/%zz").is_err());
    }

    #[test]
    fn resource_uris_on_windows() {
        let dir = |u: &str| resource_dir_on(u, true).unwrap().unwrap();
        assert_eq!(dir("file:///C:/Users/a%20b/resources"), r"C:\Users\a b\resources");
        assert_eq!(dir("file:/D:/x"), r"D:\x");
        assert_eq!(dir("file://localhost/C:/x/"), r"C:\x\");
        assert_eq!(dir("file://server/share/fmu/resources"), r"\\server\share\fmu\resources");
        assert_eq!(dir("file:///x/y"), r"\x\y");
        assert!(resource_dir_on("file://server/share", false).unwrap_err().contains("remote host"));
    }
}
