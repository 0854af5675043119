//! `contact.continuous = false`, the paper's literal switching at the deck ends: when a wheel
//! leaves the deck its contact spring switches from the deck's displacement to rigid ground
//! (0) with no offset, so the contact forces step by the road displacement they lose,
//!
//! ```text
//! ΔR  = −K ·w(L)     (R  = K ·(w_road − v_wheel), w_road: w(L) → 0)
//! ΔRx = +Kx·u(L)     (Rx = Kx·(u_wheel − u_road), u_road: u(L) → 0)
//! ```
//!
//! with w(L), u(L) the deck end's displacements at the crossing (hand-computed from the deck
//! state just before it). With `contact.continuous = true` the spring's offset takes the jump
//! up and the forces do not step.
use vbi_physics::{AccelerationInput, BridgeConfig, Simulation, SimulationConfig};

/// Step small enough that the wheel barely moves within it: under the stepped force ΔF its
/// Newmark displacement ΔF·dt²/(4m) changes the force by (ω·dt)²/4·ΔF = 1e-3·ΔF, with
/// ω = √(K/m) = 6.2e3 rad/s the wheel's mode on its contact spring.
const DT: f64 = 1e-5;

/// The paper's vehicle at 30 m/s, front axle at `x0`; returns (K, Kx) of its front wheel.
fn vehicle(config: &mut SimulationConfig, x0: f64) -> (f64, f64) {
    config.vehicles[0].x0 = x0;
    let v = config.vehicles[0].two_axle_mut();
    (v.contact_k1, v.contact_kx1)
}

/// Example 1's span, the vehicle braking at −5 m/s² (so that the deck end has a sizeable u)
/// from x0 = 36 m: runs until the front axle leaves the deck; returns the front wheel's
/// (R1, R1x) and the deck end's (w, u) before the crossing step, (R1, R1x) after it, and
/// (K, Kx).
fn cross(continuous: bool) -> ([f64; 4], [f64; 2], (f64, f64)) {
    let mut config = SimulationConfig {
        bridge: BridgeConfig::paper_example1(),
        dt: DT,
        contact_continuous: continuous,
        ..SimulationConfig::paper_example2()
    };
    let stiffness = vehicle(&mut config, 36.0);
    let deck = config.bridge.deck_length();
    let mut sim = Simulation::new(config).unwrap();
    let input = [AccelerationInput::held(-5.0)];
    loop {
        let (v, end) = (sim.vehicle(0).two_axle(), sim.deck(deck));
        let before = [v.r1, v.r1x, end.w.d, end.u.d];
        sim.step(DT, &input).unwrap();
        let after = sim.vehicle(0).two_axle();
        if after.motion.d > deck {
            return (before, [after.r1, after.r1x], stiffness);
        }
        assert!(sim.time() < 1.0, "the front axle never left the deck");
    }
}

#[test]
fn literal_switching_steps_the_contact_forces_by_the_lost_road_displacement() {
    let (before, after, (k, kx)) = cross(false);
    let [r, rx, w_end, u_end] = before;
    let (jump, jump_x) = (after[0] - r, after[1] - rx);
    let (expected, expected_x) = (-k * w_end, kx * u_end);
    eprintln!(
        "deck end w = {w_end:e} m, u = {u_end:e} m; R1 step {jump:e} N (hand {expected:e}), \
         R1x step {jump_x:e} N (hand {expected_x:e})"
    );
    // 1 %: the wheel's motion within the step (1e-3 of the step, DT above) and the change of
    // the deck end's displacement over one 1e-5 s step, with a margin.
    assert!(
        (jump - expected).abs() < 1e-2 * expected.abs(),
        "R1 stepped by {jump:e} N, hand-computed {expected:e} N"
    );
    assert!(
        (jump_x - expected_x).abs() < 1e-2 * expected_x.abs(),
        "R1x stepped by {jump_x:e} N, hand-computed {expected_x:e} N"
    );

    // The same crossing with continuous contact: the forces change by what one step of the
    // motion gives, far below the literal switching's step.
    let (before_c, after_c, _) = cross(true);
    let (jump_c, jump_xc) = (after_c[0] - before_c[0], after_c[1] - before_c[1]);
    eprintln!("continuous: R1 step {jump_c:e} N, R1x step {jump_xc:e} N");
    assert!(
        jump_c.abs() < 1e-2 * expected.abs(),
        "continuous R1 stepped {jump_c:e}"
    );
    assert!(
        jump_xc.abs() < 1e-2 * expected_x.abs(),
        "continuous R1x stepped {jump_xc:e}"
    );
}
