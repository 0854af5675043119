//! The Rayleigh damping the simulation builds gives the requested ratio ζ on the bridge's
//! first two modes, computed from the assembled matrices: the modes come from a dense solve of
//! the whole pencil (K, M) (nalgebra's symmetric eigen solver on L⁻¹·K·L⁻ᵀ, M = L·Lᵀ),
//! independent of the subspace iteration that sets the coefficients, and each mode's ratio is
//! ζ_i = φᵢᵀ·C·φᵢ / (2·ω_i·φᵢᵀ·M·φᵢ) with C = a·M + b·K. A missed or wrong mode in the
//! subspace iteration (the frame's sway mode, say) would give another ratio on the true mode.
use nalgebra::{DMatrix, DVector, SymmetricEigen};
use vbi_physics::{BridgeConfig, Simulation, SimulationConfig};

/// Dense copy of a sparse matrix of the bridge.
fn dense(n: usize, get: impl Fn(usize, usize) -> f64) -> DMatrix<f64> {
    DMatrix::from_fn(n, n, get)
}

/// (ζ on modes 1, 2, 3, and the relative rounding bound of the dense eigenvalues).
fn modal_ratios(bridge: BridgeConfig, zeta: f64) -> ([f64; 3], f64) {
    let config = SimulationConfig {
        bridge: BridgeConfig {
            damping_ratio: zeta,
            ..bridge
        },
        ..SimulationConfig::paper_example2()
    };
    let sim = Simulation::new(config).unwrap();
    let m = sim.bridge_matrices();
    let n = m.mass.n();
    let (k, mass) = (
        dense(n, |i, j| m.stiffness.get(i, j)),
        dense(n, |i, j| m.mass.get(i, j)),
    );
    let r = sim.rayleigh();
    let c = &mass * r.mass + &k * r.stiffness;
    let l = mass.clone().cholesky().expect("M is SPD").unpack();
    let l_inv = l.try_inverse().expect("L is invertible");
    let a = &l_inv * &k * l_inv.transpose();
    let eig = SymmetricEigen::new((&a + a.transpose()) * 0.5);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let lambda_max = eig.eigenvalues[order[n - 1]];
    let mut ratios = [0.0; 3];
    for (mode, ratio) in ratios.iter_mut().enumerate() {
        let phi: DVector<f64> = l_inv.transpose() * eig.eigenvectors.column(order[mode]);
        let (phi_m, phi_k, phi_c) = (
            (phi.transpose() * &mass * &phi)[0],
            (phi.transpose() * &k * &phi)[0],
            (phi.transpose() * &c * &phi)[0],
        );
        let omega = (phi_k / phi_m).sqrt();
        *ratio = phi_c / (2.0 * omega * phi_m);
    }
    // A backward-stable dense solver errs on an eigenvalue by about n·ε·λ_max; relative to
    // the first mode that is n·ε·λ_max/λ_1 (the frame's axial modes make λ_max/λ_1 large).
    let bound = n as f64 * f64::EPSILON * lambda_max / eig.eigenvalues[order[0]];
    (ratios, bound)
}

#[test]
fn rayleigh_damping_gives_the_requested_ratio_on_the_first_two_modes() {
    for (name, bridge) in [
        ("example 1", BridgeConfig::paper_example1()),
        ("example 2", BridgeConfig::paper_example2()),
    ] {
        for zeta in [0.02, 0.05] {
            let (ratios, rounding) = modal_ratios(bridge.clone(), zeta);
            eprintln!("{name}, ζ = {zeta}: modal ratios {ratios:?}, rounding bound {rounding:.1e}");
            // ζ(ω) = (a/ω + b·ω)/2 is stationary nowhere near ω₁, ω₂, so a relative error δ of
            // the dense ω (half that of ω²) gives at most δ in ζ; the subspace iteration that set
            // a and b stops at 1e-12 relative change of ω².
            let tolerance = rounding.max(1e-12) + 1e-12;
            for (mode, ratio) in ratios[..2].iter().enumerate() {
                assert!(
                    (ratio - zeta).abs() <= tolerance * zeta,
                    "{name}: mode {} has ζ = {ratio} for {zeta} (tolerance {tolerance:.1e})",
                    mode + 1
                );
            }
            // Above ω₂ the stiffness-proportional part dominates: more damping than asked.
            assert!(ratios[2] > zeta, "{name}: mode 3 has ζ = {}", ratios[2]);
        }
    }
}
