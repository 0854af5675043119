//! deserialize_state target, 2026-12-21 (CI's 45 s run of the dense bridge solve): a state of
//! example 2 after 20 steps, with a bridge velocity or acceleration forged to 6.7e305
//! (fuzz/seeds/deserialize_state/dense_overflow.bin holds it with its repaired header).
//! Before the dense bridge solve, the step's product `M·p` overflowed and the step was refused
//! as non-finite; the dense path forms `A_b⁻¹ M·p` directly, which does not overflow, so the
//! step returned fmi2OK with `pier[1].V` and `pier[1].M` infinite. A step now refuses a state
//! with a displacement above `MAX_DISPLACEMENT` (1e100) as a diverged solution.
#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
mod fmi_support;

use fmi_support::*;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;
use vehicle_bridge::model::fmu_state::Snapshot;
use vehicle_bridge::model::variables::Vr;

const SEED: &[u8] = include_bytes!("../fuzz/seeds/deserialize_state/dense_overflow.bin");

#[test]
fn a_restored_state_with_absurd_displacements_is_refused_at_the_step() {
    assert_eq!(with_valid_header(SEED).unwrap(), SEED);
    let snap = Snapshot::deserialize(SEED, &vehicle_bridge::model::guid()).unwrap();
    let physics = snap.physics.as_ref().expect("a state with physics");
    let b = &physics.bridge;
    let largest =
        b.d.iter()
            .chain(&b.v)
            .chain(&b.a)
            .fold(0.0_f64, |m, x| m.max(x.abs()));
    assert!(largest > 1e100, "{largest:e}");

    let f = Fmu::new("regression_dense_overflow");
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: SEED is a valid buffer of its length; state is an out-parameter.
    f.ok(unsafe { fmi2DeSerializeFMUstate(f.c, SEED.as_ptr().cast(), SEED.len(), &mut state) });
    // SAFETY: state came from this instance.
    f.ok(unsafe { fmi2SetFMUstate(f.c, state) });
    let mut t = 0.0;
    // SAFETY: live instance, one-element out-parameter.
    f.ok(unsafe { fmi2GetRealStatus(f.c, fmi2LastSuccessfulTime, &mut t) });
    let status = f.step(t, fuzz_step(snap.values.real(Vr::SolverDt)));
    assert_eq!(status, fmi2Status::fmi2Error);
    assert!(f.last_error().contains("diverged"), "{}", f.last_error());
    // SAFETY: a state of this instance, freed once.
    f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut state) });
}
