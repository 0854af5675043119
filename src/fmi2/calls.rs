//! The bodies of the exported functions: pointer conversion (through [`super::ffi_util`])
//! and delegation to [`crate::model::Instance`], each run inside [`guard::call`].
//!
//! # Safety (common to every function here)
//! Each function has the contract of the FMI 2.0 function it implements: `c` is NULL or a
//! live instance from `fmi2Instantiate`; every array pointer is NULL or points to as many
//! elements as its count says; every string is NULL or NUL-terminated; FMU-state pointers
//! are NULL or come from this FMU's `fmi2GetFMUstate`/`fmi2DeSerializeFMUstate`.
#![allow(clippy::missing_safety_doc, non_upper_case_globals)] // FMI constant names in patterns
use super::ffi_util::{list, slice, slice_mut, string, write};
use super::guard::{self, Component};
use super::logger::Logger;
use super::types::*;
use crate::model::fmu_state::Snapshot;
use crate::model::logging::{Level, LogCategory};
use crate::model::state_machine::Function;
use crate::model::{guid, Instance, ModelError};
use std::ffi::{c_char, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Tag at the start of every FMU-state box, to reject pointers that are not ours.
const STATE_TAG: u64 = 0x5642_464d_5553_5431;

/// What an `fmi2FMUstate` points to.
struct StateBox {
    tag: u64,
    snapshot: Snapshot,
}

fn arg(function: Function, reason: impl Into<String>) -> ModelError {
    ModelError::Argument {
        function: function.name(),
        reason: reason.into(),
    }
}

/// `fmi2Instantiate`.
pub unsafe fn instantiate(
    name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    resource_location: fmi2String,
    callbacks: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    // SAFETY: callbacks is NULL or points to the importer's struct; it is copied here.
    let callbacks = (!callbacks.is_null() && callbacks.is_aligned()).then(|| unsafe { *callbacks });
    // SAFETY: the strings are NULL or NUL-terminated (FMI contract); they are copied.
    let (name, fmu_guid, resources) =
        unsafe { (string(name), string(fmu_guid), string(resource_location)) };
    let logger = Logger::new(callbacks, name.as_deref().unwrap_or(""));
    let built = catch_unwind(AssertUnwindSafe(|| -> Result<Instance, String> {
        let name = name
            .clone()
            .filter(|n| !n.is_empty())
            .ok_or("instanceName is NULL or empty")?;
        match fmu_type {
            fmi2CoSimulation => {}
            fmi2ModelExchange => return Err(
                "fmuType fmi2ModelExchange is not supported: this FMU provides Co-Simulation only"
                    .into(),
            ),
            other => return Err(format!("fmuType {other} is not a valid fmi2Type")),
        }
        let expected = guid();
        match fmu_guid.as_deref() {
            Some(g) if g == expected => {}
            Some(g) => {
                return Err(format!("GUID mismatch: fmuGUID = {g}, this binary is {expected} (modelDescription.xml from another build?)"))
            }
            None => return Err("fmuGUID is NULL".into()),
        }
        let mut inst = Instance::new(&name, resources.as_deref(), logging_on != 0);
        inst.note(LogCategory::FmiCalls, Level::Ok, || {
            format!(
                "fmi2Instantiate(instanceName={name:?}, fmuType={fmu_type}, fmuGUID={expected}, fmuResourceLocation={resources:?}, loggingOn={logging_on})"
            )
        });
        Ok(inst)
    }));
    match built {
        Ok(Ok(instance)) => {
            let mut comp = Box::new(Component {
                instance,
                logger,
                strings: Vec::new(),
                fmu_states: Vec::new(),
            });
            comp.flush();
            Box::into_raw(comp).cast()
        }
        Ok(Err(reason)) => {
            logger.log(
                LogCategory::StatusError,
                Level::Error,
                &format!("fmi2Instantiate: {reason}"),
            );
            std::ptr::null_mut()
        }
        Err(_) => {
            logger.log(
                LogCategory::StatusFatal,
                Level::Fatal,
                "fmi2Instantiate: internal error (panic)",
            );
            std::ptr::null_mut()
        }
    }
}

/// `fmi2FreeInstance`.
pub unsafe fn free_instance(c: fmi2Component) {
    // SAFETY: forwarded contract.
    let status = unsafe { guard::call(c, Function::FreeInstance, String::new, |_| Ok(())) };
    if status == fmi2Status::fmi2OK {
        // SAFETY: c is non-null (the guard returned OK) and came from Box::into_raw in
        // `instantiate`; the importer does not use it after this call.
        let comp = unsafe { Box::from_raw(c.cast::<Component>()) };
        for address in &comp.fmu_states {
            // SAFETY: the registry holds the boxes this instance created and the importer has
            // not freed (fmi2FreeFMUstate removes them); each is dropped once, here.
            drop(unsafe { Box::from_raw(*address as *mut StateBox) });
        }
    }
}

/// `fmi2SetDebugLogging`.
pub unsafe fn set_debug_logging(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    let f = Function::SetDebugLogging;
    // SAFETY: forwarded contract; categories holds n string pointers.
    unsafe {
        guard::call(
            c,
            f,
            || format!("loggingOn={on}, nCategories={n}"),
            |comp| {
                let names = slice(categories, n, f, "categories")?
                    .iter()
                    .map(|p| string(*p).ok_or_else(|| arg(f, "a category is NULL")))
                    .collect::<Result<Vec<_>, _>>()?;
                comp.instance
                    .log
                    .set(on != 0, &names)
                    .map_err(|bad| arg(f, format!("unknown log category \"{bad}\"")))
            },
        )
    }
}

/// `fmi2SetupExperiment`.
pub unsafe fn setup_experiment(
    c: fmi2Component,
    tol_defined: fmi2Boolean,
    tol: fmi2Real,
    start: fmi2Real,
    stop_defined: fmi2Boolean,
    stop: fmi2Real,
) -> fmi2Status {
    let args = || {
        format!("toleranceDefined={tol_defined}, tolerance={tol}, startTime={start}, stopTimeDefined={stop_defined}, stopTime={stop}")
    };
    // SAFETY: forwarded contract.
    unsafe {
        guard::call(c, Function::SetupExperiment, args, |comp| {
            comp.instance
                .setup_experiment(start, (stop_defined != 0).then_some(stop))
        })
    }
}

/// `fmi2EnterInitializationMode`, `fmi2ExitInitializationMode`, `fmi2Terminate`, `fmi2Reset`.
pub unsafe fn transition(c: fmi2Component, f: Function) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::call(c, f, String::new, |comp| match f {
            Function::EnterInitializationMode => comp.instance.enter_initialization_mode(),
            Function::ExitInitializationMode => comp.instance.exit_initialization_mode(),
            Function::Terminate => comp.instance.terminate(),
            _ => comp.instance.reset(),
        })
    }
}

macro_rules! get_set {
    ($get:ident, $set:ident, $t:ty, $fget:ident, $fset:ident, $mget:ident, $mset:ident, $to:expr, $from:expr) => {
        /// `fmi2Get*` of one type.
        pub unsafe fn $get(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *mut $t,
        ) -> fmi2Status {
            let f = Function::$fget;
            // SAFETY: forwarded contract: vr and value hold n elements.
            unsafe {
                guard::call(
                    c,
                    f,
                    || format!("nvr={n}, vr={}", list(slice(vr, n, f, "vr").unwrap_or(&[]))),
                    |comp| {
                        let vrs = slice(vr, n, f, "vr")?;
                        let out = slice_mut(value, n, f, "value")?;
                        for (r, o) in vrs.iter().zip(out.iter_mut()) {
                            *o = $to(comp.instance.$mget(*r)?);
                        }
                        Ok(())
                    },
                )
            }
        }

        /// `fmi2Set*` of one type.
        pub unsafe fn $set(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *const $t,
        ) -> fmi2Status {
            let f = Function::$fset;
            // SAFETY: forwarded contract: vr and value hold n elements.
            unsafe {
                let args = || {
                    let vals = slice(value, n, f, "value").unwrap_or(&[]);
                    format!(
                        "nvr={n}, vr={}, value={}",
                        list(slice(vr, n, f, "vr").unwrap_or(&[])),
                        list(vals)
                    )
                };
                guard::call(c, f, args, |comp| {
                    let vrs = slice(vr, n, f, "vr")?;
                    let vals = slice(value, n, f, "value")?;
                    for (r, v) in vrs.iter().zip(vals) {
                        comp.instance.$mset(*r, $from(*v))?;
                    }
                    Ok(())
                })
            }
        }
    };
}

get_set!(
    get_real,
    set_real,
    fmi2Real,
    GetReal,
    SetReal,
    get_real,
    set_real,
    |x| x,
    |x| x
);
get_set!(
    get_integer,
    set_integer,
    fmi2Integer,
    GetInteger,
    SetInteger,
    get_integer,
    set_integer,
    |x| x,
    |x| x
);
get_set!(
    get_boolean,
    set_boolean,
    fmi2Boolean,
    GetBoolean,
    SetBoolean,
    get_boolean,
    set_boolean,
    fmi2Boolean::from,
    |x| x != fmi2False
);

/// `fmi2GetString`: the returned pointers stay valid until the next `fmi2GetString` call on
/// this instance (or its release).
pub unsafe fn get_string(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    let f = Function::GetString;
    // SAFETY: forwarded contract: vr and value hold n elements.
    unsafe {
        guard::call(
            c,
            f,
            || format!("nvr={n}, vr={}", list(slice(vr, n, f, "vr").unwrap_or(&[]))),
            |comp| {
                let vrs = slice(vr, n, f, "vr")?;
                let out = slice_mut(value, n, f, "value")?;
                let strings = vrs
                    .iter()
                    .map(|r| comp.instance.get_string(*r).map(super::logger::c_string))
                    .collect::<Result<Vec<CString>, _>>()?;
                comp.strings = strings;
                for (o, s) in out.iter_mut().zip(&comp.strings) {
                    *o = s.as_ptr();
                }
                Ok(())
            },
        )
    }
}

/// `fmi2SetString` (the strings are copied).
pub unsafe fn set_string(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2String,
) -> fmi2Status {
    let f = Function::SetString;
    // SAFETY: forwarded contract: vr and value hold n elements, each string NUL-terminated.
    unsafe {
        guard::call(
            c,
            f,
            || format!("nvr={n}, vr={}", list(slice(vr, n, f, "vr").unwrap_or(&[]))),
            |comp| {
                let vrs = slice(vr, n, f, "vr")?;
                let vals = slice(value, n, f, "value")?;
                for (r, p) in vrs.iter().zip(vals) {
                    let s = string(*p).ok_or_else(|| {
                        arg(f, format!("the string for value reference {r} is NULL"))
                    })?;
                    comp.instance.set_string(*r, &s)?;
                }
                Ok(())
            },
        )
    }
}

unsafe fn state_box<'a>(state: fmi2FMUstate, f: Function) -> Result<&'a mut StateBox, ModelError> {
    if state.is_null() || !state.cast::<StateBox>().is_aligned() {
        return Err(arg(f, "FMUstate is NULL"));
    }
    // SAFETY: non-null FMU states come from this FMU (contract); the tag check below rejects
    // most foreign pointers before the snapshot is touched.
    let b = unsafe { &mut *state.cast::<StateBox>() };
    if b.tag != STATE_TAG {
        return Err(arg(
            f,
            "FMUstate was not created by this FMU (or was freed)",
        ));
    }
    Ok(b)
}

/// Stores a snapshot in `*out`: into the existing box if `*out` is not NULL (`fill` reuses
/// its buffers), else into a new box registered with the instance.
unsafe fn store_state(
    out: *mut fmi2FMUstate,
    registry: &mut Vec<usize>,
    fill: impl FnOnce(Option<&mut Snapshot>) -> Result<Option<Snapshot>, ModelError>,
    f: Function,
) -> Result<(), ModelError> {
    if out.is_null() {
        return Err(arg(f, "the FMUstate out-pointer is NULL"));
    }
    // SAFETY: out is non-null and points to an fmi2FMUstate (contract).
    let current = unsafe { *out };
    if current.is_null() {
        let snapshot = fill(None)?.ok_or_else(|| arg(f, "no snapshot to store"))?;
        let b = Box::into_raw(Box::new(StateBox {
            tag: STATE_TAG,
            snapshot,
        }));
        registry.push(b as usize);
        // SAFETY: as above.
        unsafe { *out = b.cast() };
    } else {
        // SAFETY: current is an FMU state of this FMU (checked by its tag).
        let b = unsafe { state_box(current, f)? };
        if let Some(snapshot) = fill(Some(&mut b.snapshot))? {
            b.snapshot = snapshot;
        }
    }
    Ok(())
}

/// `fmi2GetFMUstate`.
pub unsafe fn get_fmu_state(c: fmi2Component, out: *mut fmi2FMUstate) -> fmi2Status {
    let f = Function::GetFmuState;
    // SAFETY: forwarded contract.
    unsafe {
        guard::call(c, f, String::new, |comp| {
            let instance = &comp.instance;
            store_state(
                out,
                &mut comp.fmu_states,
                |existing| match existing {
                    Some(snap) => {
                        instance.snapshot_into(snap);
                        Ok(None)
                    }
                    None => Ok(Some(instance.snapshot())),
                },
                f,
            )
        })
    }
}

/// `fmi2SetFMUstate`.
pub unsafe fn set_fmu_state(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    let f = Function::SetFmuState;
    // SAFETY: forwarded contract.
    unsafe {
        guard::call(c, f, String::new, |comp| {
            let snap = state_box(state, f)?.snapshot.clone();
            comp.instance.restore(&snap)
        })
    }
}

/// `fmi2FreeFMUstate` (NULL or `*state == NULL`: nothing to do).
pub unsafe fn free_fmu_state(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    let f = Function::FreeFmuState;
    // SAFETY: forwarded contract.
    unsafe {
        guard::call(c, f, String::new, |comp| {
            if state.is_null() || (*state).is_null() {
                return Ok(());
            }
            let b = state_box(*state, f)?;
            let address = b as *mut StateBox as usize;
            let Some(k) = comp.fmu_states.iter().position(|a| *a == address) else {
                return Err(arg(f, "FMUstate belongs to another instance"));
            };
            comp.fmu_states.swap_remove(k);
            b.tag = 0;
            drop(Box::from_raw(b as *mut StateBox));
            *state = std::ptr::null_mut();
            Ok(())
        })
    }
}

/// `fmi2SerializedFMUstateSize`.
pub unsafe fn serialized_size(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    let f = Function::SerializedFmuStateSize;
    // SAFETY: forwarded contract.
    unsafe {
        guard::call(c, f, String::new, |_| {
            let n = state_box(state, f)?.snapshot.serialize(&guid()).len();
            write(size, n, f, "size")
        })
    }
}

/// `fmi2SerializeFMUstate`: `size` must be at least `fmi2SerializedFMUstateSize`.
pub unsafe fn serialize(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    let f = Function::SerializeFmuState;
    // SAFETY: forwarded contract: bytes holds size bytes.
    unsafe {
        guard::call(
            c,
            f,
            || format!("size={size}"),
            |_| {
                let data = state_box(state, f)?.snapshot.serialize(&guid());
                if size < data.len() {
                    return Err(arg(
                        f,
                        format!(
                            "size = {size} is smaller than the serialized state ({} bytes)",
                            data.len()
                        ),
                    ));
                }
                let out = slice_mut(bytes.cast::<u8>(), data.len(), f, "serializedState")?;
                out.copy_from_slice(&data);
                Ok(())
            },
        )
    }
}

/// `fmi2DeSerializeFMUstate`.
pub unsafe fn deserialize(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    out: *mut fmi2FMUstate,
) -> fmi2Status {
    let f = Function::DeSerializeFmuState;
    // SAFETY: forwarded contract: bytes holds size bytes.
    unsafe {
        guard::call(
            c,
            f,
            || format!("size={size}"),
            |comp| {
                let data = slice(bytes.cast::<u8>(), size, f, "serializedState")?;
                let snap = Snapshot::deserialize(data, &guid())?;
                store_state(out, &mut comp.fmu_states, |_| Ok(Some(snap)), f)
            },
        )
    }
}

/// `fmi2GetDirectionalDerivative`: not provided.
pub unsafe fn directional_derivative(c: fmi2Component) -> fmi2Status {
    let f = Function::GetDirectionalDerivative;
    let e = ModelError::Unsupported {
        function: f.name(),
        reason: "providesDirectionalDerivative = false",
    };
    // SAFETY: forwarded contract.
    unsafe { guard::call(c, f, String::new, |_| Err(e)) }
}

/// `fmi2SetRealInputDerivatives`.
pub unsafe fn set_input_derivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    let f = Function::SetRealInputDerivatives;
    // SAFETY: forwarded contract: vr, order and value hold n elements.
    unsafe {
        let args = || {
            format!(
                "nvr={n}, vr={}, order={}, value={}",
                list(slice(vr, n, f, "vr").unwrap_or(&[])),
                list(slice(order, n, f, "order").unwrap_or(&[])),
                list(slice(value, n, f, "value").unwrap_or(&[]))
            )
        };
        guard::call(c, f, args, |comp| {
            let (vrs, orders, vals) = (
                slice(vr, n, f, "vr")?,
                slice(order, n, f, "order")?,
                slice(value, n, f, "value")?,
            );
            for ((r, o), v) in vrs.iter().zip(orders).zip(vals) {
                comp.instance.set_input_derivative(*r, *o, *v)?;
            }
            Ok(())
        })
    }
}

/// `fmi2GetRealOutputDerivatives`.
pub unsafe fn get_output_derivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    let f = Function::GetRealOutputDerivatives;
    // SAFETY: forwarded contract: vr, order and value hold n elements.
    unsafe {
        let args = || {
            format!(
                "nvr={n}, vr={}, order={}",
                list(slice(vr, n, f, "vr").unwrap_or(&[])),
                list(slice(order, n, f, "order").unwrap_or(&[]))
            )
        };
        guard::call(c, f, args, |comp| {
            let (vrs, orders, out) = (
                slice(vr, n, f, "vr")?,
                slice(order, n, f, "order")?,
                slice_mut(value, n, f, "value")?,
            );
            for ((r, o), v) in vrs.iter().zip(orders).zip(out.iter_mut()) {
                *v = comp.instance.output_derivative(*r, *o)?;
            }
            Ok(())
        })
    }
}

/// `fmi2DoStep` (synchronous: never returns `fmi2Pending`).
pub unsafe fn do_step(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    no_prior: fmi2Boolean,
) -> fmi2Status {
    let args = || {
        format!("currentCommunicationPoint={t}, communicationStepSize={h}, noSetFMUStatePriorToCurrentPoint={no_prior}")
    };
    // SAFETY: forwarded contract.
    unsafe {
        guard::call(c, Function::DoStep, args, |comp| {
            comp.instance.do_step(t, h)
        })
    }
}

/// `fmi2CancelStep`: there is never a step to cancel.
pub unsafe fn cancel_step(c: fmi2Component) -> fmi2Status {
    let f = Function::CancelStep;
    let e = ModelError::Unsupported {
        function: f.name(),
        reason: "canRunAsynchronuously = false: fmi2DoStep never returns fmi2Pending",
    };
    // SAFETY: forwarded contract.
    unsafe { guard::call(c, f, String::new, |_| Err(e)) }
}

fn no_status(f: Function, kind: fmi2StatusKind) -> ModelError {
    let what = match kind {
        fmi2DoStepStatus | fmi2PendingStatus => {
            "there is no asynchronous step (canRunAsynchronuously = false)"
        }
        fmi2LastSuccessfulTime => "fmi2LastSuccessfulTime is a Real status (use fmi2GetRealStatus)",
        fmi2Terminated => "fmi2Terminated is a Boolean status (use fmi2GetBooleanStatus)",
        _ => "unknown fmi2StatusKind",
    };
    arg(f, format!("status kind {kind}: {what}"))
}

/// The `fmi2Get*Status` family.
pub unsafe fn get_status<T>(
    c: fmi2Component,
    f: Function,
    kind: fmi2StatusKind,
    value: *mut T,
    read: impl FnOnce(&Instance, fmi2StatusKind) -> Option<T>,
) -> fmi2Status {
    // SAFETY: forwarded contract: value is valid for one write.
    unsafe {
        guard::call(
            c,
            f,
            || format!("kind={kind}"),
            |comp| {
                let v = read(&comp.instance, kind).ok_or_else(|| no_status(f, kind))?;
                write(value, v, f, "value")
            },
        )
    }
}

/// A readable C string for `fmi2GetTypesPlatform` and `fmi2GetVersion`.
pub fn static_str(s: &'static std::ffi::CStr) -> *const c_char {
    s.as_ptr()
}
