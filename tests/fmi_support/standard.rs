//! The FMI 2.0 Co-Simulation calling-sequence rules as the STANDARD states them (FMI 2.0.4,
//! section 4.2.4), written independently of the crate's own masks in
//! `src/fmi2/state_machine.rs`, plus the FMU's documented deviations. Shared by the call
//! matrix (tests/fmi_call_matrix.rs) and the call-sequence fuzz target
//! (fuzz/fuzz_targets/call_sequence.rs), which both check the FMU against these rules.
use super::{vr, Fmu};
use std::ffi::c_char;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::guard::Component;
use vehicle_bridge::fmi2::types::*;
use vehicle_bridge::model::Phase;

/// The reachable states, in the column order of the tables below.
pub const STATES: [Phase; 5] = [
    Phase::Instantiated,
    Phase::Initialization,
    Phase::Stepping,
    Phase::Terminated,
    Phase::Error,
];

/// FMI 2.0 section 4.2.4, Co-Simulation: "x" = the function may be called in that state.
/// Columns: instantiated, initializationMode, stepComplete, terminated, error.
pub const STANDARD: &[(&str, &str)] = &[
    ("fmi2SetDebugLogging", "xxxxx"),
    ("fmi2FreeInstance", "xxxxx"),
    ("fmi2SetupExperiment", "x----"),
    ("fmi2EnterInitializationMode", "x----"),
    ("fmi2ExitInitializationMode", "-x---"),
    ("fmi2Terminate", "--x--"),
    ("fmi2Reset", "xxxxx"),
    ("fmi2GetReal", "-xxxx"),
    ("fmi2GetInteger", "-xxxx"),
    ("fmi2GetBoolean", "-xxxx"),
    ("fmi2GetString", "-xxxx"),
    ("fmi2SetReal", "xxx--"),
    ("fmi2SetInteger", "xxx--"),
    ("fmi2SetBoolean", "xxx--"),
    ("fmi2SetString", "xxx--"),
    ("fmi2GetFMUstate", "xxxxx"),
    ("fmi2SetFMUstate", "xxxxx"),
    ("fmi2FreeFMUstate", "xxxxx"),
    ("fmi2SerializedFMUstateSize", "xxxxx"),
    ("fmi2SerializeFMUstate", "xxxxx"),
    ("fmi2DeSerializeFMUstate", "xxxxx"),
    ("fmi2GetDirectionalDerivative", "-xxxx"),
    ("fmi2SetRealInputDerivatives", "xxx--"),
    ("fmi2GetRealOutputDerivatives", "--xxx"),
    ("fmi2DoStep", "--x--"),
    ("fmi2CancelStep", "-----"),
    ("fmi2GetStatus", "--xx-"),
    ("fmi2GetRealStatus", "--xx-"),
    ("fmi2GetIntegerStatus", "--xx-"),
    ("fmi2GetBooleanStatus", "--xx-"),
    ("fmi2GetStringStatus", "--xx-"),
];

/// The functions of the FMI 2.0 Co-Simulation interface that take no instance (callable before
/// any): with [`STANDARD`], every function of fmi2Functions.h (the common functions and the
/// Co-Simulation ones).
pub const WITHOUT_INSTANCE: &[&str] =
    &["fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2Instantiate"];

/// The FMU's documented deviations from `STANDARD` (all: allowed where the standard is
/// silent or forbids), see the comments on `READABLE` and the module doc of
/// `src/fmi2/state_machine.rs`.
pub const DEVIATIONS: &[(&str, Phase, &str)] = &[
    // READABLE includes Instantiated: masters read start values (and outputs) there.
    ("fmi2GetReal", Phase::Instantiated, "reads in instantiated"),
    (
        "fmi2GetInteger",
        Phase::Instantiated,
        "reads in instantiated",
    ),
    (
        "fmi2GetBoolean",
        Phase::Instantiated,
        "reads in instantiated",
    ),
    (
        "fmi2GetString",
        Phase::Instantiated,
        "reads in instantiated",
    ),
    // Same READABLE mask; the call still fails, as "not supported".
    (
        "fmi2GetDirectionalDerivative",
        Phase::Instantiated,
        "READABLE mask",
    ),
    // Status getters also in Error, to inspect a failed run.
    ("fmi2GetStatus", Phase::Error, "status in error"),
    ("fmi2GetRealStatus", Phase::Error, "status in error"),
    ("fmi2GetIntegerStatus", Phase::Error, "status in error"),
    ("fmi2GetBooleanStatus", Phase::Error, "status in error"),
    ("fmi2GetStringStatus", Phase::Error, "status in error"),
];

fn column(s: Phase) -> usize {
    STATES.iter().position(|x| *x == s).unwrap()
}

pub fn standard_allows(f: &str, s: Phase) -> bool {
    let row = STANDARD
        .iter()
        .find(|(n, _)| *n == f)
        .unwrap_or_else(|| panic!("{f} not in the table"))
        .1;
    row.as_bytes()[column(s)] == b'x'
}

pub fn fmu_allows(f: &str, s: Phase) -> bool {
    standard_allows(f, s) || DEVIATIONS.iter().any(|(n, st, _)| *n == f && *st == s)
}

/// The instance's FMI state, read through the component (the test links the rlib).
pub fn phase(f: &Fmu) -> Phase {
    // SAFETY: f.c is a live component created by fmi2Instantiate.
    unsafe { (*f.c.cast::<Component>()).instance.phase() }
}

/// What a call does in a state where it is allowed.
#[derive(Clone, Copy, PartialEq, Debug)]
pub enum Allowed {
    /// fmi2OK, then the instance is in this state (None: unchanged).
    Ok(Option<Phase>),
    /// fmi2Error for a reason other than the state machine (message contains the text).
    Fails(&'static str),
}

/// The standard's outcome of an allowed call with the valid arguments the matrix uses (see
/// `call` in tests/fmi_call_matrix.rs), in `state`. fmi2SetFMUstate restores an FMU state
/// taken right after instantiation; callers restoring another state override that case.
pub fn allowed_outcome(name: &str, state: Phase) -> Allowed {
    use Allowed::*;
    match name {
        "fmi2EnterInitializationMode" => Ok(Some(Phase::Initialization)),
        "fmi2ExitInitializationMode" => Ok(Some(Phase::Stepping)),
        "fmi2Terminate" => Ok(Some(Phase::Terminated)),
        "fmi2Reset" => Ok(Some(Phase::Instantiated)),
        // The FMU state was taken right after instantiation.
        "fmi2SetFMUstate" => Ok(Some(Phase::Instantiated)),
        "fmi2SetInteger" | "fmi2SetBoolean" | "fmi2SetString" if state == Phase::Stepping => {
            // variability = fixed: settable only before fmi2ExitInitializationMode.
            Fails("cannot be set: fixed parameters")
        }
        "fmi2GetDirectionalDerivative" => Fails("providesDirectionalDerivative = false"),
        "fmi2GetStatus" => Fails("there is no asynchronous step"),
        "fmi2GetIntegerStatus" => Fails("fmi2LastSuccessfulTime is a Real status"),
        "fmi2GetStringStatus" => Fails("there is no asynchronous step"),
        _ => Ok(None),
    }
}

/// Calls `name` with fixed valid arguments, for the functions whose arguments need no
/// context (no FMU state, no time, no input value); None for the others. The outcomes in
/// [`allowed_outcome`] are for these arguments.
///
/// # Safety
/// `c` must be a live instance from `fmi2Instantiate`.
pub unsafe fn call_with_fixed_arguments(name: &str, c: fmi2Component) -> Option<fmi2Status> {
    let x = vr("vehicle.x");
    let a0 = vr("a0");
    // SAFETY: the caller's instance; every array has the length passed.
    let status = unsafe {
        match name {
            "fmi2SetDebugLogging" => fmi2SetDebugLogging(c, fmi2True, 0, std::ptr::null()),
            "fmi2SetupExperiment" => fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
            "fmi2EnterInitializationMode" => fmi2EnterInitializationMode(c),
            "fmi2ExitInitializationMode" => fmi2ExitInitializationMode(c),
            "fmi2Terminate" => fmi2Terminate(c),
            "fmi2Reset" => fmi2Reset(c),
            "fmi2GetReal" => {
                let vrs = [a0, x, vr("vehicle.v0")];
                fmi2GetReal(c, vrs.as_ptr(), 3, [0.0; 3].as_mut_ptr())
            }
            "fmi2GetInteger" => fmi2GetInteger(c, &vr("bridge.nSpans"), 1, &mut 0),
            "fmi2GetBoolean" => fmi2GetBoolean(c, &vr("contact.continuous"), 1, &mut 0),
            "fmi2GetString" => {
                let mut s: *const c_char = std::ptr::null();
                fmi2GetString(c, &vr("road.profileFile"), 1, &mut s)
            }
            // Integer, Boolean and String variables are all fixed parameters: setting them is
            // valid before fmi2ExitInitializationMode only (the values are the defaults).
            "fmi2SetInteger" => fmi2SetInteger(c, &vr("bridge.nSpans"), 1, &3),
            "fmi2SetBoolean" => fmi2SetBoolean(c, &vr("contact.continuous"), 1, &fmi2True),
            "fmi2SetString" => fmi2SetString(c, &vr("road.profileFile"), 1, &c"".as_ptr()),
            "fmi2GetDirectionalDerivative" => {
                let mut dv = 0.0;
                fmi2GetDirectionalDerivative(c, &x, 1, &a0, 1, &1.0, &mut dv)
            }
            "fmi2SetRealInputDerivatives" => fmi2SetRealInputDerivatives(c, &a0, 1, &1, &0.5),
            "fmi2GetRealOutputDerivatives" => fmi2GetRealOutputDerivatives(c, &x, 1, &1, &mut 0.0),
            "fmi2CancelStep" => fmi2CancelStep(c),
            "fmi2GetStatus" => fmi2GetStatus(c, fmi2DoStepStatus, &mut fmi2Status::fmi2OK),
            "fmi2GetRealStatus" => fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &mut 0.0),
            "fmi2GetIntegerStatus" => fmi2GetIntegerStatus(c, fmi2LastSuccessfulTime, &mut 0),
            "fmi2GetBooleanStatus" => fmi2GetBooleanStatus(c, fmi2Terminated, &mut 0),
            "fmi2GetStringStatus" => {
                let mut s: *const c_char = std::ptr::null();
                fmi2GetStringStatus(c, fmi2PendingStatus, &mut s)
            }
            _ => return None,
        }
    };
    Some(status)
}
