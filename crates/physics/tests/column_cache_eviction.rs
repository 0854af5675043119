//! The low-rank path's column cache under eviction: a run long enough that the cache (24
//! columns of the bridge's inverse effective matrix per wheel) must drop columns and solve
//! them again, against the monolithic path, which has no cache (it factorizes the whole
//! coupled matrix every step).
//!
//! Two paper vehicles cross example 2 meshed with 20 elements per span (2 m), the second
//! 110 m behind the first. The deck has 61 nodes of 3 DOFs; when the second vehicle reaches a
//! node, the first has used the columns of about 55 nodes since it left it, more than the 96
//! columns that four wheels keep, so the second vehicle's columns were evicted and must be
//! solved again: more column solves than the deck has DOFs is the proof that the cache evicted
//! and refilled.
use vbi_physics::{AccelerationInput, Simulation, SimulationConfig, SolvePath};

/// Example 2 with a second paper vehicle starting at `x0` (its front axle; m).
fn two_vehicles(x0: f64) -> SimulationConfig {
    let mut config = SimulationConfig::paper_example2();
    config.bridge.elements_per_span = 20;
    let mut second = config.vehicles[0].clone();
    second.x0 = x0;
    config.vehicles.push(second);
    config
}

/// Every bridge DOF, vehicle DOF and contact force after each step.
fn run(config: SimulationConfig, steps: usize) -> (Simulation, Vec<Vec<f64>>) {
    let mut sim = Simulation::new(config).unwrap();
    let inputs = vec![AccelerationInput::held(0.0); sim.vehicles().len()];
    let mut history = Vec::with_capacity(steps);
    for _ in 0..steps {
        sim.step(1e-3, &inputs).unwrap();
        let state = sim.state();
        let mut row = state.bridge.d.clone();
        for v in &state.vehicles {
            row.extend_from_slice(&v.dofs.d);
        }
        row.extend(state.contacts.iter().map(|c| c.force));
        history.push(row);
    }
    (sim, history)
}

#[test]
fn evicting_column_cache_matches_the_monolithic_path() {
    let x0 = -110.0;
    let config = two_vehicles(x0);
    let deck = config.bridge.deck_length();
    let rear = config.vehicles[1].length();
    // Until the second vehicle's rear axle has left the deck (30 m/s, a0 = 0), plus 0.1 s.
    let steps = (((deck + rear - x0) / config.vehicles[1].v0 + 0.1) / 1e-3).round() as usize;
    let (low_rank, a) = run(config.clone(), steps);
    let (_, b) = run(
        SimulationConfig {
            solve_path: SolvePath::Monolithic,
            ..config.clone()
        },
        steps,
    );

    let deck_nodes = config.bridge.n_spans * config.bridge.elements_per_span + 1;
    let deck_dofs = 3 * deck_nodes as u64;
    let counters = low_rank.counters();
    eprintln!("{steps} steps, {deck_dofs} deck DOFs, counters {counters:?}");
    assert_eq!(counters.numeric_factorizations, 1, "{counters:?}");
    assert!(
        counters.column_solves > deck_dofs,
        "{} column solves for {deck_dofs} deck DOFs: no column was evicted and solved again",
        counters.column_solves
    );

    // Round-off: the low-rank correction is exact algebra (the Schur complement on the contact
    // DOFs), so the paths differ by rounding only; solve_paths.rs asks the same 1e-10 of each
    // channel's peak on shorter runs without re-solved columns.
    let mut worst = 0.0_f64;
    for c in 0..a[0].len() {
        let peak = a.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
        let diff = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x[c] - y[c]).abs())
            .fold(0.0, f64::max);
        worst = worst.max(if peak > 0.0 { diff / peak } else { diff });
    }
    assert!(
        worst < 1e-10,
        "largest per-channel relative difference {worst:e}"
    );
}
