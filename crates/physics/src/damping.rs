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
use super::dense_eigen;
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
    let (values, _) = subspace_iteration(bridge, count, false)?;
    Ok(values.iter().map(|&l| l.max(0.0).sqrt()).collect())
}

/// Bridges up to this many DOFs, or with a wanted subspace over half of them, have their
/// modes from a dense eigensolve in [`lowest_modes`].
const DENSE_MODES_UP_TO: usize = 600;

/// The most work (in units of `n³` for the dense solve, `n·p²` per iteration for the subspace
/// iteration) that [`lowest_modes`] takes on: 54–86 s and 1.2 GB on the machine of
/// docs/performance.md (601 modes of a 300-span viaduct). Beyond it the request is refused
/// rather than stalling an importer's initialization for minutes.
pub const MODES_WORK_LIMIT: f64 = 3e10;

/// The work of [`lowest_modes`] for `count` modes of a bridge of `n` DOFs, in the units of
/// [`MODES_WORK_LIMIT`].
pub fn modes_work(n: usize, count: usize) -> f64 {
    let count = count.min(n);
    if dense_modes(n, count) {
        (n as f64).powi(3)
    } else {
        let p = (2 * count).max(count + 8).min(n) as f64;
        n as f64 * p * p
    }
}

fn dense_modes(n: usize, count: usize) -> bool {
    n <= DENSE_MODES_UP_TO || 4 * count >= n
}

/// The `count` (at most the DOF count) lowest eigenpairs of `K φ = ω² M φ`: the eigenvalues
/// ω² ascending, and the mode shapes as the columns of an `n × count` matrix, M-orthonormal
/// (`Φᵀ M Φ = I`). A subspace of `count` plus a margin converges on them (see the module
/// comment); with the margin reaching every DOF the subspace is the whole space and the pairs
/// are exact after one Rayleigh–Ritz step.
///
/// Small bridges, and subspaces over half the DOFs, take a dense solve of the whole pencil
/// instead: there the iteration's `K⁻¹ M X` squeezes the stiff axial modes by 1e-10 against
/// the first bending ones and the projected mass loses its rank.
pub fn lowest_modes(
    bridge: &BridgeMatrices,
    count: usize,
) -> Result<(Vec<f64>, DMatrix<f64>), PhysicsError> {
    let n = bridge.stiffness.n();
    let count = count.min(n);
    if dense_modes(n, count) {
        let dense = |a: &super::sparse::Csc| DMatrix::from_fn(n, n, |i, j| a.get(i, j));
        let (values, vectors) = dense_eigen::generalized_symmetric_eigen(
            &dense(&bridge.stiffness),
            &dense(&bridge.mass),
        )
        .ok_or(PhysicsError::NotPositiveDefinite {
            matrix: "bridge mass",
        })?;
        return Ok((
            values[..count].to_vec(),
            vectors.columns(0, count).into_owned(),
        ));
    }
    subspace_iteration(bridge, count, true)
}

/// Bathe's subspace iteration for the `count` lowest pairs. With `scale_columns` (the modal
/// basis) the columns of `K⁻¹ M X` are normalized before the projection (the same span, a
/// better conditioned projected mass when many modes are wanted) and the dense algebra runs
/// on faer; the Rayleigh frequencies are found without either, as they always were.
fn subspace_iteration(
    bridge: &BridgeMatrices,
    count: usize,
    scale_columns: bool,
) -> Result<(Vec<f64>, DMatrix<f64>), PhysicsError> {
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
        let mut y = apply(&bridge.mass, &x);
        let mut z = DMatrix::<f64>::zeros(n, p);
        for j in 0..p {
            column.copy_from_slice(y.column(j).as_slice());
            k_factor.solve_in_place(&mut column);
            if scale_columns {
                let norm = column.iter().map(|c| c * c).sum::<f64>().sqrt();
                if norm > 0.0 {
                    column.iter_mut().for_each(|c| *c /= norm);
                    y.column_mut(j).iter_mut().for_each(|c| *c /= norm);
                }
            }
            z.column_mut(j).copy_from_slice(&column);
        }
        // Projected pencil K_r = Zᵀ K Z = Zᵀ Y (Bathe: no product with K, whose axial terms
        // would cancel in it), M_r = Zᵀ M Z.
        let mz = apply(&bridge.mass, &z);
        // The many modes of a modal basis take faer's blocked kernels (`dense_eigen`); the
        // Rayleigh frequencies keep the arithmetic they always had.
        let (values, vectors) = if scale_columns {
            let k_r = symmetrize(dense_eigen::gram(&z, &y));
            let m_r = symmetrize(dense_eigen::gram(&z, &mz));
            let pairs = dense_eigen::generalized_symmetric_eigen(&k_r, &m_r);
            pairs.map(|(values, vectors)| (values, dense_eigen::product(&z, &vectors)))
        } else {
            let k_r = symmetrize(z.transpose() * &y);
            let m_r = symmetrize(z.transpose() * mz);
            generalized_symmetric_eigen(&k_r, &m_r).map(|(values, vectors)| (values, z * vectors))
        }
        .ok_or(PhysicsError::NotPositiveDefinite {
            matrix: "projected bridge mass",
        })?;
        x = vectors;
        let change =
            |tol: f64| (0..count).all(|i| (values[i] - previous[i]).abs() <= tol * values[i].abs());
        let converged = change(1e-12);
        settled = if change(FLOOR_CHANGE) { settled + 1 } else { 0 };
        previous.copy_from_slice(&values[..count]);
        if (converged && iteration > 1) || settled >= FLOOR_ITERATIONS {
            return Ok((previous, x.columns(0, count).into_owned()));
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
