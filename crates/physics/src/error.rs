//! Errors of the physics core. They carry their numbers; the FMI layer turns them into a
//! logged message and an `fmi2Status`.
use std::fmt;

/// Everything that can go wrong when building or stepping a simulation.
#[derive(Debug, Clone, PartialEq)]
pub enum PhysicsError {
    /// A parameter lies outside its allowed range.
    ParamOutOfRange {
        /// Parameter name, as the FMU variable (e.g. `vehicle.m1`).
        name: String,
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

impl fmt::Display for PhysicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::ParamOutOfRange {
                name,
                value,
                allowed,
            } => {
                write!(
                    f,
                    "parameter {name} = {} is out of range (allowed: {allowed})",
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
                    "the solution diverged (non-finite value) at t = {time} s"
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
            Self::EigenNotConverged { iterations } => write!(
                f,
                "eigen solve for the Rayleigh damping did not converge in {iterations} iterations"
            ),
            Self::BadProfile { reason } => write!(f, "bad road profile: {reason}"),
        }
    }
}

impl std::error::Error for PhysicsError {}
