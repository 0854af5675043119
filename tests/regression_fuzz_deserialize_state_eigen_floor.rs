//! deserialize_state target, 2026-12-21 (the one-hour run of `bash scripts/fuzz.sh 3600`, after
//! about 48 minutes): a state of example 2's bridge with 68 elements per pier and a damping
//! ratio of 7.3e-304 (fuzz/seeds/deserialize_state/eigen_floor.bin holds it with its repaired
//! header) took 20 s under the fuzzing build, over libFuzzer's 30 s on the loaded machine. The
//! cause was a defect of the FMU, not of the harness: with finely meshed piers the Rayleigh
//! damping's subspace iteration settles at round-off (about 1e-10 of the frequencies) and never
//! met its 1e-12 rule, so after 500 iterations (0.25 s natively) such a bridge was refused with
//! "eigen solve ... did not converge", for any damping ratio > 0. The parameters target's
//! one-hour run then timed out on 81 elements per pier (fuzz/seeds/parameters/fine_piers.bin),
//! where the values still jittered by more than a stopping rule at round-off allowed, and 140
//! elements per pier were refused natively. The cause was the projected stiffness Zᵀ K Z,
//! whose product with K cancels; it is now Bathe's Zᵀ (M X), and the values settle in 5
//! iterations up to 600 elements per pier (crates/physics/src/damping.rs; the frequencies are
//! checked against a dense solve in crates/physics/tests/verification_structure.rs).
//!
//! This test keeps both halves: the seed's state is refused for what is really wrong with it
//! (its physics has the DOFs of another mesh), and a user's bridge with 68 elements per pier
//! and 2 % damping initializes and steps.
#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
mod fmi_support;

use fmi_support::*;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;

const SEED: &[u8] = include_bytes!("../fuzz/seeds/deserialize_state/eigen_floor.bin");

#[test]
fn the_state_is_refused_for_its_mesh_not_for_the_eigen_solve() {
    assert_eq!(with_valid_header(SEED).unwrap(), SEED);
    let f = Fmu::new("regression_eigen_floor");
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: SEED is a valid buffer of its length; state is an out-parameter.
    f.ok(unsafe { fmi2DeSerializeFMUstate(f.c, SEED.as_ptr().cast(), SEED.len(), &mut state) });
    // SAFETY: state came from this instance.
    let status = unsafe { fmi2SetFMUstate(f.c, state) };
    assert_eq!(status, fmi2Status::fmi2Error);
    let message = f.last_error();
    assert!(message.contains("bridge DOFs"), "{message}");
    assert!(!message.contains("eigen"), "{message}");
    // SAFETY: a state of this instance, freed once.
    f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut state) });
}

#[test]
fn finely_meshed_piers_with_damping_initialize_and_step() {
    for elements in [68, 81, 140] {
        let f = Fmu::in_init("regression_eigen_floor_user");
        f.ok(f.set_integer("bridge.elementsPerPier", elements));
        f.ok(f.set_real("bridge.dampingRatio", 0.02));
        assert_eq!(
            f.exit_init(),
            fmi2Status::fmi2OK,
            "{elements}: {:?}",
            f.errors()
        );
        for k in 0..10 {
            f.ok(f.step(k as f64 * 1e-3, 1e-3));
        }
        assert!(f.real("sensor[2].w").is_finite());
    }
}

/// The same cause behind the limit docs/validation.md used to state: example 1 (one 40 m span
/// on 10 m piers) with axially very stiff deck and piers (A = 1e4 m²) and 2 % damping was
/// refused after 500 iterations; it initializes now.
#[test]
fn axially_very_stiff_sections_with_damping_initialize() {
    let f = Fmu::in_init("regression_eigen_floor_stiff");
    f.ok(f.set_integer("bridge.nSpans", 1));
    f.ok(f.set_real("bridge.pierHeight", 10.0));
    for (sensor, x) in [(1, 20.0), (2, 10.0), (3, 30.0), (4, 40.0)] {
        f.ok(f.set_real(&format!("sensor[{sensor}].x"), x));
    }
    f.ok(f.set_real("bridge.A", 1e4));
    f.ok(f.set_real("pier.A", 1e4));
    f.ok(f.set_real("bridge.dampingRatio", 0.02));
    assert_eq!(f.exit_init(), fmi2Status::fmi2OK, "{:?}", f.errors());
}
