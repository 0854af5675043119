//! The FMI 2.0 Co-Simulation C interface: the only place with `unsafe` code.
//!
//! - [`types`]: the C types of the FMI 2.0 headers;
//! - [`exports`]: the `#[no_mangle]` functions, one-line delegations to [`calls`];
//! - [`calls`]: pointer conversion and delegation to [`crate::model::Instance`];
//! - [`guard`]: NULL check, panic barrier, state-machine check, status and logging;
//! - [`logger`]: calling the importer's variadic logger with `"%s"`;
//! - [`ffi_util`]: NULL-safe slices and string copies.
pub mod calls;
pub mod exports;
pub mod ffi_util;
pub mod guard;
pub mod logger;
pub mod types;
