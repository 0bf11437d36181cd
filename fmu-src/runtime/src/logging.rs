//! Log categories and the instance's logger.
//!
//! The categories are the ones every FMU on this runtime declares in its model description.
//! The four `logStatus*` categories carry the messages that explain a non-OK status; they are
//! on from instantiation so that a host sees why a call failed even with debug logging off
//! (`loggingOn = fmi2False` is the usual default of importers). `logCalls` and `logSolver` are
//! debug categories, off unless `loggingOn` or `fmi2SetDebugLogging` switches them on.
//!
//! `fmi2SetDebugLogging(c, on, 0, NULL)` (no categories named) switches the debug categories
//! only: the status categories stay on, so that `fmi2SetDebugLogging(fmi2False, 0, NULL)` — the
//! usual way to silence an FMU — still lets the host see why a call failed. A status category
//! is switched off only when it is named explicitly.

use crate::ffi::Status;
use crate::variables::LogCategory;

/// The log categories of every FMU on this runtime, in model-description order.
pub const LOG_CATEGORIES: &[LogCategory] = &[
    LogCategory { name: "logStatusWarning", description: "Messages explaining an fmi2Warning" },
    LogCategory { name: "logStatusDiscard", description: "Messages explaining an fmi2Discard" },
    LogCategory { name: "logStatusError", description: "Messages explaining an fmi2Error" },
    LogCategory { name: "logStatusFatal", description: "Messages explaining an fmi2Fatal" },
    LogCategory { name: "logCalls", description: "Each FMI function call with its arguments" },
    LogCategory { name: "logSolver", description: "Integrator used and its work in each communication step" },
];

/// Index of a category in [`LOG_CATEGORIES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    StatusWarning = 0,
    StatusDiscard = 1,
    StatusError = 2,
    StatusFatal = 3,
    Calls = 4,
    Solver = 5,
}

impl Category {
    /// The debug categories: those `loggingOn` and an empty `fmi2SetDebugLogging` switch.
    pub const DEBUG: [Category; 2] = [Category::Calls, Category::Solver];

    /// The category that explains a status.
    pub fn for_status(status: Status) -> Category {
        match status {
            Status::Warning => Category::StatusWarning,
            Status::Discard => Category::StatusDiscard,
            Status::Fatal => Category::StatusFatal,
            _ => Category::StatusError,
        }
    }

    pub fn name(self) -> &'static str {
        LOG_CATEGORIES[self as usize].name
    }
}

/// Where messages go: `(status, category, message)`.
pub type LogSink = Box<dyn FnMut(Status, &str, &str) + Send>;

/// A logger with its per-category switches.
pub struct Logger {
    sink: Option<LogSink>,
    enabled: [bool; LOG_CATEGORIES.len()],
}

impl Logger {
    /// Status categories on; debug categories on only if `logging_on`.
    pub fn new(sink: Option<LogSink>, logging_on: bool) -> Logger {
        let mut enabled = [true; LOG_CATEGORIES.len()];
        for c in Category::DEBUG {
            enabled[c as usize] = logging_on;
        }
        Logger { sink, enabled }
    }

    #[inline]
    pub fn is_enabled(&self, category: Category) -> bool {
        self.sink.is_some() && self.enabled[category as usize]
    }

    pub fn log(&mut self, status: Status, category: Category, message: &str) {
        if self.enabled[category as usize] {
            if let Some(sink) = self.sink.as_mut() {
                sink(status, category.name(), message);
            }
        }
    }

    /// `fmi2SetDebugLogging`: switches the named categories, or every debug category when
    /// `names` is empty (the status categories change only when named). An unknown name
    /// rejects the whole call and is returned.
    pub fn set_categories<'a>(&mut self, on: bool, names: &[&'a str]) -> Result<(), &'a str> {
        let mut indices = Vec::with_capacity(names.len());
        for &name in names {
            match LOG_CATEGORIES.iter().position(|c| c.name == name) {
                Some(i) => indices.push(i),
                None => return Err(name),
            }
        }
        if names.is_empty() {
            for c in Category::DEBUG {
                self.enabled[c as usize] = on;
            }
        }
        for i in indices {
            self.enabled[i] = on;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn switches(logger: &Logger) -> Vec<bool> {
        LOG_CATEGORIES.iter().enumerate().map(|(i, _)| logger.enabled[i]).collect()
    }

    #[test]
    fn an_empty_list_switches_the_debug_categories_only() {
        let mut logger = Logger::new(None, true);
        logger.set_categories(false, &[]).unwrap();
        assert_eq!(switches(&logger), [true, true, true, true, false, false]);
        logger.set_categories(true, &[]).unwrap();
        assert_eq!(switches(&logger), [true; 6]);
    }

    #[test]
    fn a_status_category_goes_off_only_when_named() {
        let mut logger = Logger::new(None, false);
        assert_eq!(switches(&logger), [true, true, true, true, false, false]);
        logger.set_categories(false, &["logStatusError", "logSolver"]).unwrap();
        assert_eq!(switches(&logger), [true, true, false, true, false, false]);
        assert_eq!(logger.set_categories(true, &["logCalls", "noSuchCategory"]), Err("noSuchCategory"));
        assert_eq!(switches(&logger), [true, true, false, true, false, false], "a rejected call changes nothing");
    }

    #[test]
    fn messages_reach_the_sink_of_enabled_categories() {
        let seen = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
        let sink = seen.clone();
        let mut logger = Logger::new(Some(Box::new(move |_, c: &str, m: &str| sink.lock().unwrap().push(format!("{c}: {m}")))), false);
        logger.set_categories(false, &[]).unwrap();
        logger.log(Status::Error, Category::StatusError, "bad");
        logger.log(Status::Ok, Category::Calls, "hidden");
        assert_eq!(*seen.lock().unwrap(), ["logStatusError: bad"]);
    }
}
