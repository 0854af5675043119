//! The dense products and the projected eigenproblem of the modal basis's subspace iteration
//! ([`crate::damping::lowest_modes`]), on faer's blocked kernels: at hundreds of modes these
//! take most of the eigensolve, and faer's cache-blocked products and tridiagonal eigensolver
//! take about half the time of nalgebra's. The matrices stay nalgebra's (column-major, so
//! faer reads and writes them in place).
use faer::linalg::matmul::matmul;
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Accum, MatMut, MatRef, Par, Side};
use nalgebra::DMatrix;

fn view(a: &DMatrix<f64>) -> MatRef<'_, f64> {
    MatRef::from_column_major_slice(a.as_slice(), a.nrows(), a.ncols())
}

fn view_mut(a: &mut DMatrix<f64>) -> MatMut<'_, f64> {
    let (rows, cols) = a.shape();
    MatMut::from_column_major_slice_mut(a.as_mut_slice(), rows, cols)
}

/// `aᵀ b`.
pub fn gram(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(a.ncols(), b.ncols());
    matmul(
        view_mut(&mut out),
        Accum::Replace,
        view(a).transpose(),
        view(b),
        1.0,
        Par::Seq,
    );
    out
}

/// `a b`.
pub fn product(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(a.nrows(), b.ncols());
    matmul(
        view_mut(&mut out),
        Accum::Replace,
        view(a),
        view(b),
        1.0,
        Par::Seq,
    );
    out
}

/// Eigenvalues (ascending) and M-orthonormal eigenvectors of the dense pencil (K, M), both
/// symmetric and M positive definite: with `M = L Lᵀ`, the eigenpairs `(λ, v)` of
/// `L⁻¹ K L⁻ᵀ` give `φ = L⁻ᵀ v`. `None` when M is not positive definite or the
/// eigensolver fails.
pub fn generalized_symmetric_eigen(
    k: &DMatrix<f64>,
    m: &DMatrix<f64>,
) -> Option<(Vec<f64>, DMatrix<f64>)> {
    let llt = view(m).llt(Side::Lower).ok()?;
    let l = llt.L();
    // A = L⁻¹ K L⁻ᵀ: L⁻¹ K, transposed (K is symmetric), and L⁻¹ again.
    let mut a = k.clone();
    solve_lower_triangular_in_place(l, view_mut(&mut a), Par::Seq);
    a.transpose_mut();
    solve_lower_triangular_in_place(l, view_mut(&mut a), Par::Seq);
    let a = (&a + a.transpose()) * 0.5;
    let eig = view(&a).self_adjoint_eigen(Side::Lower).ok()?;
    let values: Vec<f64> = (0..a.nrows()).map(|i| eig.S()[i]).collect();
    let u = eig.U();
    let mut vectors = DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| u[(i, j)]);
    solve_upper_triangular_in_place(l.transpose(), view_mut(&mut vectors), Par::Seq);
    Some((values, vectors))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_the_reference_solve() {
        // A small pencil with a well-spread spectrum.
        let n = 12;
        let k = DMatrix::from_fn(n, n, |i, j| match i.abs_diff(j) {
            0 => 4.0 + i as f64,
            1 => -1.0,
            _ => 0.0,
        });
        let m = DMatrix::from_fn(n, n, |i, j| match i.abs_diff(j) {
            0 => 2.0,
            1 => 0.5,
            _ => 0.0,
        });
        let (values, vectors) = generalized_symmetric_eigen(&k, &m).unwrap();
        let (reference, _) = crate::damping::generalized_symmetric_eigen(&k, &m).unwrap();
        for (a, b) in values.iter().zip(&reference) {
            assert!((a - b).abs() < 1e-12 * b.abs(), "{a} against {b}");
        }
        // M-orthonormal, and K φ = λ M φ.
        let identity = gram(&vectors, &product(&m, &vectors));
        assert!((identity - DMatrix::identity(n, n)).amax() < 1e-12);
        for (j, &l) in values.iter().enumerate() {
            let residual = &k * vectors.column(j) - &m * vectors.column(j) * l;
            assert!(residual.amax() < 1e-11 * l.abs());
        }
    }
}
