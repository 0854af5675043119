//! The finite-element scheme of the paper (section 4): bridge and vehicles solved together
//! by Newmark's method, with braking and acceleration through relative longitudinal DOFs and
//! inertia forces `−m·a0` (section 4.4).
//!
//! ```
//! use vbi_physics::{AccelerationInput, Simulation, SimulationConfig};
//! let mut sim = Simulation::new(SimulationConfig::paper_example2()).unwrap();
//! // Brake at 5 m/s² for 0.1 s in steps of 10 ms (substeps of dt = 1 ms).
//! for _ in 0..10 {
//!     sim.step(0.01, &[AccelerationInput::held(-5.0)]).unwrap();
//! }
//! let v = sim.vehicle(0);
//! assert!((v.motion().v - 29.5).abs() < 1e-12);
//! let (_, r1x) = v.wheel_force(0);
//! assert!(r1x > 0.0); // braking pushes the deck forward
//! ```
mod contact;
mod contact_system;
mod crossing;
mod dense;
mod low_rank;
mod modal_step;
mod operator;
mod response;

pub use contact::{shape_at, ContactShape, ContactSpec};
pub use low_rank::ColumnCache;

use super::assembly::BridgeMatrices;
use super::config::{BridgeModel, ModeIntegration, ModeSelection, SimulationConfig};
use super::damping::{natural_frequencies, Rayleigh};
use super::error::PhysicsError;
use super::kinematics::{effective_acceleration, AveragedMotion};
use super::mesh::Mesh;
use super::modal::ModalBasis;
use super::state::{ContactState, Dofs, State, VehicleState};
use super::vehicle::{Direction, VehicleModel};
use operator::{Reuse, StepFailure, StepOperator};

/// The averaged acceleration input of one vehicle over a step: `a0(τ) = a0 + slope·τ` for τ
/// from the start of the step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AccelerationInput {
    /// a0 at the start of the step (m/s²; negative is braking).
    pub a0: f64,
    /// da0/dt over the step (m/s³); 0 holds a0.
    pub slope: f64,
}

impl AccelerationInput {
    /// a0 held over the step.
    pub fn held(a0: f64) -> Self {
        AccelerationInput { a0, slope: 0.0 }
    }
}

/// Solver counters, for tests and diagnostics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counters {
    /// Numeric factorizations of an effective matrix (bridge or coupled).
    pub numeric_factorizations: u64,
    /// Solves with a bridge factor for new columns of its inverse (low-rank path).
    pub column_solves: u64,
    /// Newmark steps.
    pub steps: u64,
}

/// One vehicle of the simulation: its model, where its DOFs start in the global vehicle DOF
/// vector and where its contacts start in the contact list.
#[derive(Debug, Clone)]
pub struct VehicleBlock {
    /// The assembled vehicle.
    pub model: VehicleModel,
    /// Index of its first DOF in the global vehicle DOF vector.
    pub offset: usize,
    /// Index of its first contact; it has two per wheel (vertical, longitudinal).
    pub first_contact: usize,
}

impl VehicleBlock {
    /// The range of its contacts in the contact list.
    pub fn contacts(&self) -> std::ops::Range<usize> {
        self.first_contact..self.first_contact + 2 * self.model.wheels.len()
    }
}

/// Preallocated per-step vectors.
#[derive(Debug, Clone)]
struct Workspace {
    shapes: Vec<ContactShape>,
    targets: Vec<f64>,
    /// Wheel positions at the start of the substep.
    positions: Vec<f64>,
    /// The bridge load change of the deck-end crossings in a substep.
    crossing_force: Vec<f64>,
    rhs_bridge: Vec<f64>,
    rhs_vehicle: Vec<f64>,
    predictor_mass: Vec<f64>,
    predictor_damping: Vec<f64>,
}

/// What the simulation is of, fixed from its build: the configuration, the bridge's mesh and
/// matrices, its damping, the vehicles and their contacts. Step operators are built for it and
/// step it.
#[derive(Debug)]
pub struct Model {
    /// The configuration it was built from.
    pub config: SimulationConfig,
    /// The bridge's finite elements and DOF numbering.
    pub mesh: Mesh,
    /// The bridge's stiffness and mass matrices.
    pub bridge: BridgeMatrices,
    /// The bridge's Rayleigh damping coefficients.
    pub rayleigh: Rayleigh,
    /// The vehicles, with where their DOFs and contacts start.
    pub vehicles: Vec<VehicleBlock>,
    /// Every wheel's contacts (vertical and longitudinal), vehicle after vehicle.
    pub contacts: Vec<ContactSpec>,
    /// The kept modes of a modal bridge (`None`: the bridge's state is its finite-element
    /// DOFs).
    pub modal: Option<ModalBasis>,
}

impl Model {
    /// The number of the bridge's coordinates in the state: its free finite-element DOFs, or
    /// its modes.
    pub fn bridge_coordinates(&self) -> usize {
        self.modal
            .as_ref()
            .map_or(self.mesh.n_free, ModalBasis::modes)
    }

    /// The road displacement `N·u` under a contact's shape for the bridge coordinates `q`.
    pub fn road_under(&self, shape: &ContactShape, q: &[f64]) -> f64 {
        match &self.modal {
            Some(basis) => shape
                .entries()
                .map(|(dof, w)| w * basis.value(dof, q))
                .sum(),
            None => shape.apply(q),
        }
    }

    /// Adds `M⁻¹ f` for the finite-element load `f` to the bridge accelerations `a` (in the
    /// bridge's coordinates; modal: `Φᵀ f`, the modal mass being I). `f` is left as scratch.
    fn add_mass_solve(&self, masses: &mut crossing::MassInverses, f: &mut [f64], a: &mut [f64]) {
        match &self.modal {
            Some(basis) => basis.project_add(f, a),
            None => {
                masses.bridge.solve_in_place(f);
                for (a, da) in a.iter_mut().zip(f.iter()) {
                    *a += da;
                }
            }
        }
    }
}

/// A running simulation of the finite-element scheme.
#[derive(Debug)]
pub struct Simulation {
    model: Model,
    operator: StepOperator,
    /// An operator for a substep length other than dt (uneven communication steps).
    other_operator: Option<StepOperator>,
    /// An operator for the part of a substep before or after a deck-end crossing (the exact
    /// time rule lands the crossings on substep ends).
    crossing_operator: Option<StepOperator>,
    work: Workspace,
    /// Factor of the bridge mass matrix and inverse vehicle mass matrices, for consistent
    /// accelerations at t = 0 and at deck-end crossings.
    masses: crossing::MassInverses,
    state: State,
    initial: State,
    counters: Counters,
    /// Per contact, the integral of its force over time since the build (N·s).
    impulses: Vec<f64>,
    /// Per contact, the extremes of its force since they were last cleared.
    extremes: Vec<ForceExtremes>,
    /// What the outputs of a modal bridge read of the current state.
    readout: std::sync::Mutex<response::Readout>,
}

/// Relative tolerance under which a substep counts as equal to dt.
const SAME_STEP: f64 = 1e-12;

/// The shortest part of a substep that a deck-end crossing splits off, as a fraction of dt: a
/// crossing closer than this to a substep's start stays inside the substep (its impulse is
/// exact anyway, `crossing.rs`; what is left is the deck end's displacement taken up to
/// 1e-3·dt late), one closer than this to its end ends the part this much early, and no step
/// is taken so short that its Newmark matrix swamps the stiffness.
const SHORTEST_PART: f64 = 1e-3;

/// Which operator a substep uses.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Part {
    /// A whole substep of dt.
    Main,
    /// A whole substep of another length (`other_operator`).
    Other,
    /// The part of a substep before or after a deck-end crossing (`crossing_operator`).
    Crossing,
}

impl Simulation {
    /// Builds the mesh, the matrices, the vehicles and the factorization for `config.dt`.
    pub fn new(config: SimulationConfig) -> Result<Simulation, PhysicsError> {
        config.validate()?;
        let mesh = Mesh::viaduct(&config.bridge);
        Self::with_mesh(config, mesh)
    }

    /// Like [`Simulation::new`], on a mesh of the caller's (for verification beams); the
    /// bridge parameters of `config` other than the damping ratio are then not used.
    pub fn with_mesh(config: SimulationConfig, mesh: Mesh) -> Result<Simulation, PhysicsError> {
        config.validate()?;
        let bridge = BridgeMatrices::assemble(&mesh);
        let rayleigh = if config.bridge.damping_ratio > 0.0 {
            let omega = natural_frequencies(&bridge, 2)?;
            Rayleigh::from_two_frequencies(config.bridge.damping_ratio, omega[0], omega[1])
        } else {
            Rayleigh::default()
        };
        let mut vehicles = Vec::with_capacity(config.vehicles.len());
        let mut contacts = Vec::new();
        let mut offset = 0;
        for (index, params) in config.vehicles.iter().enumerate() {
            let model = params.kind.assemble();
            let first_contact = contacts.len();
            let loads = model.static_wheel_loads(config.g)?;
            for (wheel, load) in model.wheels.iter().zip(loads) {
                for (direction, k, dof, p) in [
                    (
                        Direction::Vertical,
                        wheel.k_vertical,
                        wheel.node.dofs[1],
                        load,
                    ),
                    (
                        Direction::Longitudinal,
                        wheel.k_longitudinal,
                        wheel.node.dofs[0],
                        0.0,
                    ),
                ] {
                    contacts.push(ContactSpec {
                        vehicle: index,
                        wheel_offset: wheel.offset,
                        direction,
                        k,
                        static_force: p,
                        vehicle_dof: offset + dof,
                        local_dof: dof,
                    });
                }
            }
            let n = model.n_dofs();
            vehicles.push(VehicleBlock {
                model,
                offset,
                first_contact,
            });
            offset += n;
        }
        let mut counters = Counters::default();
        let accurate = |basis: ModalBasis| {
            basis.check_accuracy(&bridge, config.dt)?;
            Ok::<_, PhysicsError>(basis)
        };
        let modal = match config.bridge_model {
            BridgeModel::FiniteElement => {
                let n_free = bridge.stiffness.n();
                let every_mode = config
                    .mode_integration
                    .steps_every_mode(n_free, config.solve_path)?;
                match every_mode.then(|| {
                    ModalBasis::new(&bridge, ModeSelection::Count(n_free)).and_then(accurate)
                }) {
                    None => None,
                    Some(Ok(basis)) => Some(basis),
                    // "auto" steps by Newmark's rule a bridge whose modes are not at hand.
                    Some(Err(PhysicsError::InaccurateModes { .. }))
                        if config.mode_integration == ModeIntegration::Auto =>
                    {
                        None
                    }
                    Some(Err(e)) => return Err(e),
                }
            }
            BridgeModel::Modal(selection) => Some(accurate(ModalBasis::new(&bridge, selection)?)?),
        };
        let mut config = config;
        config.mode_integration = config.mode_integration.resolved(modal.is_some());
        let model = Model {
            config,
            mesh,
            bridge,
            rayleigh,
            vehicles,
            contacts,
            modal,
        };
        let operator =
            StepOperator::new(&model, model.config.dt, Reuse::Many, &mut counters, None)?;
        let Model {
            config,
            mesh,
            bridge,
            vehicles,
            contacts,
            ..
        } = &model;
        let n_b = model.bridge_coordinates();
        let m = contacts.len();
        let work = Workspace {
            shapes: vec![ContactShape::default(); m],
            targets: vec![0.0; m],
            positions: vec![0.0; m],
            crossing_force: vec![0.0; mesh.n_free],
            rhs_bridge: vec![0.0; n_b],
            rhs_vehicle: vec![0.0; offset],
            predictor_mass: vec![0.0; n_b.max(offset)],
            predictor_damping: vec![0.0; n_b.max(offset)],
        };
        let mut initial = State {
            time: 0.0,
            steps: 0,
            bridge: Dofs::zeros(n_b),
            vehicles: vehicles
                .iter()
                .zip(&config.vehicles)
                .map(|(b, p)| VehicleState {
                    motion: AveragedMotion {
                        x: p.x0,
                        v: p.v0,
                        a: 0.0,
                    },
                    dofs: Dofs::zeros(b.model.n_dofs()),
                })
                .collect(),
            contacts: contacts
                .iter()
                .map(|c| {
                    let x = c.wheel_x(config.vehicles[c.vehicle].x0);
                    ContactState {
                        on_deck: mesh.locate_on_deck(x).is_some(),
                        offset: 0.0,
                        force: c.static_force,
                    }
                })
                .collect(),
        };
        let mut masses = crossing::MassInverses::new(bridge, vehicles)?;
        initial.bridge.a = initial_bridge_acceleration(&model, &initial, &mut masses);
        // A net: no step starts from accelerations that are not finite. The mass factor and
        // the modes' check refuse every bridge found to give them (piers of 5e-324 kg/m, of
        // 1.17e-307 kg/m stepped in their modes), so no test reaches this.
        if !initial.is_finite() {
            return Err(PhysicsError::NotPositiveDefinite {
                matrix: "bridge mass",
            });
        }
        let impulses = vec![0.0; contacts.len()];
        let extremes = vec![ForceExtremes::CLEARED; contacts.len()];
        Ok(Simulation {
            impulses,
            extremes,
            model,
            operator,
            other_operator: None,
            crossing_operator: None,
            work,
            masses,
            state: initial.clone(),
            initial,
            counters,
            readout: Default::default(),
        })
    }

    /// The configuration.
    pub fn config(&self) -> &SimulationConfig {
        &self.model.config
    }

    /// The mesh.
    pub fn mesh(&self) -> &Mesh {
        &self.model.mesh
    }

    /// The bridge's stiffness and mass matrices.
    pub fn bridge_matrices(&self) -> &BridgeMatrices {
        &self.model.bridge
    }

    /// The kept modes of a modal bridge (`None` for the finite-element bridge).
    pub fn modal(&self) -> Option<&ModalBasis> {
        self.model.modal.as_ref()
    }

    /// The Rayleigh coefficients in use.
    pub fn rayleigh(&self) -> Rayleigh {
        self.model.rayleigh
    }

    /// The vehicles.
    pub fn vehicles(&self) -> &[VehicleBlock] {
        &self.model.vehicles
    }

    /// The contact springs, per vehicle, per wheel, vertical then longitudinal.
    pub fn contacts(&self) -> &[ContactSpec] {
        &self.model.contacts
    }

    /// Simulation time (s).
    pub fn time(&self) -> f64 {
        self.state.time
    }

    /// The whole time-stepping state.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// Restores a state taken from this simulation (or one with the same model), exactly. A
    /// state that holds non-finite numbers is refused: no step can continue from it.
    pub fn restore(&mut self, state: &State) -> Result<(), PhysicsError> {
        self.check_shape(state)?;
        if !state.is_finite() {
            return Err(PhysicsError::CorruptState {
                reason: "the state holds non-finite numbers".into(),
            });
        }
        self.install_state(state);
        Ok(())
    }

    /// Restores the state a failed step left (it may hold non-finite numbers) so that its
    /// values can be read as they were; the shapes are checked as by [`Simulation::restore`].
    /// A step from it fails again as diverged: restore a state from before the failure to
    /// continue.
    pub fn restore_failed(&mut self, state: &State) -> Result<(), PhysicsError> {
        self.check_shape(state)?;
        self.install_state(state);
        Ok(())
    }

    /// Whether `state` has the shape of this simulation's states.
    fn check_shape(&self, state: &State) -> Result<(), PhysicsError> {
        let check = |what, expected: usize, found: usize| {
            if expected == found {
                Ok(())
            } else {
                Err(PhysicsError::StateMismatch {
                    what,
                    expected,
                    found,
                })
            }
        };
        check("bridge DOFs", self.initial.bridge.len(), state.bridge.len())?;
        check(
            "bridge velocities",
            self.initial.bridge.len(),
            state.bridge.v.len(),
        )?;
        check(
            "bridge accelerations",
            self.initial.bridge.len(),
            state.bridge.a.len(),
        )?;
        check(
            "vehicles",
            self.initial.vehicles.len(),
            state.vehicles.len(),
        )?;
        for (a, b) in self.initial.vehicles.iter().zip(&state.vehicles) {
            check("vehicle DOFs", a.dofs.len(), b.dofs.len())?;
            check("vehicle velocities", a.dofs.len(), b.dofs.v.len())?;
            check("vehicle accelerations", a.dofs.len(), b.dofs.a.len())?;
        }
        check(
            "contacts",
            self.initial.contacts.len(),
            state.contacts.len(),
        )
    }

    fn install_state(&mut self, state: &State) {
        self.state.clone_from(state);
        self.state_changed();
    }

    /// Back to the initial state at t = 0 (factorizations are kept).
    pub fn reset(&mut self) {
        self.state.clone_from(&self.initial);
        self.state_changed();
    }

    /// Forgets what the outputs read of the previous state.
    fn state_changed(&mut self) {
        self.readout
            .get_mut()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .clear();
    }

    /// Solver counters.
    pub fn counters(&self) -> Counters {
        self.counters
    }

    /// Deck length (m).
    pub fn deck_length(&self) -> f64 {
        self.model.mesh.deck_length()
    }

    /// Number of piers.
    pub fn pier_count(&self) -> usize {
        self.model.mesh.piers.len()
    }

    /// Advances by `h` with one input per vehicle, in substeps of at most dt, landing exactly
    /// on t + h. A step shorter than 1e-9·dt only advances the clock (a Newmark step that short
    /// would lose all precision in the accelerations).
    pub fn step(&mut self, h: f64, inputs: &[AccelerationInput]) -> Result<(), PhysicsError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(PhysicsError::BadInput {
                name: "step size",
                value: h,
            });
        }
        if inputs.len() != self.model.vehicles.len() {
            return Err(PhysicsError::StateMismatch {
                what: "acceleration inputs",
                expected: self.model.vehicles.len(),
                found: inputs.len(),
            });
        }
        for input in inputs {
            for value in [input.a0, input.slope] {
                if !value.is_finite() {
                    return Err(PhysicsError::BadInput { name: "a0", value });
                }
            }
        }
        self.state_changed();
        let t_end = self.state.time + h;
        let dt = self.model.config.dt;
        if h < 1e-9 * dt {
            self.state.time = t_end;
            return Ok(());
        }
        let n = ((h / dt) * (1.0 - 1e-12)).ceil().max(1.0) as u64;
        let sub = h / n as f64;
        let use_main = (sub - dt).abs() <= SAME_STEP * dt;
        if !use_main && self.other_operator.as_ref().is_none_or(|o| o.dt() != sub) {
            let op = StepOperator::new(
                &self.model,
                sub,
                Reuse::Many,
                &mut self.counters,
                Some(&self.operator),
            )?;
            self.other_operator = Some(op);
        }
        let whole = if use_main { Part::Main } else { Part::Other };
        for i in 0..n {
            let tau = i as f64 * sub;
            if self.model.config.mode_integration == ModeIntegration::Exact {
                self.substep_landing(whole, sub, tau, inputs)?;
            } else {
                self.substep(whole, sub, tau, inputs)?;
            }
        }
        self.state.time = t_end;
        Ok(())
    }

    /// The substep of `sub` from `tau` into the communication step in parts that end where a
    /// wheel crosses a deck end: each crossing then falls on the start of a part, where the
    /// deck end's displacement that the contact spring takes up is that of the crossing
    /// instant and the load steps on with the part's start accelerations. Stepped across, the
    /// crossing cost the exact time rule a few tenths of a percent of the body's motion on
    /// example 2 (docs/validation.md); Newmark's rule, the paper's scheme, steps across it as
    /// it always did.
    fn substep_landing(
        &mut self,
        whole: Part,
        sub: f64,
        tau: f64,
        inputs: &[AccelerationInput],
    ) -> Result<(), PhysicsError> {
        let shortest = SHORTEST_PART * self.model.config.dt;
        let mut done = 0.0;
        loop {
            let rest = sub - done;
            let part = self.next_crossing(tau + done, rest, shortest, inputs);
            if done == 0.0 && part.is_none() {
                return self.substep(whole, sub, tau, inputs);
            }
            let length = part.unwrap_or(rest);
            if self
                .crossing_operator
                .as_ref()
                .is_none_or(|o| o.dt() != length)
            {
                let op = StepOperator::new(
                    &self.model,
                    length,
                    Reuse::Once,
                    &mut self.counters,
                    Some(&self.operator),
                )?;
                self.crossing_operator = Some(op);
            }
            self.substep(Part::Crossing, length, tau + done, inputs)?;
            if part.is_none() {
                return Ok(());
            }
            done += length;
        }
    }

    fn substep(
        &mut self,
        part: Part,
        sub: f64,
        tau: f64,
        inputs: &[AccelerationInput],
    ) -> Result<(), PhysicsError> {
        for (c, spec) in self.model.contacts.iter().enumerate() {
            self.work.positions[c] = spec.wheel_x(self.state.vehicles[spec.vehicle].motion.x);
        }
        for ((v, block), input) in self
            .state
            .vehicles
            .iter_mut()
            .zip(&self.model.vehicles)
            .zip(inputs)
        {
            let a0 = input.a0 + input.slope * tau;
            // A step change of a0 changes the inertia load −M·1_x·a0 at once; the absolute
            // accelerations stay continuous, so the relative longitudinal ones jump by −Δa0
            // (M⁻¹·ΔF = −1_x·Δa0 for any mass matrix). Without this, Newmark would start the
            // step from accelerations in equilibrium with the old a0: a first-order error.
            let jump = effective_acceleration(v.motion.v, a0) - v.motion.a;
            if jump != 0.0 {
                for (a, r) in v.dofs.a.iter_mut().zip(&block.model.longitudinal) {
                    *a -= r * jump;
                }
            }
            // The averaged motion to the end of the substep, exactly.
            v.motion.advance(a0, input.slope, sub);
        }
        self.update_contacts();
        for (i, c) in self.impulses.iter_mut().zip(&self.state.contacts) {
            *i += 0.5 * sub * c.force;
        }
        let operator = match (part, &mut self.other_operator, &mut self.crossing_operator) {
            (Part::Other, Some(op), _) | (Part::Crossing, _, Some(op)) => op,
            _ => &mut self.operator,
        };
        let time = self.state.time + tau + sub;
        operator
            .solve_step(
                &self.model,
                &mut self.state,
                &mut self.work,
                &mut self.counters,
            )
            .map_err(|failure| match failure {
                StepFailure::Singular(system) => PhysicsError::Singular { system, time },
                StepFailure::NonFinite => PhysicsError::NonFinite { time },
            })?;
        self.state.steps += 1;
        self.counters.steps += 1;
        for ((i, e), c) in self
            .impulses
            .iter_mut()
            .zip(self.extremes.iter_mut())
            .zip(&self.state.contacts)
        {
            *i += 0.5 * sub * c.force;
            e.record(c.force, time);
        }
        Ok(())
    }

    /// Per contact (per vehicle, per wheel: vertical then longitudinal, as
    /// [`Simulation::contacts`]), the integral of its force over time since the build (N·s,
    /// trapezoidal over the substeps; not part of the [`State`], so it runs on across a
    /// restore). The difference of two readings over their time interval is the force
    /// averaged over it, whatever the substeps: what a check of the contact forces reads.
    pub fn contact_impulses(&self) -> &[f64] {
        &self.impulses
    }

    /// Per contact (as [`Simulation::contact_impulses`]), the least and greatest force at the
    /// end of any substep since [`Simulation::clear_contact_extremes`] (or the build).
    pub fn contact_extremes(&self) -> &[ForceExtremes] {
        &self.extremes
    }

    /// Starts the contact force extremes afresh.
    pub fn clear_contact_extremes(&mut self) {
        self.extremes.fill(ForceExtremes::CLEARED);
    }
}

/// The least and greatest value of a contact force over some substeps, with their times.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceExtremes {
    /// The least force (N); +inf when no substep was recorded.
    pub min: f64,
    /// When it was reached (s).
    pub at_min: f64,
    /// The greatest force (N); -inf when no substep was recorded.
    pub max: f64,
    /// When it was reached (s).
    pub at_max: f64,
}

impl ForceExtremes {
    /// No substep recorded yet.
    pub const CLEARED: ForceExtremes = ForceExtremes {
        min: f64::INFINITY,
        at_min: 0.0,
        max: f64::NEG_INFINITY,
        at_max: 0.0,
    };

    fn record(&mut self, force: f64, time: f64) {
        if force < self.min {
            (self.min, self.at_min) = (force, time);
        }
        if force > self.max {
            (self.max, self.at_max) = (force, time);
        }
    }
}

/// The bridge accelerations at t = 0 in equilibrium with the static axle loads of the wheels
/// that stand on the deck then, `M·a = −Σ P·Nᵀ` (the bridge is at rest, unloaded, and the
/// vehicle in its static state, so nothing else acts).
fn initial_bridge_acceleration(
    model: &Model,
    initial: &State,
    masses: &mut crossing::MassInverses,
) -> Vec<f64> {
    let mut force = vec![0.0; model.mesh.n_free];
    for spec in &model.contacts {
        let x = spec.wheel_x(initial.vehicles[spec.vehicle].motion.x);
        if let Some(shape) = shape_at(&model.mesh, x, spec.direction) {
            shape.scatter(-spec.static_force, &mut force);
        }
    }
    let mut a = vec![0.0; model.bridge_coordinates()];
    if force.iter().any(|f| *f != 0.0) {
        model.add_mass_solve(masses, &mut force, &mut a);
    }
    a
}
