//! The FMI 2.0 Co-Simulation adapter: the C interface (the only place with `unsafe` code),
//! the FMI 2.0 state machine and the FMI 2.0 modelDescription.xml, over the version-neutral
//! [`crate::model`].
//!
//! - [`types`]: the C types of the FMI 2.0 headers, each declared once;
//! - [`exports`]: the `#[no_mangle]` functions, each one delegation through [`guard`];
//! - [`guard`]: NULL check, panic barrier, state-machine check, status and logging;
//! - [`calls`]: the bodies: pointer conversion and delegation to [`crate::model::Instance`];
//! - [`state_machine`]: which function is allowed in which lifecycle phase, FMI 2.0 names;
//! - [`model_description`]: the modelDescription.xml writer;
//! - [`c_header`]: the C header generated from [`types`] and [`exports`];
//! - [`logger`]: calling the importer's variadic logger with `"%s"`;
//! - [`ffi_util`]: NULL-safe slices and string copies.
pub mod c_header;
pub mod calls;
pub mod exports;
pub mod ffi_util;
pub mod guard;
pub mod logger;
pub mod model_description;
pub mod state_machine;
pub mod types;
