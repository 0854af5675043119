//! deserialize_state target, 2026-12-20 (the one-hour run, after 20 minutes and 52,241
//! executions): a restored state in phase Instantiated with parameters the FMU refuses at the
//! build (a pier 8.4e-308 m high, a subnormal damping ratio 1.7e-310 that asks for the
//! Rayleigh eigen solve, a random road of Gd = 5.3e-312 m³;
//! fuzz/seeds/deserialize_state/refused_build.bin holds it with its repaired header). Each
//! fmi2GetReal of an output repeated the whole failing build (the eigen solve, the road
//! synthesis), so reading every output took longer than libFuzzer's 30 s. Now the instance
//! remembers the refused parameters and answers the next reads with the same error at once
//! (src/model/instance.rs, `refused`). This test keeps the polite outcome: every output read
//! is refused with fmi2Error and a message, none is fatal, and every read says the same.
#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
mod fmi_support;

use fmi_support::*;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;
use vehicle_bridge::model::variables::{Causality, VARIABLES};

const SEED: &[u8] = include_bytes!("../fuzz/seeds/deserialize_state/refused_build.bin");

#[test]
fn outputs_of_a_refused_state_are_refused_alike_on_every_read() {
    assert_eq!(with_valid_header(SEED).unwrap(), SEED);
    let f = Fmu::new("regression_refused_build");
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: SEED is a valid buffer of its length; state is an out-parameter.
    f.ok(unsafe { fmi2DeSerializeFMUstate(f.c, SEED.as_ptr().cast(), SEED.len(), &mut state) });
    // SAFETY: state came from this instance.
    f.ok(unsafe { fmi2SetFMUstate(f.c, state) });
    let mut messages = Vec::new();
    for v in VARIABLES
        .iter()
        .filter(|v| v.spec.causality == Causality::Output)
    {
        let vr = v.vr as u32;
        let mut x = 0.0;
        // SAFETY: one-element arrays.
        let status = unsafe { fmi2GetReal(f.c, &vr, 1, &mut x) };
        assert_eq!(status, fmi2Status::fmi2Error, "{}", v.name);
        messages.push(f.last_error());
    }
    assert!(messages.len() > 10);
    assert!(messages.iter().all(|m| *m == messages[0]), "{messages:#?}");
    // SAFETY: a state of this instance, freed once.
    f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut state) });
}
