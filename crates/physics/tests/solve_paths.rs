//! The low-rank (factorize-once) path against the monolithic oracle that assembles and
//! factorizes the whole coupled matrix every step, and the factorization counter.
mod mixed_traffic;

use vbi_physics::{
    AccelerationInput, BridgeSolve, Simulation, SimulationConfig, SolvePath, VehicleConfig,
};

fn run(config: SimulationConfig, steps: usize, a0: f64) -> (Simulation, Vec<Vec<f64>>) {
    run_with(config, steps, &|_, inputs| {
        inputs.fill(AccelerationInput::held(a0))
    })
}

/// Steps of 1 ms with the inputs `schedule(t, inputs)` sets at each step's start t; per step
/// the bridge DOFs, every vehicle's DOFs and every contact force.
fn run_with(
    config: SimulationConfig,
    steps: usize,
    schedule: &dyn Fn(f64, &mut [AccelerationInput]),
) -> (Simulation, Vec<Vec<f64>>) {
    let mut sim = Simulation::new(config).unwrap();
    let mut history = Vec::new();
    let mut inputs = vec![AccelerationInput::default(); sim.vehicles().len()];
    for _ in 0..steps {
        schedule(sim.time(), &mut inputs);
        sim.step(1e-3, &inputs).unwrap();
        let mut row = sim.state().bridge.d.clone();
        for v in &sim.state().vehicles {
            row.extend_from_slice(&v.dofs.d);
        }
        row.extend(sim.state().contacts.iter().map(|c| c.force));
        history.push(row);
    }
    (sim, history)
}

/// The largest difference over the run of any channel, relative to its scale: a DOF's own peak,
/// and for a contact force (the last `forces` channels) the largest peak of all the contact
/// forces. A force's rounding comes from the coupled solve, whose errors scale with all the
/// loads on the road: a lightly loaded wheel beside heavy axles carries theirs.
fn max_relative_difference(a: &[Vec<f64>], b: &[Vec<f64>], forces: usize) -> f64 {
    let channels = a[0].len();
    let peak = |c: usize| a.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
    let force_scale = (channels - forces..channels).map(peak).fold(0.0, f64::max);
    (0..channels)
        .map(|c| {
            let scale = if c >= channels - forces {
                force_scale
            } else {
                peak(c)
            };
            let diff = a
                .iter()
                .zip(b)
                .map(|(x, y)| (x[c] - y[c]).abs())
                .fold(0.0, f64::max);
            if scale > 0.0 {
                diff / scale
            } else {
                diff
            }
        })
        .fold(0.0, f64::max)
}

#[test]
fn low_rank_and_monolithic_paths_agree_on_ex2_braking() {
    let mut config = SimulationConfig::paper_example2();
    config.vehicles[0].v0 = 40.0;
    let (fast, a) = run(config.clone(), 1500, -5.0);
    config.solve_path = SolvePath::Monolithic;
    let (_, b) = run(config, 1500, -5.0);
    let diff = max_relative_difference(&a, &b, fast.state().contacts.len());
    assert!(diff < 1e-10, "max per-channel relative difference {diff:e}");
    // One factorization for the whole fixed-dt run; columns only as wheels reach new nodes.
    assert_eq!(fast.counters().numeric_factorizations, 1);
    assert!(fast.counters().column_solves < 200, "{:?}", fast.counters());
}

#[test]
fn two_vehicles_agree_on_both_paths() {
    let mut config = SimulationConfig::paper_example2();
    let mut second = VehicleConfig::paper();
    second.x0 = -30.0;
    second.v0 = 25.0;
    config.vehicles.push(second);
    let (fast, a) = run(config.clone(), 1200, 2.0);
    config.solve_path = SolvePath::Monolithic;
    let (_, b) = run(config, 1200, 2.0);
    let diff = max_relative_difference(&a, &b, fast.state().contacts.len());
    assert!(diff < 1e-10, "max per-channel relative difference {diff:e}");
    assert_eq!(fast.counters().numeric_factorizations, 1);
}

#[test]
fn vehicles_of_every_kind_and_a_mixed_train_agree_on_both_paths() {
    let mut config = SimulationConfig::paper_example2();
    config.vehicles = mixed_traffic::fleet();
    let (fast, a) = run_with(config.clone(), 4000, &mixed_traffic::inputs);
    config.solve_path = SolvePath::Monolithic;
    let (_, b) = run_with(config, 4000, &mixed_traffic::inputs);
    let diff = max_relative_difference(&a, &b, fast.state().contacts.len());
    println!("mixed traffic: max per-channel relative difference {diff:e}");
    assert!(diff < 1e-10, "max per-channel relative difference {diff:e}");
    assert_eq!(fast.counters().numeric_factorizations, 1);
    // The schedule did what it says: the moving force stands on the deck, the others roll.
    let stopped = fast.vehicle(2).motion();
    assert_eq!(stopped.v, 0.0);
    assert!((stopped.d - (30.0 + 15.0 * 15.0 / 8.0)).abs() < 1e-9);
    assert!(
        fast.vehicle(3).motion().d > 0.0,
        "the train entered the deck"
    );
}

#[test]
fn dense_and_sparse_bridge_solves_agree_on_the_paper_vehicle() {
    // Braking, accelerating and the paper's top speed on example 2 (93 DOFs, which `Auto`
    // solves densely): the two bridge solves are the same algebra summed in another order.
    for (v0, a0) in [(30.0, -5.0), (20.0, 2.0), (40.0, -3.0)] {
        let mut config = SimulationConfig::paper_example2();
        config.vehicles[0].v0 = v0;
        config.bridge_solve = BridgeSolve::Sparse;
        let (sparse, a) = run(config.clone(), 5000, a0);
        config.bridge_solve = BridgeSolve::Dense;
        let (dense, b) = run(config, 5000, a0);
        let diff = max_relative_difference(&a, &b, dense.state().contacts.len());
        assert!(diff < 1e-10, "v0 = {v0}, a0 = {a0}: {diff:e}");
        assert_eq!(
            sparse.counters().column_solves,
            dense.counters().column_solves
        );
    }
}
