//! A vehicle reduced to two constant moving forces crossing a simply supported beam at
//! constant speed, against Fryba's closed-form modal series for moving forces (L. Fryba,
//! Vibration of Solids and Structures under Moving Loads, 1972, ch. 1): with
//! ω_n = (nπ/L)²√(EI/m), Ω_n = nπc/L and a force P entering at t = 0,
//!
//! q_n(t) = 2P/(mL) · (sin Ω_n t − (Ω_n/ω_n) sin ω_n t) / (ω_n² − Ω_n²)   for 0 ≤ t ≤ L/c,
//!
//! free vibration afterwards, and w(x, t) = −Σ q_n(t) sin(nπx/L) (Z up, P downward). The
//! speed parameter is α = c/(2 f₁ L) = πc/(ω₁L).
//!
//! The vehicle acts as two constant forces when its wheels are almost massless and its body
//! rides on a very soft suspension: the axle loads (m_i + m3·D_j/D)·g then hardly change as
//! the deck deflects (spring force changes k·w ≈ 1 N/m · 0.04 m = 0.04 N against 98 kN).
use vbi_physics::mesh::{BeamSupports, Mesh};
use vbi_physics::{
    AccelerationInput, Section, Simulation, SimulationConfig, TwoAxleParams, VehicleConfig,
    VehicleKind,
};

const LENGTH: f64 = 40.0;
const SECTION: Section = Section::PAPER;

fn omega(n: f64) -> f64 {
    (n * std::f64::consts::PI / LENGTH).powi(2)
        * (SECTION.e * SECTION.inertia / SECTION.mass_per_length).sqrt()
}

/// Fryba's series for the midspan deflection under forces `loads` of (P, delay) at speed c.
fn series_midspan(loads: &[(f64, f64)], c: f64, t: f64, modes: usize) -> f64 {
    let m = SECTION.mass_per_length;
    let crossing = LENGTH / c;
    let mut w = 0.0;
    for n in 1..=modes {
        let nf = n as f64;
        let (wn, big) = (omega(nf), nf * std::f64::consts::PI * c / LENGTH);
        let amp = |p: f64| 2.0 * p / (m * LENGTH) / (wn * wn - big * big);
        let mut q = 0.0;
        for &(p, delay) in loads {
            let tau = t - delay;
            if tau <= 0.0 {
                continue;
            }
            let resonant = (wn - big).abs() < 1e-9 * wn;
            let a = if resonant {
                2.0 * p / (m * LENGTH)
            } else {
                amp(p)
            };
            // At resonance (Ω_n = ω_n) the limit is a·(sin ωs − ωs·cos ωs)/(2ω²).
            let on = |s: f64| {
                if resonant {
                    a * ((wn * s).sin() - wn * s * (wn * s).cos()) / (2.0 * wn * wn)
                } else {
                    a * ((big * s).sin() - big / wn * (wn * s).sin())
                }
            };
            let on_rate = |s: f64| {
                if resonant {
                    a * s * (wn * s).sin() / 2.0
                } else {
                    a * big * ((big * s).cos() - (wn * s).cos())
                }
            };
            q += if tau <= crossing {
                on(tau)
            } else {
                let (q0, v0) = (on(crossing), on_rate(crossing));
                let s = tau - crossing;
                q0 * (wn * s).cos() + v0 / wn * (wn * s).sin()
            };
        }
        w -= q * (nf * std::f64::consts::PI * 0.5).sin();
    }
    w
}

/// The static midspan deflection of the same forces at the same position (the ω → ∞ limit).
fn static_midspan(loads: &[(f64, f64)], c: f64, t: f64, modes: usize) -> f64 {
    let m = SECTION.mass_per_length;
    let mut w = 0.0;
    for n in 1..=modes {
        let nf = n as f64;
        for &(p, delay) in loads {
            let x = c * (t - delay);
            if (0.0..=LENGTH).contains(&x) {
                let q = 2.0 * p / (m * LENGTH * omega(nf).powi(2))
                    * (nf * std::f64::consts::PI * x / LENGTH).sin();
                w -= q * (nf * std::f64::consts::PI * 0.5).sin();
            }
        }
    }
    w
}

fn force_vehicle() -> TwoAxleParams {
    TwoAxleParams {
        m1: 1.0,
        m2: 1.0,
        m3: 2e4,
        inertia: 1e5,
        k1: 1.0,
        k2: 1.0,
        kx1: 1.0,
        kx2: 1.0,
        c1: 0.0,
        c2: 0.0,
        cx1: 0.0,
        cx2: 0.0,
        ..TwoAxleParams::paper()
    }
}

/// (FE peak, series peak, static peak) of the midspan deflection.
fn peaks(alpha: f64, elements: usize, dt: f64) -> (f64, f64, f64) {
    let speed = alpha * omega(1.0) * LENGTH / std::f64::consts::PI;
    let vehicle = force_vehicle();
    let mut config = SimulationConfig::paper_example2();
    config.vehicles = vec![VehicleConfig {
        kind: VehicleKind::TwoAxle(vehicle.clone()),
        x0: 0.0,
        v0: speed,
    }];
    config.dt = dt;
    let mesh = Mesh::beam(LENGTH, elements, SECTION, BeamSupports::SimplySupported);
    let mut sim = Simulation::with_mesh(config, mesh).unwrap();
    let (model_loads, d) = (sim.contacts().to_vec(), vehicle.wheel_base());
    let loads = [
        (model_loads[0].static_force, 0.0),
        (model_loads[2].static_force, d / speed),
    ];
    let end = (LENGTH + d) / speed + 2.0 * std::f64::consts::PI / omega(1.0);
    let steps = (end / dt).round() as usize;
    let (mut fe, mut series, mut statik) = (0.0_f64, 0.0_f64, 0.0_f64);
    for _ in 0..steps {
        sim.step(dt, &[AccelerationInput::held(0.0)]).unwrap();
        let t = sim.time();
        fe = fe.max(-sim.deck(LENGTH / 2.0).w.d);
        series = series.max(-series_midspan(&loads, speed, t, 60));
        statik = statik.max(-static_midspan(&loads, speed, t, 60));
    }
    (fe, series, statik)
}

#[test]
fn dynamic_amplification_matches_frybas_series() {
    // Measured peak differences with 20 elements and dt = 1e-4 s: 3.8e-7, 1.1e-6, 5.4e-7 and
    // 1.1e-5 for alpha = 0.1, 0.3, 0.5, 1.0; the refined run (40 elements, dt = 5e-5 s) at
    // alpha = 0.5 gives 5.9e-6, i.e. the differences are at the 1e-5 level of peak sampling
    // and of the residual vehicle dynamics, not a trend. Tolerance 5e-5 relative.
    for alpha in [0.1, 0.3, 0.5, 1.0] {
        let (fe, series, statik) = peaks(alpha, 20, 1e-4);
        let rel = (fe - series).abs() / series;
        eprintln!(
            "alpha {alpha}: DAF FE {:.5} series {:.5} (static {statik:.6} m) rel diff {rel:.2e}",
            fe / statik,
            series / statik
        );
        assert!(rel < 5e-5, "alpha {alpha}: FE peak {fe} vs series {series}");
    }
    let (fe, series, _) = peaks(0.5, 40, 5e-5);
    let fine = (fe - series).abs() / series;
    eprintln!("alpha 0.5, 40 elements, dt 5e-5: rel diff {fine:.2e}");
    assert!(fine < 5e-5, "refined run: FE peak {fe} vs series {series}");
}
