//! FMI semantics in safe Rust: the variable table (the single source of truth of the
//! modelDescription), parameter validation, the Co-Simulation state machine, the instance and
//! FMU-state snapshots. No `unsafe`, no C types: the [`crate::fmi2`] layer wraps this.
#![forbid(unsafe_code)]

pub mod description;
pub mod error;
pub mod fmu_state;
pub mod guid;
pub mod instance;
pub mod logging;
pub mod outputs;
pub mod params;
pub mod state_machine;
pub mod units;
pub mod uri;
pub mod values;
pub mod variables;

pub use description::model_description_xml;
pub use error::ModelError;
pub use guid::guid;
pub use instance::Instance;
