//! Fuzz target: slot builds (resources/build.toml) with their per-slot parameters and vehicle
//! files, a call sequence on them, and their FMU states restored into other instances.
//!
//! Input format (tests/fmi_support/slot_input.rs, where tests/fuzz_seeds.rs takes it to write
//! the committed seeds): a header choosing the build (1-4 vehicle slots, 1-6 sensors, 1-40
//! axles, 1-12 piers; or a `build.toml` of the input's own bytes), the build another instance
//! is made of, and the vehicle file (one of `TEMPLATES`, a kind with parameters, moving forces
//! with `[[axle]]`s, trains by preset and by `[[car]]`s, or none, with bytes of the input
//! inserted at a chosen place: TOML of any shape, or no TOML); then 10-byte records setting
//! any parameter or input of a slot or of the bridge (`vehicle[k].kind` from `KINDS`, which
//! includes `none` and refused names; `vehicle[k].file` from `FILES`: the vehicle file by name,
//! absolute path and URI, `build.toml`, missing files, a directory, a device); then one byte
//! per call of `OPS` (steps, a0, reads, FMU states, terminate, reset, initialization again).
//! The files are written to a temporary folder of the process (`vb_fuzz_slot_build_<pid>`),
//! removed after each input: `a/` holds the build and the vehicle file, `c/` the other build,
//! `d/` the build without the vehicle file.
//!
//! Properties checked (a violation panics, which libFuzzer reports as a crash):
//! - no call returns fmi2Fatal (no internal panic); every fmi2Error comes with a logged
//!   message; a `build.toml` the FMU cannot read makes fmi2Instantiate return NULL with a
//!   message naming `build.toml`; a refused value names its variable, a refused
//!   initialization a variable of the build (the vehicle file by its `vehicle[k].file`) or
//!   `build.toml`;
//! - every call is allowed or refused as the standard's state machine says
//!   (tests/fmi_support/standard.rs), the refused ones with "is not allowed in state", and the
//!   allowed ones end in the state the standard says (steps and reads may fail, into Error);
//! - a step that returns fmi2OK leaves only finite outputs;
//! - the final FMU state, serialized, restores into another instance of the same build: the
//!   deserialization and fmi2SetFMUstate return fmi2OK, the instance is then in the same FMI
//!   state, reads the same outputs bit for bit, and a further step gives the same outputs bit
//!   for bit in both; restored into an instance of the same build whose resources lack the
//!   vehicle file, it is accepted or refused with a message naming a variable;
//! - the same bytes are refused by an instance of the default FMU or of another slot build
//!   with fmi2Error and a message naming the GUID, and the bytes forged to carry that build's
//!   GUID (checksum recomputed) are refused with a message or restored without fmi2Fatal;
//! - every instance is freed (with the FMU states left to fmi2FreeInstance).
//!
//! Bounded on purpose, so that an input runs in well under a second under AddressSanitizer:
//! a `build.toml` of more than 4 slots, 6 sensors, 40 axles or 12 piers is not instantiated
//! (the variable table grows as slots × axles, up to 1000 each); a bridge of more than
//! `MAX_ELEMENTS` elements or a random road of more than `MAX_ROAD_SAMPLES` samples (its
//! length includes the vehicles') is not initialized, as in the parameters target; nor are
//! vehicles of more than `MAX_AXLES` axles or `MAX_DOFS` degrees of freedom in all (a vehicle
//! file is parsed here first with `vehicle_file::parse`, validated, and its axles and DOFs
//! counted car by car on the assembled models, a moving force's without assembling it). The
//! FMU's own limits (500 axles per moving force, 50 cars per train) allow vehicles whose dense
//! matrices cost most of a second natively (`--profile ci`: 500 axles assemble in 0.77 s and
//! step in 15 ms per 1 ms step; docs/vehicles.md) and far more under AddressSanitizer, while
//! the AVE S-103 (32 axles, 136 DOFs) takes 0.2 ms. At most `MAX_STEPS` steps of `fuzz_step(solver.dt)`,
//! `MAX_RESTORES` fmi2SetFMUstate and `MAX_RESETS` fmi2Reset calls (each may rebuild the
//! simulation) and `MAX_OPS` call bytes are run per input.
#![no_main]

#[path = "../../tests/fmi_support/mod.rs"]
mod fmi_support;

use fmi_support::slot_input::*;
use fmi_support::standard::{allowed_outcome, fmu_allows, phase, Allowed};
use fmi_support::{fuzz_step, road_samples, with_valid_header, Fmu, Record, MAX_ROAD_SAMPLES};
use libfuzzer_sys::fuzz_target;
use std::ffi::{CStr, CString};
use std::path::PathBuf;
use vbi_physics::VehicleKind;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;
use vehicle_bridge::model::build::{Build, BUILD_FILE};
use vehicle_bridge::model::guid::{guid, guid_of};
use vehicle_bridge::model::layout::{outputs_of, shared, table_kinds, Binding, Layout};
use vehicle_bridge::model::variables::{Start, VarType};
use vehicle_bridge::model::vehicle_file;
use vehicle_bridge::model::Phase;

const MAX_ELEMENTS: i64 = 600;
const MAX_AXLES: usize = 40;
const MAX_DOFS: usize = 180;
const MAX_STEPS: usize = 8;
const MAX_RESTORES: usize = 4;
const MAX_RESETS: usize = 3;
const MAX_OPS: usize = 96;

/// The per-process folder of the resources, removed when dropped (after each input).
struct Folder {
    root: PathBuf,
}

impl Folder {
    fn new() -> Folder {
        let root = std::env::temp_dir().join(format!("vb_fuzz_slot_build_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        for d in ["a", "c", "d"] {
            std::fs::create_dir_all(root.join(d)).expect("a temporary folder");
        }
        Folder { root }
    }

    fn path(&self, dir: &str, file: &str) -> PathBuf {
        self.root.join(dir).join(file)
    }

    fn uri(&self, dir: &str) -> String {
        format!("file://{}", self.root.join(dir).display()).replace(' ', "%20")
    }

    fn write(&self, dir: &str, file: &str, bytes: &[u8]) {
        std::fs::write(self.path(dir, file), bytes).expect("a temporary file");
    }

    /// The text a `FILES` entry stands for.
    fn file_value(&self, choice: &str) -> String {
        let vehicle = self.path("a", VEHICLE_FILE);
        match choice {
            ABSOLUTE => vehicle.display().to_string(),
            URI => format!("file://{}", vehicle.display()).replace(' ', "%20"),
            other => other.to_string(),
        }
    }
}

impl Drop for Folder {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.root);
    }
}

fn fail(f: &Fmu, what: String) -> ! {
    panic!("{what}\nlog: {:#?}", f.records());
}

/// Runs `call` on `f`: never fmi2Fatal, an fmi2Error always with a new logged message.
fn checked(f: &Fmu, what: &str, call: impl FnOnce() -> fmi2Status) -> fmi2Status {
    let before = f.errors().len();
    let s = call();
    if s == fmi2Status::fmi2Fatal {
        fail(f, format!("{what}: fmi2Fatal"));
    }
    if s == fmi2Status::fmi2Error && f.errors().len() <= before {
        fail(f, format!("{what}: fmi2Error without a message"));
    }
    s
}

fn vr_of(layout: &Layout, name: &str) -> u32 {
    layout.by_name(name).expect("a row of every build").0
}

fn real(f: &Fmu, vr: u32) -> f64 {
    let mut x = f64::NAN;
    // SAFETY: one-element arrays.
    checked(f, "fmi2GetReal", || unsafe {
        fmi2GetReal(f.c, &vr, 1, &mut x)
    });
    x
}

fn integer(f: &Fmu, vr: u32) -> i64 {
    let mut i = 0;
    // SAFETY: one-element arrays.
    checked(f, "fmi2GetInteger", || unsafe {
        fmi2GetInteger(f.c, &vr, 1, &mut i)
    });
    i64::from(i)
}

fn string(f: &Fmu, vr: u32) -> String {
    let mut s: fmi2String = std::ptr::null();
    // SAFETY: one-element arrays; the string is copied before the next call.
    let status = checked(f, "fmi2GetString", || unsafe {
        fmi2GetString(f.c, &vr, 1, &mut s)
    });
    if status != fmi2Status::fmi2OK || s.is_null() {
        return String::new();
    }
    // SAFETY: the FMU returned a NUL-terminated string.
    unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned()
}

/// Sets row `vr` of `layout` from a record's value bytes.
fn set_row(f: &Fmu, layout: &Layout, vr: usize, value: &[u8], folder: &Folder) -> fmi2Status {
    let row = &layout.rows[vr];
    let r = vr as u32;
    let v8: [u8; 8] = value.try_into().expect("8 bytes");
    // SAFETY: one-element arrays; the string lives across the call.
    unsafe {
        match row.ty {
            VarType::Real => fmi2SetReal(f.c, &r, 1, &f64::from_le_bytes(v8)),
            VarType::Integer => {
                let i = i32::from_le_bytes([v8[0], v8[1], v8[2], v8[3]]);
                fmi2SetInteger(f.c, &r, 1, &i)
            }
            VarType::Boolean => fmi2SetBoolean(f.c, &r, 1, &fmi2Boolean::from(v8[0] != 0)),
            VarType::String => {
                let k = usize::from(v8[0]);
                let text = match row.binding {
                    Binding::SlotKind(_) => KINDS[k % KINDS.len()].to_string(),
                    _ => folder.file_value(FILES[k % FILES.len()]),
                };
                let text = CString::new(text).expect("no NUL in the choices");
                fmi2SetString(f.c, &r, 1, &text.as_ptr())
            }
        }
    }
}

/// Axles and DOFs of a vehicle, counted car by car and without assembling a moving force
/// (its assembly is cubic in its axles).
fn size(kind: &VehicleKind) -> (usize, usize) {
    match kind {
        VehicleKind::Train(t) => t
            .cars
            .iter()
            .map(|c| size(&c.kind))
            .fold((0, 0), |(a, d), (ca, cd)| (a + ca, d + cd)),
        VehicleKind::MovingForce(p) => (p.axles.len(), 2 * p.axles.len()),
        k => {
            let model = k.assemble();
            (model.axle_count(), model.n_dofs())
        }
    }
}

fn length(kind: &VehicleKind) -> f64 {
    match kind {
        VehicleKind::Train(t) => t.cars.last().map_or(0.0, |c| c.offset + length(&c.kind)),
        k => k.length(),
    }
}

/// Whether the parameters of `f` ask for work within the target's bounds (module docs).
/// `known` gives the text of a file value the target wrote.
fn within_bounds(f: &Fmu, layout: &Layout, known: &dyn Fn(&str) -> Option<Vec<u8>>) -> bool {
    let int = |name: &str| integer(f, vr_of(layout, name));
    let spans = int("bridge.nSpans");
    let elements =
        spans * int("bridge.elementsPerSpan") + (spans + 1) * int("bridge.elementsPerPier");
    if elements > MAX_ELEMENTS {
        return false;
    }
    // Each slot's vehicle as the FMU will build it (src/model/params.rs, build_config_for).
    let mut vehicles = Vec::new();
    let (mut axles, mut dofs) = (0, 0);
    for k in 0..layout.build.slot_count() {
        let rows = || {
            layout
                .rows
                .iter()
                .enumerate()
                .filter(move |(_, r)| slot_of(&r.binding) == Some(k))
        };
        let mut kind = match layout.build.slots {
            None => VehicleKind::with_defaults("two_axle"),
            Some(_) => None,
        };
        let mut from_file = false;
        let mut x0 = 0.0;
        for (vr, row) in rows() {
            match row.binding {
                Binding::SlotKind(_) => {
                    let name = string(f, vr as u32);
                    kind = table_kinds()
                        .iter()
                        .any(|t| t.kind == name)
                        .then(|| VehicleKind::with_defaults(&name))
                        .flatten();
                }
                Binding::SlotX0(_) => x0 = real(f, vr as u32),
                _ => {}
            }
        }
        for (vr, row) in rows() {
            if let Binding::SlotFile(_) = row.binding {
                let value = string(f, vr as u32);
                if !value.is_empty() {
                    from_file = true;
                    kind = known(&value)
                        .and_then(|t| String::from_utf8(t).ok())
                        .and_then(|t| vehicle_file::parse(&t).ok());
                }
            }
        }
        for (vr, row) in rows() {
            if let (Binding::SlotParam { name, .. }, Some(kind), false) =
                (&row.binding, kind.as_mut(), from_file)
            {
                let x = real(f, vr as u32);
                if row.start != Start::Real(x) || layout.build.slots.is_none() {
                    kind.set_param(name, x);
                }
            }
        }
        // A vehicle the FMU refuses costs nothing more; the others are sized.
        let Some(kind) = kind.filter(|k| k.validate(0).is_ok()) else {
            continue;
        };
        let (a, d) = size(&kind);
        (axles, dofs) = (axles + a, dofs + d);
        if axles > MAX_AXLES || dofs > MAX_DOFS {
            return false;
        }
        vehicles.push((x0, length(&kind)));
    }
    let deck = spans as f64 * real(f, vr_of(layout, "bridge.spanLength"));
    let gd = real(f, vr_of(layout, "road.Gd"));
    let n_max = real(f, vr_of(layout, "road.nMax"));
    road_samples(gd, n_max, deck, &vehicles) <= MAX_ROAD_SAMPLES
}

/// Every Real output of `layout`: the status and the bit patterns.
fn outputs(f: &Fmu, layout: &Layout) -> (fmi2Status, Vec<u64>) {
    let vrs: Vec<u32> = outputs_of(layout)
        .filter(|(_, r)| r.ty == VarType::Real)
        .map(|(i, _)| i as u32)
        .collect();
    let mut out = vec![0.0; vrs.len()];
    // SAFETY: arrays of equal length.
    let s = checked(f, "fmi2GetReal(outputs)", || unsafe {
        fmi2GetReal(f.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
    });
    (s, out.iter().map(|x| x.to_bits()).collect())
}

fn finite_outputs(f: &Fmu, layout: &Layout, what: &str) {
    let (s, bits) = outputs(f, layout);
    if s != fmi2Status::fmi2OK || !bits.iter().all(|b| f64::from_bits(*b).is_finite()) {
        fail(f, format!("{what}: fmi2OK with non-finite outputs ({s:?})"));
    }
}

/// The instance's current communication point, as the master would know it.
fn now(f: &Fmu) -> f64 {
    // SAFETY: f.c is a live component created by fmi2Instantiate.
    unsafe {
        (*f.c.cast::<vehicle_bridge::fmi2::guard::Component>())
            .instance
            .time()
    }
}

/// One step of `fuzz_step(solver.dt)` from the instance's time.
fn step(f: &Fmu, layout: &Layout) -> fmi2Status {
    let h = fuzz_step(real(f, vr_of(layout, "solver.dt")));
    let t = now(f);
    checked(f, "fmi2DoStep", || f.step(t, h))
}

fn deserialize(f: &Fmu, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: bytes is a valid buffer of its length.
    let s = checked(f, "fmi2DeSerializeFMUstate", || unsafe {
        fmi2DeSerializeFMUstate(f.c, bytes.as_ptr().cast(), bytes.len(), &mut state)
    });
    (s, state)
}

/// Whether `message` names `name` as a word (not inside another name: the build has a
/// variable `g`).
fn mentions(message: &str, name: &str) -> bool {
    let part = |c: char| c.is_ascii_alphanumeric() || "_.[]".contains(c);
    message.match_indices(name).any(|(i, _)| {
        let before = message[..i].chars().next_back();
        let after = message[i + name.len()..].chars().next();
        !before.is_some_and(part) && !after.is_some_and(|c| part(c) && c != '.')
    })
}

fn names_a_variable(layout: &Layout, message: &str) -> bool {
    message.contains(BUILD_FILE) || layout.rows.iter().any(|r| mentions(message, &r.name))
}

fn instantiate(name: &str, guid: &str, resources: Option<&str>) -> Result<Fmu, Vec<Record>> {
    Fmu::try_new(name, &CString::new(guid).expect("a GUID"), resources, false)
}

fuzz_target!(|data: &[u8]| run(data));

/// A `build.toml` the FMU cannot read: fmi2Instantiate returns NULL, naming the file.
fn refused_build(folder: &Folder) {
    let log = instantiate("slot_a", &guid(), Some(&folder.uri("a")))
        .err()
        .unwrap_or_else(|| panic!("an unreadable {BUILD_FILE} was accepted"));
    let named = log
        .iter()
        .any(|r| r.status == fmi2Status::fmi2Error && r.message.contains(BUILD_FILE));
    assert!(named, "refused without naming {BUILD_FILE}: {log:#?}");
}

fn run(data: &[u8]) {
    let input = decode(data);
    let h = input.header;
    let folder = Folder::new();
    let (build, build_text) = match input.build_toml {
        Some(bytes) => {
            folder.write("a", BUILD_FILE, bytes);
            folder.write("d", BUILD_FILE, bytes);
            let parsed = std::str::from_utf8(bytes)
                .map_err(|e| e.to_string())
                .and_then(Build::from_toml);
            match parsed {
                Ok(b) => (b, bytes.to_vec()),
                Err(_) => return refused_build(&folder),
            }
        }
        None => {
            let b = build_of(&h);
            let text = build_toml(&b);
            folder.write("a", BUILD_FILE, text.as_bytes());
            folder.write("d", BUILD_FILE, text.as_bytes());
            (b, text.into_bytes())
        }
    };
    if build.slot_count() > 4 || build.sensors > 6 || build.axles > 40 || build.piers > 12 {
        return;
    }
    let Ok(layout) = shared(build) else {
        return refused_build(&folder);
    };
    let vehicle = vehicle_text(&h, input.insert);
    folder.write("a", VEHICLE_FILE, &vehicle);
    let other = other_build(&build, (h[0] >> 3) & 3);
    if let Some(o) = other {
        folder.write("c", BUILD_FILE, build_toml(&o).as_bytes());
    }
    let this_guid = guid_of(&layout);
    let a = instantiate("slot_a", &this_guid, Some(&folder.uri("a")))
        .unwrap_or_else(|log| panic!("the build was refused: {log:#?}"));

    // Parameters, before or after entering initialization.
    let init_first = h[0] & 4 != 0;
    let setup_enter = || {
        // SAFETY: a live instance.
        let s = checked(&a, "fmi2SetupExperiment", || unsafe {
            fmi2SetupExperiment(a.c, fmi2False, 0.0, 0.0, fmi2False, 0.0)
        });
        s == fmi2Status::fmi2OK
            // SAFETY: a live instance.
            && checked(&a, "fmi2EnterInitializationMode", || unsafe {
                fmi2EnterInitializationMode(a.c)
            }) == fmi2Status::fmi2OK
    };
    let mut fine = !init_first || setup_enter();
    let groups = groups(&layout);
    for rec in &input.records {
        if !fine {
            break;
        }
        let g = &groups[usize::from(rec[0]) % groups.len()];
        if g.is_empty() {
            continue;
        }
        let vr = g[usize::from(rec[1]) % g.len()];
        let name = &layout.rows[vr].name;
        let s = checked(&a, name, || set_row(&a, &layout, vr, &rec[2..], &folder));
        if s != fmi2Status::fmi2OK {
            let message = a.last_error();
            if !mentions(&message, name) {
                fail(
                    &a,
                    format!("setting {name} refused without naming it: {message}"),
                );
            }
            fine = false;
        }
    }
    if fine && !init_first {
        fine = setup_enter();
    }
    let known = |value: &str| -> Option<Vec<u8>> {
        if value == BUILD_FILE {
            Some(build_text.clone())
        } else if [VEHICLE_FILE, ABSOLUTE, URI]
            .iter()
            .any(|c| folder.file_value(c) == value)
        {
            Some(vehicle.clone())
        } else {
            None
        }
    };
    if !within_bounds(&a, &layout, &known) {
        return;
    }
    if fine {
        let s = checked(&a, "fmi2ExitInitializationMode", || a.exit_init());
        if s != fmi2Status::fmi2OK {
            let message = a.last_error();
            if !names_a_variable(&layout, &message) {
                fail(
                    &a,
                    format!("initialization refused without naming a variable: {message}"),
                );
            }
        }
    }

    calls(&a, &layout, input.ops);
    transfer(&a, &layout, &this_guid, other, &folder);
}

/// An FMU state of the call sequence, and the FMI state it restores.
struct Snap {
    state: fmi2FMUstate,
    phase: Phase,
}

/// The calls of `ops` on `a`, each checked against the standard's state machine.
fn calls(a: &Fmu, layout: &Layout, ops: &[u8]) {
    let mut bytes = ops.iter().take(MAX_OPS).copied();
    let mut slots: [Option<Snap>; 2] = [None, None];
    let (mut steps, mut restores, mut resets) = (0, 0, 0);
    let a0: Vec<u32> = layout
        .rows
        .iter()
        .enumerate()
        .filter(|(_, r)| matches!(r.binding, Binding::SlotA0(_)))
        .map(|(i, _)| i as u32)
        .collect();
    let mut trace = Vec::new();
    while let Some(b) = bytes.next() {
        let name = OPS[usize::from(b) % OPS.len()];
        let mut arg = || usize::from(bytes.next().unwrap_or(0));
        let before = phase(a);
        let mut restored = None;
        let allowed = fmu_allows(name, before);
        let errors_before = a.errors().len();
        // SAFETY (all calls): a live instance, one-element arrays, states of this instance.
        let status = match name {
            "fmi2DoStep" if steps < MAX_STEPS => {
                steps += 1;
                step(a, layout)
            }
            "fmi2SetReal" => {
                let (k, x) = (arg() % a0.len(), (arg() as f64 - 128.0) / 16.0);
                checked(a, name, || unsafe { fmi2SetReal(a.c, &a0[k], 1, &x) })
            }
            "fmi2GetReal" => outputs(a, layout).0,
            "fmi2GetFMUstate" => {
                let k = arg() % 2;
                let mut state = slots[k].as_ref().map_or(std::ptr::null_mut(), |s| s.state);
                let s = checked(a, name, || unsafe { fmi2GetFMUstate(a.c, &mut state) });
                if s == fmi2Status::fmi2OK {
                    slots[k] = Some(Snap {
                        state,
                        phase: before,
                    });
                }
                s
            }
            "fmi2SetFMUstate" if restores < MAX_RESTORES => {
                let Some(slot) = &slots[arg() % 2] else {
                    continue;
                };
                restores += 1;
                restored = Some(slot.phase);
                checked(a, name, || unsafe { fmi2SetFMUstate(a.c, slot.state) })
            }
            "fmi2DeSerializeFMUstate" => {
                let (from, to) = (arg() % 2, arg() % 2);
                let Some((state, phase)) = slots[from].as_ref().map(|s| (s.state, s.phase)) else {
                    continue;
                };
                let bytes = a.serialize(state);
                let (s, fresh) = deserialize(a, &bytes);
                if s == fmi2Status::fmi2OK {
                    if let Some(old) = slots[to].take() {
                        let mut old = old.state;
                        a.ok(unsafe { fmi2FreeFMUstate(a.c, &mut old) });
                    }
                    slots[to] = Some(Snap {
                        state: fresh,
                        phase,
                    });
                }
                s
            }
            "fmi2Terminate" => checked(a, name, || unsafe { fmi2Terminate(a.c) }),
            "fmi2Reset" if resets < MAX_RESETS => {
                resets += 1;
                checked(a, name, || unsafe { fmi2Reset(a.c) })
            }
            "fmi2SetupExperiment" => checked(a, name, || unsafe {
                fmi2SetupExperiment(a.c, fmi2False, 0.0, 0.0, fmi2False, 0.0)
            }),
            "fmi2EnterInitializationMode" => {
                checked(a, name, || unsafe { fmi2EnterInitializationMode(a.c) })
            }
            "fmi2ExitInitializationMode" => checked(a, name, || a.exit_init()),
            _ => continue, // over its budget
        };
        trace.push(format!("{name} [{before:?}] -> {status:?}"));
        let after = phase(a);
        let new_errors = a.errors().split_off(errors_before);
        let wrong = |what: String| -> ! { fail(a, format!("after {}: {what}", trace.join(", "))) };
        if !allowed {
            if status != fmi2Status::fmi2Error
                || after != Phase::Error
                || !new_errors
                    .iter()
                    .any(|m| m.contains("is not allowed in state"))
            {
                wrong(format!("{name} not refused in {before:?}: {new_errors:?}"));
            }
            continue;
        }
        match name {
            // Steps and reads may fail (a diverging run, a refused build): into Error.
            "fmi2DoStep" | "fmi2GetReal" => match status {
                fmi2Status::fmi2OK if after != before => {
                    wrong(format!("{name}: {before:?} became {after:?}"))
                }
                fmi2Status::fmi2OK if name == "fmi2DoStep" => finite_outputs(a, layout, name),
                fmi2Status::fmi2OK => {}
                _ if after != Phase::Error => wrong(format!("{name} failed into {after:?}")),
                _ => {}
            },
            _ => {
                let expected = match (name, allowed_outcome(name, before)) {
                    // The FMI state of the snapshot restored.
                    ("fmi2SetFMUstate", _) => restored,
                    (_, Allowed::Ok(next)) => Some(next.unwrap_or(before)),
                    (_, Allowed::Fails(text)) => wrong(format!("{name}: no outcome for {text}")),
                };
                if status != fmi2Status::fmi2OK {
                    wrong(format!("{name} failed in {before:?}: {new_errors:?}"));
                }
                if let Some(e) = expected.filter(|e| *e != after) {
                    wrong(format!("{name}: in {after:?}, expected {e:?}"));
                }
            }
        }
    }
}

/// The final FMU state of `a` restored into other instances (module docs).
fn transfer(a: &Fmu, layout: &Layout, this_guid: &str, other: Option<Build>, folder: &Folder) {
    let (sa, va) = outputs(a, layout);
    let bytes = a.serialize_current();

    // (a) Another instance of the same build: restores exactly.
    let b = instantiate("slot_b", this_guid, Some(&folder.uri("a")))
        .unwrap_or_else(|log| panic!("the build was refused: {log:#?}"));
    let (s, restored) = deserialize(&b, &bytes);
    if s != fmi2Status::fmi2OK {
        fail(&b, "the same build refused the state".into());
    }
    // SAFETY: a state of this instance (left to fmi2FreeInstance).
    if checked(&b, "fmi2SetFMUstate", || unsafe {
        fmi2SetFMUstate(b.c, restored)
    }) != fmi2Status::fmi2OK
    {
        fail(&b, "the same build could not restore the state".into());
    }
    if phase(&b) != phase(a) {
        fail(
            &b,
            format!("restored into {:?}, taken in {:?}", phase(&b), phase(a)),
        );
    }
    let (sb, vb) = outputs(&b, layout);
    if sa != sb || (sa == fmi2Status::fmi2OK && va != vb) {
        fail(
            &b,
            format!("outputs after the restore differ ({sa:?} vs {sb:?})"),
        );
    }
    if phase(a) == Phase::Stepping {
        let (s1, s2) = (step(a, layout), step(&b, layout));
        if s1 != s2 {
            fail(&b, format!("the next step differs: {s1:?} vs {s2:?}"));
        }
        if s1 == fmi2Status::fmi2OK {
            finite_outputs(a, layout, "fmi2DoStep");
            if outputs(a, layout).1 != outputs(&b, layout).1 {
                fail(&b, "outputs after the next step differ".into());
            }
        }
    }

    // (b) The default FMU or another build: a clear refusal.
    let (c, c_layout) = match other {
        Some(o) => {
            let l = shared(o).expect("a valid build");
            let c = instantiate("slot_c", &guid_of(&l), Some(&folder.uri("c")))
                .unwrap_or_else(|log| panic!("the other build was refused: {log:#?}"));
            (c, l)
        }
        None => (
            instantiate("slot_c", &guid(), None).expect("the default FMU"),
            shared(Build::default_fmu()).expect("the default build"),
        ),
    };
    let (s, foreign) = deserialize(&c, &bytes);
    if s != fmi2Status::fmi2Error || !foreign.is_null() || !c.last_error().contains("GUID") {
        fail(
            &c,
            format!("another build's state not refused by its GUID: {s:?}"),
        );
    }
    // The same bytes forged to carry the other build's GUID: its decoder must cope.
    let mut forged = bytes.clone();
    forged[12..50].copy_from_slice(guid_of(&c_layout).as_bytes());
    let forged = with_valid_header(&forged).expect("a whole header");
    let (s, state) = deserialize(&c, &forged);
    if s == fmi2Status::fmi2OK {
        // SAFETY: a state of this instance (left to fmi2FreeInstance).
        let set = checked(&c, "fmi2SetFMUstate", || unsafe {
            fmi2SetFMUstate(c.c, state)
        });
        if set == fmi2Status::fmi2OK
            && phase(&c) == Phase::Stepping
            && step(&c, &c_layout) == fmi2Status::fmi2OK
        {
            finite_outputs(&c, &c_layout, "fmi2DoStep");
        }
    }

    // (c) The same build without the vehicle file in its resources: restores or names why not
    // (only for a state that names a vehicle file: else it is (a) again).
    let files = layout.rows.iter().enumerate().any(|(vr, r)| {
        matches!(r.binding, Binding::SlotFile(_)) && !string(a, vr as u32).is_empty()
    });
    if !files {
        return;
    }
    let d = instantiate("slot_d", this_guid, Some(&folder.uri("d")))
        .unwrap_or_else(|log| panic!("the build was refused: {log:#?}"));
    let (s, state) = deserialize(&d, &bytes);
    if s != fmi2Status::fmi2OK {
        fail(&d, "the same build refused the state".into());
    }
    // SAFETY: a state of this instance (left to fmi2FreeInstance).
    let set = checked(&d, "fmi2SetFMUstate", || unsafe {
        fmi2SetFMUstate(d.c, state)
    });
    if set != fmi2Status::fmi2OK && !names_a_variable(layout, &d.last_error()) {
        fail(&d, "a refused restore names no variable".into());
    }
}
