//! Solving with the bridge's effective matrix `A_b = k_scale·K + m_scale·M`: one interface,
//! two implementations, chosen by the bridge's size or by configuration ([`BridgeSolve`]).
//!
//! - **Sparse**: the sparse Cholesky factor of `A_b` ([`Cholesky`]). A step forms
//!   `f_b = M·p_m (+ b·K·p_c)` with sparse products and solves with the factor: two
//!   triangular sweeps, each a chain of dependent multiply-adds over the factor's nonzeros.
//! - **Dense**, for small bridges: the columns of `A_b⁻¹` and of `A_b⁻¹ M` (and `A_b⁻¹ K` with
//!   stiffness-proportional damping) are computed once per step length, one sparse solve
//!   each. A step's free response `A_b⁻¹ (M·p_m + b·K·p_c)` is then one dense product, whose
//!   multiply-adds are independent and run in SIMD lanes, in place of the sparse product and
//!   the two sweeps. It costs n² values of memory per matrix, so it is chosen only up to
//!   [`DENSE_UP_TO`] DOFs.
//!
//! Both give the columns of `A_b⁻¹` that the low-rank contact correction caches; the dense
//! one's are the sparse solves of the unit vectors, so the two give those columns to the bit.
//! The free response differs between them by rounding only (the same sums, in another order).
use crate::assembly::BridgeMatrices;
use crate::error::PhysicsError;
use crate::sparse::{Cholesky, Csc};

/// Which solver the low-rank path uses for the bridge's effective matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BridgeSolve {
    /// Dense up to [`DENSE_UP_TO`] bridge DOFs, sparse above.
    Auto,
    /// Always the sparse Cholesky factor: the default, whose results are those of the golden
    /// baseline (the dense path moves an acceleration at dt = 1e-4 by 5e-7 of its peak, its
    /// rounding amplified by 4/dt², above the baseline's rule of 1e-9).
    #[default]
    Sparse,
    /// Always the dense inverse (n² values per matrix: for small bridges only).
    Dense,
}

/// The largest bridge (free DOFs) that [`BridgeSolve::Auto`] solves densely. The dense
/// product reads n² values a step (69 kB at example 2's 93 DOFs, from L2), against the sparse
/// path's ~2·nnz(L) + nnz(M) in chains of dependent multiply-adds; measured on example 2's
/// bridge under mesh refinement (`cargo bench --bench step_time -- --filter dense`), the dense
/// step is 8–18 % faster at 93 DOFs and no faster from 111 on (docs/performance.md, "The bridge
/// solve").
pub const DENSE_UP_TO: usize = 100;

/// A solver for the bridge's effective matrix (see the module's documentation).
#[derive(Debug)]
pub enum BridgeFactor {
    /// The sparse Cholesky factor.
    Sparse(Cholesky),
    /// The dense inverse and the dense responses to the predictors (with the sparse factor
    /// they were solved with, whose ordering later factors share).
    Dense(Box<DenseInverse>, Cholesky),
}

/// `A_b⁻¹`, `A_b⁻¹ M` and, with stiffness-proportional damping, `A_b⁻¹ K`, dense and
/// column-major (column j of `A_b⁻¹ M` is the displacement that the inertia of a unit
/// predictor at DOF j causes).
#[derive(Debug)]
pub struct DenseInverse {
    n: usize,
    inverse: Vec<f64>,
    mass_response: Vec<f64>,
    stiffness_response: Option<Vec<f64>>,
    /// The right-hand side of a solve, which the product cannot overwrite as it reads it.
    scratch: Vec<f64>,
}

impl BridgeFactor {
    /// Factorizes `A_b` given by its lower-triangle entries (`lower`, duplicates summed) and,
    /// for the dense choice, forms its inverse and the responses to M (and to K when
    /// `stiffness_damping`). With a `template` (the factor for another step length) the
    /// ordering and the symbolic factorization are its own: only the numeric one is redone.
    pub fn new(
        choice: BridgeSolve,
        bridge: &BridgeMatrices,
        lower: &[(usize, usize, f64)],
        stiffness_damping: bool,
        template: Option<&BridgeFactor>,
    ) -> Result<BridgeFactor, PhysicsError> {
        let n = bridge.mass.n();
        const NAME: &str = "bridge effective";
        let mut factor = match template {
            Some(t) => t.sparse().with_pattern_of(lower, NAME)?,
            None => Cholesky::new(n, lower, NAME)?,
        };
        let dense = match choice {
            BridgeSolve::Auto => n <= DENSE_UP_TO,
            BridgeSolve::Sparse => false,
            BridgeSolve::Dense => true,
        };
        if !dense {
            return Ok(BridgeFactor::Sparse(factor));
        }
        let mut inverse = vec![0.0; n * n];
        for (j, column) in inverse.chunks_exact_mut(n.max(1)).enumerate() {
            column[j] = 1.0;
            factor.solve_in_place(column);
        }
        let response = |matrix: &Csc, factor: &mut Cholesky| {
            let mut out = vec![0.0; n * n];
            let mut unit = vec![0.0; n];
            for (j, column) in out.chunks_exact_mut(n.max(1)).enumerate() {
                unit[j] = 1.0;
                matrix.mul_add(1.0, &unit, column);
                unit[j] = 0.0;
                factor.solve_in_place(column);
            }
            out
        };
        let mass_response = response(&bridge.mass, &mut factor);
        let stiffness_response =
            stiffness_damping.then(|| response(&bridge.stiffness, &mut factor));
        let dense = DenseInverse {
            n,
            inverse,
            mass_response,
            stiffness_response,
            scratch: vec![0.0; n],
        };
        Ok(BridgeFactor::Dense(Box::new(dense), factor))
    }

    /// The sparse Cholesky factor of `A_b` (the dense path keeps the one it solved with).
    pub fn sparse(&self) -> &Cholesky {
        match self {
            BridgeFactor::Sparse(factor) | BridgeFactor::Dense(_, factor) => factor,
        }
    }

    /// True for the dense inverse.
    pub fn is_dense(&self) -> bool {
        matches!(self, BridgeFactor::Dense(..))
    }

    /// Writes column `dof` of `A_b⁻¹` into `out` (length n).
    pub fn column_into(&mut self, dof: usize, out: &mut [f64]) {
        match self {
            BridgeFactor::Sparse(factor) => {
                out.iter_mut().for_each(|c| *c = 0.0);
                out[dof] = 1.0;
                factor.solve_in_place(out);
            }
            BridgeFactor::Dense(dense, _) => {
                out.copy_from_slice(&dense.inverse[dof * dense.n..(dof + 1) * dense.n]);
            }
        }
    }

    /// Solves `A_b x = f` in place (`rhs` holds f on entry, x on exit), without allocating.
    /// The dense path's steps do not call it: they form x from the predictors at once
    /// ([`DenseInverse::free_response`]).
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) {
        match self {
            BridgeFactor::Sparse(factor) => factor.solve_in_place(rhs),
            BridgeFactor::Dense(dense, _) => {
                dense.scratch.copy_from_slice(rhs);
                dense_mul(&dense.inverse, &dense.scratch, rhs);
            }
        }
    }

    /// Stored values: of the sparse factor L, and of the dense matrices.
    pub fn stored_values(&self) -> usize {
        match self {
            BridgeFactor::Sparse(factor) => factor.factor_nnz(),
            BridgeFactor::Dense(dense, factor) => {
                factor.factor_nnz()
                    + dense.inverse.len()
                    + dense.mass_response.len()
                    + dense.stiffness_response.as_ref().map_or(0, Vec::len)
            }
        }
    }
}

impl DenseInverse {
    /// `x = A_b⁻¹ (M·p_m + stiffness·K·p_c)`: the bridge's displacement at the step's end
    /// under the inertia and damping of its predictors alone (no contact forces).
    pub fn free_response(&self, pm: &[f64], pc: &[f64], stiffness: f64, x: &mut [f64]) {
        dense_mul(&self.mass_response, pm, x);
        if let (Some(k), true) = (&self.stiffness_response, stiffness != 0.0) {
            dense_mul_add(k, stiffness, pc, x);
        }
    }
}

/// `y = A·x` for a square column-major `A`.
fn dense_mul(a: &[f64], x: &[f64], y: &mut [f64]) {
    y.iter_mut().for_each(|v| *v = 0.0);
    dense_mul_add(a, 1.0, x, y);
}

/// `y += A·(alpha·x)` for a square column-major `A`, four columns at a time: each pass adds
/// four columns to y, so y is loaded and stored once per four columns, and every entry's
/// multiply-adds are independent of the others' (the compiler keeps them in SIMD lanes).
/// Each entry of y sums its terms in column order on every target: no fused multiply-add,
/// so the binaries of all platforms give the same bits.
fn dense_mul_add(a: &[f64], alpha: f64, x: &[f64], y: &mut [f64]) {
    let n = y.len();
    let mut columns = a.chunks_exact(n.max(1));
    let mut scaled = x.iter().map(|&xj| alpha * xj);
    while columns.len() >= 4 {
        let (c0, c1, c2, c3) = (
            columns.next().unwrap_or_default(),
            columns.next().unwrap_or_default(),
            columns.next().unwrap_or_default(),
            columns.next().unwrap_or_default(),
        );
        let mut next = || scaled.next().unwrap_or(0.0);
        let (x0, x1, x2, x3) = (next(), next(), next(), next());
        for ((((yi, &a0), &a1), &a2), &a3) in y.iter_mut().zip(c0).zip(c1).zip(c2).zip(c3) {
            *yi = *yi + a0 * x0 + a1 * x1 + a2 * x2 + a3 * x3;
        }
    }
    for (column, xj) in columns.zip(scaled) {
        for (yi, &aij) in y.iter_mut().zip(column) {
            *yi += aij * xj;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chain of n masses and springs, clamped at one end: K tridiagonal, M diagonal.
    fn chain(n: usize) -> BridgeMatrices {
        let mut k = Vec::new();
        let mut m = Vec::new();
        for i in 0..n {
            k.push((i, i, if i + 1 < n { 2.0e6 } else { 1.0e6 }));
            m.push((i, i, 10.0 + i as f64));
            if i > 0 {
                k.extend([(i, i - 1, -1.0e6), (i - 1, i, -1.0e6)]);
            }
        }
        BridgeMatrices {
            stiffness: Csc::from_entries(n, &k),
            mass: Csc::from_entries(n, &m),
        }
    }

    #[test]
    fn dense_and_sparse_give_the_same_columns_and_responses() {
        for n in [1, 3, 4, 7, 30] {
            let bridge = chain(n);
            let lower = bridge.combined_lower(1.0, 4.0e6);
            let mut sparse =
                BridgeFactor::new(BridgeSolve::Sparse, &bridge, &lower, true, None).unwrap();
            let mut dense =
                BridgeFactor::new(BridgeSolve::Dense, &bridge, &lower, true, None).unwrap();
            assert!(dense.is_dense() && !sparse.is_dense());
            let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
            for dof in 0..n {
                sparse.column_into(dof, &mut a);
                dense.column_into(dof, &mut b);
                assert_eq!(a, b, "column {dof} of {n}");
            }
            // The free response against the sparse path's products and solve.
            let pm: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
            let pc: Vec<f64> = (0..n).map(|i| (i as f64 * 0.3).cos()).collect();
            let mut f = vec![0.0; n];
            bridge.mass.mul_add(1.0, &pm, &mut f);
            bridge.stiffness.mul_add(2e-4, &pc, &mut f);
            sparse.solve_in_place(&mut f);
            let BridgeFactor::Dense(inverse, _) = &dense else {
                unreachable!()
            };
            let mut x = vec![0.0; n];
            inverse.free_response(&pm, &pc, 2e-4, &mut x);
            let peak = f.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            for (e, d) in f.iter().zip(&x) {
                // The same sums in another order: a few roundings of the peak.
                assert!((e - d).abs() <= 1e-14 * peak, "{e} vs {d} of {n}");
            }
            // And the dense solve of the same right-hand side.
            let mut g = vec![0.0; n];
            bridge.mass.mul_add(1.0, &pm, &mut g);
            let mut h = g.clone();
            sparse.solve_in_place(&mut g);
            dense.solve_in_place(&mut h);
            for (e, d) in g.iter().zip(&h) {
                assert!((e - d).abs() <= 1e-14 * peak);
            }
        }
    }

    #[test]
    fn auto_is_dense_up_to_its_size_only() {
        for (n, dense) in [(DENSE_UP_TO, true), (DENSE_UP_TO + 1, false)] {
            let bridge = chain(n);
            let lower = bridge.combined_lower(1.0, 4.0e6);
            let factor =
                BridgeFactor::new(BridgeSolve::Auto, &bridge, &lower, false, None).unwrap();
            assert_eq!(factor.is_dense(), dense);
        }
    }

    #[test]
    fn another_step_length_shares_the_ordering_and_gives_the_same_bits() {
        let bridge = chain(12);
        for choice in [BridgeSolve::Sparse, BridgeSolve::Dense] {
            let first = BridgeFactor::new(
                choice,
                &bridge,
                &bridge.combined_lower(1.0, 4e6),
                false,
                None,
            )
            .unwrap();
            let lower = bridge.combined_lower(1.0, 1e6);
            let mut shared =
                BridgeFactor::new(choice, &bridge, &lower, false, Some(&first)).unwrap();
            let mut fresh = BridgeFactor::new(choice, &bridge, &lower, false, None).unwrap();
            assert!(shared.sparse().shares_symbolic_with(first.sparse()));
            assert!(!fresh.sparse().shares_symbolic_with(first.sparse()));
            let (mut a, mut b) = (vec![0.0; 12], vec![0.0; 12]);
            for dof in 0..12 {
                shared.column_into(dof, &mut a);
                fresh.column_into(dof, &mut b);
                assert_eq!(a, b);
            }
        }
    }

    #[test]
    fn the_product_sums_each_entry_in_column_order() {
        // Against the plain loop, to the bit, for every remainder of four columns.
        for n in 1..10 {
            let a: Vec<f64> = (0..n * n).map(|k| 1.0 / (1.0 + k as f64)).collect();
            let x: Vec<f64> = (0..n).map(|j| (j as f64 + 0.5).ln()).collect();
            let mut y = vec![0.25; n];
            dense_mul_add(&a, 3.0, &x, &mut y);
            for (i, &yi) in y.iter().enumerate() {
                let mut expected = 0.25;
                for j in 0..n {
                    expected += a[j * n + i] * (3.0 * x[j]);
                }
                assert_eq!(yi, expected);
            }
        }
    }
}
