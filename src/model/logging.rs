//! Log categories and the debug-logging settings of an instance (safe data; the C layer
//! calls the importer's logger).
//!
//! Rule: messages of level Error and Fatal are always passed to the logger, even with debug
//! logging off (the standard asks for it); other messages only when debug logging is on and
//! their category is enabled.

/// The log categories declared in the modelDescription.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LogCategory {
    /// Events: state-machine transitions, rebuilding the simulation.
    Events,
    /// Messages of status Warning.
    StatusWarning,
    /// Messages of status Discard.
    StatusDiscard,
    /// Messages of status Error.
    StatusError,
    /// Messages of status Fatal.
    StatusFatal,
    /// Switches every category at once, when debug logging is set with this name.
    All,
    /// Every FMI call with its arguments.
    FmiCalls,
    /// Solver diagnostics (substeps, factorizations).
    Solver,
}

/// Every category, in declaration order.
pub const CATEGORIES: [LogCategory; 8] = [
    LogCategory::Events,
    LogCategory::StatusWarning,
    LogCategory::StatusDiscard,
    LogCategory::StatusError,
    LogCategory::StatusFatal,
    LogCategory::All,
    LogCategory::FmiCalls,
    LogCategory::Solver,
];

impl LogCategory {
    /// Name as in the modelDescription.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Events => "logEvents",
            Self::StatusWarning => "logStatusWarning",
            Self::StatusDiscard => "logStatusDiscard",
            Self::StatusError => "logStatusError",
            Self::StatusFatal => "logStatusFatal",
            Self::All => "logAll",
            Self::FmiCalls => "logFmiCalls",
            Self::Solver => "logSolver",
        }
    }

    /// Description for the modelDescription. The status categories name a status in the
    /// FMI version's terms: `status_prefix` is that version's prefix of status names
    /// (`"fmi2"` gives `fmi2Warning`).
    pub fn description(self, status_prefix: &str) -> String {
        let status = |name: &str, always: bool| {
            let note = if always { " (always logged)" } else { "" };
            format!("Messages with status {status_prefix}{name}{note}")
        };
        match self {
            Self::Events => "State-machine transitions and simulation (re)builds".into(),
            Self::StatusWarning => status("Warning", false),
            Self::StatusDiscard => status("Discard", false),
            Self::StatusError => status("Error", true),
            Self::StatusFatal => status("Fatal", true),
            Self::All => "All messages".into(),
            Self::FmiCalls => "Every FMI function call with its arguments".into(),
            Self::Solver => "Solver diagnostics: substeps, factorizations, steps".into(),
        }
    }

    /// Looks a category up by name.
    pub fn from_name(name: &str) -> Option<LogCategory> {
        CATEGORIES.into_iter().find(|c| c.name() == name)
    }
}

/// Severity of a message: the status it is logged with (the adapter maps it to its FMI
/// version's status type).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Level {
    /// Information, status OK.
    Ok,
    /// Something is not quite right; the computation continues.
    Warning,
    /// The call failed; the instance is in phase Error.
    Error,
    /// An internal error; the instance is unusable.
    Fatal,
}

/// Debug-logging switches of one instance: one on/off per category.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogSettings {
    enabled: [bool; CATEGORIES.len()],
}

impl LogSettings {
    /// Logging as given at instantiation (`loggingOn`): every category on or off.
    pub fn new(logging_on: bool) -> Self {
        LogSettings {
            enabled: [logging_on; CATEGORIES.len()],
        }
    }

    /// Sets debug logging: with no categories, switches every category to `on`;
    /// otherwise switches the named ones (`logAll` = all). An unknown name is an error (the
    /// name is returned) and leaves the settings unchanged.
    pub fn set(&mut self, on: bool, categories: &[String]) -> Result<(), String> {
        if let Some(bad) = categories
            .iter()
            .find(|c| LogCategory::from_name(c).is_none())
        {
            return Err(bad.clone());
        }
        if categories.is_empty() {
            self.enabled = [on; CATEGORIES.len()];
        }
        for category in categories.iter().filter_map(|c| LogCategory::from_name(c)) {
            match category {
                LogCategory::All => self.enabled = [on; CATEGORIES.len()],
                c => self.enabled[c as usize] = on,
            }
        }
        Ok(())
    }

    /// Whether a message of this category and level goes to the logger.
    pub fn wants(&self, category: LogCategory, level: Level) -> bool {
        level >= Level::Error
            || self.enabled[category as usize]
            || self.enabled[LogCategory::All as usize]
    }
}

/// One message produced by the model layer, drained and sent by the C layer after the call.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    /// The category it is logged under (for warnings and errors the adapter sends the
    /// status category instead).
    pub category: LogCategory,
    /// The status it is logged with.
    pub level: Level,
    /// The message, plain text (never a format string).
    pub text: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_always_wanted() {
        let s = LogSettings::new(false);
        assert!(s.wants(LogCategory::StatusError, Level::Error));
        assert!(!s.wants(LogCategory::FmiCalls, Level::Ok));
    }

    #[test]
    fn set_categories() {
        let mut s = LogSettings::new(false);
        s.set(true, &["logSolver".to_string()]).unwrap();
        assert!(s.wants(LogCategory::Solver, Level::Ok));
        assert!(!s.wants(LogCategory::Events, Level::Ok));
        s.set(false, &["logAll".to_string()]).unwrap();
        assert!(!s.wants(LogCategory::Solver, Level::Ok));
        s.set(true, &["logFmiCalls".to_string()]).unwrap();
        assert!(s.wants(LogCategory::FmiCalls, Level::Ok));
        assert!(!s.wants(LogCategory::Solver, Level::Ok));
        assert_eq!(s.set(true, &["nope".to_string()]), Err("nope".to_string()));
        s.set(false, &[]).unwrap();
        assert!(!s.wants(LogCategory::FmiCalls, Level::Ok));
    }
}
