//! Messages to the importer's logger: formatted here in Rust, handed over as data behind a `"%s"`
//! format, so a `%` in a message (or an instance name) can never be read as a conversion.

use std::ffi::{c_char, CStr, CString};

use fmi_sys::fmi2::{
    fmi2CallbackLogger, fmi2Status, fmi2Status_fmi2Discard, fmi2Status_fmi2Error, fmi2Status_fmi2OK,
    fmi2Status_fmi2Warning,
};
use fmi_sys::fmi3::fmi3LogMessageCallback;

/// The names of the categories, in order: every FMU's LogCategories declares the first three, and
/// `logEvents` too if its model has events to report.
pub const CATEGORY_NAMES: [&str; 4] = ["logStatusError", "logStatusWarning", "logCalls", "logEvents"];

/// The categories of LogCategories, in its order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    /// Failed calls. This and `StatusWarning` accompany every status other than `fmi2OK` and are
    /// always reported, whatever the debug-logging settings: the standard expects the logger to
    /// have told the user why, and a bare `fmi2Error` leaves the user guessing.
    StatusError,
    /// Calls that succeed with `fmi2Warning` or return `fmi2Discard`.
    StatusWarning,
    /// Every FMI call with its arguments, for tracing a master's call sequence (a call refused by
    /// the state table, or for an array it cannot read, is reported as an error instead).
    Calls,
    /// The model's events (a piecewise model's mode switches), with their exact times.
    Events,
}

impl Category {
    const ALL: [Self; 4] = [Self::StatusError, Self::StatusWarning, Self::Calls, Self::Events];

    fn name(self) -> &'static CStr {
        match self {
            Self::StatusError => c"logStatusError",
            Self::StatusWarning => c"logStatusWarning",
            Self::Calls => c"logCalls",
            Self::Events => c"logEvents",
        }
    }

    fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name().to_str() == Ok(name))
    }
}

/// The status of a call: the worst of everything it reported, ordered as FMI orders them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
}

impl Status {
    pub fn to_fmi(self) -> fmi2Status {
        match self {
            Self::Ok => fmi2Status_fmi2OK,
            Self::Warning => fmi2Status_fmi2Warning,
            Self::Discard => fmi2Status_fmi2Discard,
            Self::Error => fmi2Status_fmi2Error,
        }
    }
}

/// The importer's callback: FMI 2.0's logger (variadic, with the instance's name) or FMI 3.0's
/// logMessage (the message as it is).
#[derive(Debug, Clone, Copy)]
pub enum Callback {
    Fmi2(fmi2CallbackLogger),
    Fmi3(fmi3LogMessageCallback),
}

/// The importer's logger callback with what it needs to be called.
#[derive(Debug)]
pub struct Logger {
    callback: Callback,
    /// FMI 2.0's componentEnvironment, FMI 3.0's instanceEnvironment.
    environment: *mut std::ffi::c_void,
    instance_name: CString,
    /// Debug logging per category, in `Category::ALL` order.
    enabled: [bool; Category::ALL.len()],
}

impl Logger {
    pub fn new(callback: Callback, environment: *mut std::ffi::c_void, instance_name: &str, logging_on: bool) -> Self {
        Self {
            callback,
            environment,
            instance_name: c_string(instance_name),
            enabled: [logging_on; Category::ALL.len()],
        }
    }

    /// A logger that logs nothing.
    pub fn silent() -> Self {
        Self::new(Callback::Fmi2(None), std::ptr::null_mut(), "", false)
    }

    /// `fmi2SetDebugLogging`: no categories means all of them. Unknown names are returned so the
    /// caller can warn about them; the known ones still take effect.
    pub fn set_debug_logging<'a>(&mut self, on: bool, categories: &[&'a str]) -> Vec<&'a str> {
        if categories.is_empty() {
            self.enabled = [on; Category::ALL.len()];
            return Vec::new();
        }
        let mut unknown = Vec::new();
        for &name in categories {
            match Category::from_name(name) {
                Some(category) => self.enabled[category as usize] = on,
                None => unknown.push(name),
            }
        }
        unknown
    }

    /// Errors and warnings always; calls and events as debug logging has them.
    pub fn is_enabled(&self, category: Category) -> bool {
        matches!(category, Category::StatusError | Category::StatusWarning) || self.enabled[category as usize]
    }

    pub fn log(&self, status: Status, category: Category, message: &str) {
        if !self.is_enabled(category) {
            return;
        }
        match self.callback {
            Callback::Fmi2(Some(callback)) => {
                let message = c_string(message);
                // SAFETY: the callback is the importer's fmi2CallbackLogger, given to fmi2Instantiate
                // for this instance's lifetime; every pointer passed is a NUL-terminated string that
                // outlives the call, and "%s" consumes exactly the one variadic argument passed.
                unsafe {
                    callback(
                        self.environment,
                        self.instance_name.as_ptr(),
                        status.to_fmi(),
                        category.name().as_ptr(),
                        c"%s".as_ptr(),
                        message.as_ptr(),
                    );
                }
            }
            Callback::Fmi3(Some(callback)) => {
                let message = c_string(message);
                // SAFETY: the callback is the importer's logMessage, given to fmi3Instantiate… for
                // this instance's lifetime; both strings are NUL-terminated and outlive the call.
                unsafe { callback(self.environment, status.to_fmi(), category.name().as_ptr(), message.as_ptr()) };
            }
            Callback::Fmi2(None) | Callback::Fmi3(None) => {}
        }
    }
}

/// A C string of `text`, with any interior NUL (which C would read as the end) made visible.
fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "\\0")).unwrap_or_default()
}

/// Reads a C string argument; `None` for a null pointer.
///
/// # Safety
/// `text` is null or points to a NUL-terminated string valid for the duration of the call.
pub unsafe fn read_c_string<'a>(text: *const c_char) -> Option<std::borrow::Cow<'a, str>> {
    if text.is_null() {
        return None;
    }
    // SAFETY: non-null, and NUL-terminated and valid per this function's contract.
    Some(unsafe { CStr::from_ptr(text) }.to_string_lossy())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn category_names_are_the_categories_names() {
        let names: Vec<&str> = Category::ALL.iter().map(|c| c.name().to_str().unwrap()).collect();
        assert_eq!(names, CATEGORY_NAMES);
        assert!(crate::declares_log_categories(&CATEGORY_NAMES, true));
        assert!(crate::declares_log_categories(&CATEGORY_NAMES[..3], false));
        assert!(!crate::declares_log_categories(&CATEGORY_NAMES[..3], true), "a model's events need their category");
        assert!(!crate::declares_log_categories(&CATEGORY_NAMES, false));
        assert!(!crate::declares_log_categories(&["logStatusError", "logStatusWarning"], false));
        assert!(!crate::declares_log_categories(&["logStatusError", "logStatusWarning", "logCall_"], false));
    }

    #[test]
    fn errors_are_always_reported_and_debug_categories_follow_the_settings() {
        let mut logger = Logger::silent();
        assert!(logger.is_enabled(Category::StatusError) && logger.is_enabled(Category::StatusWarning));
        assert!(!logger.is_enabled(Category::Calls) && !logger.is_enabled(Category::Events));
        assert_eq!(logger.set_debug_logging(true, &["logCalls", "nonsense"]), vec!["nonsense"]);
        assert!(logger.is_enabled(Category::Calls) && !logger.is_enabled(Category::Events));
        logger.set_debug_logging(true, &["logEvents"]);
        assert!(logger.is_enabled(Category::Events));
        logger.set_debug_logging(false, &[]);
        assert!(!logger.is_enabled(Category::Calls));
        assert!(logger.is_enabled(Category::StatusError) && logger.is_enabled(Category::StatusWarning));
    }

    #[test]
    fn interior_nul_does_not_truncate() {
        assert_eq!(c_string("a\0b").to_str().unwrap(), "a\\0b");
    }
}
