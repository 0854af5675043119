//! The derived outputs against statics, once the motion has died out: a vehicle standing on
//! the deck under 5 % Rayleigh damping for 30 s (the first mode's amplitude decays by e⁻¹¹).
//! - Bending moment at midspan of a simply supported 40 m beam under the two axle loads P at
//!   13 m and 27 m: reaction R_A = P, M(20) = R_A·20 − P·(20 − 13) = 13·P (sagging positive).
//!   With 1 m elements the loads sit on nodes, where Hermite elements are exact.
//! - Pier base reactions of the paper's example 2 under the vehicle at rest: the vertical ones
//!   add up to the vehicle's weight, the horizontal ones to zero.
use vbi_physics::mesh::{BeamSupports, Mesh};
use vbi_physics::{AccelerationInput, Section, Simulation, SimulationConfig};

fn settled(mut config: SimulationConfig, mesh: Option<Mesh>, front_axle: f64) -> Simulation {
    config.vehicles[0].x0 = front_axle;
    config.vehicles[0].v0 = 0.0;
    config.bridge.damping_ratio = 0.05;
    config.dt = 2e-3;
    let mut sim = match mesh {
        Some(mesh) => Simulation::with_mesh(config, mesh),
        None => Simulation::new(config),
    }
    .unwrap();
    sim.step(30.0, &[AccelerationInput::held(0.0)]).unwrap();
    sim
}

#[test]
fn midspan_bending_moment_of_a_simply_supported_beam() {
    let mesh = Mesh::beam(40.0, 40, Section::PAPER, BeamSupports::SimplySupported);
    let sim = settled(SimulationConfig::paper_example2(), Some(mesh), 27.0);
    let p = sim.vehicle(0).two_axle().r1;
    let exact = 13.0 * p;
    let m = sim.deck(20.0).moment;
    assert!(
        (m - exact).abs() < 1e-4 * exact,
        "M(20) = {m}, statics {exact}"
    );
}

#[test]
fn pier_base_reactions_carry_the_vehicle_weight() {
    let sim = settled(SimulationConfig::paper_example2(), None, 67.0);
    let p = sim.config().vehicles[0].two_axle().unwrap().clone();
    let weight = p.total_mass() * sim.config().g;
    let piers: Vec<_> = (0..sim.pier_count()).map(|k| sim.pier_base(k)).collect();
    let vertical: f64 = piers.iter().map(|b| b.axial).sum();
    let horizontal: f64 = piers.iter().map(|b| b.shear).sum();
    assert!(
        (vertical - weight).abs() < 1e-4 * weight,
        "Σ vertical {vertical}, weight {weight}"
    );
    assert!(
        horizontal.abs() < 1e-4 * weight,
        "Σ horizontal {horizontal}"
    );
    // The axles at 53 m and 67 m load the middle span: its piers (2 and 3) carry most of it.
    assert!(piers[1].axial > 0.3 * weight && piers[2].axial > 0.3 * weight);
}
