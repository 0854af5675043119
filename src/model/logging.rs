//! Log categories and the debug-logging settings of an instance (safe data; the C layer
//! calls the importer's logger).
//!
//! Rule: messages of status `fmi2Error`/`fmi2Fatal` are always passed to the logger, even
//! with debug logging off (the standard asks for it); other messages only when debug logging
//! is on and their category is enabled.

/// The log categories declared in the modelDescription.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LogCategory {
    /// Events: state-machine transitions, rebuilding the simulation.
    Events,
    /// Messages of status fmi2Warning.
    StatusWarning,
    /// Messages of status fmi2Discard.
    StatusDiscard,
    /// Messages of status fmi2Error.
    StatusError,
    /// Messages of status fmi2Fatal.
    StatusFatal,
    /// Every message.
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

    /// Description for the modelDescription.
    pub const fn description(self) -> &'static str {
        match self {
            Self::Events => "State-machine transitions and simulation (re)builds",
            Self::StatusWarning => "Messages with status fmi2Warning",
            Self::StatusDiscard => "Messages with status fmi2Discard",
            Self::StatusError => "Messages with status fmi2Error (always logged)",
            Self::StatusFatal => "Messages with status fmi2Fatal (always logged)",
            Self::All => "All messages",
            Self::FmiCalls => "Every FMI function call with its arguments",
            Self::Solver => "Solver diagnostics: substeps, factorizations, steps",
        }
    }

    /// Looks a category up by name.
    pub fn from_name(name: &str) -> Option<LogCategory> {
        CATEGORIES.into_iter().find(|c| c.name() == name)
    }
}

/// Severity of a message, mirroring `fmi2Status`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Level {
    /// Information (fmi2OK).
    Ok,
    /// fmi2Warning.
    Warning,
    /// fmi2Error.
    Error,
    /// fmi2Fatal.
    Fatal,
}

/// Debug-logging switches of one instance: one on/off per category.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogSettings {
    enabled: [bool; CATEGORIES.len()],
}

impl LogSettings {
    /// Logging as given to `fmi2Instantiate(loggingOn)`: every category on or off.
    pub fn new(logging_on: bool) -> Self {
        LogSettings {
            enabled: [logging_on; CATEGORIES.len()],
        }
    }

    /// `fmi2SetDebugLogging`: with no categories, switches every category to `on`;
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
    /// Category.
    pub category: LogCategory,
    /// Severity.
    pub level: Level,
    /// Text.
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
