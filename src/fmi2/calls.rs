//! The bodies of the exported functions: pointer conversion (through [`super::ffi_util`])
//! and delegation to [`crate::model::Instance`]. Each export runs its body inside
//! [`super::guard::call`], which has already checked the instance pointer and the state
//! machine; the `*_args` functions render a call's arguments for the `logFmiCalls` category.
//!
//! # Safety (common to every function here)
//! Each function has the contract of the FMI 2.0 function it implements: every array
//! pointer is NULL or points to as many elements as its count says; every string is NULL or
//! NUL-terminated; FMU-state pointers are NULL or come from this FMU's
//! `fmi2GetFMUstate`/`fmi2DeSerializeFMUstate`.
#![allow(clippy::missing_safety_doc, non_upper_case_globals)] // FMI constant names in patterns
use super::ffi_util::{list, slice, slice_mut, string, write};
use super::guard::{into_component, Component, StateBox, STATE_TAG};
use super::logger::{c_string, Logger};
use super::types::*;
use crate::model::build::{Build, BUILD_FILE};
use crate::model::fmu_state::Snapshot;
use crate::model::guid::guid_of;
use crate::model::layout::shared;
use crate::model::logging::{Level, LogCategory};
use crate::model::uri::file_uri_to_path;
use crate::model::{Instance, ModelError};
use std::ffi::CString;
use std::panic::{catch_unwind, AssertUnwindSafe};

fn arg(reason: impl Into<String>) -> ModelError {
    ModelError::Argument {
        reason: reason.into(),
    }
}

/// `fmi2Instantiate`: no instance exists yet, so no guard; errors and panics are logged
/// through the callbacks given and answered with NULL.
pub unsafe fn instantiate(
    name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    resource_location: fmi2String,
    callbacks: *const fmi2CallbackFunctions,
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
        // The build: resources/build.toml, or the default FMU.
        let parsed = resources
            .as_deref()
            .filter(|r| !r.is_empty())
            .map(file_uri_to_path);
        let dir = parsed.as_ref().and_then(|p| p.as_ref().ok());
        let layout = Build::from_resources(dir.map(|d| d.as_path()))
            .and_then(|b| shared(b).map_err(|e| e.to_string()))?;
        let expected = guid_of(&layout);
        match fmu_guid.as_deref() {
            Some(g) if g == expected => {}
            Some(g) => {
                // Where the build came from: a slot build's GUID is refused when its
                // build.toml was not read, and the message must say so.
                let source = match &parsed {
                    None => "no fmuResourceLocation, so the default FMU's build".to_string(),
                    Some(Err(e)) => {
                        format!("fmuResourceLocation: {e}, so the default FMU's build")
                    }
                    Some(Ok(d)) => match d.join(BUILD_FILE) {
                        f if f.is_file() => format!("the build of {}", f.display()),
                        f => format!("{} not found, so the default FMU's build", f.display()),
                    },
                };
                return Err(format!("GUID mismatch: fmuGUID = {g}, this binary is {expected} ({source}; modelDescription.xml from another build?)"));
            }
            None => return Err("fmuGUID is NULL".into()),
        }
        let mut inst = Instance::with_layout(&name, resources.as_deref(), logging_on != 0, layout);
        inst.note(LogCategory::FmiCalls, Level::Ok, || {
            format!(
                "fmi2Instantiate(instanceName={name:?}, fmuType={fmu_type}, fmuGUID={expected}, fmuResourceLocation={resources:?}, loggingOn={logging_on})"
            )
        });
        Ok(inst)
    }));
    match built {
        Ok(Ok(instance)) => into_component(Component {
            instance,
            logger,
            strings: Vec::new(),
            fmu_states: Vec::new(),
        }),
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

/// `fmi2SetDebugLogging`.
pub unsafe fn set_debug_logging(
    comp: &mut Component,
    on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> Result<(), ModelError> {
    // SAFETY: categories holds n string pointers, each NULL or NUL-terminated.
    let names = unsafe { slice(categories, n, "categories")? }
        .iter()
        .map(|p| unsafe { string(*p) }.ok_or_else(|| arg("a category is NULL")))
        .collect::<Result<Vec<_>, _>>()?;
    comp.instance
        .log
        .set(on != 0, &names)
        .map_err(|bad| arg(format!("unknown log category \"{bad}\"")))
}

/// The `logFmiCalls` rendering of `fmi2SetupExperiment`'s arguments.
pub fn setup_args(
    tol_defined: fmi2Boolean,
    tol: f64,
    start: f64,
    defined: fmi2Boolean,
    stop: f64,
) -> String {
    format!("toleranceDefined={tol_defined}, tolerance={tol}, startTime={start}, stopTimeDefined={defined}, stopTime={stop}")
}

/// `fmi2SetupExperiment` (the tolerance is not used: the solver's accuracy is set by
/// `solver.dt`).
pub fn setup_experiment(
    comp: &mut Component,
    start: fmi2Real,
    stop_defined: fmi2Boolean,
    stop: fmi2Real,
) -> Result<(), ModelError> {
    comp.instance
        .setup_experiment(start, (stop_defined != 0).then_some(stop))
}

/// The `logFmiCalls` rendering of an array of value references (and of values).
///
/// # Safety
/// `vr` and `value` hold `n` elements (or are NULL: then they are rendered empty).
pub unsafe fn values_args<T: std::fmt::Debug>(
    vr: *const fmi2ValueReference,
    n: usize,
    value: Option<*const T>,
) -> String {
    // SAFETY: forwarded contract.
    let vrs = list(unsafe { slice(vr, n, "vr") }.unwrap_or(&[]));
    match value {
        Some(value) => {
            // SAFETY: forwarded contract.
            let vals = list(unsafe { slice(value, n, "value") }.unwrap_or(&[]));
            format!("nvr={n}, vr={vrs}, value={vals}")
        }
        None => format!("nvr={n}, vr={vrs}"),
    }
}

/// `fmi2GetReal`, `fmi2GetInteger`, `fmi2GetBoolean`: `read` gets one value from the
/// instance, `to_c` converts it.
pub unsafe fn get_values<T, C>(
    comp: &mut Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut C,
    read: impl Fn(&mut Instance, u32) -> Result<T, ModelError>,
    to_c: impl Fn(T) -> C,
) -> Result<(), ModelError> {
    // SAFETY: vr and value hold n elements.
    let (vrs, out) = unsafe { (slice(vr, n, "vr")?, slice_mut(value, n, "value")?) };
    for (r, o) in vrs.iter().zip(out.iter_mut()) {
        *o = to_c(read(&mut comp.instance, *r)?);
    }
    Ok(())
}

/// `fmi2SetReal`, `fmi2SetInteger`, `fmi2SetBoolean`: `from_c` converts each value, `store`
/// sets it in the instance.
pub unsafe fn set_values<T, C: Copy>(
    comp: &mut Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const C,
    from_c: impl Fn(C) -> T,
    store: impl Fn(&mut Instance, u32, T) -> Result<(), ModelError>,
) -> Result<(), ModelError> {
    // SAFETY: vr and value hold n elements.
    let (vrs, vals) = unsafe { (slice(vr, n, "vr")?, slice(value, n, "value")?) };
    for (r, v) in vrs.iter().zip(vals) {
        store(&mut comp.instance, *r, from_c(*v))?;
    }
    Ok(())
}

/// `fmi2GetString`: the returned pointers stay valid until the next `fmi2GetString` call on
/// this instance (or its release).
pub unsafe fn get_string(
    comp: &mut Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2String,
) -> Result<(), ModelError> {
    // SAFETY: vr and value hold n elements.
    let (vrs, out) = unsafe { (slice(vr, n, "vr")?, slice_mut(value, n, "value")?) };
    let strings = vrs
        .iter()
        .map(|r| comp.instance.get_string(*r).map(c_string))
        .collect::<Result<Vec<CString>, _>>()?;
    comp.strings = strings;
    for (o, s) in out.iter_mut().zip(&comp.strings) {
        *o = s.as_ptr();
    }
    Ok(())
}

/// `fmi2SetString` (the strings are copied).
pub unsafe fn set_string(
    comp: &mut Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2String,
) -> Result<(), ModelError> {
    // SAFETY: vr and value hold n elements, each string NULL or NUL-terminated.
    let (vrs, vals) = unsafe { (slice(vr, n, "vr")?, slice(value, n, "value")?) };
    for (r, p) in vrs.iter().zip(vals) {
        // SAFETY: as above.
        let s = unsafe { string(*p) }
            .ok_or_else(|| arg(format!("the string for value reference {r} is NULL")))?;
        comp.instance.set_string(*r, &s)?;
    }
    Ok(())
}

unsafe fn state_box<'a>(state: fmi2FMUstate) -> Result<&'a mut StateBox, ModelError> {
    if state.is_null() || !state.cast::<StateBox>().is_aligned() {
        return Err(arg("FMUstate is NULL"));
    }
    // SAFETY: non-null FMU states come from this FMU (contract); the tag check below rejects
    // most foreign pointers before the snapshot is touched.
    let b = unsafe { &mut *state.cast::<StateBox>() };
    if b.tag != STATE_TAG {
        return Err(arg("FMUstate was not created by this FMU (or was freed)"));
    }
    Ok(b)
}

/// Stores a snapshot in `*out`: into the existing box if `*out` is not NULL (`fill` reuses
/// its buffers), else into a new box registered with the instance.
unsafe fn store_state(
    out: *mut fmi2FMUstate,
    registry: &mut Vec<usize>,
    fill: impl FnOnce(Option<&mut Snapshot>) -> Result<Option<Snapshot>, ModelError>,
) -> Result<(), ModelError> {
    if out.is_null() {
        return Err(arg("the FMUstate out-pointer is NULL"));
    }
    // SAFETY: out is non-null and points to an fmi2FMUstate (contract).
    let current = unsafe { *out };
    if current.is_null() {
        let snapshot = fill(None)?.ok_or_else(|| arg("no snapshot to store"))?;
        let b = Box::into_raw(Box::new(StateBox {
            tag: STATE_TAG,
            snapshot,
        }));
        registry.push(b as usize);
        // SAFETY: as above.
        unsafe { *out = b.cast() };
    } else {
        // SAFETY: current is an FMU state of this FMU (checked by its tag).
        let b = unsafe { state_box(current)? };
        if let Some(snapshot) = fill(Some(&mut b.snapshot))? {
            b.snapshot = snapshot;
        }
    }
    Ok(())
}

/// `fmi2GetFMUstate`: a new FMU state, or the given one overwritten (its buffers reused).
pub unsafe fn get_fmu_state(
    comp: &mut Component,
    out: *mut fmi2FMUstate,
) -> Result<(), ModelError> {
    let instance = &comp.instance;
    // SAFETY: forwarded contract.
    unsafe {
        store_state(out, &mut comp.fmu_states, |existing| match existing {
            Some(snap) => {
                instance.snapshot_into(snap);
                Ok(None)
            }
            None => Ok(Some(instance.snapshot())),
        })
    }
}

/// `fmi2SetFMUstate`.
pub unsafe fn set_fmu_state(comp: &mut Component, state: fmi2FMUstate) -> Result<(), ModelError> {
    // SAFETY: forwarded contract.
    let snap = unsafe { state_box(state)? }.snapshot.clone();
    comp.instance.restore(&snap)
}

/// `fmi2FreeFMUstate` (NULL or `*state == NULL`: nothing to do).
pub unsafe fn free_fmu_state(
    comp: &mut Component,
    state: *mut fmi2FMUstate,
) -> Result<(), ModelError> {
    // SAFETY: forwarded contract: state is NULL or points to an FMU state of this FMU.
    unsafe {
        if state.is_null() || (*state).is_null() {
            return Ok(());
        }
        let b = state_box(*state)?;
        let address = b as *mut StateBox as usize;
        let Some(k) = comp.fmu_states.iter().position(|a| *a == address) else {
            return Err(arg("FMUstate belongs to another instance"));
        };
        comp.fmu_states.swap_remove(k);
        b.tag = 0;
        drop(Box::from_raw(b as *mut StateBox));
        *state = std::ptr::null_mut();
    }
    Ok(())
}

/// `fmi2SerializedFMUstateSize`.
pub unsafe fn serialized_size(
    comp: &Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> Result<(), ModelError> {
    let guid = guid_of(comp.instance.layout());
    // SAFETY: forwarded contract.
    unsafe {
        let n = state_box(state)?.snapshot.serialize(&guid).len();
        write(size, n, "size")
    }
}

/// `fmi2SerializeFMUstate`: `size` must be at least `fmi2SerializedFMUstateSize`.
pub unsafe fn serialize(
    comp: &Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> Result<(), ModelError> {
    let guid = guid_of(comp.instance.layout());
    // SAFETY: forwarded contract: bytes holds size bytes.
    unsafe {
        let data = state_box(state)?.snapshot.serialize(&guid);
        if size < data.len() {
            return Err(arg(format!(
                "size = {size} is smaller than the serialized state ({} bytes)",
                data.len()
            )));
        }
        let out = slice_mut(bytes.cast::<u8>(), data.len(), "serializedState")?;
        out.copy_from_slice(&data);
    }
    Ok(())
}

/// `fmi2DeSerializeFMUstate`.
pub unsafe fn deserialize(
    comp: &mut Component,
    bytes: *const fmi2Byte,
    size: usize,
    out: *mut fmi2FMUstate,
) -> Result<(), ModelError> {
    // SAFETY: forwarded contract: bytes holds size bytes.
    unsafe {
        let data = slice(bytes.cast::<u8>(), size, "serializedState")?;
        let layout = comp.instance.layout();
        let snap = Snapshot::deserialize_in(data, &guid_of(layout), layout)?;
        store_state(out, &mut comp.fmu_states, |_| Ok(Some(snap)))
    }
}

/// `fmi2GetDirectionalDerivative`: not provided.
pub fn directional_derivative() -> Result<(), ModelError> {
    Err(ModelError::Unsupported {
        reason: "providesDirectionalDerivative = false",
    })
}

/// The `logFmiCalls` rendering of the derivative functions' arguments.
///
/// # Safety
/// `vr`, `order` and `value` hold `n` elements (or are NULL: then they are rendered empty).
pub unsafe fn derivatives_args(
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    value: Option<*const fmi2Real>,
) -> String {
    // SAFETY: forwarded contract.
    unsafe {
        let orders = list(slice(order, n, "order").unwrap_or(&[]));
        let vrs = list(slice(vr, n, "vr").unwrap_or(&[]));
        match value {
            Some(v) => {
                let vals = list(slice(v, n, "value").unwrap_or(&[]));
                format!("nvr={n}, vr={vrs}, order={orders}, value={vals}")
            }
            None => format!("nvr={n}, vr={vrs}, order={orders}"),
        }
    }
}

/// `fmi2SetRealInputDerivatives`.
pub unsafe fn set_input_derivatives(
    comp: &mut Component,
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> Result<(), ModelError> {
    // SAFETY: vr, order and value hold n elements.
    let (vrs, orders, vals) = unsafe {
        (
            slice(vr, n, "vr")?,
            slice(order, n, "order")?,
            slice(value, n, "value")?,
        )
    };
    for ((r, o), v) in vrs.iter().zip(orders).zip(vals) {
        comp.instance.set_input_derivative(*r, *o, *v)?;
    }
    Ok(())
}

/// `fmi2GetRealOutputDerivatives`.
pub unsafe fn get_output_derivatives(
    comp: &mut Component,
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> Result<(), ModelError> {
    // SAFETY: vr, order and value hold n elements.
    let (vrs, orders, out) = unsafe {
        (
            slice(vr, n, "vr")?,
            slice(order, n, "order")?,
            slice_mut(value, n, "value")?,
        )
    };
    for ((r, o), v) in vrs.iter().zip(orders).zip(out.iter_mut()) {
        *v = comp.instance.output_derivative(*r, *o)?;
    }
    Ok(())
}

/// The `logFmiCalls` rendering of `fmi2DoStep`'s arguments.
pub fn step_args(t: fmi2Real, h: fmi2Real, no_prior: fmi2Boolean) -> String {
    format!("currentCommunicationPoint={t}, communicationStepSize={h}, noSetFMUStatePriorToCurrentPoint={no_prior}")
}

/// `fmi2CancelStep`: never allowed by the state machine (no step is ever in progress); this
/// body answers should a mask ever allow it.
pub fn cancel_step() -> Result<(), ModelError> {
    Err(ModelError::Unsupported {
        reason: "canRunAsynchronuously = false: fmi2DoStep never returns fmi2Pending",
    })
}

/// The `fmi2Get*Status` family: `read` answers the status kinds of one type (`None`: not a
/// kind of this type, or a kind about asynchronous steps).
pub unsafe fn get_status<T>(
    comp: &mut Component,
    kind: fmi2StatusKind,
    value: *mut T,
    read: impl FnOnce(&Instance, fmi2StatusKind) -> Option<T>,
) -> Result<(), ModelError> {
    let v = read(&comp.instance, kind).ok_or_else(|| no_status(kind))?;
    // SAFETY: value is valid for one write (contract).
    unsafe { write(value, v, "value") }
}

fn no_status(kind: fmi2StatusKind) -> ModelError {
    let what = match kind {
        fmi2DoStepStatus | fmi2PendingStatus => {
            "there is no asynchronous step (canRunAsynchronuously = false)"
        }
        fmi2LastSuccessfulTime => "fmi2LastSuccessfulTime is a Real status (use fmi2GetRealStatus)",
        fmi2Terminated => "fmi2Terminated is a Boolean status (use fmi2GetBooleanStatus)",
        _ => "unknown fmi2StatusKind",
    };
    arg(format!("status kind {kind}: {what}"))
}
