//! deserialize_state target, 2026-12-19 (a 15-minute run): the fuzzer's "repaired" pass made a
//! state (3,155 bytes; fuzz/seeds/deserialize_state/slow_dt.bin holds it with the header the
//! target's repair gives it) whose `solver.dt` is
//! 1.52587890625e-8 s, inside the allowed range (>= 1e-8 s). The FMU restored it correctly,
//! but the target's 1 ms step then took 65,536 Newmark substeps (24 s under the fuzzing
//! build), which libFuzzer's 30 s rule reported as a hang and which ended the run. Not a
//! defect of the FMU: the targets now step `fuzz_step(dt)` (at most 64 substeps). This test
//! keeps both halves: the state is accepted with its tiny dt, and the bounded step runs. The
//! fuzzer also forged a bridge displacement of 1.8e260 m into it: since the step refuses a
//! displacement above `MAX_DISPLACEMENT` (1e100, see
//! regression_fuzz_deserialize_state_dense_overflow.rs), the first step ends with fmi2Error
//! "the solution diverged" instead of giving outputs that were finite by luck.
#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
mod fmi_support;

use fmi_support::*;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;
use vehicle_bridge::model::fmu_state::Snapshot;
use vehicle_bridge::model::variables::Vr;

/// The state as the target restores it (its header repaired).
const SEED: &[u8] = include_bytes!("../fuzz/seeds/deserialize_state/slow_dt.bin");

#[test]
fn a_state_with_a_tiny_dt_is_restored_and_stepped_in_bounded_substeps() {
    assert_eq!(
        with_valid_header(SEED).unwrap(),
        SEED,
        "the seed's header is the repaired one"
    );
    let state_bytes = SEED;
    let snap = Snapshot::deserialize(state_bytes, &vehicle_bridge::model::guid()).unwrap();
    let dt = snap.values.real(Vr::SolverDt);
    assert_eq!(dt, 1.52587890625e-8);
    let h = fuzz_step(dt);
    assert_eq!(h, FUZZ_SUBSTEPS * dt);

    let f = Fmu::new("regression_slow_dt");
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: state_bytes is a valid buffer of its length; state is an out-parameter.
    f.ok(unsafe {
        fmi2DeSerializeFMUstate(
            f.c,
            state_bytes.as_ptr().cast(),
            state_bytes.len(),
            &mut state,
        )
    });
    // SAFETY: state came from this instance.
    f.ok(unsafe { fmi2SetFMUstate(f.c, state) });
    let largest = snap.physics.as_ref().map_or(0.0, |p| {
        p.bridge.d.iter().fold(0.0_f64, |m, d| m.max(d.abs()))
    });
    assert!(largest > 1e260, "{largest:e}");
    assert_eq!(f.step(snap.time, h), fmi2Status::fmi2Error);
    assert!(f.last_error().contains("diverged"), "{}", f.last_error());
    // SAFETY: a state of this instance, freed once.
    f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut state) });
}
