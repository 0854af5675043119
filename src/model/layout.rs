//! The generator of the variable table: a [`Build`] to its [`Layout`], the rows in
//! value-reference order, each bound ([`Binding`]) to what it sets or reads.
//!
//! The bridge, solver and road parameters are the rows of [`GLOBAL_ROWS`]; a vehicle's
//! parameters come from its kind's parameter table ([`KindParams::table`]); sensors, piers and
//! axles are numbered rows. The default build ([`Build::default_fmu`]) gives the contract's
//! table (model.md): one `two_axle` vehicle under `vehicle.*`, the input `a0`, the outputs
//! `vehicle.v3` .. `contact.R2x` (the two-axle vehicle's channels under the contract's names),
//! 4 sensors and the base shear and moment of 4 piers. A slot build gives traffic.md's
//! `vehicle[k].*` rows.
use super::build::{Build, BuildError};
use super::variables::{Causality, Initial, Start, VarType, Variability};
use std::sync::{Arc, LazyLock};
use vbi_physics::error::{RoadField, SectionField};
use vbi_physics::vehicle::{
    KindParams, RailCarParams, SprungMassParams, ThreeAxleParams, TractorSemitrailerParams,
    TwoAxleParams,
};
use vbi_physics::{Param, SimulationConfig, VehicleKind};

/// A bridge, solver, contact or road parameter (one per build, whatever its slots).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Global {
    /// `bridge.nSpans`
    BridgeNSpans,
    /// `bridge.spanLength`
    BridgeSpanLength,
    /// `bridge.pierHeight`
    BridgePierHeight,
    /// `bridge.elementsPerSpan`
    BridgeElementsPerSpan,
    /// `bridge.elementsPerPier`
    BridgeElementsPerPier,
    /// `bridge.E`
    BridgeE,
    /// `bridge.A`
    BridgeA,
    /// `bridge.I`
    BridgeI,
    /// `bridge.massPerLength`
    BridgeMassPerLength,
    /// `bridge.dampingRatio`
    BridgeDampingRatio,
    /// `pier.E`
    PierE,
    /// `pier.A`
    PierA,
    /// `pier.I`
    PierI,
    /// `pier.massPerLength`
    PierMassPerLength,
    /// `contact.continuous`
    ContactContinuous,
    /// `g`
    G,
    /// `solver.dt`
    SolverDt,
    /// `solver.beta`
    SolverBeta,
    /// `solver.gamma`
    SolverGamma,
    /// `road.profileFile`
    RoadProfileFile,
    /// `road.Gd`
    RoadGd,
    /// `road.seed`
    RoadSeed,
    /// `road.nMin`
    RoadNMin,
    /// `road.nMax`
    RoadNMax,
    /// `solver.bridge`
    SolverBridge,
    /// `solver.modes`
    SolverModes,
    /// `solver.fMax`
    SolverFMax,
    /// `solver.modalIntegration`
    SolverModalIntegration,
}

/// A quantity of a vehicle's averaged motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MotionQ {
    /// First-axle position x.
    X,
    /// Speed v.
    V,
    /// Effective averaged acceleration (a0, or 0 while stopped with a0 <= 0).
    A,
    /// Distance from the first to the last axle (constant).
    Length,
}

/// A quantity of the deck at a sensor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SensorQ {
    /// Vertical displacement.
    W,
    /// Longitudinal displacement.
    U,
    /// Vertical acceleration.
    A,
    /// Bending moment.
    M,
}

/// A base force of a pier.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PierQ {
    /// Base shear (+X).
    V,
    /// Base moment.
    M,
    /// Vertical base reaction (+Z).
    N,
}

/// What a row sets (parameters, inputs) or reads (outputs). Slots, sensors and piers are
/// numbered from 0 here (the names count from 1).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Binding {
    /// A bridge, solver, contact or road parameter.
    Global(Global),
    /// Sensor `s`'s position along the deck.
    SensorX(usize),
    /// Slot `k`'s kind name (`none` = empty).
    SlotKind(usize),
    /// Slot `k`'s vehicle file (kind and parameters in TOML).
    SlotFile(usize),
    /// Slot `k`'s initial first-axle position.
    SlotX0(usize),
    /// Slot `k`'s initial speed.
    SlotV0(usize),
    /// Slot `k`'s kind parameter of that table name (`m3`, `K1x`).
    SlotParam {
        /// The slot.
        slot: usize,
        /// The parameter's name in its kind's table.
        name: &'static str,
    },
    /// Slot `k`'s averaged acceleration input a0.
    SlotA0(usize),
    /// Slot `k`'s averaged motion.
    Motion {
        /// The slot.
        slot: usize,
        /// Which quantity.
        q: MotionQ,
    },
    /// Slot `k`'s vehicle channel of that name (`v3`, `body.w`, `axle[2].Rx`); its
    /// acceleration when `acceleration` (`vehicle.a3`).
    Channel {
        /// The slot.
        slot: usize,
        /// The channel's name (`VehicleModel::channel_id`).
        channel: String,
        /// Read the channel's acceleration instead of its value.
        acceleration: bool,
    },
    /// A deck quantity at sensor `s`.
    Sensor {
        /// The sensor.
        sensor: usize,
        /// Which quantity.
        q: SensorQ,
    },
    /// A base force of pier `p` (p = 0 at x = 0).
    Pier {
        /// The pier.
        pier: usize,
        /// Which force.
        q: PierQ,
    },
}

/// One generated row of the variable table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The structured name (`bridge.nSpans`, `vehicle[2].axle[3].R`).
    pub name: String,
    /// The value's type.
    pub ty: VarType,
    /// Parameter, input or output.
    pub causality: Causality,
    /// Fixed or continuous.
    pub variability: Variability,
    /// `initial` attribute; `None` for inputs.
    pub initial: Option<Initial>,
    /// The start value; `Start::None` for outputs.
    pub start: Start,
    /// Unit name (one of [`super::units::UNITS`]); `None` for dimensionless.
    pub unit: Option<&'static str>,
    /// The description for the modelDescription.
    pub description: String,
    /// For outputs: direct feedthrough of the slot's a0 input.
    pub feedthrough: bool,
    /// What the row sets or reads.
    pub binding: Binding,
}

/// A row before its description and binding ([`Draft::with`] completes it).
struct Draft {
    name: String,
    ty: VarType,
    causality: Causality,
    variability: Variability,
    initial: Option<Initial>,
    start: Start,
    unit: Option<&'static str>,
}

impl Draft {
    fn param(name: String, ty: VarType, start: Start, unit: Option<&'static str>) -> Draft {
        Draft {
            name,
            ty,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Exact),
            start,
            unit,
        }
    }

    fn real(name: String, start: f64, unit: &'static str) -> Draft {
        Draft::param(name, VarType::Real, Start::Real(start), Some(unit))
    }

    fn input(name: String, unit: &'static str) -> Draft {
        Draft {
            causality: Causality::Input,
            variability: Variability::Continuous,
            initial: None,
            ..Draft::real(name, 0.0, unit)
        }
    }

    fn output(name: String, unit: &'static str) -> Draft {
        Draft {
            causality: Causality::Output,
            variability: Variability::Continuous,
            initial: Some(Initial::Calculated),
            start: Start::None,
            ..Draft::real(name, 0.0, unit)
        }
    }

    fn with(self, description: impl Into<String>, binding: Binding) -> Row {
        Row {
            name: self.name,
            ty: self.ty,
            causality: self.causality,
            variability: self.variability,
            initial: self.initial,
            start: self.start,
            unit: self.unit,
            description: description.into(),
            feedthrough: false,
            binding,
        }
    }
}

/// A global parameter's row: name, type, start, unit, description.
pub struct GlobalRow {
    /// Which parameter.
    pub global: Global,
    /// The variable's name.
    pub name: &'static str,
    /// The value's type.
    pub ty: VarType,
    /// The default.
    pub start: Start,
    /// Unit; `None` for dimensionless.
    pub unit: Option<&'static str>,
    /// The description.
    pub description: &'static str,
    /// What it sets in the simulation configuration.
    pub field: Field,
    /// The physics' id of the parameter (the one its validation errors name), if any.
    pub param: Option<Param>,
}

/// Where a global parameter goes in a [`SimulationConfig`].
#[derive(Clone, Copy)]
pub enum Field {
    /// A count (Integer, checked `>= 1 and <= 100000`).
    Count(fn(&mut SimulationConfig) -> &mut usize),
    /// A Real.
    Real(fn(&mut SimulationConfig) -> &mut f64),
    /// A Boolean.
    Flag(fn(&mut SimulationConfig) -> &mut bool),
    /// A road parameter: read when the road profile is made (`params::road`).
    Road,
    /// A bridge-model parameter: read with the others of its group (`params::bridge_model`).
    BridgeModel,
}

impl std::fmt::Debug for Field {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Field::Count(_) => "Count",
            Field::Real(_) => "Real",
            Field::Flag(_) => "Flag",
            Field::Road => "Road",
            Field::BridgeModel => "BridgeModel",
        })
    }
}

const fn global(
    global: Global,
    name: &'static str,
    ty: VarType,
    start: Start,
    unit: Option<&'static str>,
    description: &'static str,
) -> GlobalRow {
    GlobalRow {
        global,
        name,
        ty,
        start,
        unit,
        description,
        field: Field::Road,
        param: None,
    }
}

impl GlobalRow {
    const fn sets_flag(self) -> GlobalRow {
        GlobalRow {
            field: Field::Flag(|c| &mut c.contact_continuous),
            ..self
        }
    }

    const fn reads_with_bridge_model(self) -> GlobalRow {
        GlobalRow {
            field: Field::BridgeModel,
            ..self
        }
    }

    const fn names(self, param: Param) -> GlobalRow {
        GlobalRow {
            param: Some(param),
            ..self
        }
    }

    const fn sets(self, field: Field, param: Param) -> GlobalRow {
        GlobalRow {
            field,
            param: Some(param),
            ..self
        }
    }
}

const fn greal(
    g: Global,
    name: &'static str,
    x: f64,
    unit: &'static str,
    d: &'static str,
) -> GlobalRow {
    global(g, name, VarType::Real, Start::Real(x), Some(unit), d)
}

const fn gratio(g: Global, name: &'static str, x: f64, d: &'static str) -> GlobalRow {
    global(g, name, VarType::Real, Start::Real(x), None, d)
}

const fn gint(g: Global, name: &'static str, i: i32, d: &'static str) -> GlobalRow {
    global(g, name, VarType::Integer, Start::Integer(i), None, d)
}

/// The bridge's parameters (before the vehicle rows).
pub static BRIDGE_ROWS: &[GlobalRow] = &[
    gint(
        Global::BridgeNSpans,
        "bridge.nSpans",
        3,
        "Number of spans (>= 1); there are nSpans + 1 piers",
    )
    .sets(Field::Count(|c| &mut c.bridge.n_spans), Param::SpanCount),
    greal(
        Global::BridgeSpanLength,
        "bridge.spanLength",
        40.0,
        "m",
        "Span length",
    )
    .sets(
        Field::Real(|c| &mut c.bridge.span_length),
        Param::SpanLength,
    ),
    greal(
        Global::BridgePierHeight,
        "bridge.pierHeight",
        15.0,
        "m",
        "Pier height from base to deck",
    )
    .sets(
        Field::Real(|c| &mut c.bridge.pier_height),
        Param::PierHeight,
    ),
    gint(
        Global::BridgeElementsPerSpan,
        "bridge.elementsPerSpan",
        6,
        "Equal deck elements per span (>= 1)",
    )
    .sets(
        Field::Count(|c| &mut c.bridge.elements_per_span),
        Param::ElementsPerSpan,
    ),
    gint(
        Global::BridgeElementsPerPier,
        "bridge.elementsPerPier",
        4,
        "Equal elements per pier (>= 1)",
    )
    .sets(
        Field::Count(|c| &mut c.bridge.elements_per_pier),
        Param::ElementsPerPier,
    ),
    greal(
        Global::BridgeE,
        "bridge.E",
        2e11,
        "Pa",
        "Deck Young's modulus",
    )
    .sets(
        Field::Real(|c| &mut c.bridge.deck.e),
        Param::Deck(SectionField::YoungsModulus),
    ),
    greal(
        Global::BridgeA,
        "bridge.A",
        0.2,
        "m2",
        "Deck cross-section area",
    )
    .sets(
        Field::Real(|c| &mut c.bridge.deck.area),
        Param::Deck(SectionField::Area),
    ),
    greal(
        Global::BridgeI,
        "bridge.I",
        0.03,
        "m4",
        "Deck second moment of area",
    )
    .sets(
        Field::Real(|c| &mut c.bridge.deck.inertia),
        Param::Deck(SectionField::Inertia),
    ),
    greal(
        Global::BridgeMassPerLength,
        "bridge.massPerLength",
        4e3,
        "kg/m",
        "Deck mass per length",
    )
    .sets(
        Field::Real(|c| &mut c.bridge.deck.mass_per_length),
        Param::Deck(SectionField::MassPerLength),
    ),
    gratio(
        Global::BridgeDampingRatio,
        "bridge.dampingRatio",
        0.0,
        "Rayleigh damping ratio on the first two natural frequencies (>= 0, < 1)",
    )
    .sets(
        Field::Real(|c| &mut c.bridge.damping_ratio),
        Param::DampingRatio,
    ),
    greal(Global::PierE, "pier.E", 2e11, "Pa", "Pier Young's modulus").sets(
        Field::Real(|c| &mut c.bridge.pier.e),
        Param::Pier(SectionField::YoungsModulus),
    ),
    greal(
        Global::PierA,
        "pier.A",
        0.2,
        "m2",
        "Pier cross-section area",
    )
    .sets(
        Field::Real(|c| &mut c.bridge.pier.area),
        Param::Pier(SectionField::Area),
    ),
    greal(
        Global::PierI,
        "pier.I",
        0.03,
        "m4",
        "Pier second moment of area",
    )
    .sets(
        Field::Real(|c| &mut c.bridge.pier.inertia),
        Param::Pier(SectionField::Inertia),
    ),
    greal(
        Global::PierMassPerLength,
        "pier.massPerLength",
        4e3,
        "kg/m",
        "Pier mass per length",
    )
    .sets(
        Field::Real(|c| &mut c.bridge.pier.mass_per_length),
        Param::Pier(SectionField::MassPerLength),
    ),
];

/// The contact, gravity and solver parameters (after the vehicle rows).
pub static MODEL_ROWS: &[GlobalRow] = &[
    global(
        Global::ContactContinuous,
        "contact.continuous",
        VarType::Boolean,
        Start::Boolean(true),
        None,
        "Contact forces continuous across the deck ends (false = the paper's literal switching)",
    )
    .sets_flag(),
    greal(
        Global::G,
        "g",
        9.81,
        "m/s2",
        "Gravity, on the vehicle masses only",
    )
    .sets(Field::Real(|c| &mut c.g), Param::Gravity),
    greal(
        Global::SolverDt,
        "solver.dt",
        1e-3,
        "s",
        "Newmark time step; communication steps are split into substeps of at most dt",
    )
    .sets(Field::Real(|c| &mut c.dt), Param::TimeStep),
    gratio(Global::SolverBeta, "solver.beta", 0.25, "Newmark beta")
        .sets(Field::Real(|c| &mut c.newmark.beta), Param::NewmarkBeta),
    gratio(Global::SolverGamma, "solver.gamma", 0.5, "Newmark gamma")
        .sets(Field::Real(|c| &mut c.newmark.gamma), Param::NewmarkGamma),
];

/// The road parameters (after the sensor positions).
pub static ROAD_ROWS: &[GlobalRow] = &[
    global(Global::RoadProfileFile, "road.profileFile", VarType::String, Start::String(""), None, "Road profile: two-column CSV x,r (m, m; '#' comments), a file name relative to the FMU's resources folder or an absolute file URI; empty = no table"),
    greal(Global::RoadGd, "road.Gd", 0.0, "m3", "ISO 8608 displacement PSD Gd(n0 = 0.1 cycle/m) of a random road profile; 0 = none (exclusive with road.profileFile)").names(Param::Road(RoadField::GdN0)),
    gint(Global::RoadSeed, "road.seed", 1, "Seed of the random road profile (>= 0)"),
    greal(Global::RoadNMin, "road.nMin", 0.01, "cycle/m", "Lowest spatial frequency of the random road profile").names(Param::Road(RoadField::NMin)),
    greal(Global::RoadNMax, "road.nMax", 10.0, "cycle/m", "Highest spatial frequency of the random road profile").names(Param::Road(RoadField::NMax)),
];

/// The bridge model's parameters: the last rows of every table, after the outputs, so that
/// the value references of all the rows before them are those of the FMUs that had no modal
/// option (a master or a script that addresses variables by value reference keeps working).
pub static BRIDGE_MODEL_ROWS: &[GlobalRow] = &[
    global(
        Global::SolverBridge,
        "solver.bridge",
        VarType::String,
        Start::String("fe"),
        None,
        "Bridge model: \"fe\" (every finite-element DOF) or \"modal\" (its lowest natural modes, solver.modes or solver.fMax)",
    )
    .names(Param::BridgeModel)
    .reads_with_bridge_model(),
    gint(
        Global::SolverModes,
        "solver.modes",
        0,
        "Modal bridge: the number of lowest modes kept (1 ..= 2000; 0 = choose by solver.fMax)",
    )
    .names(Param::ModeCount)
    .reads_with_bridge_model(),
    greal(
        Global::SolverFMax,
        "solver.fMax",
        0.0,
        "Hz",
        "Modal bridge: keep every mode up to this natural frequency (0 = choose by solver.modes)",
    )
    .names(Param::MaxFrequency)
    .reads_with_bridge_model(),
    global(
        Global::SolverModalIntegration,
        "solver.modalIntegration",
        VarType::String,
        Start::String("auto"),
        None,
        "How the bridge is stepped in time: \"newmark\" (the paper's scheme), \"exact\" (in its modes, each with omega*dt <= 1 by its exact response to a load linear over the step: no period error; a finite-element bridge of at most 500 free DOFs in all its modes) or \"auto\" (exact where the modes are at hand: a modal bridge, or a finite-element one of at most 500 free DOFs)",
    )
    .names(Param::ModeIntegration)
    .reads_with_bridge_model(),
];

/// Every global parameter row, in table order.
pub fn global_rows() -> impl Iterator<Item = &'static GlobalRow> {
    BRIDGE_ROWS
        .iter()
        .chain(MODEL_ROWS)
        .chain(ROAD_ROWS)
        .chain(BRIDGE_MODEL_ROWS)
}

/// The default bridge's deck length (3 spans of 40 m), for the sensors' default positions.
const DEFAULT_DECK: f64 = 120.0;

/// The contract's sensor positions (model.md: `sensor[1..4].x`).
const DEFAULT_SENSOR_X: [f64; 4] = [20.0, 60.0, 100.0, 120.0];

/// The default position of sensor `s` (from 0) of `n`: the contract's four first, further
/// sensors evenly over the default deck (`(s - 3) / (n - 3)` of it).
fn sensor_start(s: usize, n: usize) -> f64 {
    DEFAULT_SENSOR_X
        .get(s)
        .copied()
        .unwrap_or_else(|| DEFAULT_DECK * (s - 3) as f64 / (n - 3) as f64)
}

/// One parameter row of a kind's table, as the generator needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KindRow {
    /// The name (after `vehicle.` / `vehicle[k].`).
    pub name: &'static str,
    /// The unit.
    pub unit: &'static str,
    /// The description.
    pub description: &'static str,
    /// The default.
    pub default: f64,
}

/// A kind with a parameter table: its name and rows.
#[derive(Debug, Clone, PartialEq)]
pub struct KindTable {
    /// The kind's name (`two_axle`).
    pub kind: &'static str,
    /// Its rows, in table order.
    pub rows: Vec<KindRow>,
}

fn kind_table<P: KindParams>() -> KindTable {
    KindTable {
        kind: P::NAME,
        rows: P::table()
            .iter()
            .map(|r| KindRow {
                name: r.name,
                unit: r.unit,
                description: r.description,
                default: r.default,
            })
            .collect(),
    }
}

/// The kinds with a parameter table, in the order of [`VehicleKind::NAMES`] (the kinds a
/// slot accepts by name; `moving_force` and trains have variable parameter lists and come
/// from a slot's file).
pub fn table_kinds() -> Vec<KindTable> {
    let mut kinds = vec![
        kind_table::<TwoAxleParams>(),
        kind_table::<SprungMassParams>(),
        kind_table::<RailCarParams>(),
        kind_table::<ThreeAxleParams>(),
        kind_table::<TractorSemitrailerParams>(),
    ];
    kinds.sort_by_key(|k| VehicleKind::NAMES.iter().position(|n| *n == k.kind));
    kinds
}

/// A parameter of the union of several kinds' tables: the kinds that have it, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct UnionRow {
    /// The first kind's row (its unit is every kind's; its default the row's start).
    pub row: KindRow,
    /// The kinds that have the parameter.
    pub kinds: Vec<&'static str>,
}

/// The union of the kinds' parameters, in order of first appearance; refused when two kinds
/// give one name different units.
pub fn union_of(kinds: &[KindTable]) -> Result<Vec<UnionRow>, BuildError> {
    let mut union: Vec<UnionRow> = Vec::new();
    for k in kinds {
        for r in &k.rows {
            match union.iter_mut().find(|u| u.row.name == r.name) {
                Some(u) if u.row.unit != r.unit => {
                    return Err(BuildError::UnitConflict {
                        name: r.name.to_string(),
                        first: (u.kinds[0].to_string(), u.row.unit.to_string()),
                        second: (k.kind.to_string(), r.unit.to_string()),
                    })
                }
                Some(u) => u.kinds.push(k.kind),
                None => union.push(UnionRow {
                    row: *r,
                    kinds: vec![k.kind],
                }),
            }
        }
    }
    Ok(union)
}

/// The default FMU's vehicle outputs under the contract's names (model.md): name, the
/// two-axle channel, whether its acceleration is read, unit, description.
const CONTRACT_CHANNELS: &[(&str, &str, bool, &str, &str)] = &[
    (
        "vehicle.v3",
        "v3",
        false,
        "m",
        "Body-centre vertical displacement (up)",
    ),
    (
        "vehicle.a3",
        "v3",
        true,
        "m/s2",
        "Body-centre vertical acceleration (up)",
    ),
    ("vehicle.phi", "phi", false, "rad", "Body pitch (nose-up)"),
    (
        "vehicle.v1",
        "v1",
        false,
        "m",
        "Front wheel vertical displacement (up)",
    ),
    (
        "vehicle.v2",
        "v2",
        false,
        "m",
        "Rear wheel vertical displacement (up)",
    ),
    (
        "vehicle.u3",
        "u3",
        false,
        "m",
        "Body longitudinal displacement relative to the averaged motion (+X)",
    ),
    (
        "vehicle.u1",
        "u1",
        false,
        "m",
        "Front wheel longitudinal displacement relative to the averaged motion (+X)",
    ),
    (
        "vehicle.u2",
        "u2",
        false,
        "m",
        "Rear wheel longitudinal displacement relative to the averaged motion (+X)",
    ),
    (
        "contact.R1",
        "axle[1].R",
        false,
        "N",
        "Front vertical contact force, compression positive",
    ),
    (
        "contact.R2",
        "axle[2].R",
        false,
        "N",
        "Rear vertical contact force, compression positive",
    ),
    (
        "contact.R1x",
        "axle[1].Rx",
        false,
        "N",
        "Front longitudinal force of the wheel on the road (+X)",
    ),
    (
        "contact.R2x",
        "axle[2].Rx",
        false,
        "N",
        "Rear longitudinal force of the wheel on the road (+X)",
    ),
];

/// The generated variable table of a build.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// The build it was generated from.
    pub build: Build,
    /// The rows in value-reference order.
    pub rows: Vec<Row>,
}

impl Layout {
    /// The default FMU's table.
    pub fn default_fmu() -> Layout {
        Layout::new(Build::default_fmu()).expect("the default build is valid")
    }

    /// Generates the table of `build`.
    pub fn new(build: Build) -> Result<Layout, BuildError> {
        Layout::with_kinds(build, &table_kinds())
    }

    /// Generates the table of `build` whose slots accept `kinds` (the default FMU's one
    /// vehicle takes `two_axle`, whatever `kinds`).
    pub fn with_kinds(build: Build, kinds: &[KindTable]) -> Result<Layout, BuildError> {
        build.check()?;
        let mut rows = Vec::new();
        let globals = |rows: &mut Vec<Row>, table: &[GlobalRow]| {
            rows.extend(table.iter().map(|g| {
                Draft::param(g.name.to_string(), g.ty, g.start, g.unit)
                    .with(g.description, Binding::Global(g.global))
            }))
        };
        globals(&mut rows, BRIDGE_ROWS);
        match build.slots {
            None => default_vehicle_parameters(&mut rows),
            Some(n) => {
                let union = union_of(kinds)?;
                for k in 0..n {
                    slot_parameters(&mut rows, k, kinds, &union);
                }
            }
        }
        globals(&mut rows, MODEL_ROWS);
        for s in 0..build.sensors {
            let n = s + 1;
            rows.push(
                Draft::real(
                    format!("sensor[{n}].x"),
                    sensor_start(s, build.sensors),
                    "m",
                )
                .with(
                    format!("Position of deck sensor {n} along the deck (0 ..= deck length)"),
                    Binding::SensorX(s),
                ),
            );
        }
        globals(&mut rows, ROAD_ROWS);
        match build.slots {
            None => default_vehicle_io(&mut rows),
            Some(n) => {
                for k in 0..n {
                    rows.push(Draft::input(format!("vehicle[{}].a0", k + 1), "m/s2").with(
                        format!(
                            "Averaged acceleration of slot {}'s vehicle; negative = braking",
                            k + 1
                        ),
                        Binding::SlotA0(k),
                    ));
                }
                for k in 0..n {
                    slot_outputs(&mut rows, k, build.axles);
                }
            }
        }
        sensor_outputs(&mut rows, build.sensors);
        pier_outputs(&mut rows, build.piers, build.slots.is_some());
        globals(&mut rows, BRIDGE_MODEL_ROWS);
        for (i, r) in rows.iter().enumerate() {
            if rows[..i].iter().any(|q| q.name == r.name) {
                return Err(BuildError::DuplicateName(r.name.clone()));
            }
        }
        Ok(Layout { build, rows })
    }

    /// The row named `name` and its value reference.
    pub fn by_name(&self, name: &str) -> Option<(u32, &Row)> {
        self.rows
            .iter()
            .enumerate()
            .find(|(_, r)| r.name == name)
            .map(|(i, r)| (i as u32, r))
    }
}

/// The layout of `build` for one instance. Each instance owns its layout (a few hundred rows,
/// generated in microseconds at instantiation): the library keeps no table on the heap for the
/// life of the process, so that unloading it leaves nothing allocated.
pub fn shared(build: Build) -> Result<Arc<Layout>, BuildError> {
    Layout::new(build).map(Arc::new)
}

/// The value references of each default FMU output and of its counterpart in `slots` (a slot
/// build): `vehicle.*` and `contact.*` to slot 1's outputs, the sensors and piers to
/// themselves; the default outputs without one (`vehicle.a3`, the wheels' DOFs) left out.
pub fn default_to_slot_outputs(slots: &Layout) -> Vec<(usize, usize)> {
    let counterpart = |name: &str| -> Option<String> {
        let slot1 = |c: &str| Some(format!("vehicle[1].{c}"));
        match name {
            "vehicle.x" | "vehicle.v" | "vehicle.a" => slot1(&name[8..]),
            "vehicle.v3" => slot1("body.w"),
            "vehicle.phi" => slot1("body.pitch"),
            _ => CONTRACT_CHANNELS
                .iter()
                .find(|c| c.0 == name && c.1.starts_with("axle["))
                .and_then(|c| slot1(c.1))
                .or_else(|| (!name.starts_with("vehicle")).then(|| name.to_string())),
        }
    };
    outputs_of(default_layout())
        .filter_map(|(i, row)| {
            let other = slots.by_name(&counterpart(&row.name)?)?.0 as usize;
            Some((i, other))
        })
        .collect()
}

/// The outputs of `layout` with their value references, in value-reference order.
pub fn outputs_of(layout: &Layout) -> impl Iterator<Item = (usize, &Row)> {
    layout
        .rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r.causality == Causality::Output)
}

/// The default FMU's layout, generated once and kept for the life of the process: for tools,
/// tests and the static [`super::variables::VARIABLES`]; an FMU instance owns its own
/// ([`shared`]).
pub fn default_layout() -> &'static Layout {
    static DEFAULT: LazyLock<Layout> = LazyLock::new(Layout::default_fmu);
    &DEFAULT
}

fn default_vehicle_parameters(rows: &mut Vec<Row>) {
    for r in TwoAxleParams::table() {
        rows.push(
            Draft::real(format!("vehicle.{}", r.name), r.default, r.unit).with(
                r.description,
                Binding::SlotParam {
                    slot: 0,
                    name: r.name,
                },
            ),
        );
    }
    rows.push(
        Draft::real("vehicle.v0".into(), 30.0, "m/s")
            .with("Initial speed (>= 0)", Binding::SlotV0(0)),
    );
    rows.push(Draft::real("vehicle.x0".into(), 0.0, "m").with(
        "Initial front-axle position (0 = just entering the deck)",
        Binding::SlotX0(0),
    ));
}

fn slot_parameters(rows: &mut Vec<Row>, k: usize, kinds: &[KindTable], union: &[UnionRow]) {
    let n = k + 1;
    let default_kind = if k == 0 {
        kinds.first().map_or("none", |t| t.kind)
    } else {
        "none"
    };
    let names: Vec<&str> = kinds.iter().map(|t| t.kind).collect();
    rows.push(
        Draft::param(
            format!("vehicle[{n}].kind"),
            VarType::String,
            Start::String(default_kind),
            None,
        )
        .with(
            format!(
                "Kind of slot {n}'s vehicle: {}, or none for an empty slot",
                names.join(", ")
            ),
            Binding::SlotKind(k),
        ),
    );
    rows.push(
        Draft::param(
            format!("vehicle[{n}].file"),
            VarType::String,
            Start::String(""),
            None,
        )
        .with(
            format!(
                "TOML file of slot {n}'s vehicle (its kind and parameters, e.g. a train): a file \
                 name relative to the FMU's resources folder, an absolute path or a file URI; \
                 empty = vehicle[{n}].kind and its parameters"
            ),
            Binding::SlotFile(k),
        ),
    );
    rows.push(Draft::real(format!("vehicle[{n}].x0"), 0.0, "m").with(
        format!("Initial first-axle position of slot {n}'s vehicle (0 = just entering the deck)"),
        Binding::SlotX0(k),
    ));
    rows.push(Draft::real(format!("vehicle[{n}].v0"), 30.0, "m/s").with(
        format!("Initial speed of slot {n}'s vehicle (>= 0)"),
        Binding::SlotV0(k),
    ));
    for u in union {
        rows.push(
            Draft::real(
                format!("vehicle[{n}].{}", u.row.name),
                u.row.default,
                u.row.unit,
            )
            .with(
                format!("{} ({})", u.row.description, u.kinds.join(", ")),
                Binding::SlotParam {
                    slot: k,
                    name: u.row.name,
                },
            ),
        );
    }
}

fn default_vehicle_io(rows: &mut Vec<Row>) {
    rows.push(Draft::input("a0".into(), "m/s2").with(
        "Averaged vehicle acceleration; negative = braking",
        Binding::SlotA0(0),
    ));
    let motion = |q| Binding::Motion { slot: 0, q };
    rows.push(
        Draft::output("vehicle.x".into(), "m").with("Front-axle position", motion(MotionQ::X)),
    );
    rows.push(
        Draft::output("vehicle.v".into(), "m/s").with("Vehicle speed (>= 0)", motion(MotionQ::V)),
    );
    rows.push(Row {
        feedthrough: true,
        ..Draft::output("vehicle.a".into(), "m/s2").with(
            "Effective averaged acceleration: a0, or 0 while stopped with a0 <= 0 (direct \
             feedthrough of a0)",
            motion(MotionQ::A),
        )
    });
    for &(name, channel, acceleration, unit, description) in CONTRACT_CHANNELS {
        rows.push(Draft::output(name.into(), unit).with(
            description,
            Binding::Channel {
                slot: 0,
                channel: channel.into(),
                acceleration,
            },
        ));
    }
}

fn slot_outputs(rows: &mut Vec<Row>, k: usize, axles: usize) {
    let n = k + 1;
    let motion = |q| Binding::Motion { slot: k, q };
    let channel = |c: String| Binding::Channel {
        slot: k,
        channel: c,
        acceleration: false,
    };
    let empty = "; 0 for an empty slot";
    rows.push(Draft::output(format!("vehicle[{n}].x"), "m").with(
        format!("First-axle position of slot {n}'s vehicle{empty}"),
        motion(MotionQ::X),
    ));
    rows.push(Draft::output(format!("vehicle[{n}].v"), "m/s").with(
        format!("Speed of slot {n}'s vehicle (>= 0){empty}"),
        motion(MotionQ::V),
    ));
    rows.push(Row {
        feedthrough: true,
        ..Draft::output(format!("vehicle[{n}].a"), "m/s2").with(
            format!(
                "Effective averaged acceleration of slot {n}'s vehicle: vehicle[{n}].a0, or 0 \
                 while stopped with vehicle[{n}].a0 <= 0 (direct feedthrough){empty}"
            ),
            motion(MotionQ::A),
        )
    });
    rows.push(Draft::output(format!("vehicle[{n}].length"), "m").with(
        format!(
            "Distance from the first to the last axle of slot {n}'s vehicle (its rear axle is at \
             vehicle[{n}].x - vehicle[{n}].length; constant over the run){empty}"
        ),
        motion(MotionQ::Length),
    ));
    rows.push(Draft::output(format!("vehicle[{n}].body.w"), "m").with(
        format!("Vertical displacement of the first car's body of slot {n}'s vehicle (up){empty}"),
        channel("body.w".into()),
    ));
    rows.push(
        Draft::output(format!("vehicle[{n}].body.pitch"), "rad").with(
            format!("Pitch of the first car's body of slot {n}'s vehicle (nose-up){empty}"),
            channel("body.pitch".into()),
        ),
    );
    for j in 1..=axles {
        let none = format!("; 0 for an axle the vehicle does not have{empty}");
        rows.push(
            Draft::output(format!("vehicle[{n}].axle[{j}].R"), "N").with(
                format!(
                    "Vertical contact force of axle {j} of slot {n}'s vehicle, compression \
                 positive{none}"
                ),
                channel(format!("axle[{j}].R")),
            ),
        );
        rows.push(
            Draft::output(format!("vehicle[{n}].axle[{j}].Rx"), "N").with(
                format!(
                    "Longitudinal force of axle {j} of slot {n}'s vehicle on the road (+X){none}"
                ),
                channel(format!("axle[{j}].Rx")),
            ),
        );
    }
}

fn sensor_outputs(rows: &mut Vec<Row>, sensors: usize) {
    let quantities = [
        (
            SensorQ::W,
            "w",
            "m",
            "Deck vertical displacement at sensor {} (up)",
        ),
        (
            SensorQ::U,
            "u",
            "m",
            "Deck longitudinal displacement at sensor {} (+X)",
        ),
        (
            SensorQ::A,
            "a",
            "m/s2",
            "Deck vertical acceleration at sensor {} (up)",
        ),
        (
            SensorQ::M,
            "M",
            "N.m",
            "Deck bending moment at sensor {} (sagging positive)",
        ),
    ];
    for s in 0..sensors {
        let n = s + 1;
        for (q, suffix, unit, description) in quantities {
            rows.push(Draft::output(format!("sensor[{n}].{suffix}"), unit).with(
                description.replace("{}", &n.to_string()),
                Binding::Sensor { sensor: s, q },
            ));
        }
    }
}

/// Where pier `p` (from 0) stands, in the descriptions' words, and what it reads when the
/// bridge does not have it.
fn pier_place(p: usize) -> (String, String) {
    match p {
        0 => ("x = 0".into(), String::new()),
        1 => ("x = spanLength".into(), String::new()),
        _ => (
            format!("x = {p} spanLength"),
            format!("; 0 when nSpans < {p} (no such pier)"),
        ),
    }
}

fn pier_outputs(rows: &mut Vec<Row>, piers: usize, axial: bool) {
    for p in 0..piers {
        let n = p + 1;
        let (at, absent) = pier_place(p);
        let pier = |q| Binding::Pier { pier: p, q };
        let shear_note = if p == 0 {
            " (+X, force of the foundation on the pier)"
        } else {
            " (+X)"
        };
        let moment_note = if p == 0 {
            " (counter-clockwise about Y)"
        } else {
            ""
        };
        rows.push(Draft::output(format!("pier[{n}].V"), "N").with(
            format!("Base shear of pier {n} at {at}{shear_note}{absent}"),
            pier(PierQ::V),
        ));
        rows.push(Draft::output(format!("pier[{n}].M"), "N.m").with(
            format!("Base moment of pier {n} at {at}{moment_note}{absent}"),
            pier(PierQ::M),
        ));
        if axial {
            rows.push(Draft::output(format!("pier[{n}].N"), "N").with(
                format!("Vertical base reaction of pier {n} at {at} (+Z){absent}"),
                pier(PierQ::N),
            ));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::units::unit;
    use super::*;

    /// The value of attribute `key` in `tag`, unescaped.
    fn attr(tag: &str, key: &str) -> Option<String> {
        let start = tag.find(&format!(" {key}=\""))? + key.len() + 3;
        let len = tag[start..].find('"')?;
        Some(
            tag[start..start + len]
                .replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&quot;", "\"")
                .replace("&apos;", "'")
                .replace("&amp;", "&"),
        )
    }

    /// The default build against the committed modelDescription (written from the former
    /// hand-kept table): every row's name, value reference, description, causality,
    /// variability, initial, type, start, unit and feedthrough.
    #[test]
    fn default_build_generates_the_committed_table_exactly() {
        let xml = include_str!("../../modelDescription/modelDescription.xml");
        let blocks: Vec<&str> = xml.split("<ScalarVariable ").skip(1).collect();
        let layout = Layout::default_fmu();
        assert_eq!(layout.rows.len(), blocks.len());
        let outputs = &xml[xml.find("<Outputs>").unwrap()..xml.find("</Outputs>").unwrap()];
        let a0 = layout.by_name("a0").unwrap().0 + 1;
        for (i, (row, block)) in layout.rows.iter().zip(&blocks).enumerate() {
            let (head, rest) = block.split_once('>').unwrap();
            let head = format!(" {head}");
            let ty_tag = rest.trim_start().split_once("/>").unwrap().0;
            let ty_tag = format!("{} ", ty_tag.trim_end());
            let n = &row.name;
            assert_eq!(attr(&head, "name").as_deref(), Some(n.as_str()), "row {i}");
            assert_eq!(attr(&head, "valueReference"), Some(i.to_string()), "{n}");
            assert_eq!(
                attr(&head, "description"),
                Some(row.description.clone()),
                "{n}"
            );
            assert_eq!(
                attr(&head, "causality").as_deref(),
                Some(row.causality.name()),
                "{n}"
            );
            assert_eq!(
                attr(&head, "variability").as_deref(),
                Some(row.variability.name()),
                "{n}"
            );
            assert_eq!(
                attr(&head, "initial").as_deref(),
                row.initial.map(|x| x.name()),
                "{n}"
            );
            assert!(
                ty_tag.starts_with(&format!("<{} ", row.ty.name())),
                "{n}: {ty_tag}"
            );
            assert_eq!(attr(&ty_tag, "unit").as_deref(), row.unit, "{n}");
            let start = attr(&ty_tag, "start");
            match row.start {
                Start::Real(x) => assert_eq!(start.unwrap().parse::<f64>(), Ok(x), "{n}"),
                Start::Integer(k) => assert_eq!(start.unwrap().parse::<i32>(), Ok(k), "{n}"),
                Start::Boolean(b) => assert_eq!(start, Some(b.to_string()), "{n}"),
                Start::String(t) => assert_eq!(start.as_deref(), Some(t), "{n}"),
                Start::None => assert_eq!(start, None, "{n}"),
            }
            if row.causality == Causality::Output {
                let unknown = format!("<Unknown index=\"{}\" dependencies=\"", i + 1);
                let deps = outputs[outputs.find(&unknown).unwrap() + unknown.len()..]
                    .split('"')
                    .next()
                    .unwrap();
                let expected = if row.feedthrough {
                    a0.to_string()
                } else {
                    String::new()
                };
                assert_eq!(deps, expected, "{n}");
            }
        }
    }

    #[test]
    fn default_bindings() {
        let layout = Layout::default_fmu();
        let binding = |name| layout.by_name(name).unwrap().1.binding.clone();
        assert_eq!(
            binding("vehicle.K1x"),
            Binding::SlotParam {
                slot: 0,
                name: "K1x"
            }
        );
        assert_eq!(binding("a0"), Binding::SlotA0(0));
        assert_eq!(binding("road.seed"), Binding::Global(Global::RoadSeed));
        assert_eq!(
            binding("vehicle.a3"),
            Binding::Channel {
                slot: 0,
                channel: "v3".into(),
                acceleration: true
            }
        );
        assert_eq!(
            binding("pier[4].M"),
            Binding::Pier {
                pier: 3,
                q: PierQ::M
            }
        );
        assert_eq!(
            binding("sensor[3].a"),
            Binding::Sensor {
                sensor: 2,
                q: SensorQ::A
            }
        );
        // Every channel the default table binds exists on the two-axle vehicle.
        let model = VehicleKind::with_defaults("two_axle").unwrap().assemble();
        for r in &layout.rows {
            if let Binding::Channel { channel, .. } = &r.binding {
                assert!(model.channel_id(channel).is_some(), "{channel}");
            }
        }
    }

    #[test]
    fn kind_tables_are_the_kinds_parameters() {
        let kinds = table_kinds();
        assert_eq!(kinds[0].kind, "two_axle");
        for t in &kinds {
            let kind = VehicleKind::with_defaults(t.kind).unwrap();
            let names: Vec<String> = t.rows.iter().map(|r| r.name.to_string()).collect();
            assert_eq!(kind.param_names(), names, "{}", t.kind);
            for r in &t.rows {
                assert_eq!(kind.param(r.name), Some(r.default), "{}.{}", t.kind, r.name);
                assert!(unit(r.unit).is_some(), "{}.{}: {}", t.kind, r.name, r.unit);
            }
        }
    }

    #[test]
    fn slot_build_rows() {
        let build = Build {
            slots: Some(2),
            sensors: 5,
            piers: 3,
            axles: 4,
        };
        let layout = Layout::new(build).unwrap();
        let union = union_of(&table_kinds()).unwrap();
        let per_slot_params = 4 + union.len();
        let expected = BRIDGE_ROWS.len()
            + 2 * per_slot_params
            + MODEL_ROWS.len()
            + 5
            + ROAD_ROWS.len()
            + 2
            + 2 * (6 + 2 * 4)
            + 5 * 4
            + 3 * 3
            + BRIDGE_MODEL_ROWS.len();
        assert_eq!(layout.rows.len(), expected);
        let row = |name: &str| layout.by_name(name).unwrap_or_else(|| panic!("{name}")).1;
        assert_eq!(row("vehicle[1].kind").start, Start::String("two_axle"));
        assert_eq!(row("vehicle[2].kind").start, Start::String("none"));
        assert_eq!(row("vehicle[2].file").start, Start::String(""));
        assert_eq!(row("vehicle[2].x0").binding, Binding::SlotX0(1));
        assert_eq!(row("vehicle[1].v0").start, Start::Real(30.0));
        // Parameters of every table kind, with the first kind's default where shared.
        assert_eq!(row("vehicle[2].m3").start, Start::Real(18e3));
        assert_eq!(row("vehicle[2].m3").unit, Some("kg"));
        assert!(row("vehicle[1].m3")
            .description
            .contains("two_axle, three_axle"));
        assert_eq!(
            row("vehicle[2].mc").binding,
            Binding::SlotParam {
                slot: 1,
                name: "mc"
            }
        );
        assert_eq!(row("vehicle[2].a0").causality, Causality::Input);
        assert!(row("vehicle[2].a").feedthrough);
        assert_eq!(
            row("vehicle[2].axle[4].Rx").binding,
            Binding::Channel {
                slot: 1,
                channel: "axle[4].Rx".into(),
                acceleration: false
            }
        );
        assert!(layout.by_name("vehicle[1].axle[5].R").is_none());
        assert_eq!(row("sensor[5].x").start, Start::Real(60.0));
        assert_eq!(
            row("pier[3].N").binding,
            Binding::Pier {
                pier: 2,
                q: PierQ::N
            }
        );
        assert!(layout.by_name("pier[4].V").is_none());
        assert!(layout.by_name("a0").is_none() && layout.by_name("vehicle.m3").is_none());
        // Every row well formed: unique names, defined units, typed starts.
        for r in &layout.rows {
            if let Some(u) = r.unit {
                assert!(unit(u).is_some(), "{} uses undefined unit {u}", r.name);
            }
            match r.causality {
                Causality::Output => assert_eq!(r.start, Start::None, "{}", r.name),
                _ => assert!(
                    matches!(
                        (r.ty, r.start),
                        (VarType::Real, Start::Real(_))
                            | (VarType::String, Start::String(_))
                            | (VarType::Integer, Start::Integer(_))
                            | (VarType::Boolean, Start::Boolean(_))
                    ),
                    "{}",
                    r.name
                ),
            }
        }
        // Every channel a slot binds is one the kinds declare (or 0 beyond their axles).
        for name in VehicleKind::NAMES {
            let model = VehicleKind::with_defaults(name).unwrap().assemble();
            for ch in ["body.w", "body.pitch", "axle[1].R", "axle[1].Rx"] {
                assert!(model.channel_id(ch).is_some(), "{name}: {ch}");
            }
        }
    }

    #[test]
    fn default_outputs_have_their_slot_counterparts() {
        let slots = &shared(Build::with_slots(3, 4, 4)).unwrap();
        let pairs = default_to_slot_outputs(slots);
        let name = |l: &Layout, i: usize| l.rows[i].name.clone();
        let named: Vec<(String, String)> = pairs
            .iter()
            .map(|&(d, s)| (name(default_layout(), d), name(slots, s)))
            .collect();
        assert_eq!(named.len(), 9 + 16 + 8);
        for (d, s) in [
            ("vehicle.x", "vehicle[1].x"),
            ("vehicle.a", "vehicle[1].a"),
            ("vehicle.v3", "vehicle[1].body.w"),
            ("vehicle.phi", "vehicle[1].body.pitch"),
            ("contact.R1", "vehicle[1].axle[1].R"),
            ("contact.R2x", "vehicle[1].axle[2].Rx"),
            ("sensor[4].M", "sensor[4].M"),
            ("pier[3].V", "pier[3].V"),
        ] {
            assert!(named.contains(&(d.into(), s.into())), "{d}");
        }
    }

    #[test]
    fn sensor_defaults_spread_beyond_the_contract_four() {
        let xs: Vec<f64> = (0..7).map(|s| sensor_start(s, 7)).collect();
        assert_eq!(xs, [20.0, 60.0, 100.0, 120.0, 30.0, 60.0, 90.0]);
        assert!(xs.iter().all(|x| (0.0..=DEFAULT_DECK).contains(x)));
    }

    #[test]
    fn unit_conflicts_and_bad_builds_are_refused() {
        let mut kinds = table_kinds();
        let mut clash = kinds[0].clone();
        clash.kind = "clash";
        clash.rows[2].unit = "N";
        kinds.push(clash);
        let err = Layout::with_kinds(Build::with_slots(1, 4, 4), &kinds).unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.contains("m3") && msg.contains("kg") && msg.contains("clash"),
            "{msg}"
        );
        // The default FMU takes only two_axle: another kind list does not change it.
        assert_eq!(
            Layout::with_kinds(Build::default_fmu(), &kinds).unwrap(),
            Layout::default_fmu()
        );
        let mut named_x0 = table_kinds();
        named_x0[0].rows[0].name = "x0";
        let err = Layout::with_kinds(Build::with_slots(1, 4, 4), &named_x0).unwrap_err();
        assert_eq!(err, BuildError::DuplicateName("vehicle[1].x0".into()));
        assert!(Layout::new(Build::with_slots(0, 4, 4)).is_err());
    }
}
