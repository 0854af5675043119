//! Small LU solves with partial pivoting on caller-owned buffers (no allocation), for the
//! contact system of the low-rank path: dense (the oracle, and the modal bridge's), and banded
//! (the production solve of the finite-element bridge: with the contacts ordered along the
//! deck a wheel couples only to the wheels within the reach of the bridge's flexibility and of
//! its own car, so the system is banded whatever the number of axles).

/// Solves `A x = b` in place for the `n × n` row-major `a`; `b` becomes x. Returns false when
/// a pivot vanishes (singular system). The oracle of the banded solve, and the solve of the
/// modal bridge's contact system, which is dense (every mode reaches every contact).
pub fn lu_solve_in_place(a: &mut [f64], n: usize, b: &mut [f64]) -> bool {
    let (a, b) = (&mut a[..n * n], &mut b[..n]);
    for col in 0..n {
        // The last of the largest magnitudes on and below the diagonal (as `Iterator::max_by`
        // picks; NaN counts as largest, as `total_cmp` orders it).
        let mut pivot = col;
        for row in col + 1..n {
            if a[row * n + col]
                .abs()
                .total_cmp(&a[pivot * n + col].abs())
                .is_ge()
            {
                pivot = row;
            }
        }
        let diag = a[pivot * n + col];
        if diag == 0.0 || !diag.is_finite() {
            return false;
        }
        if pivot != col {
            let (upper, lower) = a.split_at_mut(pivot * n);
            upper[col * n..(col + 1) * n].swap_with_slice(&mut lower[..n]);
            b.swap(col, pivot);
        }
        let (done, below) = a.split_at_mut((col + 1) * n);
        let pivot_row = &done[col * n + col..];
        for (k, target) in below.chunks_exact_mut(n).enumerate() {
            let factor = target[col] / diag;
            if factor == 0.0 {
                continue;
            }
            for (x, p) in target[col..].iter_mut().zip(pivot_row) {
                *x -= factor * p;
            }
            b[col + 1 + k] -= factor * b[col];
        }
    }
    for row in (0..n).rev() {
        let s = (row + 1..n).fold(b[row], |s, k| s - a[row * n + k] * b[k]);
        b[row] = s / a[row * n + row];
    }
    true
}

/// A square matrix of order `n` whose entries vanish below its `lower`-th subdiagonal and
/// above its `upper`-th superdiagonal, stored by rows with room for the fill of partial
/// pivoting: row r holds columns `r − lower ..= r + lower + upper`, at offset
/// `c + lower − r` within a row of `width() = 2·lower + upper + 1` entries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Band {
    /// The order.
    pub n: usize,
    /// Number of subdiagonals.
    pub lower: usize,
    /// Number of superdiagonals.
    pub upper: usize,
}

impl Band {
    /// Entries stored per row.
    #[inline]
    pub fn width(&self) -> usize {
        2 * self.lower + self.upper + 1
    }

    /// The index of entry (r, c) in the storage (c within row r's stored columns).
    #[inline]
    pub fn index(&self, r: usize, c: usize) -> usize {
        r * self.width() + c + self.lower - r
    }

    /// The first and one past the last column stored for row r.
    #[inline]
    pub fn columns(&self, r: usize) -> (usize, usize) {
        (
            r.saturating_sub(self.lower),
            (r + self.lower + self.upper + 1).min(self.n),
        )
    }
}

/// Solves `A x = b` in place for the banded `a` stored as `band` describes; `b` becomes x.
/// Returns false when a pivot vanishes.
///
/// The same operations as [`lu_solve_in_place`], in the same order, restricted to where they
/// can change anything: rows are swapped only within `lower` of the diagonal, so the pivot row
/// of column `col` reaches at most column `col + lower + upper` (LAPACK's `gbtrf` bound), and
/// every skipped operation would subtract an exact zero. The result is identical to the bit,
/// in O(n · lower · (lower + upper)) instead of O(n³).
pub fn band_lu_solve_in_place(a: &mut [f64], band: Band, b: &mut [f64]) -> bool {
    let Band { n, lower, upper } = band;
    let reach = lower + upper;
    let at = |r: usize, c: usize| band.index(r, c);
    for col in 0..n {
        let last_row = (col + lower).min(n - 1);
        let last_col = (col + reach).min(n - 1);
        let pivot = (col..=last_row)
            .max_by(|&i, &j| a[at(i, col)].abs().total_cmp(&a[at(j, col)].abs()))
            .unwrap_or(col);
        if a[at(pivot, col)] == 0.0 || !a[at(pivot, col)].is_finite() {
            return false;
        }
        if pivot != col {
            for k in col..=last_col {
                a.swap(at(col, k), at(pivot, k));
            }
            b.swap(col, pivot);
        }
        let len = last_col - col + 1;
        let start = at(col, col);
        let (done, below) = a.split_at_mut(start + len);
        let pivot_row = &done[start..];
        let diag = pivot_row[0];
        for row in col + 1..=last_row {
            // Row `row` starts at column `col` at this offset of `below`.
            let offset = at(row, col) - start - len;
            let target = &mut below[offset..offset + len];
            let factor = target[0] / diag;
            if factor == 0.0 {
                continue;
            }
            for (x, p) in target.iter_mut().zip(pivot_row) {
                *x -= factor * p;
            }
            b[row] -= factor * b[col];
        }
    }
    for row in (0..n).rev() {
        let mut s = b[row];
        for k in row + 1..=(row + reach).min(n - 1) {
            s -= a[at(row, k)] * b[k];
        }
        b[row] = s / a[at(row, row)];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A reproducible pseudo-random number in [-1, 1) (no dependency for a test).
    fn noise(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*seed >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    #[test]
    fn band_solve_equals_the_dense_solve_bit_for_bit() {
        let mut seed = 7;
        let cases = [
            (1, 0, 0),
            (12, 1, 2),
            (30, 4, 3),
            (25, 0, 5),
            (25, 5, 0),
            (9, 8, 8),
            (40, 6, 6),
        ];
        for &(n, lower, upper) in &cases {
            for _ in 0..20 {
                // A diagonal that does not dominate, so that rows are swapped; some exact
                // zeros inside the band.
                let mut a = vec![0.0; n * n];
                for r in 0..n {
                    for c in r.saturating_sub(lower)..(r + upper + 1).min(n) {
                        let v = noise(&mut seed);
                        a[r * n + c] = if v.abs() < 0.1 { 0.0 } else { v };
                    }
                    a[r * n + r] += 0.05;
                }
                let b: Vec<f64> = (0..n).map(|_| noise(&mut seed)).collect();
                let (mut dense, mut x_dense) = (a.clone(), b.clone());
                let ok = lu_solve_in_place(&mut dense, n, &mut x_dense);
                let band = Band { n, lower, upper };
                // Entries outside the stored columns stay as stale NaN: they must not be read.
                let mut stored = vec![f64::NAN; n * band.width()];
                for r in 0..n {
                    let (first, end) = band.columns(r);
                    for c in first..end {
                        stored[band.index(r, c)] = a[r * n + c];
                    }
                }
                let mut x_band = b.clone();
                assert_eq!(band_lu_solve_in_place(&mut stored, band, &mut x_band), ok);
                let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                assert_eq!(
                    bits(&x_band),
                    bits(&x_dense),
                    "n = {n}, bands {lower}, {upper}"
                );
            }
        }
    }

    #[test]
    fn band_solve_reports_a_singular_system() {
        // Rows 1 and 2 equal within a tridiagonal band.
        let band = Band {
            n: 3,
            lower: 1,
            upper: 1,
        };
        let dense = [2.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 1.0, 1.0];
        let mut a = vec![0.0; 3 * band.width()];
        for r in 0..3 {
            let (first, end) = band.columns(r);
            for c in first..end {
                a[band.index(r, c)] = dense[r * 3 + c];
            }
        }
        let mut b = vec![1.0, 1.0, 1.0];
        assert!(!band_lu_solve_in_place(&mut a, band, &mut b));
    }

    #[test]
    fn solves_a_pivoting_system() {
        let mut a = vec![0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
        let x = [1.0, -2.0, 3.0];
        let mut b: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|k| a[i * 3 + k] * x[k]).sum())
            .collect();
        assert!(lu_solve_in_place(&mut a, 3, &mut b));
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14);
        }
    }
}
