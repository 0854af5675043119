//! Time per Newmark step of the finite-element vehicle–bridge scheme (Ju & Lin 2007), low-rank
//! (production) and monolithic (oracle) paths, on the paper's example 2 and on long viaducts.
//!
//! ```text
//! cargo bench --bench step_time                 # full run (about 30 s)
//! cargo bench --bench step_time -- --quick      # or VB_BENCH_QUICK=1: a smoke run (seconds)
//! cargo bench --bench step_time -- --filter 300 # only cases whose name contains "300"
//! cargo bench --bench step_time -- --path lowrank  # only one solve path (lowrank|monolithic)
//! cargo bench --bench step_time -- --filter dense   # the dense/sparse bridge-solve crossover
//! cargo bench --bench step_time -- --rule auto      # the FMU's default time rule (newmark|auto|exact)
//! ```
//! The cases are stepped by Newmark's rule unless `--rule` says otherwise (`auto` steps
//! example 2 in all its modes, the FMU's default; the viaducts keep Newmark's rule).
//!
//! No dependencies: a hand-written harness with `std::time::Instant`. Each case is built once
//! (construction = mesh, assembly, AMD ordering, factorization; timed separately), warmed up,
//! then timed over `runs` consecutive runs of `steps` steps each; the figure is the median run
//! divided by its steps. The vehicles brake at a0 = -2 m/s² from 30 m/s and are placed so
//! that every wheel stays on the deck for the whole measurement, crossing elements (2 m long
//! on the viaducts, 6.67 m on example 2) all along. Example 2 is instead timed as the whole
//! 5 s case (5,000 steps, front wheel entering at t = 0, a fresh simulation per run).
use std::hint::black_box;
use std::time::Instant;

use vbi_physics::mesh::W;
use vbi_physics::sparse::Cholesky;
use vbi_physics::vehicle::{trains, HslmA, RailCarParams, TrainParams};
use vbi_physics::{
    AccelerationInput, BridgeConfig, BridgeSolve, ModeIntegration, Simulation, SimulationConfig,
    SolvePath, VehicleConfig, VehicleKind,
};

const A0: f64 = -2.0;
const V0: f64 = 30.0;

/// What crosses the bridge in a case.
#[derive(Clone)]
enum Fleet {
    /// n of the paper's two-axle vehicles, one every 100 m from x = 50 m on a viaduct.
    Paper(usize),
    /// n AVE S-103 trains (eight rail cars, 32 axles each), fronts 400 m apart from 250 m.
    Trains(usize),
    /// n of the 32-axle HSLM-A1 intermediate coaches as moving forces, 400 m apart.
    Hslm(usize),
    /// One train of n AVE S-103 end cars (four axles each) at the series' coupling distance,
    /// front at 300 m: the 10-car / 40-axle train of issue 14.
    RailCars(usize),
}

impl Fleet {
    fn vehicles(&self, n_spans: usize) -> Vec<VehicleConfig> {
        let place = |k: usize, kind: VehicleKind, first: f64, spacing: f64| VehicleConfig {
            kind,
            x0: first + spacing * k as f64,
            v0: V0,
        };
        match *self {
            Fleet::Paper(n) => (0..n)
                .map(|k| VehicleConfig {
                    // Example 2: the paper's start (front wheel entering). Viaducts: one vehicle
                    // every 100 m from x = 50 m, both axles on the deck.
                    x0: if n_spans == 3 {
                        0.0
                    } else {
                        50.0 + 100.0 * k as f64
                    },
                    v0: V0,
                    ..VehicleConfig::paper()
                })
                .collect(),
            Fleet::Trains(n) => (0..n)
                .map(|k| place(k, VehicleKind::Train(trains::ave_s103()), 250.0, 400.0))
                .collect(),
            Fleet::Hslm(n) => {
                let a1 = HslmA::universal(1).expect("HSLM-A1").articulated_coaches();
                (0..n)
                    .map(|k| place(k, VehicleKind::MovingForce(a1.clone()), 400.0, 400.0))
                    .collect()
            }
            Fleet::RailCars(n) => {
                let car = RailCarParams::ave_s103();
                let gap = 2.0 * (trains::COUPLED_END_OVERHANG - car.lt);
                let cars = vec![VehicleKind::RailCar(car); n];
                let train = TrainParams::coupled(cars, &vec![gap; n - 1]);
                vec![place(0, VehicleKind::Train(train), 300.0, 0.0)]
            }
        }
    }

    fn label(&self) -> String {
        match *self {
            Fleet::Paper(n) => format!("{n} veh"),
            Fleet::Trains(n) => format!("{n} AVE S-103"),
            Fleet::Hslm(n) => format!("{n} HSLM-A1 c."),
            Fleet::RailCars(n) => format!("{n}-car train"),
        }
    }
}

#[derive(Clone)]
struct Case {
    name: String,
    n_spans: usize,
    elements_per_span: usize,
    fleet: Fleet,
    path: SolvePath,
    steps: usize,
    runs: usize,
    warmup: usize,
}

struct Outcome {
    name: String,
    path: SolvePath,
    n_spans: usize,
    n_vehicles: usize,
    axles: usize,
    dofs: usize,
    build_ms: f64,
    us_per_step: f64,
    min_us: f64,
    max_us: f64,
    steps: usize,
    runs: usize,
    column_solves_per_step: f64,
    factorizations_per_step: f64,
}

fn config(
    n_spans: usize,
    elements_per_span: usize,
    fleet: &Fleet,
    path: SolvePath,
) -> SimulationConfig {
    let mut cfg = SimulationConfig::paper_example2();
    if n_spans != 3 || elements_per_span != 6 {
        cfg.bridge = BridgeConfig {
            n_spans,
            elements_per_span,
            elements_per_pier: 4,
            span_length: 40.0,
            pier_height: 15.0,
            ..BridgeConfig::paper_example2()
        };
    }
    cfg.solve_path = path;
    cfg.vehicles = fleet.vehicles(n_spans);
    cfg.mode_integration = *RULE.get().unwrap_or(&ModeIntegration::Newmark);
    cfg
}

/// The bridge's time rule of every case (`--rule`).
static RULE: std::sync::OnceLock<ModeIntegration> = std::sync::OnceLock::new();

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn run_steps(sim: &mut Simulation, inputs: &[AccelerationInput], steps: usize, dt: f64) {
    for _ in 0..steps {
        sim.step(dt, inputs).expect("step");
    }
    black_box(sim.state().bridge.d[0]);
}

/// Steady stepping on a long deck: one simulation, warm-up, then `runs` timed runs in a row.
fn bench_case(c: &Case) -> Outcome {
    let cfg = config(c.n_spans, c.elements_per_span, &c.fleet, c.path);
    let dt = cfg.dt;
    let deck = cfg.bridge.deck_length();
    let n_vehicles = cfg.vehicles.len();
    let lengths: Vec<f64> = cfg.vehicles.iter().map(VehicleConfig::length).collect();
    let t0 = Instant::now();
    let mut sim = Simulation::new(cfg).expect("build");
    let build_ms = t0.elapsed().as_secs_f64() * 1e3;
    let inputs = vec![AccelerationInput::held(A0); n_vehicles];
    run_steps(&mut sim, &inputs, c.warmup, dt);
    let before = sim.counters();
    let mut times = Vec::with_capacity(c.runs);
    for _ in 0..c.runs {
        let t = Instant::now();
        run_steps(&mut sim, &inputs, c.steps, dt);
        times.push(t.elapsed().as_secs_f64() * 1e6 / c.steps as f64);
    }
    let after = sim.counters();
    // Every rear wheel must still be on the deck (the measurement is of loaded steps).
    for (k, length) in lengths.iter().enumerate() {
        let x = sim.state().vehicles[k].motion.x;
        assert!(
            x - length >= 0.0 && x <= deck,
            "vehicle {k} left the deck (x = {x})"
        );
    }
    let total_steps = (after.steps - before.steps) as f64;
    let (min_us, max_us) = times
        .iter()
        .fold((f64::MAX, 0.0f64), |(lo, hi), &t| (lo.min(t), hi.max(t)));
    Outcome {
        name: c.name.clone(),
        path: c.path,
        n_spans: c.n_spans,
        n_vehicles,
        axles: sim.contacts().len() / 2,
        dofs: sim.mesh().n_free,
        build_ms,
        us_per_step: median(&mut times),
        min_us,
        max_us,
        steps: c.steps,
        runs: c.runs,
        column_solves_per_step: (after.column_solves - before.column_solves) as f64 / total_steps,
        factorizations_per_step: (after.numeric_factorizations - before.numeric_factorizations)
            as f64
            / total_steps,
    }
}

/// The paper's example 2, the whole 5 s case: a fresh simulation per run (build timed apart).
fn bench_ex2(path: SolvePath, runs: usize) -> (Outcome, f64) {
    let steps = 5000;
    let mut times = Vec::new();
    let mut builds = Vec::new();
    let mut totals_ms = Vec::new();
    let mut cols = 0.0;
    let mut facts = 0.0;
    let mut dofs = 0;
    let inputs = [AccelerationInput::held(A0)];
    for r in 0..runs + 1 {
        let cfg = config(3, 6, &Fleet::Paper(1), path);
        let dt = cfg.dt;
        let t0 = Instant::now();
        let mut sim = Simulation::new(cfg).expect("build");
        let build = t0.elapsed().as_secs_f64();
        let before = sim.counters();
        let t = Instant::now();
        run_steps(&mut sim, &inputs, steps, dt);
        let el = t.elapsed().as_secs_f64();
        let after = sim.counters();
        dofs = sim.mesh().n_free;
        if r == 0 {
            continue; // warm-up run
        }
        builds.push(build * 1e3);
        totals_ms.push(el * 1e3);
        times.push(el * 1e6 / steps as f64);
        cols = (after.column_solves - before.column_solves) as f64 / steps as f64;
        facts =
            (after.numeric_factorizations - before.numeric_factorizations) as f64 / steps as f64;
    }
    let (min_us, max_us) = times
        .iter()
        .fold((f64::MAX, 0.0f64), |(lo, hi), &t| (lo.min(t), hi.max(t)));
    (
        Outcome {
            name: "ex2 (5 s case)".into(),
            path,
            n_spans: 3,
            n_vehicles: 1,
            axles: 2,
            dofs,
            build_ms: median(&mut builds),
            us_per_step: median(&mut times),
            min_us,
            max_us,
            steps,
            runs,
            column_solves_per_step: cols,
            factorizations_per_step: facts,
        },
        median(&mut totals_ms),
    )
}

fn path_name(p: SolvePath) -> &'static str {
    match p {
        SolvePath::LowRank => "LowRank",
        SolvePath::Monolithic => "Monolithic",
    }
}

fn fmt_time(us: f64) -> String {
    if us >= 1e4 {
        format!("{:.1} ms", us / 1e3)
    } else if us >= 1e3 {
        format!("{:.3} ms", us / 1e3)
    } else if us >= 10.0 {
        format!("{:.1} µs", us)
    } else {
        format!("{:.2} µs", us)
    }
}

fn print_row(o: &Outcome) {
    println!(
        "| {:<22} | {:<10} | {:>6} | {:>3} | {:>5} | {:>12} | {:>21} | {:>9} | {:>6.3} | {:>5.2} | {:>9.2} |",
        o.name,
        path_name(o.path),
        o.dofs,
        o.n_vehicles,
        o.axles,
        fmt_time(o.us_per_step),
        format!("{} – {}", fmt_time(o.min_us), fmt_time(o.max_us)),
        format!("{}x{}", o.runs, o.steps),
        o.column_solves_per_step,
        o.factorizations_per_step,
        o.build_ms,
    );
}

/// Least-squares fit t = a + b·x; returns (a, b, r²).
fn fit(xs: &[f64], ys: &[f64]) -> (f64, f64, f64) {
    let n = xs.len() as f64;
    let mx = xs.iter().sum::<f64>() / n;
    let my = ys.iter().sum::<f64>() / n;
    let sxy: f64 = xs.iter().zip(ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    let syy: f64 = ys.iter().map(|y| (y - my) * (y - my)).sum();
    let b = sxy / sxx;
    let a = my - b * mx;
    (
        a,
        b,
        if syy > 0.0 {
            sxy * sxy / (sxx * syy)
        } else {
            1.0
        },
    )
}

/// Median time (µs) of `f` over `reps` repetitions, after a few warm-up calls.
fn time_op(reps: usize, mut f: impl FnMut()) -> f64 {
    for _ in 0..3 {
        f();
    }
    let mut t: Vec<f64> = (0..reps)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64() * 1e6
        })
        .collect();
    median(&mut t)
}

/// The phases of a low-rank step, rebuilt from the public pieces (bridge matrices, Cholesky)
/// and timed apart, for one vehicle (12 cached columns of A_b⁻¹ used per step).
fn phases(spans: usize, reps: usize) {
    let cfg = config(
        spans,
        if spans == 3 { 6 } else { 20 },
        &Fleet::Paper(1),
        SolvePath::LowRank,
    );
    let co = cfg.newmark.coefficients(cfg.dt);
    let sim = Simulation::new(cfg).expect("build");
    let n = sim.mesh().n_free;
    let bm = sim.bridge_matrices();
    let lower = bm.combined_lower(1.0, co.mass);
    let mut chol = Cholesky::new(n, &lower, "bench").expect("factor");
    let mut x: Vec<f64> = (0..n)
        .map(|i| ((i * 7919) % 1000) as f64 * 1e-3 - 0.5)
        .collect();
    let rhs0 = x.clone();
    let t_solve = time_op(reps, || {
        x.copy_from_slice(&rhs0);
        chol.solve_in_place(&mut x);
        black_box(&x);
    });
    let mut y = vec![0.0; n];
    let t_mass = time_op(reps, || {
        y.iter_mut().for_each(|v| *v = 0.0);
        bm.mass.mul_add(1.0, &rhs0, &mut y);
        black_box(&y);
    });
    // 12 columns of A_b⁻¹ at the DOFs of two deck elements (as for one vehicle).
    let mid = sim.mesh().deck_x.len() / 2;
    let cols: Vec<Vec<f64>> = (0..12)
        .map(|k| {
            let node = mid + k / 3;
            let dof = sim.mesh().dofs[node][k % 3].expect("free deck DOF");
            let mut c = vec![0.0; n];
            c[dof] = 1.0;
            chol.solve_in_place(&mut c);
            c
        })
        .collect();
    let t_axpy = time_op(reps, || {
        for (k, c) in cols.iter().enumerate() {
            let s = 1e-3 * (k + 1) as f64;
            for (xi, ci) in x.iter_mut().zip(c) {
                *xi -= s * ci;
            }
        }
        black_box(&x);
    });
    // Extent of a column of A_b⁻¹ (vertical DOF mid-deck): entries above 1e-16 of its peak.
    let wdof = sim.mesh().dofs[mid][W].expect("free");
    let mut c = vec![0.0; n];
    c[wdof] = 1.0;
    chol.solve_in_place(&mut c);
    let peak = c.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let support = c.iter().filter(|v| v.abs() > 1e-16 * peak).count();
    // M·p as a row-wise gather (CSR, u32 indices), the same matrix.
    let mut row_ptr = vec![0usize; n + 1];
    let mut ent: Vec<(usize, usize, f64)> = bm.mass.entries().collect();
    ent.sort_by_key(|e| (e.0, e.1));
    for e in &ent {
        row_ptr[e.0 + 1] += 1;
    }
    for i in 0..n {
        row_ptr[i + 1] += row_ptr[i];
    }
    let col_idx: Vec<u32> = ent.iter().map(|e| e.1 as u32).collect();
    let vals: Vec<f64> = ent.iter().map(|e| e.2).collect();
    let t_gather = time_op(reps, || {
        for i in 0..n {
            let mut acc = 0.0;
            for k in row_ptr[i]..row_ptr[i + 1] {
                acc += vals[k] * rhs0[col_idx[k] as usize];
            }
            y[i] = acc;
        }
        black_box(&y);
    });
    let t_stream = time_op(reps, || {
        // An O(n) pass touching d, v, a and the new d (the Newmark update's traffic).
        for i in 0..n {
            y[i] = 0.25 * y[i] + x[i] * 1e-3;
        }
        black_box(&y);
    });
    println!(
        "| {:>6} | {:>8} | {:>8} | {:>10} | {:>10} | {:>12} | {:>10} | {:>10} | {:>6} of {:>6} |",
        n,
        chol.factor_nnz(),
        bm.mass.nnz(),
        fmt_time(t_solve),
        fmt_time(t_mass),
        fmt_time(t_gather),
        fmt_time(t_axpy),
        fmt_time(t_stream),
        support,
        n
    );
}

/// The paper's example 2 case (5 s, a fresh simulation per run) on its bridge meshed with
/// `elements_per_span` elements per span, the bridge solved `how`: DOFs and the best time per
/// step of `runs` runs (alternated by the caller with the other solve).
fn ex2_mesh(elements_per_span: usize, how: BridgeSolve, steps: usize) -> (usize, f64) {
    let mut cfg = SimulationConfig::paper_example2();
    cfg.bridge.elements_per_span = elements_per_span;
    cfg.bridge_solve = how;
    let dt = cfg.dt;
    let mut sim = Simulation::new(cfg).expect("build");
    let inputs = [AccelerationInput::held(A0)];
    let t = Instant::now();
    run_steps(&mut sim, &inputs, steps, dt);
    (
        sim.mesh().n_free,
        t.elapsed().as_secs_f64() * 1e6 / steps as f64,
    )
}

/// Dense against sparse bridge solve on example 2 under mesh refinement: where `Auto` should
/// switch (`vbi_physics::bridge_solve::DENSE_UP_TO`).
fn dense_crossover(quick: bool) {
    let (runs, steps) = if quick { (2, 500) } else { (7, 5000) };
    println!();
    println!("Bridge solve, dense against sparse (example 2's 5 s case, best of {runs} alternated runs):");
    println!("| el/span |   DOFs |      dense |     sparse | sparse/dense |");
    println!("|---------|--------|------------|------------|--------------|");
    for elements in [6, 8, 10, 12, 16, 24] {
        let (mut dense, mut sparse) = (f64::MAX, f64::MAX);
        let mut dofs = 0;
        for _ in 0..runs {
            let (n, d) = ex2_mesh(elements, BridgeSolve::Dense, steps);
            let (_, s) = ex2_mesh(elements, BridgeSolve::Sparse, steps);
            (dofs, dense, sparse) = (n, dense.min(d), sparse.min(s));
        }
        println!(
            "| {elements:>7} | {dofs:>6} | {:>10} | {:>10} | {:>12.2} |",
            fmt_time(dense),
            fmt_time(sparse),
            sparse / dense
        );
    }
    println!(
        "(Auto is dense up to {} DOFs)",
        vbi_physics::bridge_solve::DENSE_UP_TO
    );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let quick = args.iter().any(|a| a == "--quick")
        || std::env::var("VB_BENCH_QUICK").is_ok_and(|v| !v.is_empty() && v != "0");
    let filter = args
        .iter()
        .position(|a| a == "--filter")
        .and_then(|i| args.get(i + 1).cloned());
    let keep = |name: &str| filter.as_ref().is_none_or(|f| name.contains(f.as_str()));
    // --path lowrank|monolithic: only that solve path.
    let only_path = args
        .iter()
        .position(|a| a == "--path")
        .and_then(|i| args.get(i + 1))
        .map(|p| p.to_ascii_lowercase());
    let rule = args
        .iter()
        .position(|a| a == "--rule")
        .and_then(|i| args.get(i + 1))
        .map_or(ModeIntegration::Newmark, |name| {
            ModeIntegration::from_name(name)
                .unwrap_or_else(|| panic!("--rule {name}: newmark, auto or exact"))
        });
    RULE.set(rule).expect("set once");
    let keep_path = |p: SolvePath| {
        only_path
            .as_ref()
            .is_none_or(|o| path_name(p).to_ascii_lowercase() == *o)
    };

    // (steps, runs, warm-up) for the low-rank path by size, and for the monolithic path.
    let (small, large, mono_small, mono_large, ex2_runs) = if quick {
        ((200, 3, 50), (40, 3, 10), (20, 3, 2), (3, 3, 1), 3)
    } else {
        ((1000, 7, 500), (200, 7, 100), (100, 5, 10), (10, 5, 2), 9)
    };
    let case = |spans: usize, fleet: Fleet, path: SolvePath| {
        let dofs_estimate = spans * 60 + (spans + 1) * 9;
        let (steps, runs, warmup) = match (path, dofs_estimate < 5000) {
            (SolvePath::LowRank, true) => small,
            (SolvePath::LowRank, false) => large,
            (SolvePath::Monolithic, true) => mono_small,
            (SolvePath::Monolithic, false) => mono_large,
        };
        Case {
            name: format!("{spans}-span, {}", fleet.label()),
            n_spans: spans,
            elements_per_span: 20,
            fleet,
            path,
            steps,
            runs,
            warmup,
        }
    };

    println!(
        "# step_time: {} mode, a0 = {A0} m/s², v0 = {V0} m/s, dt = 1 ms",
        if quick { "quick" } else { "full" }
    );
    println!(
        "| case                   | path       |   DOFs | veh | axles |     per step |   min – max of runs   | runs x st | cols/st | fac/st | build ms |"
    );
    println!(
        "|------------------------|------------|--------|-----|-------|--------------|-----------------------|-----------|---------|--------|----------|"
    );
    let mut results: Vec<Outcome> = Vec::new();
    let mut ex2_total = Vec::new();
    for path in [SolvePath::LowRank, SolvePath::Monolithic] {
        if keep("ex2") && keep_path(path) {
            let (o, total) = bench_ex2(
                path,
                if path == SolvePath::LowRank {
                    ex2_runs
                } else {
                    3
                },
            );
            print_row(&o);
            ex2_total.push((path, total));
            results.push(o);
        }
    }
    let mut cases = Vec::new();
    for spans in [30, 100, 300] {
        for veh in [1, 3, 10, 30] {
            let needed = matches!((spans, veh), (_, 1) | (_, 10) | (100, 3) | (100, 30));
            if needed {
                cases.push(case(spans, Fleet::Paper(veh), SolvePath::LowRank));
                if veh == 1 || veh == 10 {
                    cases.push(case(spans, Fleet::Paper(veh), SolvePath::Monolithic));
                }
            }
        }
    }
    // Traffic on the 300-span viaduct (12 km): the cost against the number of axles.
    for fleet in [
        Fleet::Paper(20),
        Fleet::Trains(1),
        Fleet::Trains(2),
        Fleet::Hslm(1),
        Fleet::RailCars(10),
    ] {
        cases.push(case(300, fleet, SolvePath::LowRank));
    }
    for c in cases.iter().filter(|c| keep(&c.name) && keep_path(c.path)) {
        let o = bench_case(c);
        print_row(&o);
        results.push(o);
    }
    println!();
    for (path, total) in &ex2_total {
        println!(
            "ex2 5 s case ({}): 5000 steps in {:.2} ms (median), plus construction",
            path_name(*path),
            total
        );
    }

    // Ratios Monolithic / LowRank, same session.
    println!();
    println!("Monolithic / LowRank per step:");
    for o in results.iter().filter(|o| o.path == SolvePath::Monolithic) {
        if let Some(l) = results
            .iter()
            .find(|l| l.path == SolvePath::LowRank && l.name == o.name)
        {
            println!("  {:<22} {:>8.0}x", o.name, o.us_per_step / l.us_per_step);
        }
    }

    // Scaling with DOFs (1 vehicle) and with vehicles (100 spans), low-rank path.
    let low: Vec<&Outcome> = results
        .iter()
        .filter(|o| o.path == SolvePath::LowRank && o.n_spans >= 30)
        .collect();
    let by_dofs: Vec<&&Outcome> = low.iter().filter(|o| o.axles == 2).collect();
    if by_dofs.len() >= 2 {
        let xs: Vec<f64> = by_dofs.iter().map(|o| o.dofs as f64).collect();
        let ys: Vec<f64> = by_dofs.iter().map(|o| o.us_per_step).collect();
        let (a, b, r2) = fit(&xs, &ys);
        println!();
        println!(
            "Scaling with DOFs (1 vehicle): t = {a:.2} µs + {:.2} ns/DOF · n   (r² = {r2:.4})",
            b * 1e3
        );
        for o in &by_dofs {
            println!(
                "  {:>6} DOFs: {:>10}  = {:.1} ns/DOF",
                o.dofs,
                fmt_time(o.us_per_step),
                o.us_per_step * 1e3 / o.dofs as f64
            );
        }
    }
    if keep("dense") || filter.is_none() {
        dense_crossover(quick);
    }
    if keep("phases") || filter.is_none() {
        println!();
        println!("Phases of a step, timed apart (median µs; one vehicle = 12 cached columns):");
        println!("|   DOFs |   nnz(L) |   nnz(M) |    1 solve | M·p (CSC)  | M·p CSR-u32  | 12 axpy    | 1 O(n) pass | A⁻¹ col > 1e-16 peak |");
        println!("|--------|----------|----------|------------|------------|--------------|------------|------------|------------------|");
        for spans in [3, 30, 100, 300] {
            phases(spans, if quick { 20 } else { 200 });
        }
    }
    let by_axles: Vec<&&Outcome> = low.iter().filter(|o| o.n_spans == 300).collect();
    if by_axles.len() >= 2 {
        let xs: Vec<f64> = by_axles.iter().map(|o| o.axles as f64).collect();
        let ys: Vec<f64> = by_axles.iter().map(|o| o.us_per_step).collect();
        let (a, b, r2) = fit(&xs, &ys);
        println!();
        println!("Scaling with axles (300 spans, {} DOFs): t = {a:.1} µs + {b:.2} µs/axle · J   (r² = {r2:.4})", by_axles[0].dofs);
        for o in &by_axles {
            println!(
                "  {:<24} {:>3} axles: {:>10}  = {} per axle",
                o.name,
                o.axles,
                fmt_time(o.us_per_step),
                fmt_time(o.us_per_step / o.axles as f64)
            );
        }
    }
    let by_veh: Vec<&&Outcome> = low
        .iter()
        .filter(|o| o.n_spans == 100 && o.axles == 2 * o.n_vehicles)
        .collect();
    if by_veh.len() >= 2 {
        let xs: Vec<f64> = by_veh.iter().map(|o| o.n_vehicles as f64).collect();
        let ys: Vec<f64> = by_veh.iter().map(|o| o.us_per_step).collect();
        let (a, b, r2) = fit(&xs, &ys);
        println!();
        println!("Scaling with vehicles (100 spans, {} DOFs): t = {a:.1} µs + {b:.1} µs/vehicle · N   (r² = {r2:.4})", by_veh[0].dofs);
        for o in &by_veh {
            println!(
                "  {:>3} vehicles: {:>10}  = {} per vehicle",
                o.n_vehicles,
                fmt_time(o.us_per_step),
                fmt_time(o.us_per_step / o.n_vehicles as f64)
            );
        }
    }
}
