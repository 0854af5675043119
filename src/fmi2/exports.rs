//! The exported FMI 2.0 functions (common and Co-Simulation).
//!
//! Every function has the contract of its FMI 2.0 specification. Each instance-taking one is
//! one delegation through [`guard::call`] (NULL check, panic barrier, state-machine check,
//! status and logging) to its body in [`calls`] or to the [`crate::model::Instance`]
//! operation itself; `fmi2Instantiate` (no instance yet) and `fmi2FreeInstance` (which
//! releases it) go through [`calls::instantiate`] and [`guard::free`].
//!
//! The functions are declared through one macro that also records each signature in
//! [`EXPORTS`], from which the C header `tests/c/fmi2_abi.h` is generated
//! ([`super::c_header`]): the header's prototypes are the compiled signatures.
#![allow(non_snake_case, clippy::missing_safety_doc)]
use super::calls;
use super::guard;
use super::state_machine::Function;
use super::types::*;
use crate::model::Instance;

/// The C signature of one exported function, as Rust source text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Export {
    /// The symbol name.
    pub name: &'static str,
    /// The doc comment (written above the prototype in the header).
    pub doc: &'static str,
    /// The return type (`()` for none).
    pub ret: &'static str,
    /// The parameters: name and type.
    pub params: &'static [(&'static str, &'static str)],
}

macro_rules! exports {
    (@ret) => { "()" };
    (@ret $ret:ty) => { stringify!($ret) };
    ($( $(#[doc = $doc:literal])+ fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? $body:block )*) => {
        $(
            $(#[doc = $doc])+
            #[no_mangle]
            pub unsafe extern "C" fn $name($($arg: $ty),*) $(-> $ret)? $body
        )*

        /// The exported functions' signatures, in declaration order.
        pub const EXPORTS: &[Export] = &[
            $( Export {
                name: stringify!($name),
                doc: concat!($($doc, "\n"),+),
                ret: exports!(@ret $($ret)?),
                params: &[$( (stringify!($arg), stringify!($ty)), )*],
            }, )*
        ];
    };
}

exports! {
    /// `fmi2GetTypesPlatform`: `"default"`.
    fn fmi2GetTypesPlatform() -> fmi2String {
        TYPES_PLATFORM.as_ptr()
    }

    /// `fmi2GetVersion`: `"2.0"`.
    fn fmi2GetVersion() -> fmi2String {
        VERSION.as_ptr()
    }

    /// `fmi2SetDebugLogging`: the categories of the modelDescription's `LogCategories`.
    fn fmi2SetDebugLogging(c: fmi2Component, loggingOn: fmi2Boolean, nCategories: usize, categories: *const fmi2String) -> fmi2Status {
        // SAFETY (here and below): the caller follows the FMI 2.0 contract of the function.
        unsafe { guard::call(c, Function::SetDebugLogging, || format!("loggingOn={loggingOn}, nCategories={nCategories}"), |comp| calls::set_debug_logging(comp, loggingOn, nCategories, categories)) }
    }

    /// `fmi2Instantiate`: NULL for a wrong GUID, an empty name or fmuType ModelExchange
    /// (`visible` is ignored: there is no user interface).
    fn fmi2Instantiate(instanceName: fmi2String, fmuType: fmi2Type, fmuGUID: fmi2String, fmuResourceLocation: fmi2String, functions: *const fmi2CallbackFunctions, visible: fmi2Boolean, loggingOn: fmi2Boolean) -> fmi2Component {
        let _ = visible;
        unsafe { calls::instantiate(instanceName, fmuType, fmuGUID, fmuResourceLocation, functions, loggingOn) }
    }

    /// `fmi2FreeInstance`: also frees the FMU states the importer did not free.
    fn fmi2FreeInstance(c: fmi2Component) {
        unsafe { guard::free(c) }
    }

    /// `fmi2SetupExperiment` (the tolerance is not used).
    fn fmi2SetupExperiment(c: fmi2Component, toleranceDefined: fmi2Boolean, tolerance: fmi2Real, startTime: fmi2Real, stopTimeDefined: fmi2Boolean, stopTime: fmi2Real) -> fmi2Status {
        unsafe { guard::call(c, Function::SetupExperiment, || calls::setup_args(toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime), |comp| calls::setup_experiment(comp, startTime, stopTimeDefined, stopTime)) }
    }

    /// `fmi2EnterInitializationMode`.
    fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
        unsafe { guard::call(c, Function::EnterInitializationMode, String::new, |comp| comp.instance.enter_initialization_mode()) }
    }

    /// `fmi2ExitInitializationMode`: builds the simulation and validates the parameters.
    fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
        unsafe { guard::call(c, Function::ExitInitializationMode, String::new, |comp| comp.instance.exit_initialization_mode()) }
    }

    /// `fmi2Terminate`.
    fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
        unsafe { guard::call(c, Function::Terminate, String::new, |comp| comp.instance.terminate()) }
    }

    /// `fmi2Reset`: back to `instantiated` with the start values.
    fn fmi2Reset(c: fmi2Component) -> fmi2Status {
        unsafe { guard::call(c, Function::Reset, String::new, |comp| comp.instance.reset()) }
    }

    /// `fmi2GetReal`: parameters, the input and the outputs.
    fn fmi2GetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real) -> fmi2Status {
        unsafe { guard::call(c, Function::GetReal, || calls::values_args::<()>(vr, nvr, None), |comp| calls::get_values(comp, vr, nvr, value, Instance::get_real, |x| x)) }
    }

    /// `fmi2GetInteger`.
    fn fmi2GetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Integer) -> fmi2Status {
        unsafe { guard::call(c, Function::GetInteger, || calls::values_args::<()>(vr, nvr, None), |comp| calls::get_values(comp, vr, nvr, value, |i, r| i.get_integer(r), |x| x)) }
    }

    /// `fmi2GetBoolean`.
    fn fmi2GetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Boolean) -> fmi2Status {
        unsafe { guard::call(c, Function::GetBoolean, || calls::values_args::<()>(vr, nvr, None), |comp| calls::get_values(comp, vr, nvr, value, |i, r| i.get_boolean(r), fmi2Boolean::from)) }
    }

    /// `fmi2GetString`: the strings stay valid until the next `fmi2GetString` on the instance.
    fn fmi2GetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) -> fmi2Status {
        unsafe { guard::call(c, Function::GetString, || calls::values_args::<()>(vr, nvr, None), |comp| calls::get_string(comp, vr, nvr, value)) }
    }

    /// `fmi2SetReal`: parameters before initialization ends, the input `a0` until terminated.
    fn fmi2SetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) -> fmi2Status {
        unsafe { guard::call(c, Function::SetReal, || calls::values_args(vr, nvr, Some(value)), |comp| calls::set_values(comp, vr, nvr, value, |x| x, Instance::set_real)) }
    }

    /// `fmi2SetInteger`.
    fn fmi2SetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Integer) -> fmi2Status {
        unsafe { guard::call(c, Function::SetInteger, || calls::values_args(vr, nvr, Some(value)), |comp| calls::set_values(comp, vr, nvr, value, |x| x, Instance::set_integer)) }
    }

    /// `fmi2SetBoolean`: any non-zero value is true.
    fn fmi2SetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Boolean) -> fmi2Status {
        unsafe { guard::call(c, Function::SetBoolean, || calls::values_args(vr, nvr, Some(value)), |comp| calls::set_values(comp, vr, nvr, value, |x| x != fmi2False, Instance::set_boolean)) }
    }

    /// `fmi2SetString` (the strings are copied).
    fn fmi2SetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2String) -> fmi2Status {
        unsafe { guard::call(c, Function::SetString, || calls::values_args::<()>(vr, nvr, None), |comp| calls::set_string(comp, vr, nvr, value)) }
    }

    /// `fmi2GetFMUstate`: a new state if `*FMUstate` is NULL, else the given one overwritten.
    fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
        unsafe { guard::call(c, Function::GetFmuState, String::new, |comp| calls::get_fmu_state(comp, FMUstate)) }
    }

    /// `fmi2SetFMUstate`: continues from the state (its phase included).
    fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
        unsafe { guard::call(c, Function::SetFmuState, String::new, |comp| calls::set_fmu_state(comp, FMUstate)) }
    }

    /// `fmi2FreeFMUstate`: sets `*FMUstate` to NULL.
    fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
        unsafe { guard::call(c, Function::FreeFmuState, String::new, |comp| calls::free_fmu_state(comp, FMUstate)) }
    }

    /// `fmi2SerializedFMUstateSize`.
    fn fmi2SerializedFMUstateSize(c: fmi2Component, FMUstate: fmi2FMUstate, size: *mut usize) -> fmi2Status {
        unsafe { guard::call(c, Function::SerializedFmuStateSize, String::new, |comp| calls::serialized_size(comp, FMUstate, size)) }
    }

    /// `fmi2SerializeFMUstate`: `size` must be at least `fmi2SerializedFMUstateSize`.
    fn fmi2SerializeFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate, serializedState: *mut fmi2Byte, size: usize) -> fmi2Status {
        unsafe { guard::call(c, Function::SerializeFmuState, || format!("size={size}"), |comp| calls::serialize(comp, FMUstate, serializedState, size)) }
    }

    /// `fmi2DeSerializeFMUstate`: bytes from another build (GUID) or altered are refused.
    fn fmi2DeSerializeFMUstate(c: fmi2Component, serializedState: *const fmi2Byte, size: usize, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
        unsafe { guard::call(c, Function::DeSerializeFmuState, || format!("size={size}"), |comp| calls::deserialize(comp, serializedState, size, FMUstate)) }
    }

    /// `fmi2GetDirectionalDerivative`: fmi2Error (providesDirectionalDerivative = false).
    fn fmi2GetDirectionalDerivative(c: fmi2Component, vUnknown_ref: *const fmi2ValueReference, nUnknown: usize, vKnown_ref: *const fmi2ValueReference, nKnown: usize, dvKnown: *const fmi2Real, dvUnknown: *mut fmi2Real) -> fmi2Status {
        let _ = (vUnknown_ref, nUnknown, vKnown_ref, nKnown, dvKnown, dvUnknown);
        unsafe { guard::call(c, Function::GetDirectionalDerivative, String::new, |_| calls::directional_derivative()) }
    }

    /// `fmi2SetRealInputDerivatives`: order 1 of `a0`, for the next step.
    fn fmi2SetRealInputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *const fmi2Real) -> fmi2Status {
        unsafe { guard::call(c, Function::SetRealInputDerivatives, || calls::derivatives_args(vr, nvr, order, Some(value)), |comp| calls::set_input_derivatives(comp, vr, nvr, order, value)) }
    }

    /// `fmi2GetRealOutputDerivatives`: orders 1 and 2 of the displacement outputs.
    fn fmi2GetRealOutputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *mut fmi2Real) -> fmi2Status {
        unsafe { guard::call(c, Function::GetRealOutputDerivatives, || calls::derivatives_args(vr, nvr, order, None), |comp| calls::get_output_derivatives(comp, vr, nvr, order, value)) }
    }

    /// `fmi2DoStep` (synchronous: never returns `fmi2Pending`).
    fn fmi2DoStep(c: fmi2Component, currentCommunicationPoint: fmi2Real, communicationStepSize: fmi2Real, noSetFMUStatePriorToCurrentPoint: fmi2Boolean) -> fmi2Status {
        unsafe { guard::call(c, Function::DoStep, || calls::step_args(currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint), |comp| comp.instance.do_step(currentCommunicationPoint, communicationStepSize)) }
    }

    /// `fmi2CancelStep`: fmi2Error (no asynchronous steps).
    fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
        unsafe { guard::call(c, Function::CancelStep, String::new, |_| calls::cancel_step()) }
    }

    /// `fmi2GetStatus`: fmi2Error (no asynchronous steps, so no fmi2DoStepStatus).
    fn fmi2GetStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
        unsafe { guard::call(c, Function::GetStatus, || format!("kind={s}"), |comp| calls::get_status(comp, s, value, |_, _| None)) }
    }

    /// `fmi2GetRealStatus`: fmi2LastSuccessfulTime.
    fn fmi2GetRealStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
        unsafe { guard::call(c, Function::GetRealStatus, || format!("kind={s}"), |comp| calls::get_status(comp, s, value, |i, k| (k == fmi2LastSuccessfulTime).then(|| i.last_successful_time()))) }
    }

    /// `fmi2GetIntegerStatus`: no Integer status kinds (fmi2Error).
    fn fmi2GetIntegerStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status {
        unsafe { guard::call(c, Function::GetIntegerStatus, || format!("kind={s}"), |comp| calls::get_status(comp, s, value, |_, _| None)) }
    }

    /// `fmi2GetBooleanStatus`: fmi2Terminated = false (the slave never asks to stop).
    fn fmi2GetBooleanStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
        unsafe { guard::call(c, Function::GetBooleanStatus, || format!("kind={s}"), |comp| calls::get_status(comp, s, value, |_, k| (k == fmi2Terminated).then_some(fmi2False))) }
    }

    /// `fmi2GetStringStatus`: no pending step, so no fmi2PendingStatus (fmi2Error).
    fn fmi2GetStringStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status {
        unsafe { guard::call(c, Function::GetStringStatus, || format!("kind={s}"), |comp| calls::get_status(comp, s, value, |_, _| None)) }
    }
}
