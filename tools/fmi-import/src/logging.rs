//! The host side of FMU logging.
//!
//! The FMU calls the C shim `fmi_import_logger` (`c/logger.c`) with its
//! printf-style message; the shim formats it and calls [`deliver`] with the
//! text, through the [`Route`] that the instance's `componentEnvironment`
//! points at. [`deliver`] appends the message to the instance's [`Log`].
//! After each FMI call the importer drains the log: every message goes to
//! the `log` crate (at the level of its status, at least `warn` when the
//! call returned `fmi2Warning`), and a failing call's error carries them.

use std::ffi::{c_char, c_int, c_void};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

use crate::error::{Message, Status};
use crate::library::c_text;

/// What `componentEnvironment` points at; laid out as
/// `struct fmi_import_log_route` in `c/logger.c`.
#[repr(C)]
pub(crate) struct Route {
    deliver: unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char),
    owner: *const Log,
}

/// The messages of one instance not yet handed on.
pub(crate) struct Log {
    pub instance: String,
    messages: Mutex<Vec<Message>>,
    /// Whether `messages` may hold anything: lets `drain` skip the lock on the hot path, where
    /// FMUs log nothing.
    pending: AtomicBool,
}

impl Log {
    pub fn new(instance: &str) -> Log {
        Log { instance: instance.to_owned(), messages: Mutex::new(Vec::new()), pending: AtomicBool::new(false) }
    }

    /// A route to the log at `owner`, which must stay at its address for as
    /// long as the FMU can call the logger with the route. A route to NULL
    /// sends messages straight to the `log` crate.
    pub fn route_to(owner: *const Log) -> Route {
        Route { deliver, owner }
    }

    /// Whether messages may be waiting (a plain load, for the hot path of a call).
    #[inline]
    pub fn pending(&self) -> bool {
        self.pending.load(Ordering::Acquire)
    }

    /// Removes the messages logged so far, sends each to the `log` crate,
    /// and returns them. `call_status` is the status of the call they were
    /// logged in: after an `fmi2Warning` every message goes out as a warning.
    #[inline]
    pub fn drain(&self, function: &str, call_status: Status) -> Vec<Message> {
        // A plain load first: the swap is a locked read-modify-write, which the hot path (two
        // drains per call, no messages) need not pay, nor a call.
        if !self.pending.load(Ordering::Acquire) {
            return Vec::new();
        }
        self.drain_pending(function, call_status)
    }

    #[cold]
    fn drain_pending(&self, function: &str, call_status: Status) -> Vec<Message> {
        if !self.pending.swap(false, Ordering::Acquire) {
            return Vec::new();
        }
        let messages = std::mem::take(&mut *self.messages.lock().unwrap_or_else(|e| e.into_inner()));
        for message in &messages {
            let mut level = message.status.log_level();
            if call_status == Status::Warning {
                level = level.min(log::Level::Warn);
            }
            log::log!(level, "{} ({function}): {message}", self.instance);
        }
        messages
    }
}

/// Called by the C shim with the formatted message.
unsafe extern "C" fn deliver(
    owner: *mut c_void,
    _instance_name: *const c_char,
    status: c_int,
    category: *const c_char,
    text: *const c_char,
) {
    // Nothing may unwind into the FMU's C code.
    let _ = std::panic::catch_unwind(|| {
        let message = Message {
            status: Status::from_code(status),
            category: c_text(category).unwrap_or_default(),
            text: c_text(text).unwrap_or_default(),
        };
        match (owner as *const Log).as_ref() {
            Some(log) => {
                log.messages.lock().unwrap_or_else(|e| e.into_inner()).push(message);
                log.pending.store(true, Ordering::Release);
            }
            None => log::log!(message.status.log_level(), "{message}"),
        }
    });
}
