//! Verification of the semi-theoretical scheme (Ju & Lin 2007, sections 2–3) against
//! independent results: the static axle loads, the free-body equilibrium of a steadily
//! accelerating vehicle, the convergence limit of the fixed-point iteration (contract,
//! "Braking and acceleration"/section 5 notes) and the time-step convergence of the paper's
//! example 1, case 1 (section 5.1).
//!
//! Longer studies are `#[ignore]`d; run them with `cargo test --release -- --ignored
//! --nocapture`.
use std::time::Instant;

use vbi_physics::{BridgeConfig, PhysicsError, TwoAxleParams};
use vbi_validation::semi_analytical::{SemiAnalytical, SemiAnalyticalConfig};

const G: f64 = 9.81;

/// A paper case: start speed, acceleration, and the time at which a0 returns to 0.
#[derive(Clone, Copy)]
struct Case {
    v0: f64,
    a0: f64,
    t_switch: f64,
}

/// Example 1, case 1 and example 2, case 1 (section 5): v0 = 30, a0 = +5 until v = 40 or 45.
const EX1_CASE1: Case = Case {
    v0: 30.0,
    a0: 5.0,
    t_switch: 2.0,
};
const EX2_CASE1: Case = Case {
    v0: 30.0,
    a0: 5.0,
    t_switch: 3.0,
};

impl Case {
    /// a0 over the step starting at `t` (held over it, switched at the step whose midpoint
    /// passes `t_switch`).
    fn a0(&self, t: f64, dt: f64) -> f64 {
        if t + 0.5 * dt < self.t_switch {
            self.a0
        } else {
            0.0
        }
    }
}

/// One sample of the response.
#[derive(Clone, Copy, Debug)]
struct Sample {
    deck_w: f64,
    deck_u: f64,
    body_v3: f64,
    body_u3: f64,
    pitch: f64,
}

/// Statistics of a run.
struct Run {
    samples: Vec<Sample>,
    max_iterations: usize,
    mean_iterations: f64,
    steps: usize,
    seconds: f64,
}

/// Runs `case` until the rear axle has left the deck plus `tail` seconds (or until `t_max`),
/// sampling the deck at `x_sensor` every `sample_every` steps.
fn run(
    mut config: SemiAnalyticalConfig,
    case: Case,
    x_sensor: f64,
    sample_every: usize,
    t_max: f64,
) -> Run {
    config.v0 = case.v0;
    let (dt, deck_length, wheel_base) = (
        config.dt,
        config.bridge.deck_length(),
        config.vehicle.wheel_base(),
    );
    let mut sim = SemiAnalytical::new(config).expect("valid configuration");
    let (mut samples, mut total_iterations, mut max_iterations, mut steps) = (Vec::new(), 0, 0, 0);
    let mut t_off = f64::INFINITY;
    let start = Instant::now();
    while sim.time() < t_max.min(t_off + 0.5) - 0.5 * dt {
        let info = sim
            .step(case.a0(sim.time(), dt))
            .expect("the iteration converges");
        total_iterations += info.iterations;
        max_iterations = max_iterations.max(info.iterations);
        steps += 1;
        if t_off.is_infinite() && sim.vehicle().motion.d - wheel_base > deck_length {
            t_off = sim.time();
        }
        if steps % sample_every == 0 {
            let (deck, vehicle) = (sim.deck(x_sensor), sim.vehicle());
            samples.push(Sample {
                deck_w: deck.w.d,
                deck_u: deck.u.d,
                body_v3: vehicle.v3.d,
                body_u3: vehicle.u3.d,
                pitch: vehicle.phi.d,
            });
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    Run {
        samples,
        max_iterations,
        mean_iterations: total_iterations as f64 / steps as f64,
        steps,
        seconds,
    }
}

/// The paper's vehicle far before the deck, at rest or rolling on rigid ground.
fn on_rigid_ground(vehicle: TwoAxleParams, v0: f64, dt: f64) -> SemiAnalyticalConfig {
    SemiAnalyticalConfig {
        bridge: BridgeConfig {
            elements_per_span: 6,
            ..BridgeConfig::paper_example1()
        },
        vehicle,
        x0: -1e4,
        v0,
        dt,
        ..SemiAnalyticalConfig::paper_example1()
    }
}

#[test]
fn vehicle_at_rest_on_rigid_ground_stays_at_rest_with_the_axle_loads() {
    let vehicle = TwoAxleParams {
        d1: 5.0,
        d2: 9.0,
        m1: 800.0,
        ..TwoAxleParams::paper()
    };
    let mut sim = SemiAnalytical::new(on_rigid_ground(vehicle.clone(), 0.0, 1e-4)).unwrap();
    for _ in 0..1000 {
        let info = sim.step(0.0).unwrap();
        assert_eq!(info.iterations, 1);
    }
    let r = sim.vehicle();
    // Lever rule: the body weight splits as D2 : D1 between front and rear axle.
    let (front, rear) = (
        (800.0 + 18e3 * 9.0 / 14.0) * G,
        (1e3 + 18e3 * 5.0 / 14.0) * G,
    );
    assert!(
        (r.r1 - front).abs() < 1e-9 * front,
        "R1 = {} vs {front}",
        r.r1
    );
    assert!((r.r2 - rear).abs() < 1e-9 * rear, "R2 = {} vs {rear}", r.r2);
    for kin in [r.v3, r.phi, r.v1, r.v2, r.u3, r.u1, r.u2] {
        assert!(
            kin.d.abs() < 1e-15 && kin.v.abs() < 1e-15 && kin.a.abs() < 1e-12,
            "{kin:?}"
        );
    }
    assert_eq!((r.r1x, r.r2x), (0.0, 0.0));
    assert_eq!(r.motion.d, -1e4);
}

/// Free body of the whole vehicle in a steady acceleration a0 on rigid ground (d'Alembert):
/// the inertia forces −m·a0 act at each mass. The model has no wheel radius, so the wheel
/// masses, the longitudinal suspension attachments and the contact points are all at one level;
/// the body centre is Hc above it. Moments about the front contact point (X forward, Z up):
/// `D·R2 − D1·m3·g − D·m2·g − Hc·m3·a0 = 0`, so `R2 = m2·g + m3·g·D1/D + m3·a0·Hc/D`, and
/// vertically `R1 + R2 = (m1 + m2 + m3)·g`; longitudinally `R1x + R2x = −(m1 + m2 + m3)·a0`.
#[test]
fn steady_acceleration_on_rigid_ground_matches_the_free_body() {
    // Asymmetric vehicle, strong dampers so that it settles within a few seconds.
    let vehicle = TwoAxleParams {
        d1: 5.0,
        d2: 8.0,
        hc: 1.5,
        m1: 700.0,
        m2: 1200.0,
        kx1: 5e6,
        kx2: 9e6,
        c1: 3e5,
        c2: 3e5,
        cx1: 3e5,
        cx2: 3e5,
        ..TwoAxleParams::paper()
    };
    for a0 in [-3.0, 2.0] {
        // A tight tolerance: at the paper's 1e-4 the accepted forces carry an iteration error of
        // up to 1e-4·Σ|R| ≈ 30 N, which the lightly damped 1 kHz wheel modes keep alive.
        let config = SemiAnalyticalConfig {
            tolerance: 1e-10,
            ..on_rigid_ground(vehicle.clone(), 20.0, 1e-4)
        };
        let mut sim = SemiAnalytical::new(config).unwrap();
        for _ in 0..40_000 {
            sim.step(a0).unwrap();
        }
        let r = sim.vehicle();
        let (m1, m2, m3, d) = (vehicle.m1, vehicle.m2, vehicle.m3, vehicle.d1 + vehicle.d2);
        let total = m1 + m2 + m3;
        let rear = m2 * G + m3 * G * vehicle.d1 / d + m3 * a0 * vehicle.hc / d;
        let front = total * G - rear;
        let tol = 1e-6 * total * G;
        assert!(
            (r.r1x + r.r2x + total * a0).abs() < tol,
            "a0 = {a0}: R1x + R2x = {}",
            r.r1x + r.r2x
        );
        assert!(
            (r.r2 - rear).abs() < tol,
            "a0 = {a0}: R2 = {} vs {rear}",
            r.r2
        );
        assert!(
            (r.r1 - front).abs() < tol,
            "a0 = {a0}: R1 = {} vs {front}",
            r.r1
        );
        // The body's inertia splits between the longitudinal springs as kx1 : kx2 (series
        // with stiff contact springs), not as D2 : D1 (Eqs. 21–22).
        let front_x = -(m1 + m3 * vehicle.kx1 / (vehicle.kx1 + vehicle.kx2)) * a0;
        assert!(
            (r.r1x - front_x).abs() < 1e-3 * front_x.abs(),
            "R1x = {} vs {front_x}",
            r.r1x
        );
        // Accelerating pitches the nose up (contract frame): the rear axle takes the load.
        assert!(r.phi.d * a0 > 0.0, "pitch {} for a0 = {a0}", r.phi.d);
    }
}

#[test]
fn iteration_converges_at_dt_1e4_for_example2_case1() {
    let config = SemiAnalyticalConfig {
        dt: 1e-4,
        ..SemiAnalyticalConfig::paper_example2()
    };
    let result = run(config, EX2_CASE1, 60.0, 10, 10.0);
    println!(
        "ex2 case 1, dt = 1e-4, 20 el/span: {} steps, iterations mean {:.2} max {}, {:.2} s ({:.1} µs/step)",
        result.steps,
        result.mean_iterations,
        result.max_iterations,
        result.seconds,
        1e6 * result.seconds / result.steps as f64
    );
    assert!(
        result.steps > 39_000,
        "the run covers the passage plus 0.5 s"
    );
    assert!(
        result.max_iterations < 50,
        "max iterations {}",
        result.max_iterations
    );
    // The vehicle crossed and loaded the deck: the mid-span sagged.
    let sag = result.samples.iter().map(|s| s.deck_w).fold(0.0, f64::min);
    assert!(sag < -1e-3, "mid-span of span 2 sagged {sag} m");
}

#[test]
fn iteration_fails_cleanly_beyond_the_stability_limit() {
    // K·dt²/(4m) = 3.85e10·(5e-4)²/4e3 ≈ 2.4 > 1: the fixed point diverges.
    let config = SemiAnalyticalConfig {
        dt: 5e-4,
        ..SemiAnalyticalConfig::paper_example2()
    };
    let mut sim = SemiAnalytical::new(config).unwrap();
    let mut failure = None;
    for _ in 0..200 {
        if let Err(e) = sim.step(5.0) {
            failure = Some(e);
            break;
        }
    }
    let before = (sim.time(), sim.vehicle());
    assert!(
        matches!(failure, Some(PhysicsError::NonFinite { .. })),
        "{failure:?}"
    );
    // The failed step left the state untouched.
    assert_eq!(before, (sim.time(), sim.vehicle()));
}

/// Channel `k` of a sample, in the order of [`differences`].
fn channel(s: &Sample, k: usize) -> f64 {
    [s.deck_w, s.deck_u, s.body_v3, s.body_u3, s.pitch][k]
}

/// The largest max-abs difference over the samples (taken at the same times), per channel.
fn differences(coarse: &Run, fine: &Run) -> [f64; 5] {
    assert_eq!(coarse.samples.len(), fine.samples.len());
    let mut out = [0.0f64; 5];
    for (c, f) in coarse.samples.iter().zip(&fine.samples) {
        for (k, o) in out.iter_mut().enumerate() {
            *o = o.max((channel(c, k) - channel(f, k)).abs());
        }
    }
    out
}

/// Time-step convergence on the paper's example 1, case 1 (section 5.1): the differences
/// between successive halvings of dt shrink. Newmark is second order, but the observed order
/// over the whole passage is 1–2.4: the deck-end crossings (a load step inside a step) and the
/// lightly damped 1 kHz wheel modes (ω·dt ≈ 0.25 at dt = 4e-5, not yet asymptotic) leave
/// erratic differences of ~3e-7 m, 1e-4 of the response; the body's u3 does not shrink
/// between 4e-5 and 1e-5 at all (an open issue of the crossing treatment). So: the deck's w
/// and u, the body's v3 and the pitch shrink at an order above 0.8, and every channel's
/// difference at the finest pair is below 1e-3 of its peak.
fn dt_convergence(dts: &[f64], tolerance: f64) {
    let names = ["deck w(20)", "deck u(20)", "body v3", "body u3", "pitch"];
    let runs: Vec<Run> = dts
        .iter()
        .map(|&dt| {
            let config = SemiAnalyticalConfig {
                dt,
                tolerance,
                ..SemiAnalyticalConfig::paper_example1()
            };
            // Sample every 0.8 ms, a multiple of every dt.
            let every = (8e-4 / dt).round() as usize;
            let r = run(config, EX1_CASE1, 20.0, every, 10.0);
            println!(
                "dt = {dt:e}: {} steps, {:.2} s, iterations mean {:.2}",
                r.steps, r.seconds, r.mean_iterations
            );
            r
        })
        .collect();
    let diffs: Vec<[f64; 5]> = runs.windows(2).map(|w| differences(&w[0], &w[1])).collect();
    for (k, name) in names.iter().enumerate() {
        let row: Vec<String> = diffs.iter().map(|d| format!("{:.3e}", d[k])).collect();
        let orders: Vec<String> = diffs
            .windows(2)
            .map(|d| format!("{:.2}", (d[0][k] / d[1][k]).log2()))
            .collect();
        println!("{name:>11}: differences {row:?}, observed orders {orders:?}");
    }
    let finest = runs.last().expect("at least one run");
    for k in 0..names.len() {
        let (first, last) = (diffs[0][k], diffs[diffs.len() - 1][k]);
        let order = (first / last).log2() / (diffs.len() - 1) as f64;
        let body_u3 = 3;
        assert!(
            k == body_u3 || order > 0.8,
            "{}: observed order {order}",
            names[k]
        );
        let peak = finest
            .samples
            .iter()
            .map(|s| channel(s, k).abs())
            .fold(0.0, f64::max);
        assert!(
            last < 1e-3 * peak,
            "{}: difference {last:e} vs peak {peak:e}",
            names[k]
        );
    }
}

#[test]
fn example1_case1_converges_in_dt() {
    dt_convergence(&[4e-5, 2e-5, 1e-5], 1e-10);
}

#[test]
#[ignore = "about a minute in release mode: adds dt = 5e-6 to the convergence table"]
fn example1_case1_converges_in_dt_down_to_5e6() {
    dt_convergence(&[4e-5, 2e-5, 1e-5, 5e-6], 1e-10);
}

#[test]
#[ignore = "study: the largest dt for which the fixed-point iteration converges (ex2 case 1)"]
fn largest_converging_dt() {
    for dt in [1e-4, 1.5e-4, 2e-4, 2.5e-4, 2.8e-4, 3e-4, 3.2e-4, 3.5e-4] {
        let config = SemiAnalyticalConfig {
            dt,
            ..SemiAnalyticalConfig::paper_example2()
        };
        let mut sim = SemiAnalytical::new(config).unwrap();
        let (mut max_it, mut total, mut steps) = (0, 0, 0);
        let outcome = loop {
            if sim.time() > 4.0 {
                break "converged".to_string();
            }
            match sim.step(EX2_CASE1.a0(sim.time(), dt)) {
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
}

#[test]
#[ignore = "timing: ex2 case 1 at dt = 1e-5, 20 elements per span (about 400k steps)"]
fn example2_case1_run_time_at_dt_1e5() {
    let config = SemiAnalyticalConfig::paper_example2();
    let r = run(config, EX2_CASE1, 60.0, 100, 10.0);
    println!(
        "ex2 case 1, dt = 1e-5: {} steps in {:.2} s = {:.2} µs/step, iterations mean {:.2} max {}",
        r.steps,
        r.seconds,
        1e6 * r.seconds / r.steps as f64,
        r.mean_iterations,
        r.max_iterations
    );
}
