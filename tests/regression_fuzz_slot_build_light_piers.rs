//! slot_build target, 2026-12-21 (CI's 45 s run; fuzz/seeds/slot_build/light_piers.bin): a
//! three-vehicle build with `pier.massPerLength` set to 1.17e-307 (piers of next to no mass),
//! stepped by the default time rule.
//!
//! The dense eigensolve of such a bridge is accurate to about 1e-14 of its highest eigenvalue
//! (the piers' axial modes, which grow without bound as their mass goes to zero), so the shapes and frequencies of the
//! lowest modes were lost: NaN at this mass, so that the initial accelerations were NaN and the
//! FMU state of the initialized instance was refused by a second instance ("the state holds
//! non-finite numbers"); garbage at 1e-9 kg/m (deck w at sensor 1 after 1 s: -0.331 m against
//! -0.0127 m by Newmark's rule on the same mesh); 0.6 % off at 1e-6 kg/m. Every mode is now
//! checked against its Rayleigh quotient (`ModalBasis::check_accuracy`): "auto" steps a bridge
//! whose modes miss the check by Newmark's rule, and "exact" is refused naming the bridge's
//! parameters.
#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
mod fmi_support;

use fmi_support::*;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;

/// The pier mass of the fuzzed build (kg/m), 1.17e-307, by its bits.
const FUZZED_PIER_MASS: f64 = f64::from_bits(0x0035_007a_0000_2d2d);

/// Example 2 with piers of `mass` kg/m by `rule`, after one 1 s step: (sensor 1's w, the
/// output bits), or the initialization's error message.
fn run(mass: f64, rule: &str) -> Result<(f64, Vec<u64>), String> {
    let f = Fmu::in_init("light");
    f.ok(f.set_real("pier.massPerLength", mass));
    f.ok(f.set_string("solver.modalIntegration", rule));
    if f.exit_init() != fmi2Status::fmi2OK {
        return Err(f.last_error());
    }
    f.ok(f.step(0.0, 1.0));
    Ok((f.real("sensor[1].w"), f.output_bits()))
}

#[test]
fn auto_steps_light_piers_by_newmarks_rule() {
    for mass in [FUZZED_PIER_MASS, 1e-9, 1e-3] {
        let (w, auto) = run(mass, "auto").unwrap();
        let (_, newmark) = run(mass, "newmark").unwrap();
        assert_eq!(
            auto, newmark,
            "pier mass {mass:e}: auto is not Newmark's rule"
        );
        // Newmark's rule on this mesh, whatever the pier mass below 1 kg/m (the piers' inertia
        // is negligible beside the deck's 4000 kg/m): -0.01266 m.
        assert!((w + 0.01266).abs() < 1e-5, "pier mass {mass:e}: w = {w}");
    }
}

#[test]
fn exact_is_refused_for_modes_beyond_double_precision() {
    for mass in [FUZZED_PIER_MASS, 1e-9, 1e-3] {
        let message = run(mass, "exact").unwrap_err();
        assert!(
            message.contains("modes cannot be computed accurately")
                && message.contains("pier.massPerLength"),
            "pier mass {mass:e}: {message}"
        );
    }
}

#[test]
fn piers_of_a_kilogram_per_metre_keep_the_exact_rule() {
    // Their first mode's eigenvalue is right to 8e-9 of itself: the modes are at hand.
    let (_, auto) = run(1.0, "auto").unwrap();
    let (_, exact) = run(1.0, "exact").unwrap();
    assert_eq!(auto, exact);
}

#[test]
fn the_initialized_state_restores_in_another_instance() {
    let a = Fmu::in_init("light");
    a.ok(a.set_real("pier.massPerLength", FUZZED_PIER_MASS));
    a.ok(a.exit_init());
    let bytes = a.serialize_current();
    let b = Fmu::new("reader");
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: bytes is a valid buffer of its length; state is an out-parameter.
    b.ok(unsafe { fmi2DeSerializeFMUstate(b.c, bytes.as_ptr().cast(), bytes.len(), &mut state) });
    // SAFETY: state came from this instance.
    b.ok(unsafe { fmi2SetFMUstate(b.c, state) });
    assert_eq!(b.output_bits(), a.output_bits());
    a.ok(a.step(0.0, 1e-2));
    b.ok(b.step(0.0, 1e-2));
    assert_eq!(b.output_bits(), a.output_bits());
    // SAFETY: a state of this instance, freed once.
    b.ok(unsafe { fmi2FreeFMUstate(b.c, &mut state) });
}
