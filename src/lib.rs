//! # vehicle_bridge — vehicle–bridge interaction with braking and acceleration
//!
//! An FMI 2.0 Co-Simulation FMU of the finite-element vehicle–bridge interaction (VBI) model of
//! Ju & Lin (2007), "A finite element model of vehicle-bridge interaction considering braking and
//! acceleration".
//!
//! Three layers, dependencies pointing one way:
//!
//! ```text
//!   fmi2  ──►  model  ──►  physics
//!   (C ABI,     (variable     (finite elements, Newmark, vehicles,
//!    unsafe,     table,        braking; no FMI, no unsafe)
//!    state       lifecycle,
//!    machine,    instance;
//!    XML)        no FMI version)
//! ```
//!
//! - [`vbi_physics`] (crates/physics): the finite-element core (frame bridge, moving wheel
//!   elements, spring-dampers, lumped masses, rigid links, Newmark time stepping).
//! - [`model`]: the FMU model in safe Rust, independent of the FMI version: the variable table
//!   (the single source of truth of the modelDescription), parameter validation, the
//!   lifecycle phases, the instance's operations and FMU-state snapshots.
//! - [`fmi2`]: the FMI 2.0 adapter: the exported C functions (each a guarded delegation into
//!   [`model`]), the FMI 2.0 state machine over the model's phases, the modelDescription.xml
//!   writer and the generated C header.
#![warn(missing_docs)]
#![deny(unsafe_op_in_unsafe_fn)]

pub mod fmi2;
pub mod model;
