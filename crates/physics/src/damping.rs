//! Rayleigh damping `C = a·M + b·K` with the damping ratio ζ on the first two natural
//! frequencies ω₁, ω₂: `a = 2ζ·ω₁ω₂/(ω₁ + ω₂)`, `b = 2ζ/(ω₁ + ω₂)`.
//!
//! The frequencies come from the generalized eigenproblem `K φ = ω² M φ`, solved by subspace
//! iteration with the sparse Cholesky factor of K (Bathe's method): `X ← K⁻¹ M X`, then a
//! Rayleigh–Ritz step on the small projected pencil. It scales to the largest viaducts, unlike a
//! dense solve.
//!
//! Stopping: the wanted eigenvalues change by at most 1e-12 of themselves from one iteration to
//! the next. The projected stiffness is Bathe's `Zᵀ·(M X)`, which equals `Zᵀ K Z` because
//! `Z = K⁻¹ M X`, without the product with K: on stiff, finely meshed bridges (68 elements per
//! 15 m pier, EA/L ≈ 1.8e11 N/m per pier element against the deck's bending) that product
//! cancelled and left the Ritz values jittering at about 1e-10 of themselves, so the 1e-12
//! rule never held and the bridge was refused after 500 iterations. With `Zᵀ·(M X)` they
//! settle in 5 iterations up to 600 elements per pier. As a safety net the iteration also stops
//! when they have stayed within `FLOOR_CHANGE` of themselves for `FLOOR_ITERATIONS` iterations
//! in a row: ten digits of ω are far more than the Rayleigh coefficients need.
use nalgebra::{DMatrix, SymmetricEigen};

use super::assembly::BridgeMatrices;
use super::error::PhysicsError;
use super::sparse::Cholesky;

/// Relative change of an eigenvalue between iterations that counts as settled at round-off.
const FLOOR_CHANGE: f64 = 1e-9;
/// Consecutive iterations within `FLOOR_CHANGE` that end the iteration at round-off.
const FLOOR_ITERATIONS: usize = 10;
/// Iterations after which the solve is refused.
const MAX_ITERATIONS: usize = 500;

/// Rayleigh coefficients: C = `mass`·M + `stiffness`·K.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Rayleigh {
    /// a (1/s).
    pub mass: f64,
    /// b (s).
    pub stiffness: f64,
}

impl Rayleigh {
    /// The coefficients that give ratio `zeta` at `omega1` and `omega2` (rad/s).
    pub fn from_two_frequencies(zeta: f64, omega1: f64, omega2: f64) -> Rayleigh {
        Rayleigh {
            mass: 2.0 * zeta * omega1 * omega2 / (omega1 + omega2),
            stiffness: 2.0 * zeta / (omega1 + omega2),
        }
    }
}

/// The `count` lowest natural circular frequencies ω (rad/s) of the bridge, ascending.
pub fn natural_frequencies(
    bridge: &BridgeMatrices,
    count: usize,
) -> Result<Vec<f64>, PhysicsError> {
    let n = bridge.stiffness.n();
    let count = count.min(n);
    let p = (2 * count).max(count + 8).min(n);
    let k_lower: Vec<_> = bridge.stiffness.lower_entries().collect();
    let mut k_factor = Cholesky::new(n, &k_lower, "bridge stiffness")?;
    // Start vectors: the diagonal ratios of M and K pick out the flexible DOFs (Bathe), plus
    // smooth patterns so that no mode is orthogonal to the start space.
    let mut x = DMatrix::<f64>::zeros(n, p);
    for i in 0..n {
        let (mi, ki) = (bridge.mass.get(i, i), bridge.stiffness.get(i, i));
        x[(i, 0)] = mi;
        for j in 1..p {
            x[(i, j)] =
                if ki > 0.0 { mi / ki } else { 1.0 } * ((i * (j + 1)) as f64 * 0.618_034).sin();
        }
    }
    let mut previous = vec![f64::INFINITY; count];
    let mut column = vec![0.0; n];
    let mut settled = 0;
    for iteration in 1..=MAX_ITERATIONS {
        // Y = M X, Z = K⁻¹ Y.
        let y = apply(&bridge.mass, &x);
        let mut z = DMatrix::<f64>::zeros(n, p);
        for j in 0..p {
            column.copy_from_slice(y.column(j).as_slice());
            k_factor.solve_in_place(&mut column);
            z.column_mut(j).copy_from_slice(&column);
        }
        // Projected pencil K_r = Zᵀ K Z = Zᵀ Y (Bathe: no product with K, whose axial terms
        // would cancel in it), M_r = Zᵀ M Z.
        let mz = apply(&bridge.mass, &z);
        let k_r = symmetrize(z.transpose() * &y);
        let m_r = symmetrize(z.transpose() * mz);
        let (values, vectors) =
            generalized_symmetric_eigen(&k_r, &m_r).ok_or(PhysicsError::NotPositiveDefinite {
                matrix: "projected bridge mass",
            })?;
        x = z * vectors;
        let change =
            |tol: f64| (0..count).all(|i| (values[i] - previous[i]).abs() <= tol * values[i].abs());
        let converged = change(1e-12);
        settled = if change(FLOOR_CHANGE) { settled + 1 } else { 0 };
        previous.copy_from_slice(&values[..count]);
        if (converged && iteration > 1) || settled >= FLOOR_ITERATIONS {
            return Ok(previous.iter().map(|&l| l.max(0.0).sqrt()).collect());
        }
    }
    Err(PhysicsError::EigenNotConverged {
        iterations: MAX_ITERATIONS,
    })
}

fn apply(a: &super::sparse::Csc, x: &DMatrix<f64>) -> DMatrix<f64> {
    let mut out = DMatrix::<f64>::zeros(x.nrows(), x.ncols());
    for j in 0..x.ncols() {
        let mut col = vec![0.0; x.nrows()];
        a.mul_add(1.0, x.column(j).as_slice(), &mut col);
        out.column_mut(j).copy_from_slice(&col);
    }
    out
}

fn symmetrize(a: DMatrix<f64>) -> DMatrix<f64> {
    (&a + a.transpose()) * 0.5
}

/// Eigenvalues (ascending) and M-orthonormal eigenvectors of the dense pencil (K, M), M SPD.
pub fn generalized_symmetric_eigen(
    k: &DMatrix<f64>,
    m: &DMatrix<f64>,
) -> Option<(Vec<f64>, DMatrix<f64>)> {
    let l = m.clone().cholesky()?.unpack();
    let l_inv = l.clone().try_inverse()?;
    let a = symmetrize(&l_inv * k * l_inv.transpose());
    let eig = SymmetricEigen::new(a);
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let values = order.iter().map(|&i| eig.eigenvalues[i]).collect();
    let mut vectors = DMatrix::<f64>::zeros(k.nrows(), order.len());
    for (c, &i) in order.iter().enumerate() {
        vectors.column_mut(c).copy_from(&eig.eigenvectors.column(i));
    }
    Some((values, l_inv.transpose() * vectors))
}
