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

/// The cached columns of `A_b⁻¹`, one per bridge DOF under a wheel, least recently used
/// evicted first. Preallocated: filling a slot never allocates.
///
/// With the mass term `M/(β dt²)` dominating the effective matrix, its inverse decays
/// exponentially away from the loaded DOF (about 80 entries of a column of the 300-span
/// viaduct exceed 1e-16 of its peak). Each column keeps the list of its entries above
/// [`DROP_BELOW`] of its peak (the rest are set to zero, below rounding of every sum they
/// enter), so the correction costs O(support) per wheel instead of O(DOFs).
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
        }
    }

    /// Starts a new step: columns used from now on are protected from eviction.
    pub fn next_step(&mut self) {
        self.stamp += 1;
    }

    /// Makes sure the column of `dof` is cached; returns the number of solves done (0 or 1).
    pub fn ensure(&mut self, dof: usize, factor: &mut Cholesky) -> u64 {
        let slot = self.dof_slot[dof];
        if slot != NO_SLOT {
            self.slot_stamp[slot as usize] = self.stamp;
            return 0;
        }
        let victim = (0..self.slot_dof.len())
            .min_by_key(|&s| self.slot_stamp[s])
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
