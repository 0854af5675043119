//! Verification of the semi-theoretical scheme (Ju & Lin 2007, sections 2–3) against
//! independent results: the static axle loads, the free-body equilibrium of a steadily
//! accelerating vehicle, the convergence limit of the fixed-point iteration (contract,
//! "Braking and acceleration"/section 5 notes) and the time-step convergence of the paper's
//! example 1, case 1 (section 5.1), with its known limit (the body's u3) as its own test.
//!
//! # What this does not check, and what does
//!
//! The scheme shares the bridge mesh, the element matrices, the Hermite shapes and the
//! Cholesky factorization with the FE scheme under test: these tests check its vehicle, its
//! contact and its braking terms, not the bridge. The bridge is checked independently by the
//! closed forms in `crates/physics/tests` (`verification_structure`: the paper's 40 m simply
//! supported beam, a cantilever pier, a portal frame; `fryba_moving_force`: Fryba's series;
//! `outputs_statics`; `rayleigh_damping`), by `example1_bridge_statics_match_slope_deflection`
//! in `paper_validation.rs` (the paper's example-1 frame), and by
//! `tests/python/test_against_reference.py` (the independent `reference_fe.py`).
//!
//! Studies that assert nothing (the largest converging dt, the run time at dt = 1e-5) are the
//! binary `semi_analytical_study`. The longer convergence table is `#[ignore]`d; run it with
//! `cargo test --release -p vbi-validation --test semi_analytical -- --ignored --nocapture`.
use std::time::Instant;

use std::sync::OnceLock;
use vbi_physics::{BridgeConfig, PhysicsError, TwoAxleParams};
use vbi_validation::cases::PaperCase;
use vbi_validation::semi_analytical::{SemiAnalytical, SemiAnalyticalConfig};

const G: f64 = 9.81;

/// A paper case: start speed, acceleration, and the time at which a0 returns to 0.
#[derive(Clone, Copy)]
struct Case {
    v0: f64,
    a0: f64,
    t_switch: f64,
}

/// Example 1, case 1 (section 5), from its scenario file.
fn ex1_case1() -> Case {
    Case::from(PaperCase::Ex1Case1)
}

/// Example 2, case 1 (section 5), from its scenario file.
fn ex2_case1() -> Case {
    Case::from(PaperCase::Ex2Case1)
}

impl From<PaperCase> for Case {
    fn from(case: PaperCase) -> Case {
        let first = case.phases()[0];
        Case {
            v0: case.config().vehicles[0].v0,
            a0: first.a0,
            t_switch: first.end,
        }
    }
}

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
    let result = run(config, ex2_case1(), 60.0, 10, 10.0);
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

/// Channel names, in the order of [`channel`].
const NAMES: [&str; 5] = ["deck w(20)", "deck u(20)", "body v3", "body u3", "pitch"];
const BODY_U3: usize = 3;

/// The time-step study on the paper's example 1, case 1 (section 5.1): the largest
/// difference per channel between successive halvings of dt, the observed order over them,
/// and each channel's peak in the finest run.
struct DtStudy {
    /// Per channel: the difference of the finest pair.
    finest_difference: [f64; 5],
    /// Per channel: log2(first difference / last difference) / (pairs − 1).
    order: [f64; 5],
    /// Per channel: the peak |value| in the finest run.
    peak: [f64; 5],
}

fn dt_study(dts: &[f64]) -> DtStudy {
    let runs: Vec<Run> = dts
        .iter()
        .map(|&dt| {
            let config = SemiAnalyticalConfig {
                dt,
                tolerance: 1e-10,
                ..SemiAnalyticalConfig::paper_example1()
            };
            // Sample every 0.8 ms, a multiple of every dt.
            let every = (8e-4 / dt).round() as usize;
            let r = run(config, ex1_case1(), 20.0, every, 10.0);
            println!(
                "dt = {dt:e}: {} steps, {:.2} s, iterations mean {:.2}",
                r.steps, r.seconds, r.mean_iterations
            );
            r
        })
        .collect();
    let diffs: Vec<[f64; 5]> = runs.windows(2).map(|w| differences(&w[0], &w[1])).collect();
    let finest = runs.last().expect("at least one run");
    let mut study = DtStudy {
        finest_difference: [0.0; 5],
        order: [0.0; 5],
        peak: [0.0; 5],
    };
    for (k, name) in NAMES.iter().enumerate() {
        let (first, last) = (diffs[0][k], diffs[diffs.len() - 1][k]);
        study.finest_difference[k] = last;
        study.order[k] = (first / last).log2() / (diffs.len() - 1) as f64;
        study.peak[k] = finest
            .samples
            .iter()
            .map(|s| channel(s, k).abs())
            .fold(0.0, f64::max);
        let row: Vec<String> = diffs.iter().map(|d| format!("{:.3e}", d[k])).collect();
        println!(
            "{name:>11}: differences {row:?}, observed order {:.2}, peak {:.3e}",
            study.order[k], study.peak[k]
        );
    }
    study
}

/// The study at dt = 4e-5, 2e-5, 1e-5 s, run once for the tests that read it.
fn ex1_dt_study() -> &'static DtStudy {
    static STUDY: OnceLock<DtStudy> = OnceLock::new();
    STUDY.get_or_init(|| dt_study(&[4e-5, 2e-5, 1e-5]))
}

/// Required observed order in dt. Newmark is second order, but the deck-end crossings (a load
/// step inside a step) make the passage first order; the lightly damped 1 kHz wheel modes
/// (ω·dt ≈ 0.25 at dt = 4e-5, not yet asymptotic) leave erratic differences of ~3e-7 m, 1e-4
/// of the response. So: first order, less a fifth for that pre-asymptotic scatter.
const MIN_ORDER: f64 = 0.8;

/// Required size of the finest-pair difference: 1e-3 of the channel's peak, a twentieth of
/// the 2 % asked of the FE scheme against this reference (`paper_validation.rs`), so that
/// the reference's own error is negligible there.
const FINEST_DIFFERENCE: f64 = 1e-3;

fn assert_converges(study: &DtStudy, channels: &[usize]) {
    for &k in channels {
        assert!(
            study.order[k] > MIN_ORDER,
            "{}: observed order {}",
            NAMES[k],
            study.order[k]
        );
        assert!(
            study.finest_difference[k] < FINEST_DIFFERENCE * study.peak[k],
            "{}: difference {:e} vs peak {:e}",
            NAMES[k],
            study.finest_difference[k],
            study.peak[k]
        );
    }
}

/// The deck's w and u, the body's v3 and the pitch converge at first order or better, and
/// their finest-pair differences are below [`FINEST_DIFFERENCE`] of their peaks.
#[test]
fn example1_case1_converges_in_dt() {
    assert_converges(ex1_dt_study(), &[0, 1, 2, 4]);
}

/// Known limit: the body's longitudinal displacement u3 does not converge at first order
/// between dt = 4e-5 and 1e-5 s (it barely shrinks: an open issue of the deck-end crossing
/// treatment of the longitudinal contact springs). What holds: its finest-pair difference
/// is below [`FINEST_DIFFERENCE`] of its peak, so the reference is still accurate enough for
/// the 2 % comparison of `paper_validation.rs`.
#[test]
fn known_limit_body_u3_does_not_converge_at_first_order() {
    let study = ex1_dt_study();
    let k = BODY_U3;
    assert!(
        study.order[k] <= MIN_ORDER,
        "u3 now converges at order {}: retire this limit and add u3 to the green test",
        study.order[k]
    );
    assert!(
        study.finest_difference[k] < FINEST_DIFFERENCE * study.peak[k],
        "u3: difference {:e} vs peak {:e}",
        study.finest_difference[k],
        study.peak[k]
    );
}

#[test]
#[ignore = "about a minute in release mode: adds dt = 5e-6 to the convergence table"]
fn example1_case1_converges_in_dt_down_to_5e6() {
    assert_converges(&dt_study(&[4e-5, 2e-5, 1e-5, 5e-6]), &[0, 1, 2, 4]);
}
