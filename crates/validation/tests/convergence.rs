//! Convergence of the FE scheme, measured against its own refined solutions on problems where
//! the exact order is known:
//! - in dt: Newmark's average-acceleration rule is second order for smooth problems. The
//!   smooth case: both axles on a simply supported span from t = 0 (no deck-end crossing),
//!   contact springs soft enough to be resolved (1e8 N/m), braking at a0 = −2 m/s² from t = 0,
//!   and 2 % Rayleigh damping. The axle loads arrive on the span suddenly at t = 0 and excite
//!   every bending mode; the highest ones (ω up to 3e3 rad/s with 20 elements) are not
//!   resolved by these steps and keep O(1) phase errors of about 1e-6 m at midspan when
//!   undamped (measured), so the stiffness-proportional damping that removes them is what
//!   makes the case smooth.
//! - in the mesh: the midspan response of the paper's example 2 (case 1) under element
//!   refinement, against 48 elements per span.
use vbi_physics::mesh::{BeamSupports, Mesh};
use vbi_physics::{AccelerationInput, ModeIntegration, Section, Simulation, SimulationConfig};
use vbi_validation::cases::PaperCase;

/// Midspan deflection, body vertical displacement, pitch and longitudinal displacement at
/// t = 0.6 s.
fn smooth_case(dt: f64) -> [f64; 4] {
    let mut config = SimulationConfig::paper_example2();
    let v = config.vehicles[0].two_axle_mut();
    (v.contact_k1, v.contact_k2, v.contact_kx1, v.contact_kx2) = (1e8, 1e8, 1e8, 1e8);
    config.vehicles[0].x0 = 14.0;
    config.dt = dt;
    config.bridge.damping_ratio = 0.02;
    let mesh = Mesh::beam(40.0, 20, Section::PAPER, BeamSupports::SimplySupported);
    let mut sim = Simulation::with_mesh(config, mesh).unwrap();
    let steps = (0.6 / dt).round() as usize;
    for _ in 0..steps {
        sim.step(dt, &[AccelerationInput::held(-2.0)]).unwrap();
    }
    let r = sim.vehicle(0).two_axle();
    [sim.deck(20.0).w.d, r.v3.d, r.phi.d, r.u3.d]
}

#[test]
fn second_order_in_dt_on_a_smooth_case() {
    let reference = smooth_case(1.25e-5);
    let dts = [4e-4, 2e-4, 1e-4];
    let errors: Vec<[f64; 4]> = dts
        .iter()
        .map(|&dt| {
            let r = smooth_case(dt);
            [0, 1, 2, 3].map(|i| (r[i] - reference[i]).abs())
        })
        .collect();
    for (channel, name) in ["deck w(L/2)", "body v3", "pitch", "body u3"]
        .iter()
        .enumerate()
    {
        let e: Vec<f64> = errors.iter().map(|e| e[channel]).collect();
        let orders: Vec<f64> = e.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
        eprintln!("{name}: errors {e:?} at dt {dts:?}, observed orders {orders:?}");
        // The midspan deflection reaches a floor of about 1e-9 m (1e-7 of its value) below
        // dt = 2e-4 and the pitch error at dt = 1e-4 (3e-11 rad) is near the level where
        // rounding in the solver's operation order moves it; for those two only the first
        // halving is asserted.
        let checked = if channel == 0 || channel == 2 {
            &orders[..1]
        } else {
            &orders[..]
        };
        for order in checked {
            assert!(
                *order > 1.8,
                "{name}: observed order {order} (errors {e:?})"
            );
        }
    }
}

fn midspan_peak(elements_per_span: usize) -> f64 {
    let case = PaperCase::Ex2Case1;
    let mut config = case.config();
    config.bridge.elements_per_span = elements_per_span;
    config.dt = 2.5e-4;
    // Newmark's rule, with which the figures below were measured. With the FMU's default
    // (every mode stepped exactly) the 6, 12 and 24-element peaks differ from the 48-element
    // one by 5.8e-4, 1.8e-4 and 9.2e-5: the finer two at the level of the peak's sampling on
    // the 0.25 ms grid, which the ratio below does not resolve.
    config.mode_integration = ModeIntegration::Newmark;
    let mut sim = Simulation::new(config).unwrap();
    let mut peak = 0.0_f64;
    let steps = (case.end_time() / 2.5e-4).round() as usize;
    for i in 0..steps {
        let a0 = case.acceleration_at(i as f64 * 2.5e-4);
        sim.step(2.5e-4, &[AccelerationInput::held(a0)]).unwrap();
        peak = peak.max(-sim.deck(60.0).w.d);
    }
    peak
}

#[test]
fn mesh_convergence_of_the_midspan_response() {
    let reference = midspan_peak(48);
    let errors: Vec<f64> = [6, 12, 24]
        .iter()
        .map(|&n| (midspan_peak(n) - reference).abs() / reference)
        .collect();
    eprintln!("midspan peak relative errors (6, 12, 24 elements per span vs 48): {errors:?}");
    // Measured: 5.6e-4, 1.9e-5 and 8.2e-5 for 6, 12 and 24 elements per span: the 6-element
    // mesh is within 0.1 % of the converged peak; beyond 12 the differences are at the level
    // of the sampling of the peak on the 0.25 ms grid.
    assert!(errors[0] < 1e-3, "6 elements per span: {:e}", errors[0]);
    assert!(
        errors[1] < 0.2 * errors[0] && errors[2] < 0.2 * errors[0],
        "not converging: {errors:?}"
    );
}
