//! The one guard every instance-taking export goes through: NULL check, panic barrier
//! (`catch_unwind`), state-machine check, `Result` -> `fmi2Status`, logging.
//!
//! A failed call moves the instance to `Error` (the standard: after `fmi2Error` only reset,
//! restoring an FMU state, reading and freeing are possible); a panic moves it to `Fatal`.
//! Errors are always logged, even with debug logging off. Note: a panic still runs the
//! process's panic hook (by default a line on stderr) before it is caught here.
use super::logger::Logger;
use super::types::{fmi2Component, fmi2Status};
use crate::model::logging::{Level, LogCategory};
use crate::model::state_machine::Function;
use crate::model::{Instance, ModelError};
use std::ffi::CString;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// What an `fmi2Component` points to.
pub struct Component {
    /// The safe model instance.
    pub instance: Instance,
    /// The importer's logger.
    pub logger: Logger,
    /// Strings returned by the last `fmi2GetString` (kept alive until the next one).
    pub strings: Vec<CString>,
    /// Addresses of the FMU states this instance handed out and the importer has not freed:
    /// fmi2FreeInstance frees the leftovers.
    pub fmu_states: Vec<usize>,
}

impl Component {
    /// Sends the messages queued by the model to the logger.
    pub fn flush(&mut self) {
        for m in self.instance.take_messages() {
            self.logger.log(m.category, m.level, &m.text);
        }
    }
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string())
}

/// Runs `body` on the component behind `c` if `function` is allowed in its state.
/// `args` renders the call's arguments for the `logFmiCalls` category (only evaluated when
/// that category is on).
///
/// # Safety
/// `c` must be NULL or a pointer returned by `fmi2Instantiate` and not yet freed, not used
/// concurrently by another thread.
pub unsafe fn call(
    c: fmi2Component,
    function: Function,
    args: impl FnOnce() -> String,
    body: impl FnOnce(&mut Component) -> Result<(), ModelError>,
) -> fmi2Status {
    if c.is_null() {
        return fmi2Status::fmi2Error;
    }
    // SAFETY: by the contract above, c is a live, exclusively used Box<Component>.
    let comp = unsafe { &mut *c.cast::<Component>() };
    let result = catch_unwind(AssertUnwindSafe(|| {
        comp.instance.note(LogCategory::FmiCalls, Level::Ok, || {
            format!("{}({})", function.name(), args())
        });
        let state = comp.instance.phase();
        if !function.allowed_in(state) {
            return Err(ModelError::IllegalCall {
                function: function.name(),
                state,
            });
        }
        body(comp)
    }));
    let status = match result {
        Ok(Ok(())) => fmi2Status::fmi2OK,
        Ok(Err(e)) => {
            comp.instance.fail(false);
            let text = e.to_string();
            let text = if text.starts_with(function.name()) {
                text
            } else {
                format!("{}: {text}", function.name())
            };
            comp.instance
                .note(LogCategory::StatusError, Level::Error, || text);
            fmi2Status::fmi2Error
        }
        Err(payload) => {
            comp.instance.fail(true);
            let text = format!(
                "{}: internal error (panic): {}",
                function.name(),
                panic_text(payload.as_ref())
            );
            comp.instance
                .note(LogCategory::StatusFatal, Level::Fatal, || text);
            fmi2Status::fmi2Fatal
        }
    };
    comp.flush();
    status
}
