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
use crate::bridge_solve::BridgeFactor;

/// The cached columns of `A_b⁻¹`, one per bridge DOF under a wheel. Preallocated: filling a
/// slot allocates only for a support longer than the room given at construction.
///
/// The column evicted is the one whose node is farthest along the deck from every wheel
/// (given to [`ColumnCache::next_step_at`]; least recently used first without wheels). The
/// wheels of a vehicle or a train follow each other, so the columns a wheel will need next
/// are those that the wheel ahead of it used, between the two, while the columns behind the
/// last wheel are no longer needed. Least recently used first evicts the columns between the
/// axles first (the front axle left them before the rear axle left those behind it) and
/// solves them again for every axle once the wheelbase exceeds what the cache holds.
///
/// Each slot stores only its column's support (the entries kept after truncation), pre-sized
/// at construction to the room given: a slot costs its support, a few hundred entries on a
/// long viaduct, not the bridge's length. The deck's DOFs come first (`deck_end`): the kept
/// entries among them are stored as a dense window from the first to the last (the contact
/// shapes read them in O(1)), the others (the piers') with their indices.
#[derive(Debug)]
pub struct ColumnCache {
    /// Position along the deck (X) of each DOF's node.
    dof_x: Vec<f64>,
    /// A full-length column, the right-hand side and solution of a column solve.
    scratch: Vec<f64>,
    /// The DOFs `0..deck_end` are those of the deck.
    deck_end: usize,
    /// Per slot, its column on `start[s]..start[s] + window[s].len()` (below `deck_end`; 0
    /// where an entry was dropped), its kept entries from `deck_end` on (`tail_index`,
    /// ascending, and `tail_value`), and how many entries it keeps.
    start: Vec<usize>,
    window: Vec<Vec<f64>>,
    tail_index: Vec<Vec<u32>>,
    tail_value: Vec<Vec<f64>>,
    kept: Vec<usize>,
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

    /// A cache of `capacity` columns for the DOFs at positions `dof_x` along the deck, each
    /// with room for a full column.
    pub fn with_positions(dof_x: Vec<f64>, capacity: usize) -> ColumnCache {
        let n = dof_x.len();
        ColumnCache::with_room(dof_x, n, capacity, Room { window: n, tail: 0 })
    }

    /// A cache of `capacity` columns for the DOFs at positions `dof_x` along the deck, the
    /// deck's DOFs being `0..deck_end`, each with `room` for its support (a longer support
    /// makes its slot grow, which allocates; see [`support_room`]).
    pub fn with_room(dof_x: Vec<f64>, deck_end: usize, capacity: usize, room: Room) -> ColumnCache {
        let n = dof_x.len();
        let deck_end = deck_end.min(n);
        let (window, tail) = (room.window.min(deck_end), room.tail.min(n - deck_end));
        ColumnCache {
            dof_x,
            scratch: vec![0.0; n],
            deck_end,
            start: vec![0; capacity],
            window: (0..capacity).map(|_| Vec::with_capacity(window)).collect(),
            tail_index: (0..capacity).map(|_| Vec::with_capacity(tail)).collect(),
            tail_value: (0..capacity).map(|_| Vec::with_capacity(tail)).collect(),
            kept: vec![0; capacity],
            reach: vec![(0.0, 0.0); capacity],
            slot_dof: vec![usize::MAX; capacity],
            slot_stamp: vec![0; capacity],
            dof_slot: vec![NO_SLOT; n],
            stamp: 0,
            wheels: Vec::new(),
        }
    }

    /// The bytes the cache holds (its capacity, not what is filled).
    pub fn bytes(&self) -> usize {
        use std::mem::size_of;
        let slots: usize = (0..self.window.len())
            .map(|s| {
                (self.window[s].capacity() + self.tail_value[s].capacity()) * size_of::<f64>()
                    + self.tail_index[s].capacity() * size_of::<u32>()
            })
            .sum();
        slots
            + (self.dof_x.capacity() + self.scratch.capacity() + self.wheels.capacity())
                * size_of::<f64>()
            + self.dof_slot.capacity() * size_of::<u32>()
            + self.reach.capacity() * size_of::<(f64, f64)>()
            + self.slot_dof.len() * (3 * size_of::<usize>() + size_of::<u64>())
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
    pub fn ensure(&mut self, dof: usize, factor: &mut BridgeFactor) -> u64 {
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
        let column = &mut self.scratch;
        factor.column_into(dof, column);
        let peak = column.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
        let keep = |c: f64| c.abs() > DROP_BELOW * peak;
        let mut reach = (f64::INFINITY, f64::NEG_INFINITY);
        let mut kept = 0;
        for (i, &c) in column.iter().enumerate() {
            if keep(c) {
                kept += 1;
                reach = (reach.0.min(self.dof_x[i]), reach.1.max(self.dof_x[i]));
            }
        }
        let deck = &column[..self.deck_end];
        let start = deck.iter().position(|&c| keep(c)).unwrap_or(0);
        let end = deck.iter().rposition(|&c| keep(c)).map_or(start, |i| i + 1);
        let window = &mut self.window[victim];
        window.clear();
        window.extend(
            deck[start..end]
                .iter()
                .map(|&c| if keep(c) { c } else { 0.0 }),
        );
        let (tail_index, tail_value) = (&mut self.tail_index[victim], &mut self.tail_value[victim]);
        tail_index.clear();
        tail_value.clear();
        for (i, &c) in column.iter().enumerate().skip(self.deck_end) {
            if keep(c) {
                tail_index.push(i as u32);
                tail_value.push(c);
            }
        }
        self.start[victim] = start;
        self.kept[victim] = kept;
        self.reach[victim] = reach;
        self.slot_dof[victim] = dof;
        self.slot_stamp[victim] = self.stamp;
        self.dof_slot[dof] = victim as u32;
        1
    }

    /// The cached column of `dof` (call [`ColumnCache::ensure`] first).
    #[inline]
    pub fn column(&self, dof: usize) -> Column<'_> {
        let s = self.dof_slot[dof] as usize;
        Column {
            start: self.start[s],
            window: &self.window[s],
            tail_index: &self.tail_index[s],
            tail_value: &self.tail_value[s],
            kept: self.kept[s],
        }
    }

    /// `N·(column of dof)` for a contact shape N: [`ContactShape::apply`] to the full column,
    /// to the bit (the same products, summed in the same order).
    #[inline]
    pub fn apply(&self, shape: &ContactShape, dof: usize) -> f64 {
        let column = self.column(dof);
        (0..shape.len)
            .map(|k| shape.weights[k] * column.get(shape.dofs[k]))
            .sum()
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
}

/// A cached column of `A_b⁻¹`: exactly zero outside its window and its tail.
#[derive(Debug, Clone, Copy)]
pub struct Column<'a> {
    /// The index of the window's first entry.
    pub start: usize,
    /// The column on `start..start + window.len()`, 0 where an entry was dropped.
    pub window: &'a [f64],
    /// The kept entries after the deck's DOFs, ascending.
    pub tail_index: &'a [u32],
    pub tail_value: &'a [f64],
    /// The number of entries kept.
    pub kept: usize,
}

impl Column<'_> {
    /// Entry `i` of the column.
    #[inline]
    pub fn get(&self, i: usize) -> f64 {
        match i.checked_sub(self.start) {
            Some(k) if k < self.window.len() => self.window[k],
            _ if self.tail_index.is_empty() => 0.0,
            _ => self
                .tail_index
                .binary_search(&(i as u32))
                .map_or(0.0, |k| self.tail_value[k]),
        }
    }
}

/// Room per cached column: for the window of its kept entries on the deck and for its kept
/// entries after the deck.
#[derive(Debug, Clone, Copy)]
pub struct Room {
    pub window: usize,
    pub tail: usize,
}

/// Room for the support of a column: the longest window and tail of the columns at `sample`
/// DOFs (one solve each), with a margin of a half.
pub fn support_room(
    factor: &mut BridgeFactor,
    n: usize,
    deck_end: usize,
    sample: impl IntoIterator<Item = usize>,
) -> Room {
    let mut column = vec![0.0; n];
    let mut room = Room { window: 0, tail: 0 };
    for dof in sample {
        factor.column_into(dof, &mut column);
        let peak = column.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
        let keep = |c: &f64| c.abs() > DROP_BELOW * peak;
        let deck = &column[..deck_end.min(n)];
        let window = match (deck.iter().position(keep), deck.iter().rposition(keep)) {
            (Some(first), Some(last)) => last + 1 - first,
            _ => 0,
        };
        let tail = column[deck.len()..].iter().filter(|c| keep(c)).count();
        room = Room {
            window: room.window.max(window),
            tail: room.tail.max(tail),
        };
    }
    Room {
        window: room.window + room.window / 2,
        tail: room.tail + room.tail / 2,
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
            // Over the column's support only: its window on the deck (one contiguous pass,
            // subtracting s·0 at the entries dropped inside it) and its kept entries after.
            let column = cache.column(dof);
            let window = &mut x_b[column.start..column.start + column.window.len()];
            for (x, &c) in window.iter_mut().zip(column.window) {
                *x -= s * c;
            }
            for (&k, &c) in column.tail_index.iter().zip(column.tail_value) {
                x_b[k as usize] -= s * c;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sparse::Cholesky;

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
        let mut factor = BridgeFactor::Sparse(Cholesky::new(n, &lower, "test chain").unwrap());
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
            for (k, &e) in e.iter().enumerate() {
                if e.abs() > 1e-15 {
                    assert_eq!(column.get(k), e);
                }
            }
        }
        // Each node solved once, but the rear wheel's first five.
        assert_eq!(solves, (n - 5) as u64 + 5);
    }
}
