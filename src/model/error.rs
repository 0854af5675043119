//! Errors of the FMI semantics layer. Each carries the data needed for a useful log
//! message; the C layer turns them into `fmi2Error` (or `fmi2Fatal`) and logs the message.
use super::variables::VarType;
use std::fmt;
use vbi_physics::error::number;
use vbi_physics::PhysicsError;

/// Everything that can go wrong in an FMI call.
#[derive(Debug, Clone, PartialEq)]
pub enum ModelError {
    /// An error of the physics core (parameter ranges, divergence, state mismatch).
    Physics(PhysicsError),
    /// A value reference that is not in the table.
    UnknownValueReference {
        /// The reference.
        vr: u32,
        /// The type the caller asked for.
        ty: VarType,
    },
    /// A value reference of a variable of another type.
    WrongType {
        /// Variable name.
        name: String,
        /// The type the caller asked for.
        requested: VarType,
        /// The variable's type.
        actual: VarType,
    },
    /// The variable cannot be set now (outputs never; fixed parameters only before
    /// `fmi2ExitInitializationMode`).
    NotSettable {
        /// Variable name.
        name: String,
        /// Why not.
        reason: &'static str,
    },
    /// A Real value that is NaN or infinite.
    NotFinite {
        /// Variable name.
        name: String,
        /// The value.
        value: f64,
    },
    /// A parameter outside its allowed range (checked at `fmi2ExitInitializationMode`).
    Parameter {
        /// Variable name.
        name: String,
        /// The value, formatted.
        value: String,
        /// The allowed range, in words.
        allowed: String,
    },
    /// A resource (road profile file) could not be located or read.
    Resource {
        /// What went wrong, with the path.
        reason: String,
    },
    /// A malformed `file:` URI.
    BadUri {
        /// The URI.
        uri: String,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// A bad argument of a call (step size, communication point, null pointer, order); the
    /// adapter names the function in its message.
    Argument {
        /// What is wrong.
        reason: String,
    },
    /// A feature this FMU does not provide.
    Unsupported {
        /// Why, with the relevant capability flag.
        reason: &'static str,
    },
    /// Serialized FMU-state bytes that are corrupt, truncated or from another FMU.
    Snapshot {
        /// What is wrong.
        reason: String,
    },
    /// A call that needs the simulation before it exists.
    NoSimulation,
    /// A matrix of the model is singular in floating point although every parameter is in its
    /// range (e.g. a pier 1e-300 m high): the variables it is made of.
    Singular {
        /// The matrix (`bridge effective`, `vehicle stiffness on rigid ground`).
        matrix: &'static str,
        /// The variables that enter it, in words.
        check: String,
    },
    /// The model is too ill-conditioned for a part of the scheme although every parameter is
    /// in its range (the bridge's modes, with piers of next to no mass).
    Conditioning {
        /// What cannot be done, in words.
        what: String,
        /// The variables that enter it, in words.
        check: String,
    },
}

impl From<PhysicsError> for ModelError {
    /// A parameter error of the physics names its parameter by a typed id: it becomes a
    /// [`ModelError::Parameter`] naming the FMU variable (when the FMU exposes it).
    fn from(e: PhysicsError) -> Self {
        if let PhysicsError::ParamOutOfRange {
            param,
            value,
            allowed,
        } = &e
        {
            if let Some(name) = super::params::variable_of(*param) {
                return ModelError::Parameter {
                    name,
                    value: number(*value),
                    allowed: allowed.to_string(),
                };
            }
        }
        ModelError::Physics(e)
    }
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Physics(e) => write!(f, "{e}"),
            Self::UnknownValueReference { vr, ty } => {
                write!(f, "unknown value reference {vr} (of type {})", ty.name())
            }
            Self::WrongType { name, requested, actual } => write!(
                f,
                "variable {name} is of type {}, not {}",
                actual.name(),
                requested.name()
            ),
            Self::NotSettable { name, reason } => write!(f, "variable {name} cannot be set: {reason}"),
            Self::NotFinite { name, value } => write!(f, "variable {name} = {value} is not finite"),
            Self::Parameter { name, value, allowed } => {
                write!(f, "parameter {name} = {value} is out of range (allowed: {allowed})")
            }
            Self::Resource { reason } => write!(f, "resource error: {reason}"),
            Self::BadUri { uri, reason } => write!(f, "bad file URI \"{uri}\": {reason}"),
            Self::Argument { reason } => write!(f, "{reason}"),
            Self::Unsupported { reason } => write!(f, "not supported: {reason}"),
            Self::Snapshot { reason } => write!(f, "invalid FMU state: {reason}"),
            Self::Singular { matrix, check } => {
                write!(f, "the {matrix} matrix is not positive definite; check {check}")
            }
            Self::Conditioning { what, check } => write!(f, "{what}; check {check}"),
            Self::NoSimulation => write!(
                f,
                "the simulation does not exist (it is built from the parameters when initialization ends, or at the first read of an output during it)"
            ),
        }
    }
}

impl std::error::Error for ModelError {}
