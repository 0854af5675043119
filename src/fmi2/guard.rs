//! The one guard every instance-taking export goes through: NULL check, panic barrier
//! (`catch_unwind`), state-machine check, `Result` -> `fmi2Status`, logging. It also owns the
//! instance pointer: [`into_component`] makes it, [`free`] releases it.
//!
//! A failed call moves the instance to `Error` (the standard: after `fmi2Error` only reset,
//! restoring an FMU state, reading and freeing are possible); a panic moves it to `Fatal`.
//! Errors are always logged, even with debug logging off, prefixed with the function's name.
//! Note: a panic still runs the process's panic hook (by default a line on stderr) before it
//! is caught here.
use super::logger::Logger;
use super::state_machine::{state_name, Function};
use super::types::{fmi2Component, fmi2Status};
use crate::model::fmu_state::Snapshot;
use crate::model::logging::{Level, LogCategory};
use crate::model::{Instance, ModelError};
use std::ffi::CString;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Tag at the start of every FMU-state box, to reject pointers that are not ours.
pub const STATE_TAG: u64 = 0x5642_464d_5553_5431;

/// What an `fmi2FMUstate` points to.
pub struct StateBox {
    /// [`STATE_TAG`] while the box is alive, 0 once freed.
    pub tag: u64,
    /// The snapshot.
    pub snapshot: Snapshot,
}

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

/// Boxes a new component and returns it as the `fmi2Component` handed to the importer.
pub fn into_component(mut component: Component) -> fmi2Component {
    component.flush();
    Box::into_raw(Box::new(component)).cast()
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string())
}

/// Runs `body` on the component behind `c` if `function` is allowed in its phase.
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
    let name = function.name();
    let result = catch_unwind(AssertUnwindSafe(|| {
        comp.instance.note(LogCategory::FmiCalls, Level::Ok, || {
            format!("{name}({})", args())
        });
        let phase = comp.instance.phase();
        if !function.allowed_in(phase) {
            return Err(format!(
                "{name} is not allowed in state {} (see the FMI 2.0 co-simulation state machine)",
                state_name(phase)
            ));
        }
        body(comp).map_err(|e| format!("{name}: {e}"))
    }));
    let status = match result {
        Ok(Ok(())) => fmi2Status::fmi2OK,
        Ok(Err(text)) => {
            comp.instance.fail(false);
            comp.instance
                .note(LogCategory::StatusError, Level::Error, || text);
            fmi2Status::fmi2Error
        }
        Err(payload) => {
            comp.instance.fail(true);
            let text = format!(
                "{name}: internal error (panic): {}",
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

/// `fmi2FreeInstance`: through [`call`] (so a freeing refused by the state machine is
/// reported), then releases the component and the FMU states the importer did not free.
///
/// # Safety
/// As for [`call`]; the importer does not use `c` after this call.
pub unsafe fn free(c: fmi2Component) {
    // SAFETY: forwarded contract.
    let status = unsafe { call(c, Function::FreeInstance, String::new, |_| Ok(())) };
    if status == fmi2Status::fmi2OK {
        // SAFETY: c is non-null (the guard returned OK) and came from Box::into_raw in
        // `into_component`; the importer does not use it after this call.
        let comp = unsafe { Box::from_raw(c.cast::<Component>()) };
        for address in &comp.fmu_states {
            // SAFETY: the registry holds the boxes this instance created and the importer has
            // not freed (fmi2FreeFMUstate removes them); each is dropped once, here.
            drop(unsafe { Box::from_raw(*address as *mut StateBox) });
        }
    }
}
