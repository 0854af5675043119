//! The FMI 2.0 Co-Simulation state machine (FMI 2.0.4, section 4.2.4) over the model's
//! lifecycle [`Phase`]s.
//!
//! Each [`Function`] has the mask of the phases in which it may be called (as the
//! Reference-FMUs do with `MASK_fmi2DoStep`); the guard checks
//! `function.allowed_in(phase)` before running a call. The standard's states map one to one
//! onto the phases this FMU enters ([`state_name`]); its other states (startAndEnd,
//! stepInProgress, stepFailed, stepCanceled) are never entered (no asynchronous steps, no
//! discarded steps), so no mask needs them.
//!
//! Deviations from the standard's table, all towards leniency and documented here:
//! the `fmi2Get*` value functions are also allowed in `instantiated` (see [`READABLE`]), the
//! `fmi2Get*Status` functions and `fmi2GetFMUstate`/serialization also in `error` (to inspect
//! and save a failed run), and `fmi2FreeInstance` also in `fatal` (freeing Rust memory is
//! always safe).
use crate::model::lifecycle::Phase;

const INSTANTIATED: u32 = Phase::Instantiated.bit();
const INIT: u32 = Phase::Initialization.bit();
const COMPLETE: u32 = Phase::Stepping.bit();
const TERMINATED: u32 = Phase::Terminated.bit();
const ERROR: u32 = Phase::Error.bit();
const FATAL: u32 = Phase::Fatal.bit();

/// States reachable after instantiation, except the failure states.
const ALIVE: u32 = INSTANTIATED | INIT | COMPLETE | TERMINATED;
/// States in which variables can be read. FMI 2.0 lists no fmi2Get* in Instantiated, but
/// masters read start values there to show them (and some read outputs); refusing would move
/// the instance to Error over a harmless read, so reads are answered there too.
pub const READABLE: u32 = ALIVE | ERROR;
/// States in which inputs and parameters can be set.
const SETTABLE: u32 = INSTANTIATED | INIT | COMPLETE;

/// The name of the FMI 2.0 Co-Simulation state a phase is, as in the standard's diagram.
pub const fn state_name(phase: Phase) -> &'static str {
    match phase {
        Phase::Instantiated => "instantiated",
        Phase::Initialization => "initializationMode",
        Phase::Stepping => "stepComplete",
        Phase::Terminated => "terminated",
        Phase::Error => "error",
        Phase::Fatal => "fatal",
    }
}

/// Every FMI 2.0 function that takes an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[allow(missing_docs)] // each variant is the FMI function of the same name
pub enum Function {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl Function {
    /// The C name of the function.
    pub const fn name(self) -> &'static str {
        match self {
            Self::SetDebugLogging => "fmi2SetDebugLogging",
            Self::FreeInstance => "fmi2FreeInstance",
            Self::SetupExperiment => "fmi2SetupExperiment",
            Self::EnterInitializationMode => "fmi2EnterInitializationMode",
            Self::ExitInitializationMode => "fmi2ExitInitializationMode",
            Self::Terminate => "fmi2Terminate",
            Self::Reset => "fmi2Reset",
            Self::GetReal => "fmi2GetReal",
            Self::GetInteger => "fmi2GetInteger",
            Self::GetBoolean => "fmi2GetBoolean",
            Self::GetString => "fmi2GetString",
            Self::SetReal => "fmi2SetReal",
            Self::SetInteger => "fmi2SetInteger",
            Self::SetBoolean => "fmi2SetBoolean",
            Self::SetString => "fmi2SetString",
            Self::GetFmuState => "fmi2GetFMUstate",
            Self::SetFmuState => "fmi2SetFMUstate",
            Self::FreeFmuState => "fmi2FreeFMUstate",
            Self::SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            Self::SerializeFmuState => "fmi2SerializeFMUstate",
            Self::DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            Self::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Self::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Self::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Self::DoStep => "fmi2DoStep",
            Self::CancelStep => "fmi2CancelStep",
            Self::GetStatus => "fmi2GetStatus",
            Self::GetRealStatus => "fmi2GetRealStatus",
            Self::GetIntegerStatus => "fmi2GetIntegerStatus",
            Self::GetBooleanStatus => "fmi2GetBooleanStatus",
            Self::GetStringStatus => "fmi2GetStringStatus",
        }
    }

    /// The phases in which the function may be called (bits of [`Phase::bit`]).
    pub const fn mask(self) -> u32 {
        match self {
            Self::SetDebugLogging => ALIVE | ERROR,
            Self::FreeInstance => ALIVE | ERROR | FATAL,
            Self::SetupExperiment | Self::EnterInitializationMode => INSTANTIATED,
            Self::ExitInitializationMode => INIT,
            Self::Terminate => COMPLETE,
            Self::Reset => ALIVE | ERROR,
            Self::GetReal | Self::GetInteger | Self::GetBoolean | Self::GetString => READABLE,
            Self::SetReal | Self::SetInteger | Self::SetBoolean | Self::SetString => SETTABLE,
            Self::GetFmuState
            | Self::SetFmuState
            | Self::FreeFmuState
            | Self::SerializedFmuStateSize
            | Self::SerializeFmuState
            | Self::DeSerializeFmuState => ALIVE | ERROR,
            Self::GetDirectionalDerivative => READABLE,
            Self::SetRealInputDerivatives => SETTABLE,
            Self::GetRealOutputDerivatives => COMPLETE | TERMINATED | ERROR,
            Self::DoStep => COMPLETE,
            // Only in stepInProgress, which this FMU never enters (canRunAsynchronuously = false).
            Self::CancelStep => 0,
            Self::GetStatus
            | Self::GetRealStatus
            | Self::GetIntegerStatus
            | Self::GetBooleanStatus
            | Self::GetStringStatus => COMPLETE | TERMINATED | ERROR,
        }
    }

    /// Whether the function may be called in `phase`.
    pub const fn allowed_in(self, phase: Phase) -> bool {
        self.mask() & phase.bit() != 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn do_step_only_when_step_complete() {
        for p in Phase::ALL {
            assert_eq!(
                Function::DoStep.allowed_in(p),
                p == Phase::Stepping,
                "{p:?}"
            );
        }
    }

    #[test]
    fn error_state_allows_only_recovery_and_reads() {
        let allowed: Vec<_> = [
            Function::SetReal,
            Function::DoStep,
            Function::Terminate,
            Function::Reset,
            Function::SetFmuState,
            Function::FreeInstance,
            Function::GetReal,
            Function::GetStatus,
        ]
        .into_iter()
        .filter(|f| f.allowed_in(Phase::Error))
        .collect();
        assert_eq!(
            allowed,
            [
                Function::Reset,
                Function::SetFmuState,
                Function::FreeInstance,
                Function::GetReal,
                Function::GetStatus
            ]
        );
    }
}
