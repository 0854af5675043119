//! Test harness shared by the `tests/fmi_*.rs` files: an instance wrapper calling the
//! exported C functions directly, and a logger callback that records every message.
//!
//! The logger: stable Rust cannot define a C-variadic function, so the recorder is a
//! non-variadic `extern "C" fn(env, name, status, category, fmt, arg)` and is passed through
//! the variadic `fmi2CallbackLogger` type. The FMU always calls the logger with the format
//! `"%s"` and exactly one `char*` after it, and on x86_64 (SysV and Windows) and aarch64 Linux
//! a variadic call passes that pointer exactly where the non-variadic callee reads its sixth
//! argument. (Apple arm64 passes variadic arguments on the stack; these tests are not built
//! there.)
#![allow(dead_code)]
#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
use std::ffi::{c_char, c_void, CStr, CString};
use std::sync::Mutex;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;
use vehicle_bridge::model::variables::{by_name, Vr};

pub mod sequence_ops;
pub mod slot_input;
pub mod standard;

/// Newmark substeps one fuzzed step asks for at most. A fuzz input may set (or restore) any
/// `solver.dt` the FMU allows (down to 1e-8 s): a 1 ms step would then be 1e5 substeps, work
/// the FMU does correctly but that a fuzzer's per-input time limit would call a hang. The
/// targets therefore step `min(1 ms, FUZZ_SUBSTEPS · dt)`, so the work of one input is bounded
/// by what the target asks, and a real hang (no progress) is still caught.
pub const FUZZ_SUBSTEPS: f64 = 64.0;

/// The communication step a fuzz target takes for Newmark step `dt`: at most 1 ms and at most
/// [`FUZZ_SUBSTEPS`] substeps (a NaN dt, which the FMU refuses anyway, gives 1 ms).
pub fn fuzz_step(dt: f64) -> f64 {
    let h = FUZZ_SUBSTEPS * dt;
    if h < 1e-3 {
        h
    } else {
        1e-3
    }
}

/// Random-road samples above which a fuzz target does not build the simulation: 1000
/// harmonics per sample, 5e4 samples take about 0.5 s under AddressSanitizer.
pub const MAX_ROAD_SAMPLES: f64 = 5e4;

/// The samples of the random road the FMU synthesizes (`road` in src/model/params.rs): from
/// 10 m behind the last axle of the vehicle furthest back to 200 m past the deck or the
/// furthest vehicle, every dx = 1 / (8 nMax); 0 for a smooth road (Gd <= 0), infinite for a
/// NaN. `vehicles`: (x0 of the first axle, length from the first axle to the last).
pub fn road_samples(gd: f64, n_max: f64, deck: f64, vehicles: &[(f64, f64)]) -> f64 {
    if gd.is_nan() || gd <= 0.0 {
        return 0.0;
    }
    let x_start = vehicles
        .iter()
        .map(|&(x0, length)| x0.min(0.0) - length)
        .fold(0.0, f64::min)
        - 10.0;
    let x_end = vehicles.iter().map(|v| v.0).fold(deck, f64::max) + 200.0;
    let samples = (x_end - x_start) * 8.0 * n_max.abs();
    if samples.is_nan() {
        f64::INFINITY
    } else {
        samples
    }
}

/// Header length of a serialized FMU state (magic 8, version 4, GUID 38, length 8,
/// checksum 8).
pub const STATE_HEADER: usize = 66;

/// `bytes` with the serialized state header's payload length and FNV-1a checksum recomputed
/// for its payload, so that a fuzzed state reaches the payload decoder; `None` when shorter
/// than the header.
pub fn with_valid_header(bytes: &[u8]) -> Option<Vec<u8>> {
    if bytes.len() < STATE_HEADER {
        return None;
    }
    let mut repaired = bytes.to_vec();
    let payload_len = (bytes.len() - STATE_HEADER) as u64;
    let checksum = vehicle_bridge::model::fmu_state::fnv1a_64(&bytes[STATE_HEADER..]);
    repaired[50..58].copy_from_slice(&payload_len.to_le_bytes());
    repaired[58..66].copy_from_slice(&checksum.to_le_bytes());
    Some(repaired)
}

/// One logged message.
#[derive(Debug, Clone)]
pub struct Record {
    pub instance: String,
    pub status: fmi2Status,
    pub category: String,
    pub message: String,
}

/// The recorder behind `componentEnvironment`.
#[derive(Default)]
pub struct Log(pub Mutex<Vec<Record>>);

unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        "<NULL>".into()
    } else {
        // SAFETY: the FMU passes NUL-terminated strings.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

extern "C" fn record(
    env: *mut c_void,
    name: *const c_char,
    status: fmi2Status,
    category: *const c_char,
    fmt: *const c_char,
    arg: *const c_char,
) {
    // SAFETY: env is the &Log given in `callbacks`, alive as long as the instance; the strings
    // are NUL-terminated for the duration of the call.
    unsafe {
        let log = &*(env as *const Log);
        assert_eq!(text(fmt), "%s", "the FMU must log with the format \"%s\"");
        let r = Record {
            instance: text(name),
            status,
            category: text(category),
            message: text(arg),
        };
        log.0.lock().unwrap().push(r);
    }
}

type Recorder = extern "C" fn(
    *mut c_void,
    *const c_char,
    fmi2Status,
    *const c_char,
    *const c_char,
    *const c_char,
);

/// Callbacks logging into `log`.
pub fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    // SAFETY: see the module docs: same ABI for the one pointer argument after the format.
    let logger = unsafe {
        std::mem::transmute::<
            Recorder,
            unsafe extern "C" fn(
                fmi2ComponentEnvironment,
                fmi2String,
                fmi2Status,
                fmi2String,
                fmi2String,
                ...
            ),
        >(record)
    };
    fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut c_void,
    }
}

pub fn guid() -> CString {
    CString::new(vehicle_bridge::model::guid()).unwrap()
}

pub fn vr(name: &str) -> u32 {
    by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr as u32
}

/// One instance with its own recorder.
pub struct Fmu {
    pub c: fmi2Component,
    pub log: Box<Log>,
}

impl Fmu {
    pub fn try_new(
        name: &str,
        guid: &CStr,
        resources: Option<&str>,
        logging_on: bool,
    ) -> Result<Fmu, Vec<Record>> {
        let log = Box::new(Log::default());
        let cb = callbacks(&log);
        let name = CString::new(name).unwrap();
        let res = resources.map(|r| CString::new(r).unwrap());
        let res_ptr = res.as_ref().map_or(std::ptr::null(), |r| r.as_ptr());
        // SAFETY: valid strings and callbacks; the log outlives the instance (dropped after free).
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                res_ptr,
                &cb,
                fmi2False,
                fmi2Boolean::from(logging_on),
            )
        };
        if c.is_null() {
            Err(log.0.lock().unwrap().clone())
        } else {
            Ok(Fmu { c, log })
        }
    }

    pub fn new(name: &str) -> Fmu {
        Self::try_new(name, &guid(), None, false)
            .unwrap_or_else(|log| panic!("instantiate failed: {log:?}"))
    }

    /// Instantiated, set up from t = 0, in initialization mode.
    pub fn in_init(name: &str) -> Fmu {
        let f = Fmu::new(name);
        f.ok(unsafe { fmi2SetupExperiment(f.c, fmi2False, 0.0, 0.0, fmi2False, 0.0) });
        f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
        f
    }

    /// Instantiated, set up from t = 0 and initialized.
    pub fn ready(name: &str) -> Fmu {
        let f = Fmu::in_init(name);
        f.ok(unsafe { fmi2ExitInitializationMode(f.c) });
        f
    }

    /// fmi2ExitInitializationMode.
    pub fn exit_init(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2ExitInitializationMode(self.c) }
    }

    /// fmi2SetString of one variable.
    pub fn set_string(&self, name: &str, text: &str) -> fmi2Status {
        let text = CString::new(text).expect("no NUL in the text");
        // SAFETY: one-element arrays; the string lives across the call.
        unsafe { fmi2SetString(self.c, &vr(name), 1, &text.as_ptr()) }
    }

    pub fn ok(&self, s: fmi2Status) {
        assert_eq!(s, fmi2Status::fmi2OK, "log: {:#?}", self.records());
    }

    pub fn records(&self) -> Vec<Record> {
        self.log.0.lock().unwrap().clone()
    }

    pub fn errors(&self) -> Vec<String> {
        self.records()
            .into_iter()
            .filter(|r| r.status == fmi2Status::fmi2Error)
            .map(|r| r.message)
            .collect()
    }

    pub fn last_error(&self) -> String {
        self.errors().pop().unwrap_or_default()
    }

    pub fn set_real(&self, name: &str, x: f64) -> fmi2Status {
        // SAFETY: one-element arrays.
        unsafe { fmi2SetReal(self.c, &vr(name), 1, &x) }
    }

    pub fn set_integer(&self, name: &str, x: i32) -> fmi2Status {
        // SAFETY: one-element arrays.
        unsafe { fmi2SetInteger(self.c, &vr(name), 1, &x) }
    }

    pub fn get_real(&self, name: &str) -> Result<f64, fmi2Status> {
        let mut x = f64::NAN;
        // SAFETY: one-element arrays.
        match unsafe { fmi2GetReal(self.c, &vr(name), 1, &mut x) } {
            fmi2Status::fmi2OK => Ok(x),
            s => Err(s),
        }
    }

    pub fn real(&self, name: &str) -> f64 {
        self.get_real(name)
            .unwrap_or_else(|s| panic!("GetReal({name}) = {s:?}: {:#?}", self.records()))
    }

    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2DoStep(self.c, t, h, fmi2True) }
    }

    /// The bytes of FMU state `state` of this instance (fmi2SerializedFMUstateSize, then
    /// fmi2SerializeFMUstate into a buffer of that size; both must succeed).
    pub fn serialize(&self, state: fmi2FMUstate) -> Vec<u8> {
        let mut n = 0usize;
        // SAFETY: state came from this instance; the buffer has the size the FMU asked for.
        unsafe {
            self.ok(fmi2SerializedFMUstateSize(self.c, state, &mut n));
            let mut bytes = vec![0u8; n];
            self.ok(fmi2SerializeFMUstate(
                self.c,
                state,
                bytes.as_mut_ptr().cast(),
                n,
            ));
            bytes
        }
    }

    /// The bytes of this instance's current state: a state got, serialized and freed.
    pub fn serialize_current(&self) -> Vec<u8> {
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: live instance; the state is freed once.
        self.ok(unsafe { fmi2GetFMUstate(self.c, &mut state) });
        let bytes = self.serialize(state);
        self.ok(unsafe { fmi2FreeFMUstate(self.c, &mut state) });
        bytes
    }

    /// All Real outputs, bit patterns, in table order.
    pub fn output_bits(&self) -> Vec<u64> {
        let vrs: Vec<u32> = vehicle_bridge::model::variables::VARIABLES
            .iter()
            .filter(|v| v.spec.causality == vehicle_bridge::model::variables::Causality::Output)
            .map(|v| v.vr as u32)
            .collect();
        let mut out = vec![0.0; vrs.len()];
        // SAFETY: arrays of equal length.
        self.ok(unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) });
        out.iter().map(|x| x.to_bits()).collect()
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: c came from fmi2Instantiate and is freed once.
        unsafe { fmi2FreeInstance(self.c) };
    }
}

/// A value reference that is not in the table.
pub const BAD_VR: u32 = 9999;
const _: () = assert!((Vr::Pier4M as u32) < BAD_VR);
