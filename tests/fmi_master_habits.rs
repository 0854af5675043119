//! What real co-simulation masters do that the standard frowns on or leaves open, and that a
//! well-made FMU must tolerate: reading every variable in every readable state, setting
//! parameters before fmi2SetupExperiment, a final step of h = 1e-16, communication points that
//! drift in the last bits, a stop time overshot by rounding, and fmi2FreeInstance without
//! fmi2Terminate (every `Fmu` here is dropped that way).
mod fmi_support;

use std::ffi::c_char;

use fmi_support::*;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;
use vehicle_bridge::model::variables::{VarType, VARIABLES};

/// Reads every variable of the table with the getter of its type; returns the statuses that
/// were not OK, with the variable names.
fn read_everything(f: &Fmu) -> Vec<String> {
    let mut bad = Vec::new();
    for v in VARIABLES {
        let r = v.vr as u32;
        // SAFETY: one-element arrays; string pointers are only read while the instance lives.
        let status = unsafe {
            match v.spec.ty {
                VarType::Real => fmi2GetReal(f.c, &r, 1, &mut 0.0),
                VarType::Integer => fmi2GetInteger(f.c, &r, 1, &mut 0),
                VarType::Boolean => fmi2GetBoolean(f.c, &r, 1, &mut 0),
                VarType::String => {
                    let mut s: *const c_char = std::ptr::null();
                    fmi2GetString(f.c, &r, 1, &mut s)
                }
            }
        };
        if status != fmi2Status::fmi2OK {
            bad.push(format!("{} -> {status:?}", v.name));
        }
    }
    bad
}

#[test]
fn every_variable_is_readable_in_every_readable_state() {
    let f = Fmu::new("reader");
    assert_eq!(read_everything(&f), Vec::<String>::new(), "instantiated");
    f.ok(f.set_real("vehicle.v0", 25.0)); // before SetupExperiment
    f.ok(unsafe { fmi2SetupExperiment(f.c, fmi2False, 0.0, 0.0, fmi2False, 0.0) });
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    assert_eq!(
        read_everything(&f),
        Vec::<String>::new(),
        "initialization mode"
    );
    f.ok(unsafe { fmi2ExitInitializationMode(f.c) });
    f.ok(f.step(0.0, 0.01));
    assert_eq!(read_everything(&f), Vec::<String>::new(), "step complete");
    assert_eq!(f.real("vehicle.v0"), 25.0);
    assert_eq!(f.step(1.0, 0.01), fmi2Status::fmi2Error); // wrong communication point
    assert_eq!(read_everything(&f), Vec::<String>::new(), "error state");
    let g = Fmu::ready("terminated");
    g.ok(g.step(0.0, 0.01));
    g.ok(unsafe { fmi2Terminate(g.c) });
    assert_eq!(read_everything(&g), Vec::<String>::new(), "terminated");
}

#[test]
fn a_final_tiny_step_only_advances_the_clock() {
    let f = Fmu::ready("tiny");
    f.ok(f.step(0.0, 0.01));
    let before = f.output_bits();
    f.ok(f.step(0.01, 1e-16));
    assert_eq!(f.output_bits(), before, "a 1e-16 s step changes no output");
    let mut t = 0.0;
    f.ok(unsafe { fmi2GetRealStatus(f.c, fmi2LastSuccessfulTime, &mut t) });
    assert_eq!(t, 0.01 + 1e-16);
}

#[test]
fn communication_points_that_drift_in_the_last_bits_are_accepted() {
    // A master that accumulates t += h in floating point drifts from the instance's own
    // t0 + n·h bookkeeping; step sizes differ in the last bit from one step to the next.
    let f = Fmu::ready("drift");
    let mut t = 0.0_f64;
    let h = 0.1_f64 / 7.0;
    for k in 0..2000 {
        let h_k = if k % 2 == 0 {
            h
        } else {
            f64::from_bits(h.to_bits() + 1)
        };
        f.ok(f.step(t, h_k));
        t += h_k;
    }
    let x = f.real("vehicle.x");
    assert!(
        (x - 30.0 * t).abs() < 1e-9 * x,
        "x = {x}, 30·t = {}",
        30.0 * t
    );
}

#[test]
fn a_stop_time_overshot_by_rounding_is_accepted_but_a_real_overshoot_is_not() {
    for (overshoot, expected) in [(1e-12, fmi2Status::fmi2OK), (1e-6, fmi2Status::fmi2Error)] {
        let f = Fmu::new("stop");
        f.ok(unsafe { fmi2SetupExperiment(f.c, fmi2False, 0.0, 0.0, fmi2True, 0.1) });
        f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
        f.ok(unsafe { fmi2ExitInitializationMode(f.c) });
        f.ok(f.step(0.0, 0.05));
        assert_eq!(
            f.step(0.05, 0.05 + overshoot),
            expected,
            "overshoot {overshoot}"
        );
        if expected == fmi2Status::fmi2Error {
            assert!(f.last_error().contains("stopTime"), "{:?}", f.errors());
        }
    }
}
