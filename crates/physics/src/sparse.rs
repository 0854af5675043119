//! Sparse symmetric matrices of the bridge and their Cholesky factorization (faer).
//!
//! The fill-reducing ordering (AMD) and the symbolic factorization are computed once for a
//! sparsity pattern ([`Cholesky::new`]) and shared by the factorizations of other matrices of
//! the same pattern ([`Cholesky::with_pattern_of`]: the bridge's effective matrix for another
//! step length). Solves use a scratch buffer allocated once, so they never allocate.
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LltRef, SymbolicCholesky,
    SymmetricOrdering,
};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Conj, MatMut, Par, Side};
use std::sync::Arc;

use super::error::PhysicsError;

/// A compressed-sparse-column matrix (both triangles stored) with an allocation-free product.
#[derive(Debug, Clone, PartialEq)]
pub struct Csc {
    n: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    values: Vec<f64>,
}

impl Csc {
    /// Builds an `n × n` matrix from (row, col, value) entries; duplicates are summed.
    pub fn from_entries(n: usize, entries: &[(usize, usize, f64)]) -> Csc {
        let triplets: Vec<Triplet<usize, usize, f64>> = entries
            .iter()
            .map(|&(row, col, val)| Triplet { row, col, val })
            .collect();
        // Indices come from the mesh numbering, always < n: creation cannot fail.
        let m = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets)
            .unwrap_or_else(|_| unreachable!("mesh DOF indices are within the matrix"));
        let r = m.as_ref();
        Csc {
            n,
            col_ptr: r.symbolic().col_ptr().to_vec(),
            row_idx: r.symbolic().row_idx().to_vec(),
            values: r.val().to_vec(),
        }
    }

    /// The matrix order (number of rows = number of columns).
    pub fn n(&self) -> usize {
        self.n
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.values.len()
    }

    /// `y += alpha · A · x`, without allocating.
    pub fn mul_add(&self, alpha: f64, x: &[f64], y: &mut [f64]) {
        for (j, &xj) in x.iter().enumerate().take(self.n) {
            if xj == 0.0 {
                continue;
            }
            let s = alpha * xj;
            for k in self.col_ptr[j]..self.col_ptr[j + 1] {
                y[self.row_idx[k]] += self.values[k] * s;
            }
        }
    }

    /// Entry (i, j), zero where not stored (for tests).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        (self.col_ptr[j]..self.col_ptr[j + 1])
            .filter(|&k| self.row_idx[k] == i)
            .map(|k| self.values[k])
            .sum()
    }

    /// The lower triangle as (row, col, value) entries.
    pub fn lower_entries(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        (0..self.n).flat_map(move |j| {
            (self.col_ptr[j]..self.col_ptr[j + 1])
                .filter(move |&k| self.row_idx[k] >= j)
                .map(move |k| (self.row_idx[k], j, self.values[k]))
        })
    }

    /// All stored entries as (row, col, value).
    pub fn entries(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        (0..self.n).flat_map(move |j| {
            (self.col_ptr[j]..self.col_ptr[j + 1])
                .map(move |k| (self.row_idx[k], j, self.values[k]))
        })
    }
}

/// The lower triangle of an `n × n` matrix from its entries (duplicates summed).
fn lower_matrix(
    n: usize,
    lower: &[(usize, usize, f64)],
    matrix: &'static str,
) -> Result<SparseColMat<usize, f64>, PhysicsError> {
    let triplets: Vec<Triplet<usize, usize, f64>> = lower
        .iter()
        .map(|&(row, col, val)| Triplet { row, col, val })
        .collect();
    SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets)
        .map_err(|_| PhysicsError::NotPositiveDefinite { matrix })
}

/// The column pointers and row indices of a matrix.
fn pattern_of(a: &SparseColMat<usize, f64>) -> (Vec<usize>, Vec<usize>) {
    let s = a.symbolic();
    (s.col_ptr().to_vec(), s.row_idx().to_vec())
}

/// A sparse Cholesky factorization `A = L Lᵀ` of a symmetric positive definite matrix, with
/// its scratch space, ready for allocation-free solves.
pub struct Cholesky {
    /// The ordering and the symbolic factorization, shared with the factors of the same
    /// pattern.
    symbolic: Arc<SymbolicCholesky<usize>>,
    /// The pattern of the factorized matrix's lower triangle (column pointers, row indices).
    pattern: Arc<(Vec<usize>, Vec<usize>)>,
    values: Vec<f64>,
    scratch: MemBuffer,
}

impl std::fmt::Debug for Cholesky {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Cholesky")
            .field("n", &self.n())
            .field("factor_nnz", &self.values.len())
            .finish()
    }
}

impl Cholesky {
    /// Orders (AMD), analyses and factorizes the matrix given by its lower-triangle entries.
    pub fn new(
        n: usize,
        lower: &[(usize, usize, f64)],
        matrix: &'static str,
    ) -> Result<Cholesky, PhysicsError> {
        let a = lower_matrix(n, lower, matrix)?;
        let symbolic = factorize_symbolic_cholesky(
            a.symbolic(),
            Side::Lower,
            SymmetricOrdering::Amd,
            CholeskySymbolicParams::default(),
        )
        .map_err(|_| PhysicsError::NotPositiveDefinite { matrix })?;
        Cholesky::numeric(Arc::new(symbolic), Arc::new(pattern_of(&a)), &a, matrix)
    }

    /// Factorizes another matrix, given as for [`Cholesky::new`], with this factor's ordering
    /// and symbolic factorization when its pattern is the same (the numeric factorization
    /// only), or from scratch when it is not.
    pub fn with_pattern_of(
        &self,
        lower: &[(usize, usize, f64)],
        matrix: &'static str,
    ) -> Result<Cholesky, PhysicsError> {
        let a = lower_matrix(self.n(), lower, matrix)?;
        if pattern_of(&a) != *self.pattern {
            return Cholesky::new(self.n(), lower, matrix);
        }
        Cholesky::numeric(self.symbolic.clone(), self.pattern.clone(), &a, matrix)
    }

    /// True when `other` shares this factor's symbolic factorization.
    pub fn shares_symbolic_with(&self, other: &Cholesky) -> bool {
        Arc::ptr_eq(&self.symbolic, &other.symbolic)
    }

    fn numeric(
        symbolic: Arc<SymbolicCholesky<usize>>,
        pattern: Arc<(Vec<usize>, Vec<usize>)>,
        a: &SparseColMat<usize, f64>,
        matrix: &'static str,
    ) -> Result<Cholesky, PhysicsError> {
        let factor_req =
            symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default());
        let solve_req = symbolic.solve_in_place_scratch::<f64>(1, Par::Seq);
        let scratch = MemBuffer::new(factor_req.or(solve_req));
        let mut chol = Cholesky {
            values: vec![0.0; symbolic.len_val()],
            symbolic,
            pattern,
            scratch,
        };
        chol.refactor(a, matrix)?;
        Ok(chol)
    }

    fn refactor(
        &mut self,
        a: &SparseColMat<usize, f64>,
        matrix: &'static str,
    ) -> Result<(), PhysicsError> {
        let stack = MemStack::new(&mut self.scratch);
        self.symbolic
            .factorize_numeric_llt(
                &mut self.values,
                a.as_ref(),
                Side::Lower,
                LltRegularization::default(),
                Par::Seq,
                stack,
                Default::default(),
            )
            .map(|_| ())
            .map_err(|_| PhysicsError::NotPositiveDefinite { matrix })
    }

    /// The order of the factorized matrix.
    pub fn n(&self) -> usize {
        self.symbolic.nrows()
    }

    /// Number of stored values of the factor L.
    pub fn factor_nnz(&self) -> usize {
        self.values.len()
    }

    /// Solves `A x = b` in place (`rhs` holds b on entry, x on exit), without allocating.
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) {
        let n = rhs.len();
        let llt = LltRef::<'_, usize, f64>::new(&self.symbolic, &self.values);
        let stack = MemStack::new(&mut self.scratch);
        llt.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(rhs, n, 1),
            Par::Seq,
            stack,
        );
    }
}
