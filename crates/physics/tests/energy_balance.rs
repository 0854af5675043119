//! Energy balance of the undamped coupled system at constant speed.
//!
//! With E = ½ḋᵀMḋ + ½dᵀKd (bridge) + ½q̇ᵀM_v q̇ + ½qᵀK_v q (vehicle suspension) + Σ ½k g²
//! (contact springs, elongation g = x_w − N(x_c)·d), the only power entering is that of the
//! static axle loads P acting at the moving contact points, −P·N·ḋ, and that of the prescribed
//! horizontal motion dragging each contact along the deformed deck, −k·g·(N′·d)·ẋ_c:
//!
//! dE/dt = Σ_c [ −P_c N_c·ḋ − k_c g_c (N′_c·d) ẋ_c ].
//!
//! The average-acceleration Newmark rule conserves energy exactly for time-invariant systems;
//! with moving contacts the balance closes to O(dt²), which is what is checked.
use vbi_physics::element::wheel::{hermite, hermite_derivative, linear};
use vbi_physics::mesh::{BeamSupports, Mesh, THETA, U, W};
use vbi_physics::sparse::Csc;
use vbi_physics::vehicle::Direction;
use vbi_physics::{AccelerationInput, Section, Simulation, SimulationConfig};

fn quadratic(a: &Csc, x: &[f64]) -> f64 {
    let mut y = vec![0.0; x.len()];
    a.mul_add(1.0, x, &mut y);
    x.iter().zip(&y).map(|(a, b)| a * b).sum()
}

fn dense_quadratic(a: &nalgebra::DMatrix<f64>, x: &[f64]) -> f64 {
    let v = nalgebra::DVector::from_column_slice(x);
    (v.transpose() * a * &v)[0]
}

/// The contact's shape row and its x-derivative, as (dof, N, N′) entries.
fn shape(mesh: &Mesh, x: f64, direction: Direction) -> Vec<(usize, f64, f64)> {
    let Some((i, s)) = mesh.locate_on_deck(x) else {
        return Vec::new();
    };
    let e = mesh.deck_elements[i];
    let (l, _, _) = mesh.element_geometry(e);
    let [a, b] = mesh.elements[e].nodes;
    let (dofs, n, dn): (Vec<Option<usize>>, Vec<f64>, Vec<f64>) = match direction {
        Direction::Vertical => (
            vec![
                mesh.dofs[a][W],
                mesh.dofs[a][THETA],
                mesh.dofs[b][W],
                mesh.dofs[b][THETA],
            ],
            hermite(s, l).to_vec(),
            hermite_derivative(s, l).to_vec(),
        ),
        Direction::Longitudinal => (
            vec![mesh.dofs[a][U], mesh.dofs[b][U]],
            linear(s, l).to_vec(),
            vec![-1.0 / l, 1.0 / l],
        ),
    };
    dofs.into_iter()
        .zip(n.into_iter().zip(dn))
        .filter_map(|(d, (n, dn))| d.map(|d| (d, n, dn)))
        .collect()
}

/// (energy, power input) at the current state.
fn energy_and_power(sim: &Simulation) -> (f64, f64) {
    let s = sim.state();
    let m = sim.bridge_matrices();
    let mut energy =
        0.5 * quadratic(&m.mass, &s.bridge.v) + 0.5 * quadratic(&m.stiffness, &s.bridge.d);
    let vehicle = &sim.vehicles()[0].model;
    let q = &s.vehicles[0].dofs;
    energy += 0.5 * dense_quadratic(&vehicle.mass, &q.v)
        + 0.5 * dense_quadratic(&vehicle.stiffness, &q.d);
    let mut power = 0.0;
    let motion = s.vehicles[0].motion;
    for (c, spec) in sim.contacts().iter().enumerate() {
        let row = shape(sim.mesh(), motion.x - spec.wheel_offset, spec.direction);
        let road: f64 = row.iter().map(|&(d, n, _)| n * s.bridge.d[d]).sum();
        let road_rate: f64 = row.iter().map(|&(d, n, _)| n * s.bridge.v[d]).sum();
        let slope: f64 = row.iter().map(|&(d, _, dn)| dn * s.bridge.d[d]).sum();
        let g = q.d[spec.vehicle_dof] - road - s.contacts[c].offset;
        energy += 0.5 * spec.k * g * g;
        power += -spec.static_force * road_rate - spec.k * g * slope * motion.v;
    }
    (energy, power)
}

/// Largest |E(t) − E(0) − W(t)| over the run, relative to the largest E.
fn balance_error(dt: f64) -> f64 {
    let mut config = SimulationConfig::paper_example2();
    let v = config.vehicles[0].two_axle_mut();
    // Undamped, with contact springs soft enough (1e8 N/m, 50 Hz wheel hop) for dt to resolve.
    (v.c1, v.c2, v.cx1, v.cx2) = (0.0, 0.0, 0.0, 0.0);
    (v.contact_k1, v.contact_k2, v.contact_kx1, v.contact_kx2) = (1e8, 1e8, 1e8, 1e8);
    config.vehicles[0].x0 = 14.0; // both axles on the span from t = 0 (the rear one at the left support)
    config.dt = dt;
    let mesh = Mesh::beam(40.0, 20, Section::PAPER, BeamSupports::SimplySupported);
    let mut sim = Simulation::with_mesh(config, mesh).unwrap();
    let (e0, mut p_prev) = energy_and_power(&sim);
    let (mut work, mut worst, mut peak) = (0.0, 0.0_f64, 0.0_f64);
    let steps = (0.85 / dt).round() as usize; // until the front axle nears the far support
    for _ in 0..steps {
        sim.step(dt, &[AccelerationInput::held(0.0)]).unwrap();
        let (e, p) = energy_and_power(&sim);
        work += 0.5 * (p_prev + p) * dt;
        p_prev = p;
        worst = worst.max((e - e0 - work).abs());
        peak = peak.max(e.abs());
    }
    worst / peak
}

#[test]
fn energy_balance_closes_at_second_order() {
    let coarse = balance_error(2e-4);
    let fine = balance_error(1e-4);
    eprintln!(
        "energy balance error: {coarse:.3e} (dt 2e-4), {fine:.3e} (dt 1e-4), ratio {:.2}",
        coarse / fine
    );
    assert!(fine < 1e-3, "relative energy balance error {fine:e}");
    assert!(
        coarse / fine > 3.0,
        "not second order: ratio {}",
        coarse / fine
    );
}
