//! # vbi-physics — the finite-element vehicle–bridge interaction core
//!
//! Ju & Lin (2007), section 4: a 2-D frame bridge (deck and piers), vehicles built from lumped
//! masses, spring-dampers, rigid links and moving wheel elements, solved together by Newmark's
//! method, with braking and acceleration through relative longitudinal DOFs and inertia forces
//! `−m·a0`.
//!
//! Knows nothing of FMI (the crate `vehicle_bridge` wraps it as an FMU) and holds no `unsafe`.
//! Its errors name physical quantities through typed parameter ids ([`error::Param`]); the FMU
//! layer maps them to its variable names. Conventions used everywhere (the contract's frame):
//!
//! - global X along the deck in the direction of travel, Z vertical **up**;
//! - rotations are about Y, positive counter-clockwise when X points right and Z up, so a beam
//!   node rotation is `theta = dw/dx` and a vehicle pitch is positive **nose-up**;
//! - vertical displacements positive up (a sagging deck reads negative), longitudinal
//!   displacements positive in the direction of travel;
//! - SI units throughout (m, kg, s, N, Pa).
//!
//! The paper writes its equations with z down and the pitch positive front-down; the
//! conversion happens only in the semi-theoretical scheme of the `vbi-validation` crate, which
//! follows the paper literally.
//!
//! Entry point: [`Simulation`] built from a [`SimulationConfig`].
//!
//! The crate cannot reach the FMU layer: `vehicle_bridge` is not among its dependencies, so
//! this does not compile (tests/layering.rs keeps the dependency list as it is):
//!
//! ```compile_fail
//! use vehicle_bridge::model::variables::VARIABLES;
//! ```
#![forbid(unsafe_code)]

pub mod assembly;
pub mod bridge_solve;
pub mod config;
pub mod coupled;
pub mod damping;
mod dense_eigen;
pub mod element;
pub mod error;
pub mod kinematics;
pub mod mesh;
pub mod modal;
pub mod modal_exact;
pub mod newmark;
pub mod outputs;
pub mod rigid_link;
pub mod roughness;
pub mod sparse;
pub mod state;
pub mod vehicle;

pub use bridge_solve::BridgeSolve;
pub use config::{
    BridgeConfig, BridgeModel, ModeIntegration, ModeSelection, Section, SimulationConfig, SolvePath,
};
pub use coupled::{AccelerationInput, Counters, Simulation};
pub use error::{Param, PhysicsError};
pub use newmark::NewmarkParams;
pub use outputs::{DeckResponse, Kin, PierBaseForces};
pub use roughness::{Iso8608, RoadProfile};
pub use state::State;
pub use vehicle::{TwoAxleParams, TwoAxleResponse, VehicleConfig, VehicleKind, VehicleView};
