//! The FMU model in safe Rust, independent of the FMI version: the variable table (the single
//! source of truth of the modelDescription), parameter validation, the lifecycle phases, the
//! instance and its operations, and FMU-state snapshots. No `unsafe`, no C types, no FMI
//! function names: the [`crate::fmi2`] adapter wraps this (its state machine, function
//! names and XML writer are its own).
#![forbid(unsafe_code)]

pub mod build;
pub mod contact_watch;
pub mod description;
pub mod error;
pub mod fmu_state;
pub mod guid;
pub mod instance;
pub mod layout;
pub mod lifecycle;
pub mod logging;
pub mod outputs;
pub mod params;
pub mod units;
pub mod uri;
pub mod values;
pub mod variables;
pub mod vehicle_file;

pub use error::ModelError;
pub use guid::guid;
pub use instance::Instance;
pub use lifecycle::Phase;
