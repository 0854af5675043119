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
//!    unsafe)     table, state  braking; no FMI, no unsafe)
//!                machine)
//! ```
//!
//! - [`physics`]: the finite-element core (frame bridge, moving wheel elements, spring-dampers,
//!   lumped masses, rigid links, Newmark time stepping, the paper's semi-theoretical scheme).
//! - [`model`]: FMI semantics in safe Rust: the variable table (the single source of truth of
//!   the modelDescription), parameter validation, the state machine and FMU-state snapshots.
//! - [`fmi2`]: the exported FMI 2.0 C functions, each a thin guarded delegation into [`model`].
#![warn(missing_docs)]
#![deny(unsafe_op_in_unsafe_fn)]

pub mod fmi2;
pub mod model;
