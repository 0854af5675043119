//! The dynamic response to a road bump: the front wheel of the paper's vehicle rolls over a
//! half-sine bump r = a·sin(π·(x − x_b)/L_b) on rigid ground, and the peak of its contact
//! force is compared with the closed-form solution of the quarter car.
//!
//! With the body's pitch inertia I = m3·D1·D2 (so the body acts as two point masses
//! m3·D2/D and m3·D1/D at the axles), Hc = 0 (no coupling of pitch and the longitudinal
//! springs) and no suspension damping, the front axle is exactly an undamped quarter car:
//! unsprung mass m_u = m1 on the contact spring K, sprung mass m_s = m3·D2/D on the
//! suspension spring k, excited through K by r(t) = a·sin(Ω·t), Ω = π·v/L_b, over
//! 0 ≤ t ≤ T = L_b/v. Its two modes (ω², φ) solve det(K_m − ω²·M) = 0 in closed form; each
//! modal coordinate obeys q̈ + ω²·q = φ₁·K·r(t)/(φᵀMφ), with the undamped closed-form solution
//! q = F/(ω² − Ω²)·(sin Ωt − (Ω/ω)·sin ωt) during the bump and free vibration after it. The
//! contact force change is ΔR = K·(r − y), y the unsprung mass's displacement.
//!
//! The slope of the bump jumps at its ends, so the wheel's 1 kHz mode on the contact spring
//! rings with an amplitude of about m_u·ω·a·Ω: the peak force is that ringing on top of the
//! slow body response, and the FE step must resolve it (`DT`).
use std::f64::consts::PI;

use vbi_physics::roughness::RoadProfile;
use vbi_physics::{AccelerationInput, BridgeConfig, Simulation, SimulationConfig};

/// FE step: ω·dt = 0.016 for the wheel mode (ω = √(K/m_u) = 6.2e3 rad/s). Newmark's relative
/// period error (ω·dt)²/12 = 2e-5 drifts the ringing's phase by 0.07 rad over the 0.6 s
/// compared, which moves the instant of the peak within a ringing period, where the slow
/// part changes by less than 1e-4 of the peak; sampling the peak at step ends errs by
/// (ω·dt)²/8 = 3e-5. Hence the tolerance [`PEAK_TOLERANCE`].
const DT: f64 = 2.5e-6;

/// Required agreement of the peak force changes, relative: the error sources above with a
/// margin of three.
const PEAK_TOLERANCE: f64 = 5e-4;

/// The quarter car of the front axle.
struct QuarterCar {
    unsprung: f64,
    sprung: f64,
    suspension: f64,
    contact: f64,
}

/// Makes the paper's vehicle an exact pair of undamped quarter cars (see the module doc) at
/// speed `v0` from `x0`; returns the front one.
fn quarter_car_vehicle(config: &mut SimulationConfig, x0: f64, v0: f64) -> QuarterCar {
    (config.vehicles[0].x0, config.vehicles[0].v0) = (x0, v0);
    let v = config.vehicles[0].two_axle_mut();
    v.inertia = v.m3 * v.d1 * v.d2;
    v.hc = 0.0;
    (v.c1, v.c2) = (0.0, 0.0);
    QuarterCar {
        unsprung: v.m1,
        sprung: v.m3 * v.d2 / v.wheel_base(),
        suspension: v.k1,
        contact: v.contact_k1,
    }
}

/// The closed-form contact force change ΔR(t) of the quarter car, t from the bump's start.
fn closed_form(q: &QuarterCar, a: f64, duration: f64) -> impl Fn(f64) -> f64 + '_ {
    let (mu, ms, k, kt) = (q.unsprung, q.sprung, q.suspension, q.contact);
    // m_u·m_s·ω⁴ − (m_u·k + m_s·(K + k))·ω² + K·k = 0.
    let b = mu * k + ms * (kt + k);
    let disc = (b * b - 4.0 * mu * ms * kt * k).sqrt();
    let modes: Vec<(f64, f64, f64)> = [b - disc, b + disc]
        .into_iter()
        .map(|two_mu_ms_w2| {
            let w2 = two_mu_ms_w2 / (2.0 * mu * ms);
            // Second row: −k·φ₁ + (k − ω²·m_s)·φ₂ = 0, with φ₁ = 1.
            let phi2 = k / (k - w2 * ms);
            let modal_mass = mu + ms * phi2 * phi2;
            (w2.sqrt(), phi2, kt * a / modal_mass)
        })
        .collect();
    let omega_bump = PI / duration;
    move |t: f64| {
        let road = if t <= duration {
            a * (omega_bump * t).sin()
        } else {
            0.0
        };
        let mut y = 0.0;
        for &(w, _, f) in &modes {
            let forced = |t: f64| {
                f / (w * w - omega_bump * omega_bump)
                    * ((omega_bump * t).sin() - omega_bump / w * (w * t).sin())
            };
            let q = if t <= duration {
                forced(t)
            } else {
                // Free vibration from the state at the bump's end.
                let qd = f / (w * w - omega_bump * omega_bump)
                    * (omega_bump * (omega_bump * duration).cos()
                        - omega_bump * (w * duration).cos());
                let s = t - duration;
                forced(duration) * (w * s).cos() + qd / w * (w * s).sin()
            };
            y += q; // φ₁ = 1 for both modes
        }
        kt * (road - y)
    }
}

#[test]
fn wheel_force_peak_over_a_half_sine_bump_matches_the_quarter_car() {
    let (x0, v0, bump_start, length, height) = (-45.0, 20.0, -40.0, 1.0, 5e-3);
    let mut config = SimulationConfig {
        bridge: BridgeConfig::paper_example1(),
        dt: DT,
        roughness: RoadProfile::HalfSineBump {
            start: bump_start,
            length,
            height,
        },
        ..SimulationConfig::paper_example2()
    };
    let car = quarter_car_vehicle(&mut config, x0, v0);
    let wheel_base = config.vehicles[0].length();
    let mut sim = Simulation::new(config).unwrap();
    let r_static = sim.vehicle(0).two_axle().r1;
    let t_bump = (bump_start - x0) / v0;
    // Until just before the rear wheel reaches the bump.
    let t_end = t_bump + 0.9 * wheel_base / v0;
    let exact = closed_form(&car, height, length / v0);
    let input = [AccelerationInput::held(0.0)];
    let (mut fe_max, mut fe_min, mut cf_max, mut cf_min) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    while sim.time() < t_end {
        sim.step(DT, &input).unwrap();
        let t = sim.time() - t_bump;
        let fe = sim.vehicle(0).two_axle().r1 - r_static;
        let cf = if t > 0.0 { exact(t) } else { 0.0 };
        (fe_max, fe_min) = (fe_max.max(fe), fe_min.min(fe));
        (cf_max, cf_min) = (cf_max.max(cf), cf_min.min(cf));
    }
    let ringing = car.unsprung * (car.contact / car.unsprung).sqrt() * height * PI * v0 / length;
    eprintln!(
        "ΔR1 peaks: FE {fe_max:.6e} / {fe_min:.6e} N, quarter car {cf_max:.6e} / {cf_min:.6e} N \
         (ringing estimate m_u·ω·a·Ω = {ringing:.3e} N)"
    );
    for (what, fe, cf) in [("largest", fe_max, cf_max), ("smallest", fe_min, cf_min)] {
        assert!(
            (fe - cf).abs() < PEAK_TOLERANCE * cf.abs(),
            "{what} ΔR1: FE {fe:e} N, quarter car {cf:e} N"
        );
    }
}
