//! deserialize_state target, 2026-12-21 (the second one-hour run, after about 22 minutes): a
//! state in phase Instantiated whose two-axle vehicle is 20 km long (vehicle.D1 = 2e4 m) on a
//! random road (road.Gd = 5.3e-312 m³, nMax = 10 cycle/m), with a pier 8.4e-308 m high
//! (fuzz/seeds/deserialize_state/long_road.bin holds it with its repaired header). Reading an
//! output builds the simulation, and the FMU first synthesizes the road it was asked for,
//! behind the vehicle's last axle to past the deck: 1.6e6 samples of 1000 harmonics, 42 s
//! natively, before the pier's stiffness is refused. Legitimate work, not a hang; but the
//! targets' bound on the road (`MAX_ROAD_SAMPLES`) did not count the vehicle's length (the
//! parameters target estimated the deck plus 250 m: 3.0e4 samples here) and the
//! deserialize_state target had no road bound at all. All three targets now use
//! `fmi_support::road_samples`, the FMU's own extent (`road` in src/model/params.rs).
//!
//! This test keeps both halves: the FMU accepts and restores the state (it has no physics yet,
//! so nothing is built), and the bound counts the vehicle's length, so the target does not ask
//! for the 42 s build.
#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
mod fmi_support;

use fmi_support::*;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;
use vehicle_bridge::model::fmu_state::Snapshot;
use vehicle_bridge::model::variables::Vr;

const SEED: &[u8] = include_bytes!("../fuzz/seeds/deserialize_state/long_road.bin");

#[test]
fn a_long_vehicle_on_a_random_road_is_restored_and_counted_by_the_bound() {
    assert_eq!(with_valid_header(SEED).unwrap(), SEED);
    let snap = Snapshot::deserialize(SEED, &vehicle_bridge::model::guid()).unwrap();
    let real = |vr| snap.values.real(vr);
    assert_eq!(real(Vr::VehicleD1), 2e4);
    assert!(real(Vr::RoadGd) > 0.0 && snap.physics.is_none());

    let deck = f64::from(snap.values.integer(Vr::BridgeNSpans)) * real(Vr::BridgeSpanLength);
    let length = real(Vr::VehicleD1) + real(Vr::VehicleD2);
    let samples = road_samples(
        real(Vr::RoadGd),
        real(Vr::RoadNMax),
        deck,
        &[(real(Vr::VehicleX0), length)],
    );
    // 10 m + 20,007 m of vehicle + 120 m of deck + 200 m, 80 samples per metre.
    assert!((samples - 20_337.0 * 80.0).abs() < 1e3, "{samples}");
    assert!(samples > MAX_ROAD_SAMPLES);
    let without_the_vehicle = road_samples(real(Vr::RoadGd), real(Vr::RoadNMax), deck, &[]);
    assert!(
        without_the_vehicle < MAX_ROAD_SAMPLES,
        "{without_the_vehicle}"
    );

    let f = Fmu::new("regression_long_road");
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: SEED is a valid buffer of its length; state is an out-parameter.
    f.ok(unsafe { fmi2DeSerializeFMUstate(f.c, SEED.as_ptr().cast(), SEED.len(), &mut state) });
    // SAFETY: state came from this instance; restoring a state without physics builds nothing.
    f.ok(unsafe { fmi2SetFMUstate(f.c, state) });
    // SAFETY: a state of this instance, freed once.
    f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut state) });
}
