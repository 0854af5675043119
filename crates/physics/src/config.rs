//! Simulation configuration: the bridge, the vehicles, the integrator. Defaults are the
//! paper's example 2 (the contract's defaults). [`SimulationConfig::validate`] checks every
//! number against its allowed range, naming it as the FMU variable.
use super::error::PhysicsError;
use super::newmark::NewmarkParams;
use super::roughness::RoadProfile;

/// Largest bridge, in finite elements (deck and piers together).
pub const MAX_BRIDGE_ELEMENTS: usize = 250_000;
/// Smallest `solver.dt` (s): below it the Newmark matrix `M / (beta dt^2)` swamps the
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

/// The two-axle, 7-DOF vehicle of the paper's Fig. 1 (wheel 1 = front axle).
#[derive(Debug, Clone, PartialEq)]
pub struct TwoAxleVehicleConfig {
    /// Front wheel mass m1 (kg).
    pub m1: f64,
    /// Rear wheel mass m2 (kg).
    pub m2: f64,
    /// Body mass m3 (kg).
    pub m3: f64,
    /// Body pitch moment of inertia I (kg m²).
    pub inertia: f64,
    /// Distance from the body centre forward to the front axle (m).
    pub d1: f64,
    /// Distance from the body centre back to the rear axle (m).
    pub d2: f64,
    /// Height of the suspension attachment points below the body centre (m).
    pub hc: f64,
    /// Vertical suspension stiffness, front and rear (N/m).
    pub k1: f64,
    /// See `k1`.
    pub k2: f64,
    /// Longitudinal suspension stiffness, front and rear (N/m).
    pub kx1: f64,
    /// See `kx1`.
    pub kx2: f64,
    /// Vertical suspension damping, front and rear (N s/m).
    pub c1: f64,
    /// See `c1`.
    pub c2: f64,
    /// Longitudinal suspension damping, front and rear (N s/m).
    pub cx1: f64,
    /// See `cx1`.
    pub cx2: f64,
    /// Vertical contact (penalty) stiffness of the front wheel K1 (N/m).
    pub contact_k1: f64,
    /// Vertical contact stiffness of the rear wheel K2 (N/m).
    pub contact_k2: f64,
    /// Longitudinal contact stiffness of the front wheel K1x (N/m).
    pub contact_kx1: f64,
    /// Longitudinal contact stiffness of the rear wheel K2x (N/m).
    pub contact_kx2: f64,
    /// Initial front-axle position x0 (m); 0 = front wheel just entering the deck.
    pub x0: f64,
    /// Initial speed v0 (m/s, ≥ 0).
    pub v0: f64,
}

impl TwoAxleVehicleConfig {
    /// The paper's vehicle (section 5) at v0 = 30 m/s entering the deck.
    pub fn paper() -> Self {
        TwoAxleVehicleConfig {
            m1: 1e3,
            m2: 1e3,
            m3: 18e3,
            inertia: 1e5,
            d1: 7.0,
            d2: 7.0,
            hc: 2.0,
            k1: 8e6,
            k2: 8e6,
            kx1: 8e6,
            kx2: 8e6,
            c1: 2e4,
            c2: 2e4,
            cx1: 2e4,
            cx2: 2e4,
            contact_k1: 3.85e10,
            contact_k2: 3.85e10,
            contact_kx1: 3.85e10,
            contact_kx2: 3.85e10,
            x0: 0.0,
            v0: 30.0,
        }
    }

    /// Wheel base D = D1 + D2 (m).
    pub fn wheel_base(&self) -> f64 {
        self.d1 + self.d2
    }

    /// Total mass m1 + m2 + m3 (kg).
    pub fn total_mass(&self) -> f64 {
        self.m1 + self.m2 + self.m3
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

/// Everything a simulation needs.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationConfig {
    /// The bridge.
    pub bridge: BridgeConfig,
    /// The vehicles, each with its own x0, v0 (and its own a0 input when stepping).
    pub vehicles: Vec<TwoAxleVehicleConfig>,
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
            vehicles: vec![TwoAxleVehicleConfig::paper()],
            newmark: NewmarkParams::AVERAGE_ACCELERATION,
            dt: 1e-3,
            g: 9.81,
            contact_continuous: true,
            roughness: RoadProfile::Flat,
            solve_path: SolvePath::LowRank,
        }
    }

    /// Checks every parameter against its allowed range. Vehicle parameters are named
    /// `vehicle.<name>` for the first vehicle and `vehicle[k].<name>` (k from 1) for others.
    pub fn validate(&self) -> Result<(), PhysicsError> {
        let b = &self.bridge;
        count("bridge.nSpans", b.n_spans)?;
        count("bridge.elementsPerSpan", b.elements_per_span)?;
        count("bridge.elementsPerPier", b.elements_per_pier)?;
        // An element costs about 3.6 kB (25 MB measured for 300 spans, 6,903 elements): the cap
        // keeps an instance under about 1 GB instead of letting a mistyped count exhaust memory
        // (an allocation failure aborts the importer's process; it cannot be reported).
        let elements = b
            .n_spans
            .saturating_mul(b.elements_per_span)
            .saturating_add((b.n_spans + 1).saturating_mul(b.elements_per_pier));
        if elements > MAX_BRIDGE_ELEMENTS {
            return Err(out_of_range(
                "bridge.nSpans",
                b.n_spans as f64,
                "small enough for at most 250000 elements: nSpans * elementsPerSpan + (nSpans + 1) * elementsPerPier",
            ));
        }
        positive("bridge.spanLength", b.span_length)?;
        positive("bridge.pierHeight", b.pier_height)?;
        section("bridge", &b.deck)?;
        section("pier", &b.pier)?;
        if !(b.damping_ratio.is_finite() && (0.0..1.0).contains(&b.damping_ratio)) {
            return Err(out_of_range(
                "bridge.dampingRatio",
                b.damping_ratio,
                ">= 0 and < 1",
            ));
        }
        if self.vehicles.is_empty() {
            return Err(out_of_range("vehicles", 0.0, "at least one vehicle"));
        }
        for (k, v) in self.vehicles.iter().enumerate() {
            let p = if k == 0 {
                "vehicle".to_string()
            } else {
                format!("vehicle[{}]", k + 1)
            };
            for (name, value) in [
                ("m1", v.m1),
                ("m2", v.m2),
                ("m3", v.m3),
                ("I", v.inertia),
                ("D1", v.d1),
                ("D2", v.d2),
                ("k1", v.k1),
                ("k2", v.k2),
                ("kx1", v.kx1),
                ("kx2", v.kx2),
                ("K1", v.contact_k1),
                ("K2", v.contact_k2),
                ("K1x", v.contact_kx1),
                ("K2x", v.contact_kx2),
            ] {
                positive_max(&format!("{p}.{name}"), value, 1e15)?;
            }
            for (name, value) in [("c1", v.c1), ("c2", v.c2), ("cx1", v.cx1), ("cx2", v.cx2)] {
                non_negative(&format!("{p}.{name}"), value)?;
            }
            non_negative(&format!("{p}.Hc"), v.hc)?;
            non_negative(&format!("{p}.v0"), v.v0)?;
            if !(v.x0.is_finite() && v.x0.abs() < 1e9) {
                return Err(out_of_range(&format!("{p}.x0"), v.x0, "finite, |x0| < 1e9"));
            }
        }
        positive_max("g", self.g, 1e3).or_else(|e| if self.g == 0.0 { Ok(()) } else { Err(e) })?;
        if !(self.dt.is_finite() && (MIN_DT..=1.0).contains(&self.dt)) {
            return Err(out_of_range("solver.dt", self.dt, ">= 1e-8 and <= 1 s"));
        }
        self.newmark.validate()?;
        Ok(())
    }
}

fn out_of_range(name: &str, value: f64, allowed: &'static str) -> PhysicsError {
    PhysicsError::ParamOutOfRange {
        name: name.to_string(),
        value,
        allowed,
    }
}

fn count(name: &str, n: usize) -> Result<(), PhysicsError> {
    if (1..=100_000).contains(&n) {
        Ok(())
    } else {
        Err(out_of_range(name, n as f64, ">= 1 and <= 100000"))
    }
}

fn positive(name: &str, value: f64) -> Result<(), PhysicsError> {
    positive_max(name, value, 1e9)
}

fn positive_max(name: &str, value: f64, max: f64) -> Result<(), PhysicsError> {
    if value.is_finite() && value > 0.0 && value <= max {
        Ok(())
    } else if max >= 1e15 {
        Err(out_of_range(name, value, "> 0 and <= 1e15"))
    } else if max >= 1e9 {
        Err(out_of_range(name, value, "> 0 and <= 1e9"))
    } else {
        Err(out_of_range(name, value, "> 0 and <= 1e3"))
    }
}

fn non_negative(name: &str, value: f64) -> Result<(), PhysicsError> {
    if value.is_finite() && (0.0..=1e15).contains(&value) {
        Ok(())
    } else {
        Err(out_of_range(name, value, ">= 0 and <= 1e15"))
    }
}

fn section(prefix: &str, s: &Section) -> Result<(), PhysicsError> {
    positive_max(&format!("{prefix}.E"), s.e, 1e15)?;
    positive_max(&format!("{prefix}.A"), s.area, 1e15)?;
    positive_max(&format!("{prefix}.I"), s.inertia, 1e15)?;
    positive_max(&format!("{prefix}.massPerLength"), s.mass_per_length, 1e15)
}
