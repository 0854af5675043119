//! Simulation configuration: the bridge, the vehicles, the integrator. Defaults are the
//! paper's example 2 (the contract's defaults). [`SimulationConfig::validate`] checks every
//! number against its allowed range, naming it by its typed id [`Param`].
use super::bridge_solve::BridgeSolve;
use super::error::check::{count, out_of_range, positive, positive_max};
use super::error::{Param, PhysicsError, SectionField};
use super::newmark::NewmarkParams;
use super::roughness::RoadProfile;
use super::vehicle::VehicleConfig;

/// Largest bridge, in finite elements (deck and piers together).
pub const MAX_BRIDGE_ELEMENTS: usize = 250_000;
/// Smallest time step dt (s): below it the Newmark matrix `M / (beta dt^2)` swamps the
/// stiffness in double precision (and a 1 ms step would need 1e5 substeps).
pub const MIN_DT: f64 = 1e-8;

/// Cross-section and material of a frame member.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    /// Young's modulus E (Pa).
    pub e: f64,
    /// Cross-section area A (m²).
    pub area: f64,
    /// Second moment of area I about Y (m⁴).
    pub inertia: f64,
    /// Mass per unit length (kg/m).
    pub mass_per_length: f64,
}

impl Section {
    /// The paper's section: E = 2e11 Pa, A = 0.2 m², I = 0.03 m⁴, 4e3 kg/m.
    pub const PAPER: Section = Section {
        e: 2e11,
        area: 0.2,
        inertia: 0.03,
        mass_per_length: 4e3,
    };
}

/// The 2-D frame bridge of the contract: a straight continuous deck on piers fixed at their
/// bases and joined rigidly to the deck.
#[derive(Debug, Clone, PartialEq)]
pub struct BridgeConfig {
    /// Number of spans (≥ 1); there are `n_spans + 1` piers.
    pub n_spans: usize,
    /// Span length (m).
    pub span_length: f64,
    /// Pier height from base to deck (m).
    pub pier_height: f64,
    /// Equal deck elements per span (≥ 1).
    pub elements_per_span: usize,
    /// Equal elements per pier (≥ 1).
    pub elements_per_pier: usize,
    /// Deck section.
    pub deck: Section,
    /// Pier section.
    pub pier: Section,
    /// Rayleigh damping ratio on the first two natural frequencies (≥ 0, < 1).
    pub damping_ratio: f64,
}

impl BridgeConfig {
    /// The paper's example 2: three 40 m spans on 15 m piers, 6 elements per span, 4 per pier.
    pub fn paper_example2() -> Self {
        BridgeConfig {
            n_spans: 3,
            span_length: 40.0,
            pier_height: 15.0,
            elements_per_span: 6,
            elements_per_pier: 4,
            deck: Section::PAPER,
            pier: Section::PAPER,
            damping_ratio: 0.0,
        }
    }

    /// The paper's example 1: one 40 m span on 10 m piers.
    pub fn paper_example1() -> Self {
        BridgeConfig {
            n_spans: 1,
            pier_height: 10.0,
            ..Self::paper_example2()
        }
    }

    /// Deck length `n_spans * span_length` (m).
    pub fn deck_length(&self) -> f64 {
        self.n_spans as f64 * self.span_length
    }
}

/// Which linear solver the time stepper uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SolvePath {
    /// The bridge effective matrix factorized once; the moving wheels enter as a low-rank
    /// correction on the contact DOFs (Schur complement). The production path.
    #[default]
    LowRank,
    /// Assemble and factorize the whole coupled matrix every step, as the paper does. The
    /// test oracle.
    Monolithic,
}

/// How the bridge enters the coupled system: its finite-element DOFs, or the lowest natural
/// modes of the same finite-element model (the contract's `solver.bridge`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum BridgeModel {
    /// Every finite-element DOF (`"fe"`).
    #[default]
    FiniteElement,
    /// The lowest modes, mass-normalized (`"modal"`): the bridge's state is its modal
    /// coordinates; deck and pier responses are read back through the mode shapes.
    Modal(ModeSelection),
}

/// Which modes a modal bridge keeps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ModeSelection {
    /// The `n` lowest (`solver.modes`; capped at the DOF count).
    Count(usize),
    /// Every mode up to this natural frequency, in Hz (`solver.fMax`).
    UpTo(f64),
}

/// How a modal bridge's modes are stepped in time (the contract's `solver.modalIntegration`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ModeIntegration {
    /// Newmark's rule with the solver's β and γ, as the finite-element bridge (`"newmark"`):
    /// every mode kept is then the finite-element bridge in other coordinates.
    #[default]
    Newmark,
    /// Each mode the step resolves (ω·dt ≤ [`EXACT_MODE_LIMIT`]) by its exact response to a
    /// load linear over the step, the others by Newmark's rule (`"exact"`): no period error
    /// in the resolved modes ([`crate::modal_exact`]). A finite-element bridge (of at most
    /// [`EVERY_MODE_UP_TO`] free DOFs) is then stepped in all its modes: the same model in
    /// other coordinates.
    Exact,
    /// [`Exact`](Self::Exact) where the bridge's modes are at hand, a modal bridge or a
    /// finite-element one of at most [`EVERY_MODE_UP_TO`] free DOFs on the low-rank path whose
    /// modes pass [`crate::modal::ModalBasis::check_accuracy`]; Newmark's rule otherwise
    /// (`"auto"`, the FMU's default).
    Auto,
}

impl ModeIntegration {
    /// Every rule with its name in the contract (`solver.modalIntegration`).
    pub const NAMES: [(&'static str, ModeIntegration); 3] = [
        ("auto", ModeIntegration::Auto),
        ("newmark", ModeIntegration::Newmark),
        ("exact", ModeIntegration::Exact),
    ];

    /// The rule named `name` ([`ModeIntegration::NAMES`]).
    pub fn from_name(name: &str) -> Option<ModeIntegration> {
        Self::NAMES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|&(_, rule)| rule)
    }

    /// Whether a finite-element bridge of `n_free` DOFs, solved on `path`, is stepped in all
    /// its modes; [`Exact`](Self::Exact) on a larger bridge is an error.
    pub fn steps_every_mode(self, n_free: usize, path: SolvePath) -> Result<bool, PhysicsError> {
        let at_hand = n_free <= EVERY_MODE_UP_TO && path == SolvePath::LowRank;
        match self {
            ModeIntegration::Newmark => Ok(false),
            ModeIntegration::Auto => Ok(at_hand),
            ModeIntegration::Exact if at_hand => Ok(true),
            ModeIntegration::Exact => Err(out_of_range(
                Param::ModeIntegration,
                n_free as f64,
                "\"newmark\" or \"auto\" for a finite-element bridge of more than 500 free DOFs (\"exact\" steps it in all its modes)",
            )),
        }
    }

    /// The rule itself, `Auto` resolved for a bridge whose modes are (`true`) or are not at
    /// hand.
    pub fn resolved(self, modes_at_hand: bool) -> ModeIntegration {
        match self {
            ModeIntegration::Auto if modes_at_hand => ModeIntegration::Exact,
            ModeIntegration::Auto => ModeIntegration::Newmark,
            other => other,
        }
    }
}

/// The largest finite-element bridge (free DOFs) that [`ModeIntegration::Exact`] steps in all
/// its modes: the FMU's initialization, their dense eigensolve included, takes 38 ms at 471 DOFs
/// (against 1.8 ms at example 2's 93) and the mode shapes 2 MB at this size (docs/model.md);
/// larger bridges are stepped by Newmark's rule, or as a modal bridge.
pub const EVERY_MODE_UP_TO: usize = 500;

/// The largest ω·dt of a mode that [`ModeIntegration::Exact`] steps exactly: at least 2π
/// steps per period. Above it the step no longer follows the mode; stepped exactly, a mode
/// beyond the step's Nyquist frequency (ω·dt > π) would fold onto a slow one, while Newmark's
/// rule keeps its response small and below that frequency.
pub const EXACT_MODE_LIMIT: f64 = 1.0;

/// The most modes a modal bridge may keep: the mode shapes take 8 bytes per mode and DOF.
pub const MAX_MODES: usize = 2000;

/// Everything a simulation needs.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationConfig {
    /// The bridge.
    pub bridge: BridgeConfig,
    /// The vehicles, each of its kind, with its own x0, v0 (and its own a0 input when
    /// stepping). `vehicles[0].two_axle_mut()` edits the default vehicle's parameters.
    pub vehicles: Vec<VehicleConfig>,
    /// Newmark constants.
    pub newmark: NewmarkParams,
    /// Time step (s): substeps are at most this long.
    pub dt: f64,
    /// Gravity (m/s²), on the vehicle masses only.
    pub g: f64,
    /// Contact forces continuous across the deck ends (the contract's `contact.continuous`).
    pub contact_continuous: bool,
    /// Road irregularity r(x), surface elevation positive up (m).
    pub roughness: RoadProfile,
    /// Linear solver path.
    pub solve_path: SolvePath,
    /// How the low-rank path solves with the bridge's effective matrix (sparse by default;
    /// `Auto` makes small bridges dense).
    pub bridge_solve: BridgeSolve,
    /// The bridge in its finite-element DOFs (default) or in modal coordinates.
    pub bridge_model: BridgeModel,
    /// How the bridge is stepped in time: Newmark's rule (the default here, the paper's
    /// scheme), or each of its modes exactly (see [`ModeIntegration`]).
    pub mode_integration: ModeIntegration,
}

impl Default for SimulationConfig {
    fn default() -> Self {
        Self::paper_example2()
    }
}

impl SimulationConfig {
    /// The contract's defaults: the paper's example 2 with one vehicle at 30 m/s.
    pub fn paper_example2() -> Self {
        SimulationConfig {
            bridge: BridgeConfig::paper_example2(),
            vehicles: vec![VehicleConfig::paper()],
            newmark: NewmarkParams::AVERAGE_ACCELERATION,
            dt: 1e-3,
            g: 9.81,
            contact_continuous: true,
            roughness: RoadProfile::Flat,
            solve_path: SolvePath::LowRank,
            bridge_solve: BridgeSolve::Sparse,
            bridge_model: BridgeModel::FiniteElement,
            mode_integration: ModeIntegration::Newmark,
        }
    }

    /// Checks every parameter against its allowed range.
    pub fn validate(&self) -> Result<(), PhysicsError> {
        let b = &self.bridge;
        count(Param::SpanCount, b.n_spans)?;
        count(Param::ElementsPerSpan, b.elements_per_span)?;
        count(Param::ElementsPerPier, b.elements_per_pier)?;
        // The cap keeps an instance's memory bounded (docs/reliability.md gives the memory per
        // instance against bridge size) instead of letting a mistyped count exhaust memory (an
        // allocation failure aborts the importer's process; it cannot be reported).
        let elements = b
            .n_spans
            .saturating_mul(b.elements_per_span)
            .saturating_add((b.n_spans + 1).saturating_mul(b.elements_per_pier));
        if elements > MAX_BRIDGE_ELEMENTS {
            return Err(out_of_range(
                Param::SpanCount,
                b.n_spans as f64,
                "small enough for at most 250000 elements (spans * elements per span + (spans + 1) * elements per pier)",
            ));
        }
        positive(Param::SpanLength, b.span_length)?;
        positive(Param::PierHeight, b.pier_height)?;
        section(Param::Deck, &b.deck)?;
        section(Param::Pier, &b.pier)?;
        if !(b.damping_ratio.is_finite() && (0.0..1.0).contains(&b.damping_ratio)) {
            return Err(out_of_range(
                Param::DampingRatio,
                b.damping_ratio,
                ">= 0 and < 1",
            ));
        }
        if self.vehicles.is_empty() {
            return Err(out_of_range(
                Param::VehicleCount,
                0.0,
                "at least one vehicle",
            ));
        }
        for (index, v) in self.vehicles.iter().enumerate() {
            v.validate(index)?;
        }
        positive_max(Param::Gravity, self.g, 1e3).or_else(|e| {
            if self.g == 0.0 {
                Ok(())
            } else {
                Err(e)
            }
        })?;
        if !(self.dt.is_finite() && (MIN_DT..=1.0).contains(&self.dt)) {
            return Err(out_of_range(Param::TimeStep, self.dt, ">= 1e-8 and <= 1 s"));
        }
        self.newmark.validate()?;
        match self.bridge_model {
            BridgeModel::FiniteElement => {}
            BridgeModel::Modal(ModeSelection::Count(n)) => {
                if !(1..=MAX_MODES).contains(&n) {
                    return Err(out_of_range(Param::ModeCount, n as f64, ">= 1 and <= 2000"));
                }
            }
            BridgeModel::Modal(ModeSelection::UpTo(f)) => {
                positive_max(Param::MaxFrequency, f, 1e9)?
            }
        }
        if self.mode_integration == ModeIntegration::Exact && self.solve_path != SolvePath::LowRank
        {
            return Err(out_of_range(
                Param::ModeIntegration,
                1.0,
                "\"newmark\" or \"auto\" with the monolithic solve path (\"exact\" steps the bridge's modes)",
            ));
        }
        if self.bridge_model != BridgeModel::FiniteElement && self.solve_path != SolvePath::LowRank
        {
            return Err(out_of_range(
                Param::BridgeModel,
                1.0,
                "the finite-element bridge with the monolithic solve path",
            ));
        }
        Ok(())
    }
}

fn section(param: fn(SectionField) -> Param, s: &Section) -> Result<(), PhysicsError> {
    positive_max(param(SectionField::YoungsModulus), s.e, 1e15)?;
    positive_max(param(SectionField::Area), s.area, 1e15)?;
    positive_max(param(SectionField::Inertia), s.inertia, 1e15)?;
    positive_max(param(SectionField::MassPerLength), s.mass_per_length, 1e15)
}
