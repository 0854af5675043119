//! Calling the importer's logger: always with the format `"%s"` and the message as its one
//! argument (a message is never used as a format string). The instance name and the
//! callbacks are copies owned by the component.
use super::types::{
    fmi2CallbackFunctions, fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status,
};
use crate::model::logging::{Level, LogCategory};
use std::ffi::{CStr, CString};

/// The logger callback of one instance with the name it logs under.
pub struct Logger {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    name: CString,
}

// SAFETY: the environment pointer is opaque to the FMU and only handed back to the importer's
// own callback; the FMI standard requires the importer not to call one instance from two
// threads at once, so moving an instance (with its logger) to another thread is sound.
unsafe impl Send for Logger {}

/// A C string of `text` with any NUL byte replaced by a space (never fails).
pub fn c_string(text: &str) -> CString {
    let bytes: Vec<u8> = text
        .bytes()
        .map(|b| if b == 0 { b' ' } else { b })
        .collect();
    CString::new(bytes).unwrap_or_default()
}

/// The category name sent with a message: the message's own category, or the status
/// category for warnings and errors.
pub fn category_name(category: LogCategory, level: Level) -> &'static CStr {
    let c = match level {
        Level::Ok => category,
        Level::Warning => LogCategory::StatusWarning,
        Level::Error => LogCategory::StatusError,
        Level::Fatal => LogCategory::StatusFatal,
    };
    match c {
        LogCategory::Events => c"logEvents",
        LogCategory::StatusWarning => c"logStatusWarning",
        LogCategory::StatusDiscard => c"logStatusDiscard",
        LogCategory::StatusError => c"logStatusError",
        LogCategory::StatusFatal => c"logStatusFatal",
        LogCategory::All => c"logAll",
        LogCategory::FmiCalls => c"logFmiCalls",
        LogCategory::Solver => c"logSolver",
    }
}

/// The `fmi2Status` matching a message level.
pub fn status_of(level: Level) -> fmi2Status {
    match level {
        Level::Ok => fmi2Status::fmi2OK,
        Level::Warning => fmi2Status::fmi2Warning,
        Level::Error => fmi2Status::fmi2Error,
        Level::Fatal => fmi2Status::fmi2Fatal,
    }
}

impl Logger {
    /// A logger from a copy of the callbacks (`None`: log nothing).
    pub fn new(callbacks: Option<fmi2CallbackFunctions>, name: &str) -> Logger {
        Logger {
            callback: callbacks.and_then(|c| c.logger),
            environment: callbacks.map_or(std::ptr::null_mut(), |c| c.componentEnvironment),
            name: c_string(name),
        }
    }

    /// Sends one message (no filtering here: the caller decides what is wanted).
    pub fn log(&self, category: LogCategory, level: Level, text: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        let message = c_string(text);
        // SAFETY: the callback was given by the importer for this purpose; every pointer
        // passed is a valid NUL-terminated string alive for the duration of the call, and the
        // format "%s" consumes exactly the one `char*` variadic argument passed.
        unsafe {
            callback(
                self.environment,
                self.name.as_ptr(),
                status_of(level),
                category_name(category, level).as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}
