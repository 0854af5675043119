//! Errors of the physics core. They carry their numbers and name parameters by a typed id
//! ([`Param`]) in physical terms; the FMU layer maps each id to its variable name.
use std::fmt;

/// A field of a frame member's [`Section`](crate::config::Section).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SectionField {
    /// Young's modulus E.
    YoungsModulus,
    /// Cross-section area A.
    Area,
    /// Second moment of area I.
    Inertia,
    /// Mass per unit length.
    MassPerLength,
}

/// A field of an ISO 8608 road profile ([`Iso8608`](crate::roughness::Iso8608)).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RoadField {
    /// Gd(n0), the PSD at n0 = 0.1 cycle/m.
    GdN0,
    /// The waviness w.
    Waviness,
    /// The lowest spatial frequency nMin.
    NMin,
    /// The highest spatial frequency nMax.
    NMax,
    /// The first abscissa of the table.
    XStart,
    /// The last abscissa of the table.
    XEnd,
    /// The sampling step of the table.
    Dx,
}

/// The typed id of a parameter, in physical terms (no FMU variable names).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Param {
    /// Number of spans.
    SpanCount,
    /// Span length.
    SpanLength,
    /// Pier height.
    PierHeight,
    /// Deck elements per span.
    ElementsPerSpan,
    /// Elements per pier.
    ElementsPerPier,
    /// A field of the deck section.
    Deck(SectionField),
    /// A field of the pier section.
    Pier(SectionField),
    /// Rayleigh damping ratio of the bridge.
    DampingRatio,
    /// The number of vehicles.
    VehicleCount,
    /// A parameter of vehicle `index` (0 = first): `field` is the kind's own parameter name
    /// (e.g. `m1` of the two-axle kind, `kv` of the sprung mass), or `x0`, `v0`.
    Vehicle {
        /// The vehicle's index in [`SimulationConfig::vehicles`](crate::SimulationConfig).
        index: usize,
        /// The kind's name of the parameter.
        field: &'static str,
    },
    /// A parameter of axle `axle` (0 = first) of vehicle `index` (e.g. a moving force's `P`).
    Axle {
        /// The vehicle's index.
        index: usize,
        /// The axle's index, front first.
        axle: usize,
        /// The kind's name of the axle parameter.
        field: &'static str,
    },
    /// A parameter of car `car` (0 = first) of train `index` (e.g. its `offset`).
    Car {
        /// The train's vehicle index.
        index: usize,
        /// The car's index, front first.
        car: usize,
        /// The parameter's name.
        field: &'static str,
    },
    /// Gravity g.
    Gravity,
    /// The time step dt.
    TimeStep,
    /// Newmark's β.
    NewmarkBeta,
    /// Newmark's γ.
    NewmarkGamma,
    /// A field of the ISO 8608 road profile.
    Road(RoadField),
    /// The bridge model (finite-element or modal).
    BridgeModel,
    /// The number of modes of a modal bridge.
    ModeCount,
    /// The highest natural frequency a modal bridge keeps.
    MaxFrequency,
    /// How a modal bridge's modes are stepped.
    ModeIntegration,
    /// A parameter of a scheme outside this crate (e.g. the validation crate's iteration
    /// tolerance), by that scheme's own name.
    Named(&'static str),
}

impl fmt::Display for Param {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let section = |s: &SectionField| match s {
            SectionField::YoungsModulus => "Young's modulus",
            SectionField::Area => "area",
            SectionField::Inertia => "second moment of area",
            SectionField::MassPerLength => "mass per length",
        };
        match self {
            Self::SpanCount => write!(f, "span count"),
            Self::SpanLength => write!(f, "span length"),
            Self::PierHeight => write!(f, "pier height"),
            Self::ElementsPerSpan => write!(f, "elements per span"),
            Self::ElementsPerPier => write!(f, "elements per pier"),
            Self::Deck(s) => write!(f, "deck {}", section(s)),
            Self::Pier(s) => write!(f, "pier {}", section(s)),
            Self::DampingRatio => write!(f, "bridge damping ratio"),
            Self::VehicleCount => write!(f, "vehicle count"),
            Self::Vehicle { index, field } => write!(f, "vehicle {} {field}", index + 1),
            Self::Axle { index, axle, field } => {
                write!(f, "vehicle {} axle {} {field}", index + 1, axle + 1)
            }
            Self::Car { index, car, field } => {
                write!(f, "vehicle {} car {} {field}", index + 1, car + 1)
            }
            Self::Gravity => write!(f, "gravity"),
            Self::TimeStep => write!(f, "time step"),
            Self::NewmarkBeta => write!(f, "Newmark beta"),
            Self::NewmarkGamma => write!(f, "Newmark gamma"),
            Self::Road(r) => write!(f, "road profile {r:?}"),
            Self::BridgeModel => write!(f, "bridge model"),
            Self::ModeCount => write!(f, "number of bridge modes"),
            Self::MaxFrequency => write!(f, "highest bridge mode frequency"),
            Self::ModeIntegration => write!(f, "bridge mode integration"),
            Self::Named(name) => write!(f, "{name}"),
        }
    }
}

/// Everything that can go wrong when building or stepping a simulation.
#[derive(Debug, Clone, PartialEq)]
pub enum PhysicsError {
    /// A parameter lies outside its allowed range.
    ParamOutOfRange {
        /// Which parameter.
        param: Param,
        /// The offending value.
        value: f64,
        /// The allowed range, in words (e.g. `> 0`).
        allowed: &'static str,
    },
    /// A matrix that must be symmetric positive definite is not (bad parameters).
    NotPositiveDefinite {
        /// Which matrix.
        matrix: &'static str,
    },
    /// The solution became NaN or infinite: the run diverged.
    NonFinite {
        /// Simulation time at which the non-finite value appeared (s).
        time: f64,
    },
    /// A linear system of the step could not be solved (a zero or non-finite pivot).
    Singular {
        /// Which system: the contact system, or the monolithic path's coupled matrix.
        system: &'static str,
        /// Simulation time of the step (s).
        time: f64,
    },
    /// An input is not a finite number.
    BadInput {
        /// Input name.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A state snapshot does not fit this simulation (other mesh or vehicle count).
    StateMismatch {
        /// What does not fit.
        what: &'static str,
        /// Expected size.
        expected: usize,
        /// Size found.
        found: usize,
    },
    /// Serialized state bytes are malformed.
    CorruptState {
        /// What is wrong with them.
        reason: String,
    },
    /// The eigen solver for the Rayleigh damping frequencies did not converge.
    EigenNotConverged {
        /// Iterations done.
        iterations: usize,
    },
    /// A road profile table is malformed.
    BadProfile {
        /// What is wrong with it.
        reason: String,
    },
    /// The bridge's modes cannot be computed to the accuracy the modal step needs: the
    /// Rayleigh quotient of a computed mode differs from its eigenvalue (the spread of the
    /// bridge's masses and stiffnesses is beyond double precision's reach).
    InaccurateModes {
        /// The eigenvalue ω² the eigensolver gave for the mode (rad²/s², clamped at 0).
        eigenvalue: f64,
        /// The Rayleigh quotient φᵀKφ / φᵀMφ of its shape (rad²/s²).
        rayleigh: f64,
        /// The bridge's highest natural frequency found (Hz).
        highest_hz: f64,
    },
}

/// A number for a message: plain when it reads well, in exponent form when very large or
/// small (so that 1e300 is not printed with 301 digits).
pub fn number(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e6).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// `x` to four significant digits, for a message.
fn round4(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let scale = 10f64.powi(3 - x.abs().log10().floor() as i32);
    if scale.is_finite() && scale > 0.0 {
        (x * scale).round() / scale
    } else {
        x
    }
}

impl fmt::Display for PhysicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::ParamOutOfRange {
                param,
                value,
                allowed,
            } => {
                write!(
                    f,
                    "parameter {param} = {} is out of range (allowed: {allowed})",
                    number(*value)
                )
            }
            Self::NotPositiveDefinite { matrix } => {
                write!(
                    f,
                    "the {matrix} matrix is not positive definite; check the parameters"
                )
            }
            Self::NonFinite { time } => {
                write!(
                    f,
                    "the solution diverged (a non-finite value, or a displacement above 1e100) at t = {time} s"
                )
            }
            Self::Singular { system, time } => {
                write!(
                    f,
                    "the step to t = {time} s cannot be solved: the {system} is singular (a zero or non-finite pivot; check the contact stiffnesses and the vehicle masses)"
                )
            }
            Self::BadInput { name, value } => write!(f, "input {name} = {value} is not finite"),
            Self::StateMismatch {
                what,
                expected,
                found,
            } => write!(
                f,
                "state does not fit this model: {what} has {found} entries, expected {expected}"
            ),
            Self::CorruptState { reason } => write!(f, "corrupt serialized state: {reason}"),
            Self::InaccurateModes {
                eigenvalue,
                rayleigh,
                highest_hz,
            } => {
                let hz = |l: f64| number(round4(l.max(0.0).sqrt() / std::f64::consts::TAU));
                let off = (rayleigh - eigenvalue).abs() / rayleigh.abs().max(eigenvalue.abs());
                write!(
                    f,
                    "the bridge's modes cannot be computed accurately in double precision: "
                )?;
                if rayleigh.is_finite() {
                    write!(f, "the eigenvalue of the mode at {} Hz is off by {} of itself (against its shape's Rayleigh quotient; the modal step needs 1e-6)", hz(eigenvalue.max(*rayleigh)), number(round4(off)))?;
                } else {
                    write!(
                        f,
                        "the shape of the mode at {} Hz is not finite",
                        hz(*eigenvalue)
                    )?;
                }
                if *highest_hz > 0.0 && highest_hz.is_finite() {
                    write!(
                        f,
                        ", with frequencies up to {} Hz",
                        number(round4(*highest_hz))
                    )?;
                }
                write!(f, " (its masses and stiffnesses are too unevenly spread); make the lightest members heavier, or step the finite-element bridge by Newmark's rule")
            }
            Self::EigenNotConverged { iterations } => write!(
                f,
                "eigen solve for the Rayleigh damping did not converge in {iterations} iterations"
            ),
            Self::BadProfile { reason } => write!(f, "bad road profile: {reason}"),
        }
    }
}

impl std::error::Error for PhysicsError {}

/// Range checks shared by the configuration and the vehicle kinds.
pub(crate) mod check {
    use super::{Param, PhysicsError};

    /// The error for `param = value` outside `allowed`.
    pub fn out_of_range(param: Param, value: f64, allowed: &'static str) -> PhysicsError {
        PhysicsError::ParamOutOfRange {
            param,
            value,
            allowed,
        }
    }

    /// A count in 1 ..= 100000.
    pub fn count(param: Param, n: usize) -> Result<(), PhysicsError> {
        if (1..=100_000).contains(&n) {
            Ok(())
        } else {
            Err(out_of_range(param, n as f64, ">= 1 and <= 100000"))
        }
    }

    /// A length or similar in (0, 1e9].
    pub fn positive(param: Param, value: f64) -> Result<(), PhysicsError> {
        positive_max(param, value, 1e9)
    }

    /// A value in (0, max] for max one of 1e3, 1e9, 1e15.
    pub fn positive_max(param: Param, value: f64, max: f64) -> Result<(), PhysicsError> {
        if value.is_finite() && value > 0.0 && value <= max {
            Ok(())
        } else if max >= 1e15 {
            Err(out_of_range(param, value, "> 0 and <= 1e15"))
        } else if max >= 1e9 {
            Err(out_of_range(param, value, "> 0 and <= 1e9"))
        } else {
            Err(out_of_range(param, value, "> 0 and <= 1e3"))
        }
    }

    /// A value in [0, 1e15].
    pub fn non_negative(param: Param, value: f64) -> Result<(), PhysicsError> {
        if value.is_finite() && (0.0..=1e15).contains(&value) {
            Ok(())
        } else {
            Err(out_of_range(param, value, ">= 0 and <= 1e15"))
        }
    }
}
