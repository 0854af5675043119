//! slot_build target, 2026-12-21 (CI's 45 s run; fuzz/seeds/slot_build/flexible_deck.bin): a
//! three-vehicle build with `bridge.I` set to 1.1e-289 (a deck with next to no bending
//! stiffness), stepped by the default time rule.
//!
//! 1. The exact step of a mode of zero frequency was NaN: its coefficients divided by ω²
//!    (0 for an eigenvalue clamped at zero; (1 − cos ωh)/ω² is 0/0), so the first step
//!    diverged. The coefficients are now the exponential of the mode's augmented state matrix,
//!    which holds at every frequency (`crates/physics/src/modal_exact.rs` has the unit tests).
//! 2. The diverged instance's FMU state, serialized, was then refused by a second instance of
//!    the same build ("the state holds non-finite numbers"), so a state taken in the error
//!    phase could not be restored for reading. A state taken in the error phase is now
//!    restored as it was taken, NaNs and all; stepping from it stays refused by the phase.
#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
mod fmi_support;

use fmi_support::*;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;
use vehicle_bridge::model::fmu_state::Snapshot;
use vehicle_bridge::model::variables::Vr;

/// The deck of example 2 with the bending stiffness of the fuzzed build.
const FUZZED_I: f64 = 1.1e-289;

#[test]
fn a_deck_without_bending_stiffness_steps_exactly() {
    let f = Fmu::in_init("flexible");
    f.ok(f.set_real("bridge.I", FUZZED_I));
    f.ok(f.exit_init());
    let mut t = 0.0;
    for _ in 0..20 {
        f.ok(f.step(t, 1e-3));
        t += 1e-3;
    }
    let w = f.real("sensor[1].w");
    assert!(w.is_finite(), "sensor[1].w = {w}");
}

const SEED: &[u8] = include_bytes!("../fuzz/seeds/deserialize_state/dense_overflow.bin");

/// An instance whose step diverged (the forged state of the dense_overflow seed).
fn diverged(name: &str) -> Fmu {
    let snap = Snapshot::deserialize(SEED, &vehicle_bridge::model::guid()).unwrap();
    let f = Fmu::new(name);
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: SEED is a valid buffer of its length; state is an out-parameter.
    f.ok(unsafe { fmi2DeSerializeFMUstate(f.c, SEED.as_ptr().cast(), SEED.len(), &mut state) });
    // SAFETY: state came from this instance.
    f.ok(unsafe { fmi2SetFMUstate(f.c, state) });
    // SAFETY: a state of this instance, freed once.
    f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut state) });
    let mut t = 0.0;
    // SAFETY: live instance, one-element out-parameter.
    f.ok(unsafe { fmi2GetRealStatus(f.c, fmi2LastSuccessfulTime, &mut t) });
    let status = f.step(t, fuzz_step(snap.values.real(Vr::SolverDt)));
    assert_eq!(status, fmi2Status::fmi2Error);
    assert!(f.last_error().contains("diverged"), "{}", f.last_error());
    f
}

#[test]
fn the_state_of_a_diverged_step_restores_as_it_was_taken() {
    let a = diverged("diverged");
    let bytes = a.serialize_current();
    let snap = Snapshot::deserialize(&bytes, &vehicle_bridge::model::guid()).unwrap();
    let physics = snap.physics.as_ref().expect("a state with physics");
    assert!(
        !physics.is_finite(),
        "the diverged step left a finite state: this test no longer covers the non-finite case"
    );

    let b = Fmu::new("reader");
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: bytes is a valid buffer of its length; state is an out-parameter.
    b.ok(unsafe { fmi2DeSerializeFMUstate(b.c, bytes.as_ptr().cast(), bytes.len(), &mut state) });
    // SAFETY: state came from this instance.
    b.ok(unsafe { fmi2SetFMUstate(b.c, state) });
    assert_eq!(
        b.output_bits(),
        a.output_bits(),
        "the outputs as they were read"
    );
    // The error phase came with it: no step from a diverged state.
    assert_eq!(b.step(0.0, 1e-3), fmi2Status::fmi2Error);
    assert!(
        b.last_error().contains("not allowed in state error"),
        "{}",
        b.last_error()
    );
    // A reset leaves the error phase for a fresh start.
    // SAFETY: live instance.
    b.ok(unsafe { fmi2Reset(b.c) });
    // SAFETY: a state of this instance, freed once.
    b.ok(unsafe { fmi2FreeFMUstate(b.c, &mut state) });
}

#[test]
fn a_non_finite_state_outside_the_error_phase_is_still_refused() {
    let a = diverged("diverged");
    let mut bytes = a.serialize_current();
    // The same payload relabelled stepComplete (code 3) with a repaired checksum.
    let code = STATE_HEADER;
    assert_eq!(
        bytes[code], 8,
        "payload starts with the FMI state code (error)"
    );
    bytes[code] = 3;
    let bytes = with_valid_header(&bytes).unwrap();
    let b = Fmu::new("forged");
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: bytes is a valid buffer of its length; state is an out-parameter.
    let s = unsafe { fmi2DeSerializeFMUstate(b.c, bytes.as_ptr().cast(), bytes.len(), &mut state) };
    if s == fmi2Status::fmi2OK {
        // SAFETY: state came from this instance.
        let s = unsafe { fmi2SetFMUstate(b.c, state) };
        assert_eq!(s, fmi2Status::fmi2Error);
        // SAFETY: a state of this instance, freed once.
        b.ok(unsafe { fmi2FreeFMUstate(b.c, &mut state) });
    }
    assert!(b.last_error().contains("non-finite"), "{}", b.last_error());
}
