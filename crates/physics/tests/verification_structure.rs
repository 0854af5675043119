//! The bridge's finite elements against closed-form structural mechanics:
//! - Euler–Bernoulli natural frequencies of a simply supported beam, ω_n = (nπ/L)²·√(EI/m), and
//!   of a cantilever pier, ω₁ = 1.8751²·√(EI/(m L⁴)) (e.g. Clough & Penzien, Dynamics of
//!   Structures, ch. 18);
//! - the midspan deflection of a simply supported beam under a central point load, PL³/(48EI);
//! - the sway stiffness of a fixed-base portal frame, derived below by slope-deflection.
use vbi_physics::assembly::BridgeMatrices;
use vbi_physics::damping::natural_frequencies;
use vbi_physics::mesh::{BeamSupports, Mesh, U, W};
use vbi_physics::sparse::Cholesky;
use vbi_physics::{BridgeConfig, Section};

const SECTION: Section = Section::PAPER;

fn ei() -> f64 {
    SECTION.e * SECTION.inertia
}

#[test]
fn simply_supported_beam_first_three_frequencies() {
    let length = 40.0;
    let exact = |n: f64| {
        (n * std::f64::consts::PI / length).powi(2) * (ei() / SECTION.mass_per_length).sqrt()
    };
    let mut errors = Vec::new();
    for elements in [5, 10, 20] {
        let mesh = Mesh::beam(length, elements, SECTION, BeamSupports::SimplySupported);
        let omega = natural_frequencies(&BridgeMatrices::assemble(&mesh), 3).unwrap();
        let error: Vec<f64> = (0..3)
            .map(|i| (omega[i] - exact(i as f64 + 1.0)) / exact(i as f64 + 1.0))
            .collect();
        eprintln!("{elements} elements: relative errors {error:?}");
        errors.push(error);
    }
    // Consistent-mass Hermite elements converge from above at order h⁴; with 20 elements the
    // measured errors are 4.2e-7, 6.7e-6 and 3.4e-5 for modes 1–3 (they grow like n⁴).
    for (i, e) in errors[2].iter().enumerate() {
        assert!(
            *e > 0.0 && *e < 1e-4,
            "mode {}: relative error {e:e} with 20 elements",
            i + 1
        );
    }
    for (mode, (coarse, fine)) in errors[1].iter().zip(&errors[2]).enumerate() {
        let ratio = coarse / fine;
        assert!(
            ratio > 12.0,
            "mode {}: error ratio {ratio} under halving, expected ~16",
            mode + 1
        );
    }
}

#[test]
fn cantilever_pier_first_sway_frequency() {
    let height: f64 = 15.0;
    let exact = 1.8751_f64.powi(2) * (ei() / (SECTION.mass_per_length * height.powi(4))).sqrt();
    let mut previous = f64::INFINITY;
    for elements in [4, 8, 16] {
        let mesh = Mesh::cantilever_pier(height, elements, SECTION);
        let omega = natural_frequencies(&BridgeMatrices::assemble(&mesh), 1).unwrap()[0];
        let error = (omega - exact) / exact;
        assert!(
            error < previous,
            "not converging: {error:e} after {previous:e}"
        );
        previous = error;
    }
    // 1.8751 is itself rounded to 5 digits (1.875104…): 1e-5 relative.
    assert!(
        previous.abs() < 2e-5,
        "relative error {previous:e} with 16 elements"
    );
}

/// Solves K d = f for the mesh with `loads` of (node, dof, value).
fn static_solve(mesh: &Mesh, loads: &[(usize, usize, f64)]) -> Vec<f64> {
    let matrices = BridgeMatrices::assemble(mesh);
    let lower: Vec<_> = matrices.stiffness.lower_entries().collect();
    let mut factor = Cholesky::new(mesh.n_free, &lower, "stiffness").unwrap();
    let mut f = vec![0.0; mesh.n_free];
    for &(node, dof, value) in loads {
        f[mesh.dofs[node][dof].unwrap()] += value;
    }
    factor.solve_in_place(&mut f);
    f
}

#[test]
fn simply_supported_midspan_point_load() {
    let (length, p) = (40.0, -1e5);
    let mesh = Mesh::beam(length, 6, SECTION, BeamSupports::SimplySupported);
    let d = static_solve(&mesh, &[(3, W, p)]);
    let exact = p * length.powi(3) / (48.0 * ei());
    let w = d[mesh.dofs[3][W].unwrap()];
    // Hermite elements are exact at the nodes for nodal loads.
    assert!(
        (w - exact).abs() < 1e-10 * exact.abs(),
        "w = {w}, PL³/48EI = {exact}"
    );
}

#[test]
fn portal_frame_sway_stiffness() {
    // A fixed-base portal: two columns (height h, c = EI_c/h) and a beam (length L,
    // b = EI_b/L), rigid joints, a horizontal load H at the beam level. Slope-deflection with
    // inextensible members, joint rotations θ (equal in sway) and sway Δ:
    //   column top moment  c(4θ − 6Δ/h), base moment c(2θ − 6Δ/h), shear c(12Δ/h − 6θ)/h;
    //   beam end moment    (2b)(2θ + θ) = 6bθ.
    // Joint equilibrium c(4θ − 6Δ/h) + 6bθ = 0 gives θ = 6cΔ / (h(4c + 6b)); the storey shear
    // H = 2c(12Δ/h − 6θ)/h then gives k = H/Δ = (24c/h²)(c + 6b)/(4c + 6b)
    //   = (24 EI_c/h³)(6ρ + 1)/(6ρ + 4) with ρ = b/c.
    let (span, h) = (40.0, 15.0);
    let stiff_axially = Section {
        area: 1e4,
        ..SECTION
    };
    let cfg = BridgeConfig {
        n_spans: 1,
        span_length: span,
        pier_height: h,
        elements_per_span: 6,
        elements_per_pier: 4,
        deck: stiff_axially,
        pier: stiff_axially,
        damping_ratio: 0.0,
    };
    let mesh = Mesh::viaduct(&cfg);
    let load = 1e5;
    let d = static_solve(&mesh, &[(0, U, load)]);
    let sway = d[mesh.dofs[0][U].unwrap()];
    let (c, b) = (ei() / h, ei() / span);
    let rho = b / c;
    let k_exact = 24.0 * ei() / h.powi(3) * (6.0 * rho + 1.0) / (6.0 * rho + 4.0);
    let k = load / sway;
    // Axial strains are 1e4 times smaller than with the real section: 1e-6 relative.
    assert!(
        (k - k_exact).abs() < 1e-6 * k_exact,
        "k = {k:e}, slope-deflection {k_exact:e}"
    );
}

/// Example 2's frame with 68 elements per 15 m pier: with the projected stiffness formed as
/// Zᵀ K Z the Ritz values jittered at about 1e-10 of themselves (each pier element's axial
/// stiffness EA/L ≈ 1.8e11 N/m against the deck's bending cancels in the product), the 1e-12
/// rule never held and the bridge was refused after 500 iterations (found by fuzzing,
/// docs/reliability.md); Bathe's Zᵀ (M X) settles. The two lowest frequencies equal those of a
/// dense solve of the whole pencil to 1e-9 of themselves (the dense solve's own rounding on
/// this conditioning is of that order; measured 8.8e-11 and 2e-12): the largest
/// eigenvalues μ = 1/ω² of L⁻¹ M L⁻ᵀ (K = L Lᵀ, nalgebra's Cholesky and symmetric eigen, an
/// independent method), which a dense solve gets to about 1e-15 of μ₁ and so of ω₁².
#[test]
fn finely_meshed_piers_settle_at_round_off() {
    use nalgebra::{DMatrix, SymmetricEigen};

    let cfg = BridgeConfig {
        elements_per_pier: 68,
        ..BridgeConfig::paper_example2()
    };
    let matrices = BridgeMatrices::assemble(&Mesh::viaduct(&cfg));
    let omega = natural_frequencies(&matrices, 2).expect("the solve settles");
    let n = matrices.stiffness.n();
    let dense = |a: &vbi_physics::sparse::Csc| DMatrix::from_fn(n, n, |i, j| a.get(i, j));
    let l = dense(&matrices.stiffness).cholesky().unwrap().l();
    let l_inv_m = l.solve_lower_triangular(&dense(&matrices.mass)).unwrap();
    let b = l.solve_lower_triangular(&l_inv_m.transpose()).unwrap();
    let mut mu: Vec<f64> = SymmetricEigen::new((&b + b.transpose()) * 0.5)
        .eigenvalues
        .iter()
        .copied()
        .collect();
    mu.sort_by(|a, b| b.total_cmp(a));
    for (k, w) in omega.iter().enumerate() {
        let exact = 1.0 / mu[k].sqrt();
        eprintln!(
            "mode {}: {w} rad/s, dense {exact}, relative {:e}",
            k + 1,
            (w - exact) / exact
        );
        assert!(
            ((w - exact) / exact).abs() < 1e-9,
            "mode {}: {w} against the dense {exact}",
            k + 1
        );
    }
}
