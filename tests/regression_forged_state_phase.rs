//! Regression: a serialized FMU state whose payload carries an FMI state code that no
//! snapshot can have (startAndEnd, stepInProgress, fatal) but a correct checksum (the
//! checksum is an integrity check, not a signature) was accepted by fmi2DeSerializeFMUstate;
//! fmi2SetFMUstate then put the instance into that state. In startAndEnd and stepInProgress
//! fmi2FreeInstance is refused by the state mask, so the instance was never freed (a leak),
//! and nothing but fmi2Reset-less dead ends were possible.
//!
//! Expected: fmi2DeSerializeFMUstate rejects such codes with fmi2Error, naming the code.
#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
mod fmi_support;

use fmi_support::*;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;

const HEADER: usize = 66; // see the layout in src/model/fmu_state.rs

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x100_0000_01b3)
    })
}

#[test]
fn impossible_fmi_state_codes_are_rejected() {
    let f = Fmu::ready("forged");
    f.ok(f.step(0.0, 0.01));
    let good = f.serialize_current();
    assert_eq!(
        good[HEADER], 3,
        "payload starts with the FMI state code (stepComplete)"
    );

    let mut accepted = Vec::new();
    for (code, name) in [(0u8, "startAndEnd"), (4, "stepInProgress"), (9, "fatal")] {
        let mut b = good.clone();
        b[HEADER] = code;
        let sum = fnv1a(&b[HEADER..]);
        b[58..66].copy_from_slice(&sum.to_le_bytes());
        let g = Fmu::ready("target");
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        let status = unsafe { fmi2DeSerializeFMUstate(g.c, b.as_ptr().cast(), b.len(), &mut st) };
        if status == fmi2Status::fmi2OK {
            // Show the consequence: restoring it, then freeing.
            // (The FMU state box is leaked here on purpose: freeing it first would itself
            // fail in the forged state and move the instance to Error.)
            let restored = unsafe { fmi2SetFMUstate(g.c, st) };
            let errors_before = g.errors().len();
            let mut g = g;
            unsafe { fmi2FreeInstance(g.c) };
            let refused = g.errors().len() > errors_before;
            // Freed or (refused) leaked: either way Drop must not free it again.
            g.c = std::ptr::null_mut();
            accepted.push(format!(
                "code {code} ({name}) accepted; fmi2SetFMUstate -> {restored:?}; fmi2FreeInstance {}",
                if refused { "REFUSED (instance leaked)" } else { "ok" }
            ));
        } else {
            assert!(g.last_error().contains("state"), "{}", g.last_error());
        }
    }
    assert!(accepted.is_empty(), "{}", accepted.join("\n"));
}
