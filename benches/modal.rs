//! Modal reduction of the bridge (`solver.bridge = "modal"`) against the full finite-element
//! bridge: accuracy and cost per step against the number of modes kept.
//!
//! ```text
//! cargo bench --bench modal                  # example 2 and the 30-span viaduct
//! cargo bench --bench modal -- --quick       # a smoke run (seconds)
//! cargo bench --bench modal -- --spans 300   # also 300 spans: N/2 and N modes, and the most
//!                                            # that the eigensolve's work limit allows
//! ```
//!
//! Each case runs the same vehicle on the finite-element bridge and on modal bridges of a
//! growing number of modes. Accuracy: the largest difference over the run of the deck's
//! vertical displacement at the midspans the vehicle crosses (relative to the largest peak of
//! those channels) and of the base shear of every pier (relative to the largest pier peak), the
//! finite-element run as the reference; both pointwise (every 1 ms) and through a 20 ms centred
//! moving average (the finite-element results carry modes above 100 Hz that 1 ms does not
//! resolve and the modal bridge leaves out, see docs/model.md). Cost: the construction (the
//! eigensolve included), the time per step to read what the default FMU reads (deck w at
//! the three midspans and the first four piers' base shear, the modal bridge's static
//! correction included; after the first step, whose reads solve the rows of K⁻¹ that the
//! correction needs, timed on its own) and the best per-step time of alternated runs,
//! finite-element, modal and modal with its resolved modes stepped exactly
//! (`solver.modalIntegration = "exact"`), in the same process.
use std::time::Instant;

use vbi_physics::damping::{modes_work, MODES_WORK_LIMIT};
use vbi_physics::{
    AccelerationInput, BridgeConfig, BridgeModel, ModeIntegration, ModeSelection, Simulation,
    SimulationConfig,
};

/// One case: the bridge, the vehicle's start, the braking, the run length and the modes.
struct Case {
    name: String,
    config: SimulationConfig,
    steps: usize,
    /// The spans the vehicle crosses, from the first: their midspans are the deck channels.
    spans_crossed: usize,
    modes: Vec<usize>,
}

/// A run and what it gave.
struct Run {
    sim: Simulation,
    /// Per step, the deck w channels and the pier shears.
    deck: Vec<Vec<f64>>,
    piers: Vec<Vec<f64>>,
    /// The construction (s).
    build: f64,
    /// Reading the timed channels (µs per step, after the first step).
    reads: f64,
    /// The first read (s): a modal bridge solves the rows of K⁻¹ its static correction needs.
    first_read: f64,
}

/// The piers whose base forces the default FMU outputs (`pier[1..4]`).
const FMU_PIERS: usize = 4;

/// Runs `steps` steps, reading deck w at the midspans of the first `spans` spans (those the
/// vehicle crosses) and every pier's base shear after each; the reads of the deck and of the
/// first [`FMU_PIERS`] piers are timed.
fn run(config: &SimulationConfig, steps: usize, spans: usize) -> Run {
    let t0 = Instant::now();
    let mut sim = Simulation::new(config.clone()).expect("build");
    let build = t0.elapsed().as_secs_f64();
    let inputs = [AccelerationInput::held(-2.0)];
    let span = config.bridge.span_length;
    let (mut deck, mut piers) = (Vec::new(), Vec::new());
    let mut reading = 0.0;
    let mut first_read = 0.0;
    for step in 0..steps {
        sim.step(config.dt, &inputs).expect("step");
        // Timed: what the default FMU reads (deck sensors and the first piers' bases).
        let t = Instant::now();
        deck.push(
            (0..spans)
                .map(|k| sim.deck(span * (k as f64 + 0.5)).w.d)
                .collect(),
        );
        let mut shears: Vec<f64> = (0..sim.pier_count().min(FMU_PIERS))
            .map(|k| sim.pier_base(k).shear)
            .collect();
        if step == 0 {
            first_read = t.elapsed().as_secs_f64();
        } else {
            reading += t.elapsed().as_secs_f64();
        }
        shears.extend((FMU_PIERS..sim.pier_count()).map(|k| sim.pier_base(k).shear));
        piers.push(shears);
    }
    Run {
        sim,
        deck,
        piers,
        build,
        reads: reading * 1e6 / (steps - 1) as f64,
        first_read,
    }
}

/// The best time per step (µs) of `steps` steps without reading outputs.
/// The time per step (µs) of `steps` steps from the start, without reading outputs (the
/// simulation is reset first: built once, its eigensolve is not timed again).
fn step_time(sim: &mut Simulation, steps: usize) -> f64 {
    sim.reset();
    let inputs = [AccelerationInput::held(-2.0)];
    let dt = sim.config().dt;
    let t = Instant::now();
    for _ in 0..steps {
        sim.step(dt, &inputs).expect("step");
    }
    t.elapsed().as_secs_f64() * 1e6 / steps as f64
}

/// The 20 ms centred moving average of every channel (steps of 1 ms), where the window fits
/// in the run (the first and last 10 ms have none).
fn averaged(history: &[Vec<f64>]) -> Vec<Vec<f64>> {
    history
        .windows(21)
        .map(|window| {
            (0..window[0].len())
                .map(|c| window.iter().map(|r| r[c]).sum::<f64>() / 21.0)
                .collect()
        })
        .collect()
}

/// The largest difference over all channels and steps, relative to the largest peak.
fn error(reference: &[Vec<f64>], other: &[Vec<f64>]) -> f64 {
    let peak = reference
        .iter()
        .flatten()
        .fold(0.0_f64, |m, x| m.max(x.abs()));
    let diff = reference
        .iter()
        .flatten()
        .zip(other.iter().flatten())
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    diff / peak
}

fn viaduct(spans: usize, steps: usize, modes: Vec<usize>) -> Case {
    let mut config = SimulationConfig::paper_example2();
    config.bridge = BridgeConfig {
        n_spans: spans,
        elements_per_span: 20,
        elements_per_pier: 4,
        ..BridgeConfig::paper_example2()
    };
    // The vehicle starts with both axles on the deck, one span in.
    config.vehicles[0].x0 = 40.0;
    Case {
        name: format!("{spans}-span viaduct"),
        config,
        steps,
        // From x0 = 40 m, 30 m/s braking at 2 m/s²: at most 60 m in 2 s.
        spans_crossed: 3,
        modes,
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let quick = args.iter().any(|a| a == "--quick")
        || std::env::var("VB_BENCH_QUICK").is_ok_and(|v| !v.is_empty() && v != "0");
    let extra_spans: Option<usize> = args
        .iter()
        .position(|a| a == "--spans")
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse().ok());
    let rounds = if quick { 1 } else { 5 };
    let mut cases = vec![Case {
        name: "example 2".into(),
        config: SimulationConfig::paper_example2(),
        steps: if quick { 1000 } else { 5000 },
        spans_crossed: 3,
        modes: if quick {
            vec![6, 24]
        } else {
            vec![3, 6, 12, 24, 48, 93]
        },
    }];
    if quick {
        cases.push(viaduct(10, 500, vec![20]));
    } else {
        cases.push(viaduct(30, 2000, vec![30, 60, 120, 240]));
    }
    if let Some(spans) = extra_spans {
        // Half a mode and one mode per span, and the most the work limit allows.
        cases.push(viaduct(spans, 1000, vec![spans / 2, spans, usize::MAX]));
    }
    println!(
        "# modal: {} mode; a0 = -2 m/s² from 30 m/s, dt = 1 ms; best of {rounds} alternated runs",
        if quick { "quick" } else { "full" }
    );
    for case in &cases {
        let Run {
            sim: mut fe_sim,
            deck,
            piers,
            build,
            reads: fe_reads,
            ..
        } = run(&case.config, case.steps, case.spans_crossed);
        let dofs = fe_sim.mesh().n_free;
        println!();
        println!(
            "{} ({dofs} DOFs, {} steps): finite-element build {:.3} s",
            case.name, case.steps, build
        );
        println!("| modes | f_max (Hz) | build s | deck w | deck w, 20 ms | pier shear | pier shear, 20 ms | µs/step | exact µs/step | FE µs/step | FE/modal | reads µs (FE {fe_reads:.2}) | first read s |");
        println!("|------:|-----------:|--------:|-------:|--------------:|-----------:|------------------:|--------:|--------------:|-----------:|---------:|---------:|-------------:|");
        for &modes in &case.modes {
            let modes = if modes == usize::MAX {
                (1..=dofs)
                    .take_while(|&m| modes_work(dofs, m) <= MODES_WORK_LIMIT)
                    .last()
                    .unwrap_or(1)
            } else {
                modes
            };
            if modes_work(dofs, modes) > MODES_WORK_LIMIT {
                println!("| {modes:>5} | refused: the eigensolve's work limit (DOFs × (2 × modes)² > 3e10) |");
                continue;
            }
            let config = SimulationConfig {
                bridge_model: BridgeModel::Modal(ModeSelection::Count(modes)),
                ..case.config.clone()
            };
            let Run {
                sim: mut modal_sim,
                deck: deck_m,
                piers: piers_m,
                build: build_m,
                reads,
                first_read,
            } = run(&config, case.steps, case.spans_crossed);
            let f_max = modal_sim.modal().map_or(0.0, |b| {
                b.omega[b.modes() - 1] / (2.0 * std::f64::consts::PI)
            });
            let mut exact_sim = Simulation::new(SimulationConfig {
                mode_integration: ModeIntegration::Exact,
                ..config.clone()
            })
            .expect("the modal case builds");
            let (mut fe, mut modal, mut exact) = (f64::MAX, f64::MAX, f64::MAX);
            for _ in 0..rounds {
                fe = fe.min(step_time(&mut fe_sim, case.steps));
                modal = modal.min(step_time(&mut modal_sim, case.steps));
                exact = exact.min(step_time(&mut exact_sim, case.steps));
            }
            let percent = |a: &[Vec<f64>], b: &[Vec<f64>]| 100.0 * error(a, b);
            println!(
                "| {modes:>5} | {f_max:>10.1} | {build_m:>7.3} | {:>5.2} % | {:>11.3} % | {:>8.1} % | {:>15.2} % | {modal:>7.2} | {exact:>13.2} | {fe:>10.2} | {:>7.1}× | {reads:>8.2} | {first_read:>12.3} |",
                percent(&deck, &deck_m),
                percent(&averaged(&deck), &averaged(&deck_m)),
                percent(&piers, &piers_m),
                percent(&averaged(&piers), &averaged(&piers_m)),
                fe / modal
            );
        }
    }
}
