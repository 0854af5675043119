//! The exported FMI 2.0 functions (common and Co-Simulation), each a one-line delegation.
//!
//! Every function has the contract of its FMI 2.0 specification; the bodies live in
//! [`super::calls`], which checks pointers and runs the call through [`super::guard`].
#![allow(non_snake_case, clippy::missing_safety_doc)]
use super::calls;
use super::types::*;
use crate::model::state_machine::Function;

/// `fmi2GetTypesPlatform`: `"default"`.
#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> fmi2String {
    calls::static_str(TYPES_PLATFORM)
}

/// `fmi2GetVersion`: `"2.0"`.
#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> fmi2String {
    calls::static_str(VERSION)
}

/// `fmi2SetDebugLogging`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::set_debug_logging(c, loggingOn, nCategories, categories) }
}

/// `fmi2Instantiate`: NULL for a wrong GUID, an empty name or fmuType ModelExchange.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe {
        calls::instantiate(
            instanceName,
            fmuType,
            fmuGUID,
            fmuResourceLocation,
            functions,
            visible,
            loggingOn,
        )
    }
}

/// `fmi2FreeInstance`.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::free_instance(c) }
}

/// `fmi2SetupExperiment`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe {
        calls::setup_experiment(
            c,
            toleranceDefined,
            tolerance,
            startTime,
            stopTimeDefined,
            stopTime,
        )
    }
}

/// `fmi2EnterInitializationMode`.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::transition(c, Function::EnterInitializationMode) }
}

/// `fmi2ExitInitializationMode`: builds the simulation and validates the parameters.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::transition(c, Function::ExitInitializationMode) }
}

/// `fmi2Terminate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::transition(c, Function::Terminate) }
}

/// `fmi2Reset`.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::transition(c, Function::Reset) }
}

/// `fmi2GetReal`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::get_real(c, vr, nvr, value) }
}

/// `fmi2GetInteger`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::get_integer(c, vr, nvr, value) }
}

/// `fmi2GetBoolean`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::get_boolean(c, vr, nvr, value) }
}

/// `fmi2GetString`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::get_string(c, vr, nvr, value) }
}

/// `fmi2SetReal`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::set_real(c, vr, nvr, value) }
}

/// `fmi2SetInteger`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::set_integer(c, vr, nvr, value) }
}

/// `fmi2SetBoolean`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::set_boolean(c, vr, nvr, value) }
}

/// `fmi2SetString`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::set_string(c, vr, nvr, value) }
}

/// `fmi2GetFMUstate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::get_fmu_state(c, state) }
}

/// `fmi2SetFMUstate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::set_fmu_state(c, state) }
}

/// `fmi2FreeFMUstate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::free_fmu_state(c, state) }
}

/// `fmi2SerializedFMUstateSize`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::serialized_size(c, state, size) }
}

/// `fmi2SerializeFMUstate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    state: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::serialize(c, state, serializedState, size) }
}

/// `fmi2DeSerializeFMUstate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::deserialize(c, serializedState, size, state) }
}

/// `fmi2GetDirectionalDerivative`: fmi2Error (providesDirectionalDerivative = false).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::directional_derivative(c) }
}

/// `fmi2SetRealInputDerivatives`: order 1 of `a0`, for the next step.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::set_input_derivatives(c, vr, nvr, order, value) }
}

/// `fmi2GetRealOutputDerivatives`: orders 1 and 2 of the displacement outputs.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::get_output_derivatives(c, vr, nvr, order, value) }
}

/// `fmi2DoStep`.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe {
        calls::do_step(
            c,
            currentCommunicationPoint,
            communicationStepSize,
            noSetFMUStatePriorToCurrentPoint,
        )
    }
}

/// `fmi2CancelStep`: fmi2Error (no asynchronous steps).
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::cancel_step(c) }
}

/// `fmi2GetStatus`: fmi2Error (no asynchronous steps, so no fmi2DoStepStatus).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::get_status(c, Function::GetStatus, s, value, |_, _| None) }
}

/// `fmi2GetRealStatus`: fmi2LastSuccessfulTime.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe {
        calls::get_status(c, Function::GetRealStatus, s, value, |i, k| {
            (k == fmi2LastSuccessfulTime).then(|| i.last_successful_time())
        })
    }
}

/// `fmi2GetIntegerStatus`: no Integer status kinds (fmi2Error).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::get_status(c, Function::GetIntegerStatus, s, value, |_, _| None) }
}

/// `fmi2GetBooleanStatus`: fmi2Terminated = false (the slave never asks to stop).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe {
        calls::get_status(c, Function::GetBooleanStatus, s, value, |_, k| {
            (k == fmi2Terminated).then_some(fmi2False)
        })
    }
}

/// `fmi2GetStringStatus`: no pending step, so no fmi2PendingStatus (fmi2Error).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: the caller follows the FMI 2.0 contract of this function.
    unsafe { calls::get_status(c, Function::GetStringStatus, s, value, |_, _| None) }
}
