//! Fuzz target: any values for the parameters and the input, then initialization and a few
//! steps, as a master configuring the FMU from a user's dialog would.
//!
//! Input format (tests/fuzz_seeds.rs writes the committed seeds in it): a sequence of 9-byte
//! records `[variable u8][value 8 bytes]`. The variable byte picks one of the settable
//! variables (parameters and the input `a0`, in table order, modulo their number); the value is
//! read in the variable's type: Real = f64 LE, Integer = i32 LE (first 4 bytes), Boolean =
//! byte 0 != 0, String = byte 0 the length (at most 7) of the text in bytes 1..8, or, when
//! byte 0 >= 128, one of `STRINGS` chosen by byte 1.
//!
//! Properties checked (a violation panics, which libFuzzer reports as a crash):
//! - no call returns fmi2Fatal (no internal panic); every fmi2Error comes with a logged
//!   message, and a refused initialization names a variable of the model;
//! - a step that returns fmi2OK leaves only finite outputs;
//! - the instance can always be freed.
//!
//! Bounded on purpose: a bridge of more than `MAX_ELEMENTS` finite elements is not
//! initialized (its assembly and eigen solve take seconds: benchmarks cover big bridges, and
//! tests/physics_edge_cases.rs the size limit), a step is `fuzz_step(solver.dt)` long (at most
//! 1 ms and at most `FUZZ_SUBSTEPS` Newmark substeps, so a tiny dt is stepped too, in bounded
//! time), and a random road of more than `MAX_ROAD_SAMPLES`
//! samples is not generated (1000 harmonics per sample: 5e4 samples take about 0.5 s here under
//! AddressSanitizer), nor a modal bridge of more than `MAX_MODES` modes (or up to more than
//! `MAX_F_MAX`), so that the fuzzer spends its time on variety.
#![no_main]

#[path = "../../tests/fmi_support/mod.rs"]
mod fmi_support;

use fmi_support::*;
use libfuzzer_sys::fuzz_target;
use std::ffi::CString;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;
use vehicle_bridge::model::variables::{Causality, VarType, Variable, VARIABLES};

const MAX_ELEMENTS: i64 = 600;

/// Texts a master may put in `road.profileFile`: none, missing files, a directory, devices.
const STRINGS: &[&str] = &[
    "",
    "road.csv",
    "file:///nonexistent/road.csv",
    "/dev/zero",
    "file:///dev/zero",
    "file:///dev/null",
    "/tmp",
    "file://host/road.csv",
    "file:///proc/self/maps",
    "../../../../etc/passwd",
    "%ZZ",
    "modal",
    "fe",
    "exact",
    "newmark",
];

/// A modal bridge of more modes, or chosen up to a higher frequency (Hz), is not initialized:
/// its eigensolve takes seconds on the largest fuzzed bridges (benches/modal.rs times it).
const MAX_MODES: i64 = 64;
const MAX_F_MAX: f64 = 30.0;

fn settable() -> Vec<&'static Variable> {
    VARIABLES
        .iter()
        .filter(|v| v.spec.causality != Causality::Output)
        .collect()
}

fn set(f: &Fmu, v: &Variable, value: &[u8; 8]) -> fmi2Status {
    let r = v.vr as u32;
    // SAFETY: one-element arrays; the string lives across the call.
    unsafe {
        match v.spec.ty {
            VarType::Real => fmi2SetReal(f.c, &r, 1, &f64::from_le_bytes(*value)),
            VarType::Integer => {
                let i = i32::from_le_bytes([value[0], value[1], value[2], value[3]]);
                fmi2SetInteger(f.c, &r, 1, &i)
            }
            VarType::Boolean => fmi2SetBoolean(f.c, &r, 1, &fmi2Boolean::from(value[0] != 0)),
            VarType::String => {
                let text: Vec<u8> = if value[0] >= 128 {
                    STRINGS[usize::from(value[1]) % STRINGS.len()]
                        .bytes()
                        .collect()
                } else {
                    let n = usize::from(value[0]).min(7);
                    value[1..1 + n]
                        .iter()
                        .copied()
                        .filter(|b| *b != 0)
                        .collect()
                };
                let text = CString::new(text).expect("NULs removed");
                fmi2SetString(f.c, &r, 1, &text.as_ptr())
            }
        }
    }
}

fn no_fatal(f: &Fmu, s: fmi2Status, what: &str) -> fmi2Status {
    assert_ne!(
        s,
        fmi2Status::fmi2Fatal,
        "{what}: fatal, log {:#?}",
        f.records()
    );
    if s == fmi2Status::fmi2Error {
        assert!(
            !f.errors().is_empty(),
            "{what}: fmi2Error without a message"
        );
    }
    s
}

fn integer(f: &Fmu, name: &str) -> i64 {
    let mut i = 0;
    // SAFETY: one-element arrays.
    f.ok(unsafe { fmi2GetInteger(f.c, &vr(name), 1, &mut i) });
    i64::from(i)
}

/// Whether the parameters ask for a modal bridge beyond [`MAX_MODES`] or [`MAX_F_MAX`].
fn big_modal_bridge(f: &Fmu) -> bool {
    let mut text: fmi2String = std::ptr::null();
    // SAFETY: one-element arrays; the FMU keeps the string alive until the next call.
    f.ok(unsafe { fmi2GetString(f.c, &vr("solver.bridge"), 1, &mut text) });
    // SAFETY: a NUL-terminated string of the FMU.
    let modal = unsafe { std::ffi::CStr::from_ptr(text) }.to_bytes() == b"modal";
    let f_max = f.real("solver.fMax");
    modal && (integer(f, "solver.modes") > MAX_MODES || f_max.is_nan() || f_max > MAX_F_MAX)
}

/// The samples of the random road this instance's parameters ask for (the two-axle vehicle's
/// length is D1 + D2).
fn instance_road_samples(f: &Fmu) -> f64 {
    let deck = integer(f, "bridge.nSpans") as f64 * f.real("bridge.spanLength");
    let length = f.real("vehicle.D1") + f.real("vehicle.D2");
    road_samples(
        f.real("road.Gd"),
        f.real("road.nMax"),
        deck,
        &[(f.real("vehicle.x0"), length)],
    )
}

fuzz_target!(|data: &[u8]| {
    let vars = settable();
    let f = Fmu::new("fuzz_parameters");
    for record in data.chunks_exact(9) {
        let v = vars[usize::from(record[0]) % vars.len()];
        let value: [u8; 8] = record[1..9].try_into().expect("9-byte record");
        if no_fatal(&f, set(&f, v, &value), v.name) != fmi2Status::fmi2OK {
            return; // a refused value moves the instance to Error: nothing more to explore
        }
    }
    let spans = integer(&f, "bridge.nSpans");
    let elements = spans * integer(&f, "bridge.elementsPerSpan")
        + (spans + 1) * integer(&f, "bridge.elementsPerPier");
    if elements > MAX_ELEMENTS
        || instance_road_samples(&f) > MAX_ROAD_SAMPLES
        || big_modal_bridge(&f)
    {
        return;
    }
    // SAFETY: live instance.
    unsafe {
        no_fatal(
            &f,
            fmi2SetupExperiment(f.c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
            "setup",
        );
        no_fatal(&f, fmi2EnterInitializationMode(f.c), "enter");
    }
    // SAFETY: live instance.
    let exit = no_fatal(&f, unsafe { fmi2ExitInitializationMode(f.c) }, "exit");
    if exit != fmi2Status::fmi2OK {
        let message = f.last_error();
        let names_one = VARIABLES.iter().any(|v| message.contains(v.name));
        assert!(names_one, "refused without naming a variable: {message}");
        return;
    }
    let h = fuzz_step(f.real("solver.dt"));
    let mut t = 0.0;
    for _ in 0..5 {
        if no_fatal(&f, f.step(t, h), "fmi2DoStep") != fmi2Status::fmi2OK {
            return;
        }
        t += h;
        let outputs = f.output_bits();
        let finite = outputs.iter().all(|b| f64::from_bits(*b).is_finite());
        assert!(finite, "fmi2OK with non-finite outputs");
    }
});
