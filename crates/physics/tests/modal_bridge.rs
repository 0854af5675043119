//! The modal bridge (`BridgeModel::Modal`) against the finite-element one: with every mode kept
//! it is the same model in other coordinates, so the runs agree to round-off; with fewer modes
//! the error falls as modes are added.
use vbi_physics::{
    AccelerationInput, BridgeModel, ModeSelection, Simulation, SimulationConfig, VehicleConfig,
};

/// Per step of 1 ms: the deck's w at each eighth of its length, the pier base shears, the
/// vehicle DOFs and the contact forces.
fn channels(config: SimulationConfig, steps: usize, a0: f64) -> Vec<Vec<f64>> {
    let mut sim = Simulation::new(config).unwrap();
    let inputs = vec![AccelerationInput::held(a0); sim.vehicles().len()];
    let length = sim.deck_length();
    (0..steps)
        .map(|_| {
            sim.step(1e-3, &inputs).unwrap();
            let mut row: Vec<f64> = (1..8)
                .map(|k| sim.deck(length * k as f64 / 8.0).w.d)
                .collect();
            row.extend((0..sim.pier_count()).map(|k| sim.pier_base(k).shear));
            for v in &sim.state().vehicles {
                row.extend_from_slice(&v.dofs.d);
            }
            row.extend(sim.state().contacts.iter().map(|c| c.force));
            row
        })
        .collect()
}

/// Per channel, the largest difference over the run relative to the channel's peak.
fn relative_differences(a: &[Vec<f64>], b: &[Vec<f64>]) -> Vec<f64> {
    (0..a[0].len())
        .map(|c| {
            let peak = a.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
            let diff = a
                .iter()
                .zip(b)
                .map(|(x, y)| (x[c] - y[c]).abs())
                .fold(0.0, f64::max);
            if peak > 0.0 {
                diff / peak
            } else {
                diff
            }
        })
        .collect()
}

fn modal(config: &SimulationConfig, modes: usize) -> SimulationConfig {
    SimulationConfig {
        bridge_model: BridgeModel::Modal(ModeSelection::Count(modes)),
        ..config.clone()
    }
}

#[test]
fn every_mode_kept_reproduces_the_finite_element_bridge() {
    // Example 2 braking at 5 m/s² from 30 m/s, over the deck and off it (2.5 s).
    let fe = SimulationConfig::paper_example2();
    let n = Simulation::new(fe.clone()).unwrap().mesh().n_free;
    let a = channels(fe.clone(), 2500, -5.0);
    let b = channels(modal(&fe, n), 2500, -5.0);
    // A change of coordinates: only round-off separates the two, and the bound is that of the
    // other exact solve paths against each other (tests/solve_paths.rs: 1e-10 of a channel's
    // peak; the sums of the mode products are sums in another order).
    let worst = relative_differences(&a, &b).into_iter().fold(0.0, f64::max);
    assert!(worst < 1e-10, "largest relative difference {worst:e}");
}

#[test]
fn the_error_falls_as_modes_are_added() {
    let fe = SimulationConfig::paper_example2();
    let a = channels(fe.clone(), 3000, 0.0);
    let deck_error = |modes: usize| {
        let b = channels(modal(&fe, modes), 3000, 0.0);
        relative_differences(&a, &b)[..7]
            .iter()
            .fold(0.0_f64, |m, &e| m.max(e))
    };
    let errors: Vec<f64> = [3, 12, 48].iter().map(|&m| deck_error(m)).collect();
    assert!(
        errors[0] > errors[1] && errors[1] > errors[2],
        "deck w error against modes 3, 12, 48: {errors:?}"
    );
    // The documented accuracy (docs/performance.md): 48 modes hold example 2's deck
    // deflection within 1 % of its peak.
    assert!(errors[2] < 0.01, "{errors:?}");
}

#[test]
fn a_modal_bridge_carries_several_vehicles() {
    let mut fe = SimulationConfig::paper_example2();
    let mut second = VehicleConfig::paper();
    second.x0 = -25.0;
    fe.vehicles.push(second);
    let n = Simulation::new(fe.clone()).unwrap().mesh().n_free;
    let a = channels(fe.clone(), 2000, -3.0);
    let b = channels(modal(&fe, n), 2000, -3.0);
    let worst = relative_differences(&a, &b).into_iter().fold(0.0, f64::max);
    assert!(worst < 1e-10, "largest relative difference {worst:e}");
}
