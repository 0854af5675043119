//! Restoring a state: a finite one exactly, one left by a failed step only for reading.
use vbi_physics::{AccelerationInput, PhysicsError, Simulation, SimulationConfig};

fn stepped() -> Simulation {
    let mut sim = Simulation::new(SimulationConfig::paper_example2()).unwrap();
    let input = [AccelerationInput {
        a0: -1.0,
        slope: 0.0,
    }];
    for _ in 0..10 {
        sim.step(1e-3, &input).unwrap();
    }
    sim
}

#[test]
fn a_state_with_a_nan_is_refused_by_restore_and_read_back_by_restore_failed() {
    let mut sim = stepped();
    let mut state = sim.state().clone();
    state.bridge.v[3] = f64::NAN;
    let err = sim.restore(&state).unwrap_err();
    assert!(matches!(err, PhysicsError::CorruptState { .. }), "{err}");
    assert!(sim.state().is_finite(), "a refused restore changes nothing");

    sim.restore_failed(&state).unwrap();
    assert!(sim.state().bridge.v[3].is_nan());
    assert_eq!(sim.state().bridge.d, state.bridge.d);
    // The NaN spreads through the next step, which the divergence check refuses.
    let input = [AccelerationInput {
        a0: -1.0,
        slope: 0.0,
    }];
    let err = sim.step(1e-3, &input).unwrap_err();
    assert!(matches!(err, PhysicsError::NonFinite { .. }), "{err}");
}

#[test]
fn restore_failed_still_checks_the_shape() {
    let mut sim = stepped();
    let mut state = sim.state().clone();
    state.bridge.d.pop();
    let err = sim.restore_failed(&state).unwrap_err();
    assert!(matches!(err, PhysicsError::StateMismatch { .. }), "{err}");
}
