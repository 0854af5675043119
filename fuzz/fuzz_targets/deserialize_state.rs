//! Fuzz target: `fmi2DeSerializeFMUstate` on arbitrary bytes, then everything a master does
//! with a state it got back (restore it, step, read, serialize it again).
//!
//! Each input is tried twice: as given (the header checks must reject it politely), and with
//! the header's payload length and FNV-1a checksum recomputed, so that the fuzzer reaches the
//! payload decoder and the restore path instead of stopping at the checksum.
//!
//! Properties checked (a violation panics, which libFuzzer reports as a crash):
//! - no call returns fmi2Fatal (an internal panic caught at the C boundary; libfuzzer-sys's
//!   panic hook also aborts on the panic itself);
//! - a rejected state is reported with fmi2Error and a logged message;
//! - an accepted state serializes to bytes that deserialize to the same bytes again;
//! - after restoring it, a step that returns fmi2OK leaves only finite outputs (the steps are
//!   `fuzz_step(dt)` long for the restored `solver.dt`: at most `FUZZ_SUBSTEPS` substeps, so a
//!   state with a tiny but legitimate dt costs bounded time instead of tripping the fuzzer's
//!   per-input timeout);
//! - the instance can always be freed.
#![no_main]

#[path = "../../tests/fmi_support/mod.rs"]
mod fmi_support;

use fmi_support::*;
use libfuzzer_sys::fuzz_target;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;
use vehicle_bridge::model::fmu_state::Snapshot;
use vehicle_bridge::model::variables::Vr;

fuzz_target!(|data: &[u8]| {
    try_state(data);
    if let Some(repaired) = with_valid_header(data) {
        try_state(&repaired);
    }
});

fn no_fatal(f: &Fmu, s: fmi2Status, what: &str) -> fmi2Status {
    assert_ne!(
        s,
        fmi2Status::fmi2Fatal,
        "{what}: fatal, log {:#?}",
        f.records()
    );
    s
}

fn deserialize(f: &Fmu, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: bytes is a valid buffer of its length.
    let s = unsafe { fmi2DeSerializeFMUstate(f.c, bytes.as_ptr().cast(), bytes.len(), &mut state) };
    (no_fatal(f, s, "fmi2DeSerializeFMUstate"), state)
}

fn try_state(bytes: &[u8]) {
    // A fresh instance per try: a restored state may carry any parameters and FMI state.
    let f = Fmu::new("fuzz_deserialize");
    let errors_before = f.errors().len();
    let (status, state) = deserialize(&f, bytes);
    if status != fmi2Status::fmi2OK {
        assert_eq!(status, fmi2Status::fmi2Error);
        assert!(state.is_null(), "a rejected state must not be handed out");
        assert!(
            f.errors().len() > errors_before,
            "rejected without a message"
        );
        return;
    }
    // Accepted: its canonical bytes are a fixed point of serialize(deserialize(.)).
    let once = f.serialize(state);
    let (s2, again) = deserialize(&f, &once);
    assert_eq!(
        s2,
        fmi2Status::fmi2OK,
        "own bytes rejected: {:#?}",
        f.records()
    );
    assert_eq!(f.serialize(again), once, "serialization is not canonical");

    let snap = Snapshot::deserialize(bytes, &vehicle_bridge::model::guid())
        .expect("the FMU accepted these bytes");
    // Restore it and continue as a master would (not for bridges of more than MAX_ELEMENTS
    // finite elements or random roads of more than MAX_ROAD_SAMPLES samples: building them
    // takes seconds, as intended, and the fuzzer's time is better spent on variety;
    // tests/physics_edge_cases.rs and the benchmarks cover big bridges).
    if elements(&snap) > MAX_ELEMENTS || state_road_samples(&snap) > MAX_ROAD_SAMPLES {
        for mut s in [state, again] {
            // SAFETY: states of this instance, freed once.
            no_fatal(
                &f,
                unsafe { fmi2FreeFMUstate(f.c, &mut s) },
                "fmi2FreeFMUstate",
            );
        }
        return;
    }
    // SAFETY: both states came from this instance.
    let restored = no_fatal(
        &f,
        unsafe { fmi2SetFMUstate(f.c, state) },
        "fmi2SetFMUstate",
    );
    if restored == fmi2Status::fmi2OK {
        let mut t = 0.0;
        // SAFETY: live instance, one-element out-parameter.
        let s = unsafe { fmi2GetRealStatus(f.c, fmi2LastSuccessfulTime, &mut t) };
        no_fatal(&f, s, "fmi2GetRealStatus");
        let h = fuzz_step(snap.values.real(Vr::SolverDt));
        for _ in 0..3 {
            let s = no_fatal(&f, f.step(now(&f), h), "fmi2DoStep");
            if s != fmi2Status::fmi2OK {
                break;
            }
            let outputs = f.output_bits();
            let finite = outputs.iter().all(|b| f64::from_bits(*b).is_finite());
            assert!(finite, "fmi2OK with non-finite outputs");
        }
        read_everything(&f);
    }
    for mut s in [state, again] {
        // SAFETY: states of this instance, freed once.
        no_fatal(
            &f,
            unsafe { fmi2FreeFMUstate(f.c, &mut s) },
            "fmi2FreeFMUstate",
        );
    }
    // Dropping `f` calls fmi2FreeInstance: it must work whatever the restored state was.
}

const MAX_ELEMENTS: i64 = 600;

/// Finite elements of the bridge the accepted state `snap` describes.
fn elements(snap: &Snapshot) -> i64 {
    let count = |vr| i64::from(snap.values.integer(vr));
    let spans = count(Vr::BridgeNSpans);
    spans * count(Vr::BridgeElementsPerSpan) + (spans + 1) * count(Vr::BridgeElementsPerPier)
}

/// The samples of the random road the state's parameters ask for (the two-axle vehicle's
/// length is D1 + D2). A restore builds the simulation, and reading an output of a state
/// without one builds it too.
fn state_road_samples(snap: &Snapshot) -> f64 {
    let real = |vr| snap.values.real(vr);
    let deck = f64::from(snap.values.integer(Vr::BridgeNSpans)) * real(Vr::BridgeSpanLength);
    road_samples(
        real(Vr::RoadGd),
        real(Vr::RoadNMax),
        deck,
        &[(
            real(Vr::VehicleX0),
            real(Vr::VehicleD1) + real(Vr::VehicleD2),
        )],
    )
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

/// Every variable read with fmi2GetReal/Integer/Boolean/String: no panic, whatever the state.
fn read_everything(f: &Fmu) {
    use vehicle_bridge::model::variables::{VarType, VARIABLES};
    for v in VARIABLES.iter() {
        let r = v.vr as u32;
        // SAFETY: one-element arrays.
        let s = unsafe {
            match v.spec.ty {
                VarType::Real => fmi2GetReal(f.c, &r, 1, &mut 0.0),
                VarType::Integer => fmi2GetInteger(f.c, &r, 1, &mut 0),
                VarType::Boolean => fmi2GetBoolean(f.c, &r, 1, &mut 0),
                VarType::String => fmi2GetString(f.c, &r, 1, &mut std::ptr::null()),
            }
        };
        no_fatal(f, s, v.name);
    }
}
