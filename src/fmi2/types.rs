//! The C types of `fmi2TypesPlatform.h` and `fmi2FunctionTypes.h` (FMI 2.0.4), bit-exact.
//!
//! Each declaration is written once, through the macros below, which define the Rust item
//! and record its tokens in a table ([`TYPEDEFS`], [`ENUMS`], [`STRUCTS`]); the C header
//! `tests/c/fmi2_abi.h` is generated from these tables ([`super::c_header`]), so the header
//! cannot drift from the types the exports are compiled with.
//!
//! Enumerations that the importer passes *in* (`fmi2Type`, `fmi2StatusKind`) are plain
//! `c_int`s with constants, so an out-of-range value from C is an error, not undefined
//! behaviour. `fmi2Status`, which the FMU returns, is a `#[repr(C)]` enum.
#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]
use std::ffi::{c_char, c_int, c_uint, c_void};

/// One C declaration recorded from its Rust tokens: a name, and the Rust source text of its
/// type (or of each field or constant). [`super::c_header`] turns the text into C.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Declaration {
    /// The C (and Rust) name.
    pub name: &'static str,
    /// The comment written above it in the header (the Rust doc comment).
    pub doc: &'static str,
    /// What is declared, as Rust source text.
    pub body: Body,
}

/// What a [`Declaration`] declares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Body {
    /// `typedef <type> <name>;`: the Rust type's source text.
    Typedef(&'static str),
    /// `typedef enum { ... } <name>;`: the variants with their values' source text.
    Enum(&'static [(&'static str, &'static str)]),
    /// `typedef struct { ... } <name>;`: the fields with their types' source text.
    Struct(&'static [(&'static str, &'static str)]),
}

macro_rules! typedefs {
    ($(#[doc = $tdoc:literal])+ $table:ident; $( $(#[doc = $doc:literal])+ $name:ident = $ty:ty; )*) => {
        $( $(#[doc = $doc])+ pub type $name = $ty; )*
        $(#[doc = $tdoc])+
        pub const $table: &[Declaration] = &[
            $( Declaration { name: stringify!($name), doc: concat!($($doc, "\n"),+), body: Body::Typedef(stringify!($ty)) }, )*
        ];
    };
}

typedefs! {
    /// The scalar and pointer typedefs, in declaration order.
    TYPEDEFS;
    /// The instance pointer returned by `fmi2Instantiate`.
    fmi2Component = *mut c_void;
    /// The importer's pointer passed back to the callbacks.
    fmi2ComponentEnvironment = *mut c_void;
    /// A pointer to an FMU-state snapshot.
    fmi2FMUstate = *mut c_void;
    /// A value reference (`unsigned int`).
    fmi2ValueReference = c_uint;
    /// A Real value (`double`).
    fmi2Real = f64;
    /// An Integer value (`int`).
    fmi2Integer = c_int;
    /// A Boolean value (`int`: `fmi2True` or `fmi2False`).
    fmi2Boolean = c_int;
    /// One character of a string (`char`).
    fmi2Char = c_char;
    /// A NUL-terminated string (`const char*`).
    fmi2String = *const fmi2Char;
    /// One byte of a serialized FMU state (`char`).
    fmi2Byte = c_char;
}

/// `fmi2True`.
pub const fmi2True: fmi2Boolean = 1;
/// `fmi2False`.
pub const fmi2False: fmi2Boolean = 0;

macro_rules! enums {
    (
        $(#[doc = $sdoc:literal])+ returned $status:ident { $( $(#[doc = $vdoc:literal])+ $v:ident = $x:literal, )* }
        $( $(#[doc = $doc:literal])+ passed $name:ident { $( $(#[doc = $pdoc:literal])+ $p:ident = $px:literal, )* } )*
    ) => {
        $(#[doc = $sdoc])+
        #[repr(C)]
        #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
        pub enum $status {
            $( $(#[doc = $vdoc])+ $v = $x, )*
        }
        $(
            $(#[doc = $doc])+
            pub type $name = c_int;
            $( $(#[doc = $pdoc])+ pub const $p: $name = $px; )*
        )*
        /// The enumerations, in declaration order.
        pub const ENUMS: &[Declaration] = &[
            Declaration { name: stringify!($status), doc: concat!($($sdoc, "\n"),+), body: Body::Enum(&[$( (stringify!($v), stringify!($x)), )*]) },
            $( Declaration { name: stringify!($name), doc: concat!($($doc, "\n"),+), body: Body::Enum(&[$( (stringify!($p), stringify!($px)), )*]) }, )*
        ];
    };
}

enums! {
    /// The status every call returns.
    returned fmi2Status {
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
    /// The interface type asked for at instantiation (passed as `int`: an out-of-range
    /// value is an error, not undefined behaviour).
    passed fmi2Type {
        /// Model Exchange (not provided by this FMU).
        fmi2ModelExchange = 0,
        /// Co-Simulation.
        fmi2CoSimulation = 1,
    }
    /// The status asked for by the `fmi2Get*Status` functions (passed as `int`).
    passed fmi2StatusKind {
        /// Status of an asynchronous `fmi2DoStep`.
        fmi2DoStepStatus = 0,
        /// Description of a pending asynchronous step.
        fmi2PendingStatus = 1,
        /// The last communication point the slave reached.
        fmi2LastSuccessfulTime = 2,
        /// Whether the slave wants the simulation to stop.
        fmi2Terminated = 3,
    }
}

typedefs! {
    /// The callback typedefs (after `fmi2Status`, which they use), in declaration order.
    CALLBACKS;
    /// The logger, `void (*)(fmi2ComponentEnvironment, fmi2String instanceName, fmi2Status,
    /// fmi2String category, fmi2String message, ...)`: a C-variadic function whose message is
    /// a printf format, so this FMU always passes `"%s"` and the text.
    fmi2CallbackLogger = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...)>;
    /// Memory allocation, `calloc`-like (never called by this FMU).
    fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
    /// Memory release (never called by this FMU).
    fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
    /// Completion of an asynchronous step (never called: no asynchronous steps).
    fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>;
}

macro_rules! structs {
    ($( $(#[doc = $doc:literal])+ $name:ident { $( $(#[doc = $fdoc:literal])+ $field:ident: $ty:ty, )* } )*) => {
        $(
            $(#[doc = $doc])+
            #[repr(C)]
            #[derive(Debug, Clone, Copy)]
            pub struct $name {
                $( $(#[doc = $fdoc])+ pub $field: $ty, )*
            }
        )*
        /// The structs, in declaration order.
        pub const STRUCTS: &[Declaration] = &[
            $( Declaration { name: stringify!($name), doc: concat!($($doc, "\n"),+), body: Body::Struct(&[$( (stringify!($field), stringify!($ty)), )*]) }, )*
        ];
    };
}

structs! {
    /// The importer's callbacks, given to `fmi2Instantiate` (copied by the FMU). This FMU
    /// never uses the memory functions (`canNotUseMemoryManagementFunctions = true`) nor
    /// `stepFinished` (no asynchronous steps).
    fmi2CallbackFunctions {
        /// The logger (may be NULL: then nothing is logged).
        logger: fmi2CallbackLogger,
        /// Memory allocation (unused).
        allocateMemory: fmi2CallbackAllocateMemory,
        /// Memory release (unused).
        freeMemory: fmi2CallbackFreeMemory,
        /// Asynchronous step completion (unused).
        stepFinished: fmi2StepFinished,
        /// Passed back to the logger.
        componentEnvironment: fmi2ComponentEnvironment,
    }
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
