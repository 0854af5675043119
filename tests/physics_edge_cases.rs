//! Physical edge cases of the FE scheme (through the physics API) and of the FMU's time
//! bookkeeping (through the C exports): stopping and restarting on the deck, starting from
//! rest, leaving the deck, a0 switching sign every step, a very long run, Newmark constants
//! outside the stable range, and extreme-but-accepted parameters (never NaN with fmi2OK).
#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
mod fmi_support;

use fmi_support::*;
use vbi_physics::{AccelerationInput, BridgeConfig, Simulation, SimulationConfig};
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;
use vehicle_bridge::model::variables::{Causality, VARIABLES};

const DT: f64 = 1e-3;

/// One 40 m span (the paper's example 1 bridge), damping ratio `zeta`.
fn config(v0: f64, x0: f64, zeta: f64) -> SimulationConfig {
    let mut cfg = SimulationConfig::paper_example2();
    cfg.bridge = BridgeConfig {
        damping_ratio: zeta,
        ..BridgeConfig::paper_example1()
    };
    cfg.vehicles[0].v0 = v0;
    cfg.vehicles[0].x0 = x0;
    cfg
}

fn mass(cfg: &SimulationConfig) -> f64 {
    cfg.vehicles[0].two_axle().unwrap().total_mass()
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

#[test]
fn brakes_to_a_stop_on_the_deck_and_starts_again() {
    // v0 = 10 m/s from x0 = 15 m (both axles on the 40 m deck), a0 = -5: stops after 2 s at
    // x = 15 + 10^2 / (2 * 5) = 25 m (rear axle at 11 m).
    let cfg = config(10.0, 15.0, 0.02);
    let m = mass(&cfg);
    let mut sim = Simulation::new(cfg).unwrap();
    let mut fx = Vec::new();
    for k in 0..2000 {
        sim.step(DT, &[AccelerationInput::held(-5.0)]).unwrap();
        let v = sim.vehicle(0).two_axle();
        if k >= 1500 {
            fx.push(v.r1x + v.r2x);
        }
    }
    // Steady braking: R1x + R2x = -m a0 (pushes the deck forward).
    let braking = m * 5.0;
    assert!(
        (mean(&fx) - braking).abs() < 0.05 * braking,
        "braking {} vs {braking}",
        mean(&fx)
    );
    let v = sim.vehicle(0).two_axle();
    assert!(v.motion.v.abs() < 1e-9, "v = {}", v.motion.v);
    let x_stop = v.motion.d;
    assert!((x_stop - 25.0).abs() < 1e-9, "x = {x_stop}");
    // Stopped with a0 <= 0 held for 5 s: position exactly constant, speed 0, and the
    // longitudinal contact forces settle to 0 (only the decaying suspension/deck ringing).
    let mut fx = Vec::new();
    for k in 0..5000 {
        let a0 = if k % 2 == 0 { -5.0 } else { 0.0 };
        sim.step(DT, &[AccelerationInput::held(a0)]).unwrap();
        let v = sim.vehicle(0).two_axle();
        assert_eq!(v.motion.d, x_stop, "moved while stopped at step {k}");
        assert_eq!(v.motion.v, 0.0);
        if k >= 4000 {
            fx.push(v.r1x + v.r2x);
        }
    }
    let peak = fx.iter().fold(0.0f64, |p, x| p.max(x.abs()));
    println!(
        "stopped: mean R1x+R2x = {:.1} N, peak {:.1} N (braking force {braking} N)",
        mean(&fx),
        peak
    );
    assert!(mean(&fx).abs() < 0.01 * braking, "mean {}", mean(&fx));
    assert!(peak < 0.1 * braking, "peak {peak}");
    // a0 > 0 starts it again.
    for _ in 0..1000 {
        sim.step(DT, &[AccelerationInput::held(2.0)]).unwrap();
    }
    let v = sim.vehicle(0).two_axle();
    assert!((v.motion.v - 2.0).abs() < 1e-9);
    assert!((v.motion.d - (x_stop + 1.0)).abs() < 1e-9);
}

#[test]
fn starts_from_rest() {
    let cfg = config(0.0, 20.0, 0.02);
    let m = mass(&cfg);
    let mut sim = Simulation::new(cfg).unwrap();
    // At rest with a0 = 0: nothing moves along X.
    for _ in 0..200 {
        sim.step(DT, &[AccelerationInput::held(0.0)]).unwrap();
        assert_eq!(sim.vehicle(0).two_axle().motion.d, 20.0);
    }
    let mut fx = Vec::new();
    for k in 0..2000 {
        sim.step(DT, &[AccelerationInput::held(2.0)]).unwrap();
        let v = sim.vehicle(0).two_axle();
        if k >= 1000 {
            fx.push(v.r1x + v.r2x);
        }
        assert!(v.r1.is_finite() && v.r2.is_finite());
    }
    let v = sim.vehicle(0).two_axle();
    // x = 20 + t^2, v = 2 t after t = 2 s.
    assert!((v.motion.d - 24.0).abs() < 1e-9, "x = {}", v.motion.d);
    assert!((v.motion.v - 4.0).abs() < 1e-9);
    // Accelerating pulls the deck backward: R1x + R2x = -m a0.
    assert!(
        (mean(&fx) + 2.0 * m).abs() < 0.05 * 2.0 * m,
        "{}",
        mean(&fx)
    );
}

#[test]
fn leaves_the_deck_and_keeps_going() {
    let cfg = config(30.0, 0.0, 0.05);
    let v_cfg = cfg.vehicles[0].two_axle().unwrap().clone();
    let g = cfg.g;
    let deck = cfg.bridge.deck_length();
    let mut sim = Simulation::new(cfg).unwrap();
    // The rear axle leaves the 40 m deck at x = 40 + 14 = 54 m, t = 1.8 s; run 3 s more.
    let off = ((deck + v_cfg.wheel_base()) / 30.0 / DT).ceil() as usize + 1;
    let (mut early, mut late, mut r1, mut r2, mut rx) = (0.0f64, 0.0f64, vec![], vec![], vec![]);
    let mut w_late = Vec::new();
    for k in 0..off + 3000 {
        sim.step(DT, &[AccelerationInput::held(0.0)]).unwrap();
        if k < off {
            continue;
        }
        let w = sim.deck(deck / 2.0).w.d;
        let j = k - off;
        if j < 500 {
            early = early.max(w.abs());
        }
        if j >= 2500 {
            late = late.max(w.abs());
            w_late.push(w);
            let v = sim.vehicle(0).two_axle();
            r1.push(v.r1);
            r2.push(v.r2);
            rx.push(v.r1x + v.r2x);
        }
    }
    assert!(sim.vehicle(0).two_axle().motion.d > deck + v_cfg.wheel_base() + 80.0);
    // Free vibration of the damped deck: the amplitude decays, about zero (unloaded).
    println!(
        "deck midspan amplitude after leaving: first 0.5 s {early:.3e} m, last 0.5 s {late:.3e} m"
    );
    assert!(
        early > 0.0 && late < 0.5 * early,
        "early {early}, late {late}"
    );
    assert!(
        mean(&w_late).abs() < 0.2 * late.max(1e-12),
        "mean {}",
        mean(&w_late)
    );
    // On rigid ground the averaged contact forces are the static axle loads.
    let d = v_cfg.d1 + v_cfg.d2;
    let p1 = g * (v_cfg.m1 + v_cfg.m3 * v_cfg.d2 / d);
    let p2 = g * (v_cfg.m2 + v_cfg.m3 * v_cfg.d1 / d);
    assert!(
        (mean(&r1) - p1).abs() < 0.01 * p1,
        "R1 {} vs {p1}",
        mean(&r1)
    );
    assert!(
        (mean(&r2) - p2).abs() < 0.01 * p2,
        "R2 {} vs {p2}",
        mean(&r2)
    );
    assert!(mean(&rx).abs() < 0.01 * p1, "R1x + R2x {}", mean(&rx));
}

#[test]
fn a0_switching_sign_every_step_stays_bounded() {
    let cfg = config(20.0, 0.0, 0.0);
    let m = mass(&cfg);
    let mut sim = Simulation::new(cfg).unwrap();
    let mut peak = 0.0f64;
    for k in 0..2500 {
        let a0 = if k % 2 == 0 { 5.0 } else { -5.0 };
        sim.step(DT, &[AccelerationInput::held(a0)]).unwrap();
        let v = sim.vehicle(0).two_axle();
        for x in [
            v.motion.d, v.motion.v, v.v3.d, v.phi.d, v.u3.d, v.u1.d, v.r1, v.r2, v.r1x, v.r2x,
        ] {
            assert!(x.is_finite(), "step {k}");
        }
        assert!(
            (v.motion.v - 20.0).abs() <= 5.0 * DT + 1e-12,
            "v = {}",
            v.motion.v
        );
        peak = peak.max((v.r1x + v.r2x).abs());
    }
    println!(
        "a0 = +-5 alternating: peak |R1x+R2x| = {peak:.1} N (m |a0| = {} N)",
        m * 5.0
    );
    assert!(peak < 10.0 * m * 5.0, "peak {peak}");
}

#[test]
fn newmark_constants_outside_the_stable_range_are_rejected() {
    for (beta, gamma, name) in [
        (0.25, 0.4, "Newmark gamma"),
        (0.25, 1.1, "Newmark gamma"),
        (0.25, f64::NAN, "Newmark gamma"),
        (0.2, 0.5, "Newmark beta"),
        (0.3, 0.7, "Newmark beta"), // beta < (0.7 + 0.5)^2 / 4 = 0.36
        (1.5, 0.5, "Newmark beta"),
    ] {
        let mut cfg = config(30.0, 0.0, 0.0);
        cfg.newmark.beta = beta;
        cfg.newmark.gamma = gamma;
        let msg = Simulation::new(cfg).unwrap_err().to_string();
        assert!(msg.contains(name), "beta {beta} gamma {gamma}: {msg}");
    }
    // And through the FMU, at fmi2ExitInitializationMode.
    for (name, x) in [("solver.beta", 0.1), ("solver.gamma", 0.45)] {
        let f = Fmu::new("newmark");
        f.ok(f.set_real(name, x));
        f.ok(unsafe { fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0) });
        f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
        assert_eq!(
            unsafe { fmi2ExitInitializationMode(f.c) },
            fmi2Status::fmi2Error
        );
        assert!(
            f.last_error().contains(&format!("{name} = {x}")),
            "{}",
            f.last_error()
        );
    }
}

/// A cheap bridge for long runs: one span, two deck elements, one element per pier.
fn cheap(f: &Fmu) {
    f.ok(f.set_integer("bridge.nSpans", 1));
    f.ok(f.set_integer("bridge.elementsPerSpan", 2));
    f.ok(f.set_integer("bridge.elementsPerPier", 1));
    for k in 1..=4 {
        f.ok(f.set_real(&format!("sensor[{k}].x"), 10.0 * k as f64 - 5.0));
    }
}

/// `n` steps of h through the FMU with the master accumulating `t += h`.
fn long_run(n: u64, h: f64, start: f64) {
    let f = Fmu::new("long");
    cheap(&f);
    f.ok(unsafe { fmi2SetupExperiment(f.c, 0, 0.0, start, 0, 0.0) });
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    f.ok(unsafe { fmi2ExitInitializationMode(f.c) });
    let mut t = start;
    let t0 = std::time::Instant::now();
    for _ in 0..n {
        let s = f.step(t, h);
        if s != fmi2Status::fmi2OK {
            panic!("step at t = {t:e}: {s:?}: {}", f.last_error());
        }
        t += h;
    }
    let mut last = f64::NAN;
    f.ok(unsafe { fmi2GetRealStatus(f.c, fmi2LastSuccessfulTime, &mut last) });
    let exact = start + n as f64 * h;
    println!(
        "{n} steps of {h} s in {:.1} s: LastSuccessfulTime = {last:.12}, master t = {t:.12}, exact {exact}, rel. drift of the master's sum {:.2e}",
        t0.elapsed().as_secs_f64(),
        ((t - exact) / exact).abs()
    );
    assert!(((last - exact) / exact).abs() < 1e-9, "{last} vs {exact}");
    assert_eq!(last, t, "the FMU's time is the master's accumulated time");
    let x = f.real("vehicle.x");
    assert!(((x - 30.0 * (exact - start)) / x).abs() < 1e-9, "x = {x}");
    assert!(f
        .output_bits()
        .iter()
        .all(|b| f64::from_bits(*b).is_finite()));
}

#[test]
fn long_run_one_million_steps() {
    // About 1 s in release mode on the cheap bridge (measured: see docs/reliability.md).
    long_run(1_000_000, 1e-3, 0.0);
    long_run(100_000, 1e-3, 1e4); // a large start time: the tolerance scales with |t|
}

/// Parameters at the edges of their accepted ranges: every DoStep must be fmi2OK with finite
/// outputs, or fmi2Discard/fmi2Error with LastSuccessfulTime kept (never NaN with fmi2OK).
#[test]
fn extreme_accepted_parameters_never_give_nan_with_ok() {
    let cases: &[(&str, f64)] = &[
        ("vehicle.m1", 1e-300),
        ("vehicle.m3", 1e-300),
        ("vehicle.I", 1e-300),
        ("vehicle.m3", 1e15),
        ("vehicle.k1", 1e15),
        ("vehicle.c1", 1e15),
        ("vehicle.K1", 1e15),
        ("vehicle.K1", 1e-300),
        ("vehicle.K1x", 1e-300),
        ("vehicle.k1", 1e-300),
        ("bridge.E", 1e-300),
        ("bridge.I", 1e-300),
        ("bridge.massPerLength", 1e-300),
        ("bridge.massPerLength", 1e15),
        ("pier.E", 1e-300),
        ("bridge.E", 1e15),
        ("vehicle.Hc", 1e15),
        ("vehicle.D1", 1e9),
        ("vehicle.v0", 1e15),
        ("g", 1e3),
        ("solver.dt", 1.0),
        ("solver.dt", 1e-300),
        ("bridge.dampingRatio", 0.999),
        ("solver.gamma", 1.0),
        ("solver.beta", 1.0),
    ];
    let outputs: Vec<u32> = VARIABLES
        .iter()
        .filter(|v| v.spec.causality == Causality::Output)
        .map(|v| v.vr as u32)
        .collect();
    let mut report = Vec::new();
    let mut violations = Vec::new();
    for (name, x) in cases {
        let f = Fmu::new("extreme");
        f.ok(f.set_real(name, *x));
        f.ok(unsafe { fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0) });
        f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
        if unsafe { fmi2ExitInitializationMode(f.c) } != fmi2Status::fmi2OK {
            report.push(format!(
                "{name} = {x:e}: rejected at init: {}",
                f.last_error()
            ));
            continue;
        }
        let mut outcome = "200 steps OK, finite".to_string();
        for k in 0..200 {
            let t = k as f64 * 0.01;
            let s = f.step(t, 0.01);
            let mut last = f64::NAN;
            let _ = unsafe { fmi2GetRealStatus(f.c, fmi2LastSuccessfulTime, &mut last) };
            if s == fmi2Status::fmi2OK {
                let mut out = vec![0.0; outputs.len()];
                let g =
                    unsafe { fmi2GetReal(f.c, outputs.as_ptr(), outputs.len(), out.as_mut_ptr()) };
                if g == fmi2Status::fmi2OK && out.iter().any(|v| !v.is_finite()) {
                    violations.push(format!(
                        "{name} = {x:e}: NaN/Inf outputs with fmi2OK at t = {}",
                        t + 0.01
                    ));
                    outcome = "NaN WITH OK".into();
                    break;
                }
                if (last - (t + 0.01)).abs() > 1e-12 {
                    violations.push(format!(
                        "{name} = {x:e}: LastSuccessfulTime {last} after OK step to {}",
                        t + 0.01
                    ));
                }
            } else {
                if (last - t).abs() > 1e-12 {
                    violations.push(format!(
                        "{name} = {x:e}: LastSuccessfulTime {last} not kept at {t}"
                    ));
                }
                outcome = format!("step {k}: {s:?}: {}", f.last_error());
                break;
            }
        }
        report.push(format!("{name} = {x:e}: {outcome}"));
    }
    println!("{}", report.join("\n"));
    assert!(violations.is_empty(), "{}", violations.join("\n"));
}
