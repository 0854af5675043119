//! The fast solve of one Newmark step: the bridge's effective matrix `A_b` is factorized once
//! per step length, and the moving wheels enter as a low-rank correction on the contact DOFs.
//!
//! The coupled effective system, with contact shape rows `U` (bridge × contacts), contact
//! stiffnesses `K = diag(k)`, the selection `E` of each contact's wheel DOF, and the vehicle
//! effective matrix `A_v` (suspension and contact springs), reads
//!
//! ```text
//! (A_b + U K Uᵀ) x_b −  U K Eᵀ x_v = f_b
//!       −E K Uᵀ x_b  +     A_v x_v = f_v
//! ```
//!
//! With the road displacements `y = Uᵀ x_b`, the vehicle is eliminated exactly,
//! `x_v = A_v⁻¹ (f_v + E K y)`, and the contact forces are `h = H y − b` with the constant
//! `H = K − K G K`, `G = Eᵀ A_v⁻¹ E`, `b = K Eᵀ A_v⁻¹ f_v`. The bridge then obeys
//! `A_b x_b = f_b − U h`, so with `x₀ = A_b⁻¹ f_b` and the contact flexibility
//! `F = Uᵀ A_b⁻¹ U`, the small system `(I + F H) y = Uᵀ x₀ + F b` gives y, and
//! `x_b = x₀ − A_b⁻¹ U h`.
//!
//! `A_b⁻¹ U` is a combination of the columns of `A_b⁻¹` at the DOFs of the elements under the
//! wheels. Those columns are cached: a wheel crosses an element in tens of steps, so a new
//! column (one solve) is needed only when a wheel reaches a new node. A step thus costs one
//! solve with the bridge factor plus O(DOFs · wheels).
//!
//! The contact system is local too (see [`super::contact_system`]): a truncated column
//! reaches a few tens of metres, so F vanishes between contacts further apart, and H couples
//! only the contacts of one car; its solve is linear in the number of axles.
use super::contact::ContactShape;
use super::contact_system::{solve_contact_system, ContactCoupling, ContactWork};
use crate::sparse::Cholesky;

/// The cached columns of `A_b⁻¹`, one per bridge DOF under a wheel. Preallocated: filling a
/// slot never allocates.
///
/// The column evicted is the one whose node is farthest along the deck from every wheel
/// (given to [`ColumnCache::next_step_at`]; least recently used first without wheels). The
/// wheels of a vehicle or a train follow each other, so the columns a wheel will need next
/// are those that the wheel ahead of it used, between the two, while the columns behind the
/// last wheel are no longer needed. Least recently used first evicts the columns between the
/// axles first (the front axle left them before the rear axle left those behind it) and
/// solves them again for every axle once the wheelbase exceeds what the cache holds.
///
#[derive(Debug)]
pub struct ColumnCache {
    n: usize,
    /// Position along the deck (X) of each DOF's node.
    dof_x: Vec<f64>,
    columns: Vec<f64>,
    support: Vec<u32>,
    support_len: Vec<usize>,
    /// Per slot, the X range of the nodes of its column's support: outside it the column is
    /// exactly zero, so two contacts further apart have no flexibility between them.
    reach: Vec<(f64, f64)>,
    slot_dof: Vec<usize>,
    slot_stamp: Vec<u64>,
    dof_slot: Vec<u32>,
    stamp: u64,
    /// The positions of the wheels on the deck this step, ascending.
    wheels: Vec<f64>,
}

const NO_SLOT: u32 = u32::MAX;

/// Entries of a cached column below this fraction of its largest magnitude are dropped.
pub const DROP_BELOW: f64 = 1e-18;

impl ColumnCache {
    /// A cache of `capacity` columns of length `n`, all DOFs at one position (every column
    /// then reaches every contact).
    pub fn new(n: usize, capacity: usize) -> ColumnCache {
        ColumnCache::with_positions(vec![0.0; n], capacity)
    }

    /// A cache of `capacity` columns for the DOFs at positions `dof_x` along the deck.
    pub fn with_positions(dof_x: Vec<f64>, capacity: usize) -> ColumnCache {
        let n = dof_x.len();
        ColumnCache {
            n,
            dof_x,
            columns: vec![0.0; n * capacity],
            support: vec![0; n * capacity],
            support_len: vec![0; capacity],
            reach: vec![(0.0, 0.0); capacity],
            slot_dof: vec![usize::MAX; capacity],
            slot_stamp: vec![0; capacity],
            dof_slot: vec![NO_SLOT; n],
            stamp: 0,
            wheels: Vec::new(),
        }
    }

    /// Starts a new step: columns used from now on are protected from eviction.
    pub fn next_step(&mut self) {
        self.stamp += 1;
        self.wheels.clear();
    }

    /// Starts a new step with the wheels at positions `wheels` along the deck (any order; at
    /// most as many as given to [`ColumnCache::reserve_wheels`] at once, or it allocates).
    pub fn next_step_at(&mut self, wheels: impl IntoIterator<Item = f64>) {
        self.next_step();
        self.wheels.extend(wheels);
        self.wheels.sort_unstable_by(f64::total_cmp);
    }

    /// Room for `count` wheel positions, so that [`ColumnCache::next_step_at`] never
    /// allocates.
    pub fn reserve_wheels(&mut self, count: usize) {
        self.wheels.reserve(count);
    }

    /// How far the node of `dof` is from the nearest wheel (infinite without wheels).
    fn distance_to_wheels(&self, dof: usize) -> f64 {
        let x = self.dof_x[dof];
        let i = self.wheels.partition_point(|&w| w < x);
        let after = self.wheels.get(i).map_or(f64::INFINITY, |w| w - x);
        let before = i
            .checked_sub(1)
            .map_or(f64::INFINITY, |j| x - self.wheels[j]);
        after.min(before)
    }

    /// Makes sure the column of `dof` is cached; returns the number of solves done (0 or 1).
    pub fn ensure(&mut self, dof: usize, factor: &mut Cholesky) -> u64 {
        let slot = self.dof_slot[dof];
        if slot != NO_SLOT {
            self.slot_stamp[slot as usize] = self.stamp;
            return 0;
        }
        // Among the columns not used in this step: an empty slot, else the farthest from the
        // wheels, then the least recently used.
        let victim = (0..self.slot_dof.len())
            .filter(|&s| self.slot_stamp[s] < self.stamp)
            .max_by(|&a, &b| {
                let far = |s: usize| match self.slot_dof[s] {
                    usize::MAX => f64::INFINITY,
                    dof => self.distance_to_wheels(dof),
                };
                far(a)
                    .total_cmp(&far(b))
                    .then(self.slot_stamp[b].cmp(&self.slot_stamp[a]))
                    .then(b.cmp(&a))
            })
            .unwrap_or(0);
        debug_assert!(self.slot_stamp[victim] < self.stamp || self.slot_dof[victim] == usize::MAX);
        if self.slot_dof[victim] != usize::MAX {
            self.dof_slot[self.slot_dof[victim]] = NO_SLOT;
        }
        let column = &mut self.columns[victim * self.n..(victim + 1) * self.n];
        column.iter_mut().for_each(|c| *c = 0.0);
        column[dof] = 1.0;
        factor.solve_in_place(column);
        let peak = column.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
        let support = &mut self.support[victim * self.n..(victim + 1) * self.n];
        let mut len = 0;
        let mut reach = (f64::INFINITY, f64::NEG_INFINITY);
        for (i, c) in column.iter_mut().enumerate() {
            if c.abs() > DROP_BELOW * peak {
                support[len] = i as u32;
                len += 1;
                reach = (reach.0.min(self.dof_x[i]), reach.1.max(self.dof_x[i]));
            } else {
                *c = 0.0;
            }
        }
        self.support_len[victim] = len;
        self.reach[victim] = reach;
        self.slot_dof[victim] = dof;
        self.slot_stamp[victim] = self.stamp;
        self.dof_slot[dof] = victim as u32;
        1
    }

    /// The cached column of `dof` (call [`ColumnCache::ensure`] first).
    #[inline]
    pub fn column(&self, dof: usize) -> &[f64] {
        let s = self.dof_slot[dof] as usize;
        &self.columns[s * self.n..(s + 1) * self.n]
    }

    /// The X range outside which the cached column of `dof` is exactly zero.
    #[inline]
    pub fn reach(&self, dof: usize) -> (f64, f64) {
        self.reach[self.dof_slot[dof] as usize]
    }

    /// The position along the deck of `dof`'s node.
    #[inline]
    pub fn position(&self, dof: usize) -> f64 {
        self.dof_x[dof]
    }

    /// The indices of the entries kept in the cached column of `dof`.
    #[inline]
    pub fn support(&self, dof: usize) -> &[u32] {
        let s = self.dof_slot[dof] as usize;
        &self.support[s * self.n..s * self.n + self.support_len[s]]
    }
}

/// Solves the contact system for the road displacements y and contact forces h, and applies
/// the correction `x_b ← x₀ − A_b⁻¹ U h` in place. `x_b` holds x₀ on entry; `work.b` holds b.
/// Returns false if the small system is singular.
pub fn correct_bridge(
    shapes: &[ContactShape],
    coupling: &ContactCoupling,
    cache: &ColumnCache,
    x_b: &mut [f64],
    work: &mut ContactWork,
) -> bool {
    if !solve_contact_system(shapes, coupling, cache, x_b, work) {
        return false;
    }
    for (c, shape) in shapes.iter().enumerate() {
        for (dof, w) in shape.entries() {
            let s = work.h[c] * w;
            if s == 0.0 {
                continue;
            }
            let column = cache.column(dof);
            let support = cache.support(dof);
            if 2 * support.len() > x_b.len() {
                // Short bridges: the column is nearly full, a contiguous pass is faster.
                for (x, col) in x_b.iter_mut().zip(column) {
                    *x -= s * col;
                }
            } else {
                for &k in support {
                    x_b[k as usize] -= s * column[k as usize];
                }
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wheel_finds_the_columns_of_the_wheel_ahead() {
        // Two wheels 5 nodes apart move one node per step over a chain (1 m per node); the
        // cache holds 8 columns. The rear wheel's next column was solved 5 steps ago for the
        // front wheel and last used then, while 3 columns behind the rear wheel were used more
        // recently: least recently used first would evict it and solve every column twice.
        let n: usize = 80;
        let mut lower = vec![(0, 0, 4.0)];
        for i in 1..n {
            lower.extend([(i, i, 4.0), (i, i - 1, -1.0)]);
        }
        let mut factor = Cholesky::new(n, &lower, "test chain").unwrap();
        let mut cache = ColumnCache::with_positions((0..n).map(|i| i as f64).collect(), 8);
        let mut solves = 0;
        for front in 5..n {
            cache.next_step_at([front as f64, (front - 5) as f64]);
            solves += cache.ensure(front, &mut factor);
            solves += cache.ensure(front - 5, &mut factor);
            // The column is that of the full solve.
            let mut e = vec![0.0; n];
            e[front - 5] = 1.0;
            factor.solve_in_place(&mut e);
            let column = cache.column(front - 5);
            for &k in cache.support(front - 5) {
                assert_eq!(column[k as usize], e[k as usize]);
            }
        }
        // Each node solved once, but the rear wheel's first five.
        assert_eq!(solves, (n - 5) as u64 + 5);
    }
}
