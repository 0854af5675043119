//! The FMI 2.0 Co-Simulation state machine as data (FMI 2.0.4, section 4.2.4).
//!
//! Each [`FmiState`] is one bit; each [`Function`] has the mask of the states in which it may
//! be called (as the Reference-FMUs do with `MASK_fmi2DoStep`). The guard of the C layer
//! checks `function.mask() & state.bit() != 0` before running a call.
//!
//! Deviations from the standard's table, all towards leniency and documented here:
//! the `fmi2Get*Status` functions and `fmi2GetFMUstate`/serialization are also allowed in
//! `Error` (to inspect and save a failed run), and `fmi2FreeInstance` also in `Fatal` (freeing
//! Rust memory is always safe).

/// The states of an FMI 2.0 Co-Simulation slave.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FmiState {
    /// Not yet instantiated (or freed).
    StartAndEnd,
    /// After `fmi2Instantiate`, before `fmi2EnterInitializationMode`.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode,
    /// Ready for `fmi2DoStep` (slave initialized).
    StepComplete,
    /// An asynchronous step is running (never entered: canRunAsynchronuously = false).
    StepInProgress,
    /// A step returned `fmi2Discard` (never entered by this FMU).
    StepFailed,
    /// A step was cancelled (never entered by this FMU).
    StepCanceled,
    /// After `fmi2Terminate`.
    Terminated,
    /// After any call returned `fmi2Error`.
    Error,
    /// After a call returned `fmi2Fatal` (an internal panic).
    Fatal,
}

impl FmiState {
    /// The state's bit in a [`Function::mask`].
    pub const fn bit(self) -> u32 {
        1 << (self as u32)
    }

    /// The state's name as in the standard's state diagram.
    pub const fn name(self) -> &'static str {
        match self {
            Self::StartAndEnd => "startAndEnd",
            Self::Instantiated => "instantiated",
            Self::InitializationMode => "initializationMode",
            Self::StepComplete => "stepComplete",
            Self::StepInProgress => "stepInProgress",
            Self::StepFailed => "stepFailed",
            Self::StepCanceled => "stepCanceled",
            Self::Terminated => "terminated",
            Self::Error => "error",
            Self::Fatal => "fatal",
        }
    }

    /// Stable one-byte code, used by FMU-state serialization.
    pub const fn code(self) -> u8 {
        self as u8
    }

    /// Inverse of [`FmiState::code`].
    pub const fn from_code(code: u8) -> Option<FmiState> {
        Some(match code {
            0 => Self::StartAndEnd,
            1 => Self::Instantiated,
            2 => Self::InitializationMode,
            3 => Self::StepComplete,
            4 => Self::StepInProgress,
            5 => Self::StepFailed,
            6 => Self::StepCanceled,
            7 => Self::Terminated,
            8 => Self::Error,
            9 => Self::Fatal,
            _ => return None,
        })
    }
}

const INSTANTIATED: u32 = FmiState::Instantiated.bit();
const INIT: u32 = FmiState::InitializationMode.bit();
const COMPLETE: u32 = FmiState::StepComplete.bit();
const IN_PROGRESS: u32 = FmiState::StepInProgress.bit();
const FAILED: u32 = FmiState::StepFailed.bit();
const CANCELED: u32 = FmiState::StepCanceled.bit();
const TERMINATED: u32 = FmiState::Terminated.bit();
const ERROR: u32 = FmiState::Error.bit();
const FATAL: u32 = FmiState::Fatal.bit();

/// States reachable after instantiation, except the failure states.
const ALIVE: u32 = INSTANTIATED | INIT | COMPLETE | FAILED | CANCELED | TERMINATED;
/// States in which variables can be read. FMI 2.0 lists no fmi2Get* in Instantiated, but
/// masters read start values there to show them (and some read outputs); refusing would move
/// the instance to Error over a harmless read, so reads are answered there too.
const READABLE: u32 = INSTANTIATED | INIT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR;
/// States in which inputs and parameters can be set.
const SETTABLE: u32 = INSTANTIATED | INIT | COMPLETE;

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

    /// The states in which the function may be called (bits of [`FmiState::bit`]).
    pub const fn mask(self) -> u32 {
        match self {
            Self::SetDebugLogging => ALIVE | ERROR,
            Self::FreeInstance => ALIVE | ERROR | FATAL,
            Self::SetupExperiment | Self::EnterInitializationMode => INSTANTIATED,
            Self::ExitInitializationMode => INIT,
            Self::Terminate => COMPLETE | FAILED,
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
            Self::GetRealOutputDerivatives => COMPLETE | FAILED | CANCELED | TERMINATED | ERROR,
            Self::DoStep => COMPLETE,
            Self::CancelStep => IN_PROGRESS,
            Self::GetStatus
            | Self::GetRealStatus
            | Self::GetIntegerStatus
            | Self::GetBooleanStatus
            | Self::GetStringStatus => COMPLETE | IN_PROGRESS | FAILED | TERMINATED | ERROR,
        }
    }

    /// Whether the function may be called in `state`.
    pub const fn allowed_in(self, state: FmiState) -> bool {
        self.mask() & state.bit() != 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip() {
        for code in 0..10u8 {
            let s = FmiState::from_code(code).unwrap();
            assert_eq!(s.code(), code);
        }
        assert_eq!(FmiState::from_code(10), None);
    }

    #[test]
    fn do_step_only_when_step_complete() {
        assert!(Function::DoStep.allowed_in(FmiState::StepComplete));
        for s in [
            FmiState::Instantiated,
            FmiState::InitializationMode,
            FmiState::Error,
        ] {
            assert!(!Function::DoStep.allowed_in(s));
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
        .filter(|f| f.allowed_in(FmiState::Error))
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
