//! The C types of `fmi2TypesPlatform.h` and `fmi2FunctionTypes.h` (FMI 2.0.4), bit-exact.
//!
//! Enumerations that the importer passes *in* (`fmi2Type`, `fmi2StatusKind`) are plain
//! `c_int`s with constants, so an out-of-range value from C is an error, not undefined
//! behaviour. `fmi2Status`, which the FMU returns, is a `#[repr(C)]` enum.
#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]
use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`: the instance pointer returned by `fmi2Instantiate`.
pub type fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the importer's pointer passed back to the callbacks.
pub type fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: a pointer to an FMU-state snapshot.
pub type fmi2FMUstate = *mut c_void;
/// `fmi2ValueReference` (`unsigned int`).
pub type fmi2ValueReference = c_uint;
/// `fmi2Real` (`double`).
pub type fmi2Real = f64;
/// `fmi2Integer` (`int`).
pub type fmi2Integer = c_int;
/// `fmi2Boolean` (`int`).
pub type fmi2Boolean = c_int;
/// `fmi2Char` (`char`).
pub type fmi2Char = c_char;
/// `fmi2String` (`const char*`).
pub type fmi2String = *const fmi2Char;
/// `fmi2Byte` (`char`).
pub type fmi2Byte = c_char;

/// `fmi2True`.
pub const fmi2True: fmi2Boolean = 1;
/// `fmi2False`.
pub const fmi2False: fmi2Boolean = 0;

/// `fmi2Status`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum fmi2Status {
    /// All well.
    fmi2OK = 0,
    /// Something is not quite right, the computation can continue.
    fmi2Warning = 1,
    /// The call was discarded.
    fmi2Discard = 2,
    /// The call failed; the instance is in state Error.
    fmi2Error = 3,
    /// The instance is unusable.
    fmi2Fatal = 4,
    /// Asynchronous step still running (never returned by this FMU).
    fmi2Pending = 5,
}

/// `fmi2Type` (passed as `int`).
pub type fmi2Type = c_int;
/// `fmi2ModelExchange`.
pub const fmi2ModelExchange: fmi2Type = 0;
/// `fmi2CoSimulation`.
pub const fmi2CoSimulation: fmi2Type = 1;

/// `fmi2StatusKind` (passed as `int`).
pub type fmi2StatusKind = c_int;
/// `fmi2DoStepStatus`.
pub const fmi2DoStepStatus: fmi2StatusKind = 0;
/// `fmi2PendingStatus`.
pub const fmi2PendingStatus: fmi2StatusKind = 1;
/// `fmi2LastSuccessfulTime`.
pub const fmi2LastSuccessfulTime: fmi2StatusKind = 2;
/// `fmi2Terminated`.
pub const fmi2Terminated: fmi2StatusKind = 3;

/// `fmi2CallbackLogger`: `void (*)(fmi2ComponentEnvironment, fmi2String instanceName,
/// fmi2Status, fmi2String category, fmi2String message, ...)` — a C-variadic function; the
/// message is a printf format, so this FMU always passes `"%s"` and the text.
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
>;
/// `fmi2CallbackAllocateMemory`: `void* (*)(size_t nobj, size_t size)`.
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
/// `fmi2CallbackFreeMemory`: `void (*)(void*)`.
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
/// `fmi2StepFinished`: `void (*)(fmi2ComponentEnvironment, fmi2Status)`.
pub type fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>;

/// `fmi2CallbackFunctions`. This FMU never uses the memory functions
/// (`canNotUseMemoryManagementFunctions = true`) nor `stepFinished` (no asynchronous steps).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct fmi2CallbackFunctions {
    /// The logger (may be NULL: then nothing is logged).
    pub logger: fmi2CallbackLogger,
    /// Memory allocation (unused).
    pub allocateMemory: fmi2CallbackAllocateMemory,
    /// Memory release (unused).
    pub freeMemory: fmi2CallbackFreeMemory,
    /// Asynchronous step completion (unused).
    pub stepFinished: fmi2StepFinished,
    /// Passed back to the logger.
    pub componentEnvironment: fmi2ComponentEnvironment,
}

/// `fmi2TypesPlatform`.
pub const TYPES_PLATFORM: &std::ffi::CStr = c"default";
/// `fmi2Version`.
pub const VERSION: &std::ffi::CStr = c"2.0";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn abi_sizes() {
        let p = std::mem::size_of::<*const c_void>();
        assert_eq!(
            std::mem::size_of::<fmi2Status>(),
            std::mem::size_of::<c_int>()
        );
        assert_eq!(std::mem::size_of::<fmi2CallbackFunctions>(), 5 * p);
        assert_eq!(std::mem::size_of::<fmi2CallbackLogger>(), p);
    }
}
