//! Two studies of the semi-theoretical scheme on the paper's example 2, case 1 (section 5),
//! printed as tables (they assert nothing, so they are not tests):
//!
//! - the largest dt for which the fixed-point iteration on the contact forces converges over
//!   the first 4 s (the contract predicts divergence above dt ≈ 3e-4 s);
//! - the run time of the whole passage plus 0.5 s at dt = 1e-5 s, 20 elements per span.
//!
//! ```text
//! semi_analytical_study [--skip-timing]
//! ```
use std::time::Instant;

use vbi_validation::cases::PaperCase;
use vbi_validation::semi_analytical::{SemiAnalytical, SemiAnalyticalConfig};

fn main() {
    let skip_timing = std::env::args().any(|a| a == "--skip-timing");
    let case = PaperCase::Ex2Case1;
    let v0 = case.config().vehicles[0].v0;
    let config = |dt: f64| {
        let mut c = SemiAnalyticalConfig {
            dt,
            ..SemiAnalyticalConfig::paper_example2()
        };
        c.v0 = v0;
        c
    };
    // a0 held over each step, switched at the step whose midpoint passes the switch time.
    let a0 = |t: f64, dt: f64| case.acceleration_at(t + 0.5 * dt);

    println!("largest converging dt, {} (first 4 s):", case.name());
    for dt in [1e-4, 1.5e-4, 2e-4, 2.5e-4, 2.8e-4, 3e-4, 3.2e-4, 3.5e-4] {
        let mut sim = match SemiAnalytical::new(config(dt)) {
            Ok(sim) => sim,
            Err(e) => {
                println!("dt = {dt:e}: {e}");
                continue;
            }
        };
        let (mut max_it, mut total, mut steps) = (0, 0, 0);
        let outcome = loop {
            if sim.time() > 4.0 {
                break "converged".to_string();
            }
            match sim.step(a0(sim.time(), dt)) {
                Ok(info) => {
                    max_it = max_it.max(info.iterations);
                    total += info.iterations;
                    steps += 1;
                }
                Err(e) => break format!("failed at t = {:.4}: {e}", sim.time()),
            }
        };
        println!(
            "dt = {dt:e}: {outcome}; iterations mean {:.2} max {max_it}",
            total as f64 / steps.max(1) as f64
        );
    }

    if skip_timing {
        return;
    }
    let dt = 1e-5;
    let mut sim = match SemiAnalytical::new(config(dt)) {
        Ok(sim) => sim,
        Err(e) => {
            eprintln!("semi_analytical_study: {e}");
            std::process::exit(2);
        }
    };
    let (mut steps, mut total, mut max_it) = (0usize, 0usize, 0usize);
    let end = case.end_time();
    let start = Instant::now();
    while sim.time() < end - 0.5 * dt {
        match sim.step(a0(sim.time(), dt)) {
            Ok(info) => {
                steps += 1;
                total += info.iterations;
                max_it = max_it.max(info.iterations);
            }
            Err(e) => {
                eprintln!("semi_analytical_study: t = {}: {e}", sim.time());
                std::process::exit(2);
            }
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    println!(
        "{}, dt = 1e-5, 20 elements per span: {steps} steps in {seconds:.2} s = {:.2} µs/step, \
         iterations mean {:.2} max {max_it}",
        case.name(),
        1e6 * seconds / steps.max(1) as f64,
        total as f64 / steps.max(1) as f64
    );
}
